//! From a validated case to a running simulation: lattice filling, initial fields, and the
//! one-time choice of the monomorphised scheme (dimension × EOS × kernel × flux × gradient).

use super::profiles::{hydrostatic_density, rotating_patch_pressure, taylor_green};
use super::spec::{
    CaseSpec, EosSpec, FluidSpec, FluxKind, GammaVariantKind, GeometricConstantKind,
    IntegratorKind, KernelKind, LimiterKind, ProfileSpec, ReconstructionKind, ShiftWeightKind,
    StepRuleKind, TransportKind, TransportedKind, WallSpec,
};
use super::wall_lattice::{mirror_planes, surface_planes, wall_particles};
use super::{Case, CaseError, ParticleInput, locate};
use crate::boundary::walls::{Block, Walls};
use crate::flux::{
    FirstOrder, GammaFlux, GammaVariant, HllcFlux, Minmod, NumericalFlux, Transported, VanLeer,
};
use crate::operators::kernel::{
    CubicSpline, Kernel, SmoothingKernel, WendlandC2, WendlandC4, lattice_geometric_constant,
};
use crate::operators::renormalisation::lattice_surface_lambdas;
use crate::operators::renormalisation::{Plain, Symmetric};
use crate::particles::{ParticleKind, Particles};
use crate::physics::eos::{EquationOfState, IdealGas, Linear, Tait};
use crate::physics::viscosity::Viscosity;
use crate::scheme::{FluidScheme, Physics};
use crate::time::integrators::Integrator;
use crate::time::simulation::{Engine, Simulation, engine};
use crate::time::step_size::{StepRule, TimeStepControl};
use crate::transport::{
    Eulerian, Lagrangian, ParticleVolume, ShiftWeight, Shifting, TransportVelocity, UniformVolume,
    Xsph,
};
use crate::{Domain, Vector};
use rayon::prelude::*;

/// A simulation of either dimension.
pub enum AnySimulation {
    /// A 2D run.
    D2(Simulation<2>),
    /// A 3D run.
    D3(Simulation<3>),
}

/// Calls `$body` with `$s` bound to the simulation of whichever dimension `$sim` holds.
#[macro_export]
macro_rules! with_simulation {
    ($sim:expr, $s:ident => $body:expr) => {
        match $sim {
            $crate::case::AnySimulation::D2($s) => $body,
            $crate::case::AnySimulation::D3($s) => $body,
        }
    };
}

pub(super) fn build(case: &Case, threads: Option<usize>) -> Result<AnySimulation, CaseError> {
    match case.spec.dimension {
        2 => Ok(AnySimulation::D2(with_dimension::<2>(case, threads)?)),
        _ => Ok(AnySimulation::D3(with_dimension::<3>(case, threads)?)),
    }
}

fn vector<const D: usize>(v: &[f64]) -> Vector<D> {
    Vector::<D>::from_column_slice(v)
}

fn with_dimension<const D: usize>(
    case: &Case,
    threads: Option<usize>,
) -> Result<Simulation<D>, CaseError> {
    match case.spec.eos {
        EosSpec::Tait {
            rho0,
            c0,
            gamma,
            background_pressure,
        } => with_eos::<D, _>(
            case,
            Tait::new(rho0, c0, gamma, background_pressure),
            threads,
        ),
        EosSpec::Linear { rho0, c0, p0 } => {
            with_eos::<D, _>(case, Linear::new(rho0, c0, p0), threads)
        }
        EosSpec::IdealGas { rho0, p0, gamma } => {
            with_eos::<D, _>(case, IdealGas::new(rho0, p0, gamma), threads)
        }
    }
}

fn with_eos<const D: usize, E: EquationOfState>(
    case: &Case,
    eos: E,
    threads: Option<usize>,
) -> Result<Simulation<D>, CaseError> {
    let s = &case.spec;
    let (particles, walls) = fill::<D, E>(case, &eos)?;
    let domain = Domain::<D> {
        min: vector(&s.domain.min),
        max: vector(&s.domain.max),
        periodic: std::array::from_fn(|a| s.domain.periodic.as_ref().is_some_and(|p| p[a])),
    };
    let (engine, transport) = match s.kernel.kind {
        KernelKind::WendlandC2 => with_kernel::<D, WendlandC2, E>(case, eos, walls),
        KernelKind::WendlandC4 => with_kernel::<D, WendlandC4, E>(case, eos, walls),
        KernelKind::CubicSpline => with_kernel::<D, CubicSpline, E>(case, eos, walls),
    };
    let integrator = match s.integrator() {
        IntegratorKind::Euler => Integrator::ForwardEuler,
        IntegratorKind::SspRk2 => Integrator::SspRk2,
        IntegratorKind::SspRk3 => Integrator::SspRk3,
    };
    let control = TimeStepControl {
        rule: match s.step_rule() {
            StepRuleKind::Courant => StepRule::Courant,
            StepRuleKind::Geometric => StepRule::Geometric,
        },
        cfl: s.cfl(),
        max_dt: s.time.max_dt,
        lattice_constant: geometric_constant::<D>(s),
        lattice_rule: s.time.geometric_constant == Some(GeometricConstantKind::Lattice),
    };
    Simulation::new(
        particles, domain, engine, transport, integrator, control, threads,
    )
    .map_err(|e| CaseError {
        file: case.source.clone(),
        line: None,
        key: None,
        message: format!("cannot start {threads:?} threads: {e}"),
    })
}

/// The shifting transport of the case, with free-surface thresholds derived from the lattice
/// values of its kernel and h/Δx unless given: λ_low = half the surface layer's λ_min,
/// λ_high = midway between the second layer's and the bulk's (0.25 and 0.94 for Wendland C2 at
/// h/Δx = 1.33, where the prototype found 0.95 right; docs/theory.md §2.4, §6.4).
fn shifting<const D: usize, K: Kernel, W: ShiftWeight>(case: &Case, weight: W) -> Shifting<W> {
    let (s, sc) = (&case.spec, &case.spec.scheme);
    let h_over_dx = s.resolution.h_over_dx;
    let h = h_over_dx * s.resolution.dx;
    let w_reference = SmoothingKernel::<K, D>::new(h).value(s.resolution.dx);
    let [surface, second, bulk] = lattice_surface_lambdas::<K, D>(h_over_dx);
    let [lambda_low, lambda_high] = sc
        .shift_lambda
        .unwrap_or([0.5 * surface, 0.5 * (second + bulk)]);
    Shifting {
        h,
        w_reference,
        reference_volume: s.resolution.dx.powi(D as i32),
        weight,
        r: sc.shift_r,
        exponent: sc.shift_exponent,
        clamp: sc.shift_clamp,
        lambda_low,
        lambda_high,
    }
}

/// The kernel's scheme and the transport velocity (whose free-surface thresholds depend on
/// the kernel).
fn with_kernel<const D: usize, K: Kernel, E: EquationOfState>(
    case: &Case,
    eos: E,
    walls: Walls<D>,
) -> (Box<dyn Engine<D>>, Box<dyn TransportVelocity<D>>) {
    let sc = &case.spec.scheme;
    let transport: Box<dyn TransportVelocity<D>> = match sc.transport {
        TransportKind::Lagrangian => Box::new(Lagrangian),
        TransportKind::Eulerian => Box::new(Eulerian),
        TransportKind::Xsph => Box::new(Xsph {
            epsilon: sc.xsph_epsilon,
        }),
        TransportKind::Shifting => match sc.shift_weight {
            ShiftWeightKind::Volume => Box::new(shifting::<D, K, _>(case, ParticleVolume)),
            ShiftWeightKind::Uniform => Box::new(shifting::<D, K, _>(case, UniformVolume)),
        },
    };
    (with_scheme::<D, K, E>(case, eos, walls), transport)
}

/// The flux of the case, with its parameters (one arm per flux and limiter).
fn with_scheme<const D: usize, K: Kernel, E: EquationOfState>(
    case: &Case,
    eos: E,
    walls: Walls<D>,
) -> Box<dyn Engine<D>> {
    let sc = &case.spec.scheme;
    if sc.flux == FluxKind::Gamma {
        let variant = match sc.gamma_variant {
            GammaVariantKind::Pair => GammaVariant::Pair,
            GammaVariantKind::Particle => GammaVariant::Particle,
        };
        let transported = match sc.transported {
            TransportedKind::Upwind => Transported::Upwind,
            TransportedKind::UpwindMuscl => Transported::UpwindMuscl,
            TransportedKind::Centred => Transported::Centred,
        };
        let (gamma, alpha, lambda) = (sc.gamma, sc.alpha, sc.surface_lambda);
        let floor = gravity_wave_speed(case);
        return match sc.limiter {
            LimiterKind::Minmod => with_flux::<D, K, E, _>(
                case,
                eos,
                walls,
                GammaFlux::<Minmod>::new(gamma, alpha, variant, transported, lambda)
                    .with_residual_dissipation(sc.beta, floor),
            ),
            LimiterKind::VanLeer => with_flux::<D, K, E, _>(
                case,
                eos,
                walls,
                GammaFlux::<VanLeer>::new(gamma, alpha, variant, transported, lambda)
                    .with_residual_dissipation(sc.beta, floor),
            ),
        };
    }
    match (sc.reconstruction, sc.limiter) {
        (ReconstructionKind::FirstOrder, _) => with_flux::<D, K, E, _>(
            case,
            eos,
            walls,
            HllcFlux::<FirstOrder>::new(sc.surface_lambda),
        ),
        (ReconstructionKind::Muscl, LimiterKind::Minmod) => {
            with_flux::<D, K, E, _>(case, eos, walls, HllcFlux::<Minmod>::new(sc.surface_lambda))
        }
        (ReconstructionKind::Muscl, LimiterKind::VanLeer) => with_flux::<D, K, E, _>(
            case,
            eos,
            walls,
            HllcFlux::<VanLeer>::new(sc.surface_lambda),
        ),
    }
}

fn with_flux<const D: usize, K: Kernel, E: EquationOfState, F: NumericalFlux<D>>(
    case: &Case,
    eos: E,
    walls: Walls<D>,
    flux: F,
) -> Box<dyn Engine<D>> {
    let s = &case.spec;
    let kernel = SmoothingKernel::<K, D>::new(s.resolution.h_over_dx * s.resolution.dx);
    let body = Physics {
        gravity: s.gravity.as_ref().map(|g| vector(&g.g)),
        viscosity: s.viscosity.as_ref().map(|v| Viscosity { nu: v.nu }),
    };
    let clamp = s.scheme.renormalisation_clamp;
    if s.scheme.renormalisation {
        engine(FluidScheme::<K, E, F, Symmetric<D>, D>::new(
            kernel, eos, flux, clamp, body, walls,
        ))
    } else {
        engine(FluidScheme::<K, E, F, Plain<D>, D>::new(
            kernel, eos, flux, clamp, body, walls,
        ))
    }
}

/// C of the geometric step rule: the lattice value for the case's kernel, h/Δx and dimension
/// (docs/theory.md §2.6, (9.5)).
fn geometric_constant<const D: usize>(s: &CaseSpec) -> f64 {
    let h_over_dx = s.resolution.h_over_dx;
    match s.kernel.kind {
        KernelKind::WendlandC2 => lattice_geometric_constant::<WendlandC2, D>(h_over_dx),
        KernelKind::WendlandC4 => lattice_geometric_constant::<WendlandC4, D>(h_over_dx),
        KernelKind::CubicSpline => lattice_geometric_constant::<CubicSpline, D>(h_over_dx),
    }
}

/// Initial state of one particle before the EOS closes it.
struct Seed<const D: usize> {
    density: Option<f64>,
    pressure: Option<f64>,
    velocity: Vector<D>,
}

/// √(|g| H), H the height of the `[[fluid]]` blocks along g (0 without gravity): the speed of
/// the flows gravity drives, the velocity scale of the γ flux's residual dissipation when the
/// fluid is still at rest.
fn gravity_wave_speed(case: &Case) -> f64 {
    let s = &case.spec;
    let Some(g) = s.gravity.as_ref().map(|g| &g.g) else {
        return 0.0;
    };
    let norm = g.iter().map(|x| x * x).sum::<f64>().sqrt();
    if norm == 0.0 {
        return 0.0;
    }
    let d = s.dimension;
    let heights = s.fluid.iter().flat_map(|f| {
        f.corners(d)
            .map(|x| (0..d).map(|a| x[a] * g[a] / norm).sum::<f64>())
    });
    let (lo, hi) = heights.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), h| {
        (lo.min(h), hi.max(h))
    });
    if hi > lo {
        (norm * (hi - lo)).sqrt()
    } else {
        0.0
    }
}

/// Fills every `[[fluid]]` block on its lattice (cell-centred, spacing as close to Δx as the
/// block allows) and sets the initial fields; then lays the `[[wall]]` particles after them.
fn fill<const D: usize, E: EquationOfState>(
    case: &Case,
    eos: &E,
) -> Result<(Particles<D>, Walls<D>), CaseError> {
    let s = &case.spec;
    let mut particles = Particles::<D>::default();
    for (b, block) in s.fluid.iter().enumerate() {
        let lo = vector::<D>(&block.min);
        let len = vector::<D>(&block.max) - lo;
        let counts: [usize; D] =
            std::array::from_fn(|a| (len[a] / s.resolution.dx).round() as usize);
        let spacing = Vector::<D>::from_fn(|a, _| len[a] / counts[a] as f64);
        let omega: f64 = spacing.iter().product();
        let total: usize = counts.iter().product();
        let positions: Vec<Vector<D>> = (0..total)
            .into_par_iter()
            .map(|flat| {
                let mut k = flat;
                Vector::<D>::from_fn(|a, _| {
                    let i = k % counts[a];
                    k /= counts[a];
                    lo[a] + (i as f64 + 0.5) * spacing[a]
                })
            })
            .collect();
        let states: Vec<Result<(f64, Vector<D>), String>> = positions
            .par_iter()
            .map(|x| {
                let seed = initial_fields(case, eos, block, x)?;
                let rho = match (seed.density, seed.pressure) {
                    (Some(r), _) => r,
                    (None, Some(p)) => eos.density(p).ok_or_else(|| {
                        format!("the initial pressure {p} at {:?} has no density under the EOS; raise the pressure or the EOS background", x.as_slice())
                    })?,
                    (None, None) => eos.reference_density(),
                };
                Ok((rho, seed.velocity))
            })
            .collect();
        for (x, st) in positions.into_iter().zip(states) {
            let (rho, v) = st.map_err(|message| CaseError {
                file: case.source.clone(),
                line: locate::line_of_key(&case.text, &format!("fluid.{b}")),
                key: Some(format!("fluid.{b}")),
                message,
            })?;
            particles.push(x, v, rho, omega, ParticleKind::Fluid);
        }
    }
    if let Some(input) = &case.particles {
        add_given(case, eos, input, &mut particles)?;
    }
    if particles.is_empty() {
        return Err(CaseError {
            file: case.source.clone(),
            line: None,
            key: Some("fluid".to_string()),
            message: "the case has no particles; add a [[fluid]] block (or give particle arrays)"
                .to_string(),
        });
    }
    if s.wall.is_empty() {
        return Ok((particles, Walls::none()));
    }
    // Deep enough that a fluid particle on the wall has a full kernel support behind it.
    let reach = 2.0 * s.resolution.h_over_dx;
    let layers = (reach - 1e-9).ceil() as usize;
    let fluid = particles.len();
    let centroid = particles.x.iter().sum::<Vector<D>>() / fluid as f64;
    let support = reach * s.resolution.dx;
    let mirrors = s
        .wall
        .iter()
        .flat_map(|wall| mirror_planes::<D>(wall, support, &centroid))
        .collect();
    let p_floor = eos.pressure(eos.reference_density()).min(0.0);
    let mut walls = Walls::new(fluid, Vec::new(), Vec::new(), p_floor, mirrors);
    let periodic: [bool; D] =
        std::array::from_fn(|a| s.domain.periodic.as_ref().is_some_and(|p| p[a]));
    walls.surfaces = s
        .wall
        .iter()
        .flat_map(|wall| surface_planes::<D>(wall, support, &centroid))
        .collect();
    walls.blocks = s
        .wall
        .iter()
        .filter_map(|wall| match wall {
            WallSpec::Block { min, max, .. } => Some(Block {
                lo: Vector::<D>::from_column_slice(&min[..D]),
                hi: Vector::<D>::from_column_slice(&max[..D]),
                solid: periodic.map(|p| !p),
            }),
            _ => None,
        })
        .collect();
    walls.reach = support;
    for wall in &s.wall {
        for w in wall_particles::<D>(wall, s.resolution.dx, layers, periodic) {
            let zero = Vector::<D>::zeros();
            particles.push(
                w.x,
                zero,
                eos.reference_density(),
                w.omega,
                ParticleKind::Wall,
            );
            walls.normal.push(w.normal);
            walls.slip.push(w.slip);
        }
    }
    Ok((particles, walls))
}

/// Appends caller-given particles (already checked by `Case::with_particles`).
fn add_given<const D: usize, E: EquationOfState>(
    case: &Case,
    eos: &E,
    input: &ParticleInput,
    particles: &mut Particles<D>,
) -> Result<(), CaseError> {
    let omega0 = case.spec.resolution.dx.powi(D as i32);
    for (i, x) in input.positions.chunks_exact(D).enumerate() {
        let v = input
            .velocity
            .as_ref()
            .map(|v| vector::<D>(&v[i * D..(i + 1) * D]))
            .unwrap_or_else(Vector::<D>::zeros);
        let rho = match (&input.density, &input.pressure) {
            (Some(r), _) => r[i],
            (None, Some(p)) => eos.density(p[i]).ok_or_else(|| CaseError {
                file: case.source.clone(),
                line: None,
                key: Some("pressure".to_string()),
                message: format!(
                    "entry {i}: the pressure {} has no density under the EOS",
                    p[i]
                ),
            })?,
            (None, None) => eos.reference_density(),
        };
        let omega = input.volume.as_ref().map_or(omega0, |w| w[i]);
        particles.push(vector(x), v, rho, omega, ParticleKind::Fluid);
    }
    Ok(())
}

fn initial_fields<const D: usize, E: EquationOfState>(
    case: &Case,
    eos: &E,
    block: &FluidSpec,
    x: &Vector<D>,
) -> Result<Seed<D>, String> {
    let mut seed = Seed {
        density: block.density,
        pressure: block.pressure,
        velocity: block
            .velocity
            .as_deref()
            .map(vector)
            .unwrap_or_else(Vector::<D>::zeros),
    };
    match &block.profile {
        Some(ProfileSpec::Hydrostatic { surface }) => {
            let g = vector::<D>(&case.spec.gravity.as_ref().expect("validated").g);
            let up = -g / g.norm();
            let depth = (surface - x.dot(&up)).max(0.0);
            seed.density = Some(hydrostatic_density(eos, g.norm(), depth).ok_or_else(|| {
                format!("no density balances the hydrostatic pressure at depth {depth}")
            })?);
            seed.pressure = None;
        }
        Some(ProfileSpec::RotatingPatch {
            omega,
            side,
            centre,
        }) => {
            let c = centre
                .as_deref()
                .map(vector::<D>)
                .unwrap_or_else(Vector::<D>::zeros);
            let r = x - c;
            seed.velocity[0] = omega * r[1];
            seed.velocity[1] = -omega * r[0];
            seed.pressure = Some(
                eos.pressure(eos.reference_density())
                    + rotating_patch_pressure(r[0], r[1], *omega, *side, eos.reference_density()),
            );
            seed.density = None;
        }
        Some(ProfileSpec::TaylorGreen { speed, length }) => {
            let rho0 = eos.reference_density();
            let (v, p) = taylor_green(x[0], x[1], *speed, *length, rho0);
            (seed.velocity[0], seed.velocity[1]) = (v[0], v[1]);
            seed.pressure = Some(eos.pressure(rho0) + p);
            seed.density = None;
        }
        None => {}
    }
    for region in &block.region {
        let inside = (0..D).all(|a| x[a] >= region.min[a] && x[a] < region.max[a]);
        if inside {
            if region.density.is_some() || region.pressure.is_some() {
                seed.density = region.density;
                seed.pressure = region.pressure;
            }
            if let Some(v) = &region.velocity {
                seed.velocity = vector(v);
            }
        }
    }
    Ok(seed)
}

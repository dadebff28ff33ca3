//! From a validated case to a running simulation: lattice filling, initial fields, and the
//! one-time choice of the monomorphised scheme (dimension × EOS × kernel × flux × gradient).

use super::profiles::{hydrostatic_density, rotating_patch_pressure, taylor_green};
use super::spec::{
    CaseSpec, EosSpec, FluidSpec, FluxKind, GammaVariantKind, GeometricConstantKind,
    IntegratorKind, KernelKind, LimiterKind, MaterialSpec, ProfileSpec, ReconstructionKind,
    ShiftInterfaceKind, ShiftWeightKind, StepRuleKind, TransportKind, TransportedKind,
};
use super::wall_lattice::{mirror_planes, solid_block, surface_planes, wall_particles};
use super::{Case, CaseError, ParticleInput, locate};
use crate::boundary::walls::Walls;
use crate::flux::{
    FirstOrder, GammaFlux, GammaVariant, HllcFlux, Minmod, NumericalFlux, Transported, VanLeer,
};
use crate::operators::kernel::{
    AnyKernel, CubicSpline, Kernel, SmoothingKernel, WendlandC2, WendlandC4,
    lattice_geometric_constant,
};
use crate::operators::renormalisation::Symmetric;
use crate::operators::renormalisation::lattice_surface_lambdas;
use crate::particles::{ParticleKind, Particles};
use crate::physics::eos::{Eos, IdealGas, Linear, Tait};
use crate::physics::mixture::{Material, Mixture};
use crate::physics::viscosity::Viscosity;
use crate::scheme::{FluidScheme, Physics};
use crate::time::integrators::Integrator;
use crate::time::simulation::{Engine, Simulation, engine};
use crate::time::step_size::{StepRule, TimeStepControl};
use crate::transport::{
    Eulerian, InterfaceShift, Lagrangian, ParticleVolume, ShiftWeight, Shifting, TransportVelocity,
    UniformVolume, Xsph,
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
    let s = &case.spec;
    match (&s.eos, s.material.as_slice()) {
        (Some(eos), _) | (None, [MaterialSpec { eos, .. }]) => match *eos {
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
        },
        (None, [first, second]) => with_eos::<D, _>(
            case,
            Mixture {
                first: law(&first.eos),
                second: law(&second.eos),
            },
            threads,
        ),
        _ => unreachable!("validated: [eos] or one or two [[material]] tables"),
    }
}

/// The law of a material of a two-fluid case, chosen at run time.
fn law(spec: &EosSpec) -> Eos {
    match *spec {
        EosSpec::Tait {
            rho0,
            c0,
            gamma,
            background_pressure,
        } => Eos::Tait(Tait::new(rho0, c0, gamma, background_pressure)),
        EosSpec::Linear { rho0, c0, p0 } => Eos::Linear(Linear::new(rho0, c0, p0)),
        EosSpec::IdealGas { rho0, p0, gamma } => Eos::IdealGas(IdealGas::new(rho0, p0, gamma)),
    }
}

fn with_eos<const D: usize, E: Material>(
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
    let h = s.resolution.h_over_dx * s.resolution.dx;
    let (kernel, transport) = match s.kernel.kind {
        KernelKind::WendlandC2 => (
            AnyKernel::WendlandC2(SmoothingKernel::new(h)),
            transport::<D, WendlandC2>(case),
        ),
        KernelKind::WendlandC4 => (
            AnyKernel::WendlandC4(SmoothingKernel::new(h)),
            transport::<D, WendlandC4>(case),
        ),
        KernelKind::CubicSpline => (
            AnyKernel::CubicSpline(SmoothingKernel::new(h)),
            transport::<D, CubicSpline>(case),
        ),
    };
    let engine = with_scheme::<D, E>(case, eos, walls, kernel);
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
        interface: match sc.shift_interface {
            ShiftInterfaceKind::Free => InterfaceShift::Free,
            ShiftInterfaceKind::Lagrangian => InterfaceShift::Lagrangian,
        },
    }
}

/// The transport velocity of the case (the free-surface thresholds of shifting depend on the
/// kernel).
fn transport<const D: usize, K: Kernel>(case: &Case) -> Box<dyn TransportVelocity<D>> {
    let sc = &case.spec.scheme;
    match sc.transport {
        TransportKind::Lagrangian => Box::new(Lagrangian),
        TransportKind::Eulerian => Box::new(Eulerian),
        TransportKind::Xsph => Box::new(Xsph {
            epsilon: sc.xsph_epsilon,
        }),
        TransportKind::Shifting => match sc.shift_weight {
            ShiftWeightKind::Volume => Box::new(shifting::<D, K, _>(case, ParticleVolume)),
            ShiftWeightKind::Uniform => Box::new(shifting::<D, K, _>(case, UniformVolume)),
        },
    }
}

/// The flux of the case, with its parameters (one arm per flux and limiter).
fn with_scheme<const D: usize, E: Material>(
    case: &Case,
    eos: E,
    walls: Walls<D>,
    kernel: AnyKernel<D>,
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
            LimiterKind::Minmod => with_flux::<D, E, _>(
                case,
                eos,
                walls,
                kernel,
                GammaFlux::<Minmod>::new(gamma, alpha, variant, transported, lambda)
                    .with_residual_dissipation(sc.beta, floor),
            ),
            LimiterKind::VanLeer => with_flux::<D, E, _>(
                case,
                eos,
                walls,
                kernel,
                GammaFlux::<VanLeer>::new(gamma, alpha, variant, transported, lambda)
                    .with_residual_dissipation(sc.beta, floor),
            ),
        };
    }
    match (sc.reconstruction, sc.limiter) {
        (ReconstructionKind::FirstOrder, _) => with_flux::<D, E, _>(
            case,
            eos,
            walls,
            kernel,
            HllcFlux::<FirstOrder>::new(sc.surface_lambda).with_low_mach(sc.low_mach),
        ),
        (ReconstructionKind::Muscl, LimiterKind::Minmod) => with_flux::<D, E, _>(
            case,
            eos,
            walls,
            kernel,
            HllcFlux::<Minmod>::new(sc.surface_lambda).with_low_mach(sc.low_mach),
        ),
        (ReconstructionKind::Muscl, LimiterKind::VanLeer) => with_flux::<D, E, _>(
            case,
            eos,
            walls,
            kernel,
            HllcFlux::<VanLeer>::new(sc.surface_lambda).with_low_mach(sc.low_mach),
        ),
    }
}

fn with_flux<const D: usize, E: Material, F: NumericalFlux<D>>(
    case: &Case,
    eos: E,
    walls: Walls<D>,
    kernel: AnyKernel<D>,
    flux: F,
) -> Box<dyn Engine<D>> {
    let s = &case.spec;
    let body = Physics {
        gravity: s.gravity.as_ref().map(|g| vector(&g.g)),
        viscosity: viscosity(s),
    };
    // Without renormalisation B_i = I for every particle: the symmetric pair gradient with the
    // identity-fallback clamp raised past every λ_min, ½(I + I)∇W_ij = ∇W_ij to the bit. One
    // compiled pair gradient instead of two halves the schemes in the build.
    let clamp = if s.scheme.renormalisation {
        s.scheme.renormalisation_clamp
    } else {
        f64::INFINITY
    };
    engine(
        FluidScheme::<E, F, Symmetric<D>, D>::new(kernel, eos, flux, clamp, body, walls)
            .with_volume_relaxation(s.scheme.volume_relaxation),
    )
}

/// The viscosity of `[viscosity]`, or the materials' (ν of an inviscid material 0); none for
/// an inviscid case.
fn viscosity(s: &CaseSpec) -> Option<Viscosity> {
    if let Some(v) = &s.viscosity {
        return Some(Viscosity { nu: [v.nu; 2] });
    }
    let nu = |k: usize| s.material.get(k).and_then(|m| m.nu);
    match (nu(0), nu(1)) {
        (None, None) => None,
        (a, b) => Some(Viscosity {
            nu: [a.unwrap_or(0.0), b.unwrap_or(0.0)],
        }),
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
fn fill<const D: usize, E: Material>(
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
        let states: Vec<Result<(f64, Vector<D>, f64), String>> = positions
            .par_iter()
            .map(|x| {
                let y = mass_fraction::<D, E>(case, block, x)?;
                let seed = initial_fields(case, eos, block, x, y)?;
                let rho = match (seed.density, seed.pressure) {
                    (Some(r), _) => r,
                    (None, Some(p)) => eos.density_at(p, y).ok_or_else(|| {
                        format!("the initial pressure {p} at {:?} has no density under the EOS; raise the pressure or the EOS background", x.as_slice())
                    })?,
                    (None, None) => eos.rest_density(y),
                };
                Ok((rho, seed.velocity, y))
            })
            .collect();
        for (x, st) in positions.into_iter().zip(states) {
            let (rho, v, y) = st.map_err(|message| CaseError {
                file: case.source.clone(),
                line: locate::line_of_key(&case.text, &format!("fluid.{b}")),
                key: Some(format!("fluid.{b}")),
                message,
            })?;
            particles.push(x, v, rho, omega, ParticleKind::Fluid);
            if E::MIXTURE {
                particles.y.push(y);
            }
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
        particles.shrink_to_fit();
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
    let p_floor = eos.pressure_floor();
    let mut walls = Walls::new(fluid, Vec::new(), Vec::new(), p_floor, mirrors);
    let periodic: [bool; D] =
        std::array::from_fn(|a| s.domain.periodic.as_ref().is_some_and(|p| p[a]));
    walls.surfaces = s
        .wall
        .iter()
        .flat_map(|wall| surface_planes::<D>(wall, support, &centroid))
        .collect();
    walls.reach = support;
    for wall in &s.wall {
        let block = solid_block::<D>(
            wall,
            &s.wall,
            (&s.domain.min, &s.domain.max),
            s.resolution.dx,
            periodic,
        );
        for w in wall_particles::<D>(wall, s.resolution.dx, layers, block.as_ref()) {
            let zero = Vector::<D>::zeros();
            // A wall's density and Y are extrapolated from the fluid at every stage.
            particles.push(
                w.x,
                zero,
                eos.rest_density(1.0),
                w.omega,
                ParticleKind::Wall,
            );
            if E::MIXTURE {
                particles.y.push(1.0);
            }
            walls.normal.push(w.normal);
            walls.slip.push(w.slip);
        }
        walls.blocks.extend(block);
    }
    particles.shrink_to_fit();
    Ok((particles, walls))
}

/// Appends caller-given particles (already checked by `Case::with_particles`).
fn add_given<const D: usize, E: Material>(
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
            (None, Some(p)) => eos.density_at(p[i], 1.0).ok_or_else(|| CaseError {
                file: case.source.clone(),
                line: None,
                key: Some("pressure".to_string()),
                message: format!(
                    "entry {i}: the pressure {} has no density under the EOS",
                    p[i]
                ),
            })?,
            (None, None) => eos.rest_density(1.0),
        };
        let omega = input.volume.as_ref().map_or(omega0, |w| w[i]);
        particles.push(vector(x), v, rho, omega, ParticleKind::Fluid);
    }
    Ok(())
}

/// Y of the particle at `x` of `block`: 1 in the first `[[material]]`, 0 in the second
/// (unused for one fluid); an error where no block or region names a material there.
fn mass_fraction<const D: usize, E: Material>(
    case: &Case,
    block: &FluidSpec,
    x: &Vector<D>,
) -> Result<f64, String> {
    if !E::MIXTURE {
        return Ok(1.0);
    }
    match case.spec.material_at(block, x.as_slice()) {
        Some(0) => Ok(1.0),
        Some(_) => Ok(0.0),
        None => Err(format!(
            "the particle at {:?} has no material: give the block material = \"...\" or cover it with a [[fluid.region]] that names one",
            x.as_slice()
        )),
    }
}

fn initial_fields<const D: usize, E: Material>(
    case: &Case,
    eos: &E,
    block: &FluidSpec,
    x: &Vector<D>,
    y: f64,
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
            let balanced = if E::MIXTURE {
                layered_density(case, eos, block, x, *surface, g)
            } else {
                hydrostatic_density(eos, y, eos.rest_density(y), g.norm() * depth)
            };
            seed.density = Some(balanced.ok_or_else(|| {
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
            let rho0 = eos.rest_density(y);
            seed.pressure = Some(
                eos.state(rho0, y).p + rotating_patch_pressure(r[0], r[1], *omega, *side, rho0),
            );
            seed.density = None;
        }
        Some(ProfileSpec::TaylorGreen { speed, length }) => {
            let rho0 = eos.rest_density(y);
            let (v, p) = taylor_green(x[0], x[1], *speed, *length, rho0);
            (seed.velocity[0], seed.velocity[1]) = (v[0], v[1]);
            seed.pressure = Some(eos.state(rho0, y).p + p);
            seed.density = None;
        }
        None => {}
    }
    for region in &block.region {
        if region.contains(x.as_slice()) {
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

/// The density at `x` in exact hydrostatic balance under a free surface at height `surface`
/// through the layers of the two fluids above it (`block`'s materials along the vertical):
/// within each layer Φ_k(ρ) + |g| z is constant, and the pressure is continuous where the
/// layers meet (found to 10⁻⁹ Δx by bisection between samples Δx/8 apart).
fn layered_density<const D: usize, E: Material>(
    case: &Case,
    eos: &E,
    block: &FluidSpec,
    x: &Vector<D>,
    surface: f64,
    g: Vector<D>,
) -> Option<f64> {
    let up = -g / g.norm();
    let height = x.dot(&up);
    let fraction_at = |z: f64| {
        let point = x + up * (z - height);
        match case.spec.material_at(block, point.as_slice()) {
            Some(0) => 1.0,
            _ => 0.0,
        }
    };
    let step = case.spec.resolution.dx / 8.0;
    // Above the block nothing changes along the vertical: the samples start at its top, so
    // that a surface far above costs one layer, not (surface − top)/step samples.
    let block_top: f64 = (0..D)
        .map(|a| (block.min[a] * up[a]).max(block.max[a] * up[a]))
        .sum();
    let mut top = surface.max(height);
    let mut y = fraction_at(top - 1e-12 * step.max(1.0));
    let mut p = eos.state(eos.rest_density(y), y).p;
    while top > height {
        // The bottom of this layer: the next sample of another fluid, refined.
        let mut bottom = (top - step).min(block_top).max(height);
        while bottom > height && fraction_at(bottom) == y {
            bottom = (bottom - step).max(height);
        }
        let next = fraction_at(bottom);
        if next != y {
            let (mut hi, mut lo) = (bottom + step, bottom);
            while hi - lo > 1e-9 * step {
                let mid = 0.5 * (hi + lo);
                if fraction_at(mid) == y {
                    hi = mid;
                } else {
                    lo = mid;
                }
            }
            bottom = lo.max(height);
        }
        let rho_top = eos.density_at(p, y)?;
        let rho = hydrostatic_density(eos, y, rho_top, g.norm() * (top - bottom))?;
        if bottom <= height && next == y {
            return Some(rho);
        }
        p = eos.state(rho, y).p;
        if bottom <= height {
            // The particle sits on the interface, in the other fluid.
            return eos.density_at(p, next);
        }
        (top, y) = (bottom, next);
    }
    eos.density_at(p, y)
}

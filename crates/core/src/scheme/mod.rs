//! The SPH-ALE right-hand side (docs/theory.md §1.4–1.6, fluxes §4–5): one generic pass structure,
//! monomorphised once per run over equation of state, flux and pair gradient (the kernel is
//! chosen where the neighbour rows are filled, crate::operators::kernel::AnyKernel).
//!
//! Stage flow: neighbours with kernel values → EOS → wall states → E_i, B_i, the slopes and the
//! shifting sum in one pass → v0 → the pair fluxes, summed into each particle's rates as they
//! are computed.
//! With an antisymmetric pair gradient a pair's flux is computed once, from its lower-index
//! particle, and the other member takes its negative, so mass and momentum are conserved to
//! round-off; otherwise each particle computes the fluxes of its own row.

pub mod fields;

use crate::boundary::sensors::WallLoad;
use crate::boundary::walls::{Walls, own_fluid_pressure, wall_gradient};
use crate::flux::{NumericalFlux, PairFlux};
use crate::operators::kernel::AnyKernel;
use crate::operators::renormalisation::{PairGradient, clamped_inverse, symmetric_eigen};
use crate::particles::neighbours::{CHUNK, NeighbourList, PairSlots};
use crate::physics::mixture::Material;
use crate::physics::viscosity::Viscosity;
use crate::scheme::fields::Fields;
use crate::time::integrators::{Rates, State};
use crate::transport::{ShiftSum, TransportInput, TransportVelocity};
use crate::{Domain, Matrix, Vector};
use rayon::prelude::*;
use std::marker::PhantomData;

/// Per-stage extremes that set the time step.
#[derive(Clone, Copy, Debug, Default)]
pub struct StageInfo {
    /// The geometric constant C = h max_i Σ_j ω_j |∇W_ij| measured on this stage's particles
    /// (docs/theory.md (2.8), used in (9.5)), where the step rule reads it: a square root per
    /// pair that no other rule or stage needs.
    pub c_geom: Option<f64>,
    /// The speed of the flux's explicit dissipation that the step must resolve (βU of the γ
    /// flux's velocity-residual term; 0 for the other fluxes, docs/theory.md §9.3).
    pub dissipation_speed: f64,
    /// Positivity limit Δt_ρ = min_i m_i / (mass outflow rate of i) of this stage
    /// (docs/theory.md (5.8)).
    pub dt_rho: f64,
    /// Largest sound speed max_i c_i (docs/theory.md §9.2).
    pub c_max: f64,
    /// Largest relative speed max_i |v_i − v0_i|.
    pub w_max: f64,
    /// Largest compression rate of a fluid particle's volume, max_i −(D^R·v)_i (≥ 0), of this
    /// stage: the step may at most halve a volume, Δt ≤ 1/(2 × this) (docs/theory.md (5.8b)).
    pub compression: f64,
}

/// Scratch storage kept from stage to stage, so that its arrays keep their capacity: once the
/// first stages have sized them, a stage of dummy-wall cases allocates only the walls'
/// extrapolated states; mirror walls also collect their ghosts anew.
#[derive(Debug, Default)]
pub struct Workspace<const D: usize> {
    /// Neighbours (with kernel values) of the last evaluated stage.
    pub neighbours: NeighbourList<D>,
    /// Derived per-particle fields of the last stage.
    pub fields: Fields<D>,
    /// The weights ω of the last stage (for the wall loads, recomputed on demand).
    omega: Vec<f64>,
    /// With an antisymmetric pair gradient: each fluid–fluid pair's exchange, computed once
    /// from its lower-index particle (the other member takes its negative).
    exchange: PairSlots<(PairFlux<D>, f64)>,
    /// With viscosity: each fluid particle's normalisation κ of the viscous operator.
    viscous_norm: Vec<f64>,
    /// With mirror walls: this stage's walls (dummies and ghosts) and the state with the
    /// ghosts appended (crate::boundary::mirror).
    walls: Walls<D>,
    extended: State<D>,
}

/// Physics a case switches on beyond the inviscid fluid; each is applied once per particle or
/// in its own pass, so an absent term costs nothing per pair.
#[derive(Clone, Copy, Debug, Default)]
pub struct Physics<const D: usize> {
    /// Gravity g, if any.
    pub gravity: Option<Vector<D>>,
    /// Laminar viscosity, if any.
    pub viscosity: Option<Viscosity>,
}

/// The fluid right-hand side for material `E` (one equation of state, or two
/// fluids in pressure equilibrium, crate::physics::mixture), flux `F` and pair gradient `A`.
pub struct FluidScheme<E, F, A, const D: usize> {
    /// Kernel bound to h.
    pub kernel: AnyKernel<D>,
    /// Equation of state (or the two of a mixture).
    pub eos: E,
    /// Numerical flux.
    pub flux: F,
    /// B_i falls back to the identity below this λ_min (docs/theory.md (2.6)).
    pub lambda_clamp: f64,
    /// Body forces.
    pub body: Physics<D>,
    /// Solid-wall particles (none for most periodic or free-surface cases).
    pub walls: Walls<D>,
    /// 1/τ of the volumes' relaxation towards a kernel sum of one, 0 for none
    /// ([`FluidScheme::with_volume_relaxation`]).
    pub volume_relaxation: f64,
    _gradient: PhantomData<A>,
}

/// v_j − v_i as particle i's side of a two-fluid contact sees it (docs/theory.md §13.2): along
/// the pair the contact moves at the acoustic u* = (Z_i u_i + Z_j u_j)/(Z_i + Z_j) and i's fluid
/// spans half the gap, so the normal jump i's gradient reads is 2(u* − u_i) = 2Z_j/(Z_i + Z_j)
/// (u_j − u_i): the same for equal impedances, about 0 in water facing air (air does not
/// compress water) and twice the jump in the air. The tangential part is kept.
#[inline(always)]
fn contact_jump<const D: usize>(dv: Vector<D>, rij: &Vector<D>, zi: f64, zj: f64) -> Vector<D> {
    let r2 = rij.norm_squared();
    if r2 == 0.0 {
        return dv;
    }
    let normal = dv.dot(rij) / r2;
    dv + rij * (normal * (2.0 * zj / (zi + zj) - 1.0))
}

/// The density step from i to an other-fluid neighbour j along i's own fluid's hydrostatic
/// profile, (ρ_i/c_i²) g·(x_j − x_i), which replaces ρ_j − ρ_i in i's density slope
/// (docs/theory.md §13.3). With the jump itself, a water particle two rows below the air took
/// a slope some thousand times the hydrostatic one; the limiter then carried it to its water
/// neighbour's own density at their midpoint, and the two rows under the interface of a tank
/// at rest were pushed apart from the first step.
#[inline(always)]
fn own_fluid_step<const D: usize>(rhoi: f64, ci: f64, rij: &Vector<D>, g: &Vector<D>) -> f64 {
    -rhoi / (ci * ci) * g.dot(rij)
}

/// The pressure part of the same contact's motion, 2γ(p_i − p_j − ρ̄ g·r_ij)/(Z_i + Z_j) along
/// n_ij = −r_ij/r (docs/theory.md (13.6)): i expands when its pressure exceeds the contact's
/// beyond the pair's hydrostatic step, so that a drop that broke off compressed relaxes to the
/// air's pressure. `weight` is the flux's γ: for equal impedances this is the γ term's own
/// velocity, moved from the mass flux into the volume rate.
#[inline(always)]
fn contact_relaxation<const D: usize>(
    rij: &Vector<D>,
    (pi, pj): (f64, f64),
    (rhoi, rhoj): (f64, f64),
    (zi, zj): (f64, f64),
    g: &Vector<D>,
    weight: f64,
) -> Vector<D> {
    let r = rij.norm();
    if r == 0.0 {
        return Vector::<D>::zeros();
    }
    let excess = pi - pj - 0.5 * (rhoi + rhoj) * g.dot(rij);
    rij * (-2.0 * weight * excess / ((zi + zj) * r))
}

/// What `gradients::<false>` takes for the shifting sum's parameters, which it never reads.
const NO_SHIFT: ShiftSum = ShiftSum {
    inverse_w_reference: 1.0,
    r: 0.0,
    exponent: 4,
    volume: (0.0, 0.0),
};

impl<E, F, A, const D: usize> FluidScheme<E, F, A, D>
where
    E: Material,
    F: NumericalFlux<D>,
    A: PairGradient<D>,
{
    /// Assembles the scheme.
    pub fn new(
        kernel: AnyKernel<D>,
        eos: E,
        flux: F,
        lambda_clamp: f64,
        body: Physics<D>,
        walls: Walls<D>,
    ) -> Self {
        Self {
            kernel,
            eos,
            flux,
            lambda_clamp,
            body,
            walls,
            volume_relaxation: 0.0,
            _gradient: PhantomData,
        }
    }

    /// The same, with each fluid particle's volume relaxed at the rate 1/`tau` towards the
    /// one that makes its kernel sum S_i = Σ_j ω_j W_ij one, dω_i/dt ∋ −ω_i (S_i − 1)/τ
    /// (docs/theory.md §1.7). The volume equation's own error lets S drift from one over long
    /// runs, and the conservative pair gradient then feels p ∇S, a force of the order of the
    /// absolute pressure; the masses are untouched. Only for fluid that fills its container:
    /// next to a free surface S < 1 is the kernel's truncation, not an error.
    pub fn with_volume_relaxation(self, tau: Option<f64>) -> Self {
        Self {
            volume_relaxation: tau.map_or(0.0, |t| 1.0 / t),
            ..self
        }
    }

    /// Evaluates L(state) into `rates`. `dt_rule` picks the step size from the stage's
    /// extremes before the fluxes are computed (the γ terms need it, docs/theory.md §1.6); the
    /// chosen Δt is returned with them; it reads [`StageInfo::c_geom`] only if `measure_c`.
    /// `scratch` is the flux's own per-particle data.
    #[allow(clippy::too_many_arguments)]
    pub fn evaluate(
        &self,
        state: &State<D>,
        domain: &Domain<D>,
        transport: &dyn TransportVelocity<D>,
        ws: &mut Workspace<D>,
        scratch: &mut F::Scratch,
        rates: &mut Rates<D>,
        measure_c: bool,
        dt_rule: &mut dyn FnMut(&StageInfo) -> f64,
    ) -> (StageInfo, f64) {
        if self.walls.mirrors.is_empty() {
            return self.evaluate_with(
                state,
                &self.walls,
                domain,
                transport,
                ws,
                scratch,
                rates,
                measure_c,
                dt_rule,
            );
        }
        // The ghosts are wall particles of this stage only: appended, evaluated, dropped.
        let mut walls = std::mem::take(&mut ws.walls);
        let mut extended = std::mem::take(&mut ws.extended);
        walls.with_ghosts(&self.walls, state, self.kernel.support(), &mut extended);
        let out = self.evaluate_with(
            &extended, &walls, domain, transport, ws, scratch, rates, measure_c, dt_rule,
        );
        rates.resize(state.len(), E::MIXTURE);
        (ws.walls, ws.extended) = (walls, extended);
        out
    }

    /// The loads the fluid–wall pairs of the last evaluated stage put on the walls
    /// (crate::boundary::sensors); `x` holds the particle positions (walls do not move). Empty before
    /// the first evaluation.
    pub fn wall_loads(&self, x: &[Vector<D>], ws: &Workspace<D>) -> Vec<WallLoad<D>> {
        // With mirror walls the ghosts exist only in the stage's own copy of the state.
        let (walls, x) = if self.walls.mirrors.is_empty() {
            (&self.walls, x)
        } else {
            (&ws.walls, &ws.extended.x[..])
        };
        let (nl, f) = (&ws.neighbours, &ws.fields);
        if nl.len() != ws.omega.len() || nl.len() > x.len() {
            return Vec::new();
        }
        let fluid = walls.fluid(nl.len());
        (0..fluid)
            .flat_map(|i| {
                nl.wall_neighbours(i).iter().map(move |nb| {
                    let w = nb.j as usize;
                    let (flux, _) = self.wall_exchange(&ws.omega, walls, f, i, w, &nb.grad());
                    WallLoad {
                        at: x[w] + nb.rij * 0.5,
                        normal: walls.normal[w - walls.first],
                        // The fluid particle loses this momentum to the wall.
                        force: flux.momentum,
                    }
                })
            })
            .collect()
    }

    #[allow(clippy::too_many_arguments)]
    fn evaluate_with(
        &self,
        state: &State<D>,
        walls: &Walls<D>,
        domain: &Domain<D>,
        transport: &dyn TransportVelocity<D>,
        ws: &mut Workspace<D>,
        scratch: &mut F::Scratch,
        rates: &mut Rates<D>,
        measure_c: bool,
        dt_rule: &mut dyn FnMut(&StageInfo) -> f64,
    ) -> (StageInfo, f64) {
        let n = state.len();
        let fluid = walls.fluid(n);
        let support = self.kernel.support();
        crate::with_kernel!(&self.kernel, k => ws.neighbours.build(&state.x, domain, support, fluid, |r| {
            (k.value(r), k.gradient_over_r(r))
        }));
        ws.omega.clone_from(&state.omega);
        let viscous = self.body.viscosity.is_some();
        ws.fields.resize(n, F::NEEDS_GRADIENTS, E::MIXTURE, viscous);
        self.equation_of_state(state, fluid, &mut ws.fields);
        walls.extrapolate(&self.eos, &ws.neighbours, self.body.gravity, &mut ws.fields);
        if let (true, Some(viscosity)) = (E::MIXTURE, &self.body.viscosity) {
            // The mixture's μ, walls included (their row sums read it like the fluid's).
            let f = &mut ws.fields;
            let (rho, y) = (&f.rho, &f.y);
            f.mu.par_iter_mut().enumerate().for_each(|(i, mu)| {
                *mu = self.eos.dynamic_viscosity(rho[i], y[i], viscosity.nu);
            });
        }
        // Always: λ_min and normals also drive surface-aware transport and MUSCL fallbacks.
        // With or without the transport model's sum: chosen here, not per pair.
        let c_geom = match transport.pair_sum() {
            Some(s) => self.gradients::<true>(state, ws, 0..n, fluid, false, measure_c, s),
            None => self.gradients::<false>(state, ws, 0..n, fluid, false, measure_c, NO_SHIFT),
        };
        if walls.has_ghosts() {
            // A ghost takes its source's B mirrored, and its slopes with that B.
            walls.mirror_renormalisation(&mut ws.fields);
            let ghosts = walls.ghost_start()..n;
            self.gradients::<false>(state, ws, ghosts, fluid, true, false, NO_SHIFT);
        }
        let mut v0 = std::mem::take(&mut ws.fields.v0);
        transport.compute(
            &TransportInput {
                fields: &ws.fields,
                omega: &state.omega,
                neighbours: &ws.neighbours,
            },
            &mut v0[..fluid],
        );
        // Walls stay where they are.
        v0[fluid..].fill(Vector::<D>::zeros());
        ws.fields.v0 = v0;
        let f = &ws.fields;
        // The walls' D^R·v is never integrated: only the fluid's compression counts.
        let (c_max, w_max, compression) = (0..n)
            .into_par_iter()
            .map(|i| {
                let squeeze = if i < fluid { -f.div_v[i] } else { 0.0 };
                (f.c[i], (f.v[i] - f.v0[i]).norm(), squeeze)
            })
            .reduce(
                || (0.0, 0.0, 0.0),
                |a, b| (a.0.max(b.0), a.1.max(b.1), a.2.max(b.2)),
            );
        let mut info = StageInfo {
            c_geom: measure_c.then_some(c_geom),
            dissipation_speed: self.flux.dissipation_speed(&ws.fields),
            dt_rho: f64::INFINITY,
            c_max,
            w_max,
            compression,
        };
        let dt = dt_rule(&info);
        ws.fields.dt = dt;
        self.flux
            .prepare(&self.eos, &ws.fields, &state.x, self.body.gravity, scratch);
        if A::ANTISYMMETRIC {
            let (f, omega) = (&ws.fields, &state.omega);
            ws.neighbours.fill_pairs(fluid, &mut ws.exchange, |i, nb| {
                self.exchange(omega, f, scratch, i, nb.j as usize, &nb.rij, &nb.grad())
            });
        }
        info.dt_rho = self.rates(state, walls, ws, scratch, rates, fluid);
        if let Some(viscosity) = &self.body.viscosity {
            viscosity.add::<E, D>(
                self.kernel.h(),
                &state.omega,
                &ws.fields,
                &ws.neighbours,
                &mut ws.viscous_norm,
                &mut rates.momentum[..fluid],
            );
        }
        (info, dt)
    }

    /// ρ, v, p and c of every particle (the walls' are overwritten by their extrapolation);
    /// with two fluids also Y = ωρ̃₁/ωρ and the closure's α of the `fluid` particles.
    fn equation_of_state(&self, state: &State<D>, fluid: usize, f: &mut Fields<D>) {
        let per_particle = f
            .rho
            .par_iter_mut()
            .zip(f.v.par_iter_mut())
            .zip(f.p.par_iter_mut().zip(f.c.par_iter_mut()))
            .enumerate();
        let primitive = |i: usize, rho: &mut f64, v: &mut Vector<D>| {
            *rho = state.mass[i] / state.omega[i];
            *v = state.momentum[i] / state.mass[i];
        };
        if !E::MIXTURE {
            per_particle.for_each(|(i, ((rho, v), (p, c)))| {
                primitive(i, rho, v);
                (*p, *c) = self.eos.state(*rho, 1.0).pair();
            });
            return;
        }
        per_particle
            .zip(f.y.par_iter_mut().zip(f.alpha.par_iter_mut()))
            .for_each(|((i, ((rho, v), (p, c))), (y, alpha))| {
                primitive(i, rho, v);
                if i < fluid {
                    *y = state.partial[i] / state.mass[i];
                    let closed = self.eos.state(*rho, *y);
                    (*p, *c) = closed.pair();
                    *alpha = closed.alpha;
                }
            });
    }

    /// For the particles in `range`, in one pass over their rows: E_i = Σ_j ω_j ∇W_ij ⊗
    /// (x_j − x_i), λ_i = λ_min(sym E_i), B_i = clamped E_i⁻¹ (docs/theory.md (2.4), (2.6)); the
    /// renormalised gradients D^R ρ and D^R v (docs/theory.md (2.5), §4.2; only for fluxes that
    /// read them), the divergence D^R·v and the kernel sum Σ_j ω_j W_ij (i included); with
    /// `SHIFT`, the transport model's sum `shift` into v0 (crate::transport::ShiftSum). With
    /// `measure_c`, returns C = h max_i Σ_j ω_j |∇W_ij| over `range` (else 0).
    /// With `b_given` B, λ and the normal are kept as they are (a ghost's, set from its source)
    /// and only the slopes and the divergence are computed with that B. Across a two-fluid
    /// interface (both of the first `fluid` particles, different Y) of a flux whose contact
    /// moves with the particles the velocity jump is the contact's, [`contact_jump`].
    #[allow(clippy::too_many_arguments)]
    fn gradients<const SHIFT: bool>(
        &self,
        state: &State<D>,
        ws: &mut Workspace<D>,
        range: std::ops::Range<usize>,
        fluid: usize,
        b_given: bool,
        measure_c: bool,
        shift: ShiftSum,
    ) -> f64 {
        let nl = &ws.neighbours;
        let f = &mut ws.fields;
        let (clamp, h, omega) = (self.lambda_clamp, self.kernel.h(), &state.omega);
        let w_self = self.kernel.value(0.0);
        let (rho, v) = (&f.rho, &f.v);
        let (wall_p, alpha) = (&f.wall_pressures, &f.alpha);
        let (y, c_sound, p) = (&f.y, &f.c, &f.p);
        // The volume rates of a two-fluid contact moving with the particles (docs/theory.md
        // (13.5)); folded at compile time: false for one fluid.
        let contact = E::MIXTURE;
        let gravity = self.body.gravity.unwrap_or_else(Vector::<D>::zeros);
        let relax = self.flux.contact_pressure_weight();
        let grads = F::NEEDS_GRADIENTS;
        let (start, end) = (range.start, range.end);
        // Without gradients the slope arrays are empty: zip them as empty slices.
        let (gr, gv): (&mut [Vector<D>], &mut [Matrix<D>]) = if grads {
            (&mut f.grad_rho[start..end], &mut f.grad_v[start..end])
        } else {
            (&mut [], &mut [])
        };
        let slopes = gr.par_iter_mut().zip(gv.par_iter_mut());
        let per_particle = f.lambda[start..end]
            .par_iter_mut()
            .zip(f.normal[start..end].par_iter_mut())
            .zip(
                f.b[start..end]
                    .par_iter_mut()
                    .zip(f.div_v[start..end].par_iter_mut()),
            )
            .zip(
                f.shepard[start..end]
                    .par_iter_mut()
                    .zip(f.v0[start..end].par_iter_mut()),
            )
            .enumerate();
        let one = |i: usize,
                   (lambda, normal): (&mut f64, &mut Vector<D>),
                   (b, div): (&mut Matrix<D>, &mut f64),
                   (shepard, v0): (&mut f64, &mut Vector<D>)|
         -> (f64, Vector<D>, Matrix<D>) {
            let mut e = Matrix::<D>::zeros();
            let mut c = 0.0;
            let mut sum = omega[i] * w_self;
            let mut sr = Vector::<D>::zeros();
            let mut sv = Matrix::<D>::zeros();
            // The contacts' pressure relaxation: in the volume rate only, not in the slopes.
            let mut sp = Matrix::<D>::zeros();
            let mut shifted = Vector::<D>::zeros();
            for nb in nl.neighbours(i) {
                let j = nb.j as usize;
                let g = nb.grad() * omega[j];
                if SHIFT {
                    shifted += shift.term(nb, omega[j]);
                }
                // ∇W ⊗ (x_j − x_i) = −∇W ⊗ r_ij.
                e -= g * nb.rij.transpose();
                // Loop-invariant: the branch costs nothing, the square root it skips does.
                if measure_c {
                    c += omega[j] * nb.grad().norm();
                }
                sum += omega[j] * nb.w;
                let across = contact && i < fluid && j < fluid && y[i] != y[j];
                if grads {
                    sr += g * if across {
                        own_fluid_step(rho[i], c_sound[i], &nb.rij, &gravity)
                    } else if E::MIXTURE && i < fluid && j >= fluid {
                        // The wall's density is the mixture's at its Shepard Y: in i's own
                        // fluid at the pressure the wall shows i instead.
                        let pw = own_fluid_pressure(wall_p[j - fluid], alpha[i]);
                        self.eos.density_at(pw, y[i]).map_or(0.0, |r| r - rho[i])
                    } else {
                        rho[j] - rho[i]
                    };
                }
                let dv = if across {
                    let (zi, zj) = (rho[i] * c_sound[i], rho[j] * c_sound[j]);
                    let (pij, rhoij) = ((p[i], p[j]), (rho[i], rho[j]));
                    sp += contact_relaxation(&nb.rij, pij, rhoij, (zi, zj), &gravity, relax)
                        * g.transpose();
                    contact_jump(v[j] - v[i], &nb.rij, zi, zj)
                } else {
                    v[j] - v[i]
                };
                sv += dv * g.transpose();
            }
            if !b_given {
                let (values, vectors) = symmetric_eigen(&((e + e.transpose()) * 0.5));
                *lambda = values[0];
                *normal = vectors.column(0).into_owned();
                *b = clamped_inverse(&e, *lambda, clamp);
            }
            let grad_v = sv * b.transpose();
            *div = grad_v.trace()
                + if contact {
                    (sp * b.transpose()).trace()
                } else {
                    0.0
                };
            *shepard = sum;
            if SHIFT {
                *v0 = shifted;
            }
            (h * c, *b * sr, grad_v)
        };
        // Fluid rows cost more than wall rows: tasks of a chunk (see `CHUNK`).
        if grads {
            per_particle
                .zip(slopes)
                .with_max_len(CHUNK)
                .map(|((k, ((ln, bd), sv)), (gr, gv))| {
                    let (c, r, v) = one(start + k, ln, bd, sv);
                    (*gr, *gv) = (r, v);
                    c
                })
                .reduce(|| 0.0, f64::max)
        } else {
            per_particle
                .with_max_len(CHUNK)
                .map(|(k, ((ln, bd), sv))| one(start + k, ln, bd, sv).0)
                .reduce(|| 0.0, f64::max)
        }
    }

    /// The exchange of particle `i` with its fluid neighbour `j` (`rij` = x_i − x_j,
    /// `grad` = ∇W_ij): 2ω_iω_j G·A_ij and ω_iω_j ((v0−v)_i + (v0−v)_j)·A_ij
    /// (docs/theory.md (1.5)–(1.7)); both change sign when i and j swap.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn exchange(
        &self,
        omega: &[f64],
        f: &Fields<D>,
        scratch: &F::Scratch,
        i: usize,
        j: usize,
        rij: &Vector<D>,
        grad: &Vector<D>,
    ) -> (PairFlux<D>, f64) {
        let a = A::a_ij(&f.b[i], &f.b[j], grad);
        let flux = self.flux.pair_flux(&self.eos, f, scratch, i, j, rij, &a);
        let ww = omega[i] * omega[j];
        let ale = (f.v0[i] - f.v[i] + f.v0[j] - f.v[j]).dot(&a) * ww;
        (
            PairFlux {
                mass: 2.0 * ww * flux.mass,
                momentum: flux.momentum * (2.0 * ww),
            },
            ale,
        )
    }

    /// The exchange of fluid particle `i` with wall particle `w` (crate::boundary::walls): no
    /// mass, the wall pressure (docs/theory.md (7.6)) along `wall_gradient`, and the volume term
    /// (7.8) with the wall particle standing in for i's mirror image (velocity ṽ_w, transport
    /// velocity v0_i mirrored), so that a Lagrangian particle approaching the wall is compressed
    /// at the rate its mirror pair would give. That rate matches the wall pressure work: with
    /// the wall's own velocity (v_wall) instead, half the compression is missing and the pairs
    /// inject energy ∝ p_w v·A (the hydrostatic tank then starts circulating).
    #[inline]
    fn wall_exchange(
        &self,
        omega: &[f64],
        walls: &Walls<D>,
        f: &Fields<D>,
        i: usize,
        w: usize,
        grad: &Vector<D>,
    ) -> (PairFlux<D>, f64) {
        let a = wall_gradient(walls, &f.b, i, w, grad);
        let ww = omega[i] * omega[w];
        let ale = (f.v0[i] - f.v[i] + walls.mirror(w, &f.v0[i]) - f.v[w]).dot(&a) * ww;
        (
            PairFlux {
                mass: 0.0,
                momentum: walls.momentum::<E>(f, i, w, &a) * (2.0 * ww),
            },
            ale,
        )
    }

    /// The rates of the `fluid` first particles from the exchanges of their rows (read from
    /// `Workspace::exchange` for an antisymmetric pair gradient, computed here otherwise), the
    /// Lagrangian part of the volume equation (docs/theory.md (1.7)) and the body forces;
    /// returns the positivity limit Δt_ρ. With two fluids each pair's mass flux carries the
    /// mass fraction of the particle it leaves (docs/theory.md §13.2), so that ωρ̃₁ is
    /// conserved pair by pair and a particle keeps 0 ≤ Y ≤ 1. The walls' rates are zero.
    fn rates(
        &self,
        state: &State<D>,
        walls: &Walls<D>,
        ws: &Workspace<D>,
        scratch: &F::Scratch,
        rates: &mut Rates<D>,
        fluid: usize,
    ) -> f64 {
        rates.resize(state.len(), E::MIXTURE);
        rates.mass[fluid..].fill(0.0);
        rates.omega[fluid..].fill(0.0);
        rates.momentum[fluid..].fill(Vector::<D>::zeros());
        if E::MIXTURE {
            rates.partial[fluid..].fill(0.0);
        }
        let (nl, f, omega) = (&ws.neighbours, &ws.fields, &state.omega);
        let (gravity, relax) = (self.body.gravity, self.volume_relaxation);
        rates
            .x
            .par_iter_mut()
            .zip(f.v0.par_iter())
            .for_each(|(dx, v0)| *dx = *v0);
        // (d(ωρ), d(ωρv), dω, d(ωρ̃₁), Δt_ρ) of particle i.
        let one = |i: usize| -> (f64, Vector<D>, f64, f64, f64) {
            let mut m = 0.0;
            let mut partial = 0.0;
            let mut outflow = 0.0;
            let mut q = Vector::<D>::zeros();
            let mut ale = 0.0;
            let mut add = |j: usize, (flux, vol): (PairFlux<D>, f64)| {
                m -= flux.mass;
                if E::MIXTURE {
                    let upwind = if flux.mass >= 0.0 { i } else { j };
                    partial -= f.y[upwind] * flux.mass;
                }
                outflow += flux.mass.max(0.0);
                q -= flux.momentum;
                ale += vol;
            };
            if A::ANTISYMMETRIC {
                nl.for_each_pair(i, &ws.exchange, |nb, (flux, vol), lower| {
                    let j = nb.j as usize;
                    add(j, if lower { (flux, vol) } else { (-flux, -vol) })
                });
            } else {
                for nb in nl.fluid_neighbours(i) {
                    let j = nb.j as usize;
                    add(
                        j,
                        self.exchange(omega, f, scratch, i, j, &nb.rij, &nb.grad()),
                    );
                }
            }
            for nb in nl.wall_neighbours(i) {
                let (flux, vol) = self.wall_exchange(omega, walls, f, i, nb.j as usize, &nb.grad());
                q -= flux.momentum;
                ale += vol;
            }
            if let Some(g) = gravity {
                q += g * state.mass[i];
            }
            let dt_rho = if outflow > 0.0 {
                state.mass[i] / outflow
            } else {
                f64::INFINITY
            };
            let relaxation = relax * omega[i] * (f.shepard[i] - 1.0);
            (
                m,
                q,
                omega[i] * f.div_v[i] + ale - relaxation,
                partial,
                dt_rho,
            )
        };
        let per_particle = rates.mass[..fluid]
            .par_iter_mut()
            .zip(rates.momentum[..fluid].par_iter_mut())
            .zip(rates.omega[..fluid].par_iter_mut())
            .enumerate();
        if E::MIXTURE {
            per_particle
                .zip(rates.partial[..fluid].par_iter_mut())
                .map(|((i, ((dm, dq), dw)), dp)| {
                    let dt_rho;
                    (*dm, *dq, *dw, *dp, dt_rho) = one(i);
                    dt_rho
                })
                .reduce(|| f64::INFINITY, f64::min)
        } else {
            per_particle
                .map(|(i, ((dm, dq), dw))| {
                    let dt_rho;
                    (*dm, *dq, *dw, _, dt_rho) = one(i);
                    dt_rho
                })
                .reduce(|| f64::INFINITY, f64::min)
        }
    }
}

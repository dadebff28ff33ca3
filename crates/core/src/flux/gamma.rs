//! γ-SPH-ALE (Collé, Limido & Vila, JCP 2019) as reconstructed, with the prototype's findings
//! built in, in docs/theory.md §5: the centred flux plus two Δt-scaled stabilisations
//! that vanish as M → 0 — a transport velocity shifted down the total-potential gradient
//! (the γ term, in mass and momentum fluxes) and a divergence correction of the pressure
//! (the α term). No pairwise velocity jump enters the pressure (docs/theory.md §5, design rule).
//!
//! Optional (β > 0): a velocity-residual dissipation in the pair pressure,
//!   −½ β ρ̄_ij U (Δv_ij − ½(∇v_i + ∇v_j)·Δx_ij)·Δx_ij / r_ij,  Δ = (·)_j − (·)_i,
//! which acts only on the part of the velocity jump that the particles' own gradients do not
//! explain (zero for linear fields, O(h²) for smooth ones), i.e. on particle-scale modes.
//! Its speed U = max(max_i |v_i|, √(|g|H)) is a flow speed, not c: a Riemann solver's
//! ρc|Δv| is the O(1/M) dissipation γ-SPH-ALE avoids, and the same term scaled with c̄ cost
//! the rotating patch at M = 0.01 five times the kinetic energy it cost at M = 0.1
//! (docs/theory.md §5.6). Symmetric in i, j, so mass and momentum stay exact.

use super::muscl::{Limiter, at_interface, at_surface, reconstruct_towards};
use super::{NumericalFlux, PairFlux};
use crate::Vector;
use crate::physics::mixture::Material;
use crate::scheme::fields::Fields;
use rayon::prelude::*;

/// Where the γ term lives (docs/theory.md §5.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GammaVariant {
    /// V2, the primary form (docs/theory.md (5.2)): pair-compact
    /// δv_ij = γ (Ψ_j − Ψ_i)/(2 c̄_ij) n_ij, γ in the acoustic normalisation (γ = 1 is the
    /// acoustic Godunov value), Ψ = Φ(ρ) − g·x the total potential (well-balanced,
    /// docs/theory.md (5.1)).
    Pair,
    /// V1, for comparison: particle-level δv_i = γ Δt (D^R Ψ)_i, averaged over the pair. Its
    /// wide stencil leaves checkerboard modes undamped (docs/theory.md §5.2).
    Particle,
}

/// How the transported density and momentum are taken at the pair interface.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Transported {
    /// The upwind particle's values (positivity, docs/theory.md §5.7); O(|w|) dissipation.
    Upwind,
    /// Limited linear reconstruction from the upwind particle to the midpoint
    /// (docs/theory.md (5.5), §5.4: cuts the upwind loss), falling back to first order at free
    /// surfaces.
    UpwindMuscl,
    /// The pair mean: least dissipative, but it can produce energy at low Mach
    /// (docs/theory.md §5.4).
    Centred,
}

/// What the γ flux computes once per particle and stage.
#[derive(Clone, Debug, Default)]
pub struct GammaScratch<const D: usize> {
    /// Total potential Ψ = Φ(ρ) − g·x.
    psi: Vec<f64>,
    /// Stabilised pressure π = p − α Δt ρ c² (D^R·v).
    pi: Vec<f64>,
    /// Particle-level stabilising velocity δv (V1 only; empty for V2).
    dv: Vec<Vector<D>>,
    /// The velocity scale U of the residual dissipation at this stage.
    velocity_scale: f64,
}

/// γ-SPH-ALE: A. Collé, J. Limido, J.-P. Vila (2019), "An accurate multi-regime SPH scheme for
/// barotropic flows", J. Comput. Phys. 388, 561–600 (volume and pages from our notes; the DOI
/// and full text were not available to us). The pair flux is our reconstruction from the
/// authors' 2017 talk, docs/theory.md §5; `L` is the limiter of the `UpwindMuscl` transport.
#[derive(Clone, Copy, Debug)]
pub struct GammaFlux<L: Limiter> {
    /// γ (acoustic normalisation (5.2) for V2, the Δt normalisation (5.3) for V1;
    /// docs/theory.md §5.2).
    pub gamma: f64,
    /// α of π_i = p_i − α Δt ρ_i c_i² (D^R·v)_i.
    pub alpha: f64,
    /// V1 or V2.
    pub variant: GammaVariant,
    /// Transported values.
    pub transported: Transported,
    /// Below this λ_min the reconstruction of transported values falls back to upwind.
    pub surface_lambda: f64,
    /// β of the velocity-residual dissipation (0: off).
    pub beta: f64,
    /// The least U of that dissipation, √(|g|H) (0 without gravity).
    pub velocity_floor: f64,
    _limiter: std::marker::PhantomData<L>,
}

impl<L: Limiter> GammaFlux<L> {
    /// The γ flux with its parameters.
    pub fn new(
        gamma: f64,
        alpha: f64,
        variant: GammaVariant,
        transported: Transported,
        surface_lambda: f64,
    ) -> Self {
        Self {
            gamma,
            alpha,
            variant,
            transported,
            surface_lambda,
            beta: 0.0,
            velocity_floor: 0.0,
            _limiter: std::marker::PhantomData,
        }
    }

    /// The same with the velocity-residual dissipation β and its least speed (module notes).
    pub fn with_residual_dissipation(self, beta: f64, velocity_floor: f64) -> Self {
        Self {
            beta,
            velocity_floor,
            ..self
        }
    }

    /// U = max(max_i |v_i|, the velocity floor) of the residual dissipation at this stage.
    fn velocity_scale<const D: usize>(&self, f: &Fields<D>) -> f64 {
        let v_max = f.v.par_iter().map(|v| v.norm()).reduce(|| 0.0, f64::max);
        v_max.max(self.velocity_floor)
    }

    /// ρ and ρv of particle `k` reconstructed towards its partner at `towards` = x_partner − x_k.
    #[inline(always)]
    fn transported_from<E: Material, const D: usize>(
        &self,
        f: &Fields<D>,
        k: usize,
        other: usize,
        towards: &Vector<D>,
    ) -> (f64, Vector<D>) {
        let (rho, v) = (f.rho[k], f.v[k]);
        if self.transported != Transported::UpwindMuscl
            || at_surface(f, k, other, self.surface_lambda)
            || at_interface::<E, D>(f, k, other)
        {
            return (rho, v * rho);
        }
        match reconstruct_towards::<L, D>(f, k, other, towards) {
            Some((r, vr)) => (r, vr * r),
            None => (rho, v * rho),
        }
    }
}

impl<L: Limiter, const D: usize> NumericalFlux<D> for GammaFlux<L> {
    // D^R·v for the α term (and the slopes of the reconstructed transport).
    const NEEDS_GRADIENTS: bool = true;
    type Scratch = GammaScratch<D>;

    /// βU of the velocity-residual dissipation (5.7): a pair pressure ½βρU Δv_n, the form of an
    /// acoustic dissipation at speed βU.
    fn dissipation_speed(&self, f: &Fields<D>) -> f64 {
        if self.beta > 0.0 {
            self.beta * self.velocity_scale(f)
        } else {
            0.0
        }
    }

    /// γ: for equal impedances the contact's pressure term is then the γ term's velocity.
    fn contact_pressure_weight(&self) -> f64 {
        self.gamma
    }

    fn prepare<E: Material>(
        &self,
        eos: &E,
        f: &Fields<D>,
        x: &[Vector<D>],
        gravity: Option<Vector<D>>,
        s: &mut GammaScratch<D>,
    ) {
        let g = gravity.unwrap_or_else(Vector::<D>::zeros);
        let dt = f.dt;
        let (alpha, gamma, particle) = (
            self.alpha,
            self.gamma,
            self.variant == GammaVariant::Particle,
        );
        let n = f.rho.len();
        s.psi.resize(n, 0.0);
        s.pi.resize(n, 0.0);
        s.dv.resize(if particle { n } else { 0 }, Vector::<D>::zeros());
        let (rho, p, c, grad_rho, grad_v) = (&f.rho, &f.p, &f.c, &f.grad_rho, &f.grad_v);
        s.psi
            .par_iter_mut()
            .zip(s.pi.par_iter_mut())
            .enumerate()
            .for_each(|(i, (psi, pi))| {
                *psi = eos.potential(rho[i], f.mass_fraction::<E>(i)) - g.dot(&x[i]);
                *pi = p[i] - alpha * dt * rho[i] * c[i] * c[i] * grad_v[i].trace();
            });
        if self.beta > 0.0 {
            s.velocity_scale = self.velocity_scale(f);
        }
        if particle {
            // D^R Ψ = (c²/ρ) D^R ρ − g, exact for the barotropic enthalpy to first order.
            s.dv.par_iter_mut().enumerate().for_each(|(i, dv)| {
                *dv = (grad_rho[i] * (c[i] * c[i] / rho[i]) - g) * (gamma * dt);
            });
        }
    }

    #[inline(always)]
    fn pair_flux<E: Material>(
        &self,
        _eos: &E,
        f: &Fields<D>,
        s: &GammaScratch<D>,
        i: usize,
        j: usize,
        rij: &Vector<D>,
        a: &Vector<D>,
    ) -> PairFlux<D> {
        let mut w = ((f.v[i] - f.v0[i]) + (f.v[j] - f.v0[j])) * 0.5;
        match self.variant {
            GammaVariant::Pair => {
                let r = rij.norm();
                if r > 0.0 {
                    // n_ij points from i to j, i.e. along −r_ij. Not across a two-fluid
                    // interface: no mass crosses a contact in its own frame, and the heavy
                    // fluid's upwinded density turns the smallest pressure mismatch into a
                    // mass flux that drowns the light fluid's particles (docs/theory.md §13.2).
                    if !at_interface::<E, D>(f, i, j) {
                        // 2 c̄_ij = c_i + c_j exactly.
                        w += rij * (self.gamma * (s.psi[j] - s.psi[i]) / ((f.c[i] + f.c[j]) * r));
                    }
                }
            }
            GammaVariant::Particle => w -= (s.dv[i] + s.dv[j]) * 0.5,
        }
        let flow = w.dot(a);
        let (rho, momentum) = match self.transported {
            Transported::Centred => (
                0.5 * (f.rho[i] + f.rho[j]),
                (f.v[i] * f.rho[i] + f.v[j] * f.rho[j]) * 0.5,
            ),
            _ => {
                // The upwind member, picked by arithmetic on the sign: it is unpredictable, and
                // the compiler turned a select on it into a branch that mispredicted at two
                // pairs in five (cachegrind's branch model).
                let j_upwind = usize::from(flow < 0.0);
                let k = i ^ ((i ^ j) & j_upwind.wrapping_neg());
                let towards = rij * (2.0 * j_upwind as f64 - 1.0);
                self.transported_from::<E, D>(f, k, i ^ j ^ k, &towards)
            }
        };
        let mut pressure = if at_interface::<E, D>(f, i, j) {
            // The pressure of the contact between two materials, weighted by the other side's
            // impedance: a water–air pair pushes with the air's pressure, so that the light
            // fluid does not feel the heavy one's hydrostatic gradient (docs/theory.md §13.2).
            let (zi, zj) = (f.rho[i] * f.c[i], f.rho[j] * f.c[j]);
            (zj * s.pi[i] + zi * s.pi[j]) / (zi + zj)
        } else {
            0.5 * (s.pi[i] + s.pi[j])
        };
        // Not across an interface: ρ̄U there would be the heavy fluid's dissipation acting on
        // the light one.
        if self.beta > 0.0 && !at_interface::<E, D>(f, i, j) {
            let r = rij.norm();
            if r > 0.0 {
                // Δx = x_j − x_i = −r_ij.
                let residual = (f.v[j] - f.v[i]) + (f.grad_v[i] + f.grad_v[j]) * (rij * 0.5);
                let rho_bar = 0.5 * (f.rho[i] + f.rho[j]);
                pressure += 0.5 * self.beta * rho_bar * s.velocity_scale * residual.dot(rij) / r;
            }
        }
        PairFlux {
            mass: rho * flow,
            momentum: momentum * flow + a * pressure,
        }
    }
}

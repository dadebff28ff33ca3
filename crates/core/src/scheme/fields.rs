//! Per-particle fields derived from the state at each stage, shared by the flux, transport
//! and wall passes. What only one numerical flux needs lives in that flux's own scratch data
//! (`NumericalFlux::Scratch`), not here.

use crate::{Matrix, Vector};

/// Derived fields of every particle at the current stage.
#[derive(Clone, Debug, Default)]
pub struct Fields<const D: usize> {
    /// Density ρ = (ωρ)/ω.
    pub rho: Vec<f64>,
    /// Velocity v = (ωρv)/(ωρ).
    pub v: Vec<Vector<D>>,
    /// Transport velocity v0. From the gradient pass to the transport model it holds the sum
    /// that model asks for (crate::transport::TransportVelocity::pair_sum), if any.
    pub v0: Vec<Vector<D>>,
    /// Pressure p(ρ).
    pub p: Vec<f64>,
    /// Sound speed c(ρ).
    pub c: Vec<f64>,
    /// λ_min(sym E_i): ≈ 1 in the bulk, small at free surfaces.
    pub lambda: Vec<f64>,
    /// Unit eigenvector of sym E_i for λ_min: the free-surface normal (up to sign).
    pub normal: Vec<Vector<D>>,
    /// The kernel sum Σ_j ω_j W_ij with i itself (≈ 1 in the bulk, whatever its strain;
    /// ≈ 0.8 on a free surface): tells a cut-off neighbourhood from a stretched one.
    pub shepard: Vec<f64>,
    /// The unit wall normal of fluid particle i, Σ_w W_iw n_w over its wall neighbours
    /// normalised (zero away from walls; empty when the case has no walls).
    pub wall_normal: Vec<Vector<D>>,
    /// Renormalisation matrix B_i (identity when renormalisation is off or clamped).
    pub b: Vec<Matrix<D>>,
    /// Renormalised density gradient (only for fluxes with `NEEDS_GRADIENTS`).
    pub grad_rho: Vec<Vector<D>>,
    /// Renormalised velocity gradient, `grad_v[i][(a, b)]` = ∂v_a/∂x_b (likewise).
    pub grad_v: Vec<Matrix<D>>,
    /// Renormalised velocity divergence D^R·v = tr(grad v), for every flux (the Lagrangian
    /// part of the volume equation, docs/theory.md (1.7)).
    pub div_v: Vec<f64>,
    /// Mass fraction Y of fluid 1 (two fluids only; empty for one).
    pub y: Vec<f64>,
    /// Volume fraction α of fluid 1 from pressure equilibrium (two fluids only).
    pub alpha: Vec<f64>,
    /// Dynamic viscosity μ of the mixture (two viscous fluids only).
    pub mu: Vec<f64>,
    /// Two fluids only: each wall particle's pressure extrapolated from each fluid's
    /// neighbours alone (index w − first wall), so that a fluid particle meets its own fluid's
    /// wall pressure, not one averaged with the other fluid's (crate::boundary::walls).
    pub wall_pressures: Vec<[f64; 2]>,
    /// The step size of the stage being evaluated (known before the fluxes, docs/theory.md §1.6).
    pub dt: f64,
}

impl<const D: usize> Fields<D> {
    /// Resizes every array to `n` particles (values are overwritten by the passes); the slopes
    /// only `with_gradients`, Y, α and μ only for a `mixture` (μ only if `viscous` too).
    pub fn resize(&mut self, n: usize, with_gradients: bool, mixture: bool, viscous: bool) {
        self.rho.resize(n, 0.0);
        self.v.resize(n, Vector::<D>::zeros());
        self.v0.resize(n, Vector::<D>::zeros());
        self.p.resize(n, 0.0);
        self.c.resize(n, 0.0);
        self.lambda.resize(n, 1.0);
        self.normal.resize(n, Vector::<D>::zeros());
        self.shepard.resize(n, 1.0);
        self.b.resize(n, Matrix::<D>::identity());
        self.div_v.resize(n, 0.0);
        let g = if with_gradients { n } else { 0 };
        self.grad_rho.resize(g, Vector::<D>::zeros());
        self.grad_v.resize(g, Matrix::<D>::zeros());
        let m = if mixture { n } else { 0 };
        self.y.resize(m, 1.0);
        self.alpha.resize(m, 1.0);
        self.mu.resize(if viscous { m } else { 0 }, 0.0);
    }

    /// Y of particle `i`: 1 (all fluid 1) for a single fluid, whose arrays hold no Y. With
    /// `M::MIXTURE` known at compile time the test folds away.
    #[inline(always)]
    pub fn mass_fraction<M: crate::physics::mixture::Material>(&self, i: usize) -> f64 {
        if M::MIXTURE { self.y[i] } else { 1.0 }
    }
}

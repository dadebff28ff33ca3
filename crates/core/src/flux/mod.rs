//! Numerical fluxes exchanged by particle pairs along A_ij (docs/theory.md §1.4, §4).
//!
//! A flux returns G_ij·A_ij, the flux of (ρ, ρv) through the pair's interface scaled by |A_ij|;
//! the scheme multiplies it by 2 ω_i ω_j and subtracts it from i and adds it to j.

mod gamma;
mod hllc;
mod muscl;

pub use gamma::{GammaFlux, GammaScratch, GammaVariant, Transported};
pub use hllc::{HllcFlux, HllcScratch, RiemannState, hllc_ale, hllc_at_contact};
pub use muscl::{FirstOrder, Limiter, Minmod, VanLeer, limited_slope};

use crate::Vector;
use crate::physics::mixture::Material;
use crate::scheme::fields::Fields;

/// Mass and momentum exchanged by one pair, G_ij·A_ij.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairFlux<const D: usize> {
    /// Mass flux.
    pub mass: f64,
    /// Momentum flux.
    pub momentum: Vector<D>,
}

impl<const D: usize> std::ops::Neg for PairFlux<D> {
    type Output = Self;
    /// The same exchange seen from the other member of the pair.
    fn neg(self) -> Self {
        Self {
            mass: -self.mass,
            momentum: -self.momentum,
        }
    }
}

impl<const D: usize> Default for PairFlux<D> {
    fn default() -> Self {
        Self::zero()
    }
}

impl<const D: usize> PairFlux<D> {
    /// The zero flux.
    pub fn zero() -> Self {
        Self {
            mass: 0.0,
            momentum: Vector::<D>::zeros(),
        }
    }
}

/// A two-point numerical flux for the ALE equations (docs/theory.md §1.4).
///
/// Adding a flux: a type implementing this trait in its own file of this folder, and one arm
/// where `case::build` picks the flux from the case file (docs/extending.md).
pub trait NumericalFlux<const D: usize>: Copy + Send + Sync + 'static {
    /// Whether the flux reads `Fields::grad_rho` / `Fields::grad_v` (computed only if so).
    const NEEDS_GRADIENTS: bool;
    /// Per-particle data of this flux alone, made once per stage by `prepare` and kept between
    /// stages so that its storage is reused.
    type Scratch: Default + Send + Sync;
    /// Fills `scratch` once per stage, after the slopes, when `fields.dt` is known. Positions
    /// `x`, gravity `gravity`.
    fn prepare<E: Material>(
        &self,
        eos: &E,
        fields: &Fields<D>,
        x: &[Vector<D>],
        gravity: Option<Vector<D>>,
        scratch: &mut Self::Scratch,
    );
    /// With a Lagrangian contact, the weight of the contact's pressure term in its velocity
    /// (docs/theory.md (13.6)); none by default.
    fn contact_pressure_weight(&self) -> f64 {
        0.0
    }
    /// The speed of an explicit dissipation of this flux that the step size must resolve
    /// besides the sound speed (time::step_size::StepLimit::Dissipation); none by default.
    fn dissipation_speed(&self, _fields: &Fields<D>) -> f64 {
        0.0
    }
    /// G_ij·A_ij for the pair (i, j) with `rij` = x_i − x_j and `a` = A_ij; i is the left state.
    #[allow(clippy::too_many_arguments)]
    fn pair_flux<E: Material>(
        &self,
        eos: &E,
        fields: &Fields<D>,
        scratch: &Self::Scratch,
        i: usize,
        j: usize,
        rij: &Vector<D>,
        a: &Vector<D>,
    ) -> PairFlux<D>;
}

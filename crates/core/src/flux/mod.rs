//! Numerical fluxes exchanged by particle pairs along A_ij (SCHEME §1.3, §3).
//!
//! A flux returns G_ij·A_ij, the flux of (ρ, ρv) through the pair's interface scaled by |A_ij|;
//! the scheme multiplies it by 2 ω_i ω_j and subtracts it from i and adds it to j.

mod gamma;
mod hllc;
mod muscl;

pub use gamma::{GammaFlux, GammaVariant, Transported};
pub use hllc::{HllcFlux, RiemannState, hllc_ale};
pub use muscl::{FirstOrder, Limiter, Minmod, VanLeer, limited_slope};

use crate::Vector;
use crate::eos::EquationOfState;
use crate::fields::Fields;

/// Mass and momentum exchanged by one pair, G_ij·A_ij.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairFlux<const D: usize> {
    /// Mass flux.
    pub mass: f64,
    /// Momentum flux.
    pub momentum: Vector<D>,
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

/// A two-point numerical flux for the ALE equations (SCHEME §1.3).
pub trait NumericalFlux<const D: usize>: Copy + Send + Sync + 'static {
    /// Whether the flux reads `Fields::grad_rho` / `Fields::grad_v` (computed only if so).
    const NEEDS_GRADIENTS: bool;
    /// Per-particle fields the flux needs, computed once per stage after the slopes, when
    /// `fields.dt` is known. Positions `x`, gravity `gravity`.
    fn prepare<E: EquationOfState>(
        &self,
        _eos: &E,
        _fields: &mut Fields<D>,
        _x: &[Vector<D>],
        _gravity: Option<Vector<D>>,
    ) {
    }
    /// G_ij·A_ij for the pair (i, j) with `rij` = x_i − x_j and `a` = A_ij; i is the left state.
    fn pair_flux<E: EquationOfState>(
        &self,
        eos: &E,
        fields: &Fields<D>,
        i: usize,
        j: usize,
        rij: &Vector<D>,
        a: &Vector<D>,
    ) -> PairFlux<D>;
}

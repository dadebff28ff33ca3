//! MUSCL reconstruction of primitive variables at the pair midpoint (docs/theory.md §4.2).

use crate::Vector;
use crate::physics::mixture::Material;
use crate::scheme::fields::Fields;

/// A slope limiter L(a, b) (zero when ab ≤ 0); `FirstOrder` switches reconstruction off.
pub trait Limiter: Copy + Send + Sync + 'static {
    /// Whether slopes are used at all (false: first-order, no gradients computed).
    const SECOND_ORDER: bool;
    /// L(a, b).
    fn limit(a: f64, b: f64) -> f64;
}

/// No reconstruction: the piecewise-constant (first-order Godunov) scheme.
#[derive(Clone, Copy, Debug, Default)]
pub struct FirstOrder;

/// minmod: the most dissipative TVD limiter, robust at shocks.
#[derive(Clone, Copy, Debug, Default)]
pub struct Minmod;

/// van Leer's harmonic limiter 2ab/(a + b), the default: B. van Leer (1974), J. Comput. Phys.
/// 14(4), 361–370, doi:10.1016/0021-9991(74)90019-9.
#[derive(Clone, Copy, Debug, Default)]
pub struct VanLeer;

impl Limiter for FirstOrder {
    const SECOND_ORDER: bool = false;
    #[inline]
    fn limit(_: f64, _: f64) -> f64 {
        0.0
    }
}

impl Limiter for Minmod {
    const SECOND_ORDER: bool = true;
    #[inline]
    fn limit(a: f64, b: f64) -> f64 {
        if a * b <= 0.0 {
            0.0
        } else if a.abs() < b.abs() {
            a
        } else {
            b
        }
    }
}

impl Limiter for VanLeer {
    const SECOND_ORDER: bool = true;
    #[inline(always)]
    fn limit(a: f64, b: f64) -> f64 {
        // Both arms are computed and one selected: no branch on the data's sign.
        let ab = a * b;
        let harmonic = 2.0 * ab / (a + b);
        if ab > 0.0 { harmonic } else { 0.0 }
    }
}

/// Half the limited increment towards the midpoint, docs/theory.md (4.3): with Δ = φ_j − φ_i
/// and the particle's slope projected on x_j − x_i (`projected`), δ = 2·projected − Δ and the
/// reconstructed value is φ_i + ½ L(δ, Δ) (for j use −Δ and the slope projected on x_i − x_j).
#[inline(always)]
pub fn limited_slope<L: Limiter>(projected: f64, delta: f64) -> f64 {
    0.5 * L::limit(2.0 * projected - delta, delta)
}

/// Whether the pair (i, j) touches a free surface, where MUSCL falls back to first order
/// (λ_min of either particle below `surface_lambda`, docs/theory.md §4.2).
#[inline(always)]
pub fn at_surface<const D: usize>(f: &Fields<D>, i: usize, j: usize, surface_lambda: f64) -> bool {
    f.lambda[i] < surface_lambda || f.lambda[j] < surface_lambda
}

/// Whether the pair (i, j) straddles a two-fluid interface (their mass fractions differ), where
/// both fluxes fall back to first order: a density slope across a 1000:1 jump means nothing for
/// either fluid (docs/theory.md §13.2). Always false for a single fluid (folded at compile time).
#[inline(always)]
pub fn at_interface<M: Material, const D: usize>(f: &Fields<D>, i: usize, j: usize) -> bool {
    M::MIXTURE && f.y[i] != f.y[j]
}

/// (ρ, v) of particle `k` reconstructed towards the midpoint of its pair with `other`, where
/// `towards` = x_other − x_k; `None` where the reconstructed density is not positive (the
/// caller then falls back to first order). Shared by the Riemann states of MUSCL-HLLC and the
/// upwind-MUSCL transported values of γ-SPH-ALE.
#[inline(always)]
pub fn reconstruct_towards<L: Limiter, const D: usize>(
    f: &Fields<D>,
    k: usize,
    other: usize,
    towards: &Vector<D>,
) -> Option<(f64, Vector<D>)> {
    let rho = f.rho[k] + limited_slope::<L>(f.grad_rho[k].dot(towards), f.rho[other] - f.rho[k]);
    if rho <= 0.0 {
        return None;
    }
    let g = f.grad_v[k] * towards;
    let dv = f.v[other] - f.v[k];
    let v = Vector::<D>::from_fn(|a, _| f.v[k][a] + limited_slope::<L>(g[a], dv[a]));
    Some((rho, v))
}

//! Renormalisation matrices B_i = E_i⁻¹ (Lanson & Vila 2008; docs/theory.md §2.3) with the
//! free-surface clamp (docs/theory.md (2.6)), and the pair gradient A_ij used by the conservative
//! fluxes (docs/theory.md (2.7)).

use crate::{Matrix, Vector};

/// Symmetrised renormalisation A_ij = ½(B_i + B_j)∇W_ij, antisymmetric (docs/theory.md (2.7)):
/// N. Lanson, J.-P. Vila (2008), "Renormalized meshfree schemes I", SIAM J. Numer. Anal. 46(4),
/// 1912–1934, doi:10.1137/S0036142903427718.
#[derive(Clone, Copy, Debug, Default)]
pub struct Symmetric<const D: usize>;

/// One-sided A_ij = B_i∇W_ij: consistent but **not** antisymmetric, so it does not conserve
/// momentum (docs/theory.md §2.5, §10.3). It exists to show, in the conservation tests, why
/// [`Symmetric`] is needed; case files cannot select it.
#[derive(Clone, Copy, Debug, Default)]
pub struct OneSided<const D: usize>;

/// How the pair gradient A_ij is formed from ∇W_ij and the particles' B matrices.
pub trait PairGradient<const D: usize>: Copy + Send + Sync + 'static {
    /// Whether A_ji = −A_ij.
    const ANTISYMMETRIC: bool;
    /// A_ij as used in the update of particle i (∇W_ij points from i to j).
    fn a_ij(b_i: &Matrix<D>, b_j: &Matrix<D>, grad_ij: &Vector<D>) -> Vector<D>;
}

impl<const D: usize> PairGradient<D> for Symmetric<D> {
    const ANTISYMMETRIC: bool = true;
    #[inline]
    fn a_ij(b_i: &Matrix<D>, b_j: &Matrix<D>, grad_ij: &Vector<D>) -> Vector<D> {
        (b_i + b_j) * grad_ij * 0.5
    }
}

impl<const D: usize> PairGradient<D> for OneSided<D> {
    const ANTISYMMETRIC: bool = false;
    #[inline]
    fn a_ij(b_i: &Matrix<D>, _: &Matrix<D>, grad_ij: &Vector<D>) -> Vector<D> {
        b_i * grad_ij
    }
}

/// Eigenvalues of a symmetric matrix (ascending) and the matching unit eigenvectors (columns):
/// in closed form in 2D (every particle needs one per stage, and the Jacobi sweeps were 6 % of
/// a step), by cyclic Jacobi rotations otherwise, exact enough after a handful of sweeps for
/// D ≤ 3.
pub fn symmetric_eigen<const D: usize>(m: &Matrix<D>) -> (Vector<D>, Matrix<D>) {
    if D == 2 {
        return symmetric_eigen_2(m);
    }
    let mut a = *m;
    let mut v = Matrix::<D>::identity();
    for _sweep in 0..12 {
        let mut off = 0.0;
        for p in 0..D {
            for q in p + 1..D {
                off += a[(p, q)] * a[(p, q)];
            }
        }
        if off <= 1e-30 * (a.norm_squared() + 1e-300) {
            break;
        }
        for p in 0..D {
            for q in p + 1..D {
                let apq = a[(p, q)];
                if apq == 0.0 {
                    continue;
                }
                let theta = (a[(q, q)] - a[(p, p)]) / (2.0 * apq);
                let t = theta.signum() / (theta.abs() + (theta * theta + 1.0).sqrt());
                let t = if theta == 0.0 { 1.0 } else { t };
                let c = 1.0 / (t * t + 1.0).sqrt();
                let s = t * c;
                for k in 0..D {
                    let akp = a[(k, p)];
                    let akq = a[(k, q)];
                    a[(k, p)] = c * akp - s * akq;
                    a[(k, q)] = s * akp + c * akq;
                }
                for k in 0..D {
                    let apk = a[(p, k)];
                    let aqk = a[(q, k)];
                    a[(p, k)] = c * apk - s * aqk;
                    a[(q, k)] = s * apk + c * aqk;
                }
                for k in 0..D {
                    let vkp = v[(k, p)];
                    let vkq = v[(k, q)];
                    v[(k, p)] = c * vkp - s * vkq;
                    v[(k, q)] = s * vkp + c * vkq;
                }
            }
        }
    }
    let mut idx: [usize; D] = std::array::from_fn(|k| k);
    idx.sort_by(|&x, &y| a[(x, x)].total_cmp(&a[(y, y)]));
    let values = Vector::<D>::from_fn(|k, _| a[(idx[k], idx[k])]);
    let vectors = Matrix::<D>::from_fn(|r, c| v[(r, idx[c])]);
    (values, vectors)
}

/// The 2 × 2 case of [`symmetric_eigen`]: λ = m ∓ √(((a − d)/2)² + b²) with m = (a + d)/2,
/// and the eigenvector of the smaller one from whichever row of M − λI is the longer (the
/// other can vanish to round-off); the larger one's is its perpendicular.
fn symmetric_eigen_2<const D: usize>(m: &Matrix<D>) -> (Vector<D>, Matrix<D>) {
    let (a, b, d) = (m[(0, 0)], 0.5 * (m[(0, 1)] + m[(1, 0)]), m[(1, 1)]);
    let mean = 0.5 * (a + d);
    // √(x² + y²) rather than libm's hypot (2 % of a step): the entries are O(1), far from
    // overflow.
    let half = 0.5 * (a - d);
    let radius = (half * half + b * b).sqrt();
    let (low, high) = (mean - radius, mean + radius);
    // Rows of M − λ_low I: (a − λ, b) and (b, d − λ); the eigenvector is perpendicular to them.
    let (u, w) = if (a - low).abs() >= (d - low).abs() {
        (-b, a - low)
    } else {
        (d - low, -b)
    };
    let norm = (u * u + w * w).sqrt();
    let (u, w) = if norm > 0.0 {
        (u / norm, w / norm)
    } else if a <= d {
        (1.0, 0.0)
    } else {
        (0.0, 1.0)
    };
    let values = Vector::<D>::from_fn(|k, _| if k == 0 { low } else { high });
    let column = [[u, w], [-w, u]];
    let vectors = Matrix::<D>::from_fn(|r, c| column[c][r]);
    (values, vectors)
}

/// Smallest eigenvalue of sym(E): ≈ 1 in the bulk, → 0 at a free surface (Marrone 2010).
pub fn lambda_min<const D: usize>(e: &Matrix<D>) -> f64 {
    let sym = (e + e.transpose()) * 0.5;
    symmetric_eigen(&sym).0[0]
}

/// B_i from E_i with the clamp of docs/theory.md (2.6): identity where λ_min(sym E_i) <
/// `lambda_clamp` (sparse or one-sided neighbourhoods), E_i⁻¹ otherwise. Since
/// |E x| ≥ λ_min |x|, ‖B_i‖ ≤ 1/`lambda_clamp`.
pub fn clamped_inverse<const D: usize>(e: &Matrix<D>, lambda: f64, lambda_clamp: f64) -> Matrix<D> {
    if lambda < lambda_clamp {
        return Matrix::<D>::identity();
    }
    e.try_inverse().unwrap_or_else(Matrix::<D>::identity)
}

/// λ_min(sym E) on a cell-centred lattice (ω = Δx^d) below a flat free surface, for the first
/// layer, the second layer and the bulk: the reference values from which free-surface
/// thresholds are derived for a kernel and h/Δx (docs/theory.md §2.4, §6.4).
pub fn lattice_surface_lambdas<K: crate::operators::kernel::Kernel, const D: usize>(
    h_over_dx: f64,
) -> [f64; 3] {
    let kernel = crate::operators::kernel::SmoothingKernel::<K, D>::new(h_over_dx);
    let reach = (2.0 * h_over_dx).ceil() as i64 + 1;
    let lambda_at = |depth: i64| {
        let mut e = Matrix::<D>::zeros();
        // The last axis is vertical, fluid at k ≤ 0.
        for offset in crate::operators::kernel::lattice_offsets::<D>(reach) {
            if offset[D - 1] > depth as f64 {
                continue;
            }
            // x_i − x_j = −offset; E += ω ∇W_ij ⊗ (x_j − x_i) with Δx = ω = 1.
            let grad = kernel.gradient(&-offset);
            e += grad * offset.transpose();
        }
        lambda_min(&e)
    };
    [lambda_at(0), lambda_at(1), lambda_at(reach + 1)]
}

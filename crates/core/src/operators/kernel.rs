//! Smoothing kernels (docs/theory.md §2.1): W(r, h) = α_d h^{-d} w(r/h), support radius 2h.

use nalgebra::SVector;

/// A radial smoothing kernel shape w(q), q = r/h ∈ [0, 2], and its normalisation.
pub trait Kernel: Copy + Send + Sync + 'static {
    /// Name used in case files and output.
    const NAME: &'static str;
    /// Unnormalised shape w(q); zero for q ≥ 2.
    fn shape(q: f64) -> f64;
    /// dw/dq; zero for q ≥ 2.
    fn shape_derivative(q: f64) -> f64;
    /// Normalisation α_d such that ∫ α_d h^{-d} w(|x|/h) dx = 1 in dimension `d`.
    fn normalisation(d: usize) -> f64;
}

/// Wendland C2: H. Wendland (1995), "Piecewise polynomial, positive definite and compactly
/// supported radial functions of minimal degree", Adv. Comput. Math. 4, 389–396,
/// doi:10.1007/BF02123482. The default in 2D, free of the pairing instability.
#[derive(Clone, Copy, Debug, Default)]
pub struct WendlandC2;

/// Wendland C4 (Wendland 1995, as above): smoother, the recommended kernel in 3D.
#[derive(Clone, Copy, Debug, Default)]
pub struct WendlandC4;

/// Cubic B-spline: J. J. Monaghan, J. C. Lattanzio (1985), "A refined particle method for
/// astrophysical problems", Astron. Astrophys. 149, 135–143.
#[derive(Clone, Copy, Debug, Default)]
pub struct CubicSpline;

impl Kernel for WendlandC2 {
    const NAME: &'static str = "wendland_c2";
    fn shape(q: f64) -> f64 {
        if q >= 2.0 {
            return 0.0;
        }
        let a = 1.0 - 0.5 * q;
        a * a * a * a * (2.0 * q + 1.0)
    }
    fn shape_derivative(q: f64) -> f64 {
        if q >= 2.0 {
            return 0.0;
        }
        let a = 1.0 - 0.5 * q;
        -5.0 * q * a * a * a
    }
    fn normalisation(d: usize) -> f64 {
        match d {
            1 => 3.0 / 4.0,
            2 => 7.0 / (4.0 * std::f64::consts::PI),
            _ => 21.0 / (16.0 * std::f64::consts::PI),
        }
    }
}

impl Kernel for WendlandC4 {
    const NAME: &'static str = "wendland_c4";
    fn shape(q: f64) -> f64 {
        if q >= 2.0 {
            return 0.0;
        }
        let a = 1.0 - 0.5 * q;
        let a3 = a * a * a;
        a3 * a3 * (35.0 / 12.0 * q * q + 3.0 * q + 1.0)
    }
    fn shape_derivative(q: f64) -> f64 {
        if q >= 2.0 {
            return 0.0;
        }
        let a = 1.0 - 0.5 * q;
        let a5 = a * a * a * a * a;
        -14.0 / 3.0 * q * (1.0 + 2.5 * q) * a5
    }
    fn normalisation(d: usize) -> f64 {
        match d {
            1 => 27.0 / 32.0,
            2 => 9.0 / (4.0 * std::f64::consts::PI),
            _ => 495.0 / (256.0 * std::f64::consts::PI),
        }
    }
}

impl Kernel for CubicSpline {
    const NAME: &'static str = "cubic_spline";
    fn shape(q: f64) -> f64 {
        if q < 1.0 {
            1.0 - 1.5 * q * q + 0.75 * q * q * q
        } else if q < 2.0 {
            let a = 2.0 - q;
            0.25 * a * a * a
        } else {
            0.0
        }
    }
    fn shape_derivative(q: f64) -> f64 {
        if q < 1.0 {
            -3.0 * q + 2.25 * q * q
        } else if q < 2.0 {
            let a = 2.0 - q;
            -0.75 * a * a
        } else {
            0.0
        }
    }
    fn normalisation(d: usize) -> f64 {
        match d {
            1 => 2.0 / 3.0,
            2 => 10.0 / (7.0 * std::f64::consts::PI),
            _ => 1.0 / std::f64::consts::PI,
        }
    }
}

/// A kernel bound to a smoothing length `h` in dimension `D`, with the factors precomputed.
#[derive(Clone, Copy, Debug)]
pub struct SmoothingKernel<K: Kernel, const D: usize> {
    h: f64,
    inv_h: f64,
    value_factor: f64,
    gradient_factor: f64,
    _kernel: std::marker::PhantomData<K>,
}

impl<K: Kernel, const D: usize> SmoothingKernel<K, D> {
    /// Binds kernel `K` to smoothing length `h` (support radius 2h).
    pub fn new(h: f64) -> Self {
        let alpha = K::normalisation(D);
        let hd = h.powi(D as i32);
        Self {
            h,
            inv_h: 1.0 / h,
            value_factor: alpha / hd,
            gradient_factor: alpha / (hd * h),
            _kernel: std::marker::PhantomData,
        }
    }

    /// Smoothing length h.
    pub fn h(&self) -> f64 {
        self.h
    }

    /// Support radius 2h.
    pub fn support(&self) -> f64 {
        2.0 * self.h
    }

    /// W(r, h).
    #[inline]
    pub fn value(&self, r: f64) -> f64 {
        self.value_factor * K::shape(r * self.inv_h)
    }

    /// (1/r) dW/dr, so that ∇W_ij = this × (x_i − x_j) (docs/theory.md (2.1)); zero at r = 0.
    #[inline]
    pub fn gradient_over_r(&self, r: f64) -> f64 {
        if r <= 0.0 {
            return 0.0;
        }
        self.gradient_factor * K::shape_derivative(r * self.inv_h) / r
    }

    /// ∇_{x_i} W(x_i − x_j) for `rij` = x_i − x_j; it points from i towards j.
    #[inline]
    pub fn gradient(&self, rij: &SVector<f64, D>) -> SVector<f64, D> {
        rij * self.gradient_over_r(rij.norm())
    }
}

/// The offsets k ≠ 0 of the unit lattice Z^D with |k_a| ≤ `reach` on every axis: a particle's
/// neighbours on the cell-centred lattice of spacing 1, for lattice reference values.
pub fn lattice_offsets<const D: usize>(reach: i64) -> impl Iterator<Item = SVector<f64, D>> {
    let side = (2 * reach + 1) as usize;
    (0..side.pow(D as u32)).filter_map(move |flat| {
        let mut k = flat;
        let offset = SVector::<f64, D>::from_fn(|_, _| {
            let c = (k % side) as i64 - reach;
            k /= side;
            c as f64
        });
        (offset.norm() > 0.0).then_some(offset)
    })
}

/// The geometric constant C = h Σ_j ω_j |∇W_ij| of docs/theory.md (2.8) on the cell-centred
/// lattice (ω = Δx^D) for kernel `K` at `h_over_dx`: the constant of the γ-SPH-ALE step rule.
pub fn lattice_geometric_constant<K: Kernel, const D: usize>(h_over_dx: f64) -> f64 {
    let kernel = SmoothingKernel::<K, D>::new(h_over_dx);
    let reach = (2.0 * h_over_dx).ceil() as i64;
    let sum: f64 = lattice_offsets::<D>(reach)
        .map(|k| kernel.gradient(&k).norm())
        .sum();
    h_over_dx * sum
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table of docs/theory.md §2.6.
    #[test]
    fn lattice_geometric_constants_match_the_table() {
        let cases = [
            (lattice_geometric_constant::<WendlandC2, 2>(1.33), 2.07),
            (lattice_geometric_constant::<WendlandC2, 2>(2.0), 2.26),
            (lattice_geometric_constant::<WendlandC4, 2>(1.33), 2.28),
            (lattice_geometric_constant::<CubicSpline, 2>(1.33), 2.03),
            (lattice_geometric_constant::<WendlandC2, 3>(1.33), 2.82),
            (lattice_geometric_constant::<CubicSpline, 3>(1.2), 2.65),
        ];
        for (c, table) in cases {
            assert!((c - table).abs() < 0.01, "{c} against {table}");
        }
    }

    /// ∫ W dV by a midpoint rule on a fine lattice covering the support.
    fn lattice_integral<K: Kernel, const D: usize>(n: usize) -> f64 {
        let kernel = SmoothingKernel::<K, D>::new(1.0);
        let dx = 4.0 / n as f64;
        let total = n.pow(D as u32);
        let mut sum = 0.0;
        for flat in 0..total {
            let mut r = SVector::<f64, D>::zeros();
            let mut k = flat;
            for a in 0..D {
                r[a] = -2.0 + (k % n) as f64 * dx + 0.5 * dx;
                k /= n;
            }
            sum += kernel.value(r.norm());
        }
        sum * dx.powi(D as i32)
    }

    fn check_normalised<K: Kernel>() {
        let i2 = lattice_integral::<K, 2>(400);
        let i3 = lattice_integral::<K, 3>(120);
        assert!((i2 - 1.0).abs() < 1e-4, "{} 2D integral {i2}", K::NAME);
        assert!((i3 - 1.0).abs() < 1e-3, "{} 3D integral {i3}", K::NAME);
    }

    #[test]
    fn kernels_integrate_to_one() {
        check_normalised::<WendlandC2>();
        check_normalised::<WendlandC4>();
        check_normalised::<CubicSpline>();
    }

    fn check_derivative<K: Kernel>() {
        for i in 1..200 {
            let q = i as f64 * 0.01;
            let e = 1e-6;
            let fd = (K::shape(q + e) - K::shape(q - e)) / (2.0 * e);
            assert!(
                (fd - K::shape_derivative(q)).abs() < 1e-6,
                "{} at q={q}: {fd} vs {}",
                K::NAME,
                K::shape_derivative(q)
            );
        }
        assert_eq!(K::shape(2.0), 0.0);
        assert_eq!(K::shape_derivative(2.0), 0.0);
    }

    #[test]
    fn derivatives_match_finite_differences() {
        check_derivative::<WendlandC2>();
        check_derivative::<WendlandC4>();
        check_derivative::<CubicSpline>();
    }

    #[test]
    fn gradient_points_towards_neighbour() {
        let k = SmoothingKernel::<WendlandC2, 2>::new(0.1);
        let rij = SVector::<f64, 2>::new(0.05, 0.0); // j sits at −x from i
        let g = k.gradient(&rij);
        assert!(g[0] < 0.0 && g[1] == 0.0);
    }
}

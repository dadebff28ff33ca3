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
    /// (1/q) dw/dq, which the neighbour rows store for every pair: a polynomial where dw/dq
    /// has a factor q (the Wendland kernels), so that no division is needed.
    fn shape_derivative_over_q(q: f64) -> f64 {
        Self::shape_derivative(q) / q
    }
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
    fn shape_derivative_over_q(q: f64) -> f64 {
        if q >= 2.0 {
            return 0.0;
        }
        let a = 1.0 - 0.5 * q;
        -5.0 * a * a * a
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
    fn shape_derivative_over_q(q: f64) -> f64 {
        if q >= 2.0 {
            return 0.0;
        }
        let a = 1.0 - 0.5 * q;
        let a5 = a * a * a * a * a;
        -14.0 / 3.0 * (1.0 + 2.5 * q) * a5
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
    fn shape_derivative_over_q(q: f64) -> f64 {
        if q < 1.0 {
            -3.0 + 2.25 * q
        } else if q < 2.0 {
            let a = 2.0 - q;
            -0.75 * a * a / q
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
    /// α_d h^{-d-2}: (1/r) dW/dr = this × (1/q) dw/dq.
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
            gradient_factor: alpha / (hd * h * h),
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
        // (1/r) dW/dr = α_d h^{-d-1} w'(q) / (q h): no division by r per pair.
        self.gradient_factor * K::shape_derivative_over_q(r * self.inv_h)
    }

    /// ∇_{x_i} W(x_i − x_j) for `rij` = x_i − x_j; it points from i towards j.
    #[inline]
    pub fn gradient(&self, rij: &SVector<f64, D>) -> SVector<f64, D> {
        rij * self.gradient_over_r(rij.norm())
    }
}

/// The case's kernel bound to h, chosen at run time. The schemes are not generic over the
/// kernel: kernel values are computed only where the neighbour rows are filled (each entry keeps
/// W_ij and (1/r) dW/dr), so one `match` per fill ([`with_kernel!`]) picks a loop compiled for
/// that kernel, and the build holds a third of the schemes it would otherwise.
#[derive(Clone, Copy, Debug)]
pub enum AnyKernel<const D: usize> {
    /// [`WendlandC2`].
    WendlandC2(SmoothingKernel<WendlandC2, D>),
    /// [`WendlandC4`].
    WendlandC4(SmoothingKernel<WendlandC4, D>),
    /// [`CubicSpline`].
    CubicSpline(SmoothingKernel<CubicSpline, D>),
}

/// Runs `$body` with `$k` bound to the [`SmoothingKernel`] inside an [`AnyKernel`]: the body is
/// compiled once per kernel, the match taken once.
#[macro_export]
macro_rules! with_kernel {
    ($kernel:expr, $k:ident => $body:expr) => {
        match $kernel {
            $crate::operators::kernel::AnyKernel::WendlandC2($k) => $body,
            $crate::operators::kernel::AnyKernel::WendlandC4($k) => $body,
            $crate::operators::kernel::AnyKernel::CubicSpline($k) => $body,
        }
    };
}

impl<const D: usize> AnyKernel<D> {
    /// Smoothing length h.
    pub fn h(&self) -> f64 {
        with_kernel!(self, k => k.h())
    }

    /// Support radius 2h.
    pub fn support(&self) -> f64 {
        2.0 * self.h()
    }

    /// W(r, h), for the few evaluations outside the neighbour rows (W(0), probes).
    pub fn value(&self, r: f64) -> f64 {
        with_kernel!(self, k => k.value(r))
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

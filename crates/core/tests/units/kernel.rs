use nalgebra::SVector;
use sphale_core::operators::kernel::*;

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
    assert_eq!(K::shape_derivative_over_q(2.0), 0.0);
    // The division-free (1/q) dw/dq the rows store.
    for i in 1..=250 {
        let q = i as f64 * 0.008;
        let (over, direct) = (K::shape_derivative_over_q(q), K::shape_derivative(q) / q);
        assert!(
            (over - direct).abs() <= 1e-13 * direct.abs().max(1.0),
            "{} at q={q}: {over} vs {direct}",
            K::NAME
        );
    }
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

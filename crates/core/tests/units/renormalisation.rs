use proptest::prelude::*;
use sphale_core::Matrix;
use sphale_core::operators::renormalisation::*;

#[test]
fn jacobi_recovers_eigenpairs() {
    let m = Matrix::<3>::new(4.0, 1.0, 0.5, 1.0, 3.0, -0.2, 0.5, -0.2, 1.0);
    let (vals, vecs) = symmetric_eigen(&m);
    assert!(vals[0] <= vals[1] && vals[1] <= vals[2]);
    for k in 0..3 {
        let v = vecs.column(k).into_owned();
        assert!((m * v - v * vals[k]).norm() < 1e-12);
    }
    assert!(((vals[0] + vals[1] + vals[2]) - 8.0).abs() < 1e-12);
}

/// The 2 × 2 closed form: ascending eigenvalues, orthonormal eigenvectors with M v = λ v, also
/// for E matrices near the identity (the bulk), with a vanishing off-diagonal or equal diagonal.
fn check_eigen_2(m: Matrix<2>) {
    let (vals, vecs) = symmetric_eigen(&m);
    let scale = m.norm().max(1e-300);
    assert!(vals[0] <= vals[1], "{vals}");
    assert!((vecs.transpose() * vecs - Matrix::<2>::identity()).norm() < 1e-13);
    for k in 0..2 {
        let v = vecs.column(k).into_owned();
        assert!(
            (m * v - v * vals[k]).norm() <= 1e-13 * scale,
            "{m} {vals} {vecs}"
        );
    }
}

#[test]
fn closed_form_2d_handles_degenerate_matrices() {
    check_eigen_2(Matrix::<2>::identity());
    check_eigen_2(Matrix::<2>::new(1.0, 1e-17, 1e-17, 1.0));
    check_eigen_2(Matrix::<2>::new(0.5, 0.0, 0.0, 2.0));
    check_eigen_2(Matrix::<2>::new(1.0, 0.3, 0.3, 1.0));
    check_eigen_2(Matrix::<2>::zeros());
    let (vals, vecs) = symmetric_eigen(&Matrix::<2>::new(2.0, 0.0, 0.0, 0.5));
    assert_eq!((vals[0], vals[1]), (0.5, 2.0));
    assert_eq!(vecs.column(0).abs(), nalgebra::Vector2::new(0.0, 1.0));
}

proptest! {
    #[test]
    fn closed_form_2d_is_an_eigendecomposition(a in -3.0f64..3.0, b in -2.0f64..2.0, d in -3.0f64..3.0, near in 0.0f64..1.0) {
        check_eigen_2(Matrix::<2>::new(a, b, b, d));
        // Near-identity E of the bulk: tiny off-diagonal and diagonal spread.
        let e = 1e-9 * near;
        check_eigen_2(Matrix::<2>::new(1.0 + e * a, e * b, e * b, 1.0 + e * d));
    }
}

/// The prototype's lattice values at h/Δx = 1.33, Wendland C2, 2D (docs/theory.md §2.4).
#[test]
fn surface_lambdas_match_the_prototype() {
    let [surface, second, bulk] =
        lattice_surface_lambdas::<sphale_core::operators::kernel::WendlandC2, 2>(1.33);
    assert!((surface - 0.49).abs() < 0.01, "{surface}");
    assert!((second - 0.896).abs() < 0.005, "{second}");
    assert!((bulk - 0.979).abs() < 0.005, "{bulk}");
}

#[test]
fn clamp_falls_back_to_identity() {
    let e = Matrix::<2>::new(0.3, 0.0, 0.0, 1.0);
    assert_eq!(
        clamped_inverse(&e, lambda_min(&e), 0.4),
        Matrix::<2>::identity()
    );
    let e = Matrix::<2>::new(0.8, 0.1, 0.0, 1.0);
    let b = clamped_inverse(&e, lambda_min(&e), 0.4);
    assert!((b * e - Matrix::<2>::identity()).norm() < 1e-14);
}

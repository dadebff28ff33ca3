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
    let (v2, _) = symmetric_eigen(&Matrix::<2>::new(2.0, 0.0, 0.0, 0.5));
    assert_eq!((v2[0], v2[1]), (0.5, 2.0));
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

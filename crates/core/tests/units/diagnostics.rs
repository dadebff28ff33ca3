use sphale_core::Vector;
use sphale_core::io::diagnostics::*;

/// A lattice rectangle of `nx × ny` unit-mass particles centred at `centre`, rotating
/// rigidly with v = ω ẑ × (x − centre) → (−ω y, ω x).
fn rectangle(nx: usize, ny: usize, centre: Vector<2>, omega: f64) -> Shape<2> {
    let mut x = Vec::new();
    for i in 0..nx {
        for j in 0..ny {
            let r = Vector::<2>::new(
                i as f64 - 0.5 * (nx - 1) as f64,
                j as f64 - 0.5 * (ny - 1) as f64,
            );
            x.push(centre + r);
        }
    }
    let v: Vec<_> = x
        .iter()
        .map(|xi| {
            let r = xi - centre;
            Vector::<2>::new(-omega * r[1], omega * r[0])
        })
        .collect();
    Shape::of(&x, &v, &vec![1.0; x.len()])
}

#[test]
fn rigid_rotation_of_a_rectangle() {
    let (nx, ny, omega) = (40, 20, 0.7);
    let s = rectangle(nx, ny, Vector::<2>::new(3.0, -1.0), omega);
    // Σ r² over a centred lattice of n points with unit spacing is n (n² − 1)/12 per axis.
    let sum_sq = |n: usize, other: usize| (n * (n * n - 1)) as f64 / 12.0 * other as f64;
    let (ixx, iyy) = (sum_sq(nx, ny), sum_sq(ny, nx));
    assert!((s.angular_momentum[2] - omega * (ixx + iyy)).abs() < 1e-9 * (ixx + iyy));
    assert_eq!(s.angular_momentum[..2], [0.0, 0.0]);
    assert!((s.aspect_ratio - (ixx / iyy).sqrt()).abs() < 1e-12);
    let corner = 0.5 * (((nx - 1) * (nx - 1) + (ny - 1) * (ny - 1)) as f64).sqrt();
    assert!((s.r_max - corner).abs() < 1e-12);
    assert!(s.momentum.norm() < 1e-9);
    assert!((s.kinetic - 0.5 * omega * omega * (ixx + iyy)).abs() < 1e-9 * ixx);
}

#[test]
fn a_square_has_aspect_ratio_one() {
    let s = rectangle(16, 16, Vector::<2>::zeros(), 1.0);
    assert!((s.aspect_ratio - 1.0).abs() < 1e-12);
}

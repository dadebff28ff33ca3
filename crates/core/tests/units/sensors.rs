use sphale_core::Vector;
use sphale_core::boundary::sensors::*;
use std::f64::consts::PI;

fn integral_2d(radius: f64) -> f64 {
    let k = 20_000;
    let dt = 2.0 * radius / k as f64;
    (0..k)
        .map(|i| weight::<2>((-radius + (i as f64 + 0.5) * dt).abs(), radius) * dt)
        .sum()
}

#[test]
fn the_weights_integrate_to_one() {
    assert!((integral_2d(0.3) - 1.0).abs() < 1e-6);
    let (k, radius) = (4000, 0.7);
    let dr = radius / k as f64;
    let disc: f64 = (0..k)
        .map(|i| {
            let r = (i as f64 + 0.5) * dr;
            weight::<3>(r, radius) * 2.0 * PI * r * dr
        })
        .sum();
    assert!((disc - 1.0).abs() < 1e-6);
}

/// A uniform load p on a floor (normal +y), as pairs spread along it at spacing dx, each
/// pushing p·dx downwards, reads p; a second face (a wall at x = 0, normal +x) next to it
/// does not count, the corner's diagonal loads count for both faces by their share along each
/// normal, and a sensor away from every load reads 0.
#[test]
fn a_uniform_load_reads_its_pressure_and_other_faces_do_not_count() {
    let (p, dx) = (3.0, 0.01);
    let mut loads: Vec<WallLoad<2>> = (0..400)
        .map(|k| WallLoad {
            at: Vector::<2>::new(0.005 + k as f64 * dx, -0.002),
            normal: Vector::<2>::new(0.0, 1.0),
            force: Vector::<2>::new(0.0, -p * dx),
        })
        .collect();
    loads.extend((0..50).map(|k| WallLoad {
        at: Vector::<2>::new(-0.002, 0.005 + k as f64 * dx),
        normal: Vector::<2>::new(1.0, 0.0),
        force: Vector::<2>::new(-7.0 * dx, 0.0),
    }));
    let same = |d| d;
    let (up, right) = (Vector::<2>::new(0.0, 1.0), Vector::<2>::new(1.0, 0.0));
    let reading = wall_pressure(&loads, &Vector::<2>::new(2.0, 0.0), &up, 0.05, same);
    assert!((reading - p).abs() < 1e-3 * p, "{reading}");
    let side = wall_pressure(&loads, &Vector::<2>::new(0.0, 0.3), &right, 0.05, same);
    assert!((side - 7.0).abs() < 1e-2, "{side}");
    // One corner load (normal diagonal) pushing (−1, −2): the floor reads its 2, the wall its 1.
    let corner = [WallLoad {
        at: Vector::<2>::new(0.0, 0.0),
        normal: Vector::<2>::new(1.0, 1.0).normalize(),
        force: Vector::<2>::new(-1.0, -2.0),
    }];
    let at_corner = Vector::<2>::new(0.0, 0.0);
    let (floor, wall) = (
        wall_pressure(&corner, &at_corner, &up, 0.05, same),
        wall_pressure(&corner, &at_corner, &right, 0.05, same),
    );
    assert!((floor / wall - 2.0).abs() < 1e-12, "{floor} {wall}");
    assert_eq!(wall_pressure(&[], &at_corner, &right, 0.05, same), 0.0);
}

/// A uniform load of 1 Pa on a face at x = 0 (normal +x) made of point loads on a square
/// grid of spacing `dx` over [−1, 1]², each carrying dx² of it.
fn face(x: f64, dx: f64, p: f64) -> Vec<WallLoad<3>> {
    let n = (2.0 / dx).round() as i64;
    let mut loads = Vec::new();
    for a in 0..n {
        for b in 0..n {
            let (y, z) = (-1.0 + (a as f64 + 0.5) * dx, -1.0 + (b as f64 + 0.5) * dx);
            loads.push(WallLoad {
                at: Vector::<3>::new(x, y, z),
                normal: Vector::<3>::new(1.0, 0.0, 0.0),
                force: Vector::<3>::new(-p * dx * dx, 0.0, 0.0),
            });
        }
    }
    loads
}

#[test]
fn a_sensor_reads_its_own_face_not_a_parallel_one_behind_it() {
    let dx = 0.02;
    // Its own face at x = 0 carries 1000 Pa; another facing the same way 0.5 behind it
    // (a tank wall behind a box) 3000 Pa.
    let mut loads = face(0.0, dx, 1000.0);
    loads.extend(face(-0.5, dx, 3000.0));
    let n = Vector::<3>::new(1.0, 0.0, 0.0);
    let read = wall_pressure(&loads, &Vector::<3>::new(0.0, 0.1, -0.2), &n, 0.1, |d| d);
    assert!((read - 1000.0).abs() < 1.0, "reads {read}");
    // And the one behind reads its own load.
    let read = wall_pressure(&loads, &Vector::<3>::new(-0.5, 0.1, -0.2), &n, 0.1, |d| d);
    assert!((read - 3000.0).abs() < 3.0, "reads {read}");
}

use sphale_core::Vector;
use sphale_core::boundary::mirror::*;

fn unit_box(no_slip: bool) -> Vec<MirrorPlane<2>> {
    let inf = Vector::<2>::repeat(f64::INFINITY);
    let (lo, hi) = (Vector::<2>::zeros(), Vector::<2>::repeat(1.0));
    let mut planes = Vec::new();
    for a in 0..2 {
        for (point, sign) in [(lo, 1.0), (hi, -1.0)] {
            let mut n = Vector::<2>::zeros();
            n[a] = sign;
            planes.push(MirrorPlane::new(point, n, no_slip, -inf, inf));
        }
    }
    planes
}

#[test]
fn a_particle_in_a_corner_has_two_wall_images_and_one_corner_image() {
    let planes = unit_box(false);
    let mut out = Vec::new();
    ghosts(
        &planes,
        &[Vector::<2>::new(0.1, 0.2), Vector::<2>::new(0.5, 0.5)],
        0.5,
        &mut out,
    );
    let at: Vec<[f64; 2]> = out.iter().map(|g| [g.x[0], g.x[1]]).collect();
    assert_eq!(at.len(), 3, "{at:?}");
    for expected in [[-0.1, 0.2], [0.1, -0.2], [-0.1, -0.2]] {
        assert!(
            at.iter()
                .any(|x| (x[0] - expected[0]).abs() < 1e-15 && (x[1] - expected[1]).abs() < 1e-15),
            "no ghost at {expected:?} in {at:?}"
        );
    }
    let v = Vector::<2>::new(1.0, 2.0);
    let corner = out.iter().find(|g| g.x[0] < 0.0 && g.x[1] < 0.0).unwrap();
    // Free slip: each reflection reverses one component; the corner image both.
    assert_eq!(corner.velocity * v, -v);
    let side = out.iter().find(|g| g.x[0] < 0.0 && g.x[1] > 0.0).unwrap();
    assert_eq!(side.velocity * v, Vector::<2>::new(-1.0, 2.0));
    assert!((corner.normal - Vector::<2>::new(1.0, 1.0).normalize()).norm() < 1e-15);
    assert!(out.iter().all(|g| g.source == 0));
}

#[test]
fn no_slip_images_reverse_the_whole_velocity_and_far_particles_have_none() {
    let planes = unit_box(true);
    let mut out = Vec::new();
    ghosts(&planes, &[Vector::<2>::new(0.5, 0.05)], 0.2, &mut out);
    assert_eq!(out.len(), 1);
    assert_eq!(
        out[0].velocity * Vector::<2>::new(1.0, 2.0),
        Vector::<2>::new(-1.0, -2.0)
    );
    assert!((out[0].x - Vector::<2>::new(0.5, -0.05)).norm() < 1e-15);
    ghosts(&planes, &[Vector::<2>::new(0.5, 0.25)], 0.2, &mut out);
    assert!(
        out.is_empty(),
        "a particle 0.25 from the wall is out of a 0.2 support"
    );
}

#[test]
fn a_particle_in_a_3d_corner_has_seven_images() {
    let inf = Vector::<3>::repeat(f64::INFINITY);
    let planes: Vec<MirrorPlane<3>> = (0..3)
        .map(|a| {
            let mut n = Vector::<3>::zeros();
            n[a] = 1.0;
            MirrorPlane::new(Vector::<3>::zeros(), n, false, -inf, inf)
        })
        .collect();
    let mut out = Vec::new();
    let x = Vector::<3>::new(0.1, 0.2, 0.3);
    ghosts(&planes, &[x], 0.5, &mut out);
    assert_eq!(out.len(), 7);
    // Every sign pattern but (+, +, +) once, with the matching velocity map.
    for signs in 1..8usize {
        let flip = |a: usize| if signs >> a & 1 == 1 { -1.0 } else { 1.0 };
        let image = Vector::<3>::from_fn(|a, _| flip(a) * x[a]);
        let g = out.iter().find(|g| (g.x - image).norm() < 1e-15);
        let g = g.unwrap_or_else(|| panic!("no image at {image:?}"));
        assert_eq!(
            g.velocity * Vector::<3>::repeat(1.0),
            Vector::<3>::from_fn(|a, _| flip(a))
        );
        assert!((g.x - x - g.offset).norm() < 1e-15);
    }
}

#[test]
fn an_inclined_plane_mirrors_along_its_normal() {
    let n = Vector::<2>::new(-1.0, 1.0).normalize();
    let inf = Vector::<2>::repeat(f64::INFINITY);
    let plane = MirrorPlane::new(Vector::<2>::zeros(), n, false, -inf, inf);
    let mut out = Vec::new();
    ghosts(&[plane], &[Vector::<2>::new(0.0, 0.1)], 0.5, &mut out);
    assert_eq!(out.len(), 1);
    assert!((out[0].x - Vector::<2>::new(0.1, 0.0)).norm() < 1e-15);
    // The normal velocity reverses, the tangential one stays.
    let v = out[0].velocity * Vector::<2>::new(0.0, 1.0);
    assert!((v - Vector::<2>::new(1.0, 0.0)).norm() < 1e-15);
}

use sphale_core::Vector;
use sphale_core::boundary::walls::Slip;
use sphale_core::case::spec::Side;
use sphale_core::case::spec::{SlipKind, WallModel, WallSpec};
use sphale_core::case::wall_lattice::*;

fn tank(open: Vec<Side>) -> WallSpec {
    WallSpec::Tank {
        min: vec![0.0, 0.0],
        max: vec![1.0, 0.5],
        open,
        slip: SlipKind::Free,
        model: WallModel::Particles,
    }
}

#[test]
fn closed_tank_is_a_shell_of_whole_layers() {
    let w = wall_particles::<2>(&tank(vec![]), 0.1, 3, None);
    // (10 + 6) × (5 + 6) lattice minus the 10 × 5 inside.
    assert_eq!(w.len(), 16 * 11 - 50);
    for p in &w {
        let outside = p.x[0] < 0.0 || p.x[0] > 1.0 || p.x[1] < 0.0 || p.x[1] > 0.5;
        assert!(outside, "wall particle inside the tank at {:?}", p.x);
        assert!((p.normal.norm() - 1.0).abs() < 1e-12);
        // The normal points back towards the inside.
        let gap = |x: Vector<2>| {
            let d = Vector::<2>::new(x[0].clamp(0.0, 1.0) - x[0], x[1].clamp(0.0, 0.5) - x[1]);
            d.norm()
        };
        assert!(gap(p.x + p.normal * 1e-3) < gap(p.x));
    }
    let below = w
        .iter()
        .find(|p| p.x[0] > 0.0 && p.x[0] < 1.0 && p.x[1] < 0.0)
        .unwrap();
    assert_eq!(below.normal, Vector::<2>::new(0.0, 1.0));
    assert!(w.iter().all(|p| (p.omega - 0.01).abs() < 1e-15));
}

#[test]
fn a_mirror_tank_is_its_closed_faces_and_lays_no_particles() {
    let wall = WallSpec::Tank {
        min: vec![0.0, 0.0],
        max: vec![1.0, 0.5],
        open: vec![Side::YMax],
        slip: SlipKind::NoSlip,
        model: WallModel::Mirror,
    };
    assert!(wall_particles::<2>(&wall, 0.1, 3, None).is_empty());
    let planes = mirror_planes::<2>(&wall, 0.2, &Vector::<2>::new(0.5, 0.25));
    let normals: Vec<[f64; 2]> = planes.iter().map(|p| [p.normal[0], p.normal[1]]).collect();
    assert_eq!(normals, vec![[1.0, 0.0], [-1.0, 0.0], [0.0, 1.0]]);
    // The floor mirrors particles up to a support beyond the side walls (corner images).
    assert_eq!((planes[2].lo[0], planes[2].hi[0]), (-0.2, 1.2));
    assert_eq!(
        planes[2].velocity * Vector::<2>::new(1.0, 1.0),
        Vector::<2>::new(-1.0, -1.0)
    );
}

#[test]
fn a_plane_wall_faces_the_fluid() {
    let wall = WallSpec::Plane {
        through: vec![vec![0.0, 0.0], vec![1.0, 1.0]],
        slip: SlipKind::Free,
    };
    for (side, expected) in [((0.0, 1.0), -1.0), ((1.0, 0.0), 1.0)] {
        let planes = mirror_planes::<2>(&wall, 0.2, &Vector::<2>::new(side.0, side.1));
        let n = planes[0].normal;
        assert!((n - Vector::<2>::new(expected, -expected) / 2f64.sqrt()).norm() < 1e-15);
    }
    assert!(plane_normal::<2>(&[vec![1.0, 1.0], vec![1.0, 1.0]]).is_none());
    let n = plane_normal::<3>(&[
        vec![0.0, 0.0, 0.0],
        vec![1.0, 0.0, 0.0],
        vec![0.0, 1.0, 0.0],
    ]);
    assert_eq!(n.unwrap(), Vector::<3>::new(0.0, 0.0, 1.0));
}

#[test]
fn open_top_has_no_lid() {
    let w = wall_particles::<2>(&tank(vec![Side::YMax]), 0.1, 3, None);
    assert_eq!(w.len(), 16 * 8 - 50);
    assert!(w.iter().all(|p| p.x[1] < 0.5));
}

#[test]
fn block_normals_leave_through_the_nearest_face() {
    let b = WallSpec::Block {
        min: vec![0.0, 0.0],
        max: vec![0.4, 0.2],
        slip: SlipKind::NoSlip,
    };
    // Alone in a wide domain: every face is wet.
    let domain: (&[f64], &[f64]) = (&[-1.0, -1.0], &[1.0, 1.0]);
    let solid = solid_block::<2>(&b, std::slice::from_ref(&b), domain, 0.1, [false; 2]);
    let w = wall_particles::<2>(&b, 0.1, 3, solid.as_ref());
    assert_eq!(w.len(), 8);
    let left = w
        .iter()
        .find(|p| (p.x[0] - 0.05).abs() < 1e-12 && (p.x[1] - 0.05).abs() < 1e-12)
        .unwrap();
    assert_eq!(left.normal, Vector::<2>::new(-1.0, 0.0));
    assert!(w.iter().all(|p| p.slip == Slip::NoSlip));
    // A floor of a channel periodic in x: every normal is vertical.
    let periodic = solid_block::<2>(&b, std::slice::from_ref(&b), domain, 0.1, [true, false]);
    let floor = wall_particles::<2>(&b, 0.1, 3, periodic.as_ref());
    let up = floor.iter().filter(|p| p.x[1] > 0.1).count();
    assert!(up > 0);
    for p in &floor {
        let expected = if p.x[1] > 0.1 { 1.0 } else { -1.0 };
        assert_eq!(p.normal, Vector::<2>::new(0.0, expected), "at {:?}", p.x);
    }
}

/// An open-topped, free-slip tank of dummy particles over [min, max].
fn open_tank(min: [f64; 2], max: [f64; 2]) -> WallSpec {
    WallSpec::Tank {
        min: min.to_vec(),
        max: max.to_vec(),
        open: vec![Side::YMax],
        slip: SlipKind::Free,
        model: WallModel::Particles,
    }
}

/// A free-slip block over [min, max].
fn block(min: [f64; 2], max: [f64; 2]) -> WallSpec {
    WallSpec::Block {
        min: min.to_vec(),
        max: max.to_vec(),
        slip: SlipKind::Free,
    }
}

/// The wet faces of `b` among `walls` in the domain [−1, 3]², Δx = 0.05.
fn wet_faces(b: &WallSpec, walls: &[WallSpec]) -> [[bool; 2]; 2] {
    solid_block::<2>(b, walls, (&[-1.0, -1.0], &[3.0, 3.0]), 0.05, [false; 2])
        .unwrap()
        .wet
}

#[test]
fn a_block_on_a_tank_floor_has_no_bottom_face() {
    let on_floor = block([0.8, 0.0], [1.2, 0.3]);
    let walls = [open_tank([0.0, 0.0], [2.0, 1.5]), on_floor.clone()];
    assert_eq!(wet_faces(&on_floor, &walls), [[true, true], [false, true]]);
    // The bottom row faces the sides or up, never down into the floor.
    let dx = 0.05;
    let solid = solid_block::<2>(
        &on_floor,
        &walls,
        (&[-1.0, -1.0], &[3.0, 3.0]),
        dx,
        [false; 2],
    )
    .unwrap();
    let particles = wall_particles::<2>(&on_floor, dx, 3, Some(&solid));
    assert_eq!(particles.len(), 8 * 6);
    assert!(particles.iter().all(|w| w.normal.y >= 0.0));
    let corner = particles
        .iter()
        .find(|w| w.x.x < 0.8 + dx && w.x.y < dx)
        .unwrap();
    assert_eq!(corner.normal, Vector::<2>::new(-1.0, 0.0));
    // A particle that slipped into the block near its foot goes back out sideways.
    let (depth, out) = solid.nearest_face(&Vector::<2>::new(1.15, 0.01));
    assert!((depth - 0.05).abs() < 1e-12 && out == Vector::<2>::new(1.0, 0.0));
    // A block floating clear of the floor keeps its bottom.
    let floating = block([0.8, 0.2], [1.2, 0.3]);
    assert_eq!(wet_faces(&floating, &walls), [[true; 2]; 2]);
}

#[test]
fn a_block_beside_a_tank_keeps_its_faces() {
    // The tank's floor is at y = 0.5 over 0 ≤ x ≤ 1; a block at 2 ≤ x ≤ 2.4 reaching down to
    // y = 0.2 stands outside it, so the floor's level does not dry its bottom.
    let beside = block([2.0, 0.2], [2.4, 0.4]);
    let walls = [open_tank([0.0, 0.5], [1.0, 1.5]), beside.clone()];
    assert_eq!(wet_faces(&beside, &walls), [[true; 2]; 2]);
}

use sphale_core::Vector;
use sphale_core::boundary::mirror::MirrorPlane;
use sphale_core::boundary::walls::*;
use sphale_core::time::integrators::State;

/// Walls of four fluid particles: a floor (y = 0, normal +y) and a solid block [lo, hi]
/// (wet on every face but those listed dry, as (axis, side)).
fn floor_and_block(lo: [f64; 2], hi: [f64; 2], dry: &[(usize, usize)]) -> Walls<2> {
    let v = Vector::<2>::new;
    let mut walls = Walls::<2>::new(4, Vec::new(), Vec::new(), 0.0, Vec::new());
    let unbounded = Vector::<2>::repeat(f64::INFINITY);
    walls.surfaces = vec![MirrorPlane::new(
        v(0.0, 0.0),
        v(0.0, 1.0),
        false,
        -unbounded,
        unbounded,
    )];
    let mut wet = [[true; 2]; 2];
    for &(axis, side) in dry {
        wet[axis][side] = false;
    }
    walls.blocks = vec![Block {
        lo: Vector::<2>::from(lo),
        hi: Vector::<2>::from(hi),
        solid: [true, true],
        wet,
    }];
    walls
}

/// A floor and a solid block [1, 2]²: a particle that has just crossed
/// the floor bounces back, one inside the block leaves through its nearest face, one
/// deeper than the reach behind the floor (gone round it) and one in the fluid stay.
#[test]
fn particles_that_crossed_a_wall_are_put_back() {
    let v = Vector::<2>::new;
    let mut walls = floor_and_block([1.0, 1.0], [2.0, 2.0], &[]);
    walls.reach = 0.1;
    let x = vec![v(0.3, -0.01), v(1.9, 1.4), v(0.5, -0.5), v(0.5, 0.5)];
    let momentum = vec![v(1.0, -2.0), v(3.0, 0.5), v(0.0, -1.0), v(0.0, -1.0)];
    let mut state = State {
        x: x.clone(),
        omega: vec![1.0; 4],
        mass: vec![1.0; 4],
        momentum: momentum.clone(),
        partial: Vec::new(),
    };
    assert_eq!(walls.contain(&mut state), 2);
    assert!((state.x[0] - v(0.3, 0.01)).norm() < 1e-15);
    assert_eq!(state.momentum[0], v(1.0, 2.0));
    // Nearest face of the block: x = 2, 0.1 away; moving out already, so no reversal.
    assert!((state.x[1] - v(2.1, 1.4)).norm() < 1e-15);
    assert_eq!(state.momentum[1], v(3.0, 0.5));
    assert_eq!(state.x[2..], x[2..]);
    assert_eq!(state.momentum[2..], momentum[2..]);
    assert_eq!(state.mass, vec![1.0; 4]);
}

/// A sensor reads the face it stands on: for a block standing on the floor (no bottom face) a
/// point on its side just above the floor is on the side, not the floor, which is nearer than
/// the block's other faces; a point on the top is on the top, one on the floor beside it on
/// the floor.
#[test]
fn a_point_on_a_wall_lies_on_the_nearest_face() {
    let v = Vector::<2>::new;
    let walls = floor_and_block([1.0, 0.0], [2.0, 1.0], &[(1, 0)]);
    for (at, normal) in [
        (v(2.0, 0.03), v(1.0, 0.0)),
        (v(1.0, 0.03), v(-1.0, 0.0)),
        (v(1.97, 1.0), v(0.0, 1.0)),
        (v(2.5, 0.0), v(0.0, 1.0)),
        (v(0.9, 0.0), v(0.0, 1.0)),
    ] {
        assert_eq!(walls.face_normal(&at), Some(normal), "at {at:?}");
    }
    let none = Walls::<2>::new(4, Vec::new(), Vec::new(), 0.0, Vec::new());
    assert_eq!(none.face_normal(&v(0.0, 0.0)), None);
}

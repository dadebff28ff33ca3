//! Wall particles of a `[[wall]]` block on the fluid's cell-centred lattice (crate::boundary::walls), with
//! the normal of each taken from the geometry, so that case files never state normals.

use super::spec::{SlipKind, WallModel, WallSpec};
use crate::Vector;
use crate::boundary::mirror::MirrorPlane;
use crate::boundary::walls::{Block, Slip};

/// One wall particle: position, unit normal into the fluid, volume, slip.
pub struct WallParticle<const D: usize> {
    /// Position.
    pub x: Vector<D>,
    /// Unit normal into the fluid.
    pub normal: Vector<D>,
    /// Volume (that of a fluid lattice cell).
    pub omega: f64,
    /// The wall's slip condition.
    pub slip: Slip,
}

/// The particles of `wall`, `layers` deep behind its surface, spacing as close to `dx` as the
/// box allows (the same rule as the fluid blocks, so a fluid block filling a tank's inside
/// lines up with its walls). A `[[wall]]` block comes with its box ([`solid_block`]), whose
/// wet faces give the normals.
pub fn wall_particles<const D: usize>(
    wall: &WallSpec,
    dx: f64,
    layers: usize,
    block: Option<&Block<D>>,
) -> Vec<WallParticle<D>> {
    let (min, max, slip) = match wall {
        WallSpec::Tank {
            model: WallModel::Mirror,
            ..
        }
        | WallSpec::Plane { .. } => return Vec::new(),
        WallSpec::Tank { min, max, slip, .. } | WallSpec::Block { min, max, slip } => {
            (min, max, slip)
        }
    };
    let slip = match slip {
        SlipKind::Free => Slip::Free,
        SlipKind::NoSlip => Slip::NoSlip,
    };
    let lo = Vector::<D>::from_column_slice(&min[..D]);
    let hi = Vector::<D>::from_column_slice(&max[..D]);
    let counts: [i64; D] = std::array::from_fn(|a| ((hi[a] - lo[a]) / dx).round().max(1.0) as i64);
    let spacing = Vector::<D>::from_fn(|a, _| (hi[a] - lo[a]) / counts[a] as f64);
    let omega: f64 = spacing.iter().product();
    let position =
        |k: &[i64; D]| Vector::<D>::from_fn(|a, _| lo[a] + (k[a] as f64 + 0.5) * spacing[a]);
    // Lattice index range along each axis, and which points belong to the wall.
    let (from, to): ([i64; D], [i64; D]) = match wall {
        WallSpec::Tank { open, .. } => {
            let l = layers as i64;
            let mut from = [-l; D];
            let mut to: [i64; D] = std::array::from_fn(|a| counts[a] + l);
            for side in open {
                let (a, upper) = side.axis();
                if upper {
                    to[a] = counts[a];
                } else {
                    from[a] = 0;
                }
            }
            (from, to)
        }
        WallSpec::Block { .. } | WallSpec::Plane { .. } => ([0; D], counts),
    };
    let mut out = Vec::new();
    let mut k = from;
    loop {
        let inside = (0..D).all(|a| k[a] >= 0 && k[a] < counts[a]);
        let x = position(&k);
        let normal = match wall {
            // Behind a tank wall: towards the nearest point of the inside (diagonal at corners).
            WallSpec::Tank { .. } if !inside => {
                let d = Vector::<D>::from_fn(|a, _| x[a].clamp(lo[a], hi[a]) - x[a]);
                Some(d / d.norm())
            }
            // Inside a block: out through its nearest wet face, counted in lattice rows (the
            // first axis's face where two are equally near, at an edge column).
            WallSpec::Block { .. } => {
                let block = block.expect("a block wall comes with its box");
                let mut nearest: Option<(i64, Vector<D>)> = None;
                for (a, _, sign) in block.wet_faces() {
                    let row = if sign < 0.0 {
                        k[a]
                    } else {
                        counts[a] - 1 - k[a]
                    };
                    if nearest.is_none_or(|(rows, _)| row < rows) {
                        let mut normal = Vector::<D>::zeros();
                        normal[a] = sign;
                        nearest = Some((row, normal));
                    }
                }
                // A block with no wet face meets no fluid and needs no particles.
                nearest.map(|(_, normal)| normal)
            }
            _ => None,
        };
        if let Some(normal) = normal {
            out.push(WallParticle {
                x,
                normal,
                omega,
                slip,
            });
        }
        // Next lattice index (odometer, axis 0 fastest).
        let mut a = 0;
        loop {
            if a == D {
                return out;
            }
            k[a] += 1;
            if k[a] < to[a] {
                break;
            }
            k[a] = from[a];
            a += 1;
        }
    }
}

/// The box of a `[[wall]]` block (None for other walls) among `walls`, in a `domain` (lower
/// and upper corner) with the `periodic` axes. A face lying on or beyond a closed side of a
/// tank the block stands in, or on a non-periodic bound of the domain (within Δx/2: no fluid
/// particle fits between), is dry: the block is solid there, but fluid never meets that face,
/// so no wall particle faces it and no particle is put back through it. Along a periodic axis
/// the block spans the domain (checked by the validation) and has no faces.
pub fn solid_block<const D: usize>(
    wall: &WallSpec,
    walls: &[WallSpec],
    domain: (&[f64], &[f64]),
    dx: f64,
    periodic: [bool; D],
) -> Option<Block<D>> {
    let WallSpec::Block { min, max, .. } = wall else {
        return None;
    };
    // The closed sides, lower or upper along axis a, of the tanks the block overlaps across a.
    let (lo, hi) = (min, max);
    let closed = |a: usize, upper: bool| {
        walls.iter().filter_map(move |w| match w {
            WallSpec::Tank { min, max, open, .. }
                if !open.iter().any(|side| side.axis() == (a, upper))
                    && (0..D).all(|b| b == a || (lo[b] < max[b] && hi[b] > min[b])) =>
            {
                Some(if upper { max[a] } else { min[a] })
            }
            _ => None,
        })
    };
    let wet = std::array::from_fn(|a| {
        let lower = min[a] > domain.0[a] + 0.5 * dx
            && closed(a, false).all(|side| min[a] > side + 0.5 * dx);
        let upper =
            max[a] < domain.1[a] - 0.5 * dx && closed(a, true).all(|side| max[a] < side - 0.5 * dx);
        if periodic[a] {
            [false; 2]
        } else {
            [lower, upper]
        }
    });
    Some(Block {
        lo: Vector::<D>::from_column_slice(&min[..D]),
        hi: Vector::<D>::from_column_slice(&max[..D]),
        solid: periodic.map(|p| !p),
        wet,
    })
}

/// The mirror planes of `wall` (none for dummy-particle walls): a mirror tank's closed faces,
/// each mirroring the particles within `reach` of its extent, or one unbounded plane. Normals
/// point into the fluid: into the tank, or towards `fluid_side` (a point of the fluid) for a
/// plane.
pub fn mirror_planes<const D: usize>(
    wall: &WallSpec,
    reach: f64,
    fluid_side: &Vector<D>,
) -> Vec<MirrorPlane<D>> {
    match wall {
        WallSpec::Tank {
            model: WallModel::Particles,
            ..
        } => Vec::new(),
        _ => surface_planes(wall, reach, fluid_side),
    }
}

/// The planar surfaces of `wall` whatever its model, as in `mirror_planes`: a tank's closed
/// faces (extents widened by `reach`) or a plane; none for a block (crate::boundary::walls keeps fluid
/// out of blocks by their box).
pub fn surface_planes<const D: usize>(
    wall: &WallSpec,
    reach: f64,
    fluid_side: &Vector<D>,
) -> Vec<MirrorPlane<D>> {
    let unbounded = Vector::<D>::repeat(f64::INFINITY);
    match wall {
        WallSpec::Tank {
            min,
            max,
            open,
            slip,
            ..
        } => {
            let lo = Vector::<D>::from_column_slice(&min[..D]);
            let hi = Vector::<D>::from_column_slice(&max[..D]);
            let mut planes = Vec::new();
            for a in 0..D {
                for (upper, point, sign) in [(false, lo, 1.0), (true, hi, -1.0)] {
                    if open.iter().any(|side| side.axis() == (a, upper)) {
                        continue;
                    }
                    let mut normal = Vector::<D>::zeros();
                    normal[a] = sign;
                    let (mut from, mut to) = (lo.add_scalar(-reach), hi.add_scalar(reach));
                    (from[a], to[a]) = (-f64::INFINITY, f64::INFINITY);
                    planes.push(MirrorPlane::new(
                        point,
                        normal,
                        *slip == SlipKind::NoSlip,
                        from,
                        to,
                    ));
                }
            }
            planes
        }
        WallSpec::Plane { through, slip } => {
            let normal = plane_normal::<D>(through).expect("validated: the points span a plane");
            let point = Vector::<D>::from_column_slice(&through[0][..D]);
            let normal = if (fluid_side - point).dot(&normal) < 0.0 {
                -normal
            } else {
                normal
            };
            vec![MirrorPlane::new(
                point,
                normal,
                *slip == SlipKind::NoSlip,
                -unbounded,
                unbounded,
            )]
        }
        _ => Vec::new(),
    }
}

/// A unit normal of the plane through `points` (D points of D coordinates), or None where they
/// do not span one (coincident or collinear points).
pub fn plane_normal<const D: usize>(points: &[Vec<f64>]) -> Option<Vector<D>> {
    let at = |k: usize| Vector::<D>::from_column_slice(&points[k][..D]);
    let normal = match D {
        2 => {
            let t = at(1) - at(0);
            Vector::<D>::from_fn(|a, _| if a == 0 { -t[1] } else { t[0] })
        }
        3 => {
            let (u, v) = (at(1) - at(0), at(2) - at(0));
            Vector::<D>::from_fn(|a, _| {
                u[(a + 1) % 3] * v[(a + 2) % 3] - u[(a + 2) % 3] * v[(a + 1) % 3]
            })
        }
        _ => return None,
    };
    let scale = (1..D).map(|k| (at(k) - at(0)).norm()).fold(0.0, f64::max);
    (normal.norm() > 1e-9 * scale.powi(D as i32 - 1)).then(|| normal.normalize())
}

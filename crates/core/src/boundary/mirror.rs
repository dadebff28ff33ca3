//! Mirror walls: planar walls whose wall particles are the mirror images ("ghosts") of the
//! fluid particles next to them, made anew at every stage (Libersky et al. 1993;
//! docs/theory.md §7.3).
//!
//! Why beside the dummy particles of crate::boundary::walls: dummy particles sit on the initial lattice,
//! so once the fluid near a wall has moved, a particle there sees two lattices that do not
//! match, and the wall's state is a Shepard average of its fluid neighbours. A ghost layer is
//! the exact image of the fluid: a particle next to the wall sees the neighbourhood it would
//! see in the mirrored flow (E_i, slopes and shifting sums are those of a flow symmetric about
//! the wall), and each ghost carries the mirror state of its own source particle.
//!
//! The rest of the scheme treats ghosts as wall particles (they exchange no mass, and
//! momentum through the mirror-state partial Riemann pressure of crate::boundary::walls), so the
//! fluid's mass is exact whatever the ghosts do.
//!
//! Corners: the ghosts of one plane are mirrored again in every later plane that they face,
//! which gives each corner image exactly once when planes meet at right angles (the
//! validation refuses other angles; dummy particles serve such geometry).

use crate::{Matrix, Vector};

/// One mirror plane of a mirror wall (ghost particles after Libersky et al. 1993; see
/// [`Walls`](crate::boundary::walls::Walls)).
#[derive(Clone, Debug, PartialEq)]
pub struct MirrorPlane<const D: usize> {
    /// A point of the plane.
    pub point: Vector<D>,
    /// Unit normal into the fluid.
    pub normal: Vector<D>,
    /// The reflection I − 2nnᵀ.
    pub reflection: Matrix<D>,
    /// Velocity map of the reflection: I − 2nnᵀ (free slip) or −I (no slip).
    pub velocity: Matrix<D>,
    /// Only particles inside [lo, hi] are mirrored (a tank face's extent; ±∞ for a plane).
    pub lo: Vector<D>,
    /// See `lo`.
    pub hi: Vector<D>,
}

/// A ghost: its position, whose image it is, how its velocity follows from its source's, and
/// the wall normal it stands for (the sum of its planes' normals, normalised, at a corner).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ghost<const D: usize> {
    /// Position.
    pub x: Vector<D>,
    /// x − x_source.
    pub offset: Vector<D>,
    /// Index of the fluid particle it mirrors.
    pub source: u32,
    /// v_ghost = velocity · v_source.
    pub velocity: Matrix<D>,
    /// The linear part of x_source ↦ x_ghost (a reflection, or a product of them at a
    /// corner): vectors and tensors of the source map with it (B_ghost = R B_source Rᵀ).
    pub reflection: Matrix<D>,
    /// Unit normal into the fluid.
    pub normal: Vector<D>,
}

impl<const D: usize> MirrorPlane<D> {
    /// The plane through `point` with unit `normal` into the fluid, mirroring particles inside
    /// [lo, hi].
    pub fn new(
        point: Vector<D>,
        normal: Vector<D>,
        no_slip: bool,
        lo: Vector<D>,
        hi: Vector<D>,
    ) -> Self {
        let reflection = Matrix::<D>::identity() - normal * normal.transpose() * 2.0;
        let velocity = if no_slip {
            -Matrix::<D>::identity()
        } else {
            reflection
        };
        Self {
            point,
            normal,
            reflection,
            velocity,
            lo,
            hi,
        }
    }

    /// Distance of `x` from the plane, positive on the fluid side.
    #[inline]
    pub fn depth(&self, x: &Vector<D>) -> f64 {
        (x - self.point).dot(&self.normal)
    }

    /// Whether a particle at `x` has an image in this plane within `reach`.
    #[inline]
    fn mirrors(&self, x: &Vector<D>, reach: f64) -> bool {
        let d = self.depth(x);
        d >= 0.0 && d < reach && (0..D).all(|a| x[a] >= self.lo[a] && x[a] <= self.hi[a])
    }
}

/// Writes to `out` the ghosts in `planes` of the particles at `x` (the fluid) that lie closer
/// than `reach` (the kernel support) to a plane: exactly those a fluid particle at the wall
/// can see. Serial, in particle order, so the ghost order is the same whatever the thread
/// count.
pub fn ghosts<const D: usize>(
    planes: &[MirrorPlane<D>],
    x: &[Vector<D>],
    reach: f64,
    out: &mut Vec<Ghost<D>>,
) {
    out.clear();
    for (k, xk) in x.iter().enumerate() {
        for (p, plane) in planes.iter().enumerate() {
            if plane.mirrors(xk, reach) {
                let shift = plane.normal * (-2.0 * plane.depth(xk));
                let ghost = Ghost {
                    x: xk + shift,
                    offset: shift,
                    source: k as u32,
                    velocity: plane.velocity,
                    reflection: plane.reflection,
                    normal: plane.normal,
                };
                corner_images(planes, p + 1, ghost, reach, out);
            }
        }
    }
}

/// Pushes `ghost` and its images in planes[from..] (recursively: the third image of a 3D
/// corner is the image of an image).
fn corner_images<const D: usize>(
    planes: &[MirrorPlane<D>],
    from: usize,
    ghost: Ghost<D>,
    reach: f64,
    out: &mut Vec<Ghost<D>>,
) {
    out.push(ghost);
    for (p, plane) in planes.iter().enumerate().skip(from) {
        if plane.mirrors(&ghost.x, reach) {
            let shift = plane.normal * (-2.0 * plane.depth(&ghost.x));
            let image = Ghost {
                x: ghost.x + shift,
                offset: ghost.offset + shift,
                source: ghost.source,
                velocity: plane.velocity * ghost.velocity,
                reflection: plane.reflection * ghost.reflection,
                normal: (ghost.normal + plane.normal).normalize(),
            };
            corner_images(planes, p + 1, image, reach, out);
        }
    }
}

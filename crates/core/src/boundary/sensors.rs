//! Wall pressure sensors: the pressure a patch of wall feels, read from the forces the
//! fluid–wall pairs put on it (the normal force per unit area, as a transducer measures it).
//!
//! Why not the fluid pressure next to the wall: in SPH-ALE the wall stops the fluid through the
//! pair pressure of the mirror-state Riemann problem (crate::boundary::walls),
//!
//!   p* = max(½(p_i + p_w) − ρ_i c_i v_i·n̂_i, p_floor),
//!
//! n̂_i the fluid particle's wall normal (−v_i·n̂_i is i's approach speed),
//! docs/theory.md (7.6), not only through the fluid's own pressure. Where a stream turns at a
//! wall, as in a dam-break impact, the acoustic part −ρ_i c_i v_i·n̂_i of (7.6) carries much of
//! the load, and the fluid pressure Shepard-averaged at the wall then accounts for about half
//! of the momentum the wall takes (measured on the tank impact: 380–550 N/m against an incoming
//! momentum flux of about 1000 N/m), so a point probe reads half the load. The force reading is
//! consistent by construction: summed over the whole wall it is the force that changes the
//! fluid's momentum.
//!
//! A sensor at point s on a wall with normal n (into the fluid) reads
//!
//!   p_s = Σ_pairs −(F · n) φ(t),
//!
//! F the force of one fluid–wall pair on the wall in the last evaluated stage, t the offset
//! along the wall from s to the point half-way between the pair, and φ a Wendland C2 weight of
//! radius R on the wall surface normalised to unit integral (a line in 2D, a disc in 3D), so a
//! uniform load p reads p. Only pairs whose wall particle faces the same way as the sensor's
//! wall (normals within 25°) and whose midpoint lies within R of the sensor's wall plane count,
//! so a sensor near a corner does not read the other face (its window then reaches past the
//! corner and reads low by the part of φ beyond it), and a sensor on a box facing the water does
//! not read the tank wall behind it, which faces the same way (in the 3D dam break, P1–P4 read
//! 1.7–2.5× the experiment once the water had reached the tank's end wall 0.82 m behind them).

use crate::Vector;
use std::f64::consts::PI;

/// The load one fluid–wall pair put on the wall in the last evaluated stage.
#[derive(Clone, Copy, Debug)]
pub struct WallLoad<const D: usize> {
    /// The point half-way between the fluid particle and the wall particle.
    pub at: Vector<D>,
    /// The wall particle's unit normal, into the fluid.
    pub normal: Vector<D>,
    /// The force on the wall.
    pub force: Vector<D>,
}

/// Normals within this cosine (25°) belong to the same face of a wall.
const SAME_FACE: f64 = 0.906;

/// The sensor weight φ(|t|) of radius `radius` on a (D − 1)-dimensional wall, ∫φ dA = 1.
pub fn weight<const D: usize>(t: f64, radius: f64) -> f64 {
    let q = t / radius;
    if q >= 1.0 {
        return 0.0;
    }
    match D {
        2 => 1.25 / radius * (1.0 - q).powi(3) * (1.0 + 3.0 * q),
        3 => 7.0 / (PI * radius * radius) * (1.0 - q).powi(4) * (1.0 + 4.0 * q),
        // A 1D case has no wall surface to spread over: the force itself is the pressure.
        _ => 1.0,
    }
}

/// The reading of a sensor at `at` with window radius `radius` from the pair loads, `offset`
/// giving the separation of two points (the domain's minimum image). 0 when no pair loads the
/// wall there (a dry sensor feels the ambient pressure, zero gauge).
pub fn wall_pressure<const D: usize>(
    loads: &[WallLoad<D>],
    at: &Vector<D>,
    radius: f64,
    offset: impl Fn(Vector<D>) -> Vector<D>,
) -> f64 {
    // The sensor's wall is the one of the nearest loaded pair.
    let nearest = loads
        .iter()
        .map(|l| (offset(l.at - at).norm_squared(), l))
        .min_by(|a, b| a.0.total_cmp(&b.0));
    let Some((_, near)) = nearest else {
        return 0.0;
    };
    let n = near.normal;
    loads
        .iter()
        .filter(|l| l.normal.dot(&n) > SAME_FACE)
        .map(|l| {
            let d = offset(l.at - at);
            let across = d.dot(&n);
            if across.abs() > radius {
                return 0.0;
            }
            let t = (d - n * across).norm();
            -l.force.dot(&n) * weight::<D>(t, radius)
        })
        .sum()
}

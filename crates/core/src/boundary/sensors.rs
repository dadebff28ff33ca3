//! Wall pressure sensors: the pressure a patch of wall feels, read from the forces the
//! fluid–wall pairs put on it (the normal force per unit area, as a transducer measures it).
//!
//! Why not the fluid pressure next to the wall: in SPH-ALE the wall stops the fluid through the
//! pair pressure of the mirror-state Riemann problem (crate::boundary::walls),
//!
//!   p* = max(½(p_i + p_w) − ρ_i c_i v_i·n_w, p_floor),
//!
//! docs/theory.md (7.6), not only through the fluid's own pressure. Where a stream turns at a
//! wall, as in a dam-break impact, the acoustic part −ρ_i c_i v_i·n_w of (7.6) carries much of
//! the load, and the fluid pressure Shepard-averaged at the wall then accounts for about half
//! of the momentum the wall takes (measured on the tank impact: 380–550 N/m against an incoming
//! momentum flux of about 1000 N/m), so a point probe reads half the load. The force reading is
//! consistent by construction: summed over the whole wall it is the force that changes the
//! fluid's momentum.
//!
//! A sensor at point s on a wall face with normal n (into the fluid) reads
//!
//!   p_s = Σ_pairs −(F · n) φ(t),
//!
//! F the force of one fluid–wall pair on the wall in the last evaluated stage, t the offset
//! along the wall from s to the point half-way between the pair, and φ a Wendland C2 weight of
//! radius R on the wall surface normalised to unit integral (a line in 2D, a disc in 3D), so a
//! uniform load p reads p. The face is the wall surface nearest to s, from the geometry
//! (crate::boundary::walls::Walls::face_normal): taken from the nearest loaded pair instead, P1
//! on the 3D dam break's box, 0.021 m above the floor, read the floor whenever a floor pair was
//! nearer and dropped to half. Only pairs whose wall particle's normal is within 60° of n count
//! — the face's own and a tank corner's diagonal ones, which carry part of the load of both
//! faces they join (without them the tank impact's sensor 0.01 H above the floor rose 0.17 late
//! in t √(g/H)), not a face at right angles — and only those whose midpoint lies within R of the
//! face's plane, so a sensor on a box facing the water does not read the tank wall behind it,
//! which faces the same way (in the 3D dam break, P1–P4 read 1.7–2.5× the experiment once the
//! water had reached the tank's end wall 0.82 m behind them). A window reaching past a corner
//! onto a face at right angles reads low by the part of φ beyond it.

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

/// Wall particles whose normal is within 60° of a face's belong to it: those of the face
/// itself, and the corner particles of a tank (normals diagonal, 45°; 55° at a 3D vertex), which
/// take part of the load of both faces they join, but not a face at right angles.
const SAME_FACE: f64 = 0.5;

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

/// The reading of a sensor at `at` on the wall face of unit normal `n` (into the fluid; the
/// face the sensor stands on, crate::boundary::walls::Walls::face_normal) with window radius
/// `radius` from the pair loads, `offset` giving the separation of two points (the domain's
/// minimum image). 0 when no pair loads the wall there (a dry sensor feels the ambient
/// pressure, zero gauge).
pub fn wall_pressure<const D: usize>(
    loads: &[WallLoad<D>],
    at: &Vector<D>,
    n: &Vector<D>,
    radius: f64,
    offset: impl Fn(Vector<D>) -> Vector<D>,
) -> f64 {
    loads
        .iter()
        .filter(|l| l.normal.dot(n) > SAME_FACE)
        .map(|l| {
            let d = offset(l.at - at);
            let across = d.dot(n);
            if across.abs() > radius {
                return 0.0;
            }
            let t = (d - n * across).norm();
            -l.force.dot(n) * weight::<D>(t, radius)
        })
        .sum()
}

//! Conserved totals, extremes and the shape of the particle cloud, summed in a fixed order so
//! that they do not depend on the thread count.

use crate::operators::renormalisation::symmetric_eigen;
use crate::{Matrix, Vector};
use rayon::prelude::*;

/// Totals at one instant (docs/theory.md (10.1), with e(ρ) of (3.1)) and the shape measures
/// of docs/theory.md (10.2) that docs/validation/rotating_patch.md reports.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Diagnostics<const D: usize> {
    /// Time.
    pub time: f64,
    /// Step.
    pub step: u64,
    /// Σ ωρ.
    pub mass: f64,
    /// Σ ω, the volume the fluid's particles claim. In a closed box filled with fluid it must
    /// stay the box's volume (the particles tile it); with free surfaces it changes only as
    /// the fluid is compressed (of order the largest Δp/(ρc²)). A drift beyond that is the
    /// volume equation's error, and with it a drift of the mean pressure (docs/theory.md §10).
    pub volume: f64,
    /// Σ ωρY, the mass of fluid 1 (two-fluid cases only).
    pub first_fluid_mass: Option<f64>,
    /// Σ ωρv.
    pub momentum: Vector<D>,
    /// Σ ½ωρ|v|².
    pub kinetic: f64,
    /// Σ ω[½ρ|v|² + ρe(ρ) − ρ g·x].
    pub energy: f64,
    /// min ρ.
    pub rho_min: f64,
    /// max ρ.
    pub rho_max: f64,
    /// Σ m (x − x_c) × v about the centre of mass x_c; in 2D only the z component is non-zero.
    pub angular_momentum: [f64; 3],
    /// Largest particle distance from the centre of mass (the arm length of a rotating patch).
    pub r_max: f64,
    /// √(λ_max/λ_min) of the mass second-moment tensor about x_c: 1 for a square or a disc,
    /// the ratio of the principal semi-axes for an ellipse.
    pub aspect_ratio: f64,
}

impl<const D: usize> Diagnostics<D> {
    /// The table columns in order (time and step excepted): name and values, one value for a
    /// scalar, d for momentum, 1 (2D) or 3 (3D) for the angular momentum.
    pub fn columns(&self) -> Vec<(&'static str, Vec<f64>)> {
        let angular = if D == 2 {
            vec![self.angular_momentum[2]]
        } else {
            self.angular_momentum.to_vec()
        };
        let first_fluid = self.first_fluid_mass.map(|m| ("first_fluid_mass", vec![m]));
        [("mass", vec![self.mass])]
            .into_iter()
            .chain(first_fluid)
            .chain([
                ("volume", vec![self.volume]),
                ("momentum", self.momentum.iter().copied().collect()),
                ("kinetic_energy", vec![self.kinetic]),
                ("energy", vec![self.energy]),
                ("rho_min", vec![self.rho_min]),
                ("rho_max", vec![self.rho_max]),
                ("angular_momentum", angular),
                ("r_max", vec![self.r_max]),
                ("aspect_ratio", vec![self.aspect_ratio]),
            ])
            .collect()
    }
}

/// The mechanical part of [`Diagnostics`], from positions, velocities and masses alone.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shape<const D: usize> {
    /// Σ m.
    pub mass: f64,
    /// Σ m v.
    pub momentum: Vector<D>,
    /// Σ ½ m |v|².
    pub kinetic: f64,
    /// See [`Diagnostics::angular_momentum`].
    pub angular_momentum: [f64; 3],
    /// See [`Diagnostics::r_max`].
    pub r_max: f64,
    /// See [`Diagnostics::aspect_ratio`].
    pub aspect_ratio: f64,
}

impl<const D: usize> Shape<D> {
    /// The mechanical totals of particles at `x` with velocities `v` and masses `m`.
    /// The shape measures are plain sums about the centre of mass: in a periodic domain they
    /// describe the unwrapped coordinates, which is only meaningful for a compact body.
    pub fn of(x: &[Vector<D>], v: &[Vector<D>], m: &[f64]) -> Shape<D> {
        let n = x.len();
        let mass = deterministic_sum(n, |i| m[i]);
        let first = |f: &(dyn Fn(usize) -> Vector<D> + Sync)| {
            Vector::<D>::from_fn(|a, _| deterministic_sum(n, |i| f(i)[a]))
        };
        let momentum = first(&|i| m[i] * v[i]);
        let centre = first(&|i| m[i] * x[i]) / mass.max(f64::MIN_POSITIVE);
        let arm = |i: usize| x[i] - centre;
        let moment = |a: usize, b: usize| deterministic_sum(n, |i| m[i] * arm(i)[a] * arm(i)[b]);
        let second = Matrix::<D>::from_fn(moment);
        let eigen = symmetric_eigen(&second).0;
        let aspect_ratio = (eigen[D - 1] / eigen[0]).sqrt();
        let cross = |c: usize| -> f64 {
            // Component c of r × v, written for the 2D (c = 2 only) and 3D cases alike.
            let (a, b) = ((c + 1) % 3, (c + 2) % 3);
            if a >= D || b >= D {
                return 0.0;
            }
            deterministic_sum(n, |i| m[i] * (arm(i)[a] * v[i][b] - arm(i)[b] * v[i][a]))
        };
        let r_max = x
            .par_iter()
            .map(|xi| (xi - centre).norm())
            .reduce(|| 0.0, f64::max);
        Shape {
            mass,
            momentum,
            kinetic: deterministic_sum(n, |i| 0.5 * m[i] * v[i].norm_squared()),
            angular_momentum: [cross(0), cross(1), cross(2)],
            r_max,
            aspect_ratio: if aspect_ratio.is_finite() {
                aspect_ratio
            } else {
                f64::NAN
            },
        }
    }
}

/// Σ_{i<n} f(i) over fixed chunks combined in order: the same bits for any thread count.
pub fn deterministic_sum(n: usize, f: impl Fn(usize) -> f64 + Sync) -> f64 {
    const CHUNK: usize = 4096;
    let partial: Vec<f64> = (0..n.div_ceil(CHUNK))
        .into_par_iter()
        .map(|c| (c * CHUNK..((c + 1) * CHUNK).min(n)).map(&f).sum())
        .collect();
    partial.iter().sum()
}

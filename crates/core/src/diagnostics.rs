//! Conserved totals and extremes, summed in a fixed order so that they do not depend on the
//! thread count.

use crate::Vector;
use rayon::prelude::*;

/// Totals at one instant (SCHEME §6, §10.6).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Diagnostics<const D: usize> {
    /// Time.
    pub time: f64,
    /// Step.
    pub step: u64,
    /// Σ ωρ.
    pub mass: f64,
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

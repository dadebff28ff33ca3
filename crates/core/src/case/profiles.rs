//! Named analytic initial profiles.

use crate::physics::mixture::Material;

/// Initial pressure of Colagrossi's rotating square patch (Colagrossi 2005; docs/theory.md
/// (12.2)) at (x, y) relative to the centre: the solution of Δp = 2ρω² with p = 0 on the sides
/// of the square of side `side`, summed over odd m, n ≤ 199 (p(0, 0) = −0.147343 ρω²L²).
pub fn rotating_patch_pressure(x: f64, y: f64, omega: f64, side: f64, rho: f64) -> f64 {
    use std::f64::consts::PI;
    const MODES: usize = 100;
    let (xs, ys) = (x + 0.5 * side, y + 0.5 * side);
    let sx: [f64; MODES] = std::array::from_fn(|k| ((2 * k + 1) as f64 * PI * xs / side).sin());
    let sy: [f64; MODES] = std::array::from_fn(|k| ((2 * k + 1) as f64 * PI * ys / side).sin());
    let mut sum = 0.0;
    for (a, sxa) in sx.iter().enumerate() {
        let m = (2 * a + 1) as f64;
        for (b, syb) in sy.iter().enumerate() {
            let n = (2 * b + 1) as f64;
            let k2 = (m * PI / side).powi(2) + (n * PI / side).powi(2);
            sum += sxa * syb / (m * n * PI * PI * k2);
        }
    }
    -32.0 * omega * omega * rho * sum
}

/// The Taylor–Green vortex of peak speed `speed` and period `length` at (x, y) at t = 0
/// (docs/theory.md (12.3)): the velocity and the pressure relative to the background,
/// −ρ U²/4 (cos 2kx + cos 2ky) with k = 2π/L. Under viscosity ν both decay, the velocity as
/// e^(−2νk²t) and the pressure as its square.
pub fn taylor_green(x: f64, y: f64, speed: f64, length: f64, rho: f64) -> ([f64; 2], f64) {
    let k = 2.0 * std::f64::consts::PI / length;
    let (sx, cx) = (k * x).sin_cos();
    let (sy, cy) = (k * y).sin_cos();
    let v = [-speed * cx * sy, speed * sx * cy];
    let p = -0.25 * rho * speed * speed * ((2.0 * k * x).cos() + (2.0 * k * y).cos());
    (v, p)
}

/// Density in exact hydrostatic balance a potential `rise` = |g|·Δz below a point of density
/// `rho_top`, for any barotropic fluid of composition `y`: ∇Φ = ∇p/ρ = g gives
/// Φ(ρ) = Φ(ρ_top) + |g| Δz. Solved by bisection (Φ is increasing); `None` if no density in
/// (10⁻⁶ ρ0, 100 ρ0] fits, ρ0 the composition's rest density.
pub fn hydrostatic_density<M: Material>(m: &M, y: f64, rho_top: f64, rise: f64) -> Option<f64> {
    let rho0 = m.rest_density(y);
    let target = m.potential(rho_top, y) + rise;
    let (mut lo, mut hi) = (1e-6 * rho0, 100.0 * rho0);
    if m.potential(lo, y) > target || m.potential(hi, y) < target {
        return None;
    }
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if m.potential(mid, y) > target {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(0.5 * (lo + hi))
}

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

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::eos::{EquationOfState, Tait};

    #[test]
    fn patch_centre_pressure_matches_series_value() {
        let p = rotating_patch_pressure(0.0, 0.0, 1.0, 1.0, 1000.0);
        assert!((p / 1000.0 + 0.147343).abs() < 2e-6, "{}", p / 1000.0);
        assert!(rotating_patch_pressure(0.5, 0.1, 1.0, 1.0, 1000.0).abs() < 1e-9);
    }

    /// The pressure balances the convective acceleration: ∇p = −ρ (v·∇)v (central differences).
    #[test]
    fn taylor_green_pressure_balances_inertia() {
        let (u, l, rho, e) = (1.3, 2.0, 1000.0, 1e-5);
        let (x, y) = (0.37, 1.21);
        let at = |x, y| taylor_green(x, y, u, l, rho);
        let (v, _) = at(x, y);
        for axis in 0..2 {
            let d = |f: &dyn Fn(f64, f64) -> f64| {
                let (dx, dy) = if axis == 0 { (e, 0.0) } else { (0.0, e) };
                (f(x + dx, y + dy) - f(x - dx, y - dy)) / (2.0 * e)
            };
            let dp = d(&|x, y| at(x, y).1);
            let dudx = d(&|x, y| at(x, y).0[0]);
            // (v·∇)v needs both derivatives of the component `axis`.
            let comp = |x: f64, y: f64| at(x, y).0[axis];
            let gx = (comp(x + e, y) - comp(x - e, y)) / (2.0 * e);
            let gy = (comp(x, y + e) - comp(x, y - e)) / (2.0 * e);
            let accel = v[0] * gx + v[1] * gy;
            assert!(
                (dp + rho * accel).abs() < 1e-4 * rho,
                "axis {axis}: {dp} vs {}",
                -rho * accel
            );
            // Divergence-free.
            if axis == 0 {
                let dvdy = (at(x, y + e).0[1] - at(x, y - e).0[1]) / (2.0 * e);
                assert!((dudx + dvdy).abs() < 1e-8, "div v = {}", dudx + dvdy);
            }
        }
    }

    #[test]
    fn hydrostatic_balance_is_exact() {
        let eos = Tait::new(1000.0, 30.0, 7.0, 0.0);
        let (g, dz) = (9.81, 1e-4);
        let r1 = hydrostatic_density(&eos, 1.0, 1000.0, g * 0.5).unwrap();
        let r2 = hydrostatic_density(&eos, 1.0, 1000.0, g * (0.5 + dz)).unwrap();
        let dpdz = (eos.pressure(r2) - eos.pressure(r1)) / dz;
        assert!((dpdz / (0.5 * (r1 + r2) * g) - 1.0).abs() < 1e-6);
        assert!((hydrostatic_density(&eos, 1.0, 1000.0, 0.0).unwrap() - 1000.0).abs() < 1e-9);
    }
}

use sphale_core::case::profiles::*;
use sphale_core::physics::eos::{EquationOfState, Tait};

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

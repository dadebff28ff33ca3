use proptest::prelude::*;
use sphale_core::physics::eos::EquationOfState;
use sphale_core::physics::eos::{IdealGas, Linear, Tait};
use sphale_core::physics::mixture::*;

/// α by plain bisection on the equilibrium, the reference for both solvers.
fn bisect<A: EquationOfState, B: EquationOfState>(m: &Mixture<A, B>, r1: f64, r2: f64) -> f64 {
    let (mut lo, mut hi) = (0.0f64, 1.0f64);
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if m.first.pressure(r1 / mid) > m.second.pressure(r2 / (1.0 - mid)) {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

fn check<A: EquationOfState, B: EquationOfState>(m: &Mixture<A, B>, rho: f64, y: f64) {
    let s = m.state(rho, y);
    let alpha = bisect(m, y * rho, (1.0 - y) * rho);
    assert!(
        (s.alpha - alpha).abs() <= 1e-9 * alpha.min(1.0 - alpha).max(1e-12),
        "ρ {rho}, Y {y}: α {} against bisection {alpha}",
        s.alpha
    );
    // Pressure equilibrium, and the density at that pressure and Y is ρ again.
    let p2 = m.second.pressure((1.0 - y) * rho / (1.0 - s.alpha));
    assert!(
        (s.p - p2).abs() <= 1e-7 * s.p.abs().max(1.0),
        "p {} vs {p2}",
        s.p
    );
    let back = m.density_at(s.p, y).unwrap();
    assert!((back - rho).abs() <= 1e-8 * rho, "ρ {rho} → p → {back}");
    // Wood's c² = dp/dρ at fixed Y.
    let e = 1e-6 * rho;
    let dp = (m.state(rho + e, y).p - m.state(rho - e, y).p) / (2.0 * e);
    assert!(
        (dp - s.c * s.c).abs() <= 1e-5 * s.c * s.c,
        "c² {} vs dp/dρ {dp}",
        s.c * s.c
    );
    // dΦ/dρ = c²/ρ and de/dρ = p/ρ² at fixed Y.
    let dphi = (m.potential(rho + e, y) - m.potential(rho - e, y)) / (2.0 * e);
    assert!((dphi - s.c * s.c / rho).abs() <= 1e-5 * s.c * s.c / rho);
    let de = (m.specific_energy(rho + e, y) - m.specific_energy(rho - e, y)) / (2.0 * e);
    let scale = (s.p.abs() + s.c * s.c * rho * 1e-3) / (rho * rho);
    assert!((de - s.p / (rho * rho)).abs() <= 1e-4 * scale, "de/dρ {de}");
}

proptest! {
    /// Water (Tait) and air (isentropic gas) at absolute pressures, mixed at any Y.
    #[test]
    fn tait_and_gas_close(y in 0.001f64..0.999, squeeze in 0.9f64..1.1) {
        let m = Mixture {
            first: Tait::new(1000.0, 50.0, 7.0, 1e5),
            second: IdealGas::new(1.2, 1e5, 1.4),
        };
        let rho = squeeze * m.rest_density(y);
        check(&m, rho, y);
    }

    /// Two linear laws: the closed form against bisection (the check of docs/theory.md §13.1, here for both
    /// pressure offsets K of either sign).
    #[test]
    fn linear_pair_closes(y in 0.001f64..0.999, squeeze in 0.95f64..1.05,
                          p0 in -2e3f64..2e3) {
        let m = Mixture {
            first: Linear::new(1030.0, 20.0, p0),
            second: Linear::new(1.0, 30.0, 0.0),
        };
        let rho = squeeze * m.rest_density(y);
        check(&m, rho, y);
    }
}

#[test]
fn pure_particles_take_their_fluid() {
    let (water, air) = (
        Tait::new(1000.0, 30.0, 7.0, 0.0),
        Linear::new(1.0, 60.0, 0.0),
    );
    let m = Mixture {
        first: water,
        second: air,
    };
    assert_eq!(m.state(1001.0, 1.0).p, water.pressure(1001.0));
    assert_eq!(m.state(1.01, 0.0).p, air.pressure(1.01));
    assert_eq!(m.state(1.01, 0.0).alpha, 0.0);
    // A pure fluid never asks the other one for a density (the gas has none at p < 0).
    let gas = Mixture {
        first: water,
        second: IdealGas::new(1.0, 1e5, 1.4),
    };
    assert!(gas.density_at(-10.0, 1.0).is_some());
    assert!(gas.density_at(-10.0, 0.5).is_none());
}

/// Wood's speed at α = ½ in water–air lies far below both fluids' (docs/theory.md §13.1).
#[test]
fn wood_speed_dips_between_the_fluids() {
    let m = Mixture {
        first: Tait::new(1000.0, 50.0, 7.0, 1e5),
        second: IdealGas::new(1.2, 1e5, 1.4),
    };
    let y = 1000.0 / 1001.2;
    let s = m.state(m.rest_density(y), y);
    assert!((s.alpha - 0.5).abs() < 1e-6);
    assert!(s.c < 30.0, "c {}", s.c);
}

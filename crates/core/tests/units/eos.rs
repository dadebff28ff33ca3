use proptest::prelude::*;
use sphale_core::physics::eos::*;

/// Checks p → ρ → p, c² = dp/dρ, dΦ/dρ = c²/ρ and de/dρ = p/ρ² at `rho`.
fn check_consistency<E: EquationOfState>(eos: &E, rho: f64) {
    let p = eos.pressure(rho);
    let back = eos.density(p).expect("inverse exists");
    assert!(
        (back - rho).abs() <= 1e-10 * rho,
        "ρ {rho} → p {p} → ρ {back}"
    );
    let e = 1e-6 * rho;
    let dp = (eos.pressure(rho + e) - eos.pressure(rho - e)) / (2.0 * e);
    let c = eos.sound_speed(rho);
    assert!(
        (dp - c * c).abs() <= 1e-6 * c * c,
        "c² {} vs dp/dρ {dp}",
        c * c
    );
    let (p2, c2) = eos.pressure_and_sound_speed(rho);
    assert!((p2 - p).abs() <= 1e-12 * p.abs().max(1.0) && (c2 - c).abs() <= 1e-12 * c);
    let dphi = (eos.enthalpy(rho + e) - eos.enthalpy(rho - e)) / (2.0 * e);
    assert!((dphi - c * c / rho).abs() <= 1e-6 * c * c / rho);
    let de = (eos.energy(rho + e) - eos.energy(rho - e)) / (2.0 * e);
    let scale = (p.abs() + c * c * rho * 1e-3) / (rho * rho);
    assert!(
        (de - p / (rho * rho)).abs() <= 1e-5 * scale,
        "de/dρ {de} vs {}",
        p / (rho * rho)
    );
    let rho0 = eos.reference_density();
    assert!(eos.enthalpy(rho0).abs() < 1e-9 * c * c);
    assert!(eos.energy(rho0).abs() < 1e-9 * c * c);
}

proptest! {
    #[test]
    fn tait_round_trips(rho in 800.0f64..1300.0, gamma in prop::sample::select(vec![7.0, 7.15, 5.0, 3.0, 1.4, 1.0 + 1e-3 + 3.0]), pb in 0.0f64..1e5) {
        check_consistency(&Tait::new(1000.0, 30.0, gamma, pb), rho);
    }
    /// c = c0 (ρ/ρ0)^((γ−1)/2), taken without a square root where (γ − 1)/2 is whole, is
    /// √(γB(ρ/ρ0)^γ/ρ) to round-off, for whole and fractional half-exponents alike.
    #[test]
    fn tait_sound_speed_is_the_root_of_its_definition(rho in 1.0f64..3000.0, gamma in prop::sample::select(vec![7.0, 5.0, 3.0, 1.0, 7.15, 1.4])) {
        let (rho0, c0) = (1000.0, 30.0);
        let eos = Tait::new(rho0, c0, gamma, 0.0);
        let b = rho0 * c0 * c0 / gamma;
        let root = (gamma * b * (rho / rho0).powf(gamma) / rho).sqrt();
        let (p, c) = eos.pressure_and_sound_speed(rho);
        prop_assert!((c - root).abs() <= 1e-13 * root, "γ {gamma}: c {c} vs {root}");
        prop_assert_eq!(p, eos.pressure(rho));
        prop_assert_eq!(c, eos.sound_speed(rho));
    }
    #[test]
    fn linear_round_trips(rho in 500.0f64..1500.0, p0 in -1e4f64..1e4) {
        check_consistency(&Linear::new(1000.0, 20.0, p0), rho);
    }
    #[test]
    fn ideal_gas_round_trips(rho in 0.2f64..5.0, gamma in 1.1f64..1.67) {
        check_consistency(&IdealGas::new(1.2, 1e5, gamma), rho);
    }
}

#[test]
fn tait_inverse_rejects_impossible_pressure() {
    let eos = Tait::new(1000.0, 10.0, 7.0, 0.0);
    assert!(eos.density(-1e9).is_none());
}

use proptest::prelude::*;
use sphale_core::Vector;
use sphale_core::flux::FirstOrder;
use sphale_core::flux::NumericalFlux;
use sphale_core::flux::*;
use sphale_core::physics::eos::{EquationOfState, Linear, Tait};
use sphale_core::physics::mixture::Material;
use sphale_core::scheme::fields::Fields;

fn state(rho: f64, vx: f64, vy: f64) -> RiemannState<2> {
    RiemannState {
        rho,
        v: Vector::<2>::new(vx, vy),
        y: 1.0,
    }
}

fn physical_flux(eos: &Tait, s: &RiemannState<2>, n: &Vector<2>, lambda0: f64) -> (f64, Vector<2>) {
    let u = s.v.dot(n);
    (
        s.rho * (u - lambda0),
        s.v * s.rho * (u - lambda0) + n * eos.pressure(s.rho),
    )
}

proptest! {
    /// F(U, U) = F(U) for any interface speed.
    #[test]
    fn consistent(rho in 900.0f64..1100.0, vx in -5.0f64..5.0, vy in -5.0f64..5.0,
                  angle in 0.0f64..6.3, lambda0 in -20.0f64..20.0) {
        let eos = Tait::new(1000.0, 10.0, 7.0, 0.0);
        let n = Vector::<2>::new(angle.cos(), angle.sin());
        let s = state(rho, vx, vy);
        let (m, q) = hllc_ale(&eos, &s, &s, &n, lambda0);
        let (m_ex, q_ex) = physical_flux(&eos, &s, &n, lambda0);
        let scale = rho * 30.0 + eos.pressure(rho).abs();
        prop_assert!((m - m_ex).abs() <= 1e-12 * scale);
        prop_assert!((q - q_ex).norm() <= 1e-12 * scale * 10.0);
    }

    /// Swapping the sides and reversing the normal reverses the flux (mirror symmetry).
    #[test]
    fn mirror_symmetric(rl in 900.0f64..1100.0, rr in 900.0f64..1100.0,
                        v in prop::array::uniform4(-5.0f64..5.0),
                        angle in 0.0f64..6.3, lambda0 in -15.0f64..15.0) {
        let eos = Linear::new(1000.0, 10.0, 0.0);
        let n = Vector::<2>::new(angle.cos(), angle.sin());
        let (l, r) = (state(rl, v[0], v[1]), state(rr, v[2], v[3]));
        let (m, q) = hllc_ale(&eos, &l, &r, &n, lambda0);
        let (m2, q2) = hllc_ale(&eos, &r, &l, &(-n), -lambda0);
        let scale = 1e-12 * (1100.0 * 20.0 + 1e5);
        prop_assert!((m + m2).abs() <= scale, "{m} vs {m2}");
        prop_assert!((q + q2).norm() <= scale, "{q} vs {q2}");
    }
}

/// Two particles at rest one above the other with the exact hydrostatic Tait densities:
/// the first-order pair exchanges no mass under gravity (to the O(Δx²) curvature of ρ(z)),
/// and does without the hydrostatic reconstruction (the check that the test can fail).
#[test]
fn fluid_at_rest_under_gravity_exchanges_no_mass() {
    let eos = Tait::new(1000.0, 30.0, 7.0, 0.0);
    let g = Vector::<2>::new(0.0, -9.81);
    let dz = 0.02;
    let mut f = Fields::<2>::default();
    f.resize(2, false, false, false);
    let x = [Vector::<2>::new(0.0, 0.5), Vector::<2>::new(0.0, 0.5 - dz)];
    // Exact equilibrium of a barotropic fluid: Φ(ρ) − g·x is constant (Newton on Φ,
    // dΦ/dρ = c²/ρ, from the upper particle at half depth).
    f.rho[0] = eos.density(1000.0 * 9.81 * 0.5).unwrap();
    let target = eos.enthalpy(f.rho[0]) + g.dot(&(x[1] - x[0]));
    f.rho[1] = f.rho[0];
    for _ in 0..20 {
        let (_, c) = eos.pressure_and_sound_speed(f.rho[1]);
        f.rho[1] -= (eos.enthalpy(f.rho[1]) - target) * f.rho[1] / (c * c);
    }
    for k in 0..2 {
        (f.p[k], f.c[k]) = eos.pressure_and_sound_speed(f.rho[k]);
    }
    let flux = HllcFlux::<FirstOrder>::new(0.75);
    let (rij, a) = (x[0] - x[1], Vector::<2>::new(0.0, -1.0));
    // The HLL mass flux of the raw hydrostatic jump, ½ c Δρ.
    let unbalanced = 0.5 * f.c[0] * (f.rho[1] - f.rho[0]);
    let mut scratch = HllcScratch::default();
    NumericalFlux::<2>::prepare(&flux, &eos, &f, &x, None, &mut scratch);
    let raw = flux.pair_flux(&eos, &f, &scratch, 0, 1, &rij, &a).mass;
    assert!(
        (raw.abs() - unbalanced).abs() < 1e-3 * unbalanced,
        "{raw} vs {unbalanced}"
    );
    NumericalFlux::<2>::prepare(&flux, &eos, &f, &x, Some(g), &mut scratch);
    let balanced = flux.pair_flux(&eos, &f, &scratch, 0, 1, &rij, &a);
    assert!(
        balanced.mass.abs() < 1e-6 * unbalanced,
        "{} vs {unbalanced}",
        balanced.mass
    );
    // The pressure still holds the column: the momentum flux is the mean pressure.
    let mean = 0.5 * (f.p[0] + f.p[1]);
    assert!((balanced.momentum[1] + mean).abs() < 1e-3 * f.p[1]);
}

/// Water (Tait, c0 = 30) and air (linear, ρ0 = 1, c0 = 60), the two-fluid tests' pair.
fn water_and_air() -> sphale_core::physics::mixture::Mixture<Tait, Linear> {
    sphale_core::physics::mixture::Mixture {
        first: Tait::new(1000.0, 30.0, 7.0, 0.0),
        second: Linear::new(1.0, 60.0, 0.0),
    }
}

/// Water against air at one pressure and at rest: the contact's star states exchange no
/// mass, for a fixed or a moving interface, where the HLL average pumps ½ S Δρ across.
/// And F(U, U) = F(U) for a mixed state.
#[test]
fn two_fluid_contact_at_rest_exchanges_no_mass() {
    let m = water_and_air();
    let n = Vector::<2>::new(1.0, 0.0);
    let p = 500.0;
    let water = RiemannState {
        rho: m.density_at(p, 1.0).unwrap(),
        v: Vector::<2>::new(0.0, 0.3),
        y: 1.0,
    };
    let air = RiemannState {
        rho: m.density_at(p, 0.0).unwrap(),
        v: Vector::<2>::new(0.0, -0.2),
        y: 0.0,
    };
    let (mass, momentum) = hllc_ale(&m, &water, &air, &n, 0.0);
    assert!(mass.abs() < 1e-9, "mass flux {mass}");
    assert!((momentum[0] - p).abs() < 1e-9 * p, "{momentum}");
    assert!(momentum[1].abs() < 1e-9);
    let single = Tait::new(1000.0, 30.0, 7.0, 0.0);
    let (hll, _) = hllc_ale(&single, &water, &RiemannState { y: 1.0, ..air }, &n, 0.0);
    assert!(hll.abs() > 1e3, "the HLL average pumps {hll}");
    // Consistency for a mixed state moving through a moving interface.
    let mixed = RiemannState {
        rho: m.rest_density(0.3),
        v: Vector::<2>::new(1.5, -0.4),
        y: 0.3,
    };
    let (mass, momentum) = hllc_ale(&m, &mixed, &mixed, &n, 0.7);
    let pm = m.state(mixed.rho, 0.3).p;
    assert!((mass - mixed.rho * 0.8).abs() < 1e-9 * mixed.rho);
    let exact = mixed.v * (mixed.rho * 0.8) + n * pm;
    assert!((momentum - exact).norm() < 1e-9 * (pm.abs() + mixed.rho));
}

/// The two-fluid flux on the contact's own ray: water and air at one pressure closing in (or
/// drawing apart) exchange no mass, where on the pair's mean velocity water crosses into the
/// approaching air at ρ_water |Δu|/2; a pressure mismatch moves mass at ρ* (p_R − p_L)/(d_L − d_R), from the side of
/// higher pressure, and the momentum flux is p* along n with that mass times S*.
#[test]
fn two_fluid_contact_moves_mass_only_for_a_pressure_mismatch() {
    let m = water_and_air();
    let n = Vector::<2>::new(0.0, 1.0);
    let side = |p: f64, y: f64, vy: f64| RiemannState {
        rho: m.density_at(p, y).unwrap(),
        v: Vector::<2>::new(0.1, vy),
        y,
    };
    for du in [-0.05, 0.0, 0.02] {
        let (water, air) = (side(500.0, 1.0, 0.0), side(500.0, 0.0, du));
        let (mass, momentum) = hllc_at_contact(&m, &water, &air, &n, 0.0);
        assert!(mass.abs() < 1e-9, "Δu = {du}: mass flux {mass}");
        let (mean, _) = hllc_ale(&m, &water, &air, &n, 0.5 * du);
        if du < 0.0 {
            assert!(mean > 0.2 * 1000.0 * du.abs(), "on the mean {mean}");
        }
        // p* = p + the jump weighted towards the water: within Z_air |Δu| of the common one.
        assert!(
            (momentum[1] - 500.0).abs() <= air.rho * 60.0 * du.abs() + 1e-9,
            "{momentum}"
        );
    }
    // Water above its contact pressure: water moves towards the air, about Δp/Z_water.
    let (water, air) = (side(520.0, 1.0, 0.0), side(500.0, 0.0, 0.0));
    let (mass, momentum) = hllc_at_contact(&m, &water, &air, &n, 0.0);
    let expected = 20.0 / (1000.0 * 60.0);
    assert!(
        mass > 0.5 * 1000.0 * expected && mass < 2.0 * 1000.0 * expected,
        "{mass}"
    );
    assert!(momentum[1] > 500.0 && momentum[1] < 520.0, "{momentum}");
    // The tangential momentum goes with the mass, from the water.
    assert!((momentum[0] - mass * 0.1).abs() < 1e-12);
}

#[test]
fn supersonic_interface_takes_upwind_state() {
    let eos = Tait::new(1000.0, 10.0, 7.0, 0.0);
    let n = Vector::<2>::new(1.0, 0.0);
    let (l, r) = (state(1000.0, 0.0, 1.0), state(1010.0, 0.0, -1.0));
    let (m, q) = hllc_ale(&eos, &l, &r, &n, -50.0);
    let (me, qe) = physical_flux(&eos, &l, &n, -50.0);
    assert_eq!((m, q), (me, qe));
}

use sphale_core::physics::eos::{Linear, Tait};
use sphale_core::physics::exact_riemann::*;

const LEFT: State1d = State1d {
    rho: 1100.0,
    u: 0.0,
};
const RIGHT: State1d = State1d {
    rho: 1000.0,
    u: 0.0,
};

/// The star states quoted in docs/validation/shock_tube.md and docs/theory.md §11.
#[test]
fn shock_tube_star_states() {
    let tait = ExactRiemann::new(Tait::new(1000.0, 10.0, 7.0, 0.0), LEFT, RIGHT);
    assert!(
        (tait.rho_star - 1052.3324).abs() < 1e-3,
        "{}",
        tait.rho_star
    );
    assert!((tait.u_star / 10.0 - 0.0552144).abs() < 1e-6);
    assert!((tait.right_shock_speed().unwrap() / 10.0 - 1.110286).abs() < 1e-5);
    assert!((tait.left_rarefaction_head().unwrap() / 10.0 + 1.3310).abs() < 1e-4);
    let lin = ExactRiemann::new(Linear::new(1000.0, 10.0, 0.0), LEFT, RIGHT);
    assert!((lin.rho_star - 1048.8065).abs() < 1e-3, "{}", lin.rho_star);
    assert!((lin.u_star / 10.0 - 0.0476573).abs() < 1e-6);
    assert!((lin.right_shock_speed().unwrap() / 10.0 - 1.024113).abs() < 1e-5);
}

/// The fan is continuous and monotone between the head and tail.
#[test]
fn rarefaction_fan_is_continuous() {
    let s = ExactRiemann::new(Tait::new(1000.0, 10.0, 7.0, 0.0), LEFT, RIGHT);
    let mut prev = s.sample(-20.0).rho;
    assert_eq!(prev, 1100.0);
    for k in 0..400 {
        let xi = -14.0 + k as f64 * 0.01;
        let rho = s.sample(xi).rho;
        assert!(rho <= prev + 1e-9 && prev - rho < 1.0, "jump at ξ = {xi}");
        prev = rho;
    }
    assert!((prev - s.rho_star).abs() < 1e-9);
}

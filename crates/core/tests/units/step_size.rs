use sphale_core::scheme::StageInfo;
use sphale_core::time::step_size::*;

fn choice(rule: StepRule, dt_rho: f64, remaining: f64) -> StepChoice {
    StepChoice {
        control: TimeStepControl {
            rule,
            cfl: 0.5,
            max_dt: None,
            lattice_constant: 2.0,
            lattice_rule: true,
        },
        h: 0.1,
        gravity: Some(10.0),
        viscous: None,
        dt_rho,
        remaining,
    }
}

fn info(dissipation_speed: f64) -> StageInfo {
    StageInfo {
        c_geom: Some(4.0),
        dissipation_speed,
        dt_rho: f64::INFINITY,
        c_max: 10.0,
        w_max: 2.0,
        compression: 0.0,
    }
}

/// Each limit binds where it is the smallest, and the report names it.
#[test]
fn the_smallest_limit_sets_the_step_and_is_named() {
    let inf = f64::INFINITY;
    // Geometric: 0.5 · 0.1 / (2 · 10) = 2.5e-3; Courant: 0.5 · 0.1 / 12.
    let (dt, limit, _) = choice(StepRule::Geometric, inf, 1.0).choose(&info(0.0));
    assert_eq!((dt, limit), (2.5e-3, StepLimit::Rule));
    // The measured C = 4 instead of the lattice's 2.
    let mut measured = choice(StepRule::Geometric, inf, 1.0);
    measured.control.lattice_rule = false;
    assert!(measured.reads_measured_constant());
    assert_eq!(measured.choose(&info(0.0)).0, 1.25e-3);
    // Only that rule has the stage measure C.
    assert!(!choice(StepRule::Geometric, inf, 1.0).reads_measured_constant());
    assert!(!choice(StepRule::Courant, inf, 1.0).reads_measured_constant());
    let (dt, _, _) = choice(StepRule::Courant, inf, 1.0).choose(&info(0.0));
    assert_eq!(dt, 0.05 / 12.0);
    // βU = 100: 1.5 · 0.1 / (2 · 100) = 7.5e-4.
    let (dt, limit, _) = choice(StepRule::Geometric, inf, 1.0).choose(&info(100.0));
    assert!((dt - 7.5e-4).abs() < 1e-15);
    assert_eq!(limit, StepLimit::Dissipation);
    // Half the previous step's positivity limit.
    let (dt, limit, _) = choice(StepRule::Geometric, 2e-4, 1.0).choose(&info(100.0));
    assert_eq!((dt, limit), (1e-4, StepLimit::Positivity));
    // A volume shrinking at 1e3 per second: the step halves it at most, 5e-4.
    let squeezed = StageInfo {
        compression: 1e3,
        ..info(0.0)
    };
    let (dt, limit, _) = choice(StepRule::Geometric, inf, 1.0).choose(&squeezed);
    assert_eq!((dt, limit), (5e-4, StepLimit::Compression));
    // Gravity: 0.25 √(0.1/10) = 0.025 does not bind here.
    let (dt, limit, lands) = choice(StepRule::Geometric, inf, 2e-3).choose(&info(0.0));
    assert_eq!((dt, limit, lands), (2e-3, StepLimit::Target, true));
    let (dt, limit, lands) = choice(StepRule::Geometric, inf, 4e-3).choose(&info(0.0));
    assert_eq!((dt, limit, lands), (2e-3, StepLimit::Target, false));
}

//! Every case file in `cases/` is valid, builds, and takes its first steps: mass conserved to
//! round-off (with two fluids, each fluid's), every particle state finite. A new case file is covered without editing this test;
//! its physics is validated by the case's own test file.

mod common;

use sphale_core::case::AnySimulation;
use sphale_core::time::simulation::Simulation;

/// Steps a case takes here: enough for every pass (walls, shifting, sensors) to have run.
const STEPS: usize = 3;

fn first_steps<const D: usize>(name: &str, sim: &mut Simulation<D>) {
    let start = sim.diagnostics();
    for _ in 0..STEPS {
        sim.step(f64::INFINITY)
            .unwrap_or_else(|e| panic!("{name}: {e}"));
    }
    let end = sim.diagnostics();
    assert_eq!(end.step, STEPS as u64, "{name}");
    let drift = (end.mass - start.mass).abs() / start.mass;
    assert!(drift <= 1e-13, "{name}: mass drift {drift:e}");
    if let (Some(m1), Some(m1_start)) = (end.first_fluid_mass, start.first_fluid_mass) {
        let drift = (m1 - m1_start).abs() / m1_start;
        assert!(
            drift <= 1e-13,
            "{name}: first material's mass drift {drift:e}"
        );
    }
    assert!(end.energy.is_finite() && end.kinetic.is_finite(), "{name}");
    assert!(end.rho_min > 0.0 && end.rho_max.is_finite(), "{name}");
}

#[test]
fn every_case_file_builds_and_runs_its_first_steps() {
    let dir = common::case_path("");
    let mut names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|entry| entry.unwrap().file_name().to_string_lossy().into_owned())
        .filter(|name| name.ends_with(".toml"))
        .collect();
    names.sort();
    assert!(names.len() >= 5, "cases/ holds {names:?}");
    for name in &names {
        let case = common::load(name, &[]);
        match case.build(Some(2)).unwrap_or_else(|e| panic!("{e}")) {
            AnySimulation::D2(mut s) => first_steps(name, &mut s),
            AnySimulation::D3(mut s) => first_steps(name, &mut s),
        }
    }
}

/// The `volume` diagnostic is Σω of the fluid alone, without the wall particles around it: at
/// t = 0 the lock exchange's closed channel, 0.8 × 0.1 m, which its two fluids fill.
#[test]
fn the_volume_column_counts_the_fluid_alone() {
    let case = common::load("lock_exchange.toml", &[]);
    let AnySimulation::D2(sim) = case.build(Some(1)).unwrap_or_else(|e| panic!("{e}")) else {
        panic!("lock_exchange.toml is 2D");
    };
    let volume = sim.diagnostics().volume;
    assert!((volume - 0.08).abs() <= 1e-12 * 0.08, "volume {volume}");
}

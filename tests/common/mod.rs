//! Helpers shared by the whole-case tests: load the real case files with overrides, run them.
#![allow(dead_code)]

use sphale_core::case::{AnySimulation, Case};
use sphale_core::time::simulation::Simulation;
use std::path::PathBuf;

/// The overrides of MUSCL-HLLC with Thornber et al.'s low-Mach velocity reconstruction
/// (`scheme.low_mach`, crates/core/src/flux/hllc.rs), as a test names it beside a case's flux.
pub const HLLC_LOW_MACH: [&str; 2] = ["scheme.flux=hllc", "scheme.low_mach=true"];

/// A case file's own flux (no override) and low-Mach MUSCL-HLLC, with names for messages.
pub const CASE_FLUX_AND_LOW_MACH_HLLC: [(&str, &[&str]); 2] =
    [("the case's flux", &[]), ("low-Mach HLLC", &HLLC_LOW_MACH)];

/// Path of a file in `cases/`.
pub fn case_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../cases")
        .join(name)
}

/// Path of a reference data file in `docs/validation/data/`.
pub fn data_path(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../docs/validation/data")
        .join(name)
}

/// Loads `cases/<name>` with `overrides`.
pub fn load(name: &str, overrides: &[String]) -> Case {
    Case::from_file(&case_path(name), overrides).unwrap_or_else(|e| panic!("{e}"))
}

/// Builds a 2D simulation of `case` with `threads` threads.
pub fn build_2d(case: &Case, threads: usize) -> Simulation<2> {
    match case.build(Some(threads)).unwrap_or_else(|e| panic!("{e}")) {
        AnySimulation::D2(s) => s,
        AnySimulation::D3(_) => panic!("expected a 2D case"),
    }
}

/// Builds a 3D simulation of `case` with `threads` threads.
pub fn build_3d(case: &Case, threads: usize) -> Simulation<3> {
    match case.build(Some(threads)).unwrap_or_else(|e| panic!("{e}")) {
        AnySimulation::D3(s) => s,
        AnySimulation::D2(_) => panic!("expected a 3D case"),
    }
}

/// Runs `sim` to `t` and panics on instability.
pub fn run_to<const D: usize>(sim: &mut Simulation<D>, t: f64) {
    sim.advance_to(t, |_, _| true)
        .unwrap_or_else(|e| panic!("{e}"));
}

/// The measures of docs/validation/dam_break_tank.md for a raw sensor signal (t √(g/H), p/(ρ0gH)):
/// impact onset (first p > 0.25), mean over 3.3 < T < 5, time of the largest value in 5.3 < T < 7
/// (the second peak), and the noise, rms of p about its running mean over 0.2 in 3.3 < T < 5 — the
/// same as scripts/plot_dam_break.py.
pub fn impact_measures(signal: &[(f64, f64)]) -> (f64, f64, f64, f64) {
    let onset = signal
        .iter()
        .find(|s| s.1 > 0.25)
        .map_or(f64::INFINITY, |s| s.0);
    let window: Vec<(f64, f64)> = signal
        .iter()
        .copied()
        .filter(|s| s.0 > 3.3 && s.0 < 5.0)
        .collect();
    let mean = window.iter().map(|s| s.1).sum::<f64>() / window.len() as f64;
    let second = signal
        .iter()
        .filter(|s| in_second_peak_window(s.0))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(f64::NAN, |s| s.0);
    let noise = (window
        .iter()
        .map(|s| (s.1 - running_mean(signal, s.0, 0.2)).powi(2))
        .sum::<f64>()
        / window.len() as f64)
        .sqrt();
    (onset, mean, second, noise)
}

/// The mean of `signal` (T, p) over the samples with |T − t| < width/2.
pub fn running_mean(signal: &[(f64, f64)], t: f64, width: f64) -> f64 {
    let near: Vec<f64> = signal
        .iter()
        .filter(|s| (s.0 - t).abs() < 0.5 * width)
        .map(|s| s.1)
        .collect();
    near.iter().sum::<f64>() / near.len() as f64
}

/// The first T at which the running mean of `signal` (T, p/(ρ0gH)) over a window 0.1 wide
/// exceeds 0.25 (scripts/plot_two_phase.py's `smoothed_onset`): the onset of the load, read
/// through the spikes of single particles' impacts. The first sample above 0.25
/// ([`impact_measures`]) moved by 4 % of itself when the one-fluid tank's step changed from
/// cfl 0.5 to 0.4 (2.610 → 2.721), this by 1 % (2.742 → 2.768).
pub fn smoothed_onset(signal: &[(f64, f64)]) -> f64 {
    signal
        .iter()
        .find(|s| running_mean(signal, s.0, 0.1) > 0.25)
        .map_or(f64::INFINITY, |s| s.0)
}

/// Whether T lies where the tank impact's second peak is looked for, 5.3 < T < 7
/// (scripts/plot_dam_break.py's `SECOND_PEAK`).
fn in_second_peak_window(t: f64) -> bool {
    t > 5.3 && t < 7.0
}

/// The T of the largest running mean of `signal` over 0.1 in 5.3 < T < 7
/// (scripts/plot_two_phase.py's `smoothed_peak`): the breaker's re-entry read through single
/// particles' spikes. The largest sample ([`impact_measures`]) moved from 5.68 to 6.53 at one
/// sensor of the water–air run when only its step sequence changed (the CLI stops at its
/// outputs, [`tank_impact`] does not).
pub fn smoothed_peak(signal: &[(f64, f64)]) -> f64 {
    signal
        .iter()
        .filter(|s| in_second_peak_window(s.0))
        .map(|s| (s.0, running_mean(signal, s.0, 0.1)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map_or(f64::NAN, |s| s.0)
}

/// What a tank-impact run records (H = `TANK_H`): the wall load p/(ρ0 g H) against t √(g/H) at
/// each sensor height on the downstream wall and the total energy every 0.0005 s, and the
/// surge front (water: Y > ½) after every step.
pub struct TankRecord {
    pub loads: Vec<Vec<(f64, f64)>>,
    pub energy: Vec<f64>,
    pub front: Vec<(f64, f64)>,
}

/// Water depth H of the tank-impact cases (dam_break_tank.toml, dam_break_water_air.toml).
pub const TANK_H: f64 = 0.6;

/// Runs the tank impact `sim` to t √(g/H) = `end`, recording the wall load at `heights` (m
/// above the floor, on the wall at x = 5.366 H); `each_step` sees the simulation after every
/// step (e.g. to check containment).
pub fn tank_impact(
    sim: &mut Simulation<2>,
    end: f64,
    heights: &[f64],
    mut each_step: impl FnMut(&Simulation<2>),
) -> TankRecord {
    let scale = (9.81 / TANK_H).sqrt();
    let sensors: Vec<sphale_core::Vector<2>> = heights
        .iter()
        .map(|&z| sphale_core::Vector::<2>::new(5.366 * TANK_H, z))
        .collect();
    let radius = 2.0 * sim.smoothing_length();
    let mut record = TankRecord {
        loads: vec![Vec::new(); sensors.len()],
        energy: Vec::new(),
        front: Vec::new(),
    };
    let mut next = 0.0;
    sim.advance_to(end / scale, |s, _| {
        each_step(s);
        record.front.push((s.time * scale, s.front(0, 1.0)));
        if s.time >= next {
            let loads = s.wall_pressure(&sensors, radius);
            for (signal, p) in record.loads.iter_mut().zip(loads) {
                signal.push((s.time * scale, p / (1000.0 * 9.81 * TANK_H)));
            }
            record.energy.push(s.diagnostics().energy);
            next += 0.0005;
        }
        true
    })
    .unwrap_or_else(|e| panic!("tank impact: {e}"));
    record
}

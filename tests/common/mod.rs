//! Helpers shared by the whole-case tests: load the real case files with overrides, run them.
#![allow(dead_code)]

use sphale_core::case::{AnySimulation, Case};
use sphale_core::time::simulation::Simulation;
use std::path::PathBuf;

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

//! The bi-fluid model (docs/theory.md §11, docs/validation/two_phase.md): each fluid's mass
//! conserved to round-off, 0 ≤ Y ≤ 1, pure particles pure away from the interface, still water
//! under air at rest, and the short versions of the two-fluid cases. The full runs are
//! `--ignored` (scripts/two_phase_study.sh).

mod common;

use proptest::prelude::*;
use sphale_core::case::Case;
use sphale_core::time::simulation::Simulation;

/// Fluid particles: (x, y, |v|, Y).
fn fluid_state(sim: &Simulation<2>) -> Vec<([f64; 2], f64, f64)> {
    let p = &sim.particles;
    (0..p.fluid_count())
        .map(|i| ([p.x[i][0], p.x[i][1]], p.v[i].norm(), p.y[i]))
        .collect()
}

/// Whether `y` is a pure fluid: within 1e-9 of 0 or 1 (a particle next to a slightly mixed
/// one takes round-off amounts of the other fluid: 1 − Y ~ 1e-16, Y ~ 1e-24 were seen).
fn pure(y: f64) -> bool {
    y.min(1.0 - y) <= 1e-9
}

/// Checks what the model guarantees at any time: the masses of both fluids as at the start (to
/// `tolerance`), 0 ≤ Y ≤ 1, and mixed particles only within `reach` of a particle of the other
/// fluid (the interface), never inside either fluid.
fn check_invariants(sim: &Simulation<2>, start: (f64, f64), tolerance: f64, reach: f64) {
    let d = sim.diagnostics();
    let m1 = d
        .first_fluid_mass
        .expect("a two-fluid run reports fluid 1's mass");
    let (drift, drift1) = ((d.mass - start.0) / start.0, (m1 - start.1) / start.1);
    assert!(
        drift.abs() <= tolerance && drift1.abs() <= tolerance,
        "mass drift {drift:e}, fluid 1 {drift1:e}"
    );
    let state = fluid_state(sim);
    for (x, _, y) in &state {
        assert!((0.0..=1.0).contains(y), "Y = {y} at {x:?}");
        if pure(*y) {
            continue;
        }
        let near = |first: bool| {
            state.iter().any(|(xo, _, yo)| {
                (*yo > 0.5) == first
                    && ((xo[0] - x[0]).powi(2) + (xo[1] - x[1]).powi(2)).sqrt() < reach
            })
        };
        let near_other = near(true) && near(false);
        assert!(
            near_other,
            "a mixed particle (Y = {y}) at {x:?} away from the interface"
        );
    }
}

fn start_masses(sim: &Simulation<2>) -> (f64, f64) {
    let d = sim.diagnostics();
    (d.mass, d.first_fluid_mass.expect("two fluids"))
}

/// Water (depth 1) under air in a closed tank 1 × 1.5 at H/Δx = 20, water Tait c0 = 10 √(gH),
/// air linear, ρ = 1, c0 = 20 √(gH). Both at a background pressure of 10 Pa: at zero pressure
/// the lid's pressure floor (walls never pull) would over-push the top layer of air, which a
/// closed tank of one fluid at zero pressure does as well. γ-SPH-ALE with the velocity-residual
/// dissipation β = 100 (the one-fluid tank uses 50, docs/validation/hydrostatic_tank.md; with 50
/// the water's start-up transient peaks at 1.24e-3 √(gH)).
fn still_water_under_air(flux: &str) -> Case {
    let text = format!(
        r#"
dimension = 2
[domain]
min = [-0.2, -0.2]
max = [1.2, 1.7]
[resolution]
dx = 0.05
[[material]]
name = "water"
eos = {{ type = "tait", rho0 = 1000.0, c0 = 31.32, background_pressure = 10.0 }}
[[material]]
name = "air"
eos = {{ type = "linear", rho0 = 1.0, c0 = 62.64, p0 = 10.0 }}
[gravity]
g = [0.0, -9.81]
[scheme]
flux = "{flux}"
transported = "upwind_muscl"
beta = 100.0
[time]
geometric_constant = "lattice"
end = 6.386
[[fluid]]
min = [0.0, 0.0]
max = [1.0, 1.5]
material = "air"
profile = {{ type = "hydrostatic", surface = 1.5 }}
[[fluid.region]]
min = [0.0, 0.0]
max = [1.0, 1.0]
material = "water"
[[wall]]
type = "tank"
min = [0.0, 0.0]
max = [1.0, 1.5]
"#
    );
    Case::from_text(&text, "<still water under air>", None, &[]).unwrap_or_else(|e| panic!("{e}"))
}

/// Runs the still tank to `t` (in units of √(H/g)) and checks it stays at rest: every
/// particle's speed below `bound` √(gH) (sampled every 50 steps), no air particle below the
/// water's top layer, both masses to round-off; returns the largest speed of the last sample
/// over the largest of the run.
fn still_tank(flux: &str, t: f64, bound: f64) -> f64 {
    let case = still_water_under_air(flux);
    let mut sim = common::build_2d(&case, 2);
    let start = start_masses(&sim);
    let (scale, dx) = (9.81f64.sqrt(), case.spec.resolution.dx);
    let (mut water_max, mut air_max, mut last): (f64, f64, f64) = (0.0, 0.0, 0.0);
    let end = t / scale;
    while sim.time < end {
        sim.step(end).unwrap_or_else(|e| panic!("{flux}: {e}"));
        if sim.step.is_multiple_of(50) || sim.time >= end {
            let state = fluid_state(&sim);
            type Particle = ([f64; 2], f64, f64);
            let (water, air): (Vec<&Particle>, Vec<&Particle>) =
                state.iter().partition(|s| s.2 > 0.5);
            last = state.iter().map(|s| s.1).fold(0.0, f64::max);
            water_max = water.iter().map(|s| s.1).fold(water_max, f64::max);
            air_max = air.iter().map(|s| s.1).fold(air_max, f64::max);
            let water_top = water
                .iter()
                .map(|s| s.0[1])
                .fold(f64::NEG_INFINITY, f64::max);
            let air_bottom = air.iter().map(|s| s.0[1]).fold(f64::INFINITY, f64::min);
            assert!(
                air_bottom > water_top - 0.5 * dx,
                "{flux} at t = {}: air at {air_bottom} under water up to {water_top}",
                sim.time
            );
        }
    }
    check_invariants(&sim, start, 1e-12, 2.0 * case.spec.resolution.dx * 2.66);
    println!(
        "{flux}: max |v| water {:.3e}, air {:.3e} √(gH) to t = {t} √(H/g)",
        water_max / scale,
        air_max / scale
    );
    assert!(
        water_max.max(air_max) < bound * scale,
        "{flux}: max |v| water {:.3e}, air {:.3e} √(gH)",
        water_max / scale,
        air_max / scale
    );
    last / water_max.max(air_max)
}

/// The goal (docs/validation/two_phase.md): max |v| < 1e-3 √(gH).
#[test]
fn still_water_under_air_stays_at_rest_gamma() {
    still_tank("gamma", 5.0, 1e-3);
}

/// MUSCL-HLLC misses the goal in its start-up transient (up to 6e-3 √(gH) in the water and 8e-3
/// in the air within the first √(H/g), the contact's mass flux relaxing the interface,
/// docs/validation/two_phase.md), then settles: this checks the bound it reaches and that the
/// motion has decayed to under half its peak by 5 √(H/g).
#[test]
fn still_water_under_air_stays_at_rest_hllc() {
    let decay = still_tank("hllc", 5.0, 1e-2);
    assert!(
        decay < 0.5,
        "the motion did not settle: {decay:.2} of its peak"
    );
}

/// The goal's full length: to t = 20 √(H/g).
#[test]
#[ignore = "long: 20 √(H/g) for both fluxes"]
fn still_water_under_air_stays_at_rest_to_20_time_units() {
    still_tank("gamma", 20.0, 1e-3);
    still_tank("hllc", 20.0, 1e-2);
}

/// A periodic box of two fluids of density ratio `ratio` in a Taylor–Green vortex, the second
/// fluid in a stripe of width `width` turned by the flow.
fn stirred_pair(flux: &str, ratio: f64, width: f64) -> Case {
    let text = format!(
        r#"
dimension = 2
[domain]
min = [0.0, 0.0]
max = [1.0, 1.0]
periodic = [true, true]
[resolution]
dx = 0.04
[[material]]
name = "one"
eos = {{ type = "tait", rho0 = 1000.0, c0 = 20.0 }}
[[material]]
name = "two"
eos = {{ type = "linear", rho0 = {rho2}, c0 = 40.0 }}
[scheme]
flux = "{flux}"
[time]
end = 1.0
[[fluid]]
min = [0.0, 0.0]
max = [1.0, 1.0]
material = "one"
profile = {{ type = "taylor_green", speed = 1.0, length = 1.0 }}
[[fluid.region]]
min = [0.0, {lo}]
max = [1.0, {hi}]
material = "two"
"#,
        rho2 = 1000.0 / ratio,
        lo = 0.5 - 0.5 * width,
        hi = 0.5 + 0.5 * width,
    );
    Case::from_text(&text, "<stirred pair>", None, &[]).unwrap_or_else(|e| panic!("{e}"))
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 6, .. ProptestConfig::default() })]
    /// Both masses to round-off over 12 steps of a stirred pair, for either flux, any density
    /// ratio up to 1000 and any stripe; Y stays in [0, 1] and mixing stays at the interface.
    #[test]
    fn both_masses_are_conserved_to_round_off(
        gamma in any::<bool>(),
        ratio in prop::sample::select(vec![1.03, 1.8, 10.0, 1000.0]),
        width in 0.2f64..0.6,
    ) {
        let flux = if gamma { "gamma" } else { "hllc" };
        let case = stirred_pair(flux, ratio, width);
        let mut sim = common::build_2d(&case, 2);
        let start = start_masses(&sim);
        for _ in 0..12 {
            sim.step(f64::INFINITY).unwrap_or_else(|e| panic!("{flux}: {e}"));
        }
        check_invariants(&sim, start, 1e-13, 2.0 * 0.04 * 2.66);
    }
}

/// The Rayleigh–Taylor case at half its resolution to t = 1: both masses to round-off, and the
/// interface sharp — particles with 0.05 < α < 0.95 at most 3 to a column one spacing wide.
#[test]
fn rayleigh_taylor_interface_stays_sharp() {
    for flux in ["gamma", "hllc"] {
        let set = |k: &str, v: &str| format!("{k}={v}");
        let case = common::load(
            "rayleigh_taylor.toml",
            &[
                set("scheme.flux", flux),
                set("resolution.dx", "0.033333"),
                set("time.end", "1.0"),
            ],
        );
        let mut sim = common::build_2d(&case, 2);
        let start = start_masses(&sim);
        common::run_to(&mut sim, 1.0);
        check_invariants(&sim, start, 1e-12, 2.0 * 0.033333 * 2.66);
        let alpha = sim.volume_fraction();
        let p = &sim.particles;
        let mut columns = std::collections::HashMap::new();
        for (x, a) in p.x.iter().zip(&alpha).take(p.fluid_count()) {
            if *a > 0.05 && *a < 0.95 {
                *columns
                    .entry((x[0] / 0.033333).floor() as i64)
                    .or_insert(0usize) += 1;
            }
        }
        let widest = columns.values().copied().max().unwrap_or(0);
        println!("{flux}: mixed band at most {widest} layers at t = 1");
        assert!(widest <= 3, "{flux}: {widest} mixed layers in a column");
    }
}

//! The bi-fluid model (docs/theory.md §13, docs/validation/two_phase.md): each fluid's mass
//! conserved to round-off, 0 ≤ Y ≤ 1, pure particles pure away from the interface, still water
//! under air at rest, and the short versions of the two-fluid cases. The full runs are
//! `--ignored` (scripts/two_phase_study.sh).

mod common;

use common::{TANK_H, tank_impact};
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

/// Water carried into the particles `air` (ids) over their own air mass `air_mass`.
fn water_in_air(sim: &Simulation<2>, air: &std::collections::HashSet<u64>, air_mass: f64) -> f64 {
    let p = &sim.particles;
    let water: f64 = (0..p.fluid_count())
        .filter(|&i| air.contains(&p.id[i]))
        .map(|i| p.mass(i) * p.y[i])
        .sum();
    water / air_mass
}

/// Runs the still tank to `t` (in units of √(H/g)) and checks it stays at rest: every
/// particle's speed below `bound` √(gH) (sampled every 50 steps), no air particle below the
/// water's top layer, both masses to round-off, and the water carried into the particles that
/// started as air below `leak` times their air mass; returns the largest speed of the last
/// sample over the largest of the run.
fn still_tank(flux: &str, t: f64, bound: f64, leak: f64) -> f64 {
    let case = still_water_under_air(flux);
    let mut sim = common::build_2d(&case, 2);
    let start = start_masses(&sim);
    let p = &sim.particles;
    let air: std::collections::HashSet<u64> = (0..p.fluid_count())
        .filter(|&i| p.y[i] < 0.5)
        .map(|i| p.id[i])
        .collect();
    let air_mass: f64 = (0..p.fluid_count())
        .filter(|&i| p.y[i] < 0.5)
        .map(|i| p.mass(i))
        .sum();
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
    let carried = water_in_air(&sim, &air, air_mass);
    println!(
        "{flux}: max |v| water {:.3e}, air {:.3e} √(gH) to t = {t} √(H/g); water in the air's particles {carried:.3e} air masses",
        water_max / scale,
        air_max / scale
    );
    assert!(
        carried <= leak,
        "{flux}: {carried:.3e} air masses of water carried into the air's particles"
    );
    assert!(
        water_max.max(air_max) < bound * scale,
        "{flux}: max |v| water {:.3e}, air {:.3e} √(gH)",
        water_max / scale,
        air_max / scale
    );
    last / water_max.max(air_max)
}

/// The goal (docs/validation/two_phase.md): max |v| < 1e-3 √(gH), and the air's particles pure:
/// no mass crosses γ-SPH-ALE's contact.
#[test]
fn still_water_under_air_stays_at_rest_gamma() {
    still_tank("gamma", 5.0, 1e-3, 1e-12);
}

/// The same goals for MUSCL-HLLC (measured 4.9e-4 √(gH) in the water, 4.0e-4 in the air, and
/// 8e-14 air masses of water in the air's particles by 20 √(H/g)), and that the motion has
/// decayed to under half its peak by 5 √(H/g). Before each particle's density slope continued
/// its own fluid's profile across the interface and the walls showed the water its own column
/// above it unfloored (docs/validation/two_phase.md), its start-up reached 2.4e-3 √(gH) in the
/// rows under the interface and at the contact line; with the star states' interface on the
/// pair's mean velocity and each side carried to the midpoint, water crossed into the first
/// air row all along, 2.4 air masses by 5 √(H/g).
#[test]
fn still_water_under_air_stays_at_rest_hllc() {
    let decay = still_tank("hllc", 5.0, 1e-3, 1e-12);
    assert!(
        decay < 0.5,
        "the motion did not settle: {decay:.2} of its peak"
    );
}

/// The goal's full length: to t = 20 √(H/g).
#[test]
#[ignore = "long: 20 √(H/g) for both fluxes"]
fn still_water_under_air_stays_at_rest_to_20_time_units() {
    still_tank("gamma", 20.0, 1e-3, 1e-12);
    still_tank("hllc", 20.0, 1e-3, 1e-12);
}

/// A periodic unit box at Δx = 0.04 run with `flux`, its materials and fluid blocks in `body`.
fn periodic_box(flux: &str, body: &str) -> Case {
    let text = format!(
        r#"
dimension = 2
[domain]
min = [0.0, 0.0]
max = [1.0, 1.0]
periodic = [true, true]
[resolution]
dx = 0.04
[scheme]
flux = "{flux}"
[time]
end = 1.0
{body}"#
    );
    Case::from_text(&text, "<periodic box>", None, &[]).unwrap_or_else(|e| panic!("{e}"))
}

/// A periodic box of two fluids of density ratio `ratio` in a Taylor–Green vortex, the second
/// fluid in a stripe of width `width` turned by the flow.
fn stirred_pair(flux: &str, ratio: f64, width: f64) -> Case {
    let body = format!(
        r#"
[[material]]
name = "one"
eos = {{ type = "tait", rho0 = 1000.0, c0 = 20.0 }}
[[material]]
name = "two"
eos = {{ type = "linear", rho0 = {rho2}, c0 = 40.0 }}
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
    periodic_box(flux, &body)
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

/// Linear growth rate of a wave `k` on a heavy fluid resting on a light one, both unbounded and
/// of kinematic viscosity ν (docs/validation/two_phase.md). In each fluid the vertical velocity
/// is w = A e^(∓kz) + B e^(∓qz), q² = k² + σ/ν; the interface keeps w, ∂w/∂z and the
/// tangential stress continuous and balances the jump of normal stress against the displaced
/// weight. σ is where that 4 × 4 system turns singular: bisection on its determinant between
/// 0 and the inviscid √(A k g), which viscosity only lowers.
fn viscous_growth_rate(k: f64, g: f64, light: f64, heavy: f64, nu: f64) -> f64 {
    let det = |s: f64| {
        let q = (k * k + s / nu).sqrt();
        let (m1, m2) = (light * nu, heavy * nu);
        let buoyancy = (heavy - light) * g / s;
        let normal = |rho: f64, mu: f64, r: f64| {
            (-rho * s * r + mu * (r.powi(3) - 3.0 * k * k * r)) / (k * k)
        };
        nalgebra::Matrix4::new(
            1.0,
            1.0,
            -1.0,
            -1.0,
            k,
            q,
            k,
            q,
            2.0 * m1 * k * k,
            m1 * (q * q + k * k),
            -2.0 * m2 * k * k,
            -m2 * (q * q + k * k),
            normal(light, m1, k) + buoyancy,
            normal(light, m1, q) + buoyancy,
            normal(heavy, m2, k),
            normal(heavy, m2, q),
        )
        .determinant()
    };
    let atwood = (heavy - light) / (heavy + light);
    let (mut lo, mut hi) = (1e-9, 1.0001 * (atwood * k * g).sqrt());
    assert!(
        det(lo) * det(hi) < 0.0,
        "no growing mode between {lo} and {hi}"
    );
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if det(lo) * det(mid) > 0.0 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    0.5 * (lo + hi)
}

/// The reference's limits: inviscid √(A k g) as ν → 0, the single viscous fluid's
/// (σ + 2νk²)² − 4ν²k³q = gk as the light fluid's density → 0 (Chandrasekhar's free surface
/// with gravity reversed), and Stokes's Δρ g / (2k(μ₁ + μ₂)) at large ν.
#[test]
fn viscous_linear_theory_has_its_limits() {
    let (k, g) = (2.0 * std::f64::consts::PI, 1.0);
    let inviscid = ((0.8 / 2.8) * k * g).sqrt();
    let low = viscous_growth_rate(k, g, 1.0, 1.8, 1e-8);
    assert!(
        (low / inviscid - 1.0).abs() < 2e-3,
        "ν → 0: {low} against {inviscid}"
    );
    let nu = 0.05;
    let single = viscous_growth_rate(k, g, 1e-12, 1.0, nu);
    let q = (k * k + single / nu).sqrt();
    let residual = (single + 2.0 * nu * k * k).powi(2) - 4.0 * nu * nu * k.powi(3) * q - g * k;
    assert!(
        residual.abs() < 1e-6 * g * k,
        "free surface: residual {residual}"
    );
    let stokes = 0.8 * g / (2.0 * k * (1.0 + 1.8) * 10.0);
    let slow = viscous_growth_rate(k, g, 1.0, 1.8, 10.0);
    assert!(
        (slow / stokes - 1.0).abs() < 2e-3,
        "Stokes: {slow} against {stokes}"
    );
}

/// σ of a = c₊ e^(σt) + c₋ e^(−σt) fitted in relative error to the samples (t, a) from t = 0.5
/// (past the particles' adjustment to the displaced interface) to a = 0.1 (k a = 0.6): from rest
/// a displaced interface grows as a cosh, viscosity and the start leave c₊ and c₋ free. For
/// each σ of a grid of 1/1000 the coefficients are a 2 × 2 least-squares solve.
fn growth_fit(t: &[f64], a: &[f64]) -> f64 {
    let samples: Vec<(f64, f64)> = t
        .iter()
        .zip(a)
        .filter(|&(&t, &a)| t >= 0.5 && a < 0.1)
        .map(|(&t, &a)| (t, a))
        .collect();
    assert!(
        samples.len() >= 5,
        "only {} samples in the linear range",
        samples.len()
    );
    let residual = |s: f64| {
        let (mut m, mut r) = ([[0.0; 2]; 2], [0.0; 2]);
        for &(t, a) in &samples {
            let basis = [(s * t).exp() / a, (-s * t).exp() / a];
            for (i, bi) in basis.iter().enumerate() {
                r[i] += bi;
                for (j, bj) in basis.iter().enumerate() {
                    m[i][j] += bi * bj;
                }
            }
        }
        let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
        let c = [
            (r[0] * m[1][1] - r[1] * m[0][1]) / det,
            (r[1] * m[0][0] - r[0] * m[1][0]) / det,
        ];
        samples
            .iter()
            .map(|&(t, a)| ((c[0] * (s * t).exp() + c[1] * (-s * t).exp()) / a - 1.0).powi(2))
            .sum::<f64>()
    };
    (200..=2000)
        .map(|n| n as f64 * 1e-3)
        .min_by(|x, y| residual(*x).total_cmp(&residual(*y)))
        .expect("a grid")
}

/// Runs cases/rayleigh_taylor_linear.toml with `overrides` to t = 2.4 and returns the growth
/// rate of its interface's first mode, a = −2 Σ ω (1 − α) sin(kx) (the box is one wavelength
/// wide), sampled every 0.05, with both masses checked to round-off.
fn rayleigh_taylor_growth(overrides: &[&str]) -> f64 {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let case = common::load("rayleigh_taylor_linear.toml", &overrides);
    let mut sim = common::build_2d(&case, 2);
    let start = start_masses(&sim);
    let k = 2.0 * std::f64::consts::PI;
    let (mut t, mut a, mut next) = (Vec::new(), Vec::new(), 0.0);
    sim.advance_to(2.4, |s, _| {
        if s.time >= next {
            let alpha = s.volume_fraction();
            let p = &s.particles;
            let mode: f64 = (0..p.fluid_count())
                .map(|i| -2.0 * p.omega[i] * (1.0 - alpha[i]) * (k * p.x[i][0]).sin())
                .sum();
            t.push(s.time);
            a.push(mode.abs());
            next += 0.05;
        }
        true
    })
    .unwrap_or_else(|e| panic!("{e}"));
    check_invariants(&sim, start, 1e-12, 2.0 * case.spec.resolution.dx * 2.66);
    growth_fit(&t, &a)
}

/// Runs the growth-rate case with `base` overrides for γ-SPH-ALE (the case file's flux) and
/// low-Mach MUSCL-HLLC, and checks each rate within `tolerance` of viscous linear theory.
fn assert_growth_rate(base: &[&str], label: &str, tolerance: f64) {
    let theory = viscous_growth_rate(2.0 * std::f64::consts::PI, 1.0, 1.0, 1.8, 2.0 / 420.0);
    for (name, scheme) in common::CASE_FLUX_AND_LOW_MACH_HLLC {
        let sigma = rayleigh_taylor_growth(&[base, scheme].concat());
        println!("{name}, {label}: σ = {sigma:.4} against {theory:.4}");
        assert!(
            (sigma / theory - 1.0).abs() < tolerance,
            "{name}: σ = {sigma} against {theory}"
        );
    }
}

/// The small-amplitude Rayleigh–Taylor wave grows at viscous linear theory's rate (1.050 for
/// A = 0.286, k = 2π, ν = 1/210) at half the case file's resolution (1/Δx = 30) with the
/// displacement doubled to 0.02 (0.6 Δx; 0.01 falls between the particle rows): within 15 %
/// with γ-SPH-ALE (measured −10.6 %) and with low-Mach MUSCL-HLLC (−10.5 %; without the
/// low-Mach reconstruction −75.7 %: its Riemann dissipation, of order ρ c0 Δv at flow speeds
/// below 10⁻² c0, holds the wave back, docs/validation/two_phase.md).
#[test]
fn rayleigh_taylor_grows_at_the_viscous_linear_rate() {
    let coarse = [
        "resolution.dx=0.033333",
        "fluid.0.region.0.below.amplitude=-0.02",
    ];
    assert_growth_rate(&coarse, "1/Δx = 30", 0.15);
}

/// The goal (docs/validation/two_phase.md, growth rate): at the case file's 1/Δx = 60 and
/// amplitude 0.01 the growth rate is within 10 % of viscous linear theory, with γ-SPH-ALE
/// (measured −4.4 %) and low-Mach MUSCL-HLLC (−4.1 %; plain MUSCL-HLLC −51 %).
#[test]
#[ignore = "long: 8 316 particles to t = 2.4 with two schemes, about 3 min"]
fn rayleigh_taylor_grows_at_the_viscous_linear_rate_at_the_case_resolution() {
    assert_growth_rate(&[], "1/Δx = 60", 0.10);
}

/// The water–air tank impact (cases/dam_break_water_air.toml) at H/Δx = 20 to t √(g/H) = 1.2,
/// γ-SPH-ALE: the water stays as incompressible as in the one-fluid run — its densest particle
/// within 1 % of ρ0 (the one-fluid case reaches 0.55 % before its impact) — and the total energy
/// does not grow (measured 1 007.5 kg/m³, energy +1e-6). Without the contact rule (13.5) of
/// docs/theory.md (mutation checked: 1 163.9 kg/m³, energy +4.4 %) the air's motion compresses
/// the water particles facing it: at H/Δx = 40 they reached 1 069 kg/m³ by T = 0.9, the energy
/// rose from T = 0.5 on and the run blew up at T = 3.9.
#[test]
fn water_facing_air_is_not_compressed_by_it() {
    let case = common::load(
        "dam_break_water_air.toml",
        &["resolution.dx=0.03".to_string(), "time.end=0.3".to_string()],
    );
    let mut sim = common::build_2d(&case, 2);
    let start = start_masses(&sim);
    let e0 = sim.diagnostics().energy;
    let (mut densest, mut energy): (f64, f64) = (0.0, e0);
    sim.advance_to(1.2 / (9.81f64 / 0.6).sqrt(), |s, _| {
        if !s.step.is_multiple_of(10) {
            return true;
        }
        let p = &s.particles;
        let water = (0..p.fluid_count()).filter(|&i| p.y[i] > 0.5);
        densest = water.map(|i| p.rho[i]).fold(densest, f64::max);
        energy = energy.max(s.diagnostics().energy);
        true
    })
    .unwrap_or_else(|e| panic!("{e}"));
    check_invariants(&sim, start, 1e-12, 2.0 * 0.03 * 2.66);
    println!("water ρ ≤ {densest:.2}, energy ≤ {energy:.3} (start {e0:.3})");
    assert!(densest < 1010.0, "water compressed to {densest} kg/m³");
    assert!(
        energy <= e0 * (1.0 + 1e-4),
        "energy rose to {energy} from {e0}"
    );
}

/// Buchner's 0.2 H and Lobovsky's sensors (z = 3, 15, 30, 80 mm scaled by H/0.3 m).
const TANK_SENSORS: [f64; 5] = [
    0.2 * TANK_H,
    0.003 * 2.0,
    0.015 * 2.0,
    0.03 * 2.0,
    0.08 * 2.0,
];

/// The share of the load through 3.3 < T < 5 (`signal`, at z = 15 mm × H/0.3) inside Lobovsky's
/// 2.5–97.5 % band of repeated experiments (docs/validation/data/), and its mean.
fn inside_lobovsky_band(signal: &[(f64, f64)]) -> (f64, f64) {
    let path = common::data_path("lobovsky_2014_sensor2_z15mm_percentiles.csv");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    let band: Vec<[f64; 3]> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|x| x.trim().parse().unwrap()).collect();
            [v[0], v[1], v[3]]
        })
        .collect();
    let at = |t: f64| {
        let k = band.partition_point(|b| b[0] < t).clamp(1, band.len() - 1);
        let (a, b) = (band[k - 1], band[k]);
        let s = (t - a[0]) / (b[0] - a[0]);
        (a[1] + s * (b[1] - a[1]), a[2] + s * (b[2] - a[2]))
    };
    let window: Vec<(f64, f64)> = signal
        .iter()
        .copied()
        .filter(|s| (3.3..=5.0).contains(&s.0))
        .collect();
    let inside = window
        .iter()
        .filter(|(t, p)| {
            let (lo, hi) = at(*t);
            (lo..=hi).contains(p)
        })
        .count();
    let mean = window.iter().map(|s| s.1).sum::<f64>() / window.len() as f64;
    (inside as f64 / window.len() as f64, mean)
}

/// The front's distance from the column's face (2H) at `t`, in H.
fn front_run(front: &[(f64, f64)], t: f64) -> f64 {
    let after = front.iter().position(|s| s.0 >= t).expect("run past t");
    (front[after].1 - 2.0 * TANK_H) / TANK_H
}

/// The water–air tank impact as its case file runs it (H/Δx = 40, γ-SPH-ALE), beside the
/// one-fluid `cases/dam_break_tank.toml`, against the goals of docs/validation/two_phase.md
/// that it meets: to t √(g/H) = 8 without blow-up, both masses to round-off, the total energy
/// never above its start (the contact's pressure term (13.6); without it the energy rose from
/// T ≈ 3 and the run ended at T = 7.25); the front at T = 1, 1.5, 2, the impact onset (of the
/// load's running mean, [`common::smoothed_onset`]) and the mean load at 0.2 H over 3.3–5 within 5 % of
/// the one-fluid run (measured on two threads −2.2 %, +2.3 %, +3.9 %; the load was +8.0 % while
/// the walls that see water alone were not floored). Printed, not met
/// (docs/validation/two_phase.md): the second peak (goal 5.6–6.2; measured 6.44–6.53 here,
/// 5.68–6.72 in the CLI run, whose steps stop at its outputs; the running mean's 6.08–6.41
/// there) and the share of the 15 mm load in Lobovsky's band (30 %).
#[test]
#[ignore = "validation run: about 50 min on 2 threads"]
fn water_air_tank_impact_runs_to_the_end_with_the_one_fluid_front_and_load() {
    let mut one_fluid = common::build_2d(&common::load("dam_break_tank.toml", &[]), 2);
    let one = tank_impact(&mut one_fluid, 5.0, &TANK_SENSORS, |_| {});
    let mut sim = common::build_2d(&common::load("dam_break_water_air.toml", &[]), 2);
    let start = start_masses(&sim);
    let two = tank_impact(&mut sim, 8.0, &TANK_SENSORS, |_| {});
    check_invariants(&sim, start, 1e-12, 2.0 * 0.015 * 2.66);
    let (e0, e_max) = (
        two.energy[0],
        two.energy.iter().copied().fold(0.0, f64::max),
    );
    eprintln!(
        "water–air: {} steps, {} wall bounces, energy ≤ {e_max:.2} (start {e0:.2})",
        sim.step,
        sim.wall_bounces()
    );
    assert!(
        e_max <= e0 * (1.0 + 1e-4),
        "energy rose to {e_max} from {e0}"
    );
    for t in [1.0, 1.5, 2.0] {
        let (ours, theirs) = (front_run(&two.front, t), front_run(&one.front, t));
        eprintln!("front at T = {t}: {ours:.3} H against {theirs:.3} H one-fluid");
        assert!((ours / theirs - 1.0).abs() <= 0.05, "front at T = {t}");
    }
    let (ours, theirs) = (
        common::impact_measures(&two.loads[0]),
        common::impact_measures(&one.loads[0]),
    );
    let onsets = (
        common::smoothed_onset(&two.loads[0]),
        common::smoothed_onset(&one.loads[0]),
    );
    eprintln!(
        "at 0.2 H: onset {:.3} against {:.3} (first sample {:.3} against {:.3}), mean over 3.3–5 \
         {:.3} against {:.3} one-fluid",
        onsets.0, onsets.1, ours.0, theirs.0, ours.1, theirs.1
    );
    assert!((onsets.0 / onsets.1 - 1.0).abs() <= 0.05, "onset");
    assert!((ours.1 / theirs.1 - 1.0).abs() <= 0.05, "mean load");
    for (z, signal) in TANK_SENSORS.iter().zip(&two.loads) {
        let (second, smoothed) = (
            common::impact_measures(signal).2,
            common::smoothed_peak(signal),
        );
        eprintln!(
            "second peak at z = {z:.3} m: {second:.3}, of the running mean {smoothed:.3} (goal \
             5.6–6.2)"
        );
    }
    let (inside, mean15) = inside_lobovsky_band(&two.loads[2]);
    eprintln!(
        "z = 15 mm × H/0.3, 3.3–5: {:.0} % inside Lobovsky's band, mean {mean15:.3}",
        100.0 * inside
    );
}

/// Distance from the gate at x = 0.4 m to a lock-exchange current's nose, as
/// scripts/plot_two_phase.py reads it: walking away from the gate (`direction` ±1) in columns
/// 2Δx wide, the end of the unbroken run of columns holding at least 0.05 H of the current's fluid
/// (`x` its particles' abscissae, `volume` their ω). Lone particles thrown ahead do not count.
fn lock_exchange_front(x: &[f64], volume: &[f64], direction: f64, dx: f64) -> f64 {
    let (gate, height, width) = (0.4, 0.1, 2.0 * dx);
    let mut depth = Vec::<f64>::new();
    for (&xi, &w) in x.iter().zip(volume) {
        let distance = direction * (xi - gate);
        if distance > 0.0 {
            let column = (distance / width) as usize;
            if column >= depth.len() {
                depth.resize(column + 1, 0.0);
            }
            depth[column] += w / width;
        }
    }
    let run = depth.iter().take_while(|&&d| d >= 0.05 * height).count();
    run as f64 * width
}

/// Least-squares slope of the points (t, x) whose x lies in `window`.
fn slope_within(points: &[(f64, f64)], window: std::ops::Range<f64>) -> f64 {
    let inside: Vec<_> = points.iter().filter(|(_, x)| window.contains(x)).collect();
    assert!(
        inside.len() >= 3,
        "too few fronts in {window:?}: {points:?}"
    );
    let n = inside.len() as f64;
    let (mt, mx) = (
        inside.iter().map(|p| p.0).sum::<f64>() / n,
        inside.iter().map(|p| p.1).sum::<f64>() / n,
    );
    let num: f64 = inside.iter().map(|(t, x)| (t - mt) * (x - mx)).sum();
    let den: f64 = inside.iter().map(|(t, _)| (t - mt).powi(2)).sum();
    num / den
}

/// Härtel, Meiburg & Necker's front speed Fr_H for the wall type `boundary` ("free_slip" or
/// "no_slip"), from docs/validation/data/.
fn hartel_froude(boundary: &str) -> f64 {
    let path = common::data_path("hartel_2000_front_speeds_fluidity.csv");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path:?}: {e}"));
    let mut rows = text.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = rows.next().expect("a header").split(',').collect();
    let column = header
        .iter()
        .position(|&c| c == "Fr_H")
        .expect("an Fr_H column");
    rows.map(|l| l.split(',').collect::<Vec<_>>())
        .find(|r| r[0] == boundary)
        .map(|r| r[column].trim().parse().expect("a number"))
        .unwrap_or_else(|| panic!("no {boundary} row in {path:?}"))
}

/// The lock exchange (cases/lock_exchange.toml, γ-SPH-ALE) at H/Δx = 40 to t = 5 s: the salt
/// current along the floor runs at Härtel, Meiburg & Necker's free-slip Fr_H = 0.477 within 5 %
/// (the fronts read every 0.25 s and fitted between 0.05 and 0.3 m from the gate, as
/// scripts/plot_two_phase.py does; the CLI's run measured 0.464, −2.8 %), with both masses to
/// round-off. Printed, not met (docs/validation/two_phase.md): the fresh current under the lid,
/// which keeps pace to t ≈ 3 s and then slows (the CLI's run 0.343).
#[test]
#[ignore = "validation run: about 25 min on 2 threads"]
fn lock_exchange_salt_front_runs_at_the_dns_speed() {
    let case = common::load("lock_exchange.toml", &["resolution.dx=0.0025".to_string()]);
    let dx = case.spec.resolution.dx;
    let mut sim = common::build_2d(&case, 2);
    let start = start_masses(&sim);
    let (mut fresh, mut salt) = (Vec::new(), Vec::new());
    for k in 1..=20 {
        let t = 0.25 * k as f64;
        common::run_to(&mut sim, t);
        let alpha = sim.volume_fraction();
        let p = &sim.particles;
        let n = p.fluid_count();
        let pick = |light: bool| -> (Vec<f64>, Vec<f64>) {
            (0..n)
                .filter(|&i| (alpha[i] > 0.5) == light)
                .map(|i| (p.x[i][0], p.omega[i]))
                .unzip()
        };
        let ((xf, wf), (xs, ws)) = (pick(true), pick(false));
        fresh.push((t, lock_exchange_front(&xf, &wf, 1.0, dx)));
        salt.push((t, lock_exchange_front(&xs, &ws, -1.0, dx)));
    }
    // Mixed particles only within two kernel supports (2h each) of both fluids.
    let support = 2.0 * case.spec.resolution.h_over_dx * dx;
    check_invariants(&sim, start, 1e-12, 2.0 * support);
    // √(g'H) of the case file: g = 9.81, (ρ2 − ρ1)/ρ1 = 0.03, H = 0.1 m.
    let (scale, reference) = ((9.81 * 0.03 * 0.1_f64).sqrt(), hartel_froude("free_slip"));
    let (fr_fresh, fr_salt) = (
        slope_within(&fresh, 0.05..0.3) / scale,
        slope_within(&salt, 0.05..0.3) / scale,
    );
    eprintln!(
        "lock exchange, H/Δx = 40, to t = 5 s: Fr_H fresh {fr_fresh:.4}, salt {fr_salt:.4} \
         (Härtel free-slip {reference}); {} wall bounces; fronts (t, fresh, salt): {:?}",
        sim.wall_bounces(),
        fresh
            .iter()
            .zip(&salt)
            .map(|(f, s)| (f.0, f.1, s.1))
            .collect::<Vec<_>>()
    );
    assert!(
        (fr_salt / reference - 1.0).abs() <= 0.05,
        "salt front Fr_H {fr_salt} against {reference}"
    );
}

/// Shifting next to the other fluid (docs/theory.md §6.7), in the lock exchange at H/Δx = 10
/// to t = 0.5 s: with the whole shift the particles at the interface take in some of the other
/// fluid (the control: this scene does mix); with `shift_interface = "lagrangian"` every
/// particle stays pure, as without shifting, and both masses hold to round-off.
#[test]
fn shifting_keeps_the_interface_pure_when_its_particles_follow_the_flow() {
    let impure = |interface: &str| {
        let overrides = [
            "resolution.dx=0.01",
            "scheme.transport=shifting",
            &format!("scheme.shift_interface={interface}"),
            "time.end=0.5",
        ]
        .map(String::from);
        let case = common::load("lock_exchange.toml", &overrides);
        let support = 2.0 * case.spec.resolution.h_over_dx * case.spec.resolution.dx;
        let mut sim = common::build_2d(&case, 2);
        let start = start_masses(&sim);
        common::run_to(&mut sim, 0.5);
        check_invariants(&sim, start, 1e-12, 2.0 * support);
        fluid_state(&sim)
            .iter()
            .filter(|(_, _, y)| !pure(*y))
            .count()
    };
    let (free, lagrangian) = (impure("free"), impure("lagrangian"));
    println!(
        "impure particles at t = 0.5 s: {free} with the whole shift, {lagrangian} without it at the interface"
    );
    assert!(
        free > 0,
        "the whole shift left every particle pure: the test sees no mixing"
    );
    assert_eq!(
        lagrangian, 0,
        "{lagrangian} particles mixed with Lagrangian interface particles"
    );
}

/// The volume relaxation (docs/theory.md §1.7) in the lock exchange at H/Δx = 10 to t = 3 s:
/// without it the particles' kernel sums drift from one and the conservative pair gradient's
/// p ∇S, with p ≈ 2 kPa, holds up part of the water's weight, so the pressure at the channel's
/// salt end rises with depth 5 % faster than ρg (measured: 10 717 against 10 154 Pa/m; the
/// control); with it the column stays within 1 % of hydrostatic (measured 0.1 %), and both
/// masses hold to round-off.
#[test]
fn volume_relaxation_keeps_the_closed_channel_hydrostatic() {
    let gradient_error = |relaxation: Option<&str>| {
        let mut overrides = vec!["resolution.dx=0.01".to_string(), "time.end=3".to_string()];
        overrides.extend(relaxation.map(|tau| format!("scheme.volume_relaxation={tau}")));
        let case = common::load("lock_exchange.toml", &overrides);
        let dx = case.spec.resolution.dx;
        let support = 2.0 * case.spec.resolution.h_over_dx * dx;
        let mut sim = common::build_2d(&case, 2);
        let start = start_masses(&sim);
        common::run_to(&mut sim, 3.0);
        check_invariants(&sim, start, 1e-12, 2.0 * support);
        // dp/dy by least squares over the column at the salt end, away from lid and floor.
        let (p, parts) = (sim.pressure(), &sim.particles);
        let fluid = parts.fluid_count();
        let column: Vec<(f64, f64, f64)> = (parts.x[..fluid].iter().zip(&p).zip(&parts.rho))
            .filter(|((x, _), _)| (x[0] - 0.75).abs() < 2.0 * dx && x[1] > 0.02 && x[1] < 0.08)
            .map(|((x, pi), rho)| (x[1], *pi, *rho))
            .collect();
        let profile: Vec<(f64, f64)> = column.iter().map(|&(y, p, _)| (y, p)).collect();
        let slope = slope_within(&profile, f64::NEG_INFINITY..f64::INFINITY);
        let weight = column.iter().map(|c| c.2).sum::<f64>() / column.len() as f64 * 9.81;
        println!(
            "volume_relaxation {relaxation:?}: dp/dy {slope:.0} Pa/m at the salt end, ρg {weight:.0}"
        );
        (-slope / weight - 1.0).abs()
    };
    let (without, with) = (gradient_error(None), gradient_error(Some("0.05")));
    assert!(
        without > 0.03,
        "without relaxation the column is within {without:.4} of hydrostatic: the test sees no drift"
    );
    assert!(
        with < 0.01,
        "with relaxation the column is {with:.4} off hydrostatic"
    );
}

/// A drop of water (3 × 3 particles) compressed to 1e5 Pa in a periodic box of air at rest
/// (no gravity), γ-SPH-ALE: the contact's pressure term (docs/theory.md (13.6)) lets the drop
/// expand into the air until the two pressures meet, as a drop thrown off the tank impact's
/// breaker must. Without it (the velocity jump of (13.5) alone) the drop keeps its pressure.
#[test]
fn a_compressed_drop_expands_into_the_air_around_it() {
    let body = r#"
[[material]]
name = "water"
eos = { type = "tait", rho0 = 1000.0, c0 = 20.0, background_pressure = 10.0 }
[[material]]
name = "air"
eos = { type = "linear", rho0 = 1.0, c0 = 40.0, p0 = 10.0 }
[[fluid]]
min = [0.0, 0.0]
max = [1.0, 1.0]
material = "air"
[[fluid.region]]
min = [0.44, 0.44]
max = [0.56, 0.56]
material = "water"
pressure = 1e5
"#;
    let case = periodic_box("gamma", body);
    let mut sim = common::build_2d(&case, 2);
    let start = start_masses(&sim);
    let drop_pressure = |s: &Simulation<2>| {
        let (p, pressure) = (&s.particles, s.pressure());
        let water: Vec<usize> = (0..p.fluid_count()).filter(|&i| p.y[i] > 0.5).collect();
        assert_eq!(water.len(), 9);
        water.iter().map(|&i| pressure[i]).fold(0.0, f64::max)
    };
    let (p0, e0) = (drop_pressure(&sim), sim.diagnostics().energy);
    let mut energy: f64 = e0;
    sim.advance_to(0.05, |s, _| {
        energy = energy.max(s.diagnostics().energy);
        true
    })
    .unwrap_or_else(|e| panic!("{e}"));
    check_invariants(&sim, start, 1e-12, 2.0 * 0.04 * 2.66);
    let p1 = drop_pressure(&sim);
    println!(
        "drop pressure {p0:.4e} → {p1:.4e} Pa by t = 0.05 s; energy ≤ {energy:.4e} (start {e0:.4e})"
    );
    assert!(p1 < 0.05 * p0, "the drop kept {p1} Pa of {p0}");
    assert!(
        energy <= e0 * (1.0 + 1e-9),
        "energy rose to {energy} from {e0}"
    );
}

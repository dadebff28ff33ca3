//! Colagrossi's rotating square patch (docs/validation/rotating_patch.md). The default run checks,
//! at a coarse L/Δx = 25 to tω = 0.5, the low-Mach behaviour of γ-SPH-ALE against MUSCL-HLLC; the
//! `--ignored` test checks the goals at L/Δx = 100, M = 0.1 to tω = 2 (minutes). The whole study
//! (both fluxes, M = 0.1 and 0.01, L/Δx = 50–200) is `scripts/rotating_patch_study.sh`.

mod common;

use common::{build_2d, load};
use sphale_core::Vector;

/// What the tests compare: kinetic-energy loss, the largest kinetic-energy gain over the
/// start at any step (0 if it only falls), arm-length growth, mean centre pressure over the
/// run, and the closest pair among bulk particles in units of Δx.
struct Patch {
    ke_loss: f64,
    ke_peak_gain: f64,
    arm_growth: f64,
    centre_pressure: f64,
    closest_bulk_pair: f64,
}

/// Runs the patch with `flux` at Mach number `mach` and L/Δx = `res` to tω = `end`, sampling
/// the Shepard centre pressure (in units of ρ0 ω² L²) after every step.
fn patch(flux: &str, mach: f64, res: f64, end: f64) -> Patch {
    patch_with(flux, mach, res, end, &[])
}

/// `patch` with more overrides.
fn patch_with(flux: &str, mach: f64, res: f64, end: f64, extra: &[&str]) -> Patch {
    let mut overrides = vec![
        format!("scheme.flux={flux}"),
        format!("eos.c0={}", 1.0 / mach),
        format!("resolution.dx={}", 1.0 / res),
        format!("time.end={end}"),
    ];
    overrides.extend(extra.iter().map(|s| s.to_string()));
    let mut sim = build_2d(&load("rotating_patch.toml", &overrides), 2);
    let start = sim.diagnostics();
    // The lattice's interior neighbour count, taken after the first step (the neighbour list
    // exists from then on), before anything can clump.
    let mut lattice = 0;
    let centre = [Vector::<2>::zeros()];
    let (mut sum, mut weight) = (0.0, 0.0);
    let mut last = 0.0;
    let mut ke_peak = start.kinetic;
    sim.advance_to(end, |s, report| {
        // Time-weighted mean, so that small and large steps count alike.
        sum += s.probe_pressure(&centre)[0] / 1000.0 * report.dt;
        weight += report.dt;
        last = s.time;
        ke_peak = ke_peak.max(s.diagnostics().kinetic);
        if lattice == 0 {
            lattice = s.neighbour_counts().into_iter().max().unwrap_or(0);
        }
        true
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert!((last - end).abs() < 1e-12);
    let finish = sim.diagnostics();
    assert!((finish.mass - start.mass).abs() <= 1e-12 * start.mass);
    Patch {
        ke_loss: 1.0 - finish.kinetic / start.kinetic,
        ke_peak_gain: ke_peak / start.kinetic - 1.0,
        arm_growth: finish.r_max - start.r_max,
        centre_pressure: sum / weight,
        closest_bulk_pair: closest_bulk_pair(&sim, 1.0 / res, lattice),
    }
}

/// Smallest distance / Δx from a bulk particle (one with at least 90 % of the initial
/// lattice's interior neighbour count `lattice`, i.e. a full kernel support, away from the
/// free surface) to any other particle: a clump shows as a pair much closer than the lattice
/// spacing (docs/validation/rotating_patch.md: none below 0.5 Δx). The reference is the start's
/// count, not the end's largest, which a crowded spot would raise until the true bulk no longer
/// counts.
fn closest_bulk_pair(
    sim: &sphale_core::time::simulation::Simulation<2>,
    dx: f64,
    lattice: usize,
) -> f64 {
    assert!(lattice > 0, "no neighbour count recorded");
    let counts = sim.neighbour_counts();
    let full = lattice as f64;
    let x = &sim.particles.x;
    let bulk: Vec<usize> = (0..x.len())
        .filter(|&i| counts[i] as f64 >= 0.9 * full)
        .collect();
    // A stretched patch keeps most of its particles inside; an empty bulk would pass idly.
    assert!(
        bulk.len() * 4 >= x.len(),
        "only {} of {} particles in the bulk",
        bulk.len(),
        x.len()
    );
    let mut best = f64::INFINITY;
    for &i in &bulk {
        let xi = &x[i];
        for (j, xj) in x.iter().enumerate() {
            if i != j {
                best = best.min((xi - xj).norm());
            }
        }
    }
    best / dx
}

/// p(0, 0, 0) of the Fourier-series initial pressure, in units of ρ0 ω² L² (docs/theory.md
/// (12.2); docs/validation/rotating_patch.md).
const P0: f64 = -0.147343;

/// The velocity-residual dissipation (scheme.beta, crate::flux::gamma) scales with the flow
/// speed, not c: what it takes from the patch must not depend on the Mach number, where a
/// Riemann-type ρc̄|Δv| term takes ~10× more at M = 0.01 than at M = 0.1. Measured at
/// L/Δx = 25, tω = 0.5, β = 10: +0.318 % (M = 0.1) and +0.355 % (M = 0.01) of the initial
/// kinetic energy beyond the β = 0 loss.
#[test]
fn velocity_residual_dissipation_does_not_depend_on_the_mach_number() {
    let extra_loss = |mach| {
        let plain = patch("gamma", mach, 25.0, 0.5);
        let damped = patch_with("gamma", mach, 25.0, 0.5, &["scheme.beta=10"]);
        eprintln!(
            "M = {mach}: KE loss {:.3} % (β = 0) → {:.3} % (β = 10)",
            100.0 * plain.ke_loss,
            100.0 * damped.ke_loss
        );
        damped.ke_loss - plain.ke_loss
    };
    let (fast, slow) = (extra_loss(0.1), extra_loss(0.01));
    assert!(fast > 1e-4, "β = 10 must dissipate: {fast}");
    assert!(
        (slow - fast).abs() < 0.25 * fast,
        "extra loss {slow} at M = 0.01 vs {fast} at M = 0.1"
    );
}

#[test]
fn gamma_sph_ale_is_mach_independent_where_muscl_hllc_freezes() {
    let run = |flux, mach| patch(flux, mach, 25.0, 0.5);
    let gamma = [run("gamma", 0.1), run("gamma", 0.01)];
    let hllc = [run("hllc", 0.1), run("hllc", 0.01)];
    for (name, p) in [
        ("γ M=0.1", &gamma[0]),
        ("γ M=0.01", &gamma[1]),
        ("HLLC M=0.1", &hllc[0]),
        ("HLLC M=0.01", &hllc[1]),
    ] {
        eprintln!(
            "{name}: KE loss {:.3} %, r_max growth {:.4}, mean centre pressure {:.4}, closest bulk pair {:.2} Δx",
            100.0 * p.ke_loss,
            p.arm_growth,
            p.centre_pressure,
            p.closest_bulk_pair
        );
    }
    // γ-SPH-ALE: the same answer at both Mach numbers (docs/validation/rotating_patch.md: within
    // 2 %), little loss.
    let [fast, slow] = &gamma;
    assert!(
        (slow.arm_growth - fast.arm_growth).abs() < 0.02 * fast.arm_growth.max(0.02) + 2e-3,
        "arm growth {} vs {}",
        slow.arm_growth,
        fast.arm_growth
    );
    assert!((slow.centre_pressure - fast.centre_pressure).abs() < 0.02 * P0.abs());
    // Against the prototype at L/Δx = 40 (−0.142 over tω ∈ [0, 0.5]), 3 % of |p(0, 0, 0)|
    // allowing for the coarser lattice.
    assert!(
        (fast.centre_pressure + 0.142).abs() < 0.03 * P0.abs(),
        "{}",
        fast.centre_pressure
    );
    for p in &gamma {
        // Bounded energy: below 1 % lost, at most 0.1 % gained (at M = 0.01 a γ too weak for
        // the particle-scale modes lets them feed energy in; see the ignored
        // low_mach_patch_gains_no_kinetic_energy).
        assert!(
            p.ke_loss > -0.001 && p.ke_loss < 0.01,
            "γ KE loss {}",
            p.ke_loss
        );
        assert!(
            p.arm_growth > 0.02,
            "the corners must stretch: {}",
            p.arm_growth
        );
        assert!(
            p.closest_bulk_pair > 0.5,
            "clump: {} Δx",
            p.closest_bulk_pair
        );
    }
    // MUSCL-HLLC at M = 0.01: the O(1/M) dissipation freezes the strain (docs/theory.md §4.5).
    assert!(
        hllc[1].arm_growth < 0.5 * slow.arm_growth,
        "HLLC arms {} vs γ {}",
        hllc[1].arm_growth,
        slow.arm_growth
    );
    // At M = 0.1 it dissipates far more kinetic energy than γ-SPH-ALE.
    assert!(
        hllc[0].ke_loss > 3.0 * fast.ke_loss,
        "HLLC {} vs γ {}",
        hllc[0].ke_loss,
        fast.ke_loss
    );
}

/// The docs/validation/rotating_patch.md goals for γ-SPH-ALE at L/Δx = 100, M = 0.1, to tω = 2 (run
/// with `--ignored`, about 5 minutes on 2 cores): KE loss below 0.5 %, no clumps in the bulk, arms
/// stretched to the prototype's length (r_max 1.47 at L/Δx = 40) within 5 %. Passes with the case
/// file's h/Δx = 2 (measured at γ = 0.8: KE loss 0.149 %, r_max 1.517, closest bulk pair 0.79 Δx;
/// at h/Δx = 1.33 voids opened from tω ≈ 1.3). With the case file's γ = 1.2 it passes too: this
/// test measures KE loss 0.218 %, r_max 1.518, closest bulk pair 0.72 Δx (534 s). The Mach and
/// resolution comparisons of the centre pressure need the M = 0.01 and L/Δx = 200 runs (hours):
/// scripts/rotating_patch_study.sh.
#[test]
#[ignore = "validation run: minutes"]
fn gamma_sph_ale_goals_at_l100() {
    let r_max0 = 0.5 * 2f64.sqrt() * (1.0 - 0.01);
    let p = patch("gamma", 0.1, 100.0, 2.0);
    let r_max = r_max0 + p.arm_growth;
    eprintln!(
        "γ L/Δx=100 M=0.1: KE loss {:.3} %, r_max {:.3}, closest bulk pair {:.2} Δx",
        100.0 * p.ke_loss,
        r_max,
        p.closest_bulk_pair
    );
    assert!(
        p.ke_loss > 0.0 && p.ke_loss < 0.005,
        "KE loss {:.3} %",
        100.0 * p.ke_loss
    );
    assert!(
        p.closest_bulk_pair > 0.5,
        "clump: {} Δx",
        p.closest_bulk_pair
    );
    assert!((r_max - 1.47).abs() < 0.05 * 1.47, "r_max {r_max}");
}

/// docs/theory.md §5.10: at M = 0.01 the γ term must still damp the particle-scale pressure modes,
/// or they grow and the patch gains kinetic energy (the physical exchange with the internal
/// energy is O(M²) there; the scheme should only dissipate). L/Δx = 50 to tω = 1.5 with the
/// case file's h/Δx = 2 (run with `--ignored`, minutes). Measured at cfl 0.15, peak gain over
/// the start: γ = 0.5 +2.52 %, 0.8 +0.51 % (with a pressure spike of −0.86 ρ0ω²L² at one
/// particle by tω = 1.5), 1.0 +0.12 %, 1.2 and 1.6 none; first-order transported values
/// (+0.45 %) or α = 1.6 (+0.70 %) do not cure it. At L/Δx = 25 even γ = 0.8 gains nothing (the
/// coarser lattice's upwind loss hides it). The step is the talk's energy-stable cfl 0.15
/// (docs/theory.md §5.8): at the default 0.3 forward Euler's own energy error shows, +0.013 %
/// (and +0.35 % at 0.5; 2026-12-24).
#[test]
#[ignore = "validation run: minutes"]
fn low_mach_patch_gains_no_kinetic_energy() {
    let p = patch_with("gamma", 0.01, 50.0, 1.5, &["time.cfl=0.15"]);
    eprintln!(
        "γ L/Δx=50 M=0.01 cfl 0.15 to tω 1.5: peak KE gain {:.4} %, KE loss {:.3} %",
        100.0 * p.ke_peak_gain,
        100.0 * p.ke_loss
    );
    assert!(
        p.ke_peak_gain < 1e-5,
        "gained {:.4} % of the kinetic energy",
        100.0 * p.ke_peak_gain
    );
    assert!(p.ke_loss < 0.005, "KE loss {:.3} %", 100.0 * p.ke_loss);
}

/// The spread of the fluid's particle volumes, ω at the 99th over ω at the 1st percentile,
/// after the patch at L/Δx = 25, M = 0.1, runs to tω = 1.5 shifted with `weight`.
fn volume_spread(weight: &str) -> f64 {
    let overrides = [
        "scheme.flux=gamma".to_string(),
        "resolution.dx=0.04".to_string(),
        "time.end=1.5".to_string(),
        format!("scheme.shift_weight={weight}"),
    ];
    let mut sim = build_2d(&load("rotating_patch.toml", &overrides), 2);
    sim.advance_to(1.5, |_, _| true)
        .unwrap_or_else(|e| panic!("{e}"));
    let mut omega = sim.particles.omega.clone();
    omega.sort_by(f64::total_cmp);
    let at = |q: f64| omega[((omega.len() - 1) as f64 * q).round() as usize];
    at(0.99) / at(0.01)
}

/// Shifting by number density (`shift_weight = "uniform"`) keeps the particle volumes
/// together where the default volume-weighted sum lets them drift apart at the free surface
/// (crate::transport::ShiftWeight; in the tank impact the volumes spread over four decades).
#[test]
fn number_density_shifting_keeps_particle_volumes_together() {
    let (volume, uniform) = (volume_spread("volume"), volume_spread("uniform"));
    eprintln!(
        "ω spread (99th / 1st percentile) at tω = 1.5: volume-weighted {volume:.3}, uniform {uniform:.3}"
    );
    assert!(
        uniform < 0.8 * volume,
        "uniform {uniform} vs volume {volume}"
    );
}

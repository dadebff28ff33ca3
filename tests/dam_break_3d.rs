//! The 3D dam break on a box, SPHERIC Test 2 (docs/validation/dam_break_3d.md), against MARIN's
//! experiment (Kleefsman et al. 2005, docs/validation/data/kleefsman_2005_spheric2_exp.csv): the
//! water height at the four gauges and the pressure on the box's face. The measures are those of
//! scripts/plot_dam_break_3d.py. The default test runs the first 0.35 s at H/Δx = 10;
//! the goals at the case file's H/Δx = 20 over 0–2 s are an `--ignored` run.

mod common;

use common::{build_3d, data_path, load};
use sphale_core::Vector;
use sphale_core::particles::ParticleKind;
use sphale_core::time::simulation::Simulation;

/// The gauges H1–H4 (x, y) and their experiment columns.
const GAUGES: [(f64, f64, &str); 4] = [
    (0.496, 0.5, "h_x0.496"),
    (0.992, 0.5, "h_x0.992"),
    (1.488, 0.5, "h_x1.488"),
    (2.638, 0.5, "h_x2.638"),
];
/// P1–P4 on the box face towards the water.
const SENSORS: [[f64; 3]; 4] = [
    [0.8245, 0.471, 0.021],
    [0.8245, 0.471, 0.061],
    [0.8245, 0.471, 0.101],
    [0.8245, 0.471, 0.141],
];
/// A gauge is wet above this height [m], a sensor hit above this pressure [Pa].
const WET: f64 = 0.02;
const IMPACT: f64 = 1000.0;
/// The tank's inside and the box.
const TANK: ([f64; 3], [f64; 3]) = ([0.0, 0.0, 0.0], [3.22, 1.0, f64::INFINITY]);
const BOX: ([f64; 3], [f64; 3]) = ([0.6635, 0.295, 0.0], [0.8245, 0.698, 0.161]);

/// A time series per gauge and sensor.
struct Record {
    t: Vec<f64>,
    h: [Vec<f64>; 4],
    p: [Vec<f64>; 4],
}

/// Columns of the experiment by name.
fn experiment() -> std::collections::HashMap<String, Vec<f64>> {
    let path = data_path("kleefsman_2005_spheric2_exp.csv");
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let names: Vec<String> = lines
        .next()
        .expect("a header row")
        .split(',')
        .map(str::to_string)
        .collect();
    let mut columns = vec![Vec::new(); names.len()];
    for line in lines {
        for (c, v) in columns.iter_mut().zip(line.split(',')) {
            c.push(v.parse::<f64>().expect("a number"));
        }
    }
    names.into_iter().zip(columns).collect()
}

/// How deep the worst fluid particle sits inside the box or beyond the tank's walls (0: none).
fn leak(sim: &Simulation<3>) -> f64 {
    let p = &sim.particles;
    let mut worst: f64 = 0.0;
    for (x, kind) in p.x.iter().zip(&p.kind) {
        if *kind != ParticleKind::Fluid {
            continue;
        }
        for a in 0..3 {
            worst = worst.max(TANK.0[a] - x[a]).max(x[a] - TANK.1[a]);
        }
        let inside = (0..3)
            .map(|a| (x[a] - BOX.0[a]).min(BOX.1[a] - x[a]))
            .fold(f64::INFINITY, f64::min);
        worst = worst.max(inside);
    }
    worst
}

/// Runs the case with `overrides` to `t_end`, sampling the gauges and sensors every millisecond
/// (at the end of the first step at or past each sample time, as the monitor does). Asserts mass
/// to round-off and that no fluid particle got into the box or through the tank.
fn run(overrides: &[&str], t_end: f64) -> Record {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let case = load("dam_break_3d_obstacle.toml", &overrides);
    let dx = case.spec.resolution.dx;
    let mut sim = build_3d(&case, 2);
    let m0 = sim.diagnostics().mass;
    let sensors: Vec<Vector<3>> = SENSORS.iter().map(|s| Vector::<3>::from(*s)).collect();
    let radius = 2.0 * sim.smoothing_length();
    let mut rec = Record {
        t: Vec::new(),
        h: Default::default(),
        p: Default::default(),
    };
    let (mut next, mut worst) = (0.0, 0.0f64);
    sim.advance_to(t_end, |s, _| {
        if s.time >= next {
            worst = worst.max(leak(s));
            rec.t.push(s.time);
            for (h, (x, y, _)) in rec.h.iter_mut().zip(GAUGES) {
                // A dry line is 0.
                let top = s.surface_height(&[x, y]);
                h.push(if top.is_nan() { 0.0 } else { top });
            }
            for (p, value) in rec.p.iter_mut().zip(s.wall_pressure(&sensors, radius)) {
                p.push(value);
            }
            next += 1e-3;
        }
        true
    })
    .unwrap_or_else(|e| panic!("{e}"));
    let drift = ((sim.diagnostics().mass - m0) / m0).abs();
    assert!(drift < 1e-12, "{overrides:?}: mass drift {drift:e}");
    // Δx/100 tells a leak from a particle the walls' bounce left at the surface: the deepest seen
    // at H/Δx = 20 is 8e-6 m (3e-4 Δx), at one output of the γ-SPH-ALE run.
    assert!(
        worst <= 0.01 * dx,
        "{overrides:?}: a fluid particle got {worst} m into a wall"
    );
    rec
}

fn first_above(t: &[f64], y: &[f64], level: f64) -> f64 {
    t.iter()
        .zip(y)
        .find(|(_, y)| **y > level)
        .map_or(f64::INFINITY, |(t, _)| *t)
}

/// Linear interpolation of (t, y) at `at` (t ascending, clamped at the ends).
fn interp(t: &[f64], y: &[f64], at: f64) -> f64 {
    let k = t.partition_point(|&s| s <= at);
    if k == 0 {
        return y[0];
    }
    if k == t.len() {
        return y[k - 1];
    }
    let w = (at - t[k - 1]) / (t[k] - t[k - 1]);
    y[k - 1] + w * (y[k] - y[k - 1])
}

/// Per gauge (arrival, the experiment's arrival, mean |h − h_exp|) over the experiment's samples
/// up to the run's end; per sensor (impact, the experiment's, peak, the experiment's peak).
#[allow(clippy::type_complexity)]
fn measures(rec: &Record) -> (Vec<(f64, f64, f64)>, Vec<(f64, f64, f64, f64)>) {
    let exp = experiment();
    let t_end = *rec.t.last().expect("samples");
    let te: Vec<f64> = exp["t"].iter().copied().filter(|&t| t <= t_end).collect();
    let gauges = GAUGES
        .iter()
        .zip(&rec.h)
        .map(|((_, _, column), h)| {
            let theirs = &exp[*column][..te.len()];
            let mean = te
                .iter()
                .zip(theirs)
                .map(|(&t, he)| (interp(&rec.t, h, t) - he).abs())
                .sum::<f64>()
                / te.len() as f64;
            (
                first_above(&rec.t, h, WET),
                first_above(&te, theirs, WET),
                mean,
            )
        })
        .collect();
    let sensors = rec
        .p
        .iter()
        .enumerate()
        .map(|(k, p)| {
            let theirs = &exp[&format!("p{}", k + 1)][..te.len()];
            let peak = |v: &[f64]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            (
                first_above(&rec.t, p, IMPACT),
                first_above(&te, theirs, IMPACT),
                peak(p),
                peak(theirs),
            )
        })
        .collect();
    (gauges, sensors)
}

/// The first 0.35 s at H/Δx = 10 with MUSCL-HLLC (~25 s on 2 cores): the water has left the
/// reservoir and passed H3. Mass to round-off, no particle into the box or through the tank; the
/// reservoir's level H4 within 0.02 m of the experiment on average (as the full goal); H3 wet
/// within 0.1 s of the experiment's 0.218 s — twice the goal's 0.05 s, as a front this coarse
/// lags (in 2D at H/Δx = 10 MUSCL-HLLC's front trails the converged one by half a column height,
/// docs/validation/dam_break_tank.md); the box still dry (its sensors read 0).
#[test]
fn the_first_third_of_a_second_follows_the_experiment() {
    let rec = run(&["resolution.dx=0.055", "scheme.flux=hllc"], 0.35);
    let (gauges, sensors) = measures(&rec);
    let (_, _, h4) = gauges[3];
    let (arrival, expected, _) = gauges[2];
    eprintln!("H4 mean |h − h_exp| {h4:.4} m; H3 wet at {arrival:.3} s (experiment {expected:.3})");
    assert!(h4 <= 0.02, "H4 mean |h − h_exp| = {h4}");
    assert!((arrival - expected).abs() <= 0.1, "H3 wet at {arrival}");
    for (k, s) in sensors.iter().enumerate() {
        assert_eq!(s.2, 0.0, "P{} read {} before the water arrived", k + 1, s.2);
    }
}

/// The goals of docs/validation/dam_break_3d.md (Kleefsman et al. 2005's gauges and sensors)
/// with the case file as it is (H/Δx = 20) over 0–2 s, both fluxes: at H1–H3 the wave's arrival (h > 0.02 m) within 0.05 s of
/// the experiment's, at all four gauges the mean |h − h_exp| ≤ 0.02 m; P1's impact (p > 1000 Pa)
/// within 0.02 s, its peak within 25 %; P2–P4 printed.
#[test]
#[ignore = "validation run (~1 h 45 min on 2 cores, both fluxes)"]
fn the_spheric_dam_break_follows_the_experiment() {
    let mut failed = Vec::new();
    for flux in ["gamma", "hllc"] {
        let rec = run(&[&format!("scheme.flux={flux}"), "time.end=2"], 2.0);
        let (gauges, sensors) = measures(&rec);
        for (k, (arrival, expected, mean)) in gauges.iter().enumerate() {
            eprintln!(
                "{flux} H{}: wet at {arrival:.3} s (experiment {expected:.3}), mean |h − h_exp| {mean:.4} m",
                k + 1
            );
            if k < 3 && (arrival - expected).abs() > 0.05 {
                failed.push(format!(
                    "{flux} H{} arrival {arrival:.3} against {expected:.3}",
                    k + 1
                ));
            }
            if *mean > 0.02 {
                failed.push(format!("{flux} H{} mean |h − h_exp| {mean:.4}", k + 1));
            }
        }
        for (k, (impact, expected, peak, peak_exp)) in sensors.iter().enumerate() {
            eprintln!(
                "{flux} P{}: impact {impact:.3} s (experiment {expected:.3}), peak {peak:.0} Pa ({peak_exp:.0})",
                k + 1
            );
        }
        let (impact, expected, peak, peak_exp) = sensors[0];
        if (impact - expected).abs() > 0.02 {
            failed.push(format!(
                "{flux} P1 impact {impact:.3} against {expected:.3}"
            ));
        }
        if (peak / peak_exp - 1.0).abs() > 0.25 {
            failed.push(format!("{flux} P1 peak {peak:.0} against {peak_exp:.0}"));
        }
    }
    assert!(failed.is_empty(), "goals missed: {failed:#?}");
}

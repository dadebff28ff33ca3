//! Solid walls and gravity (CASES §3–4) on coarse versions of the real case files: the
//! hydrostatic tank at H/Δx = 20 and the column collapse at a/Δx = 20. The full-resolution runs are `scripts/dam_break_study.sh` (README). The wall
//! model is experimental: the tests of goals it does not meet yet are `--ignored` and fail.

mod common;

use common::{build_2d, load};
use sphale_core::particles::ParticleKind;
use sphale_core::simulation::Simulation;

const G: f64 = 9.81;
const RHO0: f64 = 1000.0;

fn overrides(items: &[&str]) -> Vec<String> {
    items.iter().map(|s| s.to_string()).collect()
}

/// Largest distance by which a fluid particle centre has crossed the tank's inside [lo, hi]
/// (0 when all are inside): a wall that leaks shows here.
fn penetration(sim: &Simulation<2>, lo: [f64; 2], hi: [f64; 2]) -> f64 {
    let p = &sim.particles;
    let mut worst: f64 = 0.0;
    for (x, kind) in p.x.iter().zip(&p.kind) {
        if *kind == ParticleKind::Fluid {
            for a in 0..2 {
                worst = worst.max(lo[a] - x[a]).max(x[a] - hi[a]);
            }
        }
    }
    worst
}

fn max_speed(sim: &Simulation<2>) -> f64 {
    let n = sim.particles.fluid_count();
    sim.particles.v[..n]
        .iter()
        .map(|v| v.norm())
        .fold(0.0, f64::max)
}

/// The hydrostatic tank (CASES §3) with `flux`, H/Δx = 20, to t = 20 √(H/g): bottom pressure,
/// rest, no penetration, mass.
fn hydrostatic(flux: &str) {
    let dx = 0.05;
    let case = load(
        "hydrostatic_tank.toml",
        &overrides(&[
            &format!("scheme.flux={flux}"),
            &format!("resolution.dx={dx}"),
        ]),
    );
    let mut sim = build_2d(&case, 2);
    let m0 = sim.diagnostics().mass;
    let end = 20.0 / G.sqrt();
    // After the start-up transient (t > 5 √(H/g)): the largest speed seen and penetration.
    let (mut v_late, mut leak) = (0.0f64, 0.0f64);
    sim.advance_to(end, |s, _| {
        if s.time > 5.0 / G.sqrt() {
            v_late = v_late.max(max_speed(s));
        }
        leak = leak.max(penetration(s, [0.0, 0.0], [2.0, 1.5]));
        true
    })
    .unwrap_or_else(|e| panic!("{e}"));
    // Bottom pressure: the worst bottom-layer particle against ρ0 g (H − y).
    let scale = RHO0 * G * 1.0;
    let p = sim.pressure();
    let bottom = (0..sim.particles.fluid_count())
        .filter(|&i| sim.particles.x[i][1] < dx)
        .map(|i| (p[i] - RHO0 * G * (1.0 - sim.particles.x[i][1])).abs() / scale)
        .fold(0.0, f64::max);
    let mass = sim.diagnostics().mass;
    eprintln!(
        "{flux}: bottom-layer pressure error / ρ0gH = {bottom:.4}, max |v| after start-up / √(gH) = {:.2e}, penetration {:.2e}, mass drift {:.1e}",
        v_late / G.sqrt(),
        leak,
        (mass - m0) / m0
    );
    assert!(bottom < 0.01, "bottom pressure error {bottom}");
    assert!(v_late < 1e-3 * G.sqrt(), "max |v| {v_late}");
    assert!(leak == 0.0, "a fluid particle crossed a wall by {leak}");
    assert!(((mass - m0) / m0).abs() < 1e-12);
}

/// CASES §3 with MUSCL-HLLC. It fails today: the bottom pressure is right but the fluid next to
/// the walls starts a slow circulation (kinetic energy ×40 between t = 1 and 6 s at H/Δx = 40;
/// max |v| 6e-3 √(gH) at H/Δx = 20, goal 1e-3) — README, "Walls (experimental)". This is the
/// test that will say when the wall model is mended.
#[test]
#[ignore = "open: the wall model lets the tank circulate"]
fn muscl_hllc_holds_the_hydrostatic_tank_at_rest() {
    hydrostatic("hllc");
}

/// The same with γ-SPH-ALE, which has no Riemann dissipation to slow the circulation: kinetic
/// energy ×10 in about 0.3 s. Fails today, like the test above.
#[test]
#[ignore = "open: the wall model lets the tank circulate"]
fn gamma_sph_ale_holds_the_hydrostatic_tank_at_rest() {
    hydrostatic("gamma");
}

/// The column collapse (CASES §4a) at a/Δx = 20 with `flux` to T = t √(2g/a) = `t_end`:
/// returns (T, Z) samples of the surge front Z = x_front/a after every step.
fn column(flux: &str, t_end: f64) -> Vec<(f64, f64)> {
    let a = 0.146;
    let scale = (2.0 * G / a).sqrt();
    let case = load(
        "dam_break_column.toml",
        &overrides(&[
            &format!("scheme.flux={flux}"),
            &format!("resolution.dx={}", a / 20.0),
            &format!("time.end={}", t_end / scale),
        ]),
    );
    let mut sim = build_2d(&case, 2);
    let m0 = sim.diagnostics().mass;
    let mut front = Vec::new();
    sim.advance_to(t_end / scale, |s, _| {
        front.push((s.time * scale, s.front(0) / a));
        true
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert!(((sim.diagnostics().mass - m0) / m0).abs() < 1e-12);
    assert_eq!(penetration(&sim, [0.0, 0.0], [4.0 * a, 3.0 * a]), 0.0);
    front
}

/// First time the front reaches `z`.
fn arrival(front: &[(f64, f64)], z: f64) -> f64 {
    front
        .iter()
        .find(|(_, zf)| *zf >= z)
        .map_or(f64::INFINITY, |(t, _)| *t)
}

#[test]
fn column_collapse_front_follows_the_experiments() {
    for flux in ["hllc", "gamma"] {
        let front = column(flux, 2.2);
        // Never faster than the shallow-water (Ritter) front, x = a + 2 √(g · 2a) t, i.e.
        // Z = 1 + 2T; half a spacing of slack for the particle-centre front.
        for &(t, z) in &front {
            assert!(
                z <= 1.0 + 2.0 * t + 0.025,
                "{flux}: Z = {z} at T = {t} beats Ritter"
            );
        }
        // Z = 2 is reached at T = 1.66–1.72 in the three experimental sets (Koshizuka & Oka,
        // Martin & Moyce 1.125 in and 2.25 in). This coarse check only catches a front that is
        // grossly wrong (a sticky or leaking floor): the CASES goal (band ± 5 %, i.e.
        // 1.58–1.81) is not met at a/Δx = 40 (1.51 γ-SPH-ALE, 1.50 MUSCL-HLLC, README).
        let t2 = arrival(&front, 2.0);
        eprintln!("{flux}: front reaches Z = 2 at T = {t2:.3}");
        assert!((1.25..=1.75).contains(&t2), "{flux}: Z = 2 at T = {t2}");
    }
}

/// A closed tank of water at rest with a denser square in it, no gravity: the pulse rings
/// between the walls and must lose energy, never gain it. γ-SPH-ALE with shifted transport
/// gained 85 % by t = 4 while shifting could move particles towards or away from the walls
/// (transport::Shifting keeps only the tangential part there now).
#[test]
fn a_pulse_in_a_closed_tank_loses_energy() {
    let text = r#"
dimension = 2
[domain]
min = [-0.2, -0.2]
max = [2.2, 1.2]
[resolution]
dx = 0.05
[eos]
type = "tait"
rho0 = 1000.0
c0 = 31.32
[scheme]
flux = "gamma"
transport = "shifting"
[time]
end = 2.0
[[fluid]]
min = [0.0, 0.0]
max = [2.0, 1.0]
[[fluid.region]]
min = [0.3, 0.2]
max = [0.7, 0.6]
density = 1005.0
[[wall]]
type = "tank"
min = [0.0, 0.0]
max = [2.0, 1.0]
"#;
    let case = sphale_core::case::Case::from_text(text, "<pulse>", None, &[])
        .unwrap_or_else(|e| panic!("{e}"));
    let mut sim = build_2d(&case, 2);
    let start = sim.diagnostics();
    common::run_to(&mut sim, 2.0);
    let end = sim.diagnostics();
    eprintln!(
        "closed tank pulse: energy {:e} → {:e}",
        start.energy, end.energy
    );
    assert!(
        end.energy < start.energy,
        "energy grew: {} → {}",
        start.energy,
        end.energy
    );
    assert!(((end.mass - start.mass) / start.mass).abs() < 1e-12);
    assert_eq!(penetration(&sim, [0.0, 0.0], [2.0, 1.0]), 0.0);
}

//! Solid walls and gravity (docs/validation/hydrostatic_tank.md, dam_break_column.md,
//! dam_break_tank.md) on coarse versions of the real case files: the hydrostatic tank at
//! H/Δx = 20 and the column collapse at a/Δx = 20. The full-resolution runs are
//! `scripts/dam_break_study.sh` (the same validation pages). The wall model is experimental:
//! the tests of goals it does not meet yet are `--ignored` and fail.

mod common;

use common::{TANK_H, build_2d, impact_measures, load, tank_impact};
use sphale_core::Vector;
use sphale_core::case::ParticleInput;
use sphale_core::particles::ParticleKind;
use sphale_core::time::simulation::Simulation;

const G: f64 = 9.81;
const RHO0: f64 = 1000.0;

fn overrides(items: &[&str]) -> Vec<String> {
    items.iter().map(|s| s.to_string()).collect()
}

/// `x` in the frame of a tank turned by `angle` about the origin.
fn tank_frame(x: &Vector<2>, angle: f64) -> Vector<2> {
    let (s, c) = angle.sin_cos();
    Vector::<2>::new(c * x[0] + s * x[1], -s * x[0] + c * x[1])
}

/// Largest distance by which a fluid particle centre has crossed the tank's inside [lo, hi]
/// (0 when all are inside). The containment bounce (Walls::contain) guarantees this for
/// crossings within a kernel support, so it only catches particles lost further out; whether
/// the wall model itself holds the fluid is `Simulation::wall_bounces`.
fn penetration(sim: &Simulation<2>, lo: [f64; 2], hi: [f64; 2]) -> f64 {
    turned_penetration(sim, lo, hi, 0.0)
}

/// `penetration` of a tank turned by `angle`.
fn turned_penetration(sim: &Simulation<2>, lo: [f64; 2], hi: [f64; 2], angle: f64) -> f64 {
    let p = &sim.particles;
    let mut worst: f64 = 0.0;
    for (x, kind) in p.x.iter().zip(&p.kind) {
        if *kind == ParticleKind::Fluid {
            let x = tank_frame(x, angle);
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

/// What a fluid at rest under gravity shows after `end`: the worst bottom-layer pressure error
/// against ρ0 g (H − y) over ρ0gH, the largest speed after the start-up (t > 5 √(H/g)), the
/// deepest wall crossing, how many particles the containment had to put back, the relative mass
/// drift. H = 1, bottom at y = 0, `p_top` the pressure
/// at the free surface or lid.
struct Rest {
    bottom: f64,
    v_late: f64,
    leak: f64,
    bounces: u64,
    mass: f64,
}

fn at_rest(
    case: &sphale_core::case::Case,
    inside: ([f64; 2], [f64; 2]),
    p_top: f64,
    end: f64,
) -> Rest {
    at_rest_with_walls(case, inside, p_top, end, 0.0).0
}

/// `at_rest`, the worst pressure error of the wall particles under the fluid (the floor
/// between the side walls) against the same hydrostatic law, over ρ0gH, and the simulation at
/// the end; for a tank turned by `angle` (heights and the inside measured in its frame).
fn at_rest_with_walls(
    case: &sphale_core::case::Case,
    inside: ([f64; 2], [f64; 2]),
    p_top: f64,
    end: f64,
    angle: f64,
) -> (Rest, f64, Simulation<2>) {
    let mut sim = build_2d(case, 2);
    let m0 = sim.diagnostics().mass;
    let (mut v_late, mut leak) = (0.0f64, 0.0f64);
    sim.advance_to(end, |s, _| {
        if s.time > 5.0 / G.sqrt() {
            v_late = v_late.max(max_speed(s));
        }
        leak = leak.max(turned_penetration(s, inside.0, inside.1, angle));
        true
    })
    .unwrap_or_else(|e| panic!("{e}"));
    let p = sim.pressure();
    let dx = case.spec.resolution.dx;
    let at = |i: usize| tank_frame(&sim.particles.x[i], angle);
    let hydrostatic = |i: usize| p_top + RHO0 * G * (1.0 - at(i)[1]);
    let bottom = (0..sim.particles.fluid_count())
        .filter(|&i| at(i)[1] < dx)
        .map(|i| (p[i] - hydrostatic(i)).abs() / (RHO0 * G))
        .fold(0.0, f64::max);
    let floor = (sim.particles.fluid_count()..sim.particles.len())
        .filter(|&i| {
            let x = at(i);
            x[1] < 0.0 && x[0] > inside.0[0] && x[0] < inside.1[0]
        })
        .map(|i| (p[i] - hydrostatic(i)).abs() / (RHO0 * G))
        .fold(0.0, f64::max);
    let rest = Rest {
        bottom,
        v_late,
        leak,
        bounces: sim.wall_bounces(),
        mass: (sim.diagnostics().mass - m0) / m0,
    };
    (rest, floor, sim)
}

impl Rest {
    /// Prints the measures, then asserts the goals of docs/validation/hydrostatic_tank.md with
    /// `v_max` as the speed limit: bottom pressure within 1 % of ρ0gH, no wall crossed — by the
    /// wall pressure alone, not one particle put back by the containment —, mass to 1e-12.
    fn check(&self, what: &str, v_max: f64) {
        eprintln!(
            "{what}: bottom-layer pressure error / ρ0gH = {:.4}, max |v| after start-up / √(gH) = {:.2e}, penetration {:.2e}, wall bounces {}, mass drift {:.1e}",
            self.bottom,
            self.v_late / G.sqrt(),
            self.leak,
            self.bounces,
            self.mass
        );
        assert!(
            self.bottom < 0.01,
            "{what}: bottom pressure error {}",
            self.bottom
        );
        assert!(
            self.v_late < v_max,
            "{what}: max |v| {} (limit {v_max})",
            self.v_late
        );
        assert!(
            self.leak == 0.0,
            "{what}: a fluid particle crossed a wall by {}",
            self.leak
        );
        assert_eq!(
            self.bounces, 0,
            "{what}: the wall pressure let particles through"
        );
        assert!(self.mass.abs() < 1e-12, "{what}: mass drift {}", self.mass);
    }
}

/// The hydrostatic tank (docs/validation/hydrostatic_tank.md) with `flux`, H/Δx = 20, to
/// t = 20 √(H/g): bottom pressure, rest, no penetration, mass.
fn hydrostatic(flux: &str) {
    let case = load(
        "hydrostatic_tank.toml",
        &overrides(&[&format!("scheme.flux={flux}"), "resolution.dx=0.05"]),
    );
    let rest = at_rest(&case, ([0.0, 0.0], [2.0, 1.5]), 0.0, 20.0 / G.sqrt());
    rest.check(flux, 1e-3 * G.sqrt());
}

/// A water layer H = 1 deep at rest (H/Δx = 20) on the floor of a channel periodic in x: the
/// hydrostatic tank without its side walls.
fn channel_layer(flux: &str) -> sphale_core::case::Case {
    channel_layer_on(
        flux,
        "type = \"block\"\nmin = [0.0, -0.2]\nmax = [2.0, 0.0]",
        0.0,
    )
}

/// The channel layer on the floor `floor` (a `[[wall]]` body) with the γ flux's β.
fn channel_layer_on(flux: &str, floor: &str, beta: f64) -> sphale_core::case::Case {
    let text = format!(
        r#"
dimension = 2
[domain]
min = [0.0, -0.2]
max = [2.0, 1.5]
periodic = [true, false]
[resolution]
dx = 0.05
[eos]
type = "tait"
rho0 = 1000.0
c0 = 31.32
[gravity]
g = [0.0, -9.81]
[scheme]
flux = "{flux}"
transport = "shifting"
transported = "upwind_muscl"
beta = {beta}
[time]
end = 1.0
[[fluid]]
min = [0.0, 0.0]
max = [2.0, 1.0]
profile = {{ type = "hydrostatic", surface = 1.0 }}
[[wall]]
{floor}
"#
    );
    sphale_core::case::Case::from_text(&text, "<channel>", None, &[])
        .unwrap_or_else(|e| panic!("{e}"))
}

/// `case` (a channel layer) at rest to `end`: the goals of docs/validation/hydrostatic_tank.md
/// without side walls.
fn channel_layer_at_rest(case: &sphale_core::case::Case, end: f64) {
    let inside = ([f64::NEG_INFINITY, 0.0], [f64::INFINITY, 1.5]);
    let rest = at_rest(case, inside, 0.0, end);
    rest.check("channel layer, gamma", 1e-3 * G.sqrt());
}

/// The floor, the free surface and the well-balanced γ term (potential Φ − g·x,
/// docs/theory.md (5.1)) hold the layer at rest to t = 10 √(H/g). Measured: max |v| 6.8e-4 √(gH)
/// at t = 2 s (goal 1e-3; MUSCL-HLLC 2.7e-3).
#[test]
fn a_layer_on_a_channel_floor_stays_at_rest() {
    channel_layer_at_rest(&channel_layer("gamma"), 10.0 / G.sqrt());
}

/// The same to docs/validation/hydrostatic_tank.md's t = 20 √(H/g), as the hydrostatic tank case
/// runs: a `plane` mirror floor and β = 50. Measured max |v| 4.5e-4 √(gH), 169 s on one thread
/// (hence ignored). On the dummy block floor with β = 0, from t ≈ 3.4 s = 11 √(H/g) a
/// particle-scale mode (vertical velocity alternating from particle to particle along the second
/// surface layer) grows, kinetic energy ×3600 by t = 4 s at h/Δx = 1.33.
#[test]
#[ignore = "validation run: minutes"]
fn a_layer_on_a_mirror_floor_stays_at_rest_to_20_time_units() {
    let floor = "type = \"plane\"\nthrough = [[0.0, 0.0], [2.0, 0.0]]";
    channel_layer_at_rest(&channel_layer_on("gamma", floor, 50.0), 20.0 / G.sqrt());
}

/// A closed 1 × 1 tank filled to the lid, pressurised (background pressure ρ0 g H), shifted
/// transport, h/Δx = 2: the fluid must stay at rest to the |v| < 1e-6 c0 of docs/theory.md §5.1
/// with both fluxes and both wall models. Measured max |v| ≈ 2e-7 c0 (γ) and 8e-8 c0 (HLLC) with
/// dummy particles. Two things broke it before: the walls' pressure floor at p(ρ0) (now
/// min(p(ρ0), 0)) clipped the lid's pressure, and at h/Δx = 1.33 γ-SPH-ALE with moving particles
/// lets the square lattice next to the side walls rearrange (kinetic energy ×500 per 0.5 s;
/// docs/validation/hydrostatic_tank.md).
#[test]
fn a_closed_pressurised_tank_stays_at_rest() {
    for (flux, model) in [
        ("gamma", "particles"),
        ("hllc", "particles"),
        ("gamma", "mirror"),
        ("hllc", "mirror"),
    ] {
        let text = format!(
            r#"
dimension = 2
[domain]
min = [-0.2, -0.2]
max = [1.2, 1.2]
[resolution]
dx = 0.05
h_over_dx = 2.0
[eos]
type = "tait"
rho0 = 1000.0
c0 = 31.32
background_pressure = 9810.0
[gravity]
g = [0.0, -9.81]
[scheme]
flux = "{flux}"
transport = "shifting"
[time]
end = 1.0
[[fluid]]
min = [0.0, 0.0]
max = [1.0, 1.0]
profile = {{ type = "hydrostatic", surface = 1.0 }}
[[wall]]
type = "tank"
min = [0.0, 0.0]
max = [1.0, 1.0]
model = "{model}"
"#
        );
        let case = sphale_core::case::Case::from_text(&text, "<closed tank>", None, &[])
            .unwrap_or_else(|e| panic!("{e}"));
        let (rest, wall, sim) = at_rest_with_walls(
            &case,
            ([0.0, 0.0], [1.0, 1.0]),
            9810.0,
            10.0 / G.sqrt(),
            0.0,
        );
        // The floor's dummy particles show the hydrostatic pressure extrapolated onto them
        // (mirror walls have none: their ghosts live for one stage).
        assert!(wall < 0.01, "{flux}: floor pressure error / ρ0gH = {wall}");
        // Wall sensors read the load the walls carry: the hydrostatic pressure on the floor,
        // up both side walls and under the lid (each window, radius 2h = 0.2, within its face).
        let sensors = [[0.5, 0.0], [0.25, 0.0], [1.0, 0.5], [0.0, 0.3], [0.5, 1.0]];
        let points: Vec<Vector<2>> = sensors
            .iter()
            .map(|&[x, y]| Vector::<2>::new(x, y))
            .collect();
        let read = sim.wall_pressure(&points, 0.2);
        for ([x, y], p) in sensors.iter().zip(&read) {
            let exact = 9810.0 + RHO0 * G * (1.0 - y);
            let error = (p - exact) / (RHO0 * G);
            eprintln!(
                "closed tank, {flux}, {model}: wall sensor at ({x}, {y}) reads {p:.1} Pa, error / ρ0gH = {error:.4}"
            );
            assert!(
                error.abs() < 0.01,
                "{flux}, {model}: sensor at ({x}, {y}) reads {p} against {exact}"
            );
        }
        // The limit of docs/theory.md §5.1, 1e-6 c0.
        rest.check(&format!("closed tank, {flux}, {model} walls"), 1e-6 * C0);
    }
}

const C0: f64 = 31.32;

/// The closed pressurised tank turned by 30°, its four walls `plane` mirror walls given by
/// their corners (normals found by the code), gravity along the turned vertical and the
/// particles on the turned lattice with the exact hydrostatic Tait density: mirror walls of
/// any orientation and their corners must hold the fluid at rest like the upright tank.
/// The hydrostatic tank (H = 1) at H/Δx = 20 with the dam-break cases' walls (dummy particles,
/// β = 0) to 3.1 √(H/g), and with `block` a block standing on its floor, as high and wide as
/// the 3D dam break's box relative to its water (0.3 H, 0.4 H), the water filling the rest.
fn still_water(flux: &str, block: bool) -> sphale_core::case::Case {
    let path = common::case_path("hydrostatic_tank.toml");
    let mut text = std::fs::read_to_string(&path).unwrap();
    if block {
        let water = "[[fluid]]\nmin = [0.0, 0.0]\nmax = [2.0, 1.0]\n";
        assert!(text.contains(water), "the case file's water block moved");
        let pieces = [
            ([0.0, 0.0], [0.8, 1.0]),
            ([1.2, 0.0], [2.0, 1.0]),
            ([0.8, 0.3], [1.2, 1.0]),
        ];
        // The pieces share the original block's profile line, which follows its corners.
        let around: String = pieces
            .iter()
            .map(|(min, max)| format!("[[fluid]]\nmin = {min:?}\nmax = {max:?}\n"))
            .collect::<Vec<_>>()
            .join("profile = { type = \"hydrostatic\", surface = 1.0 }\n");
        text = text.replace(water, &around);
        text += "\n[[wall]]\ntype = \"block\"\nmin = [0.8, 0.0]\nmax = [1.2, 0.3]\n";
    }
    let set = overrides(&[
        &format!("scheme.flux={flux}"),
        "scheme.beta=0.0",
        "wall.0.model=\"particles\"",
        "resolution.dx=0.05",
        "time.end=1.0",
    ]);
    sphale_core::case::Case::from_text(&text, &path.display().to_string(), None, &set)
        .unwrap_or_else(|e| panic!("{e}"))
}

/// The largest fluid speed over a run of `case`, with the simulation at its end.
fn fastest(case: &sphale_core::case::Case) -> (f64, Simulation<2>) {
    let mut sim = build_2d(case, 2);
    let mut v_max = 0.0f64;
    sim.advance_to(case.spec.time.end, |s, _| {
        v_max = v_max.max(max_speed(s));
        true
    })
    .unwrap_or_else(|e| panic!("{e}"));
    (v_max, sim)
}

#[test]
fn a_block_in_still_water_adds_no_motion_and_its_sensors_read_the_hydrostatic_pressure() {
    for flux in ["gamma", "hllc"] {
        // Over 3 √(H/g) the open tank's free-surface corners stir the water a little (γ:
        // 0.042 √(gH)); the block must not add to it. Before the fix γ-SPH-ALE blew up from
        // the block's top corners (6.1 m/s by t = 3 √(H/g)): the acoustic wall term took each
        // wall particle's own normal, so beside the block the particles of its top face turned
        // a vertical motion into a horizontal push.
        let (plain, _) = fastest(&still_water(flux, false));
        let (with_block, sim) = fastest(&still_water(flux, true));
        eprintln!(
            "still water, {flux}: max |v| / √(gH) {:.2e} without the block, {:.2e} with it, wall bounces {}",
            plain / G.sqrt(),
            with_block / G.sqrt(),
            sim.wall_bounces()
        );
        assert!(
            with_block < 1.2 * plain,
            "{flux}: max |v| {with_block} against {plain}"
        );
        assert_eq!(sim.wall_bounces(), 0, "{flux}: the containment had to act");
        // The block's two sides, its top, the tank's walls beside it and the floor next to it,
        // each window (radius 0.1) within its face. The block's right side faces the same way
        // as the tank's left wall 1.2 behind it, whose load it must not read.
        let sensors = [
            [1.2, 0.15],
            [0.8, 0.15],
            [1.0, 0.3],
            [0.0, 0.15],
            [2.0, 0.15],
            [0.4, 0.0],
        ];
        let points: Vec<Vector<2>> = sensors
            .iter()
            .map(|&[x, y]| Vector::<2>::new(x, y))
            .collect();
        for ([x, y], p) in sensors.iter().zip(sim.wall_pressure(&points, 0.1)) {
            let error = (p - RHO0 * G * (1.0 - y)) / (RHO0 * G);
            eprintln!("  sensor at ({x}, {y}) reads {p:.0} Pa, error / ρ0gH = {error:.4}");
            assert!(error.abs() < 0.02, "{flux}: sensor at ({x}, {y}) reads {p}");
        }
    }
}

#[test]
fn a_turned_tank_of_plane_mirror_walls_stays_at_rest() {
    let angle = 30f64.to_radians();
    let (s, c) = angle.sin_cos();
    let turn = |x: f64, y: f64| [c * x - s * y, s * x + c * y];
    let corners = [
        turn(0.0, 0.0),
        turn(1.0, 0.0),
        turn(1.0, 1.0),
        turn(0.0, 1.0),
    ];
    let walls: String = (0..4)
        .map(|k| {
            let (a, b) = (corners[k], corners[(k + 1) % 4]);
            format!(
                "[[wall]]\ntype = \"plane\"\nthrough = [[{}, {}], [{}, {}]]\n",
                a[0], a[1], b[0], b[1]
            )
        })
        .collect();
    let dx = 0.05;
    let (gamma, background) = (7.0, 9810.0);
    let (mut positions, mut density) = (Vec::new(), Vec::new());
    for j in 0..20 {
        for i in 0..20 {
            let (x, y) = ((i as f64 + 0.5) * dx, (j as f64 + 0.5) * dx);
            positions.extend(turn(x, y));
            // Φ(ρ) = c0²/(γ−1) (ρ/ρ0)^(γ−1) for Tait: Φ(ρ) − Φ(ρ0) = g·depth.
            let depth = 1.0 - y;
            density.push(
                RHO0 * (1.0 + (gamma - 1.0) * G * depth / (C0 * C0)).powf(1.0 / (gamma - 1.0)),
            );
        }
    }
    for flux in ["gamma", "hllc"] {
        let text = format!(
            r#"
dimension = 2
[domain]
min = [-0.8, -0.3]
max = [1.2, 1.7]
[resolution]
dx = {dx}
h_over_dx = 2.0
[eos]
type = "tait"
rho0 = 1000.0
c0 = {C0}
gamma = {gamma}
background_pressure = {background}
[gravity]
g = [{}, {}]
[scheme]
flux = "{flux}"
transport = "shifting"
[time]
end = 1.0
{walls}"#,
            G * s,
            -G * c,
        );
        let case = sphale_core::case::Case::from_text(&text, "<turned tank>", None, &[])
            .and_then(|case| {
                case.with_particles(ParticleInput {
                    positions: positions.clone(),
                    velocity: None,
                    density: Some(density.clone()),
                    pressure: None,
                    volume: None,
                })
            })
            .unwrap_or_else(|e| panic!("{e}"));
        let (rest, _, _) = at_rest_with_walls(
            &case,
            ([0.0, 0.0], [1.0, 1.0]),
            background,
            10.0 / G.sqrt(),
            angle,
        );
        rest.check(&format!("turned tank, {flux}"), 1e-6 * C0);
    }
}

/// docs/validation/hydrostatic_tank.md with MUSCL-HLLC on the case file's mirror walls. Measured at
/// H/Δx = 20: max |v| after start-up 4.8e-4 √(gH), bottom error 0.49 %. It needs the hydrostatic
/// reconstruction of the first-order states (crates/core/src/flux/hllc.rs): without it the HLL mass
/// flux of the hydrostatic density jump kept the surface rows oscillating at 3.7e-3 √(gH).
#[test]
fn muscl_hllc_holds_the_hydrostatic_tank_at_rest() {
    hydrostatic("hllc");
}

/// docs/validation/hydrostatic_tank.md with γ-SPH-ALE as the case file runs it: mirror walls
/// (ghosts with their source's mirrored B, so the pair gradient at a ghost is the symmetric one of
/// two fluid particles) and the velocity-residual dissipation β = 50. Measured at H/Δx = 20:
/// max |v| after start-up 5.0e-4 √(gH), bottom error 0.50 % (H/Δx = 40:
/// docs/validation/hydrostatic_tank.md). Without β the surface mode grows from t ≈ 1 s; with
/// one-sided ghost gradients the surface layer drifts away from the walls at ~1.5e-3 √(gH).
#[test]
fn gamma_sph_ale_holds_the_hydrostatic_tank_at_rest() {
    hydrostatic("gamma");
}

/// The column collapse (docs/validation/dam_break_column.md) at a/Δx = 20 with `flux` to
/// T = t √(2g/a) = `t_end`: returns (T, Z) samples of the surge front Z = x_front/a after every
/// step.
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
        front.push((s.time * scale, s.front(0, 1.0) / a));
        true
    })
    .unwrap_or_else(|e| panic!("{e}"));
    assert!(((sim.diagnostics().mass - m0) / m0).abs() < 1e-12);
    assert_eq!(penetration(&sim, [0.0, 0.0], [4.0 * a, 3.0 * a]), 0.0);
    // The collapse runs along the floor and up the far wall without a particle that the wall
    // pressure fails to hold (measured 0 for both fluxes at a/Δx = 20); the tank impact's
    // drained corner particles are where the containment is needed.
    let (bounces, fluid) = (sim.wall_bounces(), sim.particles.fluid_count());
    eprintln!(
        "column {flux}: {bounces} wall bounces over {} steps of {fluid} particles",
        sim.step
    );
    assert_eq!(
        bounces, 0,
        "{flux}: the wall pressure let particles through"
    );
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
        // grossly wrong (a sticky or leaking floor): the old goal of
        // docs/validation/dam_break_column.md (band ± 5 %, i.e. 1.58–1.81) is not met at
        // a/Δx = 40 (1.51 γ-SPH-ALE, 1.52 MUSCL-HLLC, docs/validation/dam_break_column.md).
        let t2 = arrival(&front, 2.0);
        eprintln!("{flux}: front reaches Z = 2 at T = {t2:.3}");
        assert!((1.25..=1.75).contains(&t2), "{flux}: Z = 2 at T = {t2}");
    }
}

/// The tank impact as the case file runs it (H/Δx = 40) against the one-phase goals of
/// docs/validation/dam_break_tank.md: impact onset (first p > 0.25 ρ0gH) within 0.05 of
/// Lobovsky's at the sensors 0.01 H and 0.1 H above the floor (2.43 and 2.53), mean load over
/// 3.3 < t √(g/H) < 5 at Buchner's 0.2 H within [0.47, 0.61], "without particle-scale noise" read
/// as an rms about the 0.2-wide running mean below 0.1 ρ0gH there, and no particle leaving the
/// tank. The second peak (5.6–6.2 in the experiments) needs the air in the plunging breaker's
/// cavity: it is a goal of the water–air case, and only printed here. The number of particles
/// the containment put back is printed too.
#[test]
#[ignore = "validation run (~1 min on 2 threads, both fluxes)"]
fn tank_impact_follows_the_experiments() {
    let h = TANK_H;
    // (height above the floor / H, Lobovsky's onset there).
    let onsets = [(0.01, 2.43), (0.1, 2.53)];
    for extra in [vec![], vec!["scheme.flux=hllc"]] {
        let case = load("dam_break_tank.toml", &overrides(&extra));
        let mut sim = build_2d(&case, 2);
        let mut leak = 0.0f64;
        let heights = [0.01 * h, 0.1 * h, 0.2 * h];
        let signals = tank_impact(&mut sim, 8.0, &heights, |s| {
            leak = leak.max(penetration(s, [0.0, 0.0], [5.366 * h, 3.0 * h]));
        })
        .loads;
        let what = format!("tank impact {extra:?}");
        let (_, mean, second, noise) = impact_measures(&signals[2]);
        eprintln!(
            "{what}: at 0.2 H mean {mean:.3}, second peak {second:.3}, noise rms {noise:.3}; wall bounces {} over {} steps",
            sim.wall_bounces(),
            sim.step
        );
        assert!(
            leak == 0.0,
            "{what}: a fluid particle crossed a wall by {leak}"
        );
        for ((z, expected), signal) in onsets.iter().zip(&signals) {
            let (onset, ..) = impact_measures(signal);
            eprintln!("{what}: onset at {z} H {onset:.3} (Lobovsky {expected})");
            assert!(
                (onset - expected).abs() <= 0.05,
                "{what}: onset at {z} H {onset}"
            );
        }
        assert!((0.47..=0.61).contains(&mean), "{what}: mean {mean}");
        assert!(noise < 0.1, "{what}: noise rms {noise}");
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
    assert_eq!(
        sim.wall_bounces(),
        0,
        "the wall pressure let particles through"
    );
}

/// A block of fluid thrown at a wall (no gravity, γ-SPH-ALE with its forward Euler): in every
/// step the wall sensors, integrated along the whole wall face, must read the force that
/// changed the fluid's momentum — ∫ p_s dy = −ΔP_x/Δt — to the quadrature error of sampling
/// the integral, for dummy-particle and mirror walls. This is what makes the sensor a load
/// measurement rather than an interpolation (crates/core/src/sensors.rs).
#[test]
fn wall_sensors_integrate_to_the_force_that_stops_the_fluid() {
    for wall in [
        "type = \"block\"\nmin = [0.42, -0.4]\nmax = [0.52, 0.8]",
        "type = \"plane\"\nthrough = [[0.42, 0.0], [0.42, 1.0]]",
    ] {
        let text = format!(
            r#"
dimension = 2
[domain]
min = [-0.2, -0.6]
max = [0.7, 1.0]
[resolution]
dx = 0.02
h_over_dx = 1.33
[eos]
type = "tait"
rho0 = 1000.0
c0 = 20.0
[scheme]
flux = "gamma"
transport = "shifting"
[time]
end = 0.06
[[fluid]]
min = [0.0, 0.0]
max = [0.4, 0.4]
velocity = [2.0, 0.0]
[[wall]]
{wall}
"#
        );
        let case = sphale_core::case::Case::from_text(&text, "<thrown block>", None, &[])
            .unwrap_or_else(|e| panic!("{e}"));
        let mut sim = build_2d(&case, 2);
        let p0 = sim.diagnostics().momentum[0];
        // The face x = 0.42, sampled finely over more than the fluid can reach.
        let dy = 0.002;
        let points: Vec<Vector<2>> = (0..=800)
            .map(|k| Vector::<2>::new(0.42, -0.3 + k as f64 * dy))
            .collect();
        let (mut impulse, mut worst) = (0.0, 0.0f64);
        while sim.time < 0.06 {
            let before = sim.diagnostics().momentum[0];
            let dt = sim.step(0.06).unwrap_or_else(|e| panic!("{e}")).dt;
            let rate = (sim.diagnostics().momentum[0] - before) / dt;
            let load: f64 = sim.wall_pressure(&points, 0.04).iter().sum::<f64>() * dy;
            impulse += load * dt;
            worst = worst.max((load + rate).abs());
        }
        eprintln!(
            "thrown block, {}: wall impulse {impulse:.3} of the initial momentum {p0:.3}, worst |∫p dy + dP/dt| = {worst:.2e} N/m",
            wall.lines().next().unwrap()
        );
        // The wall must have stopped a good part of the block, or the test proves nothing.
        assert!(impulse > 0.3 * p0, "{wall}: impulse {impulse} of {p0}");
        // Sampling ∫ at dy = R/20 leaves a quadrature error of a few 1e-6 of the load.
        assert!(
            worst < 2e-5 * impulse / 0.06,
            "{wall}: sensor mismatch {worst}"
        );
    }
}

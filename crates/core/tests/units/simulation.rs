use sphale_core::case::{AnySimulation, Case};
use sphale_core::time::simulation::Simulation;

const TANK: &str = include_str!("../../../../cases/dam_break_tank.toml");
const MIRROR: &str = include_str!("../../../../cases/hydrostatic_tank.toml");
const TWO_FLUIDS: &str = include_str!("../../../../cases/rayleigh_taylor.toml");

fn build(text: &str, overrides: &[&str]) -> Simulation<2> {
    let overrides: Vec<String> = overrides.iter().map(|s| s.to_string()).collect();
    let case = Case::from_text(text, "restart.toml", None, &overrides).unwrap();
    match case.build(Some(2)).unwrap() {
        AnySimulation::D2(s) => s,
        AnySimulation::D3(_) => panic!("a 2D case"),
    }
}

fn steps(sim: &mut Simulation<2>, n: usize) {
    for _ in 0..n {
        sim.step(f64::INFINITY).unwrap();
    }
}

/// A run restored from a checkpoint continues bit for bit as the uninterrupted one: every
/// flux and integrator, dummy walls with shifting and gravity (the tank impact) and mirror
/// walls (the hydrostatic tank), two fluids (Rayleigh–Taylor), across particle reorderings (every 16 steps) and neighbour
/// searches, with the checkpoint taken between them.
#[test]
fn a_restored_run_continues_bit_for_bit() {
    let tank = ["resolution.dx=0.03"];
    let mirror = ["resolution.dx=0.05"];
    let two = ["resolution.dx=0.05"];
    let runs: [(&str, &[&str], &[&str]); 8] = [
        (TANK, &tank, &["time.integrator=\"euler\""]),
        (TANK, &tank, &["time.integrator=\"ssp_rk2\""]),
        (TANK, &tank, &["time.integrator=\"ssp_rk3\""]),
        (
            TANK,
            &tank,
            &["scheme.flux=\"hllc\"", "time.integrator=\"euler\""],
        ),
        (
            TANK,
            &tank,
            &["scheme.flux=\"hllc\"", "time.integrator=\"ssp_rk2\""],
        ),
        (
            TANK,
            &tank,
            &["scheme.flux=\"hllc\"", "time.integrator=\"ssp_rk3\""],
        ),
        (MIRROR, &mirror, &[]),
        (TWO_FLUIDS, &two, &[]),
    ];
    for (text, resolution, scheme) in runs {
        let keys: Vec<&str> = resolution.iter().chain(scheme).copied().collect();
        let mut whole = build(text, &keys);
        steps(&mut whole, 21);
        let checkpoint = whole.checkpoint().into_owned();
        assert!(checkpoint.search.is_some());
        steps(&mut whole, 30);
        let mut resumed = build(text, &keys);
        resumed.restore(checkpoint).unwrap();
        steps(&mut resumed, 30);
        let (a, b) = (&whole.particles, &resumed.particles);
        assert_eq!(whole.time.to_bits(), resumed.time.to_bits(), "{keys:?}");
        assert_eq!(whole.step, resumed.step);
        assert_eq!(a.id, b.id, "{keys:?}: the same memory order");
        assert!(
            a.x == b.x && a.v == b.v,
            "{keys:?}: positions and velocities"
        );
        assert!(
            a.rho == b.rho && a.omega == b.omega,
            "{keys:?}: densities and volumes"
        );
        assert_eq!(whole.neighbour_searches(), resumed.neighbour_searches());
        assert_eq!(whole.evaluations(), resumed.evaluations());
    }
}

/// A checkpoint of another case is refused and changes nothing.
#[test]
fn a_checkpoint_of_another_case_is_refused() {
    let mut donor = build(TANK, &["resolution.dx=0.03"]);
    donor.step(f64::INFINITY).unwrap();
    let mut other = build(TANK, &["resolution.dx=0.04"]);
    let before = other.particles.x.clone();
    let error = other.restore(donor.checkpoint()).unwrap_err();
    assert!(error.contains("not from this case"), "{error}");
    assert_eq!(other.particles.x, before);
    assert_eq!(other.step, 0);
}

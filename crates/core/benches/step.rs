//! Micro-benchmarks of the step's parts on PySPH's dam-break scene at Δx = 0.02 (6 818
//! particles with the walls; a wet, half-collapsed column after 400 steps), so that a regression
//! in one of them shows: `cargo bench -p sphale-core --bench step [-- FILTER]`.
//!
//! - `neighbours/search`: the cell-list search for the candidate lists, then the rows with
//!   kernel values and gradients filtered from them (once every few steps);
//! - `neighbours/build`: the rows filtered from kept candidates (every other stage);
//! - `pair_flux/gamma`, `pair_flux/hllc`: on one thread, every fluid–fluid pair's flux with the
//!   schemes' defaults, on the fields of the last stage (reconstruction included);
//! - `step/gamma`, `step/hllc`: whole steps (one evaluation for γ-SPH-ALE, two for MUSCL-HLLC).
//!
//! Each prints the median over samples of at least 0.2 s after a warm-up, the spread (min–max)
//! and the throughput, and the change against the medians of the previous run, kept in
//! target/bench/micro.tsv. A small harness of our own rather than criterion: criterion's
//! dependencies switch on `either/use_std`, which rayon shares, so the test command would then
//! build sphale-core twice (tests, then the wheel).

use sphale_core::Vector;
use sphale_core::case::{AnySimulation, Case};
use sphale_core::flux::{GammaFlux, GammaVariant, HllcFlux, NumericalFlux, Transported, VanLeer};
use sphale_core::operators::kernel::{SmoothingKernel, WendlandC2};
use sphale_core::operators::renormalisation::{PairGradient, Symmetric};
use sphale_core::particles::neighbours::NeighbourList;
use sphale_core::physics::eos::Tait;
use sphale_core::time::simulation::Simulation;
use std::collections::BTreeMap;
use std::hint::black_box;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};

/// Times and baselines of one run.
struct Bench {
    filter: Option<String>,
    previous: BTreeMap<String, f64>,
    current: BTreeMap<String, f64>,
}

impl Bench {
    fn baseline() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../../target/bench/micro.tsv")
    }

    fn new() -> Self {
        // cargo bench passes `--bench`; the first other argument filters by name.
        let filter = std::env::args().skip(1).find(|a| !a.starts_with("--"));
        let previous = std::fs::read_to_string(Self::baseline())
            .unwrap_or_default()
            .lines()
            .filter_map(|l| {
                let (name, secs) = l.split_once('\t')?;
                Some((name.to_string(), secs.parse().ok()?))
            })
            .collect();
        Self {
            filter,
            previous,
            current: BTreeMap::new(),
        }
    }

    fn wants(&self, name: &str) -> bool {
        self.filter
            .as_ref()
            .is_none_or(|f| name.contains(f.as_str()))
    }

    /// Runs `f` (one iteration handles `elements` `unit`s) and prints its median time.
    fn run(&mut self, name: &str, elements: u64, unit: &str, mut f: impl FnMut()) {
        if !self.wants(name) {
            return;
        }
        f();
        let mut samples = Vec::new();
        let start = Instant::now();
        while samples.len() < 10
            || (start.elapsed() < Duration::from_secs(2) && samples.len() < 200)
        {
            let t = Instant::now();
            let mut iterations = 0u32;
            while t.elapsed() < Duration::from_millis(200) || iterations == 0 {
                f();
                iterations += 1;
            }
            samples.push(t.elapsed().as_secs_f64() / iterations as f64);
        }
        samples.sort_by(f64::total_cmp);
        let median = samples[samples.len() / 2];
        let change = self.previous.get(name).map_or(String::new(), |p| {
            format!(
                "  {:+.1} % against the last run",
                100.0 * (median / p - 1.0)
            )
        });
        println!(
            "{name:<18} {:>9.3} ms  [{:.3} – {:.3}]  {:>8.2} M {unit}/s{change}",
            1e3 * median,
            1e3 * samples[0],
            1e3 * samples[samples.len() - 1],
            elements as f64 / median / 1e6,
        );
        self.current.insert(name.to_string(), median);
    }

    fn save(mut self) {
        let mut all = self.previous;
        all.append(&mut self.current);
        let text: String = all.iter().map(|(n, t)| format!("{n}\t{t:e}\n")).collect();
        let path = Self::baseline();
        if let Some(dir) = path.parent() {
            let _ = std::fs::create_dir_all(dir);
        }
        if let Err(e) = std::fs::write(&path, text) {
            eprintln!("{}: {e}", path.display());
        }
    }
}

/// PySPH's scene with `flux`, after `steps` steps.
fn scene(flux: &str, steps: usize) -> Simulation<2> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../cases/dam_break_pysph.toml");
    let overrides = [
        "resolution.dx=0.02".to_string(),
        format!("scheme.flux={flux}"),
    ];
    let case = Case::from_file(&path, &overrides).unwrap_or_else(|e| panic!("{e}"));
    let AnySimulation::D2(mut sim) = case.build(None).unwrap_or_else(|e| panic!("{e}")) else {
        panic!("a 2D case")
    };
    for _ in 0..steps {
        sim.step(f64::INFINITY).unwrap_or_else(|e| panic!("{e}"));
    }
    sim
}

/// Sums `flux` over every fluid–fluid pair of the last stage of `sim`, the pair gradient
/// renormalised as in the cases.
fn all_pairs<F: NumericalFlux<2>>(sim: &Simulation<2>, flux: &F, eos: &Tait) -> Vector<2> {
    let ws = sim.workspace();
    let (nl, f) = (&ws.neighbours, &ws.fields);
    let mut scratch = F::Scratch::default();
    let gravity = Some(Vector::<2>::new(0.0, -9.81));
    flux.prepare(eos, f, &sim.particles.x, gravity, &mut scratch);
    let mut total = Vector::<2>::zeros();
    for i in 0..sim.particles.fluid_count() {
        for nb in nl.fluid_neighbours(i) {
            let j = nb.j as usize;
            let a = Symmetric::<2>::a_ij(&f.b[i], &f.b[j], &nb.grad());
            total += flux.pair_flux(eos, f, &scratch, i, j, &nb.rij, &a).momentum;
        }
    }
    total
}

fn main() {
    let mut bench = Bench::new();
    let eos = Tait::new(1000.0, 62.64, 7.0, 0.0);
    if bench.wants("neighbours") || bench.wants("pair_flux/gamma") {
        let sim = scene("gamma", 400);
        let kernel = SmoothingKernel::<WendlandC2, 2>::new(sim.smoothing_length());
        let (x, fluid) = (&sim.particles.x, sim.particles.fluid_count());
        let mut list = NeighbourList::<2>::default();
        let build = |list: &mut NeighbourList<2>| {
            list.build(x, &sim.domain, kernel.support(), fluid, |r| {
                (kernel.value(r), kernel.gradient_over_r(r))
            });
            black_box(list.pair_count());
        };
        bench.run("neighbours/search", x.len() as u64, "particles", || {
            list.forget_candidates();
            build(&mut list);
        });
        bench.run("neighbours/build", x.len() as u64, "particles", || {
            build(&mut list)
        });
        let flux =
            GammaFlux::<VanLeer>::new(0.8, 0.8, GammaVariant::Pair, Transported::UpwindMuscl, 0.75);
        let pairs = sim.workspace().neighbours.pair_count() as u64;
        bench.run("pair_flux/gamma", pairs, "pairs", || {
            black_box(all_pairs(&sim, &flux, &eos));
        });
    }
    if bench.wants("pair_flux/hllc") {
        let sim = scene("hllc", 150);
        let flux = HllcFlux::<VanLeer>::new(0.75);
        let pairs = sim.workspace().neighbours.pair_count() as u64;
        bench.run("pair_flux/hllc", pairs, "pairs", || {
            black_box(all_pairs(&sim, &flux, &eos));
        });
    }
    for flux in ["gamma", "hllc"] {
        let name = format!("step/{flux}");
        if bench.wants(&name) {
            let mut sim = scene(flux, 10);
            let n = sim.particles.len() as u64;
            bench.run(&name, n, "particle-steps", || {
                black_box(sim.step(f64::INFINITY).unwrap_or_else(|e| panic!("{e}")).dt);
            });
        }
    }
    bench.save();
}

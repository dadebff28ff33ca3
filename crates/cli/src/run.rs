//! The `run` and `check` commands: progress, output cadence, interruption and the summary.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use sphale_core::case::{AnySimulation, Case};
use sphale_core::io::monitor::Monitor;
use sphale_core::io::output::{Existing, OutputFile, RunFile};
use sphale_core::time::simulation::Simulation;
use sphale_core::with_simulation;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Instant;

const BAD_INPUT: u8 = 2;
const OUTPUT_FAILED: u8 = 1;
const UNSTABLE: u8 = 3;
const INTERRUPTED: u8 = 130;

/// `sphale check`: parse, validate and build the particles, report what would run.
pub fn check(path: &Path, overrides: &[String]) -> ExitCode {
    let case = match Case::from_file(path, overrides) {
        Ok(c) => c,
        Err(e) => return fail(BAD_INPUT, &e),
    };
    match case.build(Some(1)) {
        Ok(sim) => {
            let n = with_simulation!(&sim, s => s.particles.len());
            say!(
                "{}: ok — case `{}`, {}D, {n} particles, {} outputs to t = {}",
                path.display(),
                case.name,
                case.spec.dimension,
                case.output_times().len(),
                case.spec.time.end
            );
            ExitCode::SUCCESS
        }
        Err(e) => fail(BAD_INPUT, &e),
    }
}

fn fail(code: u8, e: &dyn std::fmt::Display) -> ExitCode {
    note!("error: {e}");
    ExitCode::from(code)
}

/// `sphale run`.
pub fn run(
    path: &Path,
    out: Option<PathBuf>,
    overrides: &[String],
    threads: Option<usize>,
    quiet: bool,
    overwrite: bool,
    checkpoint_every: Option<f64>,
) -> ExitCode {
    let threads = match worker_threads(threads) {
        Ok(t) => t,
        Err(code) => return code,
    };
    let case = match Case::from_file(path, overrides) {
        Ok(c) => c,
        Err(e) => return fail(BAD_INPUT, &e),
    };
    let mut sim = match case.build(threads) {
        Ok(s) => s,
        Err(e) => return fail(BAD_INPUT, &e),
    };
    // Only now, with a valid case, does anything get written.
    let dir = out.unwrap_or_else(|| PathBuf::from("runs").join(&case.name));
    if dir.exists() && !dir.is_dir() {
        return fail(
            OUTPUT_FAILED,
            &format!(
                "{}: --out names a file, not a folder; give a folder (it is created if missing)",
                dir.display()
            ),
        );
    }
    if let Err(e) = std::fs::create_dir_all(&dir) {
        return fail(
            OUTPUT_FAILED,
            &format!("{}: cannot create the output folder: {e}", dir.display()),
        );
    }
    let h5 = dir.join(format!("{}.h5", case.name));
    let existing = if overwrite {
        Existing::Overwrite
    } else {
        Existing::Refuse
    };
    let options = Options {
        quiet,
        resumed: false,
        checkpoint_every,
    };
    go(&case, &mut sim, &dir, &h5, existing, options)
}

/// `--threads`: at least 1, and capped at the cores with a note (more only adds waiting:
/// 10 000 threads made a 0.03 s run last 30 s).
fn worker_threads(threads: Option<usize>) -> Result<Option<usize>, ExitCode> {
    if threads == Some(0) {
        return Err(fail(BAD_INPUT, &"--threads must be at least 1"));
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    Ok(threads.map(|t| {
        if t > cores {
            note!("note: --threads {t} is more than this machine's {cores} cores; using {cores}");
        }
        t.min(cores)
    }))
}

/// How a run is driven.
#[derive(Clone, Copy)]
struct Options {
    /// No progress bar.
    quiet: bool,
    /// It continues a recorded run: no start output, the monitor appends.
    resumed: bool,
    /// Minutes of wall time between checkpoints written between outputs.
    checkpoint_every: Option<f64>,
}

/// Opens the run file `h5`, installs the interrupt handler, drives the run and names the
/// output.
fn go(
    case: &Case,
    sim: &mut AnySimulation,
    dir: &Path,
    h5: &Path,
    existing: Existing,
    options: Options,
) -> ExitCode {
    let file =
        &mut match OutputFile::create(h5, &case.text, &case.name, case.spec.dimension, existing) {
            Ok(f) => f,
            Err(e) => return fail(OUTPUT_FAILED, &e),
        };
    let interrupted = Arc::new(AtomicBool::new(false));
    {
        let flag = interrupted.clone();
        // A second handler cannot be installed in the same process; that only matters in tests.
        let _ = ctrlc::set_handler(move || flag.store(true, Ordering::SeqCst));
    }
    let code = match sim {
        AnySimulation::D2(s) => drive(case, s, dir, file, &interrupted, options),
        AnySimulation::D3(s) => drive(case, s, dir, file, &interrupted, options),
    };
    note!(
        "output: {} (ParaView: {})",
        file.path().display(),
        file.xdmf_path().display()
    );
    code
}

/// `sphale resume RUN.h5`: continues the run recorded in the file from its checkpoint (the
/// state of its last output), appending to the same file; `--set` may change the case (a
/// later `time.end`, say). The continuation is bit-identical to the uninterrupted run at the
/// same thread count.
pub fn resume(
    path: &Path,
    overrides: &[String],
    threads: Option<usize>,
    quiet: bool,
    checkpoint_every: Option<f64>,
) -> ExitCode {
    let index = match RunFile::open(path) {
        Ok(f) => f,
        Err(e) => return fail(OUTPUT_FAILED, &e),
    };
    let threads = match worker_threads(threads) {
        Ok(t) => t,
        Err(code) => return code,
    };
    let case = match index.recorded_case(overrides) {
        Ok(c) => c,
        Err(e) => return fail(BAD_INPUT, &e),
    };
    let mut sim = match case.build(threads) {
        Ok(s) => s,
        Err(e) => return fail(BAD_INPUT, &e),
    };
    let restored = match &mut sim {
        AnySimulation::D2(s) => restore(s, &index, &case),
        AnySimulation::D3(s) => restore(s, &index, &case),
    };
    if let Err(e) = restored {
        return fail(BAD_INPUT, &e);
    }
    drop(index);
    let dir = path
        .parent()
        .map_or_else(|| PathBuf::from("."), Path::to_path_buf);
    let options = Options {
        quiet,
        resumed: true,
        checkpoint_every,
    };
    go(&case, &mut sim, &dir, path, Existing::Resume, options)
}

fn restore<const D: usize>(
    sim: &mut Simulation<D>,
    index: &RunFile,
    case: &Case,
) -> Result<(), String> {
    let checkpoint = index.checkpoint::<D>().map_err(|e| e.to_string())?;
    if checkpoint.time >= case.spec.time.end {
        return Err(format!(
            "{}: the run already reached time.end = {} (t = {}); pass --set time.end=T to go further",
            index.path().display(),
            case.spec.time.end,
            checkpoint.time
        ));
    }
    sim.restore(checkpoint)
        .map_err(|e| format!("{}: {e}", index.path().display()))
}

fn progress_bar(quiet: bool) -> ProgressBar {
    let bar = ProgressBar::with_draw_target(Some(1_000_000), ProgressDrawTarget::stderr());
    if quiet {
        bar.set_draw_target(ProgressDrawTarget::hidden());
    }
    bar.set_style(
        ProgressStyle::with_template("{bar:30.cyan/blue} {percent:>3}% {msg} | ETA {eta}")
            .expect("the template is valid")
            .progress_chars("=> "),
    );
    bar
}

fn drive<const D: usize>(
    case: &Case,
    sim: &mut Simulation<D>,
    dir: &Path,
    file: &mut OutputFile,
    interrupted: &AtomicBool,
    options: Options,
) -> ExitCode {
    let Options {
        quiet,
        resumed,
        checkpoint_every,
    } = options;
    let n = sim.particles.len();
    let end = case.spec.time.end;
    note!(
        "sphale {}: case `{}` — {D}D, {n} particles, transport {}, {} thread{}, t_end = {end}",
        sphale_core::VERSION,
        case.name,
        sim.transport_name(),
        sim.threads(),
        if sim.threads() == 1 { "" } else { "s" },
    );
    let start = sim.diagnostics();
    if resumed {
        note!("resumed at t = {:.6e} (step {})", sim.time, sim.step);
    } else if let Err(e) = file.write(sim, &start) {
        return fail(OUTPUT_FAILED, &e);
    }
    let mut monitor = match &case.spec.monitor {
        Some(spec) => {
            let csv = dir.join(format!("{}.monitor.csv", case.name));
            let opened = if resumed {
                Monitor::resume(&csv, spec, sim)
            } else {
                Monitor::create(&csv, spec, sim)
            };
            match opened {
                Ok(m) => Some(m),
                Err(e) => return fail(OUTPUT_FAILED, &e),
            }
        }
        None => None,
    };
    let mut monitor_error = None;
    let mut checkpoint_error = None;
    let mut last_checkpoint = Instant::now();
    let bar = progress_bar(quiet);
    let clock = Instant::now();
    let mut code = ExitCode::SUCCESS;
    // The output times still ahead (all but t = 0 for a new run).
    let now = sim.time;
    // A resumed run's file already holds the outputs up to its checkpoint.
    let mut last_output = case
        .output_times()
        .filter(|&t| t <= now)
        .last()
        .unwrap_or(0.0);
    for t_out in case.output_times().filter(|&t| t > now) {
        let result = sim.advance_to(t_out, |s, report| {
            let elapsed = clock.elapsed().as_secs_f64().max(1e-9);
            bar.set_position((s.time / end * 1e6) as u64);
            bar.set_message(format!(
                "t = {:.4e} | step {} | dt = {:.2e} | {:.3e} particle-steps/s",
                s.time,
                s.step,
                report.dt,
                s.step as f64 * n as f64 / elapsed
            ));
            if let Some(m) = monitor.as_mut()
                && let Err(e) = m.sample(s)
            {
                monitor_error = Some(e);
                return false;
            }
            // Between outputs, a safety copy every `--checkpoint-every` minutes of wall time.
            if checkpoint_every.is_some_and(|m| last_checkpoint.elapsed().as_secs_f64() >= 60.0 * m)
            {
                if let Err(e) = file.write_checkpoint(s) {
                    checkpoint_error = Some(e);
                    return false;
                }
                last_checkpoint = Instant::now();
            }
            !interrupted.load(Ordering::SeqCst)
        });
        if let Some(e) = monitor_error.take() {
            bar.abandon();
            return fail(OUTPUT_FAILED, &e);
        }
        if let Some(e) = checkpoint_error.take() {
            bar.abandon();
            return fail(OUTPUT_FAILED, &e);
        }
        match result {
            Ok(reached) => {
                let d = sim.diagnostics();
                if let Err(e) = file.write(sim, &d) {
                    bar.abandon();
                    return fail(OUTPUT_FAILED, &e);
                }
                last_output = sim.time;
                if !reached {
                    bar.abandon();
                    note!(
                        "interrupted at t = {:.6e} (step {}); the state there was written as the last output",
                        sim.time,
                        sim.step
                    );
                    code = ExitCode::from(INTERRUPTED);
                    break;
                }
            }
            Err(instability) => {
                bar.abandon();
                note!("error: {instability}");
                note!(
                    "the output file keeps every output up to the last one, at t = {last_output:.6e}"
                );
                code = ExitCode::from(UNSTABLE);
                break;
            }
        }
    }
    bar.finish_and_clear();
    summary(sim, &start, clock.elapsed().as_secs_f64());
    if let Some(m) = &monitor {
        note!("monitor: {}", m.path().display());
    }
    code
}

fn summary<const D: usize>(
    sim: &Simulation<D>,
    start: &sphale_core::io::diagnostics::Diagnostics<D>,
    wall: f64,
) {
    let end = sim.diagnostics();
    let n = sim.particles.len() as f64;
    let mass_drift = (end.mass - start.mass) / start.mass;
    // Momentum drift relative to the total mass times the largest speed seen, so that a
    // run starting at rest still gets a meaningful ratio.
    let speed = sim
        .particles
        .v
        .iter()
        .map(|v| v.norm())
        .fold(0.0, f64::max)
        .max(1e-300);
    let momentum_drift = (end.momentum - start.momentum).norm() / (start.mass * speed);
    note!(
        "done: t = {:.6e} in {} steps ({} evaluations, {} neighbour searches), wall {:.2} s, {:.3e} particle-steps/s, {:.3e} pair interactions/s\n      mass drift {:.2e} (relative), momentum drift {:.2e} (relative to M·|v|max), energy {:.6e} → {:.6e}, ρ ∈ [{:.6}, {:.6}], wall bounces {}",
        end.time,
        end.step,
        sim.evaluations(),
        sim.neighbour_searches(),
        wall,
        (end.step - start.step) as f64 * n / wall.max(1e-9),
        sim.pair_evaluations() as f64 / wall.max(1e-9),
        mass_drift,
        momentum_drift,
        start.energy,
        end.energy,
        end.rho_min,
        end.rho_max,
        sim.wall_bounces(),
    );
}

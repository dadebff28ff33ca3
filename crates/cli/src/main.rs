//! `sphale`: run and check SPH-ALE case files.

/// `println!` and `eprintln!` that ignore a closed stream: with `sphale run … 2>&1 | head`
/// nobody reads the messages once `head` exits, and the run must go on to a complete file
/// instead of panicking at its next line of progress.
macro_rules! say {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stdout(), $($t)*);
    }};
}
macro_rules! note {
    ($($t:tt)*) => {{
        use std::io::Write as _;
        let _ = writeln!(std::io::stderr(), $($t)*);
    }};
}

mod run;

use clap::{Parser, Subcommand};
use std::path::PathBuf;
use std::process::ExitCode;

/// SPH-ALE solver for barotropic free-surface and two-phase flows.
#[derive(Parser, Debug)]
#[command(name = "sphale", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

/// What `run` and `resume` share.
#[derive(clap::Args, Debug)]
struct Driving {
    /// Override a case key, e.g. --set resolution.dx=0.005 or --set time.end=2 (repeatable).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    overrides: Vec<String>,
    /// Worker threads (default: all cores). Results are bit-identical for a given count,
    /// across a resume too.
    #[arg(long)]
    threads: Option<usize>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    /// Also write the checkpoint every this many minutes of wall time between outputs
    /// (outputs and interruptions always write one); `sphale resume` continues from it.
    #[arg(long, value_name = "MINUTES")]
    checkpoint_every: Option<f64>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Run a case and write its HDF5 output (with an XDMF sidecar for ParaView).
    Run {
        /// The case file (TOML).
        case: PathBuf,
        /// Output folder (default: runs/<case name>).
        #[arg(long)]
        out: Option<PathBuf>,
        #[command(flatten)]
        driving: Driving,
        /// Replace a result already in the output folder (without it the run refuses).
        #[arg(long)]
        overwrite: bool,
    },
    /// Continue a run from the checkpoint in its file (its last output), appending to it.
    Resume {
        /// The run file (`<name>.h5` of `sphale run`).
        run: PathBuf,
        #[command(flatten)]
        driving: Driving,
    },
    /// Validate a case without running it.
    Check {
        /// The case file (TOML).
        case: PathBuf,
        /// Override a case key (repeatable).
        #[arg(long = "set", value_name = "KEY=VALUE")]
        overrides: Vec<String>,
    },
}

/// Exit code of an internal error (a bug): EX_SOFTWARE of sysexits.h.
const INTERNAL_ERROR: u8 = 70;

/// Exit codes: 0 success, 1 output failure, 2 bad input, 3 unstable run, 70 internal error,
/// 130 interrupted.
fn main() -> ExitCode {
    let cli = Cli::parse();
    // A panic is a bug in sphale, never the user's fault: say so in one line, without the
    // backtrace note, and exit with a code of its own (outputs already written are complete,
    // as each is flushed).
    std::panic::set_hook(Box::new(|info| {
        note!(
            "error: internal error in sphale ({info}); please report it with the case file and the command"
        );
    }));
    std::panic::catch_unwind(|| dispatch(cli)).unwrap_or(ExitCode::from(INTERNAL_ERROR))
}

fn dispatch(cli: Cli) -> ExitCode {
    match cli.command {
        Command::Run {
            case,
            out,
            driving: d,
            overwrite,
        } => match valid_minutes(d.checkpoint_every) {
            Ok(every) => run::run(
                &case,
                out,
                &d.overrides,
                d.threads,
                d.quiet,
                overwrite,
                every,
            ),
            Err(code) => code,
        },
        Command::Resume { run, driving: d } => match valid_minutes(d.checkpoint_every) {
            Ok(every) => run::resume(&run, &d.overrides, d.threads, d.quiet, every),
            Err(code) => code,
        },
        Command::Check { case, overrides } => run::check(&case, &overrides),
    }
}

/// `--checkpoint-every` must be a positive, finite number of minutes.
fn valid_minutes(minutes: Option<f64>) -> Result<Option<f64>, ExitCode> {
    match minutes {
        Some(m) if !(m > 0.0 && m.is_finite()) => {
            note!("error: --checkpoint-every {m}: give a positive number of minutes");
            Err(ExitCode::from(2))
        }
        _ => Ok(minutes),
    }
}

//! The `sphale` program: bad input is refused clearly and writes nothing; a good run writes
//! the documented HDF5 layout and its XDMF sidecar.

use std::path::PathBuf;
use std::process::{Command, Output};

fn sphale(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sphale"))
        .args(args)
        .env("RUST_BACKTRACE", "0")
        .output()
        .expect("the sphale binary runs")
}

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sphale-cli-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

const GOOD: &str = r#"name = "tiny"
dimension = 2
[domain]
min = [0.0, 0.0]
max = [1.0, 1.0]
periodic = [true, true]
[resolution]
dx = 0.1
[eos]
type = "tait"
rho0 = 1000.0
c0 = 10.0
[time]
end = 0.02
output_interval = 0.01
[[fluid]]
min = [0.0, 0.0]
max = [1.0, 1.0]
[[fluid.region]]
min = [0.0, 0.0]
max = [0.5, 1.0]
density = 1010.0
"#;

/// Runs `sphale run` on `text` (written to a file) with `extra` arguments; returns the
/// output, the case file and the output folder.
fn run_text(name: &str, text: &str, extra: &[&str]) -> (Output, PathBuf, PathBuf) {
    let dir = scratch(name);
    let case = dir.join("case.toml");
    std::fs::write(&case, text).unwrap();
    let out = dir.join("out");
    let mut args = vec![
        "run",
        case.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
    ];
    args.extend_from_slice(extra);
    (sphale(&args), case, out)
}

fn assert_refused(name: &str, text: &str, extra: &[&str], expect: &[&str]) {
    let (output, case, out) = run_text(name, text, extra);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(
        output.status.code(),
        Some(2),
        "{name}: exit code, stderr:\n{stderr}"
    );
    assert!(
        stderr.contains(case.to_str().unwrap()),
        "{name}: the message must name the file:\n{stderr}"
    );
    for e in expect {
        assert!(stderr.contains(e), "{name}: expected `{e}` in:\n{stderr}");
    }
    assert!(!stderr.contains("panicked"), "{name}: panicked:\n{stderr}");
    assert!(
        !out.exists(),
        "{name}: no output may be written for bad input"
    );
}

#[test]
fn malformed_toml_is_refused_with_its_line() {
    assert_refused(
        "malformed",
        &GOOD.replace("dx = 0.1", "dx = = 0.1"),
        &[],
        &[":8:", "invalid TOML"],
    );
}

#[test]
fn unknown_key_is_refused_with_key_and_line() {
    assert_refused(
        "unknown",
        &GOOD.replace("dx = 0.1", "dx = 0.1\nh_ovr_dx = 1.3"),
        &[],
        &[":9:", "resolution.h_ovr_dx", "unknown field"],
    );
}

#[test]
fn negative_spacing_is_refused() {
    assert_refused(
        "negative-dx",
        &GOOD.replace("dx = 0.1", "dx = -0.1"),
        &[],
        &[":8:", "resolution.dx", "positive"],
    );
}

#[test]
fn empty_domain_is_refused() {
    assert_refused(
        "empty-domain",
        &GOOD.replace("max = [1.0, 1.0]\nperiodic", "max = [1.0, 0.0]\nperiodic"),
        &[],
        &["domain.max", "empty"],
    );
}

#[test]
fn particles_outside_the_domain_are_refused() {
    let text = GOOD.replace(
        "[[fluid]]\nmin = [0.0, 0.0]\nmax = [1.0, 1.0]",
        "[[fluid]]\nmin = [0.0, 0.0]\nmax = [1.5, 1.0]",
    );
    assert_refused(
        "outside",
        &text,
        &[],
        &["fluid.0.max", "outside the domain"],
    );
}

#[test]
fn bad_override_is_refused() {
    assert_refused(
        "override",
        GOOD,
        &["--set", "resolution.dx=-1"],
        &["resolution.dx", "--set"],
    );
    assert_refused("override-key", GOOD, &["--set", "time.ende=1"], &["ende"]);
}

#[test]
fn check_validates_without_writing() {
    let dir = scratch("check");
    let case = dir.join("case.toml");
    std::fs::write(&case, GOOD).unwrap();
    let ok = sphale(&["check", case.to_str().unwrap()]);
    assert!(ok.status.success());
    assert!(String::from_utf8_lossy(&ok.stdout).contains("100 particles"));
    std::fs::write(&case, GOOD.replace("c0 = 10.0", "c0 = 0.0")).unwrap();
    let bad = sphale(&["check", case.to_str().unwrap()]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&bad.stderr).contains("eos.c0"));
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        1,
        "check must not write files"
    );
}

fn read_f64(group: &hdf5::Group, name: &str) -> Vec<f64> {
    group.dataset(name).unwrap().read_raw::<f64>().unwrap()
}

/// The documented layout: root attributes, one group per output, diagnostics table, XDMF.
#[test]
fn run_writes_the_documented_layout() {
    let (output, _, out) = run_text("layout", GOOD, &["--threads", "2"]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(
        stderr.contains("particle-steps/s") && stderr.contains("mass drift"),
        "summary missing:\n{stderr}"
    );
    let path = out.join("tiny.h5");
    let file = hdf5::File::open(&path).unwrap();
    let text: hdf5::types::VarLenUnicode = file.attr("case_toml").unwrap().read_scalar().unwrap();
    assert!(text.as_str().contains("name = \"tiny\""));
    assert_eq!(
        file.attr("dimension")
            .unwrap()
            .read_scalar::<u32>()
            .unwrap(),
        2
    );
    assert!(file.attr("version").is_ok());
    let outputs = file.group("output").unwrap().member_names().unwrap();
    assert_eq!(outputs, ["000000", "000001", "000002"]);
    let last = file.group("output/000002").unwrap();
    assert!((last.attr("time").unwrap().read_scalar::<f64>().unwrap() - 0.02).abs() < 1e-15);
    assert!(last.attr("step").unwrap().read_scalar::<u64>().unwrap() > 0);
    assert_eq!(last.dataset("x").unwrap().shape(), [100, 2]);
    assert_eq!(last.dataset("v").unwrap().shape(), [100, 2]);
    let ids = last.dataset("id").unwrap().read_raw::<u64>().unwrap();
    assert_eq!(ids, (0..100).collect::<Vec<u64>>(), "rows are in id order");
    assert!(
        last.dataset("kind")
            .unwrap()
            .read_raw::<u8>()
            .unwrap()
            .iter()
            .all(|&k| k == 0)
    );
    let (rho, omega, m) = (
        read_f64(&last, "rho"),
        read_f64(&last, "omega"),
        read_f64(&last, "m"),
    );
    for i in 0..100 {
        assert!((m[i] - rho[i] * omega[i]).abs() <= 1e-12 * m[i]);
    }
    assert_eq!(read_f64(&last, "p").len(), 100);
    let diag = file.group("diagnostics").unwrap();
    let mass = read_f64(&diag, "mass");
    assert_eq!(mass.len(), 3);
    assert!((mass[2] - mass[0]).abs() <= 1e-12 * mass[0]);
    assert_eq!(diag.dataset("momentum").unwrap().shape(), [3, 2]);
    let xdmf = std::fs::read_to_string(out.join("tiny.xdmf")).unwrap();
    assert!(
        xdmf.contains("tiny.h5:/output/000002/x") && xdmf.matches("<Grid Name=\"0000").count() == 3
    );
}

/// `[monitor]` writes a CSV row per sample time with the diagnostics and probe pressures.
#[test]
fn monitor_writes_a_time_series() {
    let text = format!("{GOOD}[monitor]\nevery = 0.005\npressure = [[0.25, 0.5], [0.75, 0.5]]\n");
    let (output, _, out) = run_text("monitor", &text, &[]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let csv = std::fs::read_to_string(out.join("tiny.monitor.csv")).unwrap();
    let mut lines = csv.lines();
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    for column in [
        "time",
        "step",
        "mass",
        "volume",
        "momentum_x",
        "momentum_y",
        "kinetic_energy",
        "angular_momentum",
        "r_max",
        "aspect_ratio",
        "p_0",
        "p_1",
    ] {
        assert!(
            header.contains(&column),
            "column {column} missing from {header:?}"
        );
    }
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    // t = 0, then the first step at or past 0.005, 0.010, 0.015, 0.020.
    assert_eq!(rows.len(), 5, "{csv}");
    assert_eq!(rows[0][col("time")], 0.0);
    for (k, row) in rows.iter().enumerate().skip(1) {
        let t = row[col("time")];
        assert!(
            t >= 0.005 * k as f64 - 1e-12 && t < 0.005 * k as f64 + 0.005,
            "row {k}: t = {t}"
        );
        assert!(row.iter().all(|v| v.is_finite()));
    }
    // The probes start in the two halves of the initial density jump (1010 left, 1000 right):
    // the Tait pressure is higher on the left.
    assert!(
        rows[0][col("p_0")] > rows[0][col("p_1")] + 1.0,
        "{:?}",
        rows[0]
    );
    let mass = col("mass");
    assert!((rows[4][mass] - rows[0][mass]).abs() <= 1e-12 * rows[0][mass]);
}

#[test]
fn bad_monitor_is_refused() {
    let text = format!("{GOOD}[monitor]\nevery = 0.005\npressure = [[0.25]]\n");
    assert_refused(
        "monitor-point",
        &text,
        &[],
        &["monitor.pressure.0", "components"],
    );
    let text = format!("{GOOD}[monitor]\nevery = -1.0\n");
    assert_refused("monitor-every", &text, &[], &["monitor.every", "positive"]);
    // GOOD has no walls: a wall sensor there has nothing to read.
    let text = format!("{GOOD}[monitor]\nevery = 0.005\nwall_pressure = [[1.0, 0.5]]\n");
    assert_refused(
        "monitor-sensor-nowall",
        &text,
        &[],
        &["monitor.wall_pressure", "no walls"],
    );
    let text = format!(
        "{GOOD}[monitor]\nevery = 0.005\nwall_pressure = [[1.5, 0.1]]\nsensor_radius = 0.0\n[[wall]]\ntype = \"block\"\nmin = [1.5, 0.0]\nmax = [1.8, 0.3]\n"
    );
    assert_refused(
        "monitor-sensor-radius",
        &text,
        &["--set", "domain.periodic=[false, false]"],
        &["monitor.sensor_radius", "positive"],
    );
}

#[test]
fn bad_wall_is_refused() {
    let open = ["--set", "domain.periodic=[false, false]"];
    let wall = "[[wall]]\ntype = \"tank\"\nmin = [0.0, 0.0]\n";
    let text = format!("{GOOD}{wall}max = [0.001, 1.0]\n");
    assert_refused(
        "wall-thin",
        &text,
        &open,
        &["wall.0.max", "narrower than one spacing"],
    );
    let text = format!("{GOOD}{wall}max = [1.0, 1.0]\nopen = [\"z_max\"]\n");
    assert_refused(
        "wall-side",
        &text,
        &open,
        &["wall.0.open", "does not exist"],
    );
    let text = format!("{GOOD}{wall}max = [1.0, 1.0]\nopen = [\"top\"]\n");
    assert_refused("wall-name", &text, &open, &["wall", "top"]);
    let text = format!("{GOOD}{wall}max = [1.0, 1.0]\n");
    assert_refused("wall-periodic", &text, &[], &["wall.0", "periodic"]);
    // A block may lie along a periodic axis only if it spans the whole period.
    let block = "[[wall]]\ntype = \"block\"\nmin = [0.2, 0.0]\nmax = [0.5, 0.3]\n";
    let text = format!("{GOOD}{block}");
    assert_refused(
        "wall-periodic-block",
        &text,
        &[],
        &["wall.0", "spanning the whole domain"],
    );
}

#[test]
fn bad_mirror_wall_is_refused() {
    let open = ["--set", "domain.periodic=[false, false]"];
    let plane = |points: &str| format!("[[wall]]\ntype = \"plane\"\nthrough = {points}\n");
    // The fluid fills [0, 1]²: a plane through the middle has fluid on both sides.
    let text = format!("{GOOD}{}", plane("[[0.5, 0.0], [0.5, 1.0]]"));
    assert_refused(
        "plane-across",
        &text,
        &open,
        &["wall.0.through", "both sides"],
    );
    let text = format!("{GOOD}{}", plane("[[0.0, 0.0], [0.0, 0.0]]"));
    assert_refused(
        "plane-point",
        &text,
        &open,
        &["wall.0.through", "do not span a plane"],
    );
    let text = format!("{GOOD}{}", plane("[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0]]"));
    assert_refused("plane-3", &text, &open, &["wall.0.through", "2 points"]);
    // Along a periodic axis the plane would cut the period.
    let text = format!("{GOOD}{}", plane("[[0.0, 0.0], [0.0, 1.0]]"));
    assert_refused(
        "plane-periodic",
        &text,
        &["--set", "domain.periodic=[true, false]"],
        &["wall.0.through", "periodic axis 0"],
    );
    // Mirror images tile right-angled corners only.
    let text = format!(
        "{GOOD}{}{}",
        plane("[[0.0, 0.0], [0.0, 1.0]]"),
        plane("[[-1.0, 0.0], [0.0, -1.0]]")
    );
    assert_refused(
        "plane-angle",
        &text,
        &open,
        &["wall.1", "45.0°", "right-angled"],
    );
    let text = format!(
        "{GOOD}{}",
        "[[wall]]\ntype = \"tank\"\nmin = [0.0, 0.0]\nmax = [1.0, 1.0]\nmodel = \"ghost\"\n"
    );
    assert_refused("tank-model", &text, &open, &["wall", "ghost"]);
    assert_refused(
        "beta-negative",
        GOOD,
        &["--set", "scheme.beta=-1"],
        &["scheme.beta", "must lie in"],
    );
    // GOOD fills its periodic box; in a box of walls it has a free surface.
    assert_refused(
        "volume-relaxation-free-surface",
        GOOD,
        &[
            "--set",
            "domain.periodic=[false, false]",
            "--set",
            "scheme.volume_relaxation=0.05",
        ],
        &[
            "scheme.volume_relaxation",
            "fills a closed tank",
            "Remove the key",
        ],
    );
    assert_refused(
        "volume-relaxation-negative",
        GOOD,
        &["--set", "scheme.volume_relaxation=-1"],
        &["scheme.volume_relaxation", "must be a positive number"],
    );
}

/// The monitor's front and height columns follow the fluid, walls never count as fluid, and
/// a sensor on a dry wall reads zero.
#[test]
fn monitor_front_and_height() {
    let text = format!(
        "{GOOD}[monitor]\nevery = 0.005\nfront = \"x\"\nheight = [[0.5]]\nwall_pressure = [[1.5, 0.1]]\n[[wall]]\ntype = \"block\"\nmin = [1.5, 0.0]\nmax = [1.8, 0.3]\n[[fluid]]\nmin = [0.45, 1.45]\nmax = [0.55, 1.55]\n"
    );
    // Runs `text` (one particle of spray at (0.5, 1.5) above the block, on the gauge's line)
    // and returns the monitor's rows, each a map from column name to value.
    let monitor = |tag: &str, text: &str| -> Vec<std::collections::HashMap<String, f64>> {
        let (output, _, out) = run_text(
            tag,
            text,
            &[
                "--set",
                "domain.periodic=[false, false]",
                "--set",
                "domain.max=[2.0, 2.0]",
            ],
        );
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        let csv = std::fs::read_to_string(out.join("tiny.monitor.csv")).unwrap();
        let header: Vec<String> = csv
            .lines()
            .next()
            .unwrap()
            .split(',')
            .map(String::from)
            .collect();
        csv.lines()
            .skip(1)
            .map(|line| {
                header
                    .iter()
                    .cloned()
                    .zip(line.split(',').map(|v| v.parse().unwrap()))
                    .collect()
            })
            .collect()
    };
    let rows = monitor("monitor-front", &text);
    let first = &rows[0];
    // The fluid block spans [0, 1]²: its last column of particle centres sits at 1 − Δx/2,
    // well short of the wall block at x ≥ 1.5. The height gauge finds the block's surface,
    // y = 1, where the particles' volume thins to half: not the top row's centres, and not the
    // spray particle above it (the highest centre on the line, which the gauge once read).
    let (front, height) = (first["front_x"], first["height_0"]);
    assert!(front < 1.0 && front > 0.9, "front {front}");
    assert!((height - 1.0).abs() < 0.025, "height {height}");
    // The wall block stays dry (the fluid ends 0.5 short of it): its sensor reads no load.
    for row in &rows {
        assert_eq!(
            row["wall_p_0"], 0.0,
            "dry wall sensor at t = {}",
            row["time"]
        );
    }
    // A front moving towards −x (the 3D dam break's) reads the smallest coordinate: the first
    // column of centres, Δx/2 = 0.05 from the block's left edge.
    let rows = monitor(
        "monitor-front-neg",
        &text.replace("front = \"x\"", "front = \"-x\""),
    );
    let front = rows[0]["front_neg_x"];
    assert!((front - 0.05).abs() < 1e-9, "front towards -x {front}");
    // A direction the case does not have is refused with the key and the choices.
    let (output, _, _) = run_text(
        "monitor-front-z",
        &text.replace("front = \"x\"", "front = \"z\""),
        &[],
    );
    let err = String::from_utf8_lossy(&output.stderr);
    assert!(
        !output.status.success() && err.contains("monitor.front") && err.contains("\"y\""),
        "{err}"
    );
}

/// An unstable run stops with a diagnosis and keeps a readable file with the outputs so far.
#[test]
fn unstable_run_stops_with_a_diagnosis_and_keeps_the_file() {
    // Half the box sliding at five times the sound speed, forward Euler at a Courant number of
    // 1: the first steps drain particles faster than the lagged positivity limit follows. (At
    // rest, a 30 % density jump alone no longer diverges since the step keeps to half the limit.)
    let text = GOOD
        .replace("end = 0.02", "end = 5.0")
        .replace(
            "output_interval = 0.01",
            "output_interval = 0.5\ncfl = 1.0\nintegrator = \"euler\"",
        )
        .replace(
            "density = 1010.0",
            "density = 1300.0\nvelocity = [0.0, 50.0]",
        );
    let (output, _, out) = run_text("unstable", &text, &[]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(3), "{stderr}");
    assert!(
        stderr.contains("went unstable at step")
            && stderr.contains("particle id")
            && stderr.contains("has mass"),
        "{stderr}"
    );
    let file = hdf5::File::open(out.join("tiny.h5")).unwrap();
    let n = file.group("output").unwrap().member_names().unwrap().len();
    assert!(n >= 1);
    let last = file.group(&format!("output/{:06}", n - 1)).unwrap();
    assert!(
        read_f64(&last, "rho")
            .iter()
            .all(|r| r.is_finite() && *r > 0.0)
    );
}

/// Ctrl-C stops the run cleanly: exit code 130, the state at that moment written as the last
/// output, the file readable.
/// Ctrl-C, `kill` and a closed terminal: each stops the run with the state written as a last
/// output and nothing temporary left behind.
#[test]
fn interrupted_run_keeps_a_valid_file() {
    for signal in ["INT", "TERM", "HUP"] {
        interrupt_with(signal);
    }
}

/// Starts `sphale run CASE --out OUT --quiet EXTRA`, waits until its file exists and
/// `delay_ms` more, sends `signal` and returns what it printed.
fn run_and_signal(
    case: &std::path::Path,
    out: &std::path::Path,
    extra: &[&str],
    signal: &str,
    delay_ms: u64,
) -> Output {
    let child = Command::new(env!("CARGO_BIN_EXE_sphale"))
        .args([
            "run",
            case.to_str().unwrap(),
            "--out",
            out.to_str().unwrap(),
            "--quiet",
        ])
        .args(extra)
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let h5 = out.join("tiny.h5");
    for _ in 0..200 {
        if h5.exists() {
            break;
        }
        std::thread::sleep(std::time::Duration::from_millis(25));
    }
    std::thread::sleep(std::time::Duration::from_millis(delay_ms));
    let status = Command::new("kill")
        .args([&format!("-{signal}"), &child.id().to_string()])
        .status()
        .unwrap();
    assert!(status.success());
    child.wait_with_output().unwrap()
}

fn interrupt_with(signal: &str) {
    let dir = scratch(&format!("interrupt-{signal}"));
    let case = dir.join("case.toml");
    std::fs::write(
        &case,
        GOOD.replace("end = 0.02", "end = 1000.0")
            .replace("output_interval = 0.01", "output_interval = 100.0"),
    )
    .unwrap();
    let out = dir.join("out");
    let output = run_and_signal(&case, &out, &[], signal, 300);
    let h5 = out.join("tiny.h5");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(130), "SIG{signal}: {stderr}");
    assert!(stderr.contains("interrupted at t ="), "{stderr}");
    let file = hdf5::File::open(&h5).unwrap();
    let names = file.group("output").unwrap().member_names().unwrap();
    assert_eq!(names.len(), 2, "the start and the interrupted state");
    let last = file.group("output/000001").unwrap();
    let t = last.attr("time").unwrap().read_scalar::<f64>().unwrap();
    assert!(t > 0.0 && t < 1000.0);
    assert_eq!(read_f64(&last, "rho").len(), 100);
    let left: Vec<_> = std::fs::read_dir(&out)
        .unwrap()
        .map(|e| e.unwrap().file_name().into_string().unwrap())
        .collect();
    assert!(
        left.iter().all(|f| f == "tiny.h5" || f == "tiny.xdmf"),
        "SIG{signal}: {left:?}"
    );
}

#[test]
fn bad_viscosity_is_refused() {
    let text = format!("{GOOD}[viscosity]\nnu = -1e-6\n");
    assert_refused("viscosity", &text, &[], &["viscosity.nu", "positive"]);
    let text = format!("{GOOD}[viscosity]\nmu = 1e-3\n");
    assert_refused("viscosity-key", &text, &[], &["mu"]);
}

/// Runs `sphale` with `args` and returns (exit code, stderr).
fn sphale_code(args: &[&str]) -> (Option<i32>, String) {
    let output = sphale(args);
    let stderr = String::from_utf8_lossy(&output.stderr).into_owned();
    assert!(!stderr.contains("panicked"), "{args:?} panicked:\n{stderr}");
    (output.status.code(), stderr)
}

/// A second run into the same folder never replaces the first one's result unless asked.
#[test]
fn an_earlier_result_is_kept_unless_overwrite_is_given() {
    let (first, case, out) = run_text("rerun", GOOD, &[]);
    assert!(first.status.success());
    let h5 = out.join("tiny.h5");
    let before = std::fs::read(&h5).unwrap();
    let (case, out_s) = (case.to_str().unwrap(), out.to_str().unwrap());
    let (code, stderr) = sphale_code(&["run", case, "--out", out_s, "--quiet"]);
    assert_eq!(code, Some(1), "{stderr}");
    assert!(
        stderr.contains("--overwrite") && stderr.contains("tiny.h5"),
        "{stderr}"
    );
    assert_eq!(
        std::fs::read(&h5).unwrap(),
        before,
        "the first result is untouched"
    );
    let (code, stderr) = sphale_code(&[
        "run",
        case,
        "--out",
        out_s,
        "--quiet",
        "--overwrite",
        "--set",
        "time.end=0.01",
    ]);
    assert_eq!(code, Some(0), "{stderr}");
    let file = hdf5::File::open(&h5).unwrap();
    assert_eq!(
        file.group("output").unwrap().member_names().unwrap().len(),
        2
    );
}

/// A result open in another program (here this test, reading it through HDF5 as h5py or
/// ParaView would) is refused before anything is truncated.
#[test]
fn a_file_open_elsewhere_is_not_touched() {
    let (first, case, out) = run_text("open-elsewhere", GOOD, &[]);
    assert!(first.status.success());
    let h5 = out.join("tiny.h5");
    let before = std::fs::read(&h5).unwrap();
    let reader = hdf5::File::open(&h5).unwrap();
    let (code, stderr) = sphale_code(&[
        "run",
        case.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
        "--quiet",
        "--overwrite",
    ]);
    assert_eq!(code, Some(1), "{stderr}");
    assert!(stderr.contains("is open elsewhere"), "{stderr}");
    assert_eq!(
        reader
            .group("output")
            .unwrap()
            .member_names()
            .unwrap()
            .len(),
        3
    );
    drop(reader);
    assert_eq!(std::fs::read(&h5).unwrap(), before, "not a byte changed");
}

/// The case name becomes a file name inside `--out`; anything else is refused.
#[test]
fn names_that_are_not_plain_file_names_are_refused() {
    let outside = std::env::temp_dir().join(format!("sphale-outside-{}", std::process::id()));
    for name in [
        outside.display().to_string(),
        String::new(),
        ".hidden".to_string(),
        "a b".to_string(),
        "../escaped".to_string(), // last: its folder is checked below
    ] {
        assert_refused(
            "bad-name",
            GOOD,
            &["--set", &format!("name={name:?}")],
            &["key `name`"],
        );
    }
    assert!(!outside.with_extension("h5").exists());
    // `--out DIR/out` with name "../escaped" would have written DIR/escaped.h5 (scratch() is
    // not called again here: it would empty DIR).
    let last_dir =
        std::env::temp_dir().join(format!("sphale-cli-test-{}-bad-name", std::process::id()));
    assert!(last_dir.join("case.toml").exists());
    assert!(!last_dir.join("escaped.h5").exists() && !last_dir.join("out").exists());
}

/// Output schedules are generated as they are reached, and absurd ones are refused.
#[test]
fn output_schedules_are_bounded_and_lazy() {
    assert_refused(
        "many-outputs",
        GOOD,
        &["--set", "time.output_interval=1e-9"],
        &["time.output_interval", "at most 100000"],
    );
    assert_refused(
        "far-end",
        GOOD,
        &["--set", "time.end=1e30"],
        &["time.output_interval", "at most 100000"],
    );
    let dir = scratch("far-end-check");
    let case = dir.join("case.toml");
    std::fs::write(&case, GOOD).unwrap();
    let (code, stderr) = sphale_code(&[
        "check",
        case.to_str().unwrap(),
        "--set",
        "time.end=1e30",
        "--set",
        "time.output_interval=1e26",
    ]);
    assert_eq!(code, Some(0), "{stderr}");
}

/// Every pressure offset is checked like the other EOS parameters.
#[test]
fn eos_offsets_must_be_finite_and_bounded() {
    for value in ["nan", "inf", "-1e12"] {
        assert_refused(
            "eos-offset",
            GOOD,
            &["--set", &format!("eos.background_pressure={value}")],
            &["eos.background_pressure", "finite"],
        );
    }
}

/// Overlapping fluid blocks would fill the same place twice.
#[test]
fn overlapping_fluid_blocks_are_refused() {
    let text = GOOD.replace(
        "[[fluid]]\nmin = [0.0, 0.0]\nmax = [1.0, 1.0]",
        "[[fluid]]\nmin = [0.0, 0.0]\nmax = [1.0, 1.0]\n[[fluid]]\nmin = [0.5, 0.0]\nmax = [1.0, 1.0]",
    );
    assert!(text.contains("min = [0.5, 0.0]"));
    assert_refused(
        "overlap",
        &text,
        &[],
        &["fluid.1.min", "overlaps fluid block 0"],
    );
}

/// Fluid may not start inside a solid block or in a tank's closed walls.
#[test]
fn fluid_inside_walls_is_refused() {
    let open = ["--set", "domain.periodic=[false, false]"];
    let inside = format!("{GOOD}[[wall]]\ntype = \"block\"\nmin = [0.2, 0.2]\nmax = [0.5, 0.5]\n");
    assert_refused(
        "block-in-fluid",
        &inside,
        &open,
        &["wall.0.min", "overlaps fluid block 0"],
    );
    let small = format!("{GOOD}[[wall]]\ntype = \"tank\"\nmin = [0.0, 0.0]\nmax = [0.6, 1.0]\n");
    assert_refused(
        "fluid-through-tank",
        &small,
        &open,
        &["fluid.0.max", "closed sides", "axis 0"],
    );
    // Through an open side is fine: the tank holds the fluid below an open top.
    let dir = scratch("open-top");
    let case = dir.join("case.toml");
    let low = format!(
        "{GOOD}[[wall]]\ntype = \"tank\"\nmin = [0.0, 0.0]\nmax = [1.0, 0.6]\nopen = [\"y_max\"]\n"
    );
    std::fs::write(&case, low).unwrap();
    let (code, stderr) = sphale_code(&[
        "check",
        case.to_str().unwrap(),
        "--set",
        "domain.periodic=[false, false]",
        "--set",
        "domain.max=[1.5, 1.5]",
        "--set",
        "domain.min=[-0.5, -0.5]",
    ]);
    assert_eq!(code, Some(0), "{stderr}");
}

/// A case too large for the machine's memory is refused with the number, before any
/// particle is made.
#[test]
fn a_case_too_large_for_memory_is_refused() {
    assert_refused(
        "memory",
        GOOD,
        &["--set", "resolution.dx=1e-4"],
        &["resolution.dx", "GB", "coarsen"],
    );
}

/// Messages speak of the case file, not of the program's types or the command's plumbing.
#[test]
fn messages_name_tables_and_folders() {
    assert_refused(
        "table-type",
        GOOD,
        &["--set", "resolution=3"],
        &["expected a table"],
    );
    let (o, _, _) = run_text("table-type-2", GOOD, &["--set", "resolution=3"]);
    let stderr = String::from_utf8_lossy(&o.stderr);
    assert!(!stderr.contains("Spec"), "{stderr}");
    let dir = scratch("out-file");
    let case = dir.join("case.toml");
    std::fs::write(&case, GOOD).unwrap();
    let afile = dir.join("afile");
    std::fs::write(&afile, "x").unwrap();
    let (code, stderr) = sphale_code(&[
        "run",
        case.to_str().unwrap(),
        "--out",
        afile.to_str().unwrap(),
        "--quiet",
    ]);
    assert_eq!(code, Some(1), "{stderr}");
    assert!(stderr.contains("names a file, not a folder"), "{stderr}");
}

/// More threads than cores are capped, with a note, instead of slowing the run down.
#[test]
fn threads_beyond_the_cores_are_capped() {
    let (output, _, _) = run_text("threads", GOOD, &["--threads", "10000"]);
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert!(output.status.success(), "{stderr}");
    assert!(stderr.contains("--threads 10000 is more than"), "{stderr}");
}

/// `sphale resume` continues a run from its file's checkpoint, appending to it: a run to
/// t = 0.01 resumed to 0.02 gives the same file, output for output and bit for bit, as one run
/// to 0.02, monitor series included; a run already at its end says how to go further.
#[test]
fn a_resumed_run_is_bit_identical_to_the_whole_run() {
    let text = format!("{GOOD}[monitor]\nevery = 0.0025\npressure = [[0.25, 0.5]]\n");
    let (whole, _, whole_out) = run_text("resume-whole", &text, &["--threads", "2"]);
    assert!(whole.status.success());
    let (first, _, out) = run_text(
        "resume-part",
        &text,
        &["--threads", "2", "--set", "time.end=0.01"],
    );
    assert!(first.status.success());
    let h5 = out.join("tiny.h5");
    let (code, stderr) = sphale_code(&[
        "resume",
        h5.to_str().unwrap(),
        "--set",
        "time.end=0.02",
        "--threads",
        "2",
        "--quiet",
    ]);
    assert_eq!(code, Some(0), "{stderr}");
    assert!(stderr.contains("resumed at t = 1.0"), "{stderr}");
    let (a, b) = (
        hdf5::File::open(whole_out.join("tiny.h5")).unwrap(),
        hdf5::File::open(&h5).unwrap(),
    );
    let names = a.group("output").unwrap().member_names().unwrap();
    assert_eq!(names, b.group("output").unwrap().member_names().unwrap());
    assert_eq!(names.len(), 3);
    for name in &names {
        for field in ["x", "v", "rho", "p", "omega"] {
            let path = format!("output/{name}/{field}");
            let (x, y) = (
                read_f64(&a.group(".").unwrap(), &path),
                read_f64(&b.group(".").unwrap(), &path),
            );
            assert!(x == y, "{path} differs");
        }
    }
    for column in ["time", "mass", "energy", "momentum"] {
        let path = format!("diagnostics/{column}");
        assert!(
            read_f64(&a.group(".").unwrap(), &path) == read_f64(&b.group(".").unwrap(), &path),
            "{path}"
        );
    }
    let csv = |dir: &PathBuf| std::fs::read_to_string(dir.join("tiny.monitor.csv")).unwrap();
    assert_eq!(csv(&whole_out), csv(&out), "the monitor series");
    drop(b);
    let (code, stderr) = sphale_code(&["resume", h5.to_str().unwrap(), "--quiet"]);
    assert_eq!(code, Some(2), "{stderr}");
    assert!(stderr.contains("already reached time.end"), "{stderr}");
}

/// A run stopped between outputs (SIGTERM, SIGINT, SIGHUP) resumes from that state and ends as
/// the whole run does; periodic checkpoints (`--checkpoint-every`) change nothing in the numbers.
#[test]
fn a_run_stopped_between_outputs_resumes_bit_for_bit() {
    let long = GOOD
        .replace("end = 0.02", "end = 10.0")
        .replace("output_interval = 0.01", "output_interval = 5.0");
    let (whole, _, whole_out) = run_text("stop-whole", &long, &["--threads", "1"]);
    assert!(whole.status.success());
    // Ctrl-C, kill and a closed terminal each checkpoint the state they stop at.
    for signal in ["TERM", "INT", "HUP"] {
        let dir = scratch(&format!("stop-part-{signal}"));
        let case = dir.join("case.toml");
        std::fs::write(&case, &long).unwrap();
        let out = dir.join("out");
        let extra = ["--threads", "1", "--checkpoint-every", "1e-9"];
        let stopped = run_and_signal(&case, &out, &extra, signal, 200);
        let h5 = out.join("tiny.h5");
        let stderr = String::from_utf8_lossy(&stopped.stderr);
        // With a checkpoint every step the run takes about 2 s here; the signal comes at 0.2 s.
        assert_eq!(stopped.status.code(), Some(130), "{signal}: {stderr}");
        let (code, stderr) =
            sphale_code(&["resume", h5.to_str().unwrap(), "--quiet", "--threads", "1"]);
        assert_eq!(code, Some(0), "{signal}: {stderr}");
        let (a, b) = (
            hdf5::File::open(whole_out.join("tiny.h5")).unwrap(),
            hdf5::File::open(&h5).unwrap(),
        );
        let last = |f: &hdf5::File| {
            let names = f.group("output").unwrap().member_names().unwrap();
            f.group(&format!("output/{}", names.last().unwrap()))
                .unwrap()
        };
        let (ga, gb) = (last(&a), last(&b));
        let t = |g: &hdf5::Group| g.attr("time").unwrap().read_scalar::<f64>().unwrap();
        assert_eq!(t(&ga), 10.0);
        assert_eq!(t(&gb), 10.0, "{signal}");
        for field in ["x", "v", "rho", "omega"] {
            assert!(
                read_f64(&ga, field) == read_f64(&gb, field),
                "{signal}: {field} differs"
            );
        }
    }
}

/// Output piped into a reader that has gone (`sphale check … | head -0`, `sphale run … 2>&1 |
/// head -1`): a closed stream is nobody listening, not an internal error; the run goes on to
/// its complete file. (Before: println! panicked and the program exited with 70.)
#[test]
fn a_closed_pipe_is_not_an_error() {
    use std::process::Stdio;
    let dir = scratch("closed-pipe");
    let case = dir.join("case.toml");
    std::fs::write(&case, GOOD).unwrap();
    let out = dir.join("out");
    let closed = |args: &[&str]| {
        let mut child = Command::new(env!("CARGO_BIN_EXE_sphale"))
            .args(args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        drop(child.stdout.take());
        drop(child.stderr.take());
        child.wait().unwrap().code()
    };
    assert_eq!(closed(&["check", case.to_str().unwrap()]), Some(0));
    let code = closed(&[
        "run",
        case.to_str().unwrap(),
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, Some(0));
    let file = hdf5::File::open(out.join("tiny.h5")).unwrap();
    assert_eq!(
        file.group("output").unwrap().member_names().unwrap().len(),
        3
    );
}

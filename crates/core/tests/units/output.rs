use sphale_core::case::{AnySimulation, Case};
use sphale_core::io::output::{Existing, OutputFile, RunFile};
use std::path::PathBuf;

use crate::case::MINIMAL as CASE;

fn scratch(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("sphale-units-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir.join("case.h5")
}

/// Writes `n` outputs of `case` (a step apart) into `path` opened as `existing` says.
fn write(case: &Case, path: &std::path::Path, existing: Existing, n: usize) {
    let AnySimulation::D2(mut sim) = case.build(Some(1)).unwrap() else {
        panic!("a 2D case")
    };
    let mut file = OutputFile::create(path, &case.text, &case.name, 2, existing).unwrap();
    for _ in 0..n {
        sim.step(f64::INFINITY).unwrap();
        file.write(&sim, &sim.diagnostics()).unwrap();
    }
}

/// Appending keeps the outputs there and adds rows to every diagnostics dataset; another
/// case is refused; `Refuse` never touches an existing file.
#[test]
fn appending_keeps_what_is_there() {
    let case = Case::from_text(CASE, "units", None, &[]).unwrap();
    let path = scratch("append");
    write(&case, &path, Existing::Refuse, 2);
    write(&case, &path, Existing::Append, 3);
    let run = RunFile::open(&path).unwrap();
    assert_eq!(run.frames.len(), 5);
    let steps: Vec<u64> = run.frames.iter().map(|f| f.2).collect();
    assert_eq!(
        steps,
        [1, 2, 1, 2, 3],
        "the appended outputs follow the first ones"
    );
    for (name, values, width) in run.diagnostics().unwrap() {
        assert_eq!(values.len(), 5 * width, "diagnostics `{name}`");
    }
    let xdmf = std::fs::read_to_string(path.with_extension("xdmf")).unwrap();
    assert_eq!(xdmf.matches("<Grid Name=\"0000").count(), 5);
    assert!(xdmf.ends_with("</Xdmf>\n"));
    drop(run);
    let before = std::fs::read(&path).unwrap();
    let refused = OutputFile::create(&path, &case.text, &case.name, 2, Existing::Refuse);
    assert!(refused.is_err_and(|e| e.message.contains("--overwrite")));
    let other = Case::from_text(CASE, "units", None, &["resolution.dx=0.05".to_string()]).unwrap();
    let mixed = OutputFile::create(&path, &other.text, &other.name, 2, Existing::Append);
    assert!(mixed.is_err_and(|e| e.message.contains("another case")));
    assert_eq!(std::fs::read(&path).unwrap(), before);
}

/// Past 999 999 outputs the group names grow a seventh digit; they are read back in order
/// of their number, not of their name.
#[test]
fn outputs_past_a_million_stay_in_order() {
    let case = Case::from_text(CASE, "units", None, &[]).unwrap();
    let path = scratch("million");
    write(&case, &path, Existing::Refuse, 2);
    {
        let file = hdf5::File::open_rw(&path).unwrap();
        let output = file.group("output").unwrap();
        output.relink("000000", "999999").unwrap();
        output.relink("000001", "1000000").unwrap();
    }
    let run = RunFile::open(&path).unwrap();
    let names: Vec<&str> = run.frames.iter().map(|f| f.0.as_str()).collect();
    assert_eq!(names, ["999999", "1000000"]);
    assert!(run.frames[0].1 < run.frames[1].1);
}

/// The sidecar is appended in place; one deleted or edited during a run is written afresh
/// with every output, never patched blindly.
#[test]
fn a_lost_sidecar_is_written_again() {
    let case = Case::from_text(CASE, "units", None, &[]).unwrap();
    let path = scratch("sidecar");
    let xdmf = path.with_extension("xdmf");
    let AnySimulation::D2(mut sim) = case.build(Some(1)).unwrap() else {
        panic!("a 2D case")
    };
    let mut file = OutputFile::create(&path, &case.text, &case.name, 2, Existing::Refuse).unwrap();
    let grids = || {
        std::fs::read_to_string(&xdmf)
            .unwrap()
            .matches("<Grid Name=\"0000")
            .count()
    };
    for k in 1..=4 {
        sim.step(f64::INFINITY).unwrap();
        match k {
            2 => std::fs::remove_file(&xdmf).unwrap(),
            3 => std::fs::write(&xdmf, "edited by hand").unwrap(),
            _ => {}
        }
        file.write(&sim, &sim.diagnostics()).unwrap();
        assert_eq!(grids(), k, "after output {k}");
    }
    assert!(
        std::fs::read_to_string(&xdmf)
            .unwrap()
            .ends_with("</Xdmf>\n")
    );
}

/// The checkpoint's vector datasets are chunked by a fixed number of rows, whatever their
/// first write held: sized to it, `search_x` (empty before the first neighbour search) had
/// one-row chunks, and every later checkpoint of N particles cost HDF5 a selection per row
/// (0.8 GB and 15 s a write at a million particles).
#[test]
fn checkpoint_chunks_do_not_follow_the_first_write() {
    let case = Case::from_text(CASE, "units", None, &[]).unwrap();
    let path = scratch("chunks");
    let AnySimulation::D2(mut sim) = case.build(Some(1)).unwrap() else {
        panic!("a 2D case")
    };
    let mut file = OutputFile::create(&path, &case.text, &case.name, 2, Existing::Refuse).unwrap();
    file.write(&sim, &sim.diagnostics()).unwrap();
    sim.step(f64::INFINITY).unwrap();
    file.write(&sim, &sim.diagnostics()).unwrap();
    drop(file);
    let h5 = hdf5::File::open(&path).unwrap();
    for name in ["x", "v", "search_x"] {
        let ds = h5.dataset(&format!("checkpoint/{name}")).unwrap();
        assert_eq!(ds.shape(), [sim.particles.len(), 2], "{name}");
        assert_eq!(ds.chunk(), Some(vec![4096, 2]), "{name}");
    }
}

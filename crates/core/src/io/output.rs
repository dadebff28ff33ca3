//! HDF5 output (one file per run) with an XDMF sidecar for ParaView.
//!
//! Layout (documented in the README):
//! - root attributes `case_toml` (resolved case text), `case_name`, `dimension`, `version`;
//! - `/output/NNNNNN` per output time, attributes `time`, `step`, datasets `x` (N×d), `v` (N×d),
//!   `rho`, `p`, `omega`, `m`, `id`, `kind`, rows in ascending id; two-fluid runs add `y` (mass
//!   fraction of the first material) and `alpha` (its volume fraction);
//! - `/diagnostics/{time, step, mass, volume, momentum (n×d), kinetic_energy, energy, rho_min,
//!   rho_max, angular_momentum (n in 2D, n×3 in 3D), r_max, aspect_ratio}` (two-fluid runs:
//!   `first_fluid_mass` after `mass`), one row per output.
//!
//! The file is flushed after every output, so a run that stops early leaves every completed
//! output readable.

use crate::Vector;
use crate::case::{Case, CaseError};
use crate::io::diagnostics::Diagnostics;
use crate::particles::neighbours::LastSearch;
use crate::particles::{ParticleKind, Particles};
use crate::time::simulation::{Checkpoint, Simulation};
use hdf5::types::VarLenUnicode;
use ndarray::{Array1, Array2, ArrayView1};
use std::borrow::Cow;
use std::path::{Path, PathBuf};

/// An output file could not be written.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {message}")]
pub struct OutputError {
    /// The file concerned.
    pub path: String,
    /// What failed.
    pub message: String,
}

/// An open run file.
pub struct OutputFile {
    file: hdf5::File,
    path: PathBuf,
    dimension: usize,
    /// Outputs in the file so far (name, time, particles), for the XDMF sidecar.
    frames: Vec<(String, f64, usize)>,
    /// Whether the frames hold `y` and `alpha` (two fluids).
    mixture: bool,
}

/// What [`OutputFile::create`] does with a file already at the path.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Existing {
    /// Refuse: an earlier result is never replaced unless asked.
    Refuse,
    /// Replace it (`--overwrite`).
    Overwrite,
    /// Add the new outputs after its own (it must hold the same case).
    Append,
    /// Continue a run from its checkpoint: like `Append`, for the same case name and
    /// dimension; the case text (a later end time, say) replaces the recorded one.
    Resume,
}

/// Rows of the diagnostics datasets per HDF5 chunk (they grow by one row per output).
const DIAGNOSTICS_CHUNK: usize = 64;

/// The closing tags of the XDMF sidecar, which every output is inserted before.
const XDMF_FOOTER: &str = "  </Grid>\n </Domain>\n</Xdmf>\n";

fn output_error(path: &Path, message: impl std::fmt::Display) -> OutputError {
    OutputError {
        path: path.display().to_string(),
        message: message.to_string(),
    }
}

/// Fails, before anything is touched, if another program holds `path` open through HDF5 (a
/// run writing it, h5py or ParaView reading it): HDF5 locks the files it opens with `flock`,
/// and truncating a file first and finding the lock after would destroy the other's data.
fn ensure_not_open_elsewhere(path: &Path) -> Result<(), OutputError> {
    let file = match std::fs::OpenOptions::new().read(true).open(path) {
        Ok(f) => f,
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => return Ok(()),
        Err(e) => return Err(output_error(path, format!("cannot open it: {e}"))),
    };
    match file.try_lock() {
        Ok(()) => Ok(()),
        Err(std::fs::TryLockError::WouldBlock) => Err(output_error(
            path,
            "is open elsewhere (a run writing it, h5py, ParaView, or a file read with sphale.read and still referenced); close it there or choose another output path — the file was not touched",
        )),
        Err(std::fs::TryLockError::Error(e)) => {
            Err(output_error(path, format!("cannot lock it: {e}")))
        }
    }
}

impl OutputFile {
    /// Opens `path` for a run's outputs. A new file gets the root attributes; an existing one
    /// is refused, replaced or appended to as `existing` says, and never touched while another
    /// program has it open.
    pub fn create(
        path: &Path,
        case_text: &str,
        case_name: &str,
        dimension: usize,
        existing: Existing,
    ) -> Result<Self, OutputError> {
        let exists = path.exists();
        if exists {
            if path.is_dir() {
                return Err(output_error(path, "is a folder, not a file"));
            }
            if existing == Existing::Refuse {
                return Err(output_error(
                    path,
                    "already holds a result; pass --overwrite (Python: overwrite=True) to replace it, or choose another --out",
                ));
            }
            ensure_not_open_elsewhere(path)?;
            if matches!(existing, Existing::Append | Existing::Resume) {
                return Self::append(path, case_text, case_name, dimension, existing);
            }
        }
        let err = |e: hdf5::Error| output_error(path, e);
        let file = hdf5::File::create(path).map_err(err)?;
        let text = |s: &str| {
            s.parse::<VarLenUnicode>()
                .map_err(|e| output_error(path, e))
        };
        file.new_attr::<VarLenUnicode>()
            .create("case_toml")
            .map_err(err)?
            .write_scalar(&text(case_text)?)
            .map_err(err)?;
        file.new_attr::<VarLenUnicode>()
            .create("case_name")
            .map_err(err)?
            .write_scalar(&text(case_name)?)
            .map_err(err)?;
        file.new_attr::<VarLenUnicode>()
            .create("version")
            .map_err(err)?
            .write_scalar(&text(crate::VERSION)?)
            .map_err(err)?;
        file.new_attr::<u32>()
            .create("dimension")
            .map_err(err)?
            .write_scalar(&(dimension as u32))
            .map_err(err)?;
        file.create_group("output").map_err(err)?;
        file.create_group("diagnostics").map_err(err)?;
        let out = Self {
            file,
            path: path.to_path_buf(),
            dimension,
            frames: Vec::new(),
            mixture: false,
        };
        out.rewrite_xdmf()
            .map_err(|e| output_error(&out.xdmf_path(), e))?;
        Ok(out)
    }

    /// Reopens a run file to add outputs after its own; it must hold the same case.
    fn append(
        path: &Path,
        case_text: &str,
        case_name: &str,
        dimension: usize,
        existing: Existing,
    ) -> Result<Self, OutputError> {
        let index = RunFile::open(path)?;
        let same = match existing {
            Existing::Resume => index.case_name == case_name,
            _ => index.case_toml == case_text,
        };
        if !same || index.dimension != dimension {
            return Err(output_error(
                path,
                "holds a run of another case; choose another path, or pass overwrite=True to replace it",
            ));
        }
        let mixture = match index.frames.first() {
            Some(_) => index.frame(0)?.y.is_some(),
            None => false,
        };
        let frames: Vec<(String, f64, usize)> = (0..index.frames.len())
            .map(|k| Ok((index.frames[k].0.clone(), index.frames[k].1, index.len(k)?)))
            .collect::<Result<_, OutputError>>()?;
        drop(index);
        let file = hdf5::File::open_rw(path).map_err(|e| output_error(path, e))?;
        if existing == Existing::Resume {
            let text = case_text
                .parse::<VarLenUnicode>()
                .map_err(|e| output_error(path, e))?;
            file.attr("case_toml")
                .and_then(|a| a.write_scalar(&text))
                .map_err(|e| output_error(path, e))?;
        }
        let out = Self {
            file,
            path: path.to_path_buf(),
            dimension,
            frames,
            mixture,
        };
        out.rewrite_xdmf()
            .map_err(|e| output_error(&out.xdmf_path(), e))?;
        Ok(out)
    }

    /// Path of the HDF5 file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Path of the XDMF sidecar.
    pub fn xdmf_path(&self) -> PathBuf {
        self.path.with_extension("xdmf")
    }

    /// Writes the current state of `sim` as the next output, adds its row to the diagnostics,
    /// flushes, and adds the output to the XDMF sidecar.
    pub fn write<const D: usize>(
        &mut self,
        sim: &Simulation<D>,
        diagnostics: &Diagnostics<D>,
    ) -> Result<(), OutputError> {
        let frame = self
            .write_frame(sim, diagnostics)
            .map_err(|e| output_error(&self.path, e))?;
        // A sidecar moved, deleted or edited during the run is written afresh.
        self.append_xdmf(&frame)
            .or_else(|_| self.rewrite_xdmf())
            .map_err(|e| output_error(&self.xdmf_path(), e))
    }

    fn write_frame<const D: usize>(
        &mut self,
        sim: &Simulation<D>,
        d: &Diagnostics<D>,
    ) -> hdf5::Result<(String, f64, usize)> {
        let p = &sim.particles;
        let order = p.id_order();
        let n = order.len();
        // At least six digits; wider names sort after narrower ones (RunFile::open orders by
        // number, not by name).
        let name = format!("{:06}", self.frames.len());
        let group = self.file.group("output")?.create_group(&name)?;
        group
            .new_attr::<f64>()
            .create("time")?
            .write_scalar(&sim.time)?;
        group
            .new_attr::<u64>()
            .create("step")?
            .write_scalar(&sim.step)?;
        let vectors = |f: &dyn Fn(usize) -> nalgebra::SVector<f64, D>| {
            Array2::from_shape_fn((n, D), |(k, a)| f(order[k])[a])
        };
        let scalars = |f: &dyn Fn(usize) -> f64| Array1::from_iter(order.iter().map(|&i| f(i)));
        let pressure = sim.pressure();
        let write2 = |name: &str, data: Array2<f64>| {
            group
                .new_dataset_builder()
                .with_data(&data)
                .create(name)
                .map(|_| ())
        };
        let write1 = |name: &str, data: Array1<f64>| {
            group
                .new_dataset_builder()
                .with_data(&data)
                .create(name)
                .map(|_| ())
        };
        write2("x", vectors(&|i| p.x[i]))?;
        write2("v", vectors(&|i| p.v[i]))?;
        write1("rho", scalars(&|i| p.rho[i]))?;
        write1("p", scalars(&|i| pressure[i]))?;
        write1("omega", scalars(&|i| p.omega[i]))?;
        write1("m", scalars(&|i| p.mass(i)))?;
        self.mixture = sim.is_mixture();
        if self.mixture {
            let alpha = sim.volume_fraction();
            write1("y", scalars(&|i| p.y[i]))?;
            write1("alpha", scalars(&|i| alpha[i]))?;
        }
        let ids = Array1::from_iter(order.iter().map(|&i| p.id[i]));
        group.new_dataset_builder().with_data(&ids).create("id")?;
        let kinds = Array1::from_iter(order.iter().map(|&i| p.kind[i] as u8));
        group
            .new_dataset_builder()
            .with_data(&kinds)
            .create("kind")?;
        self.append_diagnostics(d)?;
        write_checkpoint(&self.file, &sim.checkpoint(), self.frames.len())?;
        self.frames.push((name.clone(), sim.time, n));
        self.file.flush()?;
        Ok((name, sim.time, n))
    }

    /// Adds one row to every diagnostics dataset (created resizable on the first output), so
    /// that an output costs the same at the millionth as at the first.
    fn append_diagnostics<const D: usize>(&self, d: &Diagnostics<D>) -> hdf5::Result<()> {
        let g = self.file.group("diagnostics")?;
        let row = self.frames.len();
        let mut columns = vec![("time", vec![d.time]), ("step", vec![d.step as f64])];
        columns.extend(d.columns());
        for (name, values) in columns {
            let width = values.len();
            let ds = if g.link_exists(name) {
                g.dataset(name)?
            } else if name == "step" {
                g.new_dataset::<u64>()
                    .chunk(DIAGNOSTICS_CHUNK)
                    .shape(0..)
                    .create(name)?
            } else if width == 1 {
                g.new_dataset::<f64>()
                    .chunk(DIAGNOSTICS_CHUNK)
                    .shape(0..)
                    .create(name)?
            } else {
                g.new_dataset::<f64>()
                    .chunk((DIAGNOSTICS_CHUNK, width))
                    .shape((0.., width))
                    .create(name)?
            };
            if name == "step" {
                ds.resize(row + 1)?;
                ds.write_slice(&[d.step], row..row + 1)?;
            } else if width == 1 {
                ds.resize(row + 1)?;
                ds.write_slice(&values, row..row + 1)?;
            } else {
                ds.resize((row + 1, width))?;
                let data = Array2::from_shape_vec((1, width), values).expect("one row");
                ds.write_slice(&data, (row..row + 1, ..))?;
            }
        }
        Ok(())
    }

    /// Replaces the checkpoint with the state of `sim` between outputs (a run's periodic
    /// safety copy): resuming from it continues towards the next output as the run would have.
    pub fn write_checkpoint<const D: usize>(
        &mut self,
        sim: &Simulation<D>,
    ) -> Result<(), OutputError> {
        let last = self.frames.len().saturating_sub(1);
        write_checkpoint(&self.file, &sim.checkpoint(), last)
            .and_then(|()| self.file.flush())
            .map_err(|e| output_error(&self.path, e))
    }

    /// The XDMF description of one output.
    fn xdmf_grid(&self, (name, time, n): &(String, f64, usize)) -> String {
        let h5 = self
            .path
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default();
        let d = self.dimension;
        let geometry = if d == 2 { "XY" } else { "XYZ" };
        let item = |field: &str, dims: &str, ty: &str, prec: usize| {
            format!(
                "<DataItem Dimensions=\"{dims}\" NumberType=\"{ty}\" Precision=\"{prec}\" Format=\"HDF\">{h5}:/output/{name}/{field}</DataItem>"
            )
        };
        let mut xml = format!(
            "   <Grid Name=\"{name}\" GridType=\"Uniform\">\n    <Time Value=\"{time:e}\"/>\n"
        );
        xml.push_str(&format!("    <Topology TopologyType=\"Polyvertex\" NumberOfElements=\"{n}\" NodesPerElement=\"1\"/>\n"));
        xml.push_str(&format!(
            "    <Geometry GeometryType=\"{geometry}\">{}</Geometry>\n",
            item("x", &format!("{n} {d}"), "Float", 8)
        ));
        xml.push_str(&format!(
            "    <Attribute Name=\"v\" AttributeType=\"Vector\" Center=\"Node\">{}</Attribute>\n",
            item("v", &format!("{n} {d}"), "Float", 8)
        ));
        let fractions: &[&str] = if self.mixture { &["y", "alpha"] } else { &[] };
        for field in ["rho", "p", "omega", "m"].iter().chain(fractions) {
            xml.push_str(&format!(
                "    <Attribute Name=\"{field}\" AttributeType=\"Scalar\" Center=\"Node\">{}</Attribute>\n",
                item(field, &n.to_string(), "Float", 8)
            ));
        }
        xml.push_str(&format!(
            "    <Attribute Name=\"id\" AttributeType=\"Scalar\" Center=\"Node\">{}</Attribute>\n",
            item("id", &n.to_string(), "UInt", 8)
        ));
        xml.push_str(&format!(
            "    <Attribute Name=\"kind\" AttributeType=\"Scalar\" Center=\"Node\">{}</Attribute>\n",
            item("kind", &n.to_string(), "UChar", 1)
        ));
        xml.push_str("   </Grid>\n");
        xml
    }

    /// Writes the whole sidecar (at creation and when appending to a file): written then
    /// renamed, so ParaView never sees half of it.
    fn rewrite_xdmf(&self) -> std::io::Result<()> {
        let mut xml = String::from(
            "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n",
        );
        for frame in &self.frames {
            xml.push_str(&self.xdmf_grid(frame));
        }
        xml.push_str(XDMF_FOOTER);
        let target = self.xdmf_path();
        let tmp = target.with_extension("xdmf.tmp");
        std::fs::write(&tmp, xml)?;
        std::fs::rename(tmp, target)
    }

    /// Adds one output to the sidecar in place, before its closing tags: rewriting it whole
    /// at every output would make a long run's outputs cost the square of their number. Fails
    /// (and touches nothing) unless the file ends with those tags.
    fn append_xdmf(&self, frame: &(String, f64, usize)) -> std::io::Result<()> {
        use std::io::{Read, Seek, SeekFrom, Write};
        let mut f = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .open(self.xdmf_path())?;
        let len = f.metadata()?.len();
        let not_ours = || std::io::Error::new(std::io::ErrorKind::InvalidData, "not our sidecar");
        let body = len
            .checked_sub(XDMF_FOOTER.len() as u64)
            .ok_or_else(not_ours)?;
        f.seek(SeekFrom::Start(body))?;
        let mut tail = Vec::new();
        f.read_to_end(&mut tail)?;
        if tail != XDMF_FOOTER.as_bytes() {
            return Err(not_ours());
        }
        f.seek(SeekFrom::Start(body))?;
        let mut tail = self.xdmf_grid(frame);
        tail.push_str(XDMF_FOOTER);
        f.write_all(tail.as_bytes())?;
        f.sync_data()
    }
}

/// Writes `/checkpoint`: the state of output `output` as [`Simulation::restore`] takes it.
/// Its datasets keep their size from output to output (the particle count is fixed) and are
/// overwritten in place, so the file does not grow by a copy per output; the search positions
/// (with ghosts, whose count varies) are a resizable dataset.
fn write_checkpoint<const D: usize>(
    file: &hdf5::File,
    c: &Checkpoint<'_, D>,
    output: usize,
) -> hdf5::Result<()> {
    let g = if file.link_exists("checkpoint") {
        file.group("checkpoint")?
    } else {
        file.create_group("checkpoint")?
    };
    let p = &c.particles;
    let n = p.len();
    let vectors = |v: &[Vector<D>]| Array2::from_shape_fn((v.len(), D), |(k, a)| v[k][a]);
    let put2 = |name: &str, data: Array2<f64>| -> hdf5::Result<()> {
        let rows = data.nrows();
        let ds = if g.link_exists(name) {
            g.dataset(name)?
        } else {
            // A fixed chunk, not one sized to the first write: `search_x` is empty at the
            // first checkpoint, and one-row chunks made every later write of a million rows
            // cost HDF5 a selection per row (0.8 GB at 0.22 M particles).
            g.new_dataset::<f64>()
                .chunk((CHECKPOINT_CHUNK, D))
                .shape((0.., D))
                .create(name)?
        };
        ds.resize((rows, D))?;
        ds.write(&data)
    };
    let put1 = |name: &str, data: ArrayView1<f64>| -> hdf5::Result<()> {
        if g.link_exists(name) {
            g.dataset(name)?.write(&data)
        } else {
            g.new_dataset_builder()
                .with_data(&data)
                .create(name)
                .map(|_| ())
        }
    };
    put2("x", vectors(&p.x))?;
    put2("v", vectors(&p.v))?;
    put1("rho", ArrayView1::from(&p.rho[..]))?;
    put1("omega", ArrayView1::from(&p.omega[..]))?;
    if !p.y.is_empty() {
        put1("y", ArrayView1::from(&p.y[..]))?;
    }
    let ids = ArrayView1::from(&p.id[..]);
    let kinds = Array1::from_iter(p.kind.iter().map(|&k| k as u8));
    if g.link_exists("id") {
        g.dataset("id")?.write(&ids)?;
        g.dataset("kind")?.write(&kinds)?;
    } else {
        g.new_dataset_builder().with_data(&ids).create("id")?;
        g.new_dataset_builder().with_data(&kinds).create("kind")?;
    }
    let search = c.search.as_ref();
    put2("search_x", vectors(search.map_or(&[][..], |s| &s.x)))?;
    let scalars = [
        ("time", c.time),
        ("dt_rho", c.dt_rho),
        ("search_radius", search.map_or(0.0, |s| s.radius)),
    ];
    let counters = [
        ("step", c.step),
        ("output", output as u64),
        ("particles", n as u64),
        ("wall_bounces", c.counters[0]),
        ("evaluations", c.counters[1]),
        ("pair_evaluations", c.counters[2]),
        ("search_fluid", search.map_or(0, |s| s.fluid as u64)),
        ("searches", search.map_or(0, |s| s.searches)),
    ];
    for (name, value) in scalars {
        match g.attr(name) {
            Ok(a) => a.write_scalar(&value)?,
            Err(_) => g.new_attr::<f64>().create(name)?.write_scalar(&value)?,
        }
    }
    for (name, value) in counters {
        match g.attr(name) {
            Ok(a) => a.write_scalar(&value)?,
            Err(_) => g.new_attr::<u64>().create(name)?.write_scalar(&value)?,
        }
    }
    Ok(())
}

/// Rows per chunk of the checkpoint's vector datasets.
const CHECKPOINT_CHUNK: usize = 4096;

/// One output time read back from a run file.
#[derive(Clone, Debug)]
pub struct Frame {
    /// Time.
    pub time: f64,
    /// Step.
    pub step: u64,
    /// Positions, N×d row-major.
    pub x: Vec<f64>,
    /// Velocities, N×d row-major.
    pub v: Vec<f64>,
    /// Densities.
    pub rho: Vec<f64>,
    /// Pressures.
    pub p: Vec<f64>,
    /// Volumes ω.
    pub omega: Vec<f64>,
    /// Masses ωρ.
    pub m: Vec<f64>,
    /// Particle ids.
    pub id: Vec<u64>,
    /// Particle kinds.
    pub kind: Vec<u8>,
    /// Mass fractions Y of the first material (two-fluid runs only).
    pub y: Option<Vec<f64>>,
    /// Volume fractions α of the first material (two-fluid runs only).
    pub alpha: Option<Vec<f64>>,
}

/// A run file opened for reading (files written by [`OutputFile`], from the CLI or Python).
pub struct RunFile {
    file: hdf5::File,
    path: PathBuf,
    /// The resolved case text.
    pub case_toml: String,
    /// The case name.
    pub case_name: String,
    /// 2 or 3.
    pub dimension: usize,
    /// Output group names with their times and steps, in order.
    pub frames: Vec<(String, f64, u64)>,
}

impl RunFile {
    /// Opens `path` and reads its index.
    pub fn open(path: &Path) -> Result<Self, OutputError> {
        let err = |e: hdf5::Error| OutputError {
            path: path.display().to_string(),
            message: format!("not a sphale run file: {e}"),
        };
        // HDF5 refuses a file another process is writing (it holds a lock on it); say so
        // rather than call it no run file. In this process (Simulation.write) it is shared.
        let file = hdf5::File::open(path).map_err(|e| {
            let probe = std::fs::File::open(path).map_err(|e| output_error(path, e));
            match probe.map(|f| f.try_lock_shared()) {
                Ok(Err(std::fs::TryLockError::WouldBlock)) => output_error(
                    path,
                    "is being written by another program (a run still going?); read it once that has finished, or read a copy",
                ),
                Err(missing) => missing,
                _ => err(e),
            }
        })?;
        let text = |name: &str| -> Result<String, OutputError> {
            let v: VarLenUnicode = file.attr(name).map_err(err)?.read_scalar().map_err(err)?;
            Ok(v.as_str().to_string())
        };
        let case_toml = text("case_toml")?;
        let case_name = text("case_name")?;
        let dimension = file
            .attr("dimension")
            .map_err(err)?
            .read_scalar::<u32>()
            .map_err(err)? as usize;
        let output = file.group("output").map_err(err)?;
        let mut frames = Vec::new();
        for name in output.member_names().map_err(err)? {
            let g = output.group(&name).map_err(err)?;
            let time = g
                .attr("time")
                .map_err(err)?
                .read_scalar::<f64>()
                .map_err(err)?;
            let step = g
                .attr("step")
                .map_err(err)?
                .read_scalar::<u64>()
                .map_err(err)?;
            frames.push((name, time, step));
        }
        // By number: past 999 999 outputs the names grow a digit and sort out of order.
        frames.sort_by_key(|(name, _, _)| (name.len(), name.clone()));
        Ok(Self {
            file,
            path: path.to_path_buf(),
            case_toml,
            case_name,
            dimension,
            frames,
        })
    }

    fn read<T: hdf5::H5Type>(&self, g: &hdf5::Group, name: &str) -> Result<Vec<T>, OutputError> {
        g.dataset(name)
            .and_then(|d| d.read_raw::<T>())
            .map_err(|e| self.error(e))
    }

    fn error(&self, e: hdf5::Error) -> OutputError {
        OutputError {
            path: self.path.display().to_string(),
            message: e.to_string(),
        }
    }

    /// The checkpoint of the run's last output (see [`Simulation::restore`]), or an error
    /// saying the file has none (files written before checkpoints existed).
    pub fn checkpoint<const D: usize>(&self) -> Result<Checkpoint<'static, D>, OutputError> {
        if D != self.dimension {
            return Err(output_error(
                &self.path,
                format!("holds a {}D run", self.dimension),
            ));
        }
        let g = self.file.group("checkpoint").map_err(|_| {
            output_error(
                &self.path,
                "holds no checkpoint (it was written by an older sphale); it cannot be resumed",
            )
        })?;
        let e = |e: hdf5::Error| self.error(e);
        let f64s = |n: &str| self.read::<f64>(&g, n);
        let vectors = |n: &str| -> Result<Vec<Vector<D>>, OutputError> {
            Ok(f64s(n)?
                .chunks_exact(D)
                .map(Vector::<D>::from_column_slice)
                .collect())
        };
        let float = |n: &str| g.attr(n).and_then(|a| a.read_scalar::<f64>()).map_err(e);
        let count = |n: &str| g.attr(n).and_then(|a| a.read_scalar::<u64>()).map_err(e);
        let kinds = self.read::<u8>(&g, "kind")?;
        let particles = Particles {
            x: vectors("x")?,
            v: vectors("v")?,
            rho: f64s("rho")?,
            omega: f64s("omega")?,
            id: self.read::<u64>(&g, "id")?,
            kind: kinds
                .iter()
                .map(|&k| {
                    if k == 0 {
                        ParticleKind::Fluid
                    } else {
                        ParticleKind::Wall
                    }
                })
                .collect(),
            y: if g.link_exists("y") {
                f64s("y")?
            } else {
                Vec::new()
            },
        };
        let search_x = vectors("search_x")?;
        let search = (!search_x.is_empty()).then(|| -> Result<_, OutputError> {
            Ok(LastSearch {
                x: Cow::Owned(search_x),
                radius: float("search_radius")?,
                fluid: count("search_fluid")? as usize,
                searches: count("searches")?,
            })
        });
        Ok(Checkpoint {
            particles: Cow::Owned(particles),
            time: float("time")?,
            step: count("step")?,
            dt_rho: float("dt_rho")?,
            counters: [
                count("wall_bounces")?,
                count("evaluations")?,
                count("pair_evaluations")?,
            ],
            search: search.transpose()?,
        })
    }

    /// Path of the file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The case the run was made from, with `overrides` applied like `--set` (a later
    /// `time.end` to resume it further); errors name this file.
    pub fn recorded_case(&self, overrides: &[String]) -> Result<Case, CaseError> {
        let source = format!("{} (the case recorded in it)", self.path.display());
        Case::from_text(
            &self.case_toml,
            &source,
            Some(self.case_name.clone()),
            overrides,
        )
    }

    /// Number of particles in output `k`.
    pub fn len(&self, k: usize) -> Result<usize, OutputError> {
        let name = &self.frame_name(k)?;
        let ds = self
            .file
            .dataset(&format!("output/{name}/rho"))
            .map_err(|e| self.error(e))?;
        Ok(ds.size())
    }

    fn frame_name(&self, k: usize) -> Result<String, OutputError> {
        self.frames
            .get(k)
            .map(|f| f.0.clone())
            .ok_or_else(|| OutputError {
                path: self.path.display().to_string(),
                message: format!(
                    "output {k} does not exist; the file has {}",
                    self.frames.len()
                ),
            })
    }

    /// Reads output `k` (0-based).
    pub fn frame(&self, k: usize) -> Result<Frame, OutputError> {
        let (name, time, step) = self.frames.get(k).cloned().ok_or_else(|| OutputError {
            path: self.path.display().to_string(),
            message: format!(
                "output {k} does not exist; the file has {}",
                self.frames.len()
            ),
        })?;
        let g = self
            .file
            .group(&format!("output/{name}"))
            .map_err(|e| self.error(e))?;
        let f64s = |n: &str| self.read::<f64>(&g, n);
        Ok(Frame {
            time,
            step,
            x: f64s("x")?,
            v: f64s("v")?,
            rho: f64s("rho")?,
            p: f64s("p")?,
            omega: f64s("omega")?,
            m: f64s("m")?,
            id: self.read::<u64>(&g, "id")?,
            kind: self.read::<u8>(&g, "kind")?,
            y: g.link_exists("y").then(|| f64s("y")).transpose()?,
            alpha: g.link_exists("alpha").then(|| f64s("alpha")).transpose()?,
        })
    }

    /// The diagnostics table: (column name, values row-major, columns per row).
    pub fn diagnostics(&self) -> Result<Vec<(String, Vec<f64>, usize)>, OutputError> {
        let g = self.file.group("diagnostics").map_err(|e| self.error(e))?;
        let mut out = Vec::new();
        for name in g.member_names().map_err(|e| self.error(e))? {
            let ds = g.dataset(&name).map_err(|e| self.error(e))?;
            let shape = ds.shape();
            let values = if name == "step" {
                ds.read_raw::<u64>()
                    .map_err(|e| self.error(e))?
                    .into_iter()
                    .map(|s| s as f64)
                    .collect()
            } else {
                ds.read_raw::<f64>().map_err(|e| self.error(e))?
            };
            out.push((name, values, shape.get(1).copied().unwrap_or(1)));
        }
        Ok(out)
    }
}

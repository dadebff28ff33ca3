//! HDF5 output (one file per run) with an XDMF sidecar for ParaView.
//!
//! Layout (documented in the README):
//! - root attributes `case_toml` (resolved case text), `case_name`, `dimension`, `version`;
//! - `/output/NNNNNN` per output time, attributes `time`, `step`, datasets `x` (N×d), `v` (N×d),
//!   `rho`, `p`, `omega`, `m`, `id`, `kind`, rows in ascending id; two-fluid runs add `y` (mass
//!   fraction of the first material) and `alpha` (its volume fraction);
//! - `/diagnostics/{time, step, mass, momentum (n×d), kinetic_energy, energy, rho_min, rho_max,
//!   angular_momentum (n in 2D, n×3 in 3D), r_max, aspect_ratio}` (two-fluid runs:
//!   `first_fluid_mass` after `mass`), one row per output.
//!
//! The file is flushed after every output, so a run that stops early leaves every completed
//! output readable.

use crate::io::diagnostics::Diagnostics;
use crate::time::simulation::Simulation;
use hdf5::types::VarLenUnicode;
use ndarray::{Array1, Array2};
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

/// One row of the diagnostics table.
#[derive(Clone, Debug)]
struct Row {
    time: f64,
    step: u64,
    columns: Vec<(&'static str, Vec<f64>)>,
}

/// An open run file.
pub struct OutputFile {
    file: hdf5::File,
    path: PathBuf,
    dimension: usize,
    frames: Vec<(String, f64, usize)>,
    rows: Vec<Row>,
    /// Whether the frames hold `y` and `alpha` (two fluids).
    mixture: bool,
}

impl OutputFile {
    /// Creates (truncates) `path` and writes the root attributes.
    pub fn create(
        path: &Path,
        case_text: &str,
        case_name: &str,
        dimension: usize,
    ) -> Result<Self, OutputError> {
        let err = |e: hdf5::Error| OutputError {
            path: path.display().to_string(),
            message: e.to_string(),
        };
        let file = hdf5::File::create(path).map_err(err)?;
        let text = |s: &str| {
            s.parse::<VarLenUnicode>().map_err(|e| OutputError {
                path: path.display().to_string(),
                message: e.to_string(),
            })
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
        Ok(Self {
            file,
            path: path.to_path_buf(),
            dimension,
            frames: Vec::new(),
            rows: Vec::new(),
            mixture: false,
        })
    }

    /// Path of the HDF5 file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Path of the XDMF sidecar.
    pub fn xdmf_path(&self) -> PathBuf {
        self.path.with_extension("xdmf")
    }

    /// Writes the current state of `sim` as the next output, then the diagnostics table, then
    /// flushes and rewrites the XDMF sidecar.
    pub fn write<const D: usize>(
        &mut self,
        sim: &Simulation<D>,
        diagnostics: &Diagnostics<D>,
    ) -> Result<(), OutputError> {
        self.write_frame(sim, diagnostics)
            .map_err(|e| OutputError {
                path: self.path.display().to_string(),
                message: e.to_string(),
            })?;
        self.write_xdmf().map_err(|e| OutputError {
            path: self.xdmf_path().display().to_string(),
            message: e.to_string(),
        })
    }

    fn write_frame<const D: usize>(
        &mut self,
        sim: &Simulation<D>,
        d: &Diagnostics<D>,
    ) -> hdf5::Result<()> {
        let p = &sim.particles;
        let order = p.id_order();
        let n = order.len();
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
        self.frames.push((name, sim.time, n));
        self.rows.push(Row {
            time: d.time,
            step: d.step,
            columns: d.columns(),
        });
        self.write_diagnostics()?;
        self.file.flush()
    }

    fn write_diagnostics(&self) -> hdf5::Result<()> {
        let g = self.file.group("diagnostics")?;
        let replace = |name: &str| -> hdf5::Result<()> {
            if g.link_exists(name) {
                g.unlink(name)?;
            }
            Ok(())
        };
        let n = self.rows.len();
        replace("time")?;
        let times = Array1::from_iter(self.rows.iter().map(|r| r.time));
        g.new_dataset_builder().with_data(&times).create("time")?;
        replace("step")?;
        let steps = Array1::from_iter(self.rows.iter().map(|r| r.step));
        g.new_dataset_builder().with_data(&steps).create("step")?;
        let Some(first) = self.rows.first() else {
            return Ok(());
        };
        for (c, (name, values)) in first.columns.iter().enumerate() {
            replace(name)?;
            if values.len() == 1 {
                let data = Array1::from_iter(self.rows.iter().map(|r| r.columns[c].1[0]));
                g.new_dataset_builder().with_data(&data).create(*name)?;
            } else {
                let data =
                    Array2::from_shape_fn((n, values.len()), |(k, a)| self.rows[k].columns[c].1[a]);
                g.new_dataset_builder().with_data(&data).create(*name)?;
            }
        }
        Ok(())
    }

    fn write_xdmf(&self) -> std::io::Result<()> {
        let h5 = self
            .path
            .file_name()
            .map(|f| f.to_string_lossy().into_owned())
            .unwrap_or_default();
        let d = self.dimension;
        let geometry = if d == 2 { "XY" } else { "XYZ" };
        let mut xml = String::from(
            "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n  <Grid Name=\"particles\" GridType=\"Collection\" CollectionType=\"Temporal\">\n",
        );
        for (name, time, n) in &self.frames {
            let item = |field: &str, dims: &str, ty: &str, prec: usize| {
                format!(
                    "<DataItem Dimensions=\"{dims}\" NumberType=\"{ty}\" Precision=\"{prec}\" Format=\"HDF\">{h5}:/output/{name}/{field}</DataItem>"
                )
            };
            xml.push_str(&format!(
                "   <Grid Name=\"{name}\" GridType=\"Uniform\">\n    <Time Value=\"{time:e}\"/>\n"
            ));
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
        }
        xml.push_str("  </Grid>\n </Domain>\n</Xdmf>\n");
        // Write then rename, so ParaView never sees a half-written sidecar.
        let target = self.xdmf_path();
        let tmp = target.with_extension("xdmf.tmp");
        std::fs::write(&tmp, xml)?;
        std::fs::rename(tmp, target)
    }
}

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
        let file = hdf5::File::open(path).map_err(err)?;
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
        Ok(Self {
            file,
            path: path.to_path_buf(),
            case_toml,
            case_name,
            dimension,
            frames,
        })
    }

    fn error(&self, e: hdf5::Error) -> OutputError {
        OutputError {
            path: self.path.display().to_string(),
            message: e.to_string(),
        }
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
        let f64s = |n: &str| {
            g.dataset(n)
                .and_then(|d| d.read_raw::<f64>())
                .map_err(|e| self.error(e))
        };
        Ok(Frame {
            time,
            step,
            x: f64s("x")?,
            v: f64s("v")?,
            rho: f64s("rho")?,
            p: f64s("p")?,
            omega: f64s("omega")?,
            m: f64s("m")?,
            id: g
                .dataset("id")
                .and_then(|d| d.read_raw::<u64>())
                .map_err(|e| self.error(e))?,
            kind: g
                .dataset("kind")
                .and_then(|d| d.read_raw::<u8>())
                .map_err(|e| self.error(e))?,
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

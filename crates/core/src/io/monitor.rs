//! Time series written while a run goes: the diagnostics, the probe and wall-sensor pressures
//! of the case's `[monitor]` table, one CSV row per sample time.
//!
//! Rows are taken at the end of the first step at or past each sample time rather than by
//! shortening steps, so switching monitoring on never changes the solution. Each row is
//! flushed, so a run that stops early keeps every row written.

use crate::Vector;
use crate::case::spec::{Direction, MonitorSpec};
use crate::time::simulation::Simulation;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// A monitor file could not be written.
#[derive(Debug, thiserror::Error)]
#[error("{path}: {source}")]
pub struct MonitorError {
    /// The file concerned.
    pub path: String,
    /// What failed.
    pub source: std::io::Error,
}

/// An open monitor series.
pub struct Monitor<const D: usize> {
    out: BufWriter<File>,
    path: PathBuf,
    every: f64,
    next: f64,
    points: Vec<Vector<D>>,
    sensors: Vec<Vector<D>>,
    sensor_radius: f64,
    front: Option<Direction>,
    heights: Vec<Vec<f64>>,
}

impl<const D: usize> Monitor<D> {
    /// Creates (truncates) `path`, writes the header and the row of the current state.
    pub fn create(
        path: &Path,
        spec: &MonitorSpec,
        sim: &Simulation<D>,
    ) -> Result<Self, MonitorError> {
        Self::open(path, spec, sim, false)
    }

    /// Continues the series of a resumed run in `path`: rows are appended from the first
    /// sample time after the simulation's (the times the uninterrupted run would have had).
    pub fn resume(
        path: &Path,
        spec: &MonitorSpec,
        sim: &Simulation<D>,
    ) -> Result<Self, MonitorError> {
        Self::open(path, spec, sim, true)
    }

    fn open(
        path: &Path,
        spec: &MonitorSpec,
        sim: &Simulation<D>,
        resume: bool,
    ) -> Result<Self, MonitorError> {
        let err = |source| MonitorError {
            path: path.display().to_string(),
            source,
        };
        let file = if resume {
            File::options().append(true).open(path)
        } else {
            File::create(path)
        };
        let out = BufWriter::new(file.map_err(err)?);
        // Sample times are accumulated from 0 as in the run being continued.
        let mut next = 0.0;
        while resume && next <= sim.time + 1e-9 * spec.every {
            next += spec.every;
        }
        let mut monitor = Self {
            out,
            path: path.to_path_buf(),
            every: spec.every,
            next: if resume { next } else { sim.time },
            points: spec
                .pressure
                .iter()
                .map(|p| Vector::<D>::from_column_slice(p))
                .collect(),
            sensors: spec
                .wall_pressure
                .iter()
                .map(|p| Vector::<D>::from_column_slice(p))
                .collect(),
            sensor_radius: spec.sensor_radius.unwrap_or(2.0 * sim.smoothing_length()),
            front: spec.front,
            heights: spec.height.clone(),
        };
        if !resume {
            monitor.header(sim).map_err(err)?;
            monitor.sample(sim)?;
        }
        Ok(monitor)
    }

    /// Path of the CSV file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    fn header(&mut self, sim: &Simulation<D>) -> std::io::Result<()> {
        let axes = ["x", "y", "z"];
        let mut names = vec!["time".to_string(), "step".to_string()];
        for (name, values) in sim.diagnostics().columns() {
            match values.len() {
                1 => names.push(name.to_string()),
                n => names.extend(axes[..n].iter().map(|a| format!("{name}_{a}"))),
            }
        }
        names.extend((0..self.points.len()).map(|k| format!("p_{k}")));
        names.extend((0..self.sensors.len()).map(|k| format!("wall_p_{k}")));
        names.extend(self.front.map(|f| format!("front_{}", f.label())));
        names.extend((0..self.heights.len()).map(|k| format!("height_{k}")));
        writeln!(self.out, "{}", names.join(","))
    }

    /// Writes a row if the simulation has reached the next sample time.
    pub fn sample(&mut self, sim: &Simulation<D>) -> Result<(), MonitorError> {
        // A relative tolerance so that a step landing a rounding error short of the sample
        // time (e.g. at an output time equal to it) still counts.
        if sim.time < self.next - 1e-9 * self.every {
            return Ok(());
        }
        while self.next <= sim.time + 1e-9 * self.every {
            self.next += self.every;
        }
        self.row(sim).map_err(|source| MonitorError {
            path: self.path.display().to_string(),
            source,
        })
    }

    fn row(&mut self, sim: &Simulation<D>) -> std::io::Result<()> {
        let d = sim.diagnostics();
        let mut row = vec![format!("{:e}", d.time), d.step.to_string()];
        for (_, values) in d.columns() {
            row.extend(values.iter().map(|v| format!("{v:e}")));
        }
        row.extend(
            sim.probe_pressure(&self.points)
                .iter()
                .map(|v| format!("{v:e}")),
        );
        row.extend(
            sim.wall_pressure(&self.sensors, self.sensor_radius)
                .iter()
                .map(|v| format!("{v:e}")),
        );
        row.extend(
            self.front
                .map(|f| format!("{:e}", sim.front(f.axis(), f.sign()))),
        );
        row.extend(
            self.heights
                .iter()
                .map(|x| format!("{:e}", sim.surface_height(x))),
        );
        writeln!(self.out, "{}", row.join(","))?;
        self.out.flush()
    }
}

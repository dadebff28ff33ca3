//! `sphale.Case`: a validated case from a TOML file or a dict, with optional particle arrays.

use crate::convert::{float_array, overrides, to_toml};
use crate::{CaseError, case_error, guard};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sphale_core::case::{Case, ParticleInput};
use std::path::PathBuf;

/// A validated case: parameters, resolved TOML text and optional particle arrays.
#[pyclass(name = "Case", module = "sphale", from_py_object)]
#[derive(Clone)]
pub(crate) struct PyCase {
    pub(crate) inner: Case,
}

#[pymethods]
impl PyCase {
    /// Reads a TOML case file; `overrides` maps dotted keys to values, like `--set`.
    #[staticmethod]
    #[pyo3(signature = (path, overrides=None))]
    fn from_toml(path: PathBuf, overrides: Option<&Bound<'_, PyDict>>) -> PyResult<Self> {
        let o = self::overrides(overrides)?;
        guard(|| {
            Case::from_file(&path, &o)
                .map(|inner| Self { inner })
                .map_err(case_error)
        })
    }

    /// Builds a case from a dict with the layout of a TOML case file.
    #[staticmethod]
    #[pyo3(signature = (d, overrides=None, name=None))]
    fn from_dict(
        d: &Bound<'_, PyDict>,
        overrides: Option<&Bound<'_, PyDict>>,
        name: Option<String>,
    ) -> PyResult<Self> {
        let text = match to_toml(d.as_any())? {
            toml::Value::Table(t) => {
                toml::to_string(&t).map_err(|e| CaseError::new_err(e.to_string()))?
            }
            _ => unreachable!("a dict converts to a table"),
        };
        let o = self::overrides(overrides)?;
        guard(|| {
            Case::from_text(&text, "<dict>", name, &o)
                .map(|inner| Self { inner })
                .map_err(case_error)
        })
    }

    /// The resolved case as TOML text (what output files store).
    fn to_toml(&self) -> String {
        self.inner.text.clone()
    }

    /// A copy of this case with particles from arrays: `positions` (N, d), and optionally
    /// `velocity` (N, d), `density` or `pressure` (N,), `volume` (N,). They are added to the
    /// case's `[[fluid]]` blocks (a case may have none).
    #[pyo3(signature = (positions, velocity=None, density=None, pressure=None, volume=None))]
    fn with_particles(
        &self,
        py: Python<'_>,
        positions: &Bound<'_, PyAny>,
        velocity: Option<&Bound<'_, PyAny>>,
        density: Option<&Bound<'_, PyAny>>,
        pressure: Option<&Bound<'_, PyAny>>,
        volume: Option<&Bound<'_, PyAny>>,
    ) -> PyResult<Self> {
        let d = self.inner.spec.dimension;
        let field = |obj: Option<&Bound<'_, PyAny>>,
                     name: &str,
                     cols: usize|
         -> PyResult<Option<Vec<f64>>> {
            obj.map(|o| {
                let (values, shape) = float_array(py, o, name)?;
                let ok = if cols == 1 {
                    shape.len() == 1
                } else {
                    shape.len() == 2 && shape[1] == cols
                };
                if !ok {
                    let want = if cols == 1 {
                        "(N,)".to_string()
                    } else {
                        format!("(N, {cols})")
                    };
                    return Err(CaseError::new_err(format!(
                        "{}: `{name}` must have shape {want}, got {shape:?}",
                        self.inner.source
                    )));
                }
                Ok(values)
            })
            .transpose()
        };
        let input = ParticleInput {
            positions: field(Some(positions), "positions", d)?.unwrap_or_default(),
            velocity: field(velocity, "velocity", d)?,
            density: field(density, "density", 1)?,
            pressure: field(pressure, "pressure", 1)?,
            volume: field(volume, "volume", 1)?,
        };
        guard(|| {
            self.inner
                .clone()
                .with_particles(input)
                .map(|inner| Self { inner })
                .map_err(case_error)
        })
    }

    /// Case name.
    #[getter]
    fn name(&self) -> String {
        self.inner.name.clone()
    }

    /// 2 or 3.
    #[getter]
    fn dimension(&self) -> usize {
        self.inner.spec.dimension
    }

    /// End time `time.end`.
    #[getter]
    fn end_time(&self) -> f64 {
        self.inner.spec.time.end
    }

    /// Output times of the CLI (0, every `time.output_interval`, end).
    #[getter]
    fn output_times(&self) -> Vec<f64> {
        self.inner.output_times().collect()
    }

    fn __repr__(&self) -> String {
        format!(
            "<sphale.Case '{}' ({}D) from {}>",
            self.inner.name, self.inner.spec.dimension, self.inner.source
        )
    }
}

//! `sphale.Results` and `sphale.read`: a run file read back as numpy arrays.

use crate::case::PyCase;
use crate::{case_error, guard, io_error};
use numpy::{PyArray1, PyArrayMethods};
use pyo3::exceptions::PyIndexError;
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sphale_core::case::Case;
use sphale_core::io::output::RunFile;
use std::path::PathBuf;

/// A run file read back: the case, the output times and each output's fields.
#[pyclass(name = "Results", module = "sphale")]
pub(crate) struct PyResults {
    file: RunFile,
}

#[pymethods]
impl PyResults {
    /// Number of outputs.
    fn __len__(&self) -> usize {
        self.file.frames.len()
    }

    /// Output times.
    #[getter]
    fn times<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        PyArray1::from_vec(py, self.file.frames.iter().map(|f| f.1).collect())
    }

    /// Steps of each output.
    #[getter]
    fn steps<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<u64>> {
        PyArray1::from_vec(py, self.file.frames.iter().map(|f| f.2).collect())
    }

    /// The case that produced the file.
    #[getter]
    fn case(&self) -> PyResult<PyCase> {
        Case::from_text(
            &self.file.case_toml,
            "<run file>",
            Some(self.file.case_name.clone()),
            &[],
        )
        .map(|inner| PyCase { inner })
        .map_err(case_error)
    }

    /// The case text stored in the file.
    #[getter]
    fn case_toml(&self) -> String {
        self.file.case_toml.clone()
    }

    /// Output `k` (negative counts from the end) as a dict of numpy arrays: time, step, x,
    /// v, rho, p, omega, m, id, kind (two-fluid runs: also y and alpha).
    fn __getitem__<'py>(&self, py: Python<'py>, k: isize) -> PyResult<Bound<'py, PyDict>> {
        let n = self.file.frames.len() as isize;
        let index = if k < 0 { k + n } else { k };
        if index < 0 || index >= n {
            return Err(PyIndexError::new_err(format!(
                "output {k} out of range for {n} outputs"
            )));
        }
        let f = guard(|| self.file.frame(index as usize).map_err(io_error))?;
        let d = self.file.dimension;
        let count = f.rho.len();
        let out = PyDict::new(py);
        out.set_item("time", f.time)?;
        out.set_item("step", f.step)?;
        out.set_item("x", PyArray1::from_vec(py, f.x).reshape([count, d])?)?;
        out.set_item("v", PyArray1::from_vec(py, f.v).reshape([count, d])?)?;
        out.set_item("rho", PyArray1::from_vec(py, f.rho))?;
        out.set_item("p", PyArray1::from_vec(py, f.p))?;
        out.set_item("omega", PyArray1::from_vec(py, f.omega))?;
        out.set_item("m", PyArray1::from_vec(py, f.m))?;
        out.set_item("id", PyArray1::from_vec(py, f.id))?;
        out.set_item("kind", PyArray1::from_vec(py, f.kind))?;
        if let (Some(y), Some(alpha)) = (f.y, f.alpha) {
            out.set_item("y", PyArray1::from_vec(py, y))?;
            out.set_item("alpha", PyArray1::from_vec(py, alpha))?;
        }
        Ok(out)
    }

    /// The diagnostics table as a dict of numpy arrays (momentum is (n, d)).
    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        let out = PyDict::new(py);
        for (name, values, cols) in guard(|| self.file.diagnostics().map_err(io_error))? {
            let rows = values.len() / cols.max(1);
            let arr = PyArray1::from_vec(py, values);
            if cols > 1 {
                out.set_item(name, arr.reshape([rows, cols])?)?;
            } else {
                out.set_item(name, arr)?;
            }
        }
        Ok(out)
    }

    fn __repr__(&self) -> String {
        format!(
            "<sphale.Results '{}': {} outputs>",
            self.file.case_name,
            self.file.frames.len()
        )
    }
}

/// Opens a run file written by `sphale run` or `Simulation.write`.
#[pyfunction]
pub(crate) fn read(path: PathBuf) -> PyResult<PyResults> {
    guard(|| {
        RunFile::open(&path)
            .map(|file| PyResults { file })
            .map_err(io_error)
    })
}

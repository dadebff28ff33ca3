//! Python bindings: the same engine as the `sphale` program, with numpy arrays in and out.
//!
//! Arrays returned to Python are copies in ascending particle id (the engine re-sorts particles
//! by cell), so they stay valid after the simulation moves on or is dropped.
//!
//! One file per Python class: [`case`] (`Case`), [`simulation`] (`Simulation`), [`results`]
//! (`Results`, `read`); [`reference`] (exact solutions for error measures); [`convert`] turns Python values into the engine's inputs.

mod case;
mod convert;
mod reference;
mod results;
mod simulation;

use pyo3::create_exception;
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;

create_exception!(
    sphale,
    CaseError,
    PyValueError,
    "A case file or case value that is not valid; the message names the file, line, key and fix."
);
create_exception!(
    sphale,
    InstabilityError,
    PyRuntimeError,
    "The run went unstable; the simulation was rolled back to the last good step."
);

create_exception!(
    sphale,
    InternalError,
    PyRuntimeError,
    "An internal error of sphale (a bug): the message says where; please report it with the case."
);

/// Runs `f`, turning a panic into [`InternalError`]: pyo3 would raise its `PanicException`,
/// which derives from `BaseException` and so escapes `except Exception`.
pub(crate) fn guard<T>(f: impl FnOnce() -> PyResult<T>) -> PyResult<T> {
    std::panic::catch_unwind(std::panic::AssertUnwindSafe(f)).unwrap_or_else(|payload| {
        let what = payload
            .downcast_ref::<&str>()
            .map(|s| s.to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "a panic without a message".into());
        Err(InternalError::new_err(format!(
            "internal error in sphale {}: {what}. This is a bug; please report it with the \
             case (Case.to_toml())",
            sphale_core::VERSION
        )))
    })
}

pub(crate) fn case_error(e: sphale_core::case::CaseError) -> PyErr {
    CaseError::new_err(e.to_string())
}

pub(crate) fn io_error(e: sphale_core::io::output::OutputError) -> PyErr {
    pyo3::exceptions::PyOSError::new_err(e.to_string())
}

/// The native module behind `sphale`.
#[pymodule]
fn _sphale(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<case::PyCase>()?;
    m.add_class::<simulation::PySimulation>()?;
    m.add_class::<results::PyResults>()?;
    m.add_function(wrap_pyfunction!(results::read, m)?)?;
    m.add_function(wrap_pyfunction!(reference::exact_riemann, m)?)?;
    m.add("CaseError", m.py().get_type::<CaseError>())?;
    m.add("InstabilityError", m.py().get_type::<InstabilityError>())?;
    m.add("InternalError", m.py().get_type::<InternalError>())?;
    m.add("__version__", sphale_core::VERSION)?;
    Ok(())
}

//! Exact reference solutions, for error measures computed in Python (scripts/bench.py).

use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use sphale_core::physics::eos::Tait;
use sphale_core::physics::exact_riemann::{ExactRiemann, State1d};

/// Density and velocity arrays.
type Profile<'py> = (Bound<'py, PyArray1<f64>>, Bound<'py, PyArray1<f64>>);

/// Density and velocity of the exact Riemann problem of a Tait fluid (ρ0, c0, exponent
/// `gamma`) between the left state (`rho_left`, `u_left`) for x < 0 and the right one for x > 0,
/// sampled on the rays `xi` = x/t (docs/theory.md §11).
#[pyfunction]
#[pyo3(signature = (xi, rho0, c0, gamma, rho_left, rho_right, u_left=0.0, u_right=0.0))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn exact_riemann<'py>(
    py: Python<'py>,
    xi: PyReadonlyArray1<'py, f64>,
    rho0: f64,
    c0: f64,
    gamma: f64,
    rho_left: f64,
    rho_right: f64,
    u_left: f64,
    u_right: f64,
) -> PyResult<Profile<'py>> {
    let valid = [rho0, c0, gamma, rho_left, rho_right]
        .iter()
        .all(|v| v.is_finite() && *v > 0.0);
    if !valid {
        return Err(PyValueError::new_err(
            "exact_riemann: rho0, c0, gamma and both densities must be positive and finite",
        ));
    }
    let exact = ExactRiemann::new(
        Tait::new(rho0, c0, gamma, 0.0),
        State1d {
            rho: rho_left,
            u: u_left,
        },
        State1d {
            rho: rho_right,
            u: u_right,
        },
    );
    let (rho, u): (Vec<f64>, Vec<f64>) = xi
        .as_slice()?
        .iter()
        .map(|&x| {
            let s = exact.sample(x);
            (s.rho, s.u)
        })
        .unzip();
    Ok((PyArray1::from_vec(py, rho), PyArray1::from_vec(py, u)))
}

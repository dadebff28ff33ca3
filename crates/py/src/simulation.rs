//! `sphale.Simulation`: stepping with the GIL released, particle arrays in ascending id,
//! probes and wall sensors, and output to the same HDF5 files as the CLI.

use crate::case::PyCase;
use crate::convert::{float_array, point_array};
use crate::{InstabilityError, InternalError, case_error, guard, io_error};
use numpy::{PyArray1, PyArray2};
use pyo3::exceptions::{PyRuntimeError, PyValueError};
use pyo3::prelude::*;
use pyo3::types::PyDict;
use sphale_core::case::{AnySimulation, Case, Schedule};
use sphale_core::io::output::{Existing, OutputFile, RunFile};
use sphale_core::time::simulation::Simulation;
use sphale_core::{Vector, with_simulation};
use std::path::PathBuf;
use std::sync::{Mutex, TryLockError};
use std::time::{Duration, Instant};

/// A running simulation of a case.
///
/// Its state sits behind a lock rather than pyo3's borrow flag: a call from a second Python
/// thread while one runs (with the GIL released) is refused with a message saying so, and a
/// panic inside a call poisons the lock, so that a half-stepped state is never used again.
#[pyclass(name = "Simulation", module = "sphale", frozen)]
pub(crate) struct PySimulation {
    state: Mutex<State>,
}

struct State {
    sim: AnySimulation,
    case: Case,
    writers: Vec<(PathBuf, OutputFile)>,
    /// The run file this simulation was resumed from: writes to it continue that run.
    resumed_from: Option<PathBuf>,
}

/// How long compute runs without the GIL before Ctrl-C is checked.
const SIGNAL_CHECK: Duration = Duration::from_millis(100);

/// Copies of per-particle values in ascending id.
fn by_id<const D: usize, T: Copy>(s: &Simulation<D>, f: impl Fn(usize) -> T) -> Vec<T> {
    s.particles.id_order().into_iter().map(f).collect()
}

fn vectors<'py, const D: usize>(
    py: Python<'py>,
    s: &Simulation<D>,
    f: impl Fn(usize) -> Vector<D>,
) -> Bound<'py, PyArray2<f64>> {
    let order = s.particles.id_order();
    let arr = ndarray::Array2::from_shape_fn((order.len(), D), |(k, a)| f(order[k])[a]);
    PyArray2::from_owned_array(py, arr)
}

impl PySimulation {
    /// Runs `f` on the state, refused while another call holds it. The lock is taken inside
    /// [`guard`], so a panic in `f` drops it while unwinding and poisons it.
    fn with<R>(&self, f: impl FnOnce(&mut State) -> PyResult<R>) -> PyResult<R> {
        guard(|| {
            let mut state = match self.state.try_lock() {
                Ok(state) => state,
                Err(TryLockError::WouldBlock) => {
                    return Err(PyRuntimeError::new_err(
                        "this Simulation is busy in a call from another thread (a run or a \
                         step); wait for that call to return, or give each thread its own \
                         Simulation",
                    ));
                }
                Err(TryLockError::Poisoned(_)) => {
                    return Err(InternalError::new_err(
                        "this Simulation stopped at an internal error in an earlier call and \
                         cannot be used again; build a new one (or resume from its file)",
                    ));
                }
            };
            f(&mut state)
        })
    }
}

impl State {
    /// Advances to `target` with the GIL released, checking Ctrl-C every [`SIGNAL_CHECK`].
    fn advance(&mut self, py: Python<'_>, target: f64) -> PyResult<()> {
        loop {
            let reached = py.detach(|| {
                let start = Instant::now();
                with_simulation!(&mut self.sim, s => s.advance_to(target, |_, _| start.elapsed() < SIGNAL_CHECK))
            });
            match reached {
                Ok(true) => return Ok(()),
                Ok(false) => py.check_signals()?,
                Err(e) => return Err(InstabilityError::new_err(e.to_string())),
            }
        }
    }

    fn time(&self) -> f64 {
        with_simulation!(&self.sim, s => s.time)
    }

    fn len(&self) -> usize {
        with_simulation!(&self.sim, s => s.particles.len())
    }
}

#[pymethods]
impl PySimulation {
    /// Builds the particles and the scheme of `case`; `threads` = None uses all cores.
    #[new]
    #[pyo3(signature = (case, threads=None))]
    fn new(py: Python<'_>, case: &PyCase, threads: Option<usize>) -> PyResult<Self> {
        if threads == Some(0) {
            return Err(PyValueError::new_err("threads must be at least 1"));
        }
        // More threads than cores only adds waiting.
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
        if let Some(t) = threads.filter(|&t| t > cores) {
            let message =
                format!("threads={t} is more than this machine's {cores} cores; using {cores}");
            PyErr::warn(
                py,
                &py.get_type::<pyo3::exceptions::PyRuntimeWarning>(),
                &std::ffi::CString::new(message).expect("no NUL"),
                1,
            )?;
        }
        let threads = threads.map(|t| t.min(cores));
        let c = case.inner.clone();
        let sim = guard(|| py.detach(|| c.build(threads)).map_err(case_error))?;
        Ok(Self {
            state: Mutex::new(State {
                sim,
                case: case.inner.clone(),
                writers: Vec::new(),
                resumed_from: None,
            }),
        })
    }

    /// Continues the run recorded in the file `path` (by `sphale run` or `write`) from its
    /// checkpoint, the state of its last output; `overrides` change the recorded case like
    /// `--set` (a later `time.end`). Writing to `path` then appends to that run; at the same
    /// thread count the numbers are those of the uninterrupted run, bit for bit.
    #[staticmethod]
    #[pyo3(signature = (path, threads=None, overrides=None))]
    fn resume(
        py: Python<'_>,
        path: PathBuf,
        threads: Option<usize>,
        overrides: Option<&Bound<'_, PyDict>>,
    ) -> PyResult<Self> {
        let overrides = crate::convert::overrides(overrides)?;
        let index = guard(|| RunFile::open(&path).map_err(io_error))?;
        let case = guard(|| index.recorded_case(&overrides).map_err(case_error))?;
        let this = Self::new(py, &PyCase { inner: case }, threads)?;
        this.with(|st| {
            let restored = match &mut st.sim {
                AnySimulation::D2(s) => index.checkpoint::<2>().map(|c| s.restore(c)),
                AnySimulation::D3(s) => index.checkpoint::<3>().map(|c| s.restore(c)),
            };
            restored
                .map_err(io_error)?
                .map_err(|e| PyValueError::new_err(format!("{}: {e}", path.display())))?;
            st.resumed_from = Some(path);
            Ok(())
        })?;
        Ok(this)
    }

    /// Advances `n` time steps (CFL-limited, not clipped to output times).
    #[pyo3(signature = (n=1))]
    fn step(&self, py: Python<'_>, n: usize) -> PyResult<()> {
        let mut done = 0;
        while done < n {
            let k = self.with(|st| {
                py.detach(|| {
                    let start = Instant::now();
                    let mut k = 0;
                    while done + k < n && start.elapsed() < SIGNAL_CHECK {
                        with_simulation!(&mut st.sim, s => s.step(f64::INFINITY))?;
                        k += 1;
                    }
                    Ok::<usize, sphale_core::time::simulation::Instability>(k)
                })
                .map_err(|e| InstabilityError::new_err(e.to_string()))
            })?;
            done += k;
            py.check_signals()?;
        }
        Ok(())
    }

    /// Runs to `until` (default: the case's end time), stopping every `every` (default: the
    /// case's output interval) to call `callback(sim)`; the callback returning False stops
    /// the run. Returns True when `until` was reached. Steps land exactly on those times,
    /// as in the CLI, so both give the same numbers.
    #[pyo3(signature = (until=None, every=None, callback=None))]
    fn run(
        slf: &Bound<'_, Self>,
        until: Option<f64>,
        every: Option<f64>,
        callback: Option<Py<PyAny>>,
    ) -> PyResult<bool> {
        let py = slf.py();
        let this = slf.get();
        let targets = this.with(|st| {
            let t = &st.case.spec.time;
            let until = until.unwrap_or(t.end);
            let every = every.or(if until == t.end {
                t.output_interval
            } else {
                None
            });
            if every.is_some_and(|e| e <= 0.0 || !e.is_finite()) {
                return Err(PyValueError::new_err(
                    "every must be a positive, finite time",
                ));
            }
            let now = st.time();
            if !until.is_finite() {
                return Err(PyValueError::new_err(format!(
                    "until = {until}: give a finite end time"
                )));
            }
            if until < now {
                return Err(PyValueError::new_err(format!(
                    "until = {until} is before the simulation's time {now}; a run only goes forward"
                )));
            }
            Ok(Schedule::new(now, until, every))
        })?;
        for target in targets {
            // The lock is released around the callback, which may read the simulation.
            this.with(|st| st.advance(py, target))?;
            if let Some(cb) = &callback {
                let keep = cb.call1(py, (slf,))?;
                if keep.bind(py).is_instance_of::<pyo3::types::PyBool>()
                    && !keep.extract::<bool>(py)?
                {
                    return Ok(false);
                }
            }
        }
        Ok(true)
    }

    /// Simulated time.
    #[getter]
    fn get_time(&self) -> PyResult<f64> {
        self.with(|st| Ok(st.time()))
    }

    /// Size of the last step (0 before the first).
    #[getter]
    fn dt(&self) -> PyResult<f64> {
        self.with(|st| Ok(with_simulation!(&st.sim, s => s.last_dt())))
    }

    /// The last step (None before the first): ``dt``, ``limit`` (what set it: "rule",
    /// "dissipation", "gravity", "viscosity", "max_dt", "positivity", "compression" or
    /// "target"), and its
    /// first stage's ``c_max`` (largest sound speed), ``c_geom`` (the geometric constant C
    /// measured on the particles; None unless the step rule reads it: the geometric rule
    /// without ``geometric_constant = "lattice"``), ``w_max`` (largest |v − v0|) and
    /// ``dt_positivity`` (the positivity limit that caps the next step) and ``compression``
    /// (the largest compression rate −D^R·v of a fluid particle: the step is at most
    /// 1/(2 × compression)).
    #[getter]
    fn last_step<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyDict>>> {
        let Some(r) = self.with(|st| Ok(with_simulation!(&st.sim, s => s.last_step())))? else {
            return Ok(None);
        };
        let out = PyDict::new(py);
        out.set_item("dt", r.dt)?;
        out.set_item("limit", r.limit.name())?;
        out.set_item("c_max", r.info.c_max)?;
        out.set_item("c_geom", r.info.c_geom)?;
        out.set_item("w_max", r.info.w_max)?;
        out.set_item("dt_positivity", r.info.dt_rho)?;
        out.set_item("compression", r.info.compression)?;
        Ok(Some(out))
    }

    /// Completed steps.
    #[getter]
    fn steps(&self) -> PyResult<u64> {
        self.with(|st| Ok(with_simulation!(&st.sim, s => s.step)))
    }

    /// Worker threads of this simulation.
    #[getter]
    fn threads(&self) -> PyResult<usize> {
        self.with(|st| Ok(with_simulation!(&st.sim, s => s.threads())))
    }

    /// Number of particles.
    fn __len__(&self) -> PyResult<usize> {
        self.with(|st| Ok(st.len()))
    }

    /// 2 or 3.
    #[getter]
    fn dimension(&self) -> PyResult<usize> {
        self.with(|st| Ok(st.case.spec.dimension))
    }

    /// The case this simulation runs.
    #[getter]
    fn case(&self) -> PyResult<PyCase> {
        self.with(|st| {
            Ok(PyCase {
                inner: st.case.clone(),
            })
        })
    }

    /// Positions, (N, d) float64, in ascending id.
    #[getter]
    fn positions<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.with(|st| Ok(with_simulation!(&st.sim, s => vectors(py, s, |i| s.particles.x[i]))))
    }

    /// Velocities, (N, d) float64, in ascending id.
    #[getter]
    fn get_velocity<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray2<f64>>> {
        self.with(|st| Ok(with_simulation!(&st.sim, s => vectors(py, s, |i| s.particles.v[i]))))
    }

    /// Sets the velocities from an (N, d) array in ascending id (steering).
    #[setter]
    fn set_velocity(&self, py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let (v, shape) = float_array(py, value, "velocity")?;
        self.with(|st| {
            let d = st.case.spec.dimension;
            let n = st.len();
            if shape != [n, d] || v.iter().any(|x| !x.is_finite()) {
                return Err(PyValueError::new_err(format!(
                    "velocity must be a finite ({n}, {d}) array, got shape {shape:?}"
                )));
            }
            with_simulation!(&mut st.sim, s => {
                for (k, i) in s.particles.id_order().into_iter().enumerate() {
                    s.particles.v[i] = Vector::from_column_slice(&v[k * d..(k + 1) * d]);
                }
            });
            Ok(())
        })
    }

    /// Densities, (N,) float64, in ascending id.
    #[getter]
    fn get_density<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.with(|st| {
            Ok(PyArray1::from_vec(
                py,
                with_simulation!(&st.sim, s => by_id(s, |i| s.particles.rho[i])),
            ))
        })
    }

    /// Sets the densities from an (N,) array in ascending id (steering).
    #[setter]
    fn set_density(&self, py: Python<'_>, value: &Bound<'_, PyAny>) -> PyResult<()> {
        let (rho, shape) = float_array(py, value, "density")?;
        self.with(|st| {
            let n = st.len();
            if shape != [n] || rho.iter().any(|x| !(x.is_finite() && *x > 0.0)) {
                return Err(PyValueError::new_err(format!(
                    "density must be a positive finite ({n},) array, got shape {shape:?}"
                )));
            }
            with_simulation!(&mut st.sim, s => {
                for (k, i) in s.particles.id_order().into_iter().enumerate() {
                    s.particles.rho[i] = rho[k];
                }
            });
            Ok(())
        })
    }

    /// Pressures p(ρ), (N,) float64, in ascending id.
    #[getter]
    fn pressure<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.with(|st| {
            let p = with_simulation!(&st.sim, s => {
                let p = s.pressure();
                by_id(s, |i| p[i])
            });
            Ok(PyArray1::from_vec(py, p))
        })
    }

    /// Mass fractions Y of the first ``[[material]]``, (N,) float64, in ascending id; None for
    /// a one-fluid case.
    #[getter]
    fn mass_fraction<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray1<f64>>>> {
        self.with(|st| {
            Ok(with_simulation!(&st.sim, s => {
                (!s.particles.y.is_empty()).then(|| PyArray1::from_vec(py, by_id(s, |i| s.particles.y[i])))
            }))
        })
    }

    /// Volume fractions α of the first ``[[material]]`` (pressure equilibrium), (N,) float64,
    /// in ascending id; None for a one-fluid case.
    #[getter]
    fn volume_fraction<'py>(&self, py: Python<'py>) -> PyResult<Option<Bound<'py, PyArray1<f64>>>> {
        self.with(|st| {
            Ok(with_simulation!(&st.sim, s => {
                s.is_mixture().then(|| {
                    let alpha = s.volume_fraction();
                    PyArray1::from_vec(py, by_id(s, |i| alpha[i]))
                })
            }))
        })
    }

    /// Volumes (weights) ω, (N,) float64, in ascending id.
    #[getter]
    fn volume<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.with(|st| {
            Ok(PyArray1::from_vec(
                py,
                with_simulation!(&st.sim, s => by_id(s, |i| s.particles.omega[i])),
            ))
        })
    }

    /// Masses ωρ, (N,) float64, in ascending id.
    #[getter]
    fn mass<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<f64>>> {
        self.with(|st| {
            Ok(PyArray1::from_vec(
                py,
                with_simulation!(&st.sim, s => by_id(s, |i| s.particles.mass(i))),
            ))
        })
    }

    /// Particle ids, (N,) uint64, ascending.
    #[getter]
    fn ids<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<u64>>> {
        self.with(|st| {
            Ok(PyArray1::from_vec(
                py,
                with_simulation!(&st.sim, s => by_id(s, |i| s.particles.id[i])),
            ))
        })
    }

    /// Particle kinds, (N,) uint8 (0 = fluid), in ascending id.
    #[getter]
    fn kind<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyArray1<u8>>> {
        self.with(|st| {
            Ok(PyArray1::from_vec(
                py,
                with_simulation!(&st.sim, s => by_id(s, |i| s.particles.kind[i] as u8)),
            ))
        })
    }

    /// Totals, extremes and shape: time, step, mass (first_fluid_mass with two fluids), volume
    /// (Σω of the fluid), momentum (d,), kinetic_energy, energy,
    /// rho_min, rho_max, angular_momentum (scalar in 2D, (3,) in 3D; about the centre of
    /// mass), r_max, aspect_ratio.
    fn diagnostics<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, PyDict>> {
        self.with(|st| {
            let out = PyDict::new(py);
            with_simulation!(&st.sim, s => {
                let d = s.diagnostics();
                out.set_item("time", d.time)?;
                out.set_item("step", d.step)?;
                for (name, values) in d.columns() {
                    if name == "momentum" || values.len() > 1 {
                        out.set_item(name, PyArray1::from_vec(py, values))?;
                    } else {
                        out.set_item(name, values[0])?;
                    }
                }
            });
            Ok(out)
        })
    }

    /// Pressure at `points` ((M, d) array) by Shepard interpolation; NaN away from the fluid.
    fn probe<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'_, PyAny>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let d = self.dimension()?;
        let values = point_array(py, points, d)?;
        let p = self.with(|st| {
            Ok(with_simulation!(&st.sim, s => {
                let pts: Vec<_> = values.chunks_exact(d).map(Vector::from_column_slice).collect();
                py.detach(|| s.probe_pressure(&pts))
            }))
        })?;
        Ok(PyArray1::from_vec(py, p))
    }

    /// How many times a fluid particle crossed a wall surface and was put back by the
    /// containment; 0 while the wall pressure alone holds the fluid.
    #[getter]
    fn wall_bounces(&self) -> PyResult<u64> {
        self.with(|st| Ok(with_simulation!(&st.sim, s => s.wall_bounces())))
    }

    /// Right-hand-side evaluations so far (one per stage of each step).
    #[getter]
    fn evaluations(&self) -> PyResult<u64> {
        self.with(|st| Ok(with_simulation!(&st.sim, s => s.evaluations())))
    }

    /// Neighbour pairs visited so far, summed over the evaluations (pair interactions).
    #[getter]
    fn pair_evaluations(&self) -> PyResult<u64> {
        self.with(|st| Ok(with_simulation!(&st.sim, s => s.pair_evaluations())))
    }

    /// Cell searches for the neighbour candidates so far (fewer than the evaluations: between
    /// two, each evaluation filters its neighbours from the candidates).
    #[getter]
    fn neighbour_searches(&self) -> PyResult<u64> {
        self.with(|st| Ok(with_simulation!(&st.sim, s => s.neighbour_searches())))
    }

    /// Pressure on wall sensors at `points` ((M, d) array, on a wall surface): the normal
    /// force the walls took from the fluid in the last step per unit area, over a window of
    /// `radius` along the wall (default: the kernel support 2h); 0 on a dry wall.
    #[pyo3(signature = (points, radius=None))]
    fn wall_pressure<'py>(
        &self,
        py: Python<'py>,
        points: &Bound<'_, PyAny>,
        radius: Option<f64>,
    ) -> PyResult<Bound<'py, PyArray1<f64>>> {
        let d = self.dimension()?;
        let values = point_array(py, points, d)?;
        if let Some(r) = radius
            && !(r > 0.0 && r.is_finite())
        {
            return Err(PyValueError::new_err(format!(
                "radius = {r}: the sensor window radius must be a positive number"
            )));
        }
        let p = self.with(|st| {
            Ok(with_simulation!(&st.sim, s => {
                let pts: Vec<_> = values.chunks_exact(d).map(Vector::from_column_slice).collect();
                let r = radius.unwrap_or(2.0 * s.smoothing_length());
                py.detach(|| s.wall_pressure(&pts, r))
            }))
        })?;
        Ok(PyArray1::from_vec(py, p))
    }

    /// Appends the current state to the HDF5 file `path` (CLI layout) as its next output. A
    /// file already there must hold this case (its outputs are kept and the new ones follow);
    /// `overwrite=True` replaces it instead, on this simulation's first write to it.
    #[pyo3(signature = (path, overwrite=false))]
    fn write(&self, path: PathBuf, overwrite: bool) -> PyResult<()> {
        self.with(|st| {
            let k = match st.writers.iter().position(|(p, _)| *p == path) {
                Some(k) => k,
                None => {
                    let file = OutputFile::create(
                        &path,
                        &st.case.text,
                        &st.case.name,
                        st.case.spec.dimension,
                        if overwrite {
                            Existing::Overwrite
                        } else if st.resumed_from.as_ref() == Some(&path) {
                            Existing::Resume
                        } else {
                            Existing::Append
                        },
                    )
                    .map_err(io_error)?;
                    st.writers.push((path, file));
                    st.writers.len() - 1
                }
            };
            let file = &mut st.writers[k].1;
            with_simulation!(&st.sim, s => file.write(s, &s.diagnostics())).map_err(io_error)
        })
    }

    fn __repr__(&self) -> PyResult<String> {
        self.with(|st| {
            Ok(format!(
                "<sphale.Simulation '{}': {} particles, t = {:.6e}, {} steps>",
                st.case.name,
                st.len(),
                st.time(),
                with_simulation!(&st.sim, s => s.step)
            ))
        })
    }
}

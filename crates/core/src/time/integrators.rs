//! Explicit time integration of the conserved particle state (docs/theory.md §9.1, §5.8).
//!
//! Knows nothing of the physics: it combines states and rates given by a right-hand side.

use crate::Vector;
use rayon::prelude::*;

/// The integrated variables: positions, weights ω, masses ωρ and momenta ωρv, and with two
/// fluids the partial masses ωρ̃₁ of fluid 1.
#[derive(Clone, Debug, Default)]
pub struct State<const D: usize> {
    /// Positions (not wrapped into periodic boxes during a step).
    pub x: Vec<Vector<D>>,
    /// Weights ω.
    pub omega: Vec<f64>,
    /// Masses ωρ.
    pub mass: Vec<f64>,
    /// Momenta ωρv.
    pub momentum: Vec<Vector<D>>,
    /// Partial masses ωρ̃₁ = Y ωρ of fluid 1 (two fluids; empty for one).
    pub partial: Vec<f64>,
}

/// Time derivatives of a [`State`].
#[derive(Clone, Debug, Default)]
pub struct Rates<const D: usize> {
    /// dx/dt = v0.
    pub x: Vec<Vector<D>>,
    /// dω/dt.
    pub omega: Vec<f64>,
    /// d(ωρ)/dt.
    pub mass: Vec<f64>,
    /// d(ωρv)/dt.
    pub momentum: Vec<Vector<D>>,
    /// d(ωρ̃₁)/dt (two fluids; empty for one).
    pub partial: Vec<f64>,
}

impl<const D: usize> Rates<D> {
    /// Resizes to `n` particles (`mixture`: with partial-mass rates).
    pub fn resize(&mut self, n: usize, mixture: bool) {
        self.x.resize(n, Vector::<D>::zeros());
        self.omega.resize(n, 0.0);
        self.mass.resize(n, 0.0);
        self.momentum.resize(n, Vector::<D>::zeros());
        self.partial.resize(if mixture { n } else { 0 }, 0.0);
    }
}

impl<const D: usize> State<D> {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Whether there are no particles.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// self = a·base + b·(stage + dt·rates): the building block of the SSP Runge–Kutta schemes.
    /// `None` for `base` or `stage` reads `self` itself (each particle's old value before it is
    /// overwritten), so that no integrator needs a copy of the state it starts from.
    fn combine(
        &mut self,
        a: f64,
        base: Option<&State<D>>,
        b: f64,
        stage: Option<&State<D>>,
        dt: f64,
        rates: &Rates<D>,
    ) {
        if let Some(s) = base.or(stage) {
            self.x.resize(s.len(), Vector::<D>::zeros());
            self.omega.resize(s.len(), 0.0);
            self.mass.resize(s.len(), 0.0);
            self.momentum.resize(s.len(), Vector::<D>::zeros());
            self.partial.resize(s.partial.len(), 0.0);
        }
        let bdt = b * dt;
        self.x
            .par_iter_mut()
            .zip(self.omega.par_iter_mut())
            .zip(self.mass.par_iter_mut().zip(self.momentum.par_iter_mut()))
            .enumerate()
            .for_each(|(i, ((x, w), (m, q)))| {
                let old = (*x, *w, *m, *q);
                let at = |s: Option<&State<D>>| {
                    s.map_or(old, |s| (s.x[i], s.omega[i], s.mass[i], s.momentum[i]))
                };
                let ((x0, w0, m0, q0), (xs, ws, ms, qs)) = (at(base), at(stage));
                *x = x0 * a + (xs + rates.x[i] * dt) * b;
                *w = a * w0 + b * ws + bdt * rates.omega[i];
                *m = a * m0 + b * ms + bdt * rates.mass[i];
                *q = q0 * a + (qs + rates.momentum[i] * dt) * b;
            });
        // The same arithmetic as the mass: a particle of pure fluid 1 keeps ωρ̃₁ = ωρ to the bit.
        self.partial.par_iter_mut().enumerate().for_each(|(i, m)| {
            let at = |s: Option<&State<D>>| s.map_or(*m, |s| s.partial[i]);
            *m = a * at(base) + b * at(stage) + bdt * rates.partial[i];
        });
    }
}

/// The explicit integrators offered to cases.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Integrator {
    /// Forward Euler: the integrator γ-SPH-ALE's stability analysis covers
    /// (docs/theory.md §5.8, §9.1).
    ForwardEuler,
    /// Two-stage strong-stability-preserving Runge–Kutta (Heun).
    SspRk2,
    /// Three-stage SSP Runge–Kutta: C.-W. Shu, S. Osher (1988), J. Comput. Phys. 77(2), 439–471,
    /// doi:10.1016/0021-9991(88)90177-5.
    SspRk3,
}

impl Integrator {
    /// Advances `u` by one step. `rates` holds L(u) on entry (it fixed the step `dt`); `rhs`
    /// evaluates further stages into it, each stage's rates being needed only until the next
    /// combination. Every stage is formed in place from `u` and one `stage` buffer: `u` keeps
    /// the initial state until the last combination (the caller's particles keep it too, for
    /// the report of an unstable step).
    pub fn step<const D: usize>(
        self,
        u: &mut State<D>,
        stage: &mut State<D>,
        rates: &mut Rates<D>,
        dt: f64,
        mut rhs: impl FnMut(&State<D>, &mut Rates<D>),
    ) {
        match self {
            Integrator::ForwardEuler => u.combine(0.0, None, 1.0, None, dt, rates),
            Integrator::SspRk2 => {
                stage.combine(0.0, Some(u), 1.0, Some(u), dt, rates);
                rhs(stage, rates);
                u.combine(0.5, None, 0.5, Some(stage), dt, rates);
            }
            Integrator::SspRk3 => {
                stage.combine(0.0, Some(u), 1.0, Some(u), dt, rates);
                rhs(stage, rates);
                stage.combine(0.75, Some(u), 0.25, None, dt, rates);
                rhs(stage, rates);
                u.combine(1.0 / 3.0, None, 2.0 / 3.0, Some(stage), dt, rates);
            }
        }
    }
}

//! A running simulation: particles, clock, the monomorphised scheme behind one trait object
//! (called once per stage, never per pair), time-step control and instability detection.

use crate::boundary::sensors::{self, WallLoad};
use crate::boundary::walls::Walls;
use crate::flux::NumericalFlux;
use crate::io::diagnostics::{Diagnostics, Shape, deterministic_sum};
use crate::operators::renormalisation::PairGradient;
use crate::particles::Particles;
use crate::particles::neighbours::LastSearch;
use crate::physics::mixture::Material;
use crate::scheme::{FluidScheme, StageInfo, Workspace};
use crate::time::integrators::{Integrator, Rates, State};
use crate::time::step_size::{StepChoice, StepLimit, TimeStepControl};
use crate::transport::TransportVelocity;
use crate::{Domain, Vector};
use rayon::prelude::*;
use std::borrow::Cow;

/// The scheme and its scratch space, seen through the operations a simulation needs.
pub trait Engine<const D: usize>: Send + Sync {
    /// Evaluates the right-hand side of `state`; `dt_rule` picks Δt from the stage's extremes
    /// before the fluxes are computed. Returns the extremes and the Δt used.
    fn evaluate(
        &mut self,
        state: &State<D>,
        domain: &Domain<D>,
        transport: &dyn TransportVelocity<D>,
        rates: &mut Rates<D>,
        measure_c: bool,
        dt_rule: &mut dyn FnMut(&StageInfo) -> f64,
    ) -> (StageInfo, f64);
    /// Scratch space of the last evaluation (neighbours, fields).
    fn workspace(&self) -> &Workspace<D>;
    /// Redoes a recorded neighbour search (restart; NeighbourList::restore_search).
    fn restore_search(&mut self, last: &LastSearch<'_, D>, domain: &Domain<D>);
    /// Whether the particles carry a mass fraction (two fluids).
    fn mixture(&self) -> bool;
    /// Pressure p(ρ, Y) (Y ignored by a single fluid).
    fn pressure(&self, rho: f64, y: f64) -> f64;
    /// Volume fraction α of fluid 1 at (ρ, Y).
    fn volume_fraction(&self, rho: f64, y: f64) -> f64;
    /// Specific potential energy e(ρ, Y).
    fn specific_energy(&self, rho: f64, y: f64) -> f64;
    /// Smoothing length h.
    fn smoothing_length(&self) -> f64;
    /// Gravity, if the case has it.
    fn gravity(&self) -> Option<Vector<D>>;
    /// The viscous step limit, if the case has viscosity.
    fn viscous_step_limit(&self) -> Option<f64>;
    /// Kernel value W(r, h).
    fn kernel_value(&self, r: f64) -> f64;
    /// The loads of the last evaluation's fluid–wall pairs on the walls (crate::boundary::sensors).
    fn wall_loads(&self, x: &[Vector<D>]) -> Vec<WallLoad<D>>;
    /// Puts back fluid particles that crossed a wall surface in the step (Walls::contain);
    /// returns how many.
    fn contain(&self, state: &mut State<D>) -> usize;
    /// The run's walls (their surfaces: the face a wall sensor stands on).
    fn walls(&self) -> &Walls<D>;
}

struct SchemeEngine<E, F: NumericalFlux<D>, A, const D: usize> {
    scheme: FluidScheme<E, F, A, D>,
    workspace: Workspace<D>,
    scratch: F::Scratch,
}

impl<E, F, A, const D: usize> Engine<D> for SchemeEngine<E, F, A, D>
where
    E: Material,
    F: NumericalFlux<D>,
    A: PairGradient<D>,
{
    fn evaluate(
        &mut self,
        state: &State<D>,
        domain: &Domain<D>,
        transport: &dyn TransportVelocity<D>,
        rates: &mut Rates<D>,
        measure_c: bool,
        dt_rule: &mut dyn FnMut(&StageInfo) -> f64,
    ) -> (StageInfo, f64) {
        self.scheme.evaluate(
            state,
            domain,
            transport,
            &mut self.workspace,
            &mut self.scratch,
            rates,
            measure_c,
            dt_rule,
        )
    }
    fn wall_loads(&self, x: &[Vector<D>]) -> Vec<WallLoad<D>> {
        self.scheme.wall_loads(x, &self.workspace)
    }
    fn contain(&self, state: &mut State<D>) -> usize {
        self.scheme.walls.contain(state)
    }
    fn walls(&self) -> &Walls<D> {
        &self.scheme.walls
    }
    fn workspace(&self) -> &Workspace<D> {
        &self.workspace
    }
    fn restore_search(&mut self, last: &LastSearch<'_, D>, domain: &Domain<D>) {
        self.workspace.neighbours.restore_search(last, domain);
    }
    fn mixture(&self) -> bool {
        E::MIXTURE
    }
    fn pressure(&self, rho: f64, y: f64) -> f64 {
        self.scheme.eos.state(rho, y).p
    }
    fn volume_fraction(&self, rho: f64, y: f64) -> f64 {
        self.scheme.eos.state(rho, y).alpha
    }
    fn specific_energy(&self, rho: f64, y: f64) -> f64 {
        self.scheme.eos.specific_energy(rho, y)
    }
    fn smoothing_length(&self) -> f64 {
        self.scheme.kernel.h()
    }
    fn gravity(&self) -> Option<Vector<D>> {
        self.scheme.body.gravity
    }
    fn viscous_step_limit(&self) -> Option<f64> {
        let h = self.scheme.kernel.h();
        self.scheme.body.viscosity.map(|v| v.step_limit(h))
    }
    fn kernel_value(&self, r: f64) -> f64 {
        self.scheme.kernel.value(r)
    }
}

/// Boxes a concrete scheme as an [`Engine`].
pub fn engine<E, F, A, const D: usize>(scheme: FluidScheme<E, F, A, D>) -> Box<dyn Engine<D>>
where
    E: Material,
    F: NumericalFlux<D>,
    A: PairGradient<D>,
{
    Box::new(SchemeEngine {
        scheme,
        workspace: Workspace::default(),
        scratch: F::Scratch::default(),
    })
}

/// A run that went unstable: which particle, which quantity, which step.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[error(
    "the run went unstable at step {step} (t = {time:.6e}): particle id {id} at {position} has {quantity} = {value:e}; the state was rolled back to the previous step (t = {last_good_time:.6e}). Try a smaller time.cfl or a finer resolution.dx"
)]
pub struct Instability {
    /// The step that failed.
    pub step: u64,
    /// The time the failed step would have reached.
    pub time: f64,
    /// Id of the first bad particle.
    pub id: u64,
    /// Its position before the step, formatted.
    pub position: String,
    /// Which quantity went bad.
    pub quantity: &'static str,
    /// Its value.
    pub value: f64,
    /// Time of the state that was kept.
    pub last_good_time: f64,
}

/// What a step did.
#[derive(Clone, Copy, Debug)]
pub struct StepReport {
    /// The step size used.
    pub dt: f64,
    /// What set it.
    pub limit: StepLimit,
    /// Extremes of the first stage.
    pub info: StageInfo,
}

/// Every how many steps particles are re-sorted by cell for memory locality.
const REORDER_INTERVAL: u64 = 16;

/// Everything a step depends on beyond the case: restored into a simulation built from the
/// same case ([`Simulation::restore`]), it continues bit for bit as the one it was taken from
/// (at the same thread count). The conserved state is rebuilt from the particles at every step,
/// so the particles (in memory order, which fixes the order of every sum) carry all of it.
/// Taken from a simulation it borrows (writing it costs no copy of the particles, which at a
/// million particles was the run's peak memory); read from a file it owns.
#[derive(Clone, Debug)]
pub struct Checkpoint<'a, const D: usize> {
    /// The particles in memory order (not id order).
    pub particles: Cow<'a, Particles<D>>,
    /// Simulated time.
    pub time: f64,
    /// Completed steps.
    pub step: u64,
    /// The positivity limit of the last step, which bounds the next Δt.
    pub dt_rho: f64,
    /// Counters: wall bounces, evaluations, pair evaluations.
    pub counters: [u64; 3],
    /// The neighbour search the candidate lists came from.
    pub search: Option<LastSearch<'a, D>>,
}

impl<const D: usize> Checkpoint<'_, D> {
    /// The same checkpoint, owning what it borrowed.
    pub fn into_owned(self) -> Checkpoint<'static, D> {
        Checkpoint {
            particles: Cow::Owned(self.particles.into_owned()),
            search: self.search.map(|s| LastSearch {
                x: Cow::Owned(s.x.into_owned()),
                ..s
            }),
            ..self
        }
    }
}

/// A simulation in dimension `D`.
pub struct Simulation<const D: usize> {
    /// The particles at `time`.
    pub particles: Particles<D>,
    /// Simulated time.
    pub time: f64,
    /// Completed steps.
    pub step: u64,
    /// The box and its periodic axes.
    pub domain: Domain<D>,
    integrator: Integrator,
    control: TimeStepControl,
    engine: Box<dyn Engine<D>>,
    transport: Box<dyn TransportVelocity<D>>,
    pool: Option<rayon::ThreadPool>,
    u: State<D>,
    /// The stage buffer of the multi-stage integrators (empty for forward Euler).
    stage: State<D>,
    rates: Rates<D>,
    last: Option<StepReport>,
    dt_rho: f64,
    wall_bounces: u64,
    evaluations: u64,
    pair_evaluations: u64,
}

impl<const D: usize> Simulation<D> {
    /// Assembles a simulation; `threads` = None uses rayon's global pool.
    pub fn new(
        particles: Particles<D>,
        domain: Domain<D>,
        engine: Box<dyn Engine<D>>,
        transport: Box<dyn TransportVelocity<D>>,
        integrator: Integrator,
        control: TimeStepControl,
        threads: Option<usize>,
    ) -> Result<Self, rayon::ThreadPoolBuildError> {
        let pool = match threads {
            Some(n) => Some(rayon::ThreadPoolBuilder::new().num_threads(n).build()?),
            None => None,
        };
        Ok(Self {
            particles,
            time: 0.0,
            step: 0,
            domain,
            integrator,
            control,
            engine,
            transport,
            pool,
            u: State::default(),
            stage: State::default(),
            rates: Rates::default(),
            last: None,
            dt_rho: f64::INFINITY,
            wall_bounces: 0,
            evaluations: 0,
            pair_evaluations: 0,
        })
    }

    /// Replaces the transport-velocity model (e.g. a user-defined v0 field).
    pub fn with_transport(mut self, transport: Box<dyn TransportVelocity<D>>) -> Self {
        self.transport = transport;
        self
    }

    /// Runs `f` inside this simulation's thread pool.
    pub fn install<R: Send>(&self, f: impl FnOnce() -> R + Send) -> R {
        match &self.pool {
            Some(pool) => pool.install(f),
            None => f(),
        }
    }

    /// Number of threads the simulation computes with.
    pub fn threads(&self) -> usize {
        self.install(rayon::current_num_threads)
    }

    /// The neighbours and derived fields of the last evaluated stage (inspection, benchmarks).
    pub fn workspace(&self) -> &Workspace<D> {
        self.engine.workspace()
    }

    /// The step size of the last completed step (0 before the first).
    pub fn last_dt(&self) -> f64 {
        self.last.map_or(0.0, |r| r.dt)
    }

    /// What the last completed step did: its size, the limit that set it, and its first stage's
    /// extremes (None before the first step).
    pub fn last_step(&self) -> Option<StepReport> {
        self.last
    }

    /// How many times, over the steps so far, a fluid particle crossed a wall surface and was
    /// put back (Walls::contain): zero while the wall pressure alone holds the fluid.
    pub fn wall_bounces(&self) -> u64 {
        self.wall_bounces
    }

    /// Right-hand-side evaluations so far (one per stage of each step).
    pub fn evaluations(&self) -> u64 {
        self.evaluations
    }

    /// Neighbour pairs visited so far, summed over the evaluations: the work of the pair
    /// loops, for throughput figures (pair interactions per second).
    pub fn pair_evaluations(&self) -> u64 {
        self.pair_evaluations
    }

    /// Cell searches for the neighbour candidates so far: between two, every evaluation
    /// filters its neighbours from the candidates (their skin spares a search per stage).
    pub fn neighbour_searches(&self) -> u64 {
        self.engine.workspace().neighbours.searches()
    }

    /// The transport-velocity model's name.
    pub fn transport_name(&self) -> &'static str {
        self.transport.name()
    }

    /// Smoothing length h.
    pub fn smoothing_length(&self) -> f64 {
        self.engine.smoothing_length()
    }

    /// Advances one step, never past `t_max`. On instability the state is rolled back.
    pub fn step(&mut self, t_max: f64) -> Result<StepReport, Instability> {
        let pool = self.pool.take();
        let result = match &pool {
            Some(p) => p.install(|| self.step_inner(t_max)),
            None => self.step_inner(t_max),
        };
        self.pool = pool;
        result
    }

    /// Steps until `time` reaches `t`, calling `on_step` after each step; stops early (and
    /// returns `Ok(false)`) when `on_step` returns false.
    pub fn advance_to(
        &mut self,
        t: f64,
        mut on_step: impl FnMut(&Self, &StepReport) -> bool,
    ) -> Result<bool, Instability> {
        while self.time < t {
            let report = self.step(t)?;
            if !on_step(self, &report) {
                return Ok(self.time >= t);
            }
        }
        Ok(true)
    }

    /// The state to continue from later ([`Checkpoint`]).
    pub fn checkpoint(&self) -> Checkpoint<'_, D> {
        Checkpoint {
            particles: Cow::Borrowed(&self.particles),
            time: self.time,
            step: self.step,
            dt_rho: self.dt_rho,
            counters: [self.wall_bounces, self.evaluations, self.pair_evaluations],
            search: self.engine.workspace().neighbours.last_search(),
        }
    }

    /// Continues from `checkpoint`, taken from a simulation of the same case: fails, changing
    /// nothing, if its particles are not this case's (count, kinds and ids).
    pub fn restore(&mut self, checkpoint: Checkpoint<'_, D>) -> Result<(), String> {
        let (mine, theirs) = (&self.particles, &checkpoint.particles);
        let mut ids = (mine.id.clone(), theirs.id.clone());
        ids.0.sort_unstable();
        ids.1.sort_unstable();
        if mine.len() != theirs.len()
            || mine.fluid_count() != theirs.fluid_count()
            || ids.0 != ids.1
        {
            return Err(format!(
                "the checkpoint holds {} particles ({} fluid), this case {} ({} fluid), or other ids: it is not from this case",
                theirs.len(),
                theirs.fluid_count(),
                mine.len(),
                mine.fluid_count()
            ));
        }
        self.particles = checkpoint.particles.into_owned();
        (self.time, self.step, self.dt_rho) = (checkpoint.time, checkpoint.step, checkpoint.dt_rho);
        [self.wall_bounces, self.evaluations, self.pair_evaluations] = checkpoint.counters;
        self.last = None;
        if let Some(search) = &checkpoint.search {
            let pool = self.pool.take();
            let (engine, domain) = (&mut self.engine, &self.domain);
            match &pool {
                Some(p) => p.install(|| engine.restore_search(search, domain)),
                None => engine.restore_search(search, domain),
            }
            self.pool = pool;
        }
        Ok(())
    }

    fn step_inner(&mut self, t_max: f64) -> Result<StepReport, Instability> {
        if self.step.is_multiple_of(REORDER_INTERVAL) && self.step > 0 {
            let order = self.engine.workspace().neighbours.cell_order();
            let n = self.particles.len();
            // The cell order also lists this stage's ghosts (indices ≥ n), if any.
            if order.len() >= n {
                // Fluid particles by cell; the walls keep their place at the end.
                let fluid = self.particles.fluid_count();
                let mut order: Vec<u32> = order
                    .iter()
                    .copied()
                    .filter(|&k| (k as usize) < fluid)
                    .collect();
                order.extend(fluid as u32..n as u32);
                self.particles.permute(&order);
            }
        }
        self.load_state();
        let choice = StepChoice {
            control: self.control,
            h: self.engine.smoothing_length(),
            gravity: self.engine.gravity().map(|g| g.norm()),
            viscous: self.engine.viscous_step_limit(),
            dt_rho: self.dt_rho,
            remaining: t_max - self.time,
        };
        let (mut lands, mut limit) = (false, StepLimit::Rule);
        let (engine, transport, domain) = (&mut self.engine, &*self.transport, &self.domain);
        let (info, dt) = engine.evaluate(
            &self.u,
            domain,
            transport,
            &mut self.rates,
            choice.reads_measured_constant(),
            &mut |info| {
                let (dt, which, l) = choice.choose(info);
                (limit, lands) = (which, l);
                dt
            },
        );
        let mut evaluations = 1;
        let mut pairs = engine.workspace().neighbours.pair_count() as u64;
        self.integrator
            .step(&mut self.u, &mut self.stage, &mut self.rates, dt, |s, r| {
                engine.evaluate(s, domain, transport, r, false, &mut |_| dt);
                evaluations += 1;
                pairs += engine.workspace().neighbours.pair_count() as u64;
            });
        self.evaluations += evaluations;
        self.pair_evaluations += pairs;
        let bounced = self.engine.contain(&mut self.u);
        if let Some(bad) = self.first_invalid() {
            return Err(self.instability(bad, dt));
        }
        self.wall_bounces += bounced as u64;
        self.store_state();
        self.time = if lands { t_max } else { self.time + dt };
        self.step += 1;
        self.dt_rho = info.dt_rho;
        let report = StepReport { dt, limit, info };
        self.last = Some(report);
        Ok(report)
    }

    fn load_state(&mut self) {
        let p = &self.particles;
        let u = &mut self.u;
        u.x.clone_from(&p.x);
        u.omega.clone_from(&p.omega);
        u.mass.clear();
        u.mass
            .extend(p.omega.iter().zip(&p.rho).map(|(w, r)| w * r));
        u.momentum.clear();
        u.momentum
            .extend(u.mass.iter().zip(&p.v).map(|(m, v)| v * *m));
        // Y = 1 gives ωρ̃₁ = ωρ and Y = 0 gives 0 exactly: pure particles start pure.
        u.partial.clear();
        u.partial
            .extend(u.mass.iter().zip(&p.y).map(|(m, y)| m * y));
    }

    fn store_state(&mut self) {
        let (u, p, domain) = (&self.u, &mut self.particles, &self.domain);
        p.x.par_iter_mut()
            .zip(u.x.par_iter())
            .for_each(|(x, ux)| *x = domain.wrap(*ux));
        p.omega.clone_from(&u.omega);
        p.rho
            .par_iter_mut()
            .enumerate()
            .for_each(|(i, r)| *r = u.mass[i] / u.omega[i]);
        p.v.par_iter_mut()
            .enumerate()
            .for_each(|(i, v)| *v = u.momentum[i] / u.mass[i]);
        p.y.par_iter_mut()
            .zip(u.partial.par_iter())
            .zip(u.mass.par_iter())
            .for_each(|((y, m1), m)| *y = m1 / m);
        // Walls have no state of their own: they show what the step's last evaluation
        // extrapolated onto them (crate::boundary::walls), so output and probes see the wall pressure.
        let fluid = p.fluid_count();
        let f = &self.engine.workspace().fields;
        // (Mirror-wall ghosts come after the particles and are not kept.)
        let n = p.len();
        if fluid < n && f.rho.len() >= n {
            p.rho[fluid..].copy_from_slice(&f.rho[fluid..n]);
            p.v[fluid..].copy_from_slice(&f.v[fluid..n]);
            if !p.y.is_empty() {
                p.y[fluid..].copy_from_slice(&f.y[fluid..n]);
            }
        }
    }

    /// The first particle whose new state is not physical, with the quantity and value.
    fn first_invalid(&self) -> Option<(usize, &'static str, f64)> {
        let u = &self.u;
        (0..u.len())
            .into_par_iter()
            .find_first(|&i| !valid(u, i))
            .map(|i| {
                if !(u.mass[i] > 0.0 && u.mass[i].is_finite()) {
                    (i, "mass", u.mass[i])
                } else if !(u.omega[i] > 0.0 && u.omega[i].is_finite()) {
                    (i, "volume", u.omega[i])
                } else if !(u.mass[i] / u.omega[i]).is_finite() {
                    (i, "density", u.mass[i] / u.omega[i])
                } else if !u.momentum[i].iter().all(|c| c.is_finite()) {
                    (i, "velocity", u.momentum[i].norm() / u.mass[i])
                } else if !u.partial.is_empty() && !valid_fraction(u, i) {
                    (i, "mass fraction", u.partial[i] / u.mass[i])
                } else {
                    (i, "position", u.x[i].norm())
                }
            })
    }

    fn instability(
        &mut self,
        (i, quantity, value): (usize, &'static str, f64),
        dt: f64,
    ) -> Instability {
        // The particles still hold the state at the start of the step.
        Instability {
            step: self.step + 1,
            time: self.time + dt,
            id: self.particles.id[i],
            position: format!("{:?}", self.particles.x[i].as_slice()),
            quantity,
            value,
            last_good_time: self.time,
        }
    }

    /// Pressure of every particle, in storage order.
    pub fn pressure(&self) -> Vec<f64> {
        let p = &self.particles;
        (0..p.len())
            .into_par_iter()
            .map(|i| self.engine.pressure(p.rho[i], p.mass_fraction(i)))
            .collect()
    }

    /// Whether the particles carry two fluids.
    pub fn is_mixture(&self) -> bool {
        self.engine.mixture()
    }

    /// Volume fraction α of fluid 1 of every particle, in storage order (1 for one fluid).
    pub fn volume_fraction(&self) -> Vec<f64> {
        let p = &self.particles;
        (0..p.len())
            .into_par_iter()
            .map(|i| self.engine.volume_fraction(p.rho[i], p.mass_fraction(i)))
            .collect()
    }

    /// Pressure at `points` by Shepard interpolation over the fluid particles,
    /// p(x) = Σ_j ω_j p_j W(x − x_j) / Σ_j ω_j W(x − x_j) (exact for constant fields, no
    /// particle-scale smoothing beyond the kernel); NaN where no fluid particle lies within the
    /// kernel support (e.g. a probe in the air). At a point on a wall only the fluid side
    /// counts: this is the fluid's own pressure there, not the wall's load (that is
    /// [`Simulation::wall_pressure`], crate::boundary::sensors).
    pub fn probe_pressure(&self, points: &[Vector<D>]) -> Vec<f64> {
        let p = &self.particles;
        let fluid = p.fluid_count();
        let pressure = self.pressure();
        let support = 2.0 * self.engine.smoothing_length();
        points
            .par_iter()
            .map(|x| {
                let (mut num, mut den) = (0.0, 0.0);
                for ((xj, wj), pj) in p.x[..fluid].iter().zip(&p.omega).zip(&pressure) {
                    let r = self.domain.minimum_image(x - xj).norm();
                    if r < support {
                        let w = wj * self.engine.kernel_value(r);
                        num += w * pj;
                        den += w;
                    }
                }
                if den > 0.0 { num / den } else { f64::NAN }
            })
            .collect()
    }

    /// Pressure on wall sensors at `points` (on a wall surface): the normal force the walls
    /// took from the fluid in the last stage, weighted over a window of `radius` along the
    /// wall (crate::boundary::sensors); 0 on a dry wall.
    pub fn wall_pressure(&self, points: &[Vector<D>], radius: f64) -> Vec<f64> {
        let loads = self.engine.wall_loads(&self.particles.x);
        points
            .par_iter()
            .map(|s| match self.engine.walls().face_normal(s) {
                Some(n) => {
                    sensors::wall_pressure(&loads, s, &n, radius, |d| self.domain.minimum_image(d))
                }
                None => 0.0,
            })
            .collect()
    }

    /// The surge front along `axis` in the direction of `sign` (±1): the largest coordinate of
    /// any fluid particle centre, or with −1 the smallest (with two fluids, of any particle
    /// mostly of the first material, Y > ½).
    pub fn front(&self, axis: usize, sign: f64) -> f64 {
        let p = &self.particles;
        let furthest = (0..p.fluid_count())
            .into_par_iter()
            .filter(|&i| p.mass_fraction(i) > 0.5)
            .map(|i| sign * p.x[i][axis])
            .reduce(|| f64::NEG_INFINITY, f64::max);
        sign * furthest
    }

    /// Free-surface height on the vertical line (last axis) through the horizontal position
    /// `at`: the highest point of the line where the particles' kernel-weighted volume
    /// φ(z) = Σ_j ω_j W(|x − x_j|, h) over the water and the walls is ½, the level where the
    /// water thins to half. A wave gauge does not see spray: a lone particle above the water
    /// reaches φ ≈ 0.14 and does not count (the highest particle centre, read before, stood
    /// 2–3 Δx above the experiment's level in the 3D dam break). The walls count so that a film
    /// on a floor reads its thickness and a dry floor about 0. With two fluids the water is the
    /// first material (Y > ½). NaN where no water is within 2h of the line.
    pub fn surface_height(&self, at: &[f64]) -> f64 {
        let p = &self.particles;
        let h = self.engine.smoothing_length();
        let support = 2.0 * h;
        let fluid = p.fluid_count();
        let mut base = Vector::<D>::zeros();
        for (b, a) in base.iter_mut().zip(at) {
            *b = *a;
        }
        // The particles within the support of the line, in index order (a deterministic sum).
        let near: Vec<(usize, Vector<D>)> = (0..p.len())
            .into_par_iter()
            .filter(|&i| i >= fluid || p.mass_fraction(i) > 0.5)
            .filter_map(|i| {
                // Offsets across the line by the minimum image, heights as they are.
                let mut d = self.domain.minimum_image(p.x[i] - base);
                d[D - 1] = p.x[i][D - 1];
                let across: f64 = (0..D - 1).map(|a| d[a] * d[a]).sum();
                (across < support * support).then_some((i, d))
            })
            .collect();
        let water = near
            .iter()
            .filter(|(i, _)| *i < fluid)
            .map(|(_, d)| d[D - 1]);
        let (low, top) = water.fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), z| {
            (lo.min(z), hi.max(z))
        });
        if top == f64::NEG_INFINITY {
            return f64::NAN;
        }
        let phi = |z: f64| -> f64 {
            near.iter()
                .map(|(i, d)| {
                    let mut r = *d;
                    r[D - 1] -= z;
                    let r = r.norm();
                    if r < support {
                        p.omega[*i] * self.engine.kernel_value(r)
                    } else {
                        0.0
                    }
                })
                .sum()
        };
        // Down from above the highest water particle (φ = 0 there) in steps of h/8 to the first
        // φ ≥ ½, then bisection to 10⁻⁶ h.
        let step = h / 8.0;
        let mut above = top + support;
        let mut below = above - step;
        while phi(below) < 0.5 {
            if below < low - support {
                return f64::NAN;
            }
            above = below;
            below -= step;
        }
        while above - below > 1e-6 * h {
            let mid = 0.5 * (above + below);
            if phi(mid) < 0.5 {
                above = mid
            } else {
                below = mid
            }
        }
        0.5 * (above + below)
    }

    /// Number of neighbours of each particle at the last evaluation.
    pub fn neighbour_counts(&self) -> Vec<usize> {
        let nl = &self.engine.workspace().neighbours;
        (0..nl.len().min(self.particles.len()))
            .map(|i| nl.count(i))
            .collect()
    }

    /// Conserved totals, extremes and shape measures of the fluid at the current time
    /// (docs/theory.md (10.1), with e(ρ) of (3.1)); wall particles do not count.
    pub fn diagnostics(&self) -> Diagnostics<D> {
        let p = &self.particles;
        let g = self.engine.gravity().unwrap_or_else(Vector::<D>::zeros);
        let n = p.fluid_count();
        let m: Vec<f64> = (0..n).into_par_iter().map(|i| p.mass(i)).collect();
        let shape = Shape::of(&p.x[..n], &p.v[..n], &m);
        let internal = deterministic_sum(n, |i| {
            m[i] * self.engine.specific_energy(p.rho[i], p.mass_fraction(i))
        });
        let first_fluid_mass =
            (!p.y.is_empty()).then(|| deterministic_sum(n, |i| p.omega[i] * p.rho[i] * p.y[i]));
        let potential = deterministic_sum(n, |i| -m[i] * g.dot(&p.x[i]));
        let (rho_min, rho_max) = p.rho[..n]
            .par_iter()
            .fold(
                || (f64::INFINITY, f64::NEG_INFINITY),
                |(lo, hi), &r| (lo.min(r), hi.max(r)),
            )
            .reduce(
                || (f64::INFINITY, f64::NEG_INFINITY),
                |a, b| (a.0.min(b.0), a.1.max(b.1)),
            );
        Diagnostics {
            time: self.time,
            step: self.step,
            mass: shape.mass,
            volume: deterministic_sum(n, |i| p.omega[i]),
            first_fluid_mass,
            momentum: shape.momentum,
            kinetic: shape.kinetic,
            energy: shape.kinetic + internal + potential,
            rho_min,
            rho_max,
            angular_momentum: shape.angular_momentum,
            r_max: shape.r_max,
            aspect_ratio: shape.aspect_ratio,
        }
    }
}

/// 0 ≤ Y ≤ 1 up to round-off (the upwinded partial fluxes keep it there under Δt_ρ).
fn valid_fraction<const D: usize>(u: &State<D>, i: usize) -> bool {
    let (m1, m) = (u.partial[i], u.mass[i]);
    let slack = 1e-12 * m;
    m1.is_finite() && m1 >= -slack && m1 <= m + slack
}

fn valid<const D: usize>(u: &State<D>, i: usize) -> bool {
    let (m, w) = (u.mass[i], u.omega[i]);
    m > 0.0
        && m.is_finite()
        && w > 0.0
        && w.is_finite()
        && (m / w).is_finite()
        && u.momentum[i].iter().all(|c| c.is_finite())
        && u.x[i].iter().all(|c| c.is_finite())
        && (u.partial.is_empty() || valid_fraction(u, i))
}

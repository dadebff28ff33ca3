//! The step size: the Courant rule of the Riemann scheme, the geometric rule of γ-SPH-ALE, and
//! the limits every run obeys (gravity, viscosity, positivity, a cap, landing on a target time).

use crate::scheme::StageInfo;

/// How Δt follows from the particle set.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepRule {
    /// Δt = cfl · h / (max_i c_i + max_i |v_i − v0_i|), the two maxima taken separately: the
    /// Courant rule of the Riemann scheme (docs/theory.md (9.4)).
    Courant,
    /// Δt = cfl · h / (C c_max) with C = h max_i Σ_j ω_j |∇W_ij| measured on the particle set,
    /// or its lattice value ([`TimeStepControl::lattice_constant`]): the γ-SPH-ALE rule,
    /// cfl = 0.15 in the talk (Collé & Vila 2017; docs/theory.md (9.5), §2.6, §5.10).
    Geometric,
}

/// Time-step control; under gravity also Δt ≤ 0.25 √(h/|g|), with the β dissipation Δt ≤ 1.5
/// h/(C βU), and always Δt ≤ half the previous step's positivity limit Δt_ρ and ≤ 1/(2 × the
/// stage's largest compression rate) (docs/theory.md (5.8), (5.8b), (9.6)).
#[derive(Clone, Copy, Debug)]
pub struct TimeStepControl {
    /// Which rule.
    pub rule: StepRule,
    /// Its Courant number.
    pub cfl: f64,
    /// Optional hard cap on Δt.
    pub max_dt: Option<f64>,
    /// C on the lattice of the case's kernel and h/Δx
    /// (`operators::kernel::lattice_geometric_constant`): the β limit's C always, and the
    /// geometric rule's where `lattice_rule` is set.
    pub lattice_constant: f64,
    /// Whether the geometric rule uses `lattice_constant` instead of the C measured at each
    /// stage (`time.geometric_constant = "lattice"`, docs/theory.md §2.6).
    pub lattice_rule: bool,
}

/// Δt · C · βU / h at which the velocity-residual dissipation (β) of the γ flux may step: the
/// hydrostatic tank (β = 50) ran at 1.5 and 2.0 and lost positivity at 2.5 (docs/theory.md §9.3).
const DISSIPATION_NUMBER: f64 = 1.5;

/// Which limit set the step size (what a user reads to see why a run takes many steps).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StepLimit {
    /// The step rule, (9.4) or (9.5).
    Rule,
    /// The γ flux's velocity-residual dissipation β (docs/theory.md §5.6, §9.3).
    Dissipation,
    /// 0.25 √(h/|g|).
    Gravity,
    /// 0.125 h²/ν.
    Viscosity,
    /// `time.max_dt`.
    Cap,
    /// Half the previous step's positivity limit Δt_ρ (5.8).
    Positivity,
    /// This stage's largest compression rate: a step at most halves a volume (5.8b).
    Compression,
    /// Landing on an output or end time (9.7).
    Target,
}

impl StepLimit {
    /// Lower-case name, as output and the Python API show it.
    pub fn name(self) -> &'static str {
        match self {
            StepLimit::Rule => "rule",
            StepLimit::Dissipation => "dissipation",
            StepLimit::Gravity => "gravity",
            StepLimit::Viscosity => "viscosity",
            StepLimit::Cap => "max_dt",
            StepLimit::Positivity => "positivity",
            StepLimit::Compression => "compression",
            StepLimit::Target => "target",
        }
    }
}

/// Everything the step-size choice reads, so it can run inside the scheme's evaluation.
pub struct StepChoice {
    /// The case's rule and its constants.
    pub control: TimeStepControl,
    /// The smoothing length h.
    pub h: f64,
    /// |g|, if there is gravity.
    pub gravity: Option<f64>,
    /// The largest kinematic viscosity, if the scheme is viscous.
    pub viscous: Option<f64>,
    /// The positivity limit Δt_ρ of this stage.
    pub dt_rho: f64,
    /// Time left to the target (an output or the end).
    pub remaining: f64,
}

impl StepChoice {
    /// Whether the step is set from the C measured on the stage's particles (the geometric rule
    /// without `lattice_rule`), which the stage then measures.
    pub fn reads_measured_constant(&self) -> bool {
        self.control.rule == StepRule::Geometric && !self.control.lattice_rule
    }

    /// C of the geometric rule at this stage: the measured one where the stage has it.
    fn geometric_constant(&self, info: &StageInfo) -> f64 {
        match info.c_geom {
            Some(c) if !self.control.lattice_rule => c.max(1e-300),
            _ => self.control.lattice_constant,
        }
    }

    /// The step size, the limit that set it, and whether it lands exactly on the target time.
    pub fn choose(&self, info: &StageInfo) -> (f64, StepLimit, bool) {
        let c = &self.control;
        let rule = match c.rule {
            StepRule::Courant => c.cfl * self.h / (info.c_max + info.w_max),
            StepRule::Geometric => c.cfl * self.h / (self.geometric_constant(info) * info.c_max),
        };
        let dissipation = (info.dissipation_speed > 0.0)
            .then(|| DISSIPATION_NUMBER * self.h / (c.lattice_constant * info.dissipation_speed));
        let limits = [
            (StepLimit::Dissipation, dissipation),
            (
                StepLimit::Gravity,
                self.gravity
                    .filter(|&g| g > 0.0)
                    .map(|g| 0.25 * (self.h / g).sqrt()),
            ),
            (StepLimit::Viscosity, self.viscous),
            (StepLimit::Cap, c.max_dt),
            // Half: the limit lags a step, and at Δt = Δt_ρ a particle draining at a steady
            // rate empties exactly, its mass zero to round-off of either sign.
            (StepLimit::Positivity, Some(0.5 * self.dt_rho)),
            (
                StepLimit::Compression,
                (info.compression > 0.0).then(|| 0.5 / info.compression),
            ),
        ];
        let (mut dt, mut limit) = (rule, StepLimit::Rule);
        for (which, value) in limits {
            if let Some(v) = value.filter(|&v| v < dt) {
                (dt, limit) = (v, which);
            }
        }
        // Land exactly on the target instead of leaving a sliver step behind.
        let remaining = self.remaining;
        if remaining <= dt {
            (remaining, StepLimit::Target, true)
        } else if remaining < 2.0 * dt {
            (0.5 * remaining, StepLimit::Target, false)
        } else {
            (dt, limit, false)
        }
    }
}

//! The case-file schema: what a TOML case may contain (unknown keys are rejected).

use serde::{Deserialize, Serialize};

/// A whole case file.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct CaseSpec {
    /// Case name (defaults to the file stem); names the output file.
    pub name: Option<String>,
    /// Free text.
    pub description: Option<String>,
    /// 2 or 3.
    pub dimension: usize,
    /// The computational box.
    pub domain: DomainSpec,
    /// Particle spacing and smoothing length.
    pub resolution: ResolutionSpec,
    /// Smoothing kernel.
    #[serde(default)]
    pub kernel: KernelSpec,
    /// Equation of state of a one-fluid case (two-fluid cases give `[[material]]` tables).
    pub eos: Option<EosSpec>,
    /// The fluids of a two-fluid case, each with its equation of state and viscosity
    /// (docs/theory.md §13); `[[fluid]]` blocks and regions assign them by name.
    #[serde(default)]
    pub material: Vec<MaterialSpec>,
    /// Numerical scheme.
    #[serde(default)]
    pub scheme: SchemeSpec,
    /// End time, integrator, output cadence.
    pub time: TimeSpec,
    /// Gravity (absent: none).
    pub gravity: Option<GravitySpec>,
    /// Laminar viscosity (absent: inviscid).
    pub viscosity: Option<ViscositySpec>,
    /// Blocks of fluid particles.
    #[serde(default)]
    pub fluid: Vec<FluidSpec>,
    /// Solid walls (absent: none).
    #[serde(default)]
    pub wall: Vec<WallSpec>,
    /// Time series written during the run (absent: none).
    pub monitor: Option<MonitorSpec>,
}

/// `[monitor]`: a CSV time series of the diagnostics and of probe pressures, sampled more
/// often than the full outputs.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MonitorSpec {
    /// Time between rows; a row is written at the end of the first step at or past each
    /// sample time, so monitoring never changes the time steps.
    pub every: f64,
    /// Points where the pressure is Shepard-interpolated, p = Σ ω_j p_j W_j / Σ ω_j W_j.
    #[serde(default)]
    pub pressure: Vec<Vec<f64>>,
    /// Wall pressure sensors: points on a wall surface where the normal force the wall takes
    /// from the fluid is read per unit area (crate::boundary::sensors) — what a transducer measures.
    #[serde(default)]
    pub wall_pressure: Vec<Vec<f64>>,
    /// Radius of the sensors' window along the wall (absent: the kernel support 2h).
    pub sensor_radius: Option<f64>,
    /// The surge front in this direction (`"x"`, `"-x"`, …): the coordinate of the fluid
    /// particle furthest along it (two-fluid cases: of the first `[[material]]`).
    pub front: Option<Direction>,
    /// Free-surface height at these horizontal positions (D − 1 coordinates each): the highest
    /// level on the vertical line there where the particles' kernel-weighted volume is ½
    /// (`Simulation::surface_height`).
    #[serde(default)]
    pub height: Vec<Vec<f64>>,
}

/// A direction along a coordinate axis, `"x"` or `"-x"` (and y, z).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
pub enum Direction {
    /// +x.
    #[serde(rename = "x")]
    X,
    /// +y.
    #[serde(rename = "y")]
    Y,
    /// +z.
    #[serde(rename = "z")]
    Z,
    /// −x.
    #[serde(rename = "-x")]
    MinusX,
    /// −y.
    #[serde(rename = "-y")]
    MinusY,
    /// −z.
    #[serde(rename = "-z")]
    MinusZ,
}

impl Direction {
    /// The axis index.
    pub fn axis(self) -> usize {
        self as usize % 3
    }

    /// +1 or −1.
    pub fn sign(self) -> f64 {
        if (self as usize) < 3 { 1.0 } else { -1.0 }
    }

    /// Its name in case files: `x`, `-x`, ….
    pub fn name(self) -> &'static str {
        ["x", "y", "z", "-x", "-y", "-z"][self as usize]
    }

    /// Its name in monitor columns: `x`, or `neg_x` for −x.
    pub fn label(self) -> String {
        self.name().replace('-', "neg_")
    }
}

/// `[domain]`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct DomainSpec {
    /// Lower corner.
    pub min: Vec<f64>,
    /// Upper corner.
    pub max: Vec<f64>,
    /// Periodic axes (default: none).
    pub periodic: Option<Vec<bool>>,
}

/// `[resolution]`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ResolutionSpec {
    /// Lattice spacing Δx.
    pub dx: f64,
    /// h/Δx (default 1.33; docs/theory.md §2.1 recommends 1.33–2).
    #[serde(default = "default_h_over_dx")]
    pub h_over_dx: f64,
}

fn default_h_over_dx() -> f64 {
    1.33
}

/// `[kernel]`.
#[derive(Clone, Debug, Default, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct KernelSpec {
    /// Kernel shape.
    #[serde(rename = "type", default)]
    pub kind: KernelKind,
}

/// Kernel shapes.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum KernelKind {
    /// Wendland C2 (default).
    #[default]
    WendlandC2,
    /// Wendland C4.
    WendlandC4,
    /// Cubic B-spline.
    CubicSpline,
}

/// `[eos]`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum EosSpec {
    /// Tait/Cole.
    Tait {
        /// Reference density ρ0.
        rho0: f64,
        /// Sound speed at ρ0.
        c0: f64,
        /// Exponent (default 7).
        #[serde(default = "default_tait_gamma")]
        gamma: f64,
        /// Background pressure (default 0: free surfaces need 0).
        #[serde(default)]
        background_pressure: f64,
    },
    /// Linear (stiffened).
    Linear {
        /// Reference density ρ0.
        rho0: f64,
        /// Sound speed.
        c0: f64,
        /// Pressure at ρ0 (default 0).
        #[serde(default)]
        p0: f64,
    },
    /// Isentropic ideal gas.
    IdealGas {
        /// Reference density.
        rho0: f64,
        /// Pressure at ρ0.
        p0: f64,
        /// Heat-capacity ratio (default 1.4).
        #[serde(default = "default_gas_gamma")]
        gamma: f64,
    },
}

fn default_tait_gamma() -> f64 {
    7.0
}
fn default_gas_gamma() -> f64 {
    1.4
}

/// `[scheme]`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct SchemeSpec {
    /// Numerical flux.
    pub flux: FluxKind,
    /// Reconstruction of the Riemann states.
    pub reconstruction: ReconstructionKind,
    /// MUSCL slope limiter.
    pub limiter: LimiterKind,
    /// Use A_ij = ½(B_i + B_j)∇W_ij (true) or ∇W_ij.
    pub renormalisation: bool,
    /// λ_min below which B_i = I (docs/theory.md (2.6)).
    pub renormalisation_clamp: f64,
    /// λ_min below which MUSCL falls back to first order (docs/theory.md §4.2).
    pub surface_lambda: f64,
    /// Transport velocity.
    pub transport: TransportKind,
    /// XSPH ε.
    pub xsph_epsilon: f64,
    /// γ of γ-SPH-ALE (acoustic normalisation for the pair variant; talk range 0.68–0.98).
    pub gamma: f64,
    /// α of γ-SPH-ALE (talk range 0.5–1.16).
    pub alpha: f64,
    /// β of γ-SPH-ALE's velocity-residual dissipation (0: off; crate::flux::gamma).
    pub beta: f64,
    /// MUSCL-HLLC with Thornber et al.'s low-Mach velocity reconstruction (crate::flux::hllc):
    /// for flows driven at M ≪ 1, not for fluid at rest. γ-SPH-ALE ignores it.
    pub low_mach: bool,
    /// Where the γ term lives.
    pub gamma_variant: GammaVariantKind,
    /// How γ-SPH-ALE transports ρ and ρv across the pair interface.
    pub transported: TransportedKind,
    /// Shifting: R of the anti-clumping term.
    pub shift_r: f64,
    /// Shifting: exponent n of the anti-clumping term.
    pub shift_exponent: i32,
    /// Shifting: |δv_s| ≤ shift_clamp · U_max.
    pub shift_clamp: f64,
    /// Shifting: [λ_low, λ_high] free-surface thresholds (default: derived from the lattice
    /// values of the kernel at this h/Δx, docs/theory.md §2.4, §6.4).
    pub shift_lambda: Option<[f64; 2]>,
    /// Shifting: the volume a neighbour counts with (crate::transport::ShiftWeight).
    pub shift_weight: ShiftWeightKind,
    /// Shifting, two fluids: what is left of the shift next to the other fluid.
    pub shift_interface: ShiftInterfaceKind,
    /// Relaxation time τ (s) of each particle's volume towards a kernel sum of one
    /// (docs/theory.md §1.7); none by default. For fluid that fills its container.
    pub volume_relaxation: Option<f64>,
}

impl Default for SchemeSpec {
    fn default() -> Self {
        Self {
            flux: FluxKind::Hllc,
            reconstruction: ReconstructionKind::Muscl,
            limiter: LimiterKind::VanLeer,
            renormalisation: true,
            renormalisation_clamp: 0.4,
            surface_lambda: 0.75,
            transport: TransportKind::Lagrangian,
            xsph_epsilon: 0.5,
            gamma: 0.8,
            alpha: 0.8,
            beta: 0.0,
            low_mach: false,
            gamma_variant: GammaVariantKind::Pair,
            transported: TransportedKind::Upwind,
            shift_r: 0.2,
            shift_exponent: 4,
            shift_clamp: 0.4,
            shift_lambda: None,
            shift_weight: ShiftWeightKind::Volume,
            shift_interface: ShiftInterfaceKind::Free,
            volume_relaxation: None,
        }
    }
}

/// Numerical fluxes.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum FluxKind {
    /// MUSCL-HLLC Riemann flux (docs/theory.md §4).
    Hllc,
    /// γ-SPH-ALE (Collé, Limido & Vila 2019; docs/theory.md §5).
    Gamma,
}

/// γ-term variants (docs/theory.md §5.2).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum GammaVariantKind {
    /// V2, pair-compact (primary).
    Pair,
    /// V1, particle-level (comparison).
    Particle,
}

/// Transported values of γ-SPH-ALE.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum TransportedKind {
    /// Upwind particle values.
    Upwind,
    /// Limited reconstruction from the upwind particle.
    UpwindMuscl,
    /// Pair mean.
    Centred,
}

/// Time-step rules.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum StepRuleKind {
    /// cfl · h / max(c + |v − v0|).
    Courant,
    /// cfl · h / (C c_max).
    Geometric,
}

/// Which C the geometric rule uses (docs/theory.md §2.6).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum GeometricConstantKind {
    /// h max_i Σ_j ω_j |∇W_ij| on the particle set at every stage.
    Measured,
    /// Its value on the lattice of the case's kernel and h/Δx, for the whole run.
    Lattice,
}

/// Reconstructions.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ReconstructionKind {
    /// Piecewise constant.
    FirstOrder,
    /// Limited linear (docs/theory.md §4.2).
    Muscl,
}

/// Slope limiters.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum LimiterKind {
    /// minmod.
    Minmod,
    /// van Leer.
    VanLeer,
}

/// Transport velocities.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum TransportKind {
    /// v0 = v.
    Lagrangian,
    /// v0 = 0.
    Eulerian,
    /// XSPH.
    Xsph,
    /// Particle shifting (docs/theory.md §6.3–6.7).
    Shifting,
}

/// The volume a neighbour counts with in the shifting sum.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ShiftWeightKind {
    /// Its own volume ω_j (docs/theory.md §6.5).
    Volume,
    /// The lattice volume Δx^D for all.
    Uniform,
}

/// Two fluids: the shift of a particle with a neighbour of the other fluid
/// (crate::transport::InterfaceShift).
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum ShiftInterfaceKind {
    /// The whole shift, across the interface too.
    Free,
    /// None: the particle is Lagrangian.
    Lagrangian,
}

/// `[time]`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct TimeSpec {
    /// End time.
    pub end: f64,
    /// Time between outputs (default: only the start and the end).
    pub output_interval: Option<f64>,
    /// Integrator (default SSP-RK2 for HLLC, forward Euler for γ-SPH-ALE).
    pub integrator: Option<IntegratorKind>,
    /// Step rule (default `courant` for HLLC, `geometric` for γ-SPH-ALE).
    pub step_rule: Option<StepRuleKind>,
    /// Courant number of the rule (default 0.6 for `courant`, 0.3 for `geometric`): one number,
    /// or one per flux (`{ gamma = 0.5 }`), since the two schemes' steps differ.
    pub cfl: Option<CflSpec>,
    /// C of the geometric rule: `measured` (default) or `lattice`.
    pub geometric_constant: Option<GeometricConstantKind>,
    /// Optional cap on Δt.
    pub max_dt: Option<f64>,
}

/// `time.cfl`: one Courant number for whichever flux the case runs, or one per flux, so that a
/// case file can set γ-SPH-ALE's step and still run MUSCL-HLLC at its own with
/// `--set scheme.flux=hllc`.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(
    untagged,
    expecting = "a Courant number, or one per flux as a table with the keys `gamma` and `hllc`, e.g. { gamma = 0.5 }"
)]
pub enum CflSpec {
    /// The same number for both fluxes.
    All(f64),
    /// Per flux; a flux left out keeps its rule's default.
    PerFlux(PerFluxCfl),
}

impl CflSpec {
    /// The number given for `flux`, if any.
    pub fn for_flux(&self, flux: FluxKind) -> Option<f64> {
        match (self, flux) {
            (Self::All(cfl), _) => Some(*cfl),
            (Self::PerFlux(per), FluxKind::Gamma) => per.gamma,
            (Self::PerFlux(per), FluxKind::Hllc) => per.hllc,
        }
    }

    /// Every number given, with its key (for validation: also the flux a run does not use).
    pub fn entries(&self) -> Vec<(&'static str, f64)> {
        match self {
            Self::All(cfl) => vec![("time.cfl", *cfl)],
            Self::PerFlux(per) => [("time.cfl.gamma", per.gamma), ("time.cfl.hllc", per.hllc)]
                .into_iter()
                .filter_map(|(key, cfl)| cfl.map(|cfl| (key, cfl)))
                .collect(),
        }
    }
}

/// `time.cfl = { gamma = …, hllc = … }`.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PerFluxCfl {
    /// γ-SPH-ALE's.
    pub gamma: Option<f64>,
    /// MUSCL-HLLC's.
    pub hllc: Option<f64>,
}

impl CaseSpec {
    /// The integrator, defaulted by flux: forward Euler is part of γ-SPH-ALE
    /// (docs/theory.md §5.8, §9.1).
    pub fn integrator(&self) -> IntegratorKind {
        self.time.integrator.unwrap_or(match self.scheme.flux {
            FluxKind::Hllc => IntegratorKind::SspRk2,
            FluxKind::Gamma => IntegratorKind::Euler,
        })
    }

    /// The time-step rule, defaulted by flux.
    pub fn step_rule(&self) -> StepRuleKind {
        self.time.step_rule.unwrap_or(match self.scheme.flux {
            FluxKind::Hllc => StepRuleKind::Courant,
            FluxKind::Gamma => StepRuleKind::Geometric,
        })
    }

    /// The Courant number of the case's flux, defaulted by rule. The talk's γ-SPH-ALE value is
    /// 0.15; 0.3 halves the steps with every validation case passing (the step scales
    /// γ-SPH-ALE's α term; at 0.5 the low-Mach rotating patch gains kinetic energy, while the dam
    /// breaks, whose case files set 0.5, keep their measures), and MUSCL-HLLC with SSP-RK2 runs at
    /// 0.6 (docs/theory.md §5.8, §9.2, docs/performance.md).
    pub fn cfl(&self) -> f64 {
        let given = self.time.cfl.and_then(|c| c.for_flux(self.scheme.flux));
        given.unwrap_or(match self.step_rule() {
            StepRuleKind::Courant => 0.6,
            StepRuleKind::Geometric => 0.3,
        })
    }
}

/// Integrators.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum IntegratorKind {
    /// Forward Euler.
    Euler,
    /// SSP-RK2.
    SspRk2,
    /// SSP-RK3.
    SspRk3,
}

/// `[gravity]`.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct GravitySpec {
    /// Acceleration vector.
    pub g: Vec<f64>,
}

/// `[viscosity]`: laminar (Morris) viscosity.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct ViscositySpec {
    /// Kinematic viscosity ν [m²/s] (water 1e-6).
    pub nu: f64,
}

/// One `[[material]]`: a named fluid.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct MaterialSpec {
    /// The name blocks and regions refer to.
    pub name: String,
    /// Its equation of state.
    pub eos: EosSpec,
    /// Its kinematic viscosity ν [m²/s] (absent: inviscid).
    pub nu: Option<f64>,
}

/// A horizontal surface with an optional sine wave along the first axis,
/// height = level + amplitude · sin(2π x / wavelength) (the last axis is vertical).
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct SurfaceSpec {
    /// Mean height.
    pub level: f64,
    /// Amplitude of the wave (default 0: flat).
    #[serde(default)]
    pub amplitude: f64,
    /// Its wavelength (needed with an amplitude).
    pub wavelength: Option<f64>,
}

impl SurfaceSpec {
    /// The surface's height above the horizontal position `x0` (first axis).
    pub fn height(&self, x0: f64) -> f64 {
        match self.wavelength {
            Some(l) => self.level + self.amplitude * (2.0 * std::f64::consts::PI * x0 / l).sin(),
            None => self.level,
        }
    }
}

/// One `[[fluid]]` block: a box filled on a lattice at spacing Δx.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct FluidSpec {
    /// The `[[material]]` of its particles (two-fluid cases; regions may assign another).
    pub material: Option<String>,
    /// Lower corner.
    pub min: Vec<f64>,
    /// Upper corner.
    pub max: Vec<f64>,
    /// Uniform density (default ρ0 unless `pressure` is given).
    pub density: Option<f64>,
    /// Uniform pressure (alternative to `density`).
    pub pressure: Option<f64>,
    /// Uniform velocity (default 0).
    pub velocity: Option<Vec<f64>>,
    /// A named analytic profile that sets pressure and/or velocity.
    pub profile: Option<ProfileSpec>,
    /// Piecewise overrides: later regions win inside their box.
    #[serde(default)]
    pub region: Vec<RegionSpec>,
}

/// One `[[wall]]`: fixed wall particles on the fluid's lattice, as many layers deep as the
/// kernel reaches; their normals follow from the geometry.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum WallSpec {
    /// The walls of a rectangular tank whose inside is [min, max] (corners included).
    Tank {
        /// Lower corner of the inside.
        min: Vec<f64>,
        /// Upper corner of the inside.
        max: Vec<f64>,
        /// Sides left open, e.g. `["y_max"]` for an open top.
        #[serde(default)]
        open: Vec<Side>,
        /// Slip condition (default free slip).
        #[serde(default)]
        slip: SlipKind,
        /// Dummy particles (default) or mirror images of the fluid.
        #[serde(default)]
        model: WallModel,
    },
    /// An unbounded planar mirror wall through `through` (2 points in 2D, 3 in 3D); the fluid
    /// is on one side of it, and its normal points there.
    Plane {
        /// Points of the plane.
        through: Vec<Vec<f64>>,
        /// Slip condition (default free slip).
        #[serde(default)]
        slip: SlipKind,
    },
    /// A solid rectangular block [min, max] (an obstacle).
    Block {
        /// Lower corner.
        min: Vec<f64>,
        /// Upper corner.
        max: Vec<f64>,
        /// Slip condition (default free slip).
        #[serde(default)]
        slip: SlipKind,
    },
}

/// A side of a box.
#[derive(Clone, Copy, Debug, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Side {
    /// x = min.
    XMin,
    /// x = max.
    XMax,
    /// y = min.
    YMin,
    /// y = max.
    YMax,
    /// z = min.
    ZMin,
    /// z = max.
    ZMax,
}

impl FluidSpec {
    /// The 2^d corners of the block in `d` dimensions (its particles lie inside them).
    pub fn corners(&self, d: usize) -> impl Iterator<Item = Vec<f64>> + '_ {
        (0..1usize << d).map(move |corner| {
            (0..d)
                .map(|a| {
                    if corner >> a & 1 == 1 {
                        self.max[a]
                    } else {
                        self.min[a]
                    }
                })
                .collect()
        })
    }
}

impl Side {
    /// (axis, whether it is the upper side).
    pub fn axis(self) -> (usize, bool) {
        match self {
            Side::XMin => (0, false),
            Side::XMax => (0, true),
            Side::YMin => (1, false),
            Side::YMax => (1, true),
            Side::ZMin => (2, false),
            Side::ZMax => (2, true),
        }
    }
}

/// How a tank's walls are made.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum WallModel {
    /// Fixed dummy particles with the extrapolated pressure (crate::boundary::walls).
    #[default]
    Particles,
    /// Mirror images of the fluid, made at every stage (crate::boundary::mirror).
    Mirror,
}

/// Wall slip conditions.
#[derive(Clone, Copy, Debug, Default, Deserialize, Serialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum SlipKind {
    /// Free slip (default: inviscid cases).
    #[default]
    Free,
    /// No slip.
    NoSlip,
}

/// A `[[fluid.region]]` override.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub struct RegionSpec {
    /// Lower corner (inclusive).
    pub min: Vec<f64>,
    /// Upper corner (exclusive).
    pub max: Vec<f64>,
    /// Density inside.
    pub density: Option<f64>,
    /// Pressure inside.
    pub pressure: Option<f64>,
    /// Velocity inside.
    pub velocity: Option<Vec<f64>>,
    /// The `[[material]]` of the particles inside.
    pub material: Option<String>,
    /// Only the part of the box above this surface.
    pub above: Option<SurfaceSpec>,
    /// Only the part of the box below this surface.
    pub below: Option<SurfaceSpec>,
}

impl RegionSpec {
    /// Whether `x` lies inside: in the box (lower corner inclusive) and on the right side of
    /// its surfaces.
    pub fn contains(&self, x: &[f64]) -> bool {
        let d = x.len();
        (0..d).all(|a| x[a] >= self.min[a] && x[a] < self.max[a])
            && self
                .above
                .as_ref()
                .is_none_or(|s| x[d - 1] > s.height(x[0]))
            && self
                .below
                .as_ref()
                .is_none_or(|s| x[d - 1] <= s.height(x[0]))
    }
}

impl CaseSpec {
    /// Index into `material` of the fluid at `x` in block `block`: the last region containing
    /// `x` that names one, else the block's; `None` where neither does (or the name is unknown).
    pub fn material_at(&self, block: &FluidSpec, x: &[f64]) -> Option<usize> {
        let name = block
            .region
            .iter()
            .rev()
            .find(|r| r.material.is_some() && r.contains(x))
            .and_then(|r| r.material.as_ref())
            .or(block.material.as_ref())?;
        self.material.iter().position(|m| &m.name == name)
    }
}

/// Named analytic initial profiles.
#[derive(Clone, Debug, Deserialize, Serialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum ProfileSpec {
    /// Exact hydrostatic balance below a free surface at height `surface` along −g (needs
    /// `[gravity]`): each particle at depth d = max(0, surface − z) gets the density that solves
    /// Φ(ρ) = Φ(ρ0) + |g| d for the case's EOS, so ρ = ρ0 at the surface and p = p(ρ) of the law,
    /// not the linear p(ρ0) + ρ0 |g| d (docs/theory.md (12.1)).
    Hydrostatic {
        /// Free-surface height (coordinate along −g).
        surface: f64,
    },
    /// Colagrossi's rotating square patch (Colagrossi 2005; docs/theory.md (12.2)):
    /// v = ω(y, −x) about `centre`, pressure from the double Fourier series with p = 0 on the
    /// square's sides.
    RotatingPatch {
        /// Angular velocity ω.
        omega: f64,
        /// Side L.
        side: f64,
        /// Centre (default: origin).
        centre: Option<Vec<f64>>,
    },
    /// The Taylor–Green vortex of period `length` (docs/theory.md (12.3)):
    /// v = U (−cos kx sin ky, sin kx cos ky), k = 2π/L, and its pressure
    /// p = p(ρ0) − ρ0 U²/4 (cos 2kx + cos 2ky), the exact decaying solution of the
    /// incompressible Navier–Stokes equations in a periodic box of side L.
    TaylorGreen {
        /// Peak speed U.
        speed: f64,
        /// Period L (the box side).
        length: f64,
    },
}

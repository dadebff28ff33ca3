//! Particle shifting as a transport velocity: the flow velocity plus a shift down the gradient
//! of the particle concentration, which keeps the particle distribution even.

use super::{TransportInput, TransportVelocity};
use crate::Vector;
use crate::particles::neighbours::Neighbour;
use crate::physics::eos::powi;
use crate::physics::mixture::PURE;
use rayon::prelude::*;

/// The volume V_j a neighbour counts with in the shifting sum.
pub trait ShiftWeight: Copy + Send + Sync + 'static {
    /// (a, b) of V_j = a ω_j + b, from the lattice volume Δx^D: one of them is 0 and the
    /// other 1 or Δx^D, so V_j is exactly ω_j or Δx^D without a branch per pair.
    fn volume_weights(reference: f64) -> (f64, f64);
}

/// V_j = ω_j (docs/theory.md §6.5): the shift evens out the volume-weighted kernel sum
/// Σ_j ω_j W_ij, the partition of unity the fluxes rely on. Sizes are left free: a neighbour
/// with a large ω pushes the others away, its cell widens and the ALE volume equation makes it
/// larger still.
/// Measured: in violent flows the volumes spread apart (tank impact, t √(g/H) = 8: a tenth of
/// the particles below 0.01 Δx², the largest 84 Δx²; docs/validation/dam_break_tank.md).
#[derive(Clone, Copy, Debug, Default)]
pub struct ParticleVolume;

/// V_j = Δx^D: the shift evens out the number density, whatever the particles' volumes, so no
/// volume feeds its own growth (the same tank impact: a tenth below 0.29 Δx², the largest
/// 4.3 Δx², and half the wall-pressure noise). The particles' volumes then agree less well with
/// their spacing; at low Mach number the rotating patch's centre pressure then depends more on
/// the Mach number (docs/validation/rotating_patch.md).
#[derive(Clone, Copy, Debug, Default)]
pub struct UniformVolume;

impl ShiftWeight for ParticleVolume {
    fn volume_weights(_: f64) -> (f64, f64) {
        (1.0, 0.0)
    }
}

impl ShiftWeight for UniformVolume {
    fn volume_weights(reference: f64) -> (f64, f64) {
        (0.0, reference)
    }
}

/// Two fluids: the shift of a particle that has a neighbour of the other fluid
/// (docs/theory.md §6.7). The fluxes see v − v0, so a shift is a mass flux through the
/// particle, upwinded (13.3): where the upwind neighbour is of the other fluid, the particle
/// takes in its mass fraction and the interface smears (the lock exchange: 6–8 mixed particles
/// per column by t = 5 s, docs/validation/two_phase.md). Keeping only the part along the
/// interface, as next to a wall (6.5), does not stop it: the pairs across the interface are
/// oblique to it (at H/Δx = 10, 167 impure particles by t = 1.5 s against 193).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InterfaceShift {
    /// The whole shift.
    Free,
    /// None: the particles next to the interface follow the flow, and the pairs across it,
    /// both Lagrangian, exchange no mass (§13.2).
    Lagrangian,
}

/// The shifting sum of particle i, Σ_j V_j (1 + R (W_ij/W(Δx))^n) ∇W_ij over its fluid and wall
/// neighbours, as data: the scheme's gradient pass adds [`ShiftSum::term`] for each entry of
/// the row it reads anyway (a pass of its own over the rows was a tenth of a dam-break step)
/// and leaves the sum in v0 for [`Shifting`]'s `compute`.
#[derive(Clone, Copy, Debug)]
pub struct ShiftSum {
    /// 1/W(Δx), the kernel at the initial spacing inverted: a product per entry instead of a
    /// division (the divider is the slowest unit the gradient pass uses).
    pub inverse_w_reference: f64,
    /// R of the anti-clumping term.
    pub r: f64,
    /// Its exponent n.
    pub exponent: i32,
    /// V_j = `volume.0` ω_j + `volume.1` ([`ShiftWeight::volume_weights`]).
    pub volume: (f64, f64),
}

impl ShiftSum {
    /// The term of neighbour `nb` (weight `omega_j`).
    #[inline(always)]
    pub fn term<const D: usize>(&self, nb: &Neighbour<D>, omega_j: f64) -> Vector<D> {
        let ratio = nb.w * self.inverse_w_reference;
        let volume = self.volume.0 * omega_j + self.volume.1;
        // The default n = 4 inline; not `f64::powi`, a library call (physics::eos::powi).
        let power = if self.exponent == 4 {
            let r2 = ratio * ratio;
            r2 * r2
        } else {
            powi(ratio, self.exponent)
        };
        nb.grad() * (volume * (1.0 + self.r * power))
    }
}

/// Particle shifting as a transport velocity: the Fickian shift of S. J. Lind et al. (2012),
/// J. Comput. Phys. 231(4), 1499–1523, doi:10.1016/j.jcp.2011.10.027, with the anti-clumping
/// term and free-surface treatment of P. N. Sun et al. (2017), Comput. Methods Appl. Mech.
/// Engrg. 315, 25–49, doi:10.1016/j.cma.2016.10.028 (docs/theory.md §6.3–6.7): v0 = v + δv_s,
/// δv_s,i = −2h U_max Σ_j V_j (1 + R (W_ij/W(Δx))^n) ∇W_ij, |δv_s| ≤ clamp·U_max, with the
/// global speed U_max = max_j |v_j| (a local speed switches the shift off at stagnation
/// points, docs/theory.md §6.3). At free surfaces (λ_min below `lambda_high` where the
/// neighbourhood is cut off, docs/theory.md (6.4)) only the tangential part is kept, and none
/// below `lambda_low`. Next to a wall only the part along the
/// wall is kept: wall particles count in the sum (so the wall does not look like a free
/// surface), but a shift towards or away from the wall would compress the fluid against it or
/// open a gap, since no fluid can follow from the wall side (a closed box with a density pulse
/// gained 85 % of its energy that way). Purely Lagrangian particles clump under tension
/// (docs/theory.md §6.1). The volume V_j a neighbour counts with is the `ShiftWeight` `W`.
#[derive(Clone, Copy, Debug)]
pub struct Shifting<W: ShiftWeight> {
    /// Smoothing length h.
    pub h: f64,
    /// W(Δx), the kernel at the initial spacing.
    pub w_reference: f64,
    /// Δx^D, the lattice's particle volume.
    pub reference_volume: f64,
    /// Which volume V_j a neighbour counts with.
    pub weight: W,
    /// R of the anti-clumping term (0.2).
    pub r: f64,
    /// Its exponent n (4).
    pub exponent: i32,
    /// |δv_s| ≤ clamp · U_max (0.4).
    pub clamp: f64,
    /// No shift below this λ_min (isolated or splashing particles).
    pub lambda_low: f64,
    /// Tangential-only shift below this λ_min (free-surface layers).
    pub lambda_high: f64,
    /// Two fluids: the shift next to the other fluid.
    pub interface: InterfaceShift,
}

impl<W: ShiftWeight> Shifting<W> {
    /// Whether one of i's fluid neighbours has another mass fraction (never for one fluid).
    fn at_interface<const D: usize>(input: &TransportInput<'_, D>, i: usize) -> bool {
        let y = &input.fields.y;
        y.get(i).is_some_and(|&y_i| {
            input
                .neighbours
                .fluid_neighbours(i)
                .iter()
                .any(|nb| (y[nb.j as usize] - y_i).abs() > PURE)
        })
    }
}

/// A kernel sum Σ_j ω_j W_ij below this marks a cut-off neighbourhood (a free surface): the
/// first surface layer has 0.79 (h/Δx = 1.33) or 0.69 (h/Δx = 2), the bulk ≈ 1 however
/// strained. λ_min alone cannot tell the two apart: at the stagnation points of a Taylor–Green
/// vortex the strain drives λ_min below λ_high within t U/L ≈ 0.1, and a surface-only
/// projection there removed exactly the shift that keeps the particles even (L1 error 0.23
/// instead of 0.035 at L/Δx = 25, docs/validation/taylor_green.md).
const CUT_OFF: f64 = 0.9;

impl<W: ShiftWeight, const D: usize> TransportVelocity<D> for Shifting<W> {
    fn name(&self) -> &'static str {
        "shifting"
    }
    fn compute(&self, input: &TransportInput<'_, D>, v0: &mut [Vector<D>]) {
        let f = input.fields;
        let u_max = f.v.par_iter().map(|v| v.norm()).reduce(|| 0.0, f64::max);
        let nl = input.neighbours;
        v0.par_iter_mut().enumerate().for_each(|(i, out)| {
            let lambda = f.lambda[i];
            if (lambda < self.lambda_low && f.shepard[i] < CUT_OFF) || u_max == 0.0 {
                *out = f.v[i];
                return;
            }
            // The gradient pass left the shifting sum in v0 (`pair_sum`).
            let mut shift = *out * (-2.0 * self.h * u_max);
            let limit = self.clamp * u_max;
            let norm = shift.norm();
            if norm > limit {
                shift *= limit / norm;
            }
            // Near a free surface: i's own neighbourhood or a fluid neighbour's is cut off.
            let cut_off = || {
                f.shepard[i] < CUT_OFF
                    || nl
                        .fluid_neighbours(i)
                        .iter()
                        .any(|nb| f.shepard[nb.j as usize] < CUT_OFF)
            };
            if lambda < self.lambda_high && cut_off() {
                let n = f.normal[i];
                shift -= n * shift.dot(&n);
            }
            if let Some(wall) = f.wall_normal.get(i) {
                shift -= wall * shift.dot(wall);
            }
            if self.interface == InterfaceShift::Lagrangian && Self::at_interface(input, i) {
                shift = Vector::<D>::zeros();
            }
            *out = f.v[i] + shift;
        });
    }

    fn pair_sum(&self) -> Option<ShiftSum> {
        Some(ShiftSum {
            inverse_w_reference: 1.0 / self.w_reference,
            r: self.r,
            exponent: self.exponent,
            volume: W::volume_weights(self.reference_volume),
        })
    }
}

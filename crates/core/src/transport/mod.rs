//! Transport velocity v0: the velocity at which particles (the ALE frame) move
//! (docs/theory.md §6).
//!
//! The fluxes see v − v0, so any choice is consistent; it only decides where the particles go.

use crate::Vector;
use crate::particles::neighbours::NeighbourList;
use crate::scheme::fields::Fields;

mod shifting;
mod xsph;

pub use shifting::{
    InterfaceShift, ParticleVolume, ShiftSum, ShiftWeight, Shifting, UniformVolume,
};
pub use xsph::Xsph;

/// What a transport-velocity model can read (λ_min and normals are those of this stage).
pub struct TransportInput<'a, const D: usize> {
    /// Current fields (ρ, v, …).
    pub fields: &'a Fields<D>,
    /// Particle weights ω.
    pub omega: &'a [f64],
    /// Neighbours (with kernel values) of the current stage.
    pub neighbours: &'a NeighbourList<D>,
}

/// A transport-velocity model, evaluated once per stage for all particles.
pub trait TransportVelocity<const D: usize>: Send + Sync {
    /// Name in case files and output.
    fn name(&self) -> &'static str;
    /// Writes v0_i of the first `v0.len()` particles, the fluid ones (walls do not move).
    fn compute(&self, input: &TransportInput<'_, D>, v0: &mut [Vector<D>]);
    /// The sum over each particle's row that the model needs, made by the scheme's gradient
    /// pass, which reads the same rows: `compute` then finds particle i's sum in `v0[i]` on
    /// entry (None: the model needs none).
    fn pair_sum(&self) -> Option<ShiftSum> {
        None
    }
}

/// v0 = v: particles follow the flow; no mass crosses between them in the centred limit.
#[derive(Clone, Copy, Debug, Default)]
pub struct Lagrangian;

/// v0 = 0: fixed particles, a finite-volume-like method on a fixed point cloud.
#[derive(Clone, Copy, Debug, Default)]
pub struct Eulerian;

impl<const D: usize> TransportVelocity<D> for Lagrangian {
    fn name(&self) -> &'static str {
        "lagrangian"
    }
    fn compute(&self, input: &TransportInput<'_, D>, v0: &mut [Vector<D>]) {
        v0.copy_from_slice(&input.fields.v[..v0.len()]);
    }
}

impl<const D: usize> TransportVelocity<D> for Eulerian {
    fn name(&self) -> &'static str {
        "eulerian"
    }
    fn compute(&self, _: &TransportInput<'_, D>, v0: &mut [Vector<D>]) {
        v0.fill(Vector::<D>::zeros());
    }
}

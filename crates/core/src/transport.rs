//! Transport velocity v0: the velocity at which particles (the ALE frame) move (SCHEME §5).
//!
//! The fluxes see v − v0, so any choice is consistent; it only decides where the particles go.

use crate::Vector;
use crate::fields::{Fields, PairKernel};
use crate::neighbors::NeighbourList;
use rayon::prelude::*;

/// What a transport-velocity model can read.
pub struct TransportInput<'a, const D: usize> {
    /// Current fields (ρ, v, …).
    pub fields: &'a Fields<D>,
    /// Particle weights ω.
    pub omega: &'a [f64],
    /// Neighbour pairs of the current stage.
    pub neighbours: &'a NeighbourList<D>,
    /// Kernel values of those pairs.
    pub kernel: &'a PairKernel<D>,
}

/// A transport-velocity model, evaluated once per stage for all particles.
pub trait TransportVelocity<const D: usize>: Send + Sync {
    /// Name in case files and output.
    fn name(&self) -> &'static str;
    /// Writes v0_i for every particle into `v0`.
    fn compute(&self, input: &TransportInput<'_, D>, v0: &mut [Vector<D>]);
}

/// v0 = v: particles follow the flow; no mass crosses between them in the centred limit.
#[derive(Clone, Copy, Debug, Default)]
pub struct Lagrangian;

/// v0 = 0: fixed particles, a finite-volume-like method on a fixed point cloud.
#[derive(Clone, Copy, Debug, Default)]
pub struct Eulerian;

/// XSPH (Monaghan 1989): v0_i = v_i + ε Σ_j ω_j 2ρ_j/(ρ_i + ρ_j) (v_j − v_i) W_ij.
/// Consistent in SPH-ALE because the fluxes see v − v0 (SCHEME §5).
#[derive(Clone, Copy, Debug)]
pub struct Xsph {
    /// ε ∈ [0, 1], usually 0.5.
    pub epsilon: f64,
}

impl<const D: usize> TransportVelocity<D> for Lagrangian {
    fn name(&self) -> &'static str {
        "lagrangian"
    }
    fn compute(&self, input: &TransportInput<'_, D>, v0: &mut [Vector<D>]) {
        v0.copy_from_slice(&input.fields.v);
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

impl<const D: usize> TransportVelocity<D> for Xsph {
    fn name(&self) -> &'static str {
        "xsph"
    }
    fn compute(&self, input: &TransportInput<'_, D>, v0: &mut [Vector<D>]) {
        let f = input.fields;
        v0.par_iter_mut().enumerate().for_each(|(i, out)| {
            let mut sum = Vector::<D>::zeros();
            input.neighbours.for_each(i, |nb| {
                let j = nb.j;
                let weight = input.omega[j] * 2.0 * f.rho[j] / (f.rho[i] + f.rho[j]);
                sum += (f.v[j] - f.v[i]) * (weight * input.kernel.w[nb.pair]);
            });
            *out = f.v[i] + sum * self.epsilon;
        });
    }
}

//! XSPH transport: particles move with the flow velocity smoothed over their neighbours.

use super::{TransportInput, TransportVelocity};
use crate::Vector;
use rayon::prelude::*;

/// XSPH: J. J. Monaghan (1989), J. Comput. Phys. 82(1), 1–15,
/// doi:10.1016/0021-9991(89)90032-6. v0_i = v_i + ε Σ_j ω_j 2ρ_j/(ρ_i + ρ_j) (v_j − v_i) W_ij.
/// Consistent in SPH-ALE because the fluxes see v − v0 (docs/theory.md §6.2).
#[derive(Clone, Copy, Debug)]
pub struct Xsph {
    /// ε ∈ [0, 1], usually 0.5.
    pub epsilon: f64,
}

impl<const D: usize> TransportVelocity<D> for Xsph {
    fn name(&self) -> &'static str {
        "xsph"
    }
    fn compute(&self, input: &TransportInput<'_, D>, v0: &mut [Vector<D>]) {
        let f = input.fields;
        v0.par_iter_mut().enumerate().for_each(|(i, out)| {
            let mut sum = Vector::<D>::zeros();
            for nb in input.neighbours.neighbours(i) {
                let j = nb.j as usize;
                let weight = input.omega[j] * 2.0 * f.rho[j] / (f.rho[i] + f.rho[j]);
                sum += (f.v[j] - f.v[i]) * (weight * nb.w);
            }
            *out = f.v[i] + sum * self.epsilon;
        });
    }
}

//! Laminar viscosity: the Morris, Fox & Zhu (1997) pair term, in the volume form of SPH-ALE,
//!
//!   d(m_i v_i)/dt += Σ_j ω_i ω_j (μ_i + μ_j) (r_ij·∇_i W_ij) / (r_ij² + 0.01 h²) (v_i − v_j),
//!
//! with μ = ρ ν for the case's kinematic viscosity ν. The pair term is antisymmetric, so
//! momentum is conserved to round-off, and r_ij·∇_i W_ij < 0 makes it dissipate kinetic energy.
//! It is second-order accurate for the Laplacian on a regular set and does not need
//! second derivatives of the kernel. Wall particles enter with the velocity `crate::boundary::walls`
//! mirrors onto them: −v̄ for no-slip walls (the wall friction), the tangential part kept for
//! free-slip ones (no friction).
//!
//! The term runs as its own pass over the neighbour list, only when the case has a
//! `[viscosity]` table: an inviscid case does not pay for it in the pair loop.

use crate::Vector;
use crate::particles::neighbours::NeighbourList;
use crate::scheme::fields::Fields;
use rayon::prelude::*;

/// The laminar viscous term of J. P. Morris, P. J. Fox, Y. Zhu (1997), "Modeling low Reynolds
/// number incompressible flows using SPH", J. Comput. Phys. 136(1), 214–226,
/// doi:10.1006/jcph.1997.5776, for the kinematic viscosity ν [m²/s] (docs/theory.md §8).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Viscosity {
    /// ν.
    pub nu: f64,
}

impl Viscosity {
    /// Adds the viscous momentum rates of the first `fluid` particles to `momentum`; the
    /// regularisation 0.01 h² keeps the term finite for close pairs.
    pub fn add<const D: usize>(
        &self,
        h: f64,
        omega: &[f64],
        f: &Fields<D>,
        nl: &NeighbourList<D>,
        momentum: &mut [Vector<D>],
    ) {
        let eta2 = 0.01 * h * h;
        momentum.par_iter_mut().enumerate().for_each(|(i, dq)| {
            let mut sum = Vector::<D>::zeros();
            for nb in nl.neighbours(i) {
                let j = nb.j as usize;
                // rij·∇W_ij is the same from either end (both flip).
                let r_dot_grad = nb.rij.dot(&nb.grad);
                let mu = self.nu * (f.rho[i] + f.rho[j]);
                sum += (f.v[i] - f.v[j])
                    * (omega[j] * mu * r_dot_grad / (nb.rij.norm_squared() + eta2));
            }
            *dq += sum * omega[i];
        });
    }

    /// The viscous step limit Δt ≤ 0.125 h²/ν (Morris et al. 1997).
    pub fn step_limit(&self, h: f64) -> f64 {
        0.125 * h * h / self.nu
    }
}

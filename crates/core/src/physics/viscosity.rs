//! Laminar viscosity: the Morris, Fox & Zhu (1997) pair term, in the volume form of SPH-ALE,
//!
//!   d(m_i v_i)/dt += Σ_j ω_i ω_j (μ_i + μ_j) (r_ij·∇_i W_ij) / (r_ij² + 0.01 h²) (v_i − v_j),
//!
//! with μ = ρ ν for the case's kinematic viscosity ν (with two fluids the mixture's μ,
//! crate::physics::mixture), each pair term divided by ½(κ_i + κ_j),
//! the discrete normalisation of the operator (see `Viscosity::add`). The pair term is antisymmetric, so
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
use crate::physics::mixture::Material;
use crate::scheme::fields::Fields;
use rayon::prelude::*;

/// The laminar viscous term of J. P. Morris, P. J. Fox, Y. Zhu (1997), "Modeling low Reynolds
/// number incompressible flows using SPH", J. Comput. Phys. 136(1), 214–226,
/// doi:10.1006/jcph.1997.5776, for the kinematic viscosity ν [m²/s] (docs/theory.md §8).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Viscosity {
    /// ν of fluid 1 and fluid 2 (a single fluid reads only the first).
    pub nu: [f64; 2],
}

impl Viscosity {
    /// Adds the viscous momentum rates of the first `fluid` particles to `momentum`; the
    /// regularisation 0.01 h² keeps the term finite for close pairs. Each pair term is divided
    /// by the mean of its members' discrete normalisations κ (docs/theory.md (8.3)); `kappa` is
    /// their storage, kept by the caller between stages. `M` is the scheme's material: a
    /// mixture's μ is read from `f.mu`.
    pub fn add<M: Material, const D: usize>(
        &self,
        h: f64,
        omega: &[f64],
        f: &Fields<D>,
        nl: &NeighbourList<D>,
        kappa: &mut Vec<f64>,
        momentum: &mut [Vector<D>],
    ) {
        let eta2 = 0.01 * h * h;
        // κ_i = −(1/d) Σ_j ω_j (r_ij·∇W_ij) r²/(r² + η²): 1 for the exact integral without the
        // regularisation; on a lattice at h/Δx = 1.33 the plain term is about 3 % weak at every
        // resolution (2 % from the sum, 1 % from η), which this removes.
        kappa.clear();
        kappa.par_extend((0..momentum.len()).into_par_iter().map(|i| {
            let sum: f64 = nl
                .neighbours(i)
                .iter()
                .map(|nb| {
                    let r2 = nb.rij.norm_squared();
                    omega[nb.j as usize] * nb.rij.dot(&nb.grad()) * r2 / (r2 + eta2)
                })
                .sum();
            -sum / D as f64
        }));
        let kappa = &kappa[..];
        momentum.par_iter_mut().enumerate().for_each(|(i, dq)| {
            let term = |nb: &crate::particles::neighbours::Neighbour<D>, norm: f64| {
                let j = nb.j as usize;
                // rij·∇W_ij is the same from either end (both flip).
                let r_dot_grad = nb.rij.dot(&nb.grad());
                let mu = if M::MIXTURE {
                    f.mu[i] + f.mu[j]
                } else {
                    self.nu[0] * (f.rho[i] + f.rho[j])
                };
                (f.v[i] - f.v[j])
                    * (omega[j] * mu * r_dot_grad / ((nb.rij.norm_squared() + eta2) * norm))
            };
            let mut sum = Vector::<D>::zeros();
            for nb in nl.fluid_neighbours(i) {
                sum += term(nb, 0.5 * (kappa[i] + kappa[nb.j as usize]));
            }
            // A wall particle's own sum sees only its fluid side: the fluid particle's κ.
            for nb in nl.wall_neighbours(i) {
                sum += term(nb, kappa[i]);
            }
            *dq += sum * omega[i];
        });
    }

    /// The viscous step limit Δt ≤ 0.125 h²/ν (Morris et al. 1997), for the larger ν.
    pub fn step_limit(&self, h: f64) -> f64 {
        0.125 * h * h / self.nu[0].max(self.nu[1])
    }
}

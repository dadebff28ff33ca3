//! The particles: their storage (structure of arrays, reordered by cell for memory locality,
//! this file), the box they live in ([`domain`]) and the search for their neighbours within the
//! kernel support ([`neighbours`]).

pub mod domain;
pub mod neighbours;

use crate::Vector;

/// What a particle is. Only fluid particles are evolved.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
#[repr(u8)]
pub enum ParticleKind {
    /// An evolved fluid particle (kind 0 in output files).
    Fluid = 0,
    /// A fixed solid-wall particle (kind 1 in output files; crate::boundary::walls). Walls come after
    /// every fluid particle and keep their order.
    Wall = 1,
}

/// The particle set: positions x, velocity v, density ρ, weight (volume) ω, id and kind.
/// Mass m = ωρ is not constant in ALE mode (docs/theory.md (1.3)), so it is derived, never stored.
#[derive(Clone, Debug, Default)]
pub struct Particles<const D: usize> {
    /// Positions.
    pub x: Vec<Vector<D>>,
    /// Velocities.
    pub v: Vec<Vector<D>>,
    /// Densities.
    pub rho: Vec<f64>,
    /// Weights (volumes) ω.
    pub omega: Vec<f64>,
    /// Stable identifiers, 0..N in creation order.
    pub id: Vec<u64>,
    /// Particle kinds.
    pub kind: Vec<ParticleKind>,
    /// Mass fraction Y of fluid 1 (two-fluid cases only; empty for one fluid).
    pub y: Vec<f64>,
}

impl<const D: usize> Particles<D> {
    /// Number of particles.
    pub fn len(&self) -> usize {
        self.x.len()
    }

    /// Whether the set is empty.
    pub fn is_empty(&self) -> bool {
        self.x.is_empty()
    }

    /// Appends one particle; its id is its creation index.
    pub fn push(&mut self, x: Vector<D>, v: Vector<D>, rho: f64, omega: f64, kind: ParticleKind) {
        self.id.push(self.x.len() as u64);
        self.x.push(x);
        self.v.push(v);
        self.rho.push(rho);
        self.omega.push(omega);
        self.kind.push(kind);
    }

    /// Gives back the spare storage that growth by `push` left (up to half of every array);
    /// the particle count is fixed once the case is built.
    pub fn shrink_to_fit(&mut self) {
        self.x.shrink_to_fit();
        self.v.shrink_to_fit();
        self.rho.shrink_to_fit();
        self.omega.shrink_to_fit();
        self.id.shrink_to_fit();
        self.kind.shrink_to_fit();
        self.y.shrink_to_fit();
    }

    /// Number of fluid particles (they precede the walls).
    pub fn fluid_count(&self) -> usize {
        self.kind.partition_point(|&k| k == ParticleKind::Fluid)
    }

    /// Y of particle `i` (1 for a single fluid).
    pub fn mass_fraction(&self, i: usize) -> f64 {
        self.y.get(i).copied().unwrap_or(1.0)
    }

    /// Mass m_i = ω_i ρ_i.
    pub fn mass(&self, i: usize) -> f64 {
        self.omega[i] * self.rho[i]
    }

    /// Reorders every array so that new index k holds old particle `order[k]`.
    pub fn permute(&mut self, order: &[u32]) {
        fn apply<T: Copy>(v: &mut Vec<T>, order: &[u32]) {
            let reordered: Vec<T> = order.iter().map(|&k| v[k as usize]).collect();
            *v = reordered;
        }
        apply(&mut self.x, order);
        apply(&mut self.v, order);
        apply(&mut self.rho, order);
        apply(&mut self.omega, order);
        apply(&mut self.id, order);
        apply(&mut self.kind, order);
        if !self.y.is_empty() {
            apply(&mut self.y, order);
        }
    }

    /// Indices that visit the particles in ascending id (for output in a stable order).
    pub fn id_order(&self) -> Vec<usize> {
        let mut order = vec![0usize; self.len()];
        for (k, &id) in self.id.iter().enumerate() {
            order[id as usize] = k;
        }
        order
    }
}

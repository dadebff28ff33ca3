//! Solid walls made of fixed dummy particles (Adami, Hu & Adams 2012; docs/theory.md §7.2).
//!
//! Wall particles sit on the fluid's lattice behind the wall surface, `layers` deep so that a
//! fluid particle touching the wall has a full kernel support. They are never evolved. At every
//! stage each takes the Shepard average of its fluid neighbours, extrapolated hydrostatically,
//!
//!   p_w = (Σ_f p_f W_wf + g·Σ_f ρ_f (x_w − x_f) W_wf) / Σ_f W_wf,   ρ_w = p⁻¹(p_w),
//!
//! and a velocity mirrored about the wall (no-slip: ṽ_w = −v̄_f; free-slip: only the normal
//! component of v̄_f is reversed). Because they enter every neighbour sum (E_i, slopes, shifting,
//! the γ potential), a fluid particle next to a wall sees a complete neighbourhood: λ_min stays
//! ≈ 1 there, so it is not mistaken for a free surface, and the renormalised pressure gradient
//! of a hydrostatic column is exact up to the lattice error.
//!
//! A fluid–wall pair exchanges no mass (the wall is impermeable, so Σ ωρ of the fluid is exact)
//! and the momentum 2 ω_i ω_w [p̄ B_i∇W_iw − p_a (B_i∇W_iw·n_w)⁻ n_w] of the acoustic solution
//! of the mirror-state Riemann problem, p̄ + p_a the wall pressure
//!
//!   p* = max(½(p_i + p_w) − ρ_i c_i v_i·n_w, p_floor),
//!
//! split into the centred p̄ = max(½(p_i + p_w), p_floor) along the pair gradient and the
//! acoustic p_a = p* − p̄ along w's normal alone, weighted by the part of the gradient that
//! points into w's face ((x)⁻ = max(−x, 0)), docs/theory.md (7.6)–(7.7). Summed over i's wall
//! pairs the acoustic part is a damping −ρ_i c_i Σ_w (a·n_w)⁻ n_w n_wᵀ v_i, symmetric and
//! positive at any corner, so it only takes energy out. Along the pair gradient instead, the
//! damping Σ_w a n_wᵀ is not symmetric beside a convex edge of a block (the other face's wall
//! particles turned i's motion along its face into a push off it) and γ-SPH-ALE blew up from
//! the corners of a block in still water; along i's averaged wall normal it was stable but in
//! a concave corner softened the wall i runs into. At a mirror state this is the exact partial
//! Riemann wall condition (docs/theory.md §7.3–7.4). It acts on the approach speed along the
//! wall normal only — not along the pair direction, which would brake tangential flow with an
//! O(1/M) friction — so flow along the wall is not slowed and γ-SPH-ALE keeps its low-Mach
//! accuracy. Without it, the centred wall coupling is undamped and forward Euler amplifies it
//! (the hydrostatic tank's KE grew ×10 per 0.2 s). Walls are at rest, so v_i is also the
//! velocity relative to the wall.
//!
//! Walls never pull on the fluid: p_w and p* are floored at p_floor = min(p(ρ0), 0) — the
//! free-surface pressure of a free-surface EOS, zero for one with a background pressure.
//! Without the floor, wall particles above a free surface extrapolate a negative hydrostatic
//! pressure and pull the contact line up the wall (seen in the hydrostatic tank), and a jet leaving
//! a wall would be held by a suction of order ρ c |v_n| — the "sticky wall" of many SPH codes. In a
//! closed, pressurised tank the pressure near the lid is legitimately below p(ρ0); a floor at p(ρ0)
//! clipped it there, and the tank at rest started to circulate from its top corners. With two
//! fluids a wall particle that sees both keeps the pressure it shows each fluid (from that
//! fluid's neighbours alone) unfloored, only the centred average is: above the interface the
//! water's column continues below zero there, so that the top water row meets the interface's
//! pressure; one that sees a single fluid is floored as a one-fluid wall (docs/theory.md
//! §13.4).
//!
//! Walls also keep the fluid in kinematically ([`Walls::contain`]): a particle whose centre
//! crossed a wall surface in a step bounces back. The pair pressure alone let particles
//! drained to a small volume or mass slip between the dummy particles in violent flows.
//!
//! Mirror walls (crate::boundary::mirror) use the same exchange with ghost particles in place of the
//! dummy ones: the ghosts follow the dummy particles in the index order, are made at every
//! stage, and take their source's mirrored state instead of a Shepard average.

use crate::boundary::mirror::{Ghost, MirrorPlane, ghosts};
use crate::particles::neighbours::NeighbourList;
use crate::physics::mixture::Material;
use crate::scheme::fields::Fields;
use crate::time::integrators::State;
use crate::{Matrix, Vector};
use rayon::prelude::*;

/// How the fluid slides along a wall.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Slip {
    /// Free slip: only the normal velocity is mirrored.
    Free,
    /// No slip: the whole velocity is mirrored (ṽ_w = 2 v_wall − v̄_f).
    NoSlip,
}

/// The wall particles of a run: those from index `first` on — the dummy particles, then (in
/// a stage's copy, see [`Walls::with_ghosts`]) the ghosts of the mirror planes. The dummy
/// particles follow S. Adami, X. Y. Hu, N. A. Adams (2012), "A generalized wall boundary
/// condition for smoothed particle hydrodynamics", J. Comput. Phys. 231(21), 7057–7075,
/// doi:10.1016/j.jcp.2012.05.005; the ghosts L. D. Libersky et al. (1993), J. Comput. Phys.
/// 109(1), 67–75, doi:10.1006/jcph.1993.1199 (docs/theory.md §7).
#[derive(Clone, Debug)]
pub struct Walls<const D: usize> {
    /// Index of the first wall particle; every fluid particle comes before.
    pub first: usize,
    /// Unit normal pointing into the fluid, per wall particle (from the wall's geometry).
    pub normal: Vec<Vector<D>>,
    /// Slip condition, per dummy particle.
    pub slip: Vec<Slip>,
    /// The least pressure a wall exerts: min(p(ρ0), 0) (see the module notes).
    pub p_floor: f64,
    /// Mirror planes (crate::boundary::mirror); none for dummy-particle walls only.
    pub mirrors: Vec<MirrorPlane<D>>,
    /// The ghosts of this stage (empty in the scene's own copy).
    ghosts: Vec<Ghost<D>>,
    /// The wall surfaces no fluid particle may cross ([`Walls::contain`]): tank faces and
    /// planes, whatever their model, and the boxes of solid blocks.
    pub surfaces: Vec<MirrorPlane<D>>,
    /// See `surfaces`.
    pub blocks: Vec<Block<D>>,
    /// A particle further than this (the kernel support) behind a surface went round it — over
    /// an open top — not through it, and is left alone.
    pub reach: f64,
}

/// A solid block [lo, hi] the fluid stays out of, along the axes marked `solid` (a block
/// spanning a periodic axis has no faces there).
#[derive(Clone, Debug, PartialEq)]
pub struct Block<const D: usize> {
    /// Lower corner.
    pub lo: Vector<D>,
    /// Upper corner.
    pub hi: Vector<D>,
    /// Axes along which the block has faces.
    pub solid: [bool; D],
    /// Per axis, whether the lower and the upper face can meet fluid: not a face lying on a
    /// closed side of a tank the block stands in, or on the domain's bound (a box standing on
    /// the floor has no bottom; crate::case::wall_lattice::solid_block).
    pub wet: [[bool; 2]; D],
}

impl<const D: usize> Block<D> {
    /// The wet faces: (axis, the face's coordinate on it, the sign of its outward normal).
    pub fn wet_faces(&self) -> impl Iterator<Item = (usize, f64, f64)> + '_ {
        (0..D).filter(|&a| self.solid[a]).flat_map(move |a| {
            [(0, self.lo[a], -1.0), (1, self.hi[a], 1.0)]
                .into_iter()
                .filter(move |&(side, ..)| self.wet[a][side])
                .map(move |(_, at, sign)| (a, at, sign))
        })
    }

    /// For a point inside the block: its depth below the nearest wet face and that face's
    /// outward unit normal (the way out).
    pub fn nearest_face(&self, x: &Vector<D>) -> (f64, Vector<D>) {
        let (mut depth, mut normal) = (f64::INFINITY, Vector::<D>::zeros());
        for (a, at, sign) in self.wet_faces() {
            let d = sign * (at - x[a]);
            if d < depth {
                depth = d;
                normal = Vector::<D>::zeros();
                normal[a] = sign;
            }
        }
        (depth, normal)
    }
}

impl<const D: usize> Default for Walls<D> {
    fn default() -> Self {
        Self::none()
    }
}

impl<const D: usize> Walls<D> {
    /// No walls: every particle is fluid.
    pub fn none() -> Self {
        Self {
            first: usize::MAX,
            normal: Vec::new(),
            slip: Vec::new(),
            p_floor: 0.0,
            mirrors: Vec::new(),
            ghosts: Vec::new(),
            surfaces: Vec::new(),
            blocks: Vec::new(),
            reach: 0.0,
        }
    }

    /// Dummy-particle walls starting at index `first`, and mirror planes.
    pub fn new(
        first: usize,
        normal: Vec<Vector<D>>,
        slip: Vec<Slip>,
        p_floor: f64,
        mirrors: Vec<MirrorPlane<D>>,
    ) -> Self {
        Self {
            first,
            normal,
            slip,
            p_floor,
            mirrors,
            ghosts: Vec::new(),
            surfaces: Vec::new(),
            blocks: Vec::new(),
            reach: 0.0,
        }
    }

    /// Puts back every fluid particle of `state` that has crossed a wall surface during the
    /// step: its centre is reflected back across the surface and its velocity's outward
    /// normal component reversed (an elastic bounce: mass, volume and energy unchanged; the
    /// wall takes the momentum, as it does through the pair pressure). The pair pressure keeps
    /// ordinary particles off the walls; this catches the few it cannot hold — in the
    /// dam-break impact, particles drained to a small fraction of their volume or mass in the
    /// downstream corner slipped between the wall particles and fell out of the tank.
    /// Returns how many particles bounced: a measure of how well the wall model itself (the pair
    /// pressure) holds the fluid, since the bounce hides its failures from any penetration check.
    pub fn contain(&self, state: &mut State<D>) -> usize {
        if self.surfaces.is_empty() && self.blocks.is_empty() {
            return 0;
        }
        let fluid = self.fluid(state.len());
        let (x, momentum) = (&mut state.x[..fluid], &mut state.momentum[..fluid]);
        x.par_iter_mut()
            .zip(momentum.par_iter_mut())
            .map(|(x, q)| {
                let mut bounced = false;
                for face in &self.surfaces {
                    let inside = (0..D).all(|a| x[a] >= face.lo[a] && x[a] <= face.hi[a]);
                    let depth = (*x - face.point).dot(&face.normal);
                    if inside && depth < 0.0 && depth > -self.reach {
                        bounce(x, q, &face.normal, depth);
                        bounced = true;
                    }
                }
                for block in &self.blocks {
                    let inside = (0..D)
                        .all(|a| !block.solid[a] || (x[a] > block.lo[a] && x[a] < block.hi[a]));
                    if !inside {
                        continue;
                    }
                    let (depth, normal) = block.nearest_face(x);
                    bounce(x, q, &normal, -depth);
                    bounced = true;
                }
                usize::from(bounced)
            })
            .sum()
    }

    /// The unit normal (into the fluid) of the wall surface nearest to `x`: a tank face, a
    /// plane or a block's wet face. A wall sensor reads the face it stands on
    /// (crate::boundary::sensors); None where the run has no walls.
    pub fn face_normal(&self, x: &Vector<D>) -> Option<Vector<D>> {
        let outside = |v: f64, lo: f64, hi: f64| (lo - v).max(v - hi).max(0.0);
        let planes = self.surfaces.iter().map(|s| {
            let along: f64 = (0..D)
                .map(|a| outside(x[a], s.lo[a], s.hi[a]).powi(2))
                .sum();
            (s.depth(x).powi(2) + along, s.normal)
        });
        let faces = self.blocks.iter().flat_map(|b| {
            b.wet_faces().map(move |(a, at, sign)| {
                let along: f64 = (0..D)
                    .filter(|&c| c != a && b.solid[c])
                    .map(|c| outside(x[c], b.lo[c], b.hi[c]).powi(2))
                    .sum();
                let mut normal = Vector::<D>::zeros();
                normal[a] = sign;
                ((x[a] - at).powi(2) + along, normal)
            })
        });
        planes
            .chain(faces)
            .min_by(|p, q| p.0.total_cmp(&q.0))
            .map(|(_, normal)| normal)
    }

    /// Number of fluid particles in a set of `n`.
    pub fn fluid(&self, n: usize) -> usize {
        self.first.min(n)
    }

    /// Index of the first ghost (after the fluid and the dummy particles).
    #[inline]
    pub fn ghost_start(&self) -> usize {
        self.first + self.slip.len()
    }

    /// Whether this stage has mirror-wall ghosts.
    pub fn has_ghosts(&self) -> bool {
        !self.ghosts.is_empty()
    }

    /// Gives each ghost its source's renormalisation matrix mapped by the reflection,
    /// B_g = R B_k Rᵀ — what it would compute in the mirrored flow — in place of the one its
    /// own truncated neighbourhood gave.
    pub fn mirror_renormalisation(&self, f: &mut Fields<D>) {
        let start = self.ghost_start();
        for (k, ghost) in self.ghosts.iter().enumerate() {
            let r = &ghost.reflection;
            f.b[start + k] = r * f.b[ghost.source as usize] * r.transpose();
        }
    }

    /// Makes `self` this stage's walls: a copy of `scene`'s with the ghosts of the fluid of
    /// `state` (within `reach`, the kernel support) appended to it and to `extended`, a copy of
    /// `state`. A ghost has its source's ω and mass (its ρ is set by `extrapolate`).
    pub fn with_ghosts(
        &mut self,
        scene: &Walls<D>,
        state: &State<D>,
        reach: f64,
        extended: &mut State<D>,
    ) {
        self.clone_from(scene);
        let fluid = scene.fluid(state.len());
        ghosts(&scene.mirrors, &state.x[..fluid], reach, &mut self.ghosts);
        extended.clone_from(state);
        for g in &self.ghosts {
            let k = g.source as usize;
            extended.x.push(g.x);
            extended.omega.push(state.omega[k]);
            extended.mass.push(state.mass[k]);
            extended.momentum.push(g.velocity * state.momentum[k]);
            self.normal.push(g.normal);
        }
    }

    /// Sets ρ, p, c and the mirrored velocity of every wall particle from its fluid neighbours
    /// (the EOS of the fluid particles must already be evaluated); with two fluids the wall
    /// takes the Shepard mean of its neighbours' mass fraction and the density of that
    /// composition at the extrapolated pressure.
    pub fn extrapolate<E: Material>(
        &self,
        eos: &E,
        nl: &NeighbourList<D>,
        gravity: Option<Vector<D>>,
        f: &mut Fields<D>,
    ) {
        let n = f.rho.len();
        let first = self.fluid(n);
        if first == n {
            f.wall_normal.clear();
            return;
        }
        let g = gravity.unwrap_or_else(Vector::<D>::zeros);
        let dummies = first + self.slip.len();
        // (ρ, ṽ, Y, the pressure extrapolated from each fluid alone) of each wall particle.
        let state: Vec<(f64, Vector<D>, f64, [f64; 2])> = (first..dummies)
            .into_par_iter()
            .map(|w| {
                let (mut sw, mut sp, mut sv, mut sy) = (0.0, 0.0, Vector::<D>::zeros(), 0.0);
                let (mut by_fluid, mut weights) = ([0.0; 2], [0.0; 2]);
                // A wall particle's row lists its fluid neighbours, rij = x_w − x_f.
                for nb in nl.neighbours(w) {
                    let j = nb.j as usize;
                    let pj = f.p[j] + f.rho[j] * g.dot(&nb.rij);
                    sw += nb.w;
                    sp += nb.w * pj;
                    sv += f.v[j] * nb.w;
                    if E::MIXTURE {
                        sy += nb.w * f.y[j];
                        let share = [nb.w * f.alpha[j], nb.w * (1.0 - f.alpha[j])];
                        for k in 0..2 {
                            weights[k] += share[k];
                            by_fluid[k] += share[k] * pj;
                        }
                    }
                }
                if sw == 0.0 {
                    let p0 = eos.state(eos.rest_density(1.0), 1.0).p;
                    return (eos.rest_density(1.0), Vector::<D>::zeros(), 1.0, [p0; 2]);
                }
                let p = (sp / sw).max(self.p_floor);
                let y = if E::MIXTURE { sy / sw } else { 1.0 };
                let rho = eos.density_at(p, y).unwrap_or_else(|| eos.rest_density(y));
                let v_bar = sv / sw;
                let k = w - first;
                let v = match self.slip[k] {
                    Slip::NoSlip => -v_bar,
                    Slip::Free => self.mirror(w, &v_bar),
                };
                // A fluid absent from the wall's neighbourhood takes the other's pressure.
                // Where the wall particle sees both fluids it is at the interface, and a fluid's
                // pressure is not floored: above the interface its water pressure continues the
                // water's column below zero, so that the centred ½(p_i + p_w) of the top water
                // row is the interface's pressure (that average is floored instead); floored
                // there, the walls pushed the contact line down from the first step. Where it
                // sees one fluid alone it is a one-fluid wall and floored as one: unfloored
                // there too, the tank impact's load at 0.2 H before the breaker rose from 3.4 %
                // to 8.0 % above the one-fluid run's (docs/validation/two_phase.md).
                let own = |k: usize| {
                    if weights[k] == 0.0 {
                        p
                    } else if weights[1 - k] > 0.0 {
                        by_fluid[k] / weights[k]
                    } else {
                        (by_fluid[k] / weights[k]).max(self.p_floor)
                    }
                };
                (rho, v, y, [own(0), own(1)])
            })
            .collect();
        // A ghost continues its source's pressure hydrostatically to where it stands.
        let mirrored: Vec<(f64, Vector<D>, f64, [f64; 2])> = self
            .ghosts
            .par_iter()
            .map(|ghost| {
                let s = ghost.source as usize;
                let p = (f.p[s] + f.rho[s] * g.dot(&ghost.offset)).max(self.p_floor);
                let y = f.mass_fraction::<E>(s);
                let rho = eos.density_at(p, y).unwrap_or_else(|| eos.rest_density(y));
                (rho, ghost.velocity * f.v[s], y, [p; 2])
            })
            .collect();
        f.wall_pressures.clear();
        for (k, (rho, v, y, own)) in state.into_iter().chain(mirrored).enumerate() {
            let w = first + k;
            f.rho[w] = rho;
            (f.p[w], f.c[w]) = eos.state(rho, y).pair();
            f.v[w] = v;
            if E::MIXTURE {
                f.y[w] = y;
                f.wall_pressures.push(own);
            }
        }
        f.wall_normal.clear();
        f.wall_normal
            .par_extend((0..first).into_par_iter().map(|i| {
                let mut normal = Vector::<D>::zeros();
                for nb in nl.wall_neighbours(i) {
                    normal += self.normal[nb.j as usize - first] * nb.w;
                }
                normal.try_normalize(0.0).unwrap_or(normal)
            }));
    }
}

impl<const D: usize> Walls<D> {
    /// `u` mirrored about the wall surface at wall particle `w` (normal component reversed).
    #[inline]
    pub fn mirror(&self, w: usize, u: &Vector<D>) -> Vector<D> {
        let n = self.normal[w - self.first];
        u - n * (2.0 * u.dot(&n))
    }

    /// The momentum fluid particle i gives wall particle w, per 2ω_iω_w, `a` the pair gradient
    /// (see the module notes; docs/theory.md (7.6)): the centred pressure along a and the
    /// acoustic part along w's normal n_w, weighted by the share of a that points into w's face.
    /// With two fluids the wall's pressure is the one extrapolated from i's own fluid (for a
    /// mixed particle, weighted by its α).
    #[inline]
    pub fn momentum<E: Material>(
        &self,
        f: &Fields<D>,
        i: usize,
        w: usize,
        a: &Vector<D>,
    ) -> Vector<D> {
        let n = self.normal[w - self.first];
        let p_wall = if E::MIXTURE {
            own_fluid_pressure(f.wall_pressures[w - self.first], f.alpha[i])
        } else {
            f.p[w]
        };
        let centred = (0.5 * (f.p[i] + p_wall)).max(self.p_floor);
        // −v_i·n_w is i's approach speed to w's face; the floor keeps p* ≥ p_floor on a flat wall.
        let acoustic = (-f.rho[i] * f.c[i] * f.v[i].dot(&n)).max(self.p_floor - centred);
        // Only a pair whose gradient points into w's face (i in front of it) damps, and it
        // damps along n_w alone: the damping matrix Σ_w |a·n_w| n_w n_wᵀ is symmetric and
        // positive, so the acoustic term can only take energy out, at any corner.
        a * centred + n * (a.dot(&n).min(0.0) * acoustic)
    }
}

/// The pressure a wall particle with the per-fluid pressures `pressures` shows a particle of
/// volume fraction `alpha`: the one extrapolated from its own fluid, weighted by α for a mixed
/// particle.
#[inline(always)]
pub fn own_fluid_pressure([p1, p2]: [f64; 2], alpha: f64) -> f64 {
    alpha * p1 + (1.0 - alpha) * p2
}

/// Reflects a particle `depth` (< 0) behind a surface of unit normal `n` back across it and
/// reverses the momentum's component against n.
fn bounce<const D: usize>(x: &mut Vector<D>, q: &mut Vector<D>, n: &Vector<D>, depth: f64) {
    *x -= n * (2.0 * depth);
    let qn = q.dot(n);
    if qn < 0.0 {
        *q -= n * (2.0 * qn);
    }
}

/// The fluid–wall pair gradient: B_i ∇W_iw for a dummy particle — one-sided, because the wall
/// absorbs momentum anyway and a dummy particle's own B (from fluid neighbours only) means
/// nothing — and ½(B_i + B_g)∇W_ig for a ghost, whose B is its source's mirrored, as between
/// two fluid particles. One-sided at a ghost, a particle in the top rows next to the wall,
/// where B changes from row to row, felt a net horizontal force at rest (the open
/// hydrostatic tank's surface layer drifted away from the walls).
#[inline]
pub fn wall_gradient<const D: usize>(
    walls: &Walls<D>,
    b: &[Matrix<D>],
    i: usize,
    w: usize,
    grad: &Vector<D>,
) -> Vector<D> {
    if w >= walls.ghost_start() {
        (b[i] + b[w]) * grad * 0.5
    } else {
        b[i] * grad
    }
}

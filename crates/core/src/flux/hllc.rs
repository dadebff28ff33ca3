//! MUSCL-HLLC (docs/theory.md §4.1–4.4): for one barotropic fluid the HLL flux for (ρ, ρu)
//! with the tangential momentum upwinded by the contact, evaluated on the ray of the moving
//! ALE interface; for two fluids the contact's two star states (§13.3), which carry the density
//! jump of the interface instead of averaging it over the fan.

use super::muscl::{Limiter, at_interface, at_surface, reconstruct_towards};
use super::{NumericalFlux, PairFlux};
use crate::Vector;
use crate::physics::mixture::Material;
use crate::scheme::fields::Fields;
use rayon::prelude::*;

/// One side of a pair Riemann problem.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RiemannState<const D: usize> {
    /// Density.
    pub rho: f64,
    /// Velocity.
    pub v: Vector<D>,
    /// Mass fraction of fluid 1 (1 for a single fluid).
    pub y: f64,
}

/// ALE flux g(n) = (ρ(u − λ0), ρv(u − λ0) + p n) of the HLL(C) fan between `left` and `right`
/// along unit normal `n`, through an interface moving at normal speed `lambda0`
/// (docs/theory.md (4.8)–(4.9), (4.2)). Wave speeds: the simple bounds of Davis (1988),
/// S_L = min(u_L − c_L, u_R − c_R), S_R = max(u_L + c_L, u_R + c_R), docs/theory.md (4.6).
// Inlined into the pair flux: as a call it kept the states in memory and the divisions' latency
// could not overlap the reconstruction.
#[inline(always)]
pub fn hllc_ale<E: Material, const D: usize>(
    eos: &E,
    left: &RiemannState<D>,
    right: &RiemannState<D>,
    n: &Vector<D>,
    lambda0: f64,
) -> (f64, Vector<D>) {
    let fan = Fan::new(eos, left, right, n);
    let Fan {
        rl,
        rr,
        ul,
        ur,
        pl,
        pr,
        sl,
        sr,
    } = fan;
    let (g_mass, g_normal) = if lambda0 <= sl {
        (rl * (ul - lambda0), rl * ul * (ul - lambda0) + pl)
    } else if lambda0 >= sr {
        (rr * (ur - lambda0), rr * ur * (ur - lambda0) + pr)
    } else if E::MIXTURE {
        // The star states ρ*_K = ρ_K (S_K − u_K)/(S_K − S*) either side of Toro's contact: a
        // density jump at rest (S* = λ0 = 0) exchanges no mass, where the HLL average would
        // pump ½ S Δρ across a 1000:1 interface.
        Contact::new(&fan).flux(lambda0)
    } else {
        // HLL average state and flux for U = (ρ, ρu), F = (ρu, ρu² + p).
        let inv = 1.0 / (sr - sl);
        let (ml, mr) = (rl * ul, rr * ur);
        let (fl, fr) = (ml * ul + pl, mr * ur + pr);
        let rho_hll = (sr * rr - sl * rl - (mr - ml)) * inv;
        let m_hll = (sr * mr - sl * ml - (fr - fl)) * inv;
        let f_mass = (sr * ml - sl * mr + sl * sr * (rr - rl)) * inv;
        let f_mom = (sr * fl - sl * fr + sl * sr * (mr - ml)) * inv;
        (f_mass - lambda0 * rho_hll, f_mom - lambda0 * m_hll)
    };
    with_tangential(left, right, n, g_mass, g_normal)
}

/// The flux between two fluids through a surface moving with the contact's velocity part,
/// S*_v = (d_L u_L − d_R u_R)/(d_L − d_R), d_K = ρ_K (S_K − u_K) (docs/theory.md §13.3): the
/// particles' volume rates read the same contact (13.5), so the mass
/// that crosses, ρ*_K (S* − S*_v) = ρ*_K (p_R − p_L)/(d_L − d_R), is the pressure mismatch's
/// alone. On the pair's mean velocity instead, S* (≈ the water's velocity) minus that mean
/// moved water into any air particle that closed in on it: in the still tank the first air
/// row was 95 % water by t = 1.6 s. `drift` is the pair's mean transport velocity relative to
/// its particles', ½((v0 − v)_i + (v0 − v)_j)·n (zero for Lagrangian particles): a shifted
/// pair's interface moves with the contact plus that drift, and what the shift carries crosses.
#[inline(always)]
pub fn hllc_at_contact<E: Material, const D: usize>(
    eos: &E,
    left: &RiemannState<D>,
    right: &RiemannState<D>,
    n: &Vector<D>,
    drift: f64,
) -> (f64, Vector<D>) {
    let fan = Fan::new(eos, left, right, n);
    let contact = Contact::new(&fan);
    let velocity_part = (fan.ul * contact.dl - fan.ur * contact.dr) / (contact.dl - contact.dr);
    let (mass, normal) = contact.flux(velocity_part + drift);
    with_tangential(left, right, n, mass, normal)
}

/// The flux with the tangential momentum the contact carries, taken from the side the mass
/// comes from (the sign of ρ* (S* − λ0) inside the fan; the supersonic branches agree).
#[inline(always)]
fn with_tangential<const D: usize>(
    left: &RiemannState<D>,
    right: &RiemannState<D>,
    n: &Vector<D>,
    g_mass: f64,
    g_normal: f64,
) -> (f64, Vector<D>) {
    let upwind = if g_mass >= 0.0 { left } else { right };
    let tangential = upwind.v - n * upwind.v.dot(n);
    (g_mass, n * g_normal + tangential * g_mass)
}

/// The two sides of a pair Riemann problem along n: densities, normal velocities, pressures,
/// and Davis's wave speeds S_L, S_R.
#[derive(Clone, Copy)]
struct Fan {
    rl: f64,
    rr: f64,
    ul: f64,
    ur: f64,
    pl: f64,
    pr: f64,
    sl: f64,
    sr: f64,
}

impl Fan {
    #[inline(always)]
    fn new<E: Material, const D: usize>(
        eos: &E,
        left: &RiemannState<D>,
        right: &RiemannState<D>,
        n: &Vector<D>,
    ) -> Self {
        let (ul, ur) = (left.v.dot(n), right.v.dot(n));
        let (pl, cl) = eos.state(left.rho, left.y).pair();
        let (pr, cr) = eos.state(right.rho, right.y).pair();
        Self {
            rl: left.rho,
            rr: right.rho,
            ul,
            ur,
            pl,
            pr,
            sl: (ul - cl).min(ur - cr),
            sr: (ul + cl).max(ur + cr),
        }
    }
}

/// The contact wave of Toro, Spruce & Speares (1994) inside a fan: S*, p* and the mass fluxes
/// d_K = ρ_K (S_K − u_K) into either outer wave.
struct Contact {
    s_star: f64,
    p_star: f64,
    dl: f64,
    dr: f64,
    sl: f64,
    sr: f64,
}

impl Contact {
    #[inline(always)]
    fn new(f: &Fan) -> Self {
        let (dl, dr) = (f.rl * (f.sl - f.ul), f.rr * (f.sr - f.ur));
        let s_star = ((f.pr - f.pl + f.ul * dl - f.ur * dr) / (dl - dr)).clamp(f.sl, f.sr);
        Self {
            s_star,
            p_star: f.pl + dl * (s_star - f.ul),
            dl,
            dr,
            sl: f.sl,
            sr: f.sr,
        }
    }

    /// The mass and normal momentum fluxes through a ray λ0 inside the fan: the star density
    /// ρ*_K = d_K/(S_K − S*) of the side of λ0 moving at S* − λ0, and that times S* plus p*.
    #[inline(always)]
    fn flux(&self, lambda0: f64) -> (f64, f64) {
        let rho_star = if lambda0 <= self.s_star {
            self.dl / (self.sl - self.s_star)
        } else {
            self.dr / (self.sr - self.s_star)
        };
        let mass = rho_star * (self.s_star - lambda0);
        (mass, mass * self.s_star + self.p_star)
    }
}

/// What MUSCL-HLLC computes once per particle and stage.
#[derive(Clone, Debug, Default)]
pub struct HllcScratch<const D: usize> {
    /// Density gradient of hydrostatic equilibrium ρ g / c² (empty without gravity).
    hydrostatic_slope: Vec<Vector<D>>,
    /// The gravity vector (`None` without gravity).
    gravity: Option<Vector<D>>,
}

/// The densities of a two-fluid pair under gravity, each side carried hydrostatically to the
/// contact that hydrostatics places between them (docs/theory.md §13.3): on the segment from i
/// to j (d = x_j − x_i, G = g·d) at the fraction θ where i's column, p_i + ρ_i θ G, and j's,
/// p_j − ρ_j (1 − θ) G, meet,
///
///   θ = (p_j − p_i − ρ_j G) / ((ρ_i − ρ_j) G),  clamped to [0, 1],
///
/// both densities those of that one pressure. A pair at rest in a hydrostatic state, wherever
/// its contact lies, then meets at one pressure; only a mismatch beyond the clamped contact is
/// left. Carried to the midpoint instead, a water particle two rows below the first air row
/// meets it ½ (ρ_water − ρ_air) g Δx apart.
#[inline]
fn contact_states<E: Material, const D: usize>(
    eos: &E,
    f: &Fields<D>,
    (i, j): (usize, usize),
    (yi, yj): (f64, f64),
    g_d: f64,
) -> Option<(f64, f64)> {
    let (ri, rj) = (f.rho[i], f.rho[j]);
    let span = (ri - rj) * g_d;
    let theta = if span != 0.0 {
        ((f.p[j] - f.p[i] - rj * g_d) / span).clamp(0.0, 1.0)
    } else {
        0.5
    };
    // From the contact on to the midpoint along the lighter fluid's profile: the pair's pressure
    // is then the light fluid's own midpoint value, which its particles' balance needs; the
    // heavy fluid, stiffer by the density ratio, takes the difference.
    let lift = ri.min(rj) * (0.5 - theta) * g_d;
    let pi = f.p[i] + ri * theta * g_d + lift;
    let pj = f.p[j] - rj * (1.0 - theta) * g_d + lift;
    Some((eos.density_at(pi, yi)?, eos.density_at(pj, yj)?))
}

/// MUSCL-HLLC, the Riemann-solver SPH-ALE of J.-P. Vila (1999), Math. Models Methods Appl.
/// Sci. 9(2), 161–209, doi:10.1142/S0218202599000117: MUSCL reconstruction with limiter `L` and
/// the HLLC flux of E. F. Toro, M. Spruce, W. Speares (1994), Shock Waves 4, 25–34,
/// doi:10.1007/BF01414629, for one barotropic fluid (docs/theory.md §4).
#[derive(Clone, Copy, Debug)]
pub struct HllcFlux<L: Limiter> {
    /// Below this λ_min on either side the pair falls back to first order (docs/theory.md §4.2):
    /// one-sided neighbourhoods give wrong slopes at free surfaces.
    pub surface_lambda: f64,
    /// Thornber et al.'s low-Mach velocity reconstruction ([`low_mach_velocities`]).
    pub low_mach: bool,
    _limiter: std::marker::PhantomData<L>,
}

/// The low-Mach correction of B. Thornber, A. Mosedale, D. Drikakis, D. Youngs, R. J. R.
/// Williams (2008), "An improved reconstruction method for compressible flows with low Mach
/// number features", J. Comput. Phys. 227, 4873–4894 (from our notes): the
/// velocity jump the Riemann problem sees is scaled by z = min(1, max(M_L, M_R)), the pair's
/// local Mach number, about the states' mean. A Riemann solver's pressure carries ρc Δv/2 of
/// dissipation; at M ≪ 1 that is O(1/M) times the flow's own ρ U Δv (docs/theory.md §4.5), and
/// with z it becomes ρ |v| Δv/2. The density jump, whose dissipation Δp/(2c) in the mass flux
/// scales correctly, is kept; above M = 1 the flux is Toro's. Not for fluid at rest: as z → 0
/// nothing damps particle-scale velocity noise: the hydrostatic tank's speeds grow to
/// 0.4 √(gH) by t = 20 √(H/g) (docs/theory.md §4.6).
#[inline(always)]
fn low_mach_velocities<const D: usize>(
    left: &mut RiemannState<D>,
    right: &mut RiemannState<D>,
    (cl, cr): (f64, f64),
) {
    let z = (left.v.norm() / cl).max(right.v.norm() / cr).min(1.0);
    let (mean, half_jump) = ((left.v + right.v) * 0.5, (right.v - left.v) * (0.5 * z));
    left.v = mean - half_jump;
    right.v = mean + half_jump;
}

impl<L: Limiter> HllcFlux<L> {
    /// MUSCL-HLLC with the free-surface first-order threshold `surface_lambda`.
    pub fn new(surface_lambda: f64) -> Self {
        Self {
            surface_lambda,
            low_mach: false,
            _limiter: std::marker::PhantomData,
        }
    }

    /// The same with Thornber et al.'s low-Mach velocity reconstruction.
    pub fn with_low_mach(self, low_mach: bool) -> Self {
        Self { low_mach, ..self }
    }

    /// Reconstructed left (i) and right (j) states at the pair midpoint.
    #[inline]
    fn reconstruct<E: Material, const D: usize>(
        &self,
        eos: &E,
        f: &Fields<D>,
        s: &HllcScratch<D>,
        i: usize,
        j: usize,
        rij: &Vector<D>,
    ) -> (RiemannState<D>, RiemannState<D>) {
        // Piecewise-constant states, hydrostatically reconstructed under gravity (Audusse et
        // al. 2004's idea): each density is carried to the midpoint along its own hydrostatic
        // profile, so that a fluid at rest meets equal states there. Without it the HLL mass
        // flux −½ c Δρ of the hydrostatic jump Δρ = ρ g·Δx / c² pumps mass upwards through
        // every first-order pair and the surface layers of a tank at rest never settle.
        let hydrostatic = |k: usize, towards: Vector<D>| match s.hydrostatic_slope.get(k) {
            Some(slope) => f.rho[k] + 0.5 * slope.dot(&towards),
            None => f.rho[k],
        };
        // Built only where used: most pairs of a second-order run never fall back.
        let (yi, yj) = (f.mass_fraction::<E>(i), f.mass_fraction::<E>(j));
        let interface = at_interface::<E, D>(f, i, j);
        if let (true, Some(g)) = (interface, s.gravity)
            && let Some((rho_l, rho_r)) = contact_states(eos, f, (i, j), (yi, yj), -g.dot(rij))
        {
            let state = |rho, v, y| RiemannState { rho, v, y };
            return (state(rho_l, f.v[i], yi), state(rho_r, f.v[j], yj));
        }
        let first = || {
            (
                RiemannState {
                    rho: hydrostatic(i, -rij),
                    v: f.v[i],
                    y: yi,
                },
                RiemannState {
                    rho: hydrostatic(j, *rij),
                    v: f.v[j],
                    y: yj,
                },
            )
        };
        if !L::SECOND_ORDER || at_surface(f, i, j, self.surface_lambda) || interface {
            return first();
        }
        match (
            reconstruct_towards::<L, D>(f, i, j, &-rij),
            reconstruct_towards::<L, D>(f, j, i, rij),
        ) {
            (Some((rho_l, vl)), Some((rho_r, vr))) => (
                RiemannState {
                    rho: rho_l,
                    v: vl,
                    y: yi,
                },
                RiemannState {
                    rho: rho_r,
                    v: vr,
                    y: yj,
                },
            ),
            _ => first(),
        }
    }
}

impl<L: Limiter, const D: usize> NumericalFlux<D> for HllcFlux<L> {
    const NEEDS_GRADIENTS: bool = L::SECOND_ORDER;
    type Scratch = HllcScratch<D>;

    fn prepare<E: Material>(
        &self,
        _eos: &E,
        f: &Fields<D>,
        _x: &[Vector<D>],
        gravity: Option<Vector<D>>,
        s: &mut HllcScratch<D>,
    ) {
        s.hydrostatic_slope.clear();
        s.gravity = gravity;
        let Some(g) = gravity else {
            return;
        };
        let (rho, c) = (&f.rho, &f.c);
        s.hydrostatic_slope.par_extend(
            rho.par_iter()
                .zip(c.par_iter())
                .map(|(rho, c)| g * (rho / (c * c))),
        );
    }

    #[inline(always)]
    fn pair_flux<E: Material>(
        &self,
        eos: &E,
        fields: &Fields<D>,
        scratch: &HllcScratch<D>,
        i: usize,
        j: usize,
        rij: &Vector<D>,
        a: &Vector<D>,
    ) -> PairFlux<D> {
        let norm = a.norm();
        if norm == 0.0 {
            return PairFlux::zero();
        }
        let n = a * (1.0 / norm);
        let (mut left, mut right) = self.reconstruct::<E, D>(eos, fields, scratch, i, j, rij);
        if self.low_mach {
            low_mach_velocities(&mut left, &mut right, (fields.c[i], fields.c[j]));
        }
        let (mass, momentum) = if at_interface::<E, D>(fields, i, j) {
            let drift = |k: usize| fields.v0[k] - fields.v[k];
            hllc_at_contact(eos, &left, &right, &n, 0.5 * (drift(i) + drift(j)).dot(&n))
        } else {
            let lambda0 = 0.5 * (fields.v0[i] + fields.v0[j]).dot(&n);
            hllc_ale(eos, &left, &right, &n, lambda0)
        };
        PairFlux {
            mass: norm * mass,
            momentum: momentum * norm,
        }
    }
}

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
#[inline]
pub fn hllc_ale<E: Material, const D: usize>(
    eos: &E,
    left: &RiemannState<D>,
    right: &RiemannState<D>,
    n: &Vector<D>,
    lambda0: f64,
) -> (f64, Vector<D>) {
    let (rl, rr) = (left.rho, right.rho);
    let (ul, ur) = (left.v.dot(n), right.v.dot(n));
    let (pl, cl) = eos.state(rl, left.y).pair();
    let (pr, cr) = eos.state(rr, right.y).pair();
    let sl = (ul - cl).min(ur - cr);
    let sr = (ul + cl).max(ur + cr);
    let (g_mass, g_normal) = if lambda0 <= sl {
        (rl * (ul - lambda0), rl * ul * (ul - lambda0) + pl)
    } else if lambda0 >= sr {
        (rr * (ur - lambda0), rr * ur * (ur - lambda0) + pr)
    } else if E::MIXTURE {
        // The star states ρ*_K = ρ_K (S_K − u_K)/(S_K − S*) either side of Toro's contact: a
        // density jump at rest (S* = λ0 = 0) exchanges no mass, where the HLL average would
        // pump ½ S Δρ across a 1000:1 interface.
        let Contact {
            s_star,
            p_star,
            dl,
            dr,
        } = Contact::new((rl, ul, pl), (rr, ur, pr), sl, sr);
        let rho_star = if lambda0 <= s_star {
            dl / (sl - s_star)
        } else {
            dr / (sr - s_star)
        };
        let mass = rho_star * (s_star - lambda0);
        (mass, mass * s_star + p_star)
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
    // The contact carries the tangential velocity; its side is the sign of the mass flux
    // (ρ_hll (S* − λ0) inside the fan, supersonic branches agree).
    let upwind = if g_mass >= 0.0 { left } else { right };
    let tangential = upwind.v - n * upwind.v.dot(n);
    (g_mass, n * g_normal + tangential * g_mass)
}

/// The contact wave of Toro, Spruce & Speares (1994) between two states (ρ, u, p) and the
/// outer wave speeds S_L, S_R: S*, p* and the mass fluxes ρ_K (S_K − u_K) into either wave.
struct Contact {
    s_star: f64,
    p_star: f64,
    dl: f64,
    dr: f64,
}

impl Contact {
    #[inline]
    fn new((rl, ul, pl): (f64, f64, f64), (rr, ur, pr): (f64, f64, f64), sl: f64, sr: f64) -> Self {
        let (dl, dr) = (rl * (sl - ul), rr * (sr - ur));
        let s_star = ((pr - pl + ul * dl - ur * dr) / (dl - dr)).clamp(sl, sr);
        Self {
            s_star,
            p_star: pl + dl * (s_star - ul),
            dl,
            dr,
        }
    }
}

/// What MUSCL-HLLC computes once per particle and stage.
#[derive(Clone, Debug, Default)]
pub struct HllcScratch<const D: usize> {
    /// Density gradient of hydrostatic equilibrium ρ g / c² (empty without gravity).
    hydrostatic_slope: Vec<Vector<D>>,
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
    _limiter: std::marker::PhantomData<L>,
}

impl<L: Limiter> HllcFlux<L> {
    /// MUSCL-HLLC with the free-surface first-order threshold `surface_lambda`.
    pub fn new(surface_lambda: f64) -> Self {
        Self {
            surface_lambda,
            _limiter: std::marker::PhantomData,
        }
    }

    /// Reconstructed left (i) and right (j) states at the pair midpoint.
    #[inline]
    fn reconstruct<E: Material, const D: usize>(
        &self,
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
        if !L::SECOND_ORDER
            || at_surface(f, i, j, self.surface_lambda)
            || at_interface::<E, D>(f, i, j)
        {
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
        let n = a / norm;
        let (left, right) = self.reconstruct::<E, D>(fields, scratch, i, j, rij);
        let lambda0 = 0.5 * (fields.v0[i] + fields.v0[j]).dot(&n);
        let (mass, momentum) = hllc_ale(eos, &left, &right, &n, lambda0);
        PairFlux {
            mass: norm * mass,
            momentum: momentum * norm,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::flux::FirstOrder;
    use crate::physics::eos::{EquationOfState, Linear, Tait};
    use proptest::prelude::*;

    fn state(rho: f64, vx: f64, vy: f64) -> RiemannState<2> {
        RiemannState {
            rho,
            v: Vector::<2>::new(vx, vy),
            y: 1.0,
        }
    }

    fn physical_flux(
        eos: &Tait,
        s: &RiemannState<2>,
        n: &Vector<2>,
        lambda0: f64,
    ) -> (f64, Vector<2>) {
        let u = s.v.dot(n);
        (
            s.rho * (u - lambda0),
            s.v * s.rho * (u - lambda0) + n * eos.pressure(s.rho),
        )
    }

    proptest! {
        /// F(U, U) = F(U) for any interface speed.
        #[test]
        fn consistent(rho in 900.0f64..1100.0, vx in -5.0f64..5.0, vy in -5.0f64..5.0,
                      angle in 0.0f64..6.3, lambda0 in -20.0f64..20.0) {
            let eos = Tait::new(1000.0, 10.0, 7.0, 0.0);
            let n = Vector::<2>::new(angle.cos(), angle.sin());
            let s = state(rho, vx, vy);
            let (m, q) = hllc_ale(&eos, &s, &s, &n, lambda0);
            let (m_ex, q_ex) = physical_flux(&eos, &s, &n, lambda0);
            let scale = rho * 30.0 + eos.pressure(rho).abs();
            prop_assert!((m - m_ex).abs() <= 1e-12 * scale);
            prop_assert!((q - q_ex).norm() <= 1e-12 * scale * 10.0);
        }

        /// Swapping the sides and reversing the normal reverses the flux (mirror symmetry).
        #[test]
        fn mirror_symmetric(rl in 900.0f64..1100.0, rr in 900.0f64..1100.0,
                            v in prop::array::uniform4(-5.0f64..5.0),
                            angle in 0.0f64..6.3, lambda0 in -15.0f64..15.0) {
            let eos = Linear::new(1000.0, 10.0, 0.0);
            let n = Vector::<2>::new(angle.cos(), angle.sin());
            let (l, r) = (state(rl, v[0], v[1]), state(rr, v[2], v[3]));
            let (m, q) = hllc_ale(&eos, &l, &r, &n, lambda0);
            let (m2, q2) = hllc_ale(&eos, &r, &l, &(-n), -lambda0);
            let scale = 1e-12 * (1100.0 * 20.0 + 1e5);
            prop_assert!((m + m2).abs() <= scale, "{m} vs {m2}");
            prop_assert!((q + q2).norm() <= scale, "{q} vs {q2}");
        }
    }

    /// Two particles at rest one above the other with the exact hydrostatic Tait densities:
    /// the first-order pair exchanges no mass under gravity (to the O(Δx²) curvature of ρ(z)),
    /// and does without the hydrostatic reconstruction (the check that the test can fail).
    #[test]
    fn fluid_at_rest_under_gravity_exchanges_no_mass() {
        let eos = Tait::new(1000.0, 30.0, 7.0, 0.0);
        let g = Vector::<2>::new(0.0, -9.81);
        let dz = 0.02;
        let mut f = Fields::<2>::default();
        f.resize(2, false, false, false);
        let x = [Vector::<2>::new(0.0, 0.5), Vector::<2>::new(0.0, 0.5 - dz)];
        // Exact equilibrium of a barotropic fluid: Φ(ρ) − g·x is constant (Newton on Φ,
        // dΦ/dρ = c²/ρ, from the upper particle at half depth).
        f.rho[0] = eos.density(1000.0 * 9.81 * 0.5).unwrap();
        let target = eos.enthalpy(f.rho[0]) + g.dot(&(x[1] - x[0]));
        f.rho[1] = f.rho[0];
        for _ in 0..20 {
            let (_, c) = eos.pressure_and_sound_speed(f.rho[1]);
            f.rho[1] -= (eos.enthalpy(f.rho[1]) - target) * f.rho[1] / (c * c);
        }
        for k in 0..2 {
            (f.p[k], f.c[k]) = eos.pressure_and_sound_speed(f.rho[k]);
        }
        let flux = HllcFlux::<FirstOrder>::new(0.75);
        let (rij, a) = (x[0] - x[1], Vector::<2>::new(0.0, -1.0));
        // The HLL mass flux of the raw hydrostatic jump, ½ c Δρ.
        let unbalanced = 0.5 * f.c[0] * (f.rho[1] - f.rho[0]);
        let mut scratch = HllcScratch::default();
        NumericalFlux::<2>::prepare(&flux, &eos, &f, &x, None, &mut scratch);
        let raw = flux.pair_flux(&eos, &f, &scratch, 0, 1, &rij, &a).mass;
        assert!(
            (raw.abs() - unbalanced).abs() < 1e-3 * unbalanced,
            "{raw} vs {unbalanced}"
        );
        NumericalFlux::<2>::prepare(&flux, &eos, &f, &x, Some(g), &mut scratch);
        let balanced = flux.pair_flux(&eos, &f, &scratch, 0, 1, &rij, &a);
        assert!(
            balanced.mass.abs() < 1e-6 * unbalanced,
            "{} vs {unbalanced}",
            balanced.mass
        );
        // The pressure still holds the column: the momentum flux is the mean pressure.
        let mean = 0.5 * (f.p[0] + f.p[1]);
        assert!((balanced.momentum[1] + mean).abs() < 1e-3 * f.p[1]);
    }

    /// Water against air at one pressure and at rest: the contact's star states exchange no
    /// mass, for a fixed or a moving interface, where the HLL average pumps ½ S Δρ across.
    /// And F(U, U) = F(U) for a mixed state.
    #[test]
    fn two_fluid_contact_at_rest_exchanges_no_mass() {
        use crate::physics::mixture::Mixture;
        let m = Mixture {
            first: Tait::new(1000.0, 30.0, 7.0, 0.0),
            second: Linear::new(1.0, 60.0, 0.0),
        };
        let n = Vector::<2>::new(1.0, 0.0);
        let p = 500.0;
        let water = RiemannState {
            rho: m.density_at(p, 1.0).unwrap(),
            v: Vector::<2>::new(0.0, 0.3),
            y: 1.0,
        };
        let air = RiemannState {
            rho: m.density_at(p, 0.0).unwrap(),
            v: Vector::<2>::new(0.0, -0.2),
            y: 0.0,
        };
        let (mass, momentum) = hllc_ale(&m, &water, &air, &n, 0.0);
        assert!(mass.abs() < 1e-9, "mass flux {mass}");
        assert!((momentum[0] - p).abs() < 1e-9 * p, "{momentum}");
        assert!(momentum[1].abs() < 1e-9);
        let single = Tait::new(1000.0, 30.0, 7.0, 0.0);
        let (hll, _) = hllc_ale(&single, &water, &RiemannState { y: 1.0, ..air }, &n, 0.0);
        assert!(hll.abs() > 1e3, "the HLL average pumps {hll}");
        // Consistency for a mixed state moving through a moving interface.
        let mixed = RiemannState {
            rho: m.rest_density(0.3),
            v: Vector::<2>::new(1.5, -0.4),
            y: 0.3,
        };
        let (mass, momentum) = hllc_ale(&m, &mixed, &mixed, &n, 0.7);
        let pm = m.state(mixed.rho, 0.3).p;
        assert!((mass - mixed.rho * 0.8).abs() < 1e-9 * mixed.rho);
        let exact = mixed.v * (mixed.rho * 0.8) + n * pm;
        assert!((momentum - exact).norm() < 1e-9 * (pm.abs() + mixed.rho));
    }

    #[test]
    fn supersonic_interface_takes_upwind_state() {
        let eos = Tait::new(1000.0, 10.0, 7.0, 0.0);
        let n = Vector::<2>::new(1.0, 0.0);
        let (l, r) = (state(1000.0, 0.0, 1.0), state(1010.0, 0.0, -1.0));
        let (m, q) = hllc_ale(&eos, &l, &r, &n, -50.0);
        let (me, qe) = physical_flux(&eos, &l, &n, -50.0);
        assert_eq!((m, q), (me, qe));
    }
}

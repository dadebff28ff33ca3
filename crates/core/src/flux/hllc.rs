//! MUSCL-HLLC for one barotropic fluid (SCHEME §3.1–3.3, §11.12): the HLL flux for (ρ, ρu)
//! with the tangential momentum upwinded by the contact, evaluated on the ray of the moving
//! ALE interface.

use super::muscl::{Limiter, at_surface, reconstruct_towards};
use super::{NumericalFlux, PairFlux};
use crate::Vector;
use crate::eos::EquationOfState;
use crate::fields::Fields;

/// One side of a pair Riemann problem.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RiemannState<const D: usize> {
    /// Density.
    pub rho: f64,
    /// Velocity.
    pub v: Vector<D>,
}

/// ALE flux g(n) = (ρ(u − λ0), ρv(u − λ0) + p n) of the HLL(C) fan between `left` and `right`
/// along unit normal `n`, through an interface moving at normal speed `lambda0`
/// (SCHEME §3.3 table). Wave speeds: Davis/Einfeldt.
#[inline]
pub fn hllc_ale<E: EquationOfState, const D: usize>(
    eos: &E,
    left: &RiemannState<D>,
    right: &RiemannState<D>,
    n: &Vector<D>,
    lambda0: f64,
) -> (f64, Vector<D>) {
    let (rl, rr) = (left.rho, right.rho);
    let (ul, ur) = (left.v.dot(n), right.v.dot(n));
    let (pl, cl) = eos.pressure_and_sound_speed(rl);
    let (pr, cr) = eos.pressure_and_sound_speed(rr);
    let sl = (ul - cl).min(ur - cr);
    let sr = (ul + cl).max(ur + cr);
    let (g_mass, g_normal) = if lambda0 <= sl {
        (rl * (ul - lambda0), rl * ul * (ul - lambda0) + pl)
    } else if lambda0 >= sr {
        (rr * (ur - lambda0), rr * ur * (ur - lambda0) + pr)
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

/// The classical SPH-ALE Riemann flux: MUSCL reconstruction with limiter `L` and HLLC.
#[derive(Clone, Copy, Debug)]
pub struct HllcFlux<L: Limiter> {
    /// Below this λ_min on either side the pair falls back to first order (SCHEME §11.11):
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
    fn reconstruct<const D: usize>(
        &self,
        f: &Fields<D>,
        i: usize,
        j: usize,
        rij: &Vector<D>,
    ) -> (RiemannState<D>, RiemannState<D>) {
        let first = (
            RiemannState {
                rho: f.rho[i],
                v: f.v[i],
            },
            RiemannState {
                rho: f.rho[j],
                v: f.v[j],
            },
        );
        if !L::SECOND_ORDER || at_surface(f, i, j, self.surface_lambda) {
            return first;
        }
        match (
            reconstruct_towards::<L, D>(f, i, j, &-rij),
            reconstruct_towards::<L, D>(f, j, i, rij),
        ) {
            (Some((rho_l, vl)), Some((rho_r, vr))) => (
                RiemannState { rho: rho_l, v: vl },
                RiemannState { rho: rho_r, v: vr },
            ),
            _ => first,
        }
    }
}

impl<L: Limiter, const D: usize> NumericalFlux<D> for HllcFlux<L> {
    const NEEDS_GRADIENTS: bool = L::SECOND_ORDER;

    #[inline]
    fn pair_flux<E: EquationOfState>(
        &self,
        eos: &E,
        fields: &Fields<D>,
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
        let (left, right) = self.reconstruct(fields, i, j, rij);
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
    use crate::eos::{Linear, Tait};
    use proptest::prelude::*;

    fn state(rho: f64, vx: f64, vy: f64) -> RiemannState<2> {
        RiemannState {
            rho,
            v: Vector::<2>::new(vx, vy),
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

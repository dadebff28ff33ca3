//! What a particle holds (docs/theory.md §13): one barotropic fluid, or two in pressure
//! equilibrium (the bi-fluid model). The scheme is monomorphised over a [`Material`]: every
//! [`EquationOfState`] is one, with no mass fraction carried and no closure solved, so a
//! one-fluid case pays nothing for the second phase; [`Mixture`] is the two-fluid one.
//!
//! A two-fluid particle carries its mass fraction Y = ρ̃₁/ρ of fluid 1 (ρ̃₁ = α ρ₁ the partial
//! density). The volume fraction α follows from pressure equilibrium,
//!   p₁(Yρ/α) = p₂((1 − Y)ρ/(1 − α)),
//! whose left side falls from +∞ to its least value and whose right side rises to +∞ as α goes
//! from 0 to 1: one root, found in closed form for two linear laws and by Newton's method kept
//! inside a shrinking bracket otherwise. The mixture's sound speed is Wood's,
//!   1/(ρc²) = α/(ρ₁c₁²) + (1 − α)/(ρ₂c₂²),
//! which falls far below both fluids' at intermediate α.

use crate::physics::eos::EquationOfState;

/// Mass fractions closer than this to 0 or 1 are a pure fluid: the closure is skipped, and
/// the other fluid's equation of state is never asked for a density it may not have.
pub const PURE: f64 = 1e-10;

/// The closed state of a particle: pressure, sound speed and volume fraction α of fluid 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Closure {
    /// Pressure p.
    pub p: f64,
    /// Sound speed c (Wood's for a mixed particle).
    pub c: f64,
    /// Volume fraction α of fluid 1 (1 for a single fluid).
    pub alpha: f64,
}

impl Closure {
    /// (p, c).
    #[inline(always)]
    pub fn pair(&self) -> (f64, f64) {
        (self.p, self.c)
    }
}

/// The constitutive model of the particles: pressure and sound speed from the density and,
/// for two fluids, the mass fraction `y` of fluid 1 (ignored by a single fluid).
pub trait Material: Copy + Send + Sync + 'static {
    /// Whether particles carry a mass fraction (two fluids). Decided at compile time: the
    /// passes that only a mixture needs are not compiled into a one-fluid scheme.
    const MIXTURE: bool;
    /// p, c and α at density `rho`.
    fn state(&self, rho: f64, y: f64) -> Closure;
    /// The density at pressure `p`; `None` where a fluid present has no density for it.
    fn density_at(&self, p: f64, y: f64) -> Option<f64>;
    /// The barotropic potential Φ = ∫ dp/ρ at fixed composition (docs/theory.md §3), each fluid
    /// referred to its own reference density: only differences within one composition mean
    /// anything.
    fn potential(&self, rho: f64, y: f64) -> f64;
    /// Specific potential energy (per unit mass, docs/theory.md (3.1), §13).
    fn specific_energy(&self, rho: f64, y: f64) -> f64;
    /// The density of the composition at the fluids' reference densities.
    fn rest_density(&self, y: f64) -> f64;
    /// The least pressure a wall exerts (crate::boundary::walls): min(p(ρ0), 0) of each fluid.
    fn pressure_floor(&self) -> f64;
    /// The dynamic viscosity μ for kinematic viscosities `nu` of fluid 1 and 2
    /// (docs/theory.md §13: μ = α ρ₁ ν₁ + (1 − α) ρ₂ ν₂ = ρ (Y ν₁ + (1 − Y) ν₂)).
    fn dynamic_viscosity(&self, rho: f64, y: f64, nu: [f64; 2]) -> f64;
}

impl<E: EquationOfState> Material for E {
    const MIXTURE: bool = false;
    #[inline(always)]
    fn state(&self, rho: f64, _y: f64) -> Closure {
        let (p, c) = self.pressure_and_sound_speed(rho);
        Closure { p, c, alpha: 1.0 }
    }
    #[inline]
    fn density_at(&self, p: f64, _y: f64) -> Option<f64> {
        EquationOfState::density(self, p)
    }
    #[inline]
    fn potential(&self, rho: f64, _y: f64) -> f64 {
        self.enthalpy(rho)
    }
    fn specific_energy(&self, rho: f64, _y: f64) -> f64 {
        EquationOfState::energy(self, rho)
    }
    fn rest_density(&self, _y: f64) -> f64 {
        EquationOfState::reference_density(self)
    }
    fn pressure_floor(&self) -> f64 {
        self.pressure(EquationOfState::reference_density(self))
            .min(0.0)
    }
    #[inline]
    fn dynamic_viscosity(&self, rho: f64, _y: f64, nu: [f64; 2]) -> f64 {
        rho * nu[0]
    }
}

/// Two barotropic fluids in pressure equilibrium within each particle: the bi-fluid
/// volume-fraction model of the SPH-ALE lineage (Vila's group: S. Chantepedrix 2004,
/// G. Cueille 2005, N. Grenier 2009, PhD theses; as presented by Collé, Limido & Vila 2017,
/// docs/theory.md §13). `first` is fluid 1, whose mass fraction the particles carry.
#[derive(Clone, Copy, Debug)]
pub struct Mixture<A, B> {
    /// Fluid 1.
    pub first: A,
    /// Fluid 2.
    pub second: B,
}

impl<A: EquationOfState, B: EquationOfState> Mixture<A, B> {
    /// α of the mixed particle with partial densities `r1` = Yρ and `r2` = (1 − Y)ρ, both > 0.
    fn volume_fraction(&self, r1: f64, r2: f64) -> f64 {
        if let (Some((c1, q1)), Some((c2, q2))) = (self.first.linear(), self.second.linear()) {
            // p_k = c_k² ρ_k + q_k: K α² − (K + a + b) α + a = 0 with a = c₁² ρ̃₁, b = c₂² ρ̃₂,
            // K = q₂ − q₁; the root in (0, 1), written without cancellation
            // (S² − 4Ka = (K − a + b)² + 4ab ≥ 0).
            let (a, b, k) = (c1 * c1 * r1, c2 * c2 * r2, q2 - q1);
            let s = k + a + b;
            return 2.0 * a / (s + ((k - a + b) * (k - a + b) + 4.0 * a * b).sqrt());
        }
        // f(α) = p₁(r1/α) − p₂(r2/(1 − α)) falls strictly on (0, 1); keep a bracket
        // [lo, hi] around its root and take Newton's step where it stays inside.
        let f = |alpha: f64| {
            let (p1, c1) = self.first.pressure_and_sound_speed(r1 / alpha);
            let (p2, c2) = self.second.pressure_and_sound_speed(r2 / (1.0 - alpha));
            let slope = -c1 * c1 * r1 / (alpha * alpha) - c2 * c2 * r2 / ((1.0 - alpha).powi(2));
            (p1 - p2, slope)
        };
        let (v1, v2) = (
            r1 / EquationOfState::reference_density(&self.first),
            r2 / EquationOfState::reference_density(&self.second),
        );
        let (mut lo, mut hi) = (0.0, 1.0);
        let mut alpha = v1 / (v1 + v2);
        for _ in 0..100 {
            let (value, slope) = f(alpha);
            if value > 0.0 {
                lo = alpha;
            } else {
                hi = alpha;
            }
            let newton = alpha - value / slope;
            let next = if newton > lo && newton < hi {
                newton
            } else {
                0.5 * (lo + hi)
            };
            if (next - alpha).abs() <= 1e-15 * alpha.min(1.0 - alpha).max(f64::MIN_POSITIVE)
                || hi - lo <= 4.0 * f64::EPSILON * alpha
            {
                return next;
            }
            alpha = next;
        }
        alpha
    }
}

impl<A: EquationOfState, B: EquationOfState> Material for Mixture<A, B> {
    const MIXTURE: bool = true;

    #[inline]
    fn state(&self, rho: f64, y: f64) -> Closure {
        if y >= 1.0 - PURE {
            let (p, c) = self.first.pressure_and_sound_speed(rho);
            return Closure { p, c, alpha: 1.0 };
        }
        if y <= PURE {
            let (p, c) = self.second.pressure_and_sound_speed(rho);
            return Closure { p, c, alpha: 0.0 };
        }
        let (r1, r2) = (y * rho, (1.0 - y) * rho);
        let alpha = self.volume_fraction(r1, r2);
        let (p, c1) = self.first.pressure_and_sound_speed(r1 / alpha);
        let c2 = self.second.sound_speed(r2 / (1.0 - alpha));
        // Wood: 1/(ρc²) = α/(ρ₁c₁²) + (1 − α)/(ρ₂c₂²), with ρ_k = ρ̃_k / α_k.
        let compliance = alpha * alpha / (r1 * c1 * c1) + (1.0 - alpha).powi(2) / (r2 * c2 * c2);
        Closure {
            p,
            c: (1.0 / (rho * compliance)).sqrt(),
            alpha,
        }
    }

    fn density_at(&self, p: f64, y: f64) -> Option<f64> {
        // 1/ρ = Y/ρ₁(p) + (1 − Y)/ρ₂(p): the volumes of the two masses add.
        let volume1 = if y > PURE {
            y / EquationOfState::density(&self.first, p)?
        } else {
            0.0
        };
        let volume2 = if y < 1.0 - PURE {
            (1.0 - y) / EquationOfState::density(&self.second, p)?
        } else {
            0.0
        };
        Some(1.0 / (volume1 + volume2))
    }

    fn potential(&self, rho: f64, y: f64) -> f64 {
        // ∫ dp/ρ = Y ∫ dp/ρ₁ + (1 − Y) ∫ dp/ρ₂ along the equilibrium states.
        let Closure { alpha, .. } = self.state(rho, y);
        let phi1 = if alpha > 0.0 {
            y * self.first.enthalpy(y * rho / alpha)
        } else {
            0.0
        };
        let phi2 = if alpha < 1.0 {
            (1.0 - y) * self.second.enthalpy((1.0 - y) * rho / (1.0 - alpha))
        } else {
            0.0
        };
        phi1 + phi2
    }

    fn specific_energy(&self, rho: f64, y: f64) -> f64 {
        let Closure { alpha, .. } = self.state(rho, y);
        let e1 = if alpha > 0.0 {
            y * EquationOfState::energy(&self.first, y * rho / alpha)
        } else {
            0.0
        };
        let e2 = if alpha < 1.0 {
            (1.0 - y) * EquationOfState::energy(&self.second, (1.0 - y) * rho / (1.0 - alpha))
        } else {
            0.0
        };
        e1 + e2
    }

    fn rest_density(&self, y: f64) -> f64 {
        1.0 / (y / EquationOfState::reference_density(&self.first)
            + (1.0 - y) / EquationOfState::reference_density(&self.second))
    }

    fn pressure_floor(&self) -> f64 {
        Material::pressure_floor(&self.first).min(Material::pressure_floor(&self.second))
    }

    #[inline]
    fn dynamic_viscosity(&self, rho: f64, y: f64, nu: [f64; 2]) -> f64 {
        rho * (y * nu[0] + (1.0 - y) * nu[1])
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::eos::{IdealGas, Linear, Tait};
    use proptest::prelude::*;

    /// α by plain bisection on the equilibrium, the reference for both solvers.
    fn bisect<A: EquationOfState, B: EquationOfState>(m: &Mixture<A, B>, r1: f64, r2: f64) -> f64 {
        let (mut lo, mut hi) = (0.0f64, 1.0f64);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if m.first.pressure(r1 / mid) > m.second.pressure(r2 / (1.0 - mid)) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        0.5 * (lo + hi)
    }

    fn check<A: EquationOfState, B: EquationOfState>(m: &Mixture<A, B>, rho: f64, y: f64) {
        let s = m.state(rho, y);
        let alpha = bisect(m, y * rho, (1.0 - y) * rho);
        assert!(
            (s.alpha - alpha).abs() <= 1e-9 * alpha.min(1.0 - alpha).max(1e-12),
            "ρ {rho}, Y {y}: α {} against bisection {alpha}",
            s.alpha
        );
        // Pressure equilibrium, and the density at that pressure and Y is ρ again.
        let p2 = m.second.pressure((1.0 - y) * rho / (1.0 - s.alpha));
        assert!(
            (s.p - p2).abs() <= 1e-7 * s.p.abs().max(1.0),
            "p {} vs {p2}",
            s.p
        );
        let back = m.density_at(s.p, y).unwrap();
        assert!((back - rho).abs() <= 1e-8 * rho, "ρ {rho} → p → {back}");
        // Wood's c² = dp/dρ at fixed Y.
        let e = 1e-6 * rho;
        let dp = (m.state(rho + e, y).p - m.state(rho - e, y).p) / (2.0 * e);
        assert!(
            (dp - s.c * s.c).abs() <= 1e-5 * s.c * s.c,
            "c² {} vs dp/dρ {dp}",
            s.c * s.c
        );
        // dΦ/dρ = c²/ρ and de/dρ = p/ρ² at fixed Y.
        let dphi = (m.potential(rho + e, y) - m.potential(rho - e, y)) / (2.0 * e);
        assert!((dphi - s.c * s.c / rho).abs() <= 1e-5 * s.c * s.c / rho);
        let de = (m.specific_energy(rho + e, y) - m.specific_energy(rho - e, y)) / (2.0 * e);
        let scale = (s.p.abs() + s.c * s.c * rho * 1e-3) / (rho * rho);
        assert!((de - s.p / (rho * rho)).abs() <= 1e-4 * scale, "de/dρ {de}");
    }

    proptest! {
        /// Water (Tait) and air (isentropic gas) at absolute pressures, mixed at any Y.
        #[test]
        fn tait_and_gas_close(y in 0.001f64..0.999, squeeze in 0.9f64..1.1) {
            let m = Mixture {
                first: Tait::new(1000.0, 50.0, 7.0, 1e5),
                second: IdealGas::new(1.2, 1e5, 1.4),
            };
            let rho = squeeze * m.rest_density(y);
            check(&m, rho, y);
        }

        /// Two linear laws: the closed form against bisection (the check of docs/theory.md §13.1, here for both
        /// pressure offsets K of either sign).
        #[test]
        fn linear_pair_closes(y in 0.001f64..0.999, squeeze in 0.95f64..1.05,
                              p0 in -2e3f64..2e3) {
            let m = Mixture {
                first: Linear::new(1030.0, 20.0, p0),
                second: Linear::new(1.0, 30.0, 0.0),
            };
            let rho = squeeze * m.rest_density(y);
            check(&m, rho, y);
        }
    }

    #[test]
    fn pure_particles_take_their_fluid() {
        let (water, air) = (
            Tait::new(1000.0, 30.0, 7.0, 0.0),
            Linear::new(1.0, 60.0, 0.0),
        );
        let m = Mixture {
            first: water,
            second: air,
        };
        assert_eq!(m.state(1001.0, 1.0).p, water.pressure(1001.0));
        assert_eq!(m.state(1.01, 0.0).p, air.pressure(1.01));
        assert_eq!(m.state(1.01, 0.0).alpha, 0.0);
        // A pure fluid never asks the other one for a density (the gas has none at p < 0).
        let gas = Mixture {
            first: water,
            second: IdealGas::new(1.0, 1e5, 1.4),
        };
        assert!(gas.density_at(-10.0, 1.0).is_some());
        assert!(gas.density_at(-10.0, 0.5).is_none());
    }

    /// Wood's speed at α = ½ in water–air lies far below both fluids' (docs/theory.md §13.1).
    #[test]
    fn wood_speed_dips_between_the_fluids() {
        let m = Mixture {
            first: Tait::new(1000.0, 50.0, 7.0, 1e5),
            second: IdealGas::new(1.2, 1e5, 1.4),
        };
        let y = 1000.0 / 1001.2;
        let s = m.state(m.rest_density(y), y);
        assert!((s.alpha - 0.5).abs() < 1e-6);
        assert!(s.c < 30.0, "c {}", s.c);
    }
}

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

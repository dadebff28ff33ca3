//! Exact solution of the 1D barotropic Riemann problem (docs/theory.md §11), the reference for
//! the shock-tube validation (docs/validation/shock_tube.md). Works for any [`EquationOfState`]:
//! rarefaction integrals ∫c/ρ dρ are evaluated by quadrature, roots by bisection (slow but
//! unconditionally robust).

use crate::physics::eos::EquationOfState;

/// A 1D state (density, velocity).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State1d {
    /// Density.
    pub rho: f64,
    /// Velocity.
    pub u: f64,
}

/// The self-similar solution of one Riemann problem.
#[derive(Clone, Copy, Debug)]
pub struct ExactRiemann<E: EquationOfState> {
    eos: E,
    left: State1d,
    right: State1d,
    /// Density between the two waves.
    pub rho_star: f64,
    /// Velocity between the two waves.
    pub u_star: f64,
}

/// ∫_{a}^{b} c(s)/s ds by composite Simpson in ln s (the integrand is smooth there).
fn rarefaction_integral<E: EquationOfState>(eos: &E, a: f64, b: f64) -> f64 {
    const N: usize = 400;
    let (la, lb) = (a.ln(), b.ln());
    let h = (lb - la) / N as f64;
    let mut sum = eos.sound_speed(a) + eos.sound_speed(b);
    for k in 1..N {
        let w = if k % 2 == 1 { 4.0 } else { 2.0 };
        sum += w * eos.sound_speed((la + k as f64 * h).exp());
    }
    sum * h / 3.0
}

/// Root of an increasing function on [lo, hi] by bisection.
fn bisect(mut lo: f64, mut hi: f64, f: impl Fn(f64) -> f64) -> f64 {
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if f(mid) > 0.0 {
            hi = mid;
        } else {
            lo = mid;
        }
        if hi - lo <= 1e-15 * hi.abs() {
            break;
        }
    }
    0.5 * (lo + hi)
}

impl<E: EquationOfState> ExactRiemann<E> {
    /// Solves the Riemann problem between `left` (x < 0) and `right` (x > 0).
    pub fn new(eos: E, left: State1d, right: State1d) -> Self {
        let f = |k: &State1d, rho: f64| -> f64 {
            if rho <= k.rho {
                rarefaction_integral(&eos, k.rho, rho)
            } else {
                ((eos.pressure(rho) - eos.pressure(k.rho)) * (rho - k.rho) / (rho * k.rho)).sqrt()
            }
        };
        let lo = 1e-6 * left.rho.min(right.rho);
        let hi = 1e3 * left.rho.max(right.rho);
        let rho_star = bisect(lo, hi, |r| f(&left, r) + f(&right, r) + right.u - left.u);
        let u_star = 0.5 * (left.u + right.u) + 0.5 * (f(&right, rho_star) - f(&left, rho_star));
        Self {
            eos,
            left,
            right,
            rho_star,
            u_star,
        }
    }

    fn shock_speed(&self, k: &State1d, sign: f64) -> f64 {
        let (p, pk) = (self.eos.pressure(self.rho_star), self.eos.pressure(k.rho));
        k.u + sign * (self.rho_star * (p - pk) / (k.rho * (self.rho_star - k.rho))).sqrt()
    }

    /// Speed of the right-going shock (if the right wave is a shock).
    pub fn right_shock_speed(&self) -> Option<f64> {
        (self.rho_star > self.right.rho).then(|| self.shock_speed(&self.right, 1.0))
    }

    /// Speed of the left rarefaction head (if the left wave is a rarefaction).
    pub fn left_rarefaction_head(&self) -> Option<f64> {
        (self.rho_star <= self.left.rho).then(|| self.left.u - self.eos.sound_speed(self.left.rho))
    }

    /// The state on the ray x/t = `xi`.
    pub fn sample(&self, xi: f64) -> State1d {
        let star = State1d {
            rho: self.rho_star,
            u: self.u_star,
        };
        let c_star = self.eos.sound_speed(self.rho_star);
        if xi <= self.u_star {
            let l = self.left;
            if self.rho_star > l.rho {
                return if xi < self.shock_speed(&l, -1.0) {
                    l
                } else {
                    star
                };
            }
            if xi <= l.u - self.eos.sound_speed(l.rho) {
                return l;
            }
            if xi >= self.u_star - c_star {
                return star;
            }
            // Inside the fan: u = u_L − ∫_{ρL}^{ρ} c/s and u − c(ρ) = ξ; u − c decreases with ρ.
            let rho = bisect(self.rho_star, l.rho, |r| {
                xi - (l.u - rarefaction_integral(&self.eos, l.rho, r) - self.eos.sound_speed(r))
            });
            State1d {
                rho,
                u: l.u - rarefaction_integral(&self.eos, l.rho, rho),
            }
        } else {
            let r = self.right;
            if self.rho_star > r.rho {
                return if xi > self.shock_speed(&r, 1.0) {
                    r
                } else {
                    star
                };
            }
            if xi >= r.u + self.eos.sound_speed(r.rho) {
                return r;
            }
            if xi <= self.u_star + c_star {
                return star;
            }
            // u = u_R + ∫_{ρR}^{ρ} c/s and u + c(ρ) = ξ; u + c increases with ρ.
            let rho = bisect(self.rho_star, r.rho, |s| {
                r.u + rarefaction_integral(&self.eos, r.rho, s) + self.eos.sound_speed(s) - xi
            });
            State1d {
                rho,
                u: r.u + rarefaction_integral(&self.eos, r.rho, rho),
            }
        }
    }
}

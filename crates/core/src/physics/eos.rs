//! Barotropic equations of state p(ρ) (docs/theory.md §3).

/// A barotropic equation of state with everything the schemes and diagnostics need.
pub trait EquationOfState: Copy + Send + Sync + 'static {
    /// Pressure p(ρ).
    fn pressure(&self, rho: f64) -> f64;
    /// Sound speed c(ρ) = sqrt(p'(ρ)).
    fn sound_speed(&self, rho: f64) -> f64;
    /// Pressure and sound speed together (cheaper than two calls for power laws).
    fn pressure_and_sound_speed(&self, rho: f64) -> (f64, f64) {
        (self.pressure(rho), self.sound_speed(rho))
    }
    /// Inverse ρ(p); `None` where no positive density gives `p`.
    fn density(&self, p: f64) -> Option<f64>;
    /// Barotropic enthalpy Φ(ρ) = ∫_{ρ0}^{ρ} c²(s)/s ds, so that ∇Φ = ∇p/ρ.
    fn enthalpy(&self, rho: f64) -> f64;
    /// Specific potential energy e(ρ) = ∫_{ρ0}^{ρ} p(s)/s² ds (docs/theory.md (3.1)), used in
    /// the energy diagnostic (docs/theory.md (10.1)).
    fn energy(&self, rho: f64) -> f64;
    /// Reference density ρ0 (used for lattice set-up and diagnostics scales).
    fn reference_density(&self) -> f64;
    /// (c, q) where the law is linear, p = c² ρ + q: two linear fluids in pressure
    /// equilibrium close in closed form (crate::physics::mixture).
    fn linear(&self) -> Option<(f64, f64)> {
        None
    }
}

/// Integer exponents are common (Tait γ = 7) and `powi` is several times cheaper than `powf`.
#[derive(Clone, Copy, Debug)]
struct Exponent {
    value: f64,
    integer: Option<i32>,
}

impl Exponent {
    fn new(value: f64) -> Self {
        let integer = (value.fract() == 0.0 && value.abs() < 64.0).then_some(value as i32);
        Self { value, integer }
    }
    #[inline]
    fn pow(&self, x: f64) -> f64 {
        match self.integer {
            Some(n) => powi(x, n),
            None => x.powf(self.value),
        }
    }
}

/// x^n by repeated squaring, inlined: `f64::powi` with an exponent known only at run time is a
/// call to compiler-rt's `__powidf2` (3 % of a Tait step), and LLVM may even call it where a
/// branch excluded it (the intrinsic counts as free of side effects, so a branch around it can
/// become a select: the shifting's n = 4 shortcut still called it for every pair, 2 % of a
/// step). The multiplications come in that routine's order, so the results are the same to the
/// bit.
#[inline(always)]
pub(crate) fn powi(mut x: f64, n: i32) -> f64 {
    // Tait's γ = 7 needs the cube ((γ − 1)/2, twice per MUSCL-HLLC pair): straight-line, in the
    // loop's order.
    if n == 3 {
        return x * (x * x);
    }
    let mut b = n.unsigned_abs();
    let mut r = 1.0;
    loop {
        if b & 1 == 1 {
            r *= x;
        }
        b >>= 1;
        if b == 0 {
            break;
        }
        x *= x;
    }
    if n < 0 { 1.0 / r } else { r }
}

/// Tait / Cole: p = B[(ρ/ρ0)^γ − 1] + p_b, B = ρ0 c0²/γ (R. H. Cole (1948), Underwater
/// Explosions, Princeton University Press; the weakly compressible form of J. J. Monaghan
/// (1994), J. Comput. Phys. 110(2), 399–406, doi:10.1006/jcph.1994.1034; docs/theory.md §3).
#[derive(Clone, Copy, Debug)]
pub struct Tait {
    rho0: f64,
    /// 1/ρ0: the power's base ρ/ρ0 by a multiplication (a division stalled the pair flux).
    inv_rho0: f64,
    c0: f64,
    gamma: Exponent,
    /// γ − 1, the exponent of the enthalpy (evaluated per particle and stage by γ-SPH-ALE).
    gamma_minus_one: Exponent,
    /// (γ − 1)/2 where it is a whole number (γ = 7: 3). Then, with q = (ρ/ρ0)^((γ−1)/2),
    /// (ρ/ρ0)^γ = q² ρ/ρ0 and c = c0 q (c² = γB(ρ/ρ0)^γ/ρ = c0²(ρ/ρ0)^(γ−1)): the sound speed
    /// without a square root or a division, which MUSCL-HLLC needs twice per pair.
    half: Option<i32>,
    background: f64,
    b: f64,
}

impl Tait {
    /// (ρ/ρ0)^γ, and c where `half` gives it for free.
    #[inline(always)]
    fn powers(&self, rho: f64) -> (f64, Option<f64>) {
        let x = rho * self.inv_rho0;
        match self.half {
            Some(n) => {
                let q = powi(x, n);
                (q * q * x, Some(self.c0 * q.abs()))
            }
            None => (self.gamma.pow(x), None),
        }
    }

    /// Tait law with reference density `rho0`, sound speed `c0` at ρ0, exponent `gamma` and
    /// background pressure `background` (0 for free surfaces, docs/theory.md §3.4).
    pub fn new(rho0: f64, c0: f64, gamma: f64, background: f64) -> Self {
        Self {
            rho0,
            inv_rho0: 1.0 / rho0,
            c0,
            gamma: Exponent::new(gamma),
            gamma_minus_one: Exponent::new(gamma - 1.0),
            half: Exponent::new(0.5 * (gamma - 1.0))
                .integer
                .filter(|&n| n >= 0),
            background,
            b: rho0 * c0 * c0 / gamma,
        }
    }
}

impl EquationOfState for Tait {
    #[inline]
    fn pressure(&self, rho: f64) -> f64 {
        self.b * (self.powers(rho).0 - 1.0) + self.background
    }
    #[inline]
    fn sound_speed(&self, rho: f64) -> f64 {
        self.pressure_and_sound_speed(rho).1
    }
    #[inline]
    fn pressure_and_sound_speed(&self, rho: f64) -> (f64, f64) {
        // c² = γ B (ρ/ρ0)^γ / ρ reuses the power already needed for p.
        let (s, c) = self.powers(rho);
        let p = self.b * (s - 1.0) + self.background;
        (
            p,
            c.unwrap_or_else(|| (self.gamma.value * self.b * s / rho).sqrt()),
        )
    }
    fn density(&self, p: f64) -> Option<f64> {
        let base = 1.0 + (p - self.background) / self.b;
        (base > 0.0).then(|| self.rho0 * base.powf(1.0 / self.gamma.value))
    }
    fn enthalpy(&self, rho: f64) -> f64 {
        let g = self.gamma.value;
        self.c0 * self.c0 / (g - 1.0) * (self.gamma_minus_one.pow(rho / self.rho0) - 1.0)
    }
    fn energy(&self, rho: f64) -> f64 {
        let g = self.gamma.value;
        self.b * ((rho / self.rho0).powf(g - 1.0) - 1.0) / ((g - 1.0) * self.rho0)
            + (self.background - self.b) * (1.0 / self.rho0 - 1.0 / rho)
    }
    fn reference_density(&self) -> f64 {
        self.rho0
    }
}

/// Linear (stiffened) law: p = p0 + c0² (ρ − ρ0), the linearisation of any barotropic law at
/// ρ0 (docs/theory.md §3).
#[derive(Clone, Copy, Debug)]
pub struct Linear {
    rho0: f64,
    c0: f64,
    p0: f64,
}

impl Linear {
    /// Linear law with sound speed `c0` and pressure `p0` at `rho0`.
    pub fn new(rho0: f64, c0: f64, p0: f64) -> Self {
        Self { rho0, c0, p0 }
    }
}

impl EquationOfState for Linear {
    #[inline]
    fn pressure(&self, rho: f64) -> f64 {
        self.p0 + self.c0 * self.c0 * (rho - self.rho0)
    }
    #[inline]
    fn sound_speed(&self, _rho: f64) -> f64 {
        self.c0
    }
    fn density(&self, p: f64) -> Option<f64> {
        let rho = self.rho0 + (p - self.p0) / (self.c0 * self.c0);
        (rho > 0.0).then_some(rho)
    }
    fn enthalpy(&self, rho: f64) -> f64 {
        self.c0 * self.c0 * (rho / self.rho0).ln()
    }
    fn linear(&self) -> Option<(f64, f64)> {
        Some((self.c0, self.p0 - self.c0 * self.c0 * self.rho0))
    }
    fn energy(&self, rho: f64) -> f64 {
        let c2 = self.c0 * self.c0;
        (self.p0 - c2 * self.rho0) * (1.0 / self.rho0 - 1.0 / rho) + c2 * (rho / self.rho0).ln()
    }
    fn reference_density(&self) -> f64 {
        self.rho0
    }
}

/// Isentropic ideal gas: p = K ρ^γ with K = p_ref / ρ_ref^γ (docs/theory.md §3).
#[derive(Clone, Copy, Debug)]
pub struct IdealGas {
    k: f64,
    gamma: Exponent,
    rho0: f64,
}

impl IdealGas {
    /// Isentropic gas through (`rho0`, `p0`) with heat-capacity ratio `gamma`.
    pub fn new(rho0: f64, p0: f64, gamma: f64) -> Self {
        Self {
            k: p0 / rho0.powf(gamma),
            gamma: Exponent::new(gamma),
            rho0,
        }
    }
}

impl EquationOfState for IdealGas {
    #[inline]
    fn pressure(&self, rho: f64) -> f64 {
        self.k * self.gamma.pow(rho)
    }
    #[inline]
    fn sound_speed(&self, rho: f64) -> f64 {
        self.pressure_and_sound_speed(rho).1
    }
    #[inline]
    fn pressure_and_sound_speed(&self, rho: f64) -> (f64, f64) {
        let p = self.pressure(rho);
        (p, (self.gamma.value * p / rho).sqrt())
    }
    fn density(&self, p: f64) -> Option<f64> {
        (p > 0.0).then(|| (p / self.k).powf(1.0 / self.gamma.value))
    }
    fn enthalpy(&self, rho: f64) -> f64 {
        let g = self.gamma.value;
        g * self.k / (g - 1.0) * (rho.powf(g - 1.0) - self.rho0.powf(g - 1.0))
    }
    fn energy(&self, rho: f64) -> f64 {
        let g = self.gamma.value;
        self.k * (rho.powf(g - 1.0) - self.rho0.powf(g - 1.0)) / (g - 1.0)
    }
    fn reference_density(&self) -> f64 {
        self.rho0
    }
}

/// A law chosen at run time: the fluids of a two-fluid case, so that every pair of laws shares
/// one compiled scheme (crate::physics::mixture; a one-fluid scheme is compiled for its own law).
#[derive(Clone, Copy, Debug)]
pub enum Eos {
    /// Tait / Cole.
    Tait(Tait),
    /// Linear (stiffened).
    Linear(Linear),
    /// Isentropic ideal gas.
    IdealGas(IdealGas),
}

/// Calls `$body` with `$e` bound to the law inside `$eos`.
macro_rules! with_law {
    ($eos:expr, $e:ident => $body:expr) => {
        match $eos {
            Eos::Tait($e) => $body,
            Eos::Linear($e) => $body,
            Eos::IdealGas($e) => $body,
        }
    };
}

impl EquationOfState for Eos {
    #[inline]
    fn pressure(&self, rho: f64) -> f64 {
        with_law!(self, e => e.pressure(rho))
    }
    #[inline]
    fn sound_speed(&self, rho: f64) -> f64 {
        with_law!(self, e => e.sound_speed(rho))
    }
    #[inline]
    fn pressure_and_sound_speed(&self, rho: f64) -> (f64, f64) {
        with_law!(self, e => e.pressure_and_sound_speed(rho))
    }
    fn density(&self, p: f64) -> Option<f64> {
        with_law!(self, e => e.density(p))
    }
    fn enthalpy(&self, rho: f64) -> f64 {
        with_law!(self, e => e.enthalpy(rho))
    }
    fn energy(&self, rho: f64) -> f64 {
        with_law!(self, e => e.energy(rho))
    }
    fn reference_density(&self) -> f64 {
        with_law!(self, e => e.reference_density())
    }
    fn linear(&self) -> Option<(f64, f64)> {
        with_law!(self, e => e.linear())
    }
}

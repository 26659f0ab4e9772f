//! The ideal-gas equation of state P = (γ − 1) ρ u (docs/equations.md §1), with the γ-dependent
//! constants that the Riemann solvers use computed once.

use crate::Real;
use core::fmt;

/// An ideal gas with adiabatic index γ > 1.
///
/// The constants are Toro's G1…G8 (Toro 2009, §4.9, eq. 4.9 and the code of §4.9): they are
/// computed once here so that a Riemann solve in a pair loop pays for no divisions by γ.
///
/// ```
/// use gdisph_kernel::IdealGas;
///
/// let gas = IdealGas::new(1.4_f64).unwrap();
/// assert!((gas.pressure(1.0, 2.5) - 1.0).abs() < 1e-15);
/// assert!((gas.sound_speed(1.0, 1.0) - 1.4_f64.sqrt()).abs() < 1e-15);
/// assert!(IdealGas::new(1.0_f64).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IdealGas<T> {
    gamma: T,
    /// (γ − 1)/(2γ)
    pub g1: T,
    /// (γ + 1)/(2γ)
    pub g2: T,
    /// 2γ/(γ − 1)
    pub g3: T,
    /// 2/(γ − 1)
    pub g4: T,
    /// 2/(γ + 1)
    pub g5: T,
    /// (γ − 1)/(γ + 1)
    pub g6: T,
    /// (γ − 1)/2
    pub g7: T,
    /// γ − 1
    pub g8: T,
    /// 1/γ
    pub inv_gamma: T,
    /// G3 = 2γ/(γ − 1) when it is an integer n ≤ 16 to within 2ε·G3, the rounding of its
    /// formula (γ = 7/5 → 7, 5/3 → 5, 3/2 → 6, 2 → 4, 3 → 3), else 0: then p^{G3} = p^n takes
    /// a few multiplications.
    integer_g3: u32,
}

/// γ is not a finite number greater than one.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct InvalidGamma(pub f64);

impl fmt::Display for InvalidGamma {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "gamma {:?} must be a finite number greater than 1", self.0)
    }
}

impl core::error::Error for InvalidGamma {}

impl<T: Real> IdealGas<T> {
    /// The gas with adiabatic index `gamma`; an error unless γ is finite and γ > 1 (γ ≤ 1
    /// makes the sound speed and the Riemann invariants meaningless).
    pub fn new(gamma: T) -> Result<Self, InvalidGamma> {
        if !(gamma.is_finite() && gamma > T::one()) {
            return Err(InvalidGamma(gamma.as_f64()));
        }
        let one = T::one();
        let two = T::lit(2.0);
        Ok(Self {
            gamma,
            g1: (gamma - one) / (two * gamma),
            g2: (gamma + one) / (two * gamma),
            g3: two * gamma / (gamma - one),
            g4: two / (gamma - one),
            g5: two / (gamma + one),
            g6: (gamma - one) / (gamma + one),
            g7: (gamma - one) / two,
            g8: gamma - one,
            inv_gamma: one / gamma,
            integer_g3: {
                let g3 = two * gamma / (gamma - one);
                // The nearest integer by truncation of g3 + ½ (g3 > 2).
                match (g3 + T::lit(0.5)).to_u32() {
                    // Within the rounding of g3's own formula (1.5 ε·g3 at most for the usual
                    // γ): using n for g3 then errs no more than g3 itself, while a γ merely near
                    // such a value (2.99999: G3 = 3.000005) keeps its power.
                    Some(n) if n <= 16 && (g3 - T::from_count(n as usize)).abs() <= T::lit(2.0) * T::epsilon() * g3 => {
                        n
                    }
                    _ => 0,
                }
            },
        })
    }

    /// G3 = 2γ/(γ − 1) as an integer n ≤ 16 when it is one to round-off (γ = 5/3 → 5,
    /// 7/5 → 7), else `None`: p^{G3} is then p^n, a few multiplications instead of a power.
    ///
    /// ```
    /// use gdisph_kernel::IdealGas;
    /// assert_eq!(IdealGas::new(5.0_f32 / 3.0).unwrap().integer_g3(), Some(5));
    /// assert_eq!(IdealGas::new(1.3_f64).unwrap().integer_g3(), None);
    /// ```
    #[inline(always)]
    pub fn integer_g3(&self) -> Option<u32> {
        if self.integer_g3 > 0 { Some(self.integer_g3) } else { None }
    }

    /// γ.
    #[inline(always)]
    pub fn gamma(&self) -> T {
        self.gamma
    }

    /// P = (γ − 1) ρ u.
    #[inline(always)]
    pub fn pressure(&self, rho: T, u: T) -> T {
        self.g8 * rho * u
    }

    /// u = P / ((γ − 1) ρ).
    #[inline(always)]
    pub fn internal_energy(&self, rho: T, p: T) -> T {
        p / (self.g8 * rho)
    }

    /// c = √(γ P / ρ) (zero for a cold gas, P = 0).
    #[inline(always)]
    pub fn sound_speed(&self, rho: T, p: T) -> T {
        (self.gamma * p / rho).sqrt()
    }
}

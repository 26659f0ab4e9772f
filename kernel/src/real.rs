//! The one floating-point bound used throughout the crate.
//!
//! Every formula in `gdisph-kernel` is written once, generic over `T: Real`, and instantiated for
//! `f32` and `f64`. Nothing computes internally in `f64` when called with `f32`: constants are
//! rounded to `T` once with [`Real::lit`], and all arithmetic happens in `T`.

use core::fmt::{Debug, Display, LowerExp};
use core::iter::Sum;
use num_traits::{Float, FloatConst, NumAssign};

/// A real number type the crate can compute in: `f32` or `f64`.
///
/// It is [`num_traits::Float`] (with `libm` behind it when there is no `std`) plus
/// [`FloatConst`] for π, compound assignment, and a lossless-where-possible way to write
/// literal constants in formulas.
///
/// ```
/// use gdisph_kernel::Real;
///
/// fn kinetic<T: Real>(m: T, v: T) -> T {
///     T::lit(0.5) * m * v * v
/// }
/// assert_eq!(kinetic(2.0_f32, 3.0), 9.0);
/// assert_eq!(kinetic(2.0_f64, 3.0), 9.0);
/// ```
pub trait Real:
    Float + FloatConst + NumAssign + Default + Debug + Display + LowerExp + Sum + Send + Sync + 'static
{
    /// The type's name as the CLI and the snapshots spell it: `"f32"` or `"f64"`.
    const NAME: &'static str;

    /// The type as a run-time [`Precision`].
    const PRECISION: Precision;

    /// The type's exponent range: 2^(MAX_EXP − 1) is its largest power of two (128 for
    /// `f32`, 1024 for `f64`; `core`'s `MAX_EXP`), its smallest normal number 2^(2 − MAX_EXP)
    /// within a factor 2 of its inverse. Range-dependent thresholds derive from it.
    const MAX_EXP: i32;

    /// The literal `x` rounded to the nearest `Self` (exact for `f64`).
    fn lit(x: f64) -> Self;

    /// The value widened to `f64` (exact for both types).
    fn as_f64(self) -> f64;

    /// A count as a float (exact below 2^24 for `f32` and 2^53 for `f64`).
    #[inline(always)]
    fn from_count(n: usize) -> Self {
        Self::lit(n as f64)
    }
}

impl Real for f32 {
    const NAME: &'static str = "f32";
    const PRECISION: Precision = Precision::F32;
    const MAX_EXP: i32 = f32::MAX_EXP;

    #[inline(always)]
    fn lit(x: f64) -> Self {
        x as f32
    }

    #[inline(always)]
    fn as_f64(self) -> f64 {
        self as f64
    }
}

impl Real for f64 {
    const NAME: &'static str = "f64";
    const PRECISION: Precision = Precision::F64;
    const MAX_EXP: i32 = f64::MAX_EXP;

    #[inline(always)]
    fn lit(x: f64) -> Self {
        x
    }

    #[inline(always)]
    fn as_f64(self) -> f64 {
        self
    }
}

crate::registry! {
    /// The float type a computation runs in, chosen at run time (command lines, snapshots,
    /// reports): the one precision type of every gdisph crate. [`Real::PRECISION`] maps a
    /// type to its value.
    ///
    /// ```
    /// use gdisph_kernel::{Precision, Real};
    /// assert_eq!("f32".parse::<Precision>(), Ok(Precision::F32));
    /// assert_eq!(f64::PRECISION.name(), "f64");
    /// ```
    pub enum Precision: "precision" {
        /// `f32`, single precision throughout.
        F32 = "f32",
        /// `f64`, double precision throughout.
        F64 = "f64",
    }
}

impl Default for Precision {
    /// Double precision.
    fn default() -> Self {
        Precision::F64
    }
}

impl Precision {
    /// Bytes per value.
    pub const fn bytes(self) -> usize {
        match self {
            Precision::F32 => 4,
            Precision::F64 => 8,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::Real;

    #[test]
    fn literals_round_to_nearest() {
        assert_eq!(f32::lit(0.1), 0.1_f32);
        assert_eq!(f64::lit(0.1), 0.1_f64);
        assert_eq!(f32::lit(1.0 / 3.0).as_f64(), (1.0_f32 / 3.0) as f64);
        assert_eq!(f32::from_count(7), 7.0);
    }

    #[test]
    fn names() {
        assert_eq!(<f32 as Real>::NAME, "f32");
        assert_eq!(<f64 as Real>::NAME, "f64");
    }
}

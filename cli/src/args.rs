//! Argument types shared by several subcommands, and the dispatch from run-time choices
//! (precision, dimension) to monomorphised generic code.

use gdisph_kernel::registry::UnknownName;
use std::str::FromStr;

pub use gdisph_kernel::Precision;

/// A name from one of the kernel crate's registries (kernels, solvers, schemes, precisions):
/// the error lists the valid names.
pub fn named<K: FromStr<Err = UnknownName>>(s: &str) -> Result<K, String> {
    s.parse().map_err(|e: UnknownName| e.to_string())
}

/// A finite float from the command line.
pub fn finite(s: &str) -> Result<f64, String> {
    let x: f64 = s.trim().parse().map_err(|_| format!("'{s}' is not a number"))?;
    if x.is_finite() { Ok(x) } else { Err(format!("'{s}' is not finite")) }
}

/// A finite float or a fraction `A/B` of two (`5/3` for γ).
pub fn number_or_fraction(s: &str) -> Result<f64, String> {
    match s.split_once('/') {
        Some((a, b)) => {
            let (a, b) = (finite(a)?, finite(b)?);
            let x = a / b;
            if b != 0.0 && x.is_finite() { Ok(x) } else { Err(format!("'{s}' is not a finite fraction")) }
        }
        None => finite(s),
    }
}

/// The adiabatic index γ wherever a command takes `--gamma`: a number or a fraction such as
/// `5/3` ([`number_or_fraction`]; whether γ > 1 is checked where the gas is made).
pub fn gamma(s: &str) -> Result<f64, String> {
    number_or_fraction(s)
}

/// A finite, strictly positive float from the command line.
pub fn positive(s: &str) -> Result<f64, String> {
    let x = finite(s)?;
    if x > 0.0 { Ok(x) } else { Err(format!("'{s}' must be positive")) }
}

/// A finite, non-negative float from the command line.
pub fn non_negative(s: &str) -> Result<f64, String> {
    let x = finite(s)?;
    if x >= 0.0 { Ok(x) } else { Err(format!("'{s}' must not be negative")) }
}

/// A shard `K/N` of a command's work, numbered from 1: `--shard 1/2` and `--shard 2/2` are the
/// two halves ([`gdisph_validation::shard`]); anything else (`0/2`, `3/2`, `1/0`) is an error,
/// exit code 2.
pub fn shard(s: &str) -> Result<gdisph_validation::shard::Shard, String> {
    gdisph_validation::shard::Shard::parse(s).map_err(|e| e.to_string())
}

/// A spatial dimension: 1, 2 or 3.
pub fn dimension(s: &str) -> Result<usize, String> {
    match s.trim() {
        "1" => Ok(1),
        "2" => Ok(2),
        "3" => Ok(3),
        _ => Err(format!("'{s}' is not a dimension (expected 1, 2 or 3)")),
    }
}

/// Runs `$body` with `$T` bound to the float type of `$precision` and `$D` to the dimension
/// `$dim` (1, 2 or 3) as a constant, monomorphising it for all six combinations.
#[macro_export]
macro_rules! with_precision_and_dim {
    ($precision:expr, $dim:expr, |$T:ident, $D:ident| $body:expr) => {{
        use $crate::args::Precision;
        match ($precision, $dim) {
            (Precision::F32, 1) => {
                type $T = f32;
                const $D: usize = 1;
                $body
            }
            (Precision::F32, 2) => {
                type $T = f32;
                const $D: usize = 2;
                $body
            }
            (Precision::F32, _) => {
                type $T = f32;
                const $D: usize = 3;
                $body
            }
            (Precision::F64, 1) => {
                type $T = f64;
                const $D: usize = 1;
                $body
            }
            (Precision::F64, 2) => {
                type $T = f64;
                const $D: usize = 2;
                $body
            }
            (Precision::F64, _) => {
                type $T = f64;
                const $D: usize = 3;
                $body
            }
        }
    }};
}

/// Runs `$body` with `$T` bound to the float type of `$precision`.
#[macro_export]
macro_rules! with_precision {
    ($precision:expr, |$T:ident| $body:expr) => {{
        use $crate::args::Precision;
        match $precision {
            Precision::F32 => {
                type $T = f32;
                $body
            }
            Precision::F64 => {
                type $T = f64;
                $body
            }
        }
    }};
}

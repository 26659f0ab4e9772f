//! Argument validation: the checks of particles, derived quantities and pair indices that run
//! before the kernel crate sees the inputs.

use crate::error::GDISPH_ERR_INVALID_ARGUMENT;
use crate::types::gdisph_pair;
use core::ffi::c_int;
use gdisph_kernel::Real;
use gdisph_kernel::schemes::{Derived, Particle};

// The per-pair checks must cost a small fraction of a pair force. Written as float
// comparisons (x > 0 && x < ∞ for each value), LLVM turns them into a floating-point class test
// per value that x86 expands into a dozen integer instructions and a branch; the fast check
// below works on the bits instead, a few integer operations per value and one branch, and the
// precise float checks run only when it fails.

/// The float types' bit patterns, for the fast per-pair check.
pub(crate) trait Bits: Real {
    /// Whether every value of `positive` is in (0, ∞), every value of `non_negative` in
    /// [+0, ∞) and every component of the two vectors `finite` finite. Conservative: −0.0,
    /// which is ≥ 0, fails it (callers then check precisely).
    fn in_domain_fast<const P: usize, const N: usize, const D: usize>(
        positive: [Self; P],
        non_negative: [Self; N],
        finite: [[Self; D]; 2],
    ) -> bool;
}

macro_rules! bits {
    ($t:ty, $u:ty, $one_exponent:expr) => {
        impl Bits for $t {
            #[inline(always)]
            fn in_domain_fast<const P: usize, const N: usize, const D: usize>(
                positive: [Self; P],
                non_negative: [Self; N],
                finite: [[Self; D]; 2],
            ) -> bool {
                // The top bit of `acc` collects the failures. A positive finite x has bits b in
                // [1, +∞): u = b − 1 has its top bit clear, and so has u + one_exponent + 1
                // unless b ≥ +∞ (or b ≤ −0.0, when u's own top bit or the sum's is set). For a
                // non-negative x, b and b + one_exponent both have their top bit clear exactly
                // for b in [+0, +∞); for any x, |b| + one_exponent exactly for a finite x.
                let mut acc: $u = 0;
                for x in finite.into_iter().flatten() {
                    acc |= (x.to_bits() & (<$u>::MAX >> 1)).wrapping_add($one_exponent);
                }
                for x in positive {
                    let u = x.to_bits().wrapping_sub(1);
                    acc |= u | u.wrapping_add($one_exponent + 1);
                }
                for x in non_negative {
                    let b = x.to_bits();
                    acc |= b | b.wrapping_add($one_exponent);
                }
                acc >> (<$u>::BITS - 1) == 0
            }
        }
    };
}
bits!(f32, u32, 1 << 23);
bits!(f64, u64, 1 << 52);

/// Whether every value of `positive` is in (0, ∞) and every value of `non_negative` in [0, ∞).
#[inline(always)]
fn in_domain<T: Real, const P: usize, const N: usize>(positive: [T; P], non_negative: [T; N]) -> bool {
    let zero = T::zero();
    positive.iter().fold(true, |ok, &x| ok & (x > zero) & (x < T::infinity()))
        & non_negative.iter().fold(true, |ok, &x| ok & (x >= zero) & (x < T::infinity()))
}

/// Every value in (0, ∞).
#[inline(always)]
pub(super) fn all_positive<T: Real, const N: usize>(values: [T; N]) -> bool {
    in_domain(values, [])
}

/// Every value in [0, ∞).
#[inline(always)]
pub(super) fn all_non_negative<T: Real, const N: usize>(values: [T; N]) -> bool {
    in_domain([], values)
}

/// Every value finite.
#[inline(always)]
pub(super) fn all_finite<T: Real, const N: usize>(values: [T; N]) -> bool {
    // x·0 is 0 for a finite x and NaN otherwise: one multiply-add per value, no branch.
    let zero = T::zero();
    values.iter().fold(zero, |finite, &x| finite + x * zero) == zero
}

/// Whether a particle is valid for the density pass: mass, u ≥ 0 and h > 0, all finite, and
/// a finite position and velocity (their first D components).
#[inline(always)]
pub(super) fn valid_particle<T: Real, const D: usize>(p: &Particle<T, D>) -> bool {
    all_finite(p.position.0) & all_finite(p.velocity.0) & all_non_negative([p.mass, p.u]) & all_positive([p.h])
}

/// Whether a particle is valid for the force, which reads its position, velocity, mass and h
/// (not u): mass > 0 and h > 0 finite, position and velocity finite.
#[inline(always)]
pub(super) fn valid_force_particle<T: Real, const D: usize>(p: &Particle<T, D>) -> bool {
    all_finite(p.position.0) & all_finite(p.velocity.0) & all_positive([p.mass, p.h])
}

/// Whether a derived-quantities struct is one that a density finish can give, in what the
/// force reads: ρ, y, x, f_grad > 0 and P, c ≥ 0, finite, and F ∈ [0, 1].
#[inline(always)]
pub(super) fn valid_derived<T: Real>(d: &Derived<T>) -> bool {
    all_positive([d.rho, d.y, d.x, d.f_grad])
        & all_non_negative([d.pressure, d.sound_speed, d.balsara, T::one() - d.balsara])
}

/// An error unless every index of `pairs` is below `n`.
#[inline]
pub(super) fn check_indices(pairs: &[gdisph_pair], n: usize) -> Result<(), c_int> {
    let largest = pairs.iter().fold(0_u32, |m, p| m.max(p.i).max(p.j));
    if pairs.is_empty() || (largest as usize) < n { Ok(()) } else { Err(GDISPH_ERR_INVALID_ARGUMENT) }
}

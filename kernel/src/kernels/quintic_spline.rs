//! The quintic B-spline M6 (Schoenberg 1946; Morris 1996), support H = 3h.

use super::Kernel;
use super::table::Piece;
use crate::Real;
use core::f64::consts::PI;

/// The M6 quintic spline: with s = r/h = 3q (q = r/H, H = 3h),
/// w(s) = (3 − s)⁵ − 6(2 − s)⁵ + 15(1 − s)⁵, each term only where its base is positive, and
/// f(q) = w(3q) = 243(1 − q)⁵ − 6(2 − 3q)⁵ + 15(1 − 3q)⁵ (docs/equations.md §2).
///
/// The classic normalisations 1/120, 7/(478π), 1/(120π) in units of h become, with H = 3h,
/// σ_D = 1/40, 63/(478π), 9/(40π).
///
/// Evaluated as the table kernels are on its inner piece (f and f′ in powers of q, f′ tabulated
/// so that it has no cancellation as q → 0) and as its truncated powers beyond q = ⅓, where the
/// expanded polynomial would lose three decimal digits in f32 (terms of 10³ for f ≈ 1 at
/// q = ⅔) and the two terms 243(1 − q)⁵ and −6(2 − 3q)⁵ lose none.
///
/// On a uniform lattice its discrete density Σ_j m_j W is within 2·10⁻⁴ of the continuum for
/// every h/Δx in [0.9, 2] in 1D, where the cubic spline's is off by up to 4·10⁻³ (a test
/// checks both).
///
/// ```
/// use gdisph_kernel::kernels::{Kernel, QuinticSpline};
/// assert_eq!(Kernel::<f64, 1>::support_radius(&QuinticSpline, 1.0), 3.0);
/// // W(0) = 66/(120 h) in 1D.
/// assert!((Kernel::<f64, 1>::self_contribution(&QuinticSpline, 1.0) - 66.0 / 120.0).abs() < 1e-15);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct QuinticSpline;

/// f and f′ for q < ⅓ in powers of q (the rule of [`Piece`] holds: a test checks it).
const INNER: Piece = Piece {
    end: 1.0 / 3.0,
    power: 0,
    coeffs: &[66.0, 0.0, -540.0, 0.0, 2430.0, -2430.0],
    d_power: 0,
    d_coeffs: &[0.0, -1080.0, 0.0, 9720.0, -12150.0, 0.0],
};

/// σ_D in units of H.
const SIGMA: [f64; 3] = [1.0 / 40.0, 63.0 / (478.0 * PI), 9.0 / (40.0 * PI)];

impl<T: Real, const D: usize> Kernel<T, D> for QuinticSpline {
    const NAME: &'static str = "quintic-spline";

    #[inline(always)]
    fn support_factor(&self) -> T {
        T::lit(3.0)
    }

    #[inline(always)]
    fn sigma(&self) -> T {
        const { assert!(D >= 1 && D <= 3, "kernels exist for D = 1, 2, 3") };
        T::lit(SIGMA[D - 1])
    }

    #[inline(always)]
    fn shape(&self, q: T) -> (T, T) {
        if q < T::lit(INNER.end) {
            return INNER.eval(q);
        }
        if q >= T::one() {
            return (T::zero(), T::zero());
        }
        let t = T::one() - q;
        let t4 = (t * t) * (t * t);
        let (mut f, mut df) = (T::lit(243.0) * t4 * t, T::lit(-1215.0) * t4);
        let s = T::lit(2.0) - T::lit(3.0) * q;
        if s > T::zero() {
            let s4 = (s * s) * (s * s);
            f -= T::lit(6.0) * s4 * s;
            df += T::lit(90.0) * s4;
        }
        (f, df)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn inner_table_is_consistent_and_continuous() {
        assert!(INNER.derivative_is_consistent());
        // At q = ⅓ the table and the truncated powers meet: f = 26, f′ = −150.
        let (f, df) = INNER.eval(1.0_f64 / 3.0);
        let (g, dg) = Kernel::<f64, 1>::shape(&QuinticSpline, 1.0 / 3.0);
        approx::assert_relative_eq!(f, 26.0, max_relative = 1e-14);
        approx::assert_relative_eq!(g, 26.0, max_relative = 1e-14);
        approx::assert_relative_eq!(df, -150.0, max_relative = 1e-14);
        approx::assert_relative_eq!(dg, -150.0, max_relative = 1e-14);
    }
}

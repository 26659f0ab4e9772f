//! One evaluator for every piecewise-polynomial kernel shape.
//!
//! A shape f(q) on [0, 1) is a list of [`Piece`]s. Piece k covers [end_{k−1}, end_k) and is
//! f(q) = (1 − q)^m · P(q), f′(q) = (1 − q)^{m′} · Q(q), with P and Q polynomials whose
//! coefficients sit side by side in the table (m′ = m − 1 and Q = (1 − q)P′ − mP for m ≥ 1;
//! m′ = 0 and Q = P′ for m = 0; a test checks the tables against that rule). One Horner loop
//! gives P and Q together. Keeping (1 − q)^m factored (instead of expanding f into monomials,
//! as SWIFT's tables do) means no cancellation near q = 1, and tabulating Q instead of forming
//! (1 − q)P′ − mP means none near q = 0 where f′ → 0: f and f′ are accurate to a few ulp
//! relative everywhere, in f32 as well as in f64.

use crate::Real;

/// One piece of a kernel shape, for q < `end`: f(q) = (1 − q)^`power` · Σ_j `coeffs[j]` q^j
/// and f′(q) = (1 − q)^`d_power` · Σ_j `d_coeffs[j]` q^j.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Piece {
    /// The piece covers q below this value (and above the previous piece's end).
    pub end: f64,
    /// The power m of the factor (1 − q) in f.
    pub power: u32,
    /// Coefficients of P in ascending powers of q.
    pub coeffs: &'static [f64],
    /// The power m′ of the factor (1 − q) in f′: m − 1, or 0 when m = 0.
    pub d_power: u32,
    /// Coefficients of Q in ascending powers of q, as many as `coeffs` (zero-padded).
    pub d_coeffs: &'static [f64],
}

/// A kernel shape in one dimension: its normalisation σ_D and its pieces.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Shape {
    /// σ_D: W = σ_D / H^D f(q).
    pub sigma: f64,
    /// The pieces, in increasing `end`; the last ends at 1.
    pub pieces: &'static [Piece],
}

impl Piece {
    /// f(q) and f′(q) on this piece.
    #[inline(always)]
    pub fn eval<T: Real>(&self, q: T) -> (T, T) {
        let n = self.coeffs.len();
        let mut p = T::lit(self.coeffs[n - 1]);
        let mut dp = T::lit(self.d_coeffs[n - 1]);
        for j in (0..n - 1).rev() {
            p = p * q + T::lit(self.coeffs[j]);
            dp = dp * q + T::lit(self.d_coeffs[j]);
        }
        let t = T::one() - q;
        let mut t_d = T::one();
        for _ in 0..self.d_power {
            t_d *= t;
        }
        let t_f = if self.power > self.d_power { t_d * t } else { t_d };
        (t_f * p, t_d * dp)
    }

    /// Whether `d_power` and `d_coeffs` are the derivative of `power` and `coeffs` (the rule in
    /// the module documentation), coefficient by coefficient and exactly.
    pub fn derivative_is_consistent(&self) -> bool {
        let c = |k: usize| self.coeffs.get(k).copied().unwrap_or(0.0);
        let m = self.power as f64;
        let n = self.coeffs.len();
        self.d_coeffs.len() == n
            && if self.power == 0 {
                self.d_power == 0 && (0..n).all(|k| self.d_coeffs[k] == (k + 1) as f64 * c(k + 1))
            } else {
                self.d_power == self.power - 1
                    && (0..n).all(|k| {
                        let expected = (k + 1) as f64 * c(k + 1) - (k as f64 + m) * c(k);
                        (self.d_coeffs[k] - expected).abs() <= 4.0 * f64::EPSILON * expected.abs()
                    })
            }
    }
}

impl Shape {
    /// f(q) and f′(q); zero at and beyond q = 1.
    #[inline(always)]
    pub fn eval<T: Real>(&self, q: T) -> (T, T) {
        for piece in self.pieces {
            if q < T::lit(piece.end) {
                return piece.eval(q);
            }
        }
        (T::zero(), T::zero())
    }

    /// [`eval`](Self::eval) without a branch: every piece is evaluated and the one covering q
    /// selected, so that a loop over many q vectorises. The same bits as `eval`.
    #[inline(always)]
    pub fn eval_unbranched<T: Real>(&self, q: T) -> (T, T) {
        let mut out = (T::zero(), T::zero());
        for piece in self.pieces.iter().rev() {
            let v = piece.eval(q);
            if q < T::lit(piece.end) {
                out = v;
            }
        }
        out
    }
}

/// Implements [`Kernel`](super::Kernel) for a zero-sized kernel type from one [`Shape`] per
/// dimension.
macro_rules! table_kernel {
    ($ty:ty, $name:literal, $factor:expr, [$d1:expr, $d2:expr, $d3:expr]) => {
        impl<T: $crate::Real, const D: usize> $crate::kernels::Kernel<T, D> for $ty {
            const NAME: &'static str = $name;

            #[inline(always)]
            fn support_factor(&self) -> T {
                T::lit($factor)
            }

            #[inline(always)]
            fn sigma(&self) -> T {
                T::lit(<$ty>::shape_for::<D>().sigma)
            }

            #[inline(always)]
            fn shape(&self, q: T) -> (T, T) {
                <$ty>::shape_for::<D>().eval(q)
            }

            #[inline(always)]
            fn shape_unbranched(&self, q: T) -> (T, T) {
                <$ty>::shape_for::<D>().eval_unbranched(q)
            }
        }

        impl $ty {
            /// The shape table in dimension `D` (1, 2 or 3; other dimensions do not compile).
            #[inline(always)]
            pub const fn shape_for<const D: usize>() -> &'static $crate::kernels::table::Shape {
                const { assert!(D >= 1 && D <= 3, "kernels exist for D = 1, 2, 3") };
                match D {
                    1 => &$d1,
                    2 => &$d2,
                    _ => &$d3,
                }
            }
        }
    };
}

pub(crate) use table_kernel;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn factored_piece_matches_expanded_polynomial() {
        // (1 − q)^2 (1 + 2q) = 1 − 3q² + 2q³.
        let piece = Piece { end: 1.0, power: 2, coeffs: &[1.0, 2.0], d_power: 1, d_coeffs: &[0.0, -6.0] };
        assert!(piece.derivative_is_consistent());
        for k in 0..=20 {
            let q = k as f64 / 20.0;
            let (f, df) = piece.eval(q);
            assert!((f - (1.0 - 3.0 * q * q + 2.0 * q * q * q)).abs() < 1e-15);
            assert!((df - (-6.0 * q + 6.0 * q * q)).abs() < 1e-14);
        }
    }

    #[test]
    fn shape_is_zero_beyond_last_piece() {
        const PIECES: [Piece; 1] = [Piece { end: 1.0, power: 1, coeffs: &[1.0], d_power: 0, d_coeffs: &[-1.0] }];
        let s = Shape { sigma: 1.0, pieces: &PIECES };
        assert_eq!(s.eval(1.0_f64), (0.0, 0.0));
        assert_eq!(s.eval(2.0_f32), (0.0, 0.0));
        assert_eq!(s.eval(0.5_f64), (0.5, -1.0));
    }
}

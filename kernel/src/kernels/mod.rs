//! Smoothing kernels W(r, h) in one, two and three dimensions (docs/equations.md §2).
//!
//! # The smoothing-length convention
//!
//! Every kernel is written in terms of its **support radius** H and the scaled distance
//! q = r/H ∈ [0, 1]:
//!
//! W(r, h) = σ_D / H^D · f(q),  H = γ_K · h,
//!
//! where h is the *smoothing length* the schemes, the snapshots and the resolution parameter
//! η (h = η (m/ρ)^{1/D}) use, and γ_K = H/h is a fixed, per-kernel factor returned by
//! [`Kernel::support_factor`]:
//!
//! | kernel | γ_K = H/h | f(q) |
//! |---|---|---|
//! | [`CubicSpline`] (M4) | 2 | 1 − 6q² + 6q³ (q < ½), 2(1 − q)³ |
//! | [`WendlandC2`] | 2 | (1−q)³(1+3q) in 1D, (1−q)⁴(1+4q) in 2D/3D |
//! | [`WendlandC4`] | 2 | (1−q)⁵(1+5q+8q²) in 1D, (1−q)⁶(1+6q+35q²/3) in 2D/3D |
//! | [`WendlandC6`] | 2 | (1−q)⁷(1+7q+19q²+21q³) in 1D, (1−q)⁸(1+8q+25q²+32q³) in 2D/3D |
//! | [`QuinticSpline`] (M6) | 3 | 243(1 − q)⁵ − 6(2 − 3q)⁵ + 15(1 − 3q)⁵, each term where its base is positive |
//! | [`Gaussian`] | 3 | e^{−9q²} − e^{−9} (i.e. e^{−(r/h)²} cut at r = 3h) |
//!
//! γ_K = 2 is Monaghan's and Phantom's convention (the cubic spline's classic h, with support
//! 2h), used for the Wendland kernels too so that h means the same thing for every compact
//! kernel; SWIFT instead ties h to the kernel's standard deviation (Dehnen & Aly 2012), so
//! a SWIFT snapshot's h converts to ours through H = γ_K^SWIFT · h_SWIFT = 2 h_ours.
//!
//! # Evaluation
//!
//! The polynomial kernels share one evaluator ([`table`]): each piece of f is stored as
//! (1 − q)^m · P(q) with the factor m and the coefficients of P in a table, and a single
//! Horner loop gives f and f′ together — SWIFT's table idea, with the (1 − q)^m factor kept
//! apart so that f32 keeps its relative accuracy near the edge of the support, where the
//! expanded monomial form cancels catastrophically. Kernels are zero-sized types: a generic
//! SPH loop over `K: Kernel<T, D>` is monomorphised per kernel, with no branch on the kernel
//! in the hot loop and no allocation.
//!
//! ```
//! use gdisph_kernel::kernels::{Kernel, WendlandC2};
//!
//! let k = WendlandC2;
//! let h = 0.1_f64;
//! // Support radius H = 2h for the Wendland kernels.
//! assert_eq!(Kernel::<f64, 3>::support_radius(&k, h), 0.2);
//! let (w, dw_dr) = Kernel::<f64, 3>::w_dw_dr(&k, 0.05, h);
//! assert!(w > 0.0 && dw_dr < 0.0);
//! // Compact support.
//! assert_eq!(Kernel::<f64, 3>::w(&k, 0.2, h), 0.0);
//! ```

pub mod table;

mod cubic_spline;
mod gaussian;
mod quintic_spline;
mod wendland;

pub use cubic_spline::CubicSpline;
pub use gaussian::{GAUSSIAN_TRUNCATION, Gaussian};
pub use quintic_spline::QuinticSpline;
pub use wendland::{WendlandC2, WendlandC4, WendlandC6};

use crate::{Real, Vector};
use core::fmt;

/// W, ∂W/∂r and ∂W/∂h at one (r, h).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct KernelValue<T> {
    /// W(r, h).
    pub w: T,
    /// ∂W/∂r at fixed h.
    pub dw_dr: T,
    /// ∂W/∂h at fixed r.
    pub dw_dh: T,
}

/// A smoothing kernel W(r, h) = σ_D / H^D · f(r/H), H = γ_K h, in dimension `D`.
///
/// Implementors give the shape f, its derivative, σ_D and γ_K; everything else is derived
/// here once for every kernel.
pub trait Kernel<T: Real, const D: usize>: Copy + Default + Send + Sync + fmt::Debug + 'static {
    /// The kernel's name as the CLI spells it (`"wendland-c2"`, …).
    const NAME: &'static str;

    /// γ_K = H/h, the support radius in units of the smoothing length.
    fn support_factor(&self) -> T;

    /// σ_D, the normalisation in units of the support radius: ∫ σ_D f(|x|) d^D x = 1 over the
    /// unit ball.
    fn sigma(&self) -> T;

    /// The shape f(q) and its derivative df/dq, for q = r/H ≥ 0; both are zero for q ≥ 1.
    fn shape(&self, q: T) -> (T, T);

    /// The support radius H = γ_K h: W vanishes for r ≥ H.
    #[inline(always)]
    fn support_radius(&self, h: T) -> T {
        self.support_factor() * h
    }

    /// W(r, h) and ∂W/∂r together (what a force loop needs).
    #[inline(always)]
    fn w_dw_dr(&self, r: T, h: T) -> (T, T) {
        let support = self.support_factor() * h;
        let inv_h_support = support.recip();
        // H^{−D} by repeated multiplication rather than `powi`, which the compiler may fold
        // to a differently rounded constant where h is known, so that a kernel gives the same
        // bits however it is called (a test compares `AnyKernel` with the concrete kernels).
        let mut inv_h_d = inv_h_support;
        for _ in 1..D {
            inv_h_d *= inv_h_support;
        }
        let norm = self.sigma() * inv_h_d;
        // Without a branch on q: it jumps from pair to pair, so a branch mispredicts, and with
        // every piece evaluated the tables' coefficients are constants of the code.
        let (_, f, df) = self.shape_within(r, support, inv_h_support);
        (norm * f, norm * inv_h_support * df)
    }

    /// W(r, h).
    #[inline(always)]
    fn w(&self, r: T, h: T) -> T {
        self.w_dw_dr(r, h).0
    }

    /// ∂W/∂r at fixed h.
    #[inline(always)]
    fn dw_dr(&self, r: T, h: T) -> T {
        self.w_dw_dr(r, h).1
    }

    /// ∂W/∂h at fixed r, from the scaling identity ∂W/∂h = −(D·W + r ∂W/∂r)/h that holds for
    /// every kernel of the form h^{−D} F(r/h) (the grad-h terms of every scheme use it).
    #[inline(always)]
    fn dw_dh_from(&self, r: T, h: T, w: T, dw_dr: T) -> T {
        -(T::from_count(D) * w + r * dw_dr) / h
    }

    /// ∂W/∂h at fixed r.
    #[inline(always)]
    fn dw_dh(&self, r: T, h: T) -> T {
        let (w, dw_dr) = self.w_dw_dr(r, h);
        self.dw_dh_from(r, h, w, dw_dr)
    }

    /// W, ∂W/∂r and ∂W/∂h together (what a density loop with grad-h terms needs).
    #[inline(always)]
    fn evaluate(&self, r: T, h: T) -> KernelValue<T> {
        let (w, dw_dr) = self.w_dw_dr(r, h);
        KernelValue { w, dw_dr, dw_dh: self.dw_dh_from(r, h, w, dw_dr) }
    }

    /// The gradient ∇_i W(|r_ij|, h) = (r_ij/|r_ij|) ∂W/∂r, given r_ij = r_i − r_j and
    /// r = |r_ij|. Zero at r = 0, where the gradient of a smooth kernel vanishes.
    #[inline(always)]
    fn gradient(&self, r_ij: Vector<T, D>, r: T, h: T) -> Vector<T, D> {
        if r > T::zero() { r_ij * (self.dw_dr(r, h) / r) } else { Vector::zero() }
    }

    /// The self-contribution W(0, h) = σ_D f(0) / H^D.
    #[inline(always)]
    fn self_contribution(&self, h: T) -> T {
        self.w(T::zero(), h)
    }

    /// Runs `visitor` with the concrete kernel: `self` for a concrete kernel, the one held for
    /// an [`AnyKernel`], so that a loop over many neighbours is dispatched once and not at
    /// every evaluation (where the branch also keeps the loop from vectorising).
    #[inline(always)]
    fn concrete<V: KernelVisitor<T, D>>(&self, visitor: V) -> V::Output {
        visitor.visit(*self)
    }

    /// f(q) and f′(q) as [`shape`](Self::shape) gives them, bit for bit, computed without a
    /// branch on q (every piece evaluated and the right one selected): for loops the compiler
    /// vectorises, and for [`w_dw_dr`](Self::w_dw_dr) in a pair loop, where q is unpredictable.
    /// The default is `shape` itself.
    #[inline(always)]
    fn shape_unbranched(&self, q: T) -> (T, T) {
        self.shape(q)
    }

    /// (q, f(q), f′(q)) at q = r/H for r inside the support H = `support` (1/H =
    /// `inv_support`), (1, 0, 0) outside, without a branch: the per-neighbour core of
    /// [`w_dw_dr`](Self::w_dw_dr) and of the vectorised sums. The support is decided on r and H
    /// themselves, because r·(1/H) can round to just below 1 at r = H, where f must vanish.
    #[inline(always)]
    fn shape_within(&self, r: T, support: T, inv_support: T) -> (T, T, T) {
        // Tested as "outside", so that a NaN r gives the shape's NaN, not a silent zero.
        let outside = r >= support;
        let q = if outside { T::one() } else { r * inv_support };
        let (f, df) = self.shape_unbranched(q);
        if outside { (q, T::zero(), T::zero()) } else { (q, f, df) }
    }

    /// The smoothing-length solve's sums at one h over the candidates (m_j, r_j):
    /// (ρ, ∂ρ/∂h) = (Σ_j m_j W(r_j, h), Σ_j m_j ∂W/∂h(r_j, h)) (docs/equations.md §2 and §4), a
    /// candidate at r_j ≥ H adding nothing.
    ///
    /// With W = σ_D f(q)/H^D and ∂W/∂h = −(D W + r ∂W/∂r)/h = −σ_D (D f + q f′)/(H^D h), the
    /// sums are σ_D/H^D Σ m_j f and −σ_D/(H^D h) Σ m_j (D f + q f′): per candidate one
    /// product for q and the shape, with no division and no branch. They are accumulated in
    /// [`SUM_LANES`] independent partial sums, so that the loop vectorises (twice as many f32
    /// lanes as f64 per register); the order of the additions is therefore not the candidates'
    /// order, and the result agrees with a sequential sum to rounding.
    #[inline]
    fn mass_sums(&self, h: T, masses: &[T], radii: &[T]) -> (T, T) {
        let n = masses.len().min(radii.len());
        let (masses, radii) = (&masses[..n], &radii[..n]);
        let support = self.support_factor() * h;
        let inv_support = support.recip();
        let dim = T::from_count(D);
        let term = |m: T, r: T| {
            let (q, f, df) = self.shape_within(r, support, inv_support);
            (m * f, m * (dim * f + q * df))
        };
        let mut sum_f = [T::zero(); SUM_LANES];
        let mut sum_g = [T::zero(); SUM_LANES];
        let full = n - n % SUM_LANES;
        for (m, r) in masses[..full].chunks_exact(SUM_LANES).zip(radii[..full].chunks_exact(SUM_LANES)) {
            for l in 0..SUM_LANES {
                let (a, b) = term(m[l], r[l]);
                sum_f[l] += a;
                sum_g[l] += b;
            }
        }
        for (l, (&m, &r)) in masses[full..].iter().zip(&radii[full..]).enumerate() {
            let (a, b) = term(m, r);
            sum_f[l] += a;
            sum_g[l] += b;
        }
        let mut inv_h_d = inv_support;
        for _ in 1..D {
            inv_h_d *= inv_support;
        }
        let norm = self.sigma() * inv_h_d;
        (norm * pairwise(sum_f), -(norm * pairwise(sum_g)) / h)
    }
}

/// The number of independent partial sums of [`Kernel::mass_sums`] and
/// [`DensitySum::add_columns`](crate::schemes::DensitySum::add_columns): four SSE or two AVX
/// registers of f32 (twice as many of f64), enough independent additions to hide their latency.
pub const SUM_LANES: usize = 16;

/// The sum of the lanes in a fixed pairwise order (so that it vectorises too).
#[inline(always)]
pub(crate) fn pairwise<T: Real, const L: usize>(mut lanes: [T; L]) -> T {
    let mut width = L;
    while width > 1 {
        width /= 2;
        for l in 0..width {
            lanes[l] += lanes[l + width];
        }
    }
    lanes[0]
}

crate::registry! {
    /// The kernels by name, for run-time selection (command lines, snapshots, the C interface).
    ///
    /// Hot loops should not match on this: they take a concrete `K: Kernel<T, D>`; use
    /// [`KernelKind::visit`] to turn the run-time choice into a monomorphised call once, or
    /// [`AnyKernel`] where one non-generic type is wanted.
    pub enum KernelKind: "kernel" {
        /// [`CubicSpline`].
        CubicSpline = "cubic-spline" => CubicSpline,
        /// [`WendlandC2`].
        WendlandC2 = "wendland-c2" => WendlandC2,
        /// [`WendlandC4`].
        WendlandC4 = "wendland-c4" => WendlandC4,
        /// [`WendlandC6`].
        WendlandC6 = "wendland-c6" => WendlandC6,
        /// [`Gaussian`].
        Gaussian = "gaussian" => Gaussian,
        /// [`QuinticSpline`].
        QuinticSpline = "quintic-spline" => QuinticSpline,
    }
    /// A kernel chosen at run time: every method matches on the variant and calls the
    /// concrete kernel, inlined. The match is on a loop-invariant value, so in a neighbour
    /// loop the branch is perfectly predicted; the price against a concrete kernel type is
    /// measured by the `kernels` benchmark (`any/<name>` entries). Prefer a concrete type
    /// where the kernel is known at compile time.
    ///
    /// ```
    /// use gdisph_kernel::kernels::{AnyKernel, Kernel, KernelKind, WendlandC4};
    /// let any = AnyKernel::from(KernelKind::WendlandC4);
    /// assert_eq!(Kernel::<f64, 2>::w(&any, 0.3, 0.5), Kernel::<f64, 2>::w(&WendlandC4, 0.3, 0.5));
    /// ```
    any AnyKernel<> dispatch dispatch_kernel with $;
}

/// A generic computation to run with a kernel chosen at run time (see [`KernelKind::visit`]).
pub trait KernelVisitor<T: Real, const D: usize> {
    /// What the computation returns.
    type Output;
    /// Run the computation with the concrete kernel `kernel`.
    fn visit<K: Kernel<T, D>>(self, kernel: K) -> Self::Output;
}

impl KernelKind {
    /// Run `visitor` with the concrete kernel type this value names.
    ///
    /// ```
    /// use gdisph_kernel::kernels::{Kernel, KernelKind, KernelVisitor};
    ///
    /// struct Support(f64);
    /// impl KernelVisitor<f64, 3> for Support {
    ///     type Output = f64;
    ///     fn visit<K: Kernel<f64, 3>>(self, k: K) -> f64 { k.support_radius(self.0) }
    /// }
    /// assert_eq!(KernelKind::Gaussian.visit(Support(1.0)), 3.0);
    /// ```
    pub fn visit<T: Real, const D: usize, V: KernelVisitor<T, D>>(self, visitor: V) -> V::Output {
        dispatch_kernel!(AnyKernel::from(self), |k| visitor.visit(k))
    }

    /// W, ∂W/∂r and ∂W/∂h of this kernel at (r, h) (a convenience for inspection tools; loops
    /// should use a concrete kernel).
    pub fn evaluate<T: Real, const D: usize>(self, r: T, h: T) -> KernelValue<T> {
        struct Eval<T>(T, T);
        impl<T: Real, const D: usize> KernelVisitor<T, D> for Eval<T> {
            type Output = KernelValue<T>;
            fn visit<K: Kernel<T, D>>(self, k: K) -> KernelValue<T> {
                k.evaluate(self.0, self.1)
            }
        }
        self.visit::<T, D, _>(Eval(r, h))
    }

    /// γ_K = H/h of this kernel.
    pub fn support_factor<T: Real>(self) -> T {
        struct Factor;
        impl<T: Real> KernelVisitor<T, 3> for Factor {
            type Output = T;
            fn visit<K: Kernel<T, 3>>(self, k: K) -> T {
                k.support_factor()
            }
        }
        self.visit::<T, 3, _>(Factor)
    }
}

impl From<KernelKind> for AnyKernel {
    fn from(kind: KernelKind) -> Self {
        match kind {
            KernelKind::CubicSpline => AnyKernel::CubicSpline(CubicSpline),
            KernelKind::WendlandC2 => AnyKernel::WendlandC2(WendlandC2),
            KernelKind::WendlandC4 => AnyKernel::WendlandC4(WendlandC4),
            KernelKind::WendlandC6 => AnyKernel::WendlandC6(WendlandC6),
            KernelKind::Gaussian => AnyKernel::Gaussian(Gaussian),
            KernelKind::QuinticSpline => AnyKernel::QuinticSpline(QuinticSpline),
        }
    }
}

impl Default for AnyKernel {
    fn default() -> Self {
        AnyKernel::CubicSpline(CubicSpline)
    }
}

impl<T: Real, const D: usize> Kernel<T, D> for AnyKernel {
    const NAME: &'static str = "any";

    #[inline(always)]
    fn support_factor(&self) -> T {
        dispatch_kernel!(self, |k| Kernel::<T, D>::support_factor(k))
    }

    #[inline(always)]
    fn sigma(&self) -> T {
        dispatch_kernel!(self, |k| Kernel::<T, D>::sigma(k))
    }

    #[inline(always)]
    fn shape(&self, q: T) -> (T, T) {
        dispatch_kernel!(self, |k| Kernel::<T, D>::shape(k, q))
    }

    #[inline(always)]
    fn w_dw_dr(&self, r: T, h: T) -> (T, T) {
        dispatch_kernel!(self, |k| Kernel::<T, D>::w_dw_dr(k, r, h))
    }

    #[inline(always)]
    fn shape_unbranched(&self, q: T) -> (T, T) {
        dispatch_kernel!(self, |k| Kernel::<T, D>::shape_unbranched(k, q))
    }

    #[inline(always)]
    fn mass_sums(&self, h: T, masses: &[T], radii: &[T]) -> (T, T) {
        dispatch_kernel!(self, |k| Kernel::<T, D>::mass_sums(k, h, masses, radii))
    }

    #[inline(always)]
    fn concrete<V: KernelVisitor<T, D>>(&self, visitor: V) -> V::Output {
        dispatch_kernel!(self, |k| visitor.visit(*k))
    }
}

#[cfg(test)]
mod tests;

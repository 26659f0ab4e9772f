//! Properties every kernel must have, checked for every kernel in D = 1, 2, 3 and both floats.

use super::*;
use std::vec::Vec;

/// 8-point Gauss–Legendre nodes and weights on [−1, 1] (exact for polynomials of degree 15).
const GL_X: [f64; 4] =
    [0.183_434_642_495_649_8, 0.525_532_409_916_329, 0.796_666_477_413_626_7, 0.960_289_856_497_536_3];
const GL_W: [f64; 4] =
    [0.362_683_783_378_362, 0.313_706_645_877_887_3, 0.222_381_034_453_374_5, 0.101_228_536_290_376_3];

/// The surface of the unit sphere in D dimensions: 2, 2π, 4π.
fn omega<T: Real, const D: usize>() -> T {
    match D {
        1 => T::lit(2.0),
        2 => T::lit(2.0) * T::PI(),
        _ => T::lit(4.0) * T::PI(),
    }
}

/// ∫ W dV = ω_D ∫_0^H W(r) r^{D−1} dr by composite Gauss–Legendre on `cells` equal cells (a
/// multiple of 6, so the breaks of the cubic spline at q = ½ and of the quintic at ⅓ and ⅔ are
/// cell edges and the rule is exact for the polynomial kernels).
fn integral<T: Real, const D: usize, K: Kernel<T, D>>(k: K, h: T, cells: usize) -> T {
    let support = k.support_radius(h);
    let width = support / T::from_count(cells);
    let mut sum = T::zero();
    for c in 0..cells {
        let mid = (T::from_count(c) + T::lit(0.5)) * width;
        let mut cell = T::zero();
        for (x, w) in GL_X.iter().zip(GL_W) {
            for sign in [-1.0, 1.0] {
                let r = mid + T::lit(sign * x) * width * T::lit(0.5);
                cell += T::lit(w) * k.w(r, h) * r.powi(D as i32 - 1);
            }
        }
        sum += cell * width * T::lit(0.5);
    }
    sum * omega::<T, D>()
}

/// γ_K = H/h as the module documentation's table gives it: 3 for the kernels with support 3h.
fn expected_support_factor(name: &str) -> f64 {
    if matches!(name, "gaussian" | "quintic-spline") { 3.0 } else { 2.0 }
}

/// Runs `check` for every kernel.
fn for_every_kernel<T: Real, const D: usize, V: KernelVisitor<T, D> + Copy>(check: V) {
    for kind in KernelKind::ALL {
        kind.visit::<T, D, V>(check);
    }
}

#[derive(Clone, Copy)]
struct Normalised {
    tol: f64,
}

impl<T: Real, const D: usize> KernelVisitor<T, D> for Normalised {
    type Output = ();
    fn visit<K: Kernel<T, D>>(self, k: K) {
        for h in [0.05, 1.0, 7.5] {
            let total = integral::<T, D, K>(k, T::lit(h), 96).as_f64();
            assert!((total - 1.0).abs() < self.tol, "{} D={D} {}: ∫W dV = {total} (h = {h})", K::NAME, T::NAME);
        }
    }
}

#[test]
fn every_kernel_is_normalised_f64() {
    for_every_kernel::<f64, 1, _>(Normalised { tol: 1e-10 });
    for_every_kernel::<f64, 2, _>(Normalised { tol: 1e-10 });
    for_every_kernel::<f64, 3, _>(Normalised { tol: 1e-10 });
}

#[test]
fn every_kernel_is_normalised_f32() {
    for_every_kernel::<f32, 1, _>(Normalised { tol: 1e-5 });
    for_every_kernel::<f32, 2, _>(Normalised { tol: 1e-5 });
    for_every_kernel::<f32, 3, _>(Normalised { tol: 1e-5 });
}

/// Sample points q ∈ (0, 0.97), avoiding the cubic spline's break at q = ½ (where the second
/// derivative jumps and a central difference straddling it is only first-order accurate).
fn sample_q() -> impl Iterator<Item = f64> {
    (1..60).map(|k| k as f64 / 61.0).filter(|q| (q - 0.5).abs() > 1e-3)
}

#[derive(Clone, Copy)]
struct DerivativesMatchDifferences;

impl<const D: usize> KernelVisitor<f64, D> for DerivativesMatchDifferences {
    type Output = ();
    fn visit<K: Kernel<f64, D>>(self, k: K) {
        for h in [0.3, 2.0] {
            let support = k.support_radius(h);
            // Scale of the derivatives: |∂W/∂r| ≤ a few W(0)/H.
            let w0 = k.self_contribution(h);
            let step_r = 1e-5 * support;
            let step_h = 1e-5 * h;
            for q in sample_q() {
                let r = q * support;
                let v = k.evaluate(r, h);
                let fd_r = (k.w(r + step_r, h) - k.w(r - step_r, h)) / (2.0 * step_r);
                let fd_h = (k.w(r, h + step_h) - k.w(r, h - step_h)) / (2.0 * step_h);
                let tol_r = 1e-7 * w0 / support;
                let tol_h = 1e-7 * w0 / h;
                assert!((v.dw_dr - fd_r).abs() < tol_r, "{} D={D} q={q}: ∂W/∂r {} vs {fd_r}", K::NAME, v.dw_dr);
                assert!((v.dw_dh - fd_h).abs() < tol_h, "{} D={D} q={q}: ∂W/∂h {} vs {fd_h}", K::NAME, v.dw_dh);
                // The scaling identity, checked with the finite differences (independent of how
                // the crate computes ∂W/∂h).
                let identity = -(D as f64 * v.w + r * fd_r) / h;
                assert!((identity - fd_h).abs() < tol_h, "{} D={D} q={q}: identity {identity} vs {fd_h}", K::NAME);
            }
        }
    }
}

#[test]
fn derivatives_match_finite_differences() {
    for_every_kernel::<f64, 1, _>(DerivativesMatchDifferences);
    for_every_kernel::<f64, 2, _>(DerivativesMatchDifferences);
    for_every_kernel::<f64, 3, _>(DerivativesMatchDifferences);
}

#[derive(Clone, Copy)]
struct CompactAndMonotone;

impl<T: Real, const D: usize> KernelVisitor<T, D> for CompactAndMonotone {
    type Output = ();
    fn visit<K: Kernel<T, D>>(self, k: K) {
        let h = T::lit(0.7);
        let support = k.support_radius(h);
        for factor in [1.0, 1.000_001, 1.5, 100.0] {
            let v = k.evaluate(support * T::lit(factor), h);
            assert_eq!(v, KernelValue::default(), "{} D={D} {}: non-zero at q = {factor}", K::NAME, T::NAME);
        }
        // At r = H exactly r·(1/H) rounds below 1 for some h (this one in f32, a cargo-fuzz
        // finding): W is still 0 there.
        for h in [1.057373, 0.3, 3.7].map(T::lit) {
            let v = k.evaluate(k.support_radius(h), h);
            assert_eq!(v, KernelValue::default(), "{} D={D} {}: non-zero at r = H, h = {h}", K::NAME, T::NAME);
        }
        // W is positive inside the support, decreasing, and vanishes continuously at the edge.
        let w0 = k.self_contribution(h);
        let mut previous = w0;
        for j in 1..1000 {
            let r = support * T::lit(j as f64 / 1000.0);
            let (w, dw) = k.w_dw_dr(r, h);
            assert!(w > T::zero() && w <= previous, "{} D={D}: W not positive and decreasing at r = {r}", K::NAME);
            assert!(dw <= T::zero(), "{} D={D}: ∂W/∂r > 0 at r = {r}", K::NAME);
            previous = w;
        }
        assert!(previous < T::lit(1e-3) * w0, "{} D={D}: W jumps at the edge of the support", K::NAME);
        assert_eq!(k.support_factor(), T::lit(expected_support_factor(K::NAME)));
        // The gradient points along r_ij with magnitude |∂W/∂r|, and vanishes at r = 0.
        let r_ij = Vector::<T, D>::from_fn(|c| T::lit(0.1 * (c as f64 + 1.0)));
        let r = r_ij.norm();
        let grad = k.gradient(r_ij, r, h);
        let expected = r_ij * (k.dw_dr(r, h) / r);
        assert!((grad - expected).norm() <= T::epsilon() * expected.norm());
        assert_eq!(k.gradient(Vector::zero(), T::zero(), h), Vector::zero());
    }
}

#[test]
fn kernels_have_compact_support_and_decrease() {
    for_every_kernel::<f64, 1, _>(CompactAndMonotone);
    for_every_kernel::<f64, 2, _>(CompactAndMonotone);
    for_every_kernel::<f64, 3, _>(CompactAndMonotone);
    for_every_kernel::<f32, 1, _>(CompactAndMonotone);
    for_every_kernel::<f32, 2, _>(CompactAndMonotone);
    for_every_kernel::<f32, 3, _>(CompactAndMonotone);
}

#[derive(Clone, Copy)]
struct SinglePrecisionAgrees;

/// f32 is checked against f64 with a tolerance made of the evaluation's rounding, 16 f32 ulp of
/// the value (plus 16 ulp of 10^{−4}·W(0) for the Gaussian's subtraction of e^{−9} near its cut,
/// the only place the evaluation itself cancels), and the conditioning of the problem: r, h
/// and q = r/H are rounded to f32 before anything is computed, so a value g(r, h) cannot be
/// better than 4 ε (|r ∂g/∂r| + |h ∂g/∂h|), which near the edge of the support is much larger
/// than ε|g| (g ∝ (1 − q)^m there). The sensitivities come from f64 finite differences.
impl<const D: usize> KernelVisitor<f64, D> for SinglePrecisionAgrees {
    type Output = ();
    fn visit<K: Kernel<f64, D>>(self, k64: K) {
        let eps = f32::EPSILON as f64;
        let kind = K::NAME.parse::<KernelKind>().unwrap();
        for h in [0.01, 1.0, 50.0] {
            let support = k64.support_radius(h);
            let w0 = k64.self_contribution(h);
            let sensitivity = |g: &dyn Fn(f64, f64) -> f64, r: f64| {
                let (dr, dh) = (1e-6 * support, 1e-6 * h);
                let lo = (r - dr).max(0.0);
                let by_r = (g(r + dr, h) - g(lo, h)) / (r + dr - lo);
                let by_h = (g(r, h + dh) - g(r, h - dh)) / (2.0 * dh);
                (r * by_r).abs() + (h * by_h).abs()
            };
            for j in 0..=400 {
                let r = support * j as f64 / 400.0;
                let a = k64.evaluate(r, h);
                let b = kind.evaluate::<f32, D>(r as f32, h as f32);
                let tol_w = 16.0 * eps * (a.w.abs() + 1e-4 * w0) + 4.0 * eps * sensitivity(&|r, h| k64.w(r, h), r);
                let tol_d = 16.0 * eps * (a.dw_dr.abs() + 1e-4 * w0 / support)
                    + 4.0 * eps * sensitivity(&|r, h| k64.dw_dr(r, h), r);
                assert!((b.w as f64 - a.w).abs() <= tol_w, "{} D={D} r={r}: W f32 {} f64 {}", K::NAME, b.w, a.w);
                assert!(
                    (b.dw_dr as f64 - a.dw_dr).abs() <= tol_d,
                    "{} D={D} r={r}: ∂W/∂r f32 {} f64 {}",
                    K::NAME,
                    b.dw_dr,
                    a.dw_dr
                );
            }
        }
    }
}

#[test]
fn single_precision_agrees_with_double() {
    for_every_kernel::<f64, 1, _>(SinglePrecisionAgrees);
    for_every_kernel::<f64, 2, _>(SinglePrecisionAgrees);
    for_every_kernel::<f64, 3, _>(SinglePrecisionAgrees);
}

/// Σ_j Δx W(x − j Δx, h) over a uniform 1D lattice, at `x` in units of Δx = 1: the density a
/// lattice of unit-mass particles gives at x.
fn lattice_sum<K: Kernel<f64, 1>>(k: K, h: f64, x: f64) -> f64 {
    let reach = k.support_radius(h).ceil() as i64 + 1;
    (-reach..=reach).map(|j| k.w((x - j as f64).abs(), h)).sum()
}

/// The B-splines are a partition of unity on their knots: with h = Δx the cubic (knots every h)
/// and the quintic (knots every h) sum to exactly 1 at every point of a uniform lattice, not
/// only on the particles (Schoenberg 1946). This fails for a wrong piece, coefficient or σ_1.
#[test]
fn b_splines_sum_to_one_on_their_knot_lattice() {
    for x in [0.0, 0.1, 0.25, 0.5, 0.77] {
        approx::assert_relative_eq!(lattice_sum(CubicSpline, 1.0, x), 1.0, max_relative = 1e-14);
        approx::assert_relative_eq!(lattice_sum(QuinticSpline, 1.0, x), 1.0, max_relative = 1e-14);
    }
}

/// What the quintic spline is for: on the particles of a uniform lattice (x = 0) its discrete
/// density is within 2.2·10⁻⁴ of the continuum for every h/Δx from 0.9 to 2, where the cubic
/// spline's error reaches 4.5·10⁻³ (at h/Δx ≈ 1.4; 1.8·10⁻³ at the driver's default 1.2).
#[test]
fn quintic_spline_has_the_smaller_lattice_bias() {
    let (mut quintic, mut cubic) = (0.0_f64, 0.0_f64);
    for k in 0..=110 {
        let eta = 0.9 + k as f64 * 0.01;
        quintic = quintic.max((lattice_sum(QuinticSpline, eta, 0.0) - 1.0).abs());
        cubic = cubic.max((lattice_sum(CubicSpline, eta, 0.0) - 1.0).abs());
    }
    assert!(quintic < 2.2e-4 && cubic > 4.0e-3, "lattice bias: quintic {quintic:e}, cubic {cubic:e}");
    approx::assert_relative_eq!(lattice_sum(CubicSpline, 1.2, 0.0) - 1.0, 1.8e-3, max_relative = 0.05);
}

#[test]
fn names_round_trip() {
    for kind in KernelKind::ALL {
        assert_eq!(kind.name().parse::<KernelKind>(), Ok(kind));
        assert_eq!(kind.support_factor::<f64>(), expected_support_factor(kind.name()));
    }
    let e = "quintic".parse::<KernelKind>().unwrap_err();
    assert_eq!((e.what, e.expected, e.given()), ("kernel", KernelKind::NAMES, "quintic"));
    assert_eq!("quintic-spline".parse::<KernelKind>(), Ok(KernelKind::QuinticSpline));
    assert_eq!(<WendlandC4 as Kernel<f32, 2>>::NAME, "wendland-c4");
}

#[test]
fn any_kernel_is_bitwise_the_concrete_kernel() {
    for kind in KernelKind::ALL {
        let any = AnyKernel::from(kind);
        assert_eq!(any.kind(), kind);
        for j in 0..50 {
            let r = j as f64 * 0.07;
            assert_eq!(kind.evaluate::<f64, 3>(r, 1.1), Kernel::<f64, 3>::evaluate(&any, r, 1.1));
            assert_eq!(kind.evaluate::<f32, 1>(r as f32, 0.7), Kernel::<f32, 1>::evaluate(&any, r as f32, 0.7));
        }
    }
}

#[derive(Clone, Copy)]
struct Unbranched;

impl<T: Real, const D: usize> KernelVisitor<T, D> for Unbranched {
    type Output = ();
    fn visit<K: Kernel<T, D>>(self, k: K) {
        // The selected piece is the branch's piece, bit for bit, at the breaks and beyond 1 too.
        let breaks = [0.0, 1.0 / 3.0, 0.5, 2.0 / 3.0, 1.0, 1.5];
        for q in sample_q().chain(breaks).chain(breaks.map(|b| b * (1.0 - 1e-7))) {
            let q = T::lit(q);
            assert_eq!(k.shape_unbranched(q), k.shape(q), "{} D={D} {} q = {q:?}", K::NAME, T::NAME);
        }
    }
}

#[test]
fn the_unbranched_shape_is_the_shape() {
    for_every_kernel::<f64, 1, _>(Unbranched);
    for_every_kernel::<f64, 3, _>(Unbranched);
    for_every_kernel::<f32, 2, _>(Unbranched);
    for_every_kernel::<f32, 3, _>(Unbranched);
}

#[derive(Clone, Copy)]
struct MassSums;

impl<T: Real, const D: usize> KernelVisitor<T, D> for MassSums {
    type Output = ();
    fn visit<K: Kernel<T, D>>(self, k: K) {
        // Candidates inside and outside the support, one at r = 0, exactly at H, in every
        // count of full lanes and remainder.
        let h = T::lit(0.37);
        let support = k.support_radius(h);
        let mut s = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for n in [0, 1, 7, SUM_LANES, SUM_LANES + 3, 5 * SUM_LANES + 11] {
            let radii: Vec<T> = (0..n)
                .map(|j| match j {
                    0 => T::zero(),
                    1 => support,
                    _ => support * T::lit(1.3 * next()),
                })
                .collect();
            let masses: Vec<T> = (0..n).map(|_| T::lit(0.5 + next())).collect();
            let (rho, drho) = k.mass_sums(h, &masses, &radii);
            // The sequential sums of the kernel's own W and ∂W/∂h, in f64.
            let (mut rho64, mut drho64, mut scale) = (0.0, 0.0, 0.0);
            for (&m, &r) in masses.iter().zip(&radii) {
                let v = k.evaluate(r, h);
                let (w, dw_dh) = (v.w.as_f64(), v.dw_dh.as_f64());
                rho64 += m.as_f64() * w;
                drho64 += m.as_f64() * dw_dh;
                scale += m.as_f64() * (w.abs() + dw_dh.abs() * h.as_f64());
            }
            // Each term carries a few roundings of T: 64 ε of the sum of magnitudes bounds them.
            let tol = 64.0 * T::epsilon().as_f64() * scale.max(f64::MIN_POSITIVE);
            assert!((rho.as_f64() - rho64).abs() <= tol, "{} D={D} {} n={n}: ρ {rho:?} vs {rho64}", K::NAME, T::NAME);
            assert!(
                (drho.as_f64() - drho64).abs() <= tol / h.as_f64(),
                "{} D={D} {} n={n}: ∂ρ/∂h {drho:?} vs {drho64}",
                K::NAME,
                T::NAME
            );
        }
    }
}

#[test]
fn mass_sums_are_the_kernel_sums() {
    for_every_kernel::<f64, 1, _>(MassSums);
    for_every_kernel::<f64, 2, _>(MassSums);
    for_every_kernel::<f64, 3, _>(MassSums);
    for_every_kernel::<f32, 3, _>(MassSums);
    // Through the run-time kernel, the same bits as the concrete one.
    let (m, r) = ([1.0, 2.0, 0.5], [0.0, 0.3, 0.61]);
    for kind in KernelKind::ALL {
        let any = AnyKernel::from(kind);
        let direct = kind.visit::<f64, 3, _>(MassSumsOf(&m, &r));
        assert_eq!(Kernel::<f64, 3>::mass_sums(&any, 0.4, &m, &r), direct);
    }
}

struct MassSumsOf<'a>(&'a [f64], &'a [f64]);

impl KernelVisitor<f64, 3> for MassSumsOf<'_> {
    type Output = (f64, f64);
    fn visit<K: Kernel<f64, 3>>(self, k: K) -> (f64, f64) {
        k.mass_sums(0.4, self.0, self.1)
    }
}

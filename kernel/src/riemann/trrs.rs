//! The two-rarefaction Riemann solver (TRRS).

use super::star::{complete_with, pow, special_case};
use super::{RiemannError, RiemannSolver, StarState, State, scale};
use crate::{IdealGas, Real};

/// The two-rarefaction Riemann solver (Toro 2009 §9.4.1, eq. 9.36): both waves are assumed
/// to be rarefactions, and the pressure equation is then solved in closed form:
///
/// p* = [ (c_L + c_R − ½(γ − 1)(u_R − u_L)) / (c_L/p_L^{G1} + c_R/p_R^{G1}) ]^{1/G1},
///
/// G1 = (γ − 1)/(2γ), with u* = ½(u_L + u_R) + ½[f_R(p*) − f_L(p*)] from the rarefaction
/// branches f_K(p) = 2c_K/(γ − 1)·((p/p_K)^{G1} − 1) (Toro 2009 eqs. 4.6–4.9). Evaluated
/// with a single power, of the pressure ratio (see `two_rarefactions`); u* and the star
/// densities need no further one. A cold state (p_K = 0) contributes c_K/p_K^{G1} → 0.
///
/// Guarantees: p* ≥ 0; **exact** (to round-off) whenever both waves of the exact solution are
/// rarefactions; the vacuum condition is the exact one. When there is a shock, p* is too high
/// (the rarefaction branch lies below the shock branch of the pressure function above p_K),
/// grossly so for strong shocks; [`RiemannError::Overflow`] if that estimate overflows.
///
/// Representable domain: that of [`super::scale`] (densities, pressures and sound speeds each
/// spanning less than 2^84 ≈ 2e25 in `f32`, 1e204 in `f64`, Mach numbers below 2^63), solved
/// in the problem's own units; beyond it [`RiemannError::NotRepresentable`]; a two-rarefaction estimate that
/// overflows, (·)^{G3} of a strong collision, is [`RiemannError::NotRepresentable`] in the
/// problem's units.
///
/// ```
/// use gdisph_kernel::IdealGas;
/// use gdisph_kernel::riemann::{Exact, RiemannSolver, Side, State, Trrs};
///
/// // Toro's Test 2 (two strong rarefactions): TRRS is exact.
/// let gas = IdealGas::new(1.4_f64).unwrap();
/// let l = State::new(&gas, Side::Left, 1.0, -2.0, 0.4).unwrap();
/// let r = State::new(&gas, Side::Right, 1.0, 2.0, 0.4).unwrap();
/// let (t, e) = (Trrs.solve(&gas, &l, &r).unwrap(), Exact::default().solve(&gas, &l, &r).unwrap());
/// assert!((t.p - e.p).abs() < 1e-14);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Trrs;

/// c_K / p_K^{G1}, zero for a cold state.
#[inline(always)]
pub(crate) fn weight<T: Real>(gas: &IdealGas<T>, s: &State<T>) -> T {
    if s.p() > T::zero() { s.c() / pow(s.p(), gas.g1) } else { T::zero() }
}

/// Toro 2009 eq. 9.36 for (p*, u*). Needs max(p_L, p_R) > 0 and no vacuum generation
/// (guaranteed after [`special_case`]).
#[inline(always)]
pub(crate) fn estimate<T: Real>(gas: &IdealGas<T>, l: &State<T>, r: &State<T>) -> (T, T) {
    let e = two_rarefactions(gas, l, r);
    (e.p, e.u)
}

/// The two-rarefaction solution with what completes it: p*, u*, and y_K = (p*/p_K)^{G1}
/// (`None` for a cold state or p* = 0).
pub(crate) struct TwoRarefactions<T> {
    pub p: T,
    pub u: T,
    pub y_l: Option<T>,
    pub y_r: Option<T>,
}

/// Toro 2009 eq. 9.36 with one power instead of two. Dividing numerator and denominator by
/// p_lo^{G1}, lo the side of lower pressure, gives y_lo = (p*/p_lo)^{G1} = N/(c_lo + c_hi q)
/// with N = c_L + c_R − G7 Δu and q = (p_lo/p_hi)^{G1} ∈ [0, 1], then y_hi = y_lo q and
/// p* = p_hi y_hi^{G3}: q is the only power of a pressure (the ratio, not each p_K, so no
/// p_K^{G1} under- or overflows either), and the star sound speeds c*_K = c_K y_K and the
/// isentropic star densities need none. y_hi^{G3} is y_hi^n by multiplications when G3 is an
/// integer n ([`IdealGas::integer_g3`]: γ = 5/3, 7/5, …). The side roles follow the
/// pressures, not left and right, so a mirrored problem takes the same operations (equal
/// pressures give q = 1 exactly). A cold side (p_lo = 0, c_lo = 0) drops out of eq. 9.36:
/// y_hi = N/c_hi.
#[inline(always)]
pub(crate) fn two_rarefactions<T: Real>(gas: &IdealGas<T>, l: &State<T>, r: &State<T>) -> TwoRarefactions<T> {
    let du = r.u() - l.u();
    let num = (l.c() + r.c()) - gas.g7 * du;
    if num <= T::zero() {
        return TwoRarefactions { p: T::zero(), u: T::lit(0.5) * (l.u() + r.u()), y_l: None, y_r: None };
    }
    let left_high = l.p() >= r.p();
    let (hi, lo) = if left_high { (l, r) } else { (r, l) };
    let (y_hi, y_lo) = if lo.p() > T::zero() {
        let q = pow(lo.p() / hi.p(), gas.g1);
        let y_lo = num / (lo.c() + hi.c() * q);
        (y_lo * q, y_lo)
    } else {
        (num / hi.c(), T::zero())
    };
    let p = hi.p() * g3_power(gas, y_hi);
    if !(T::min_positive_value()..T::infinity()).contains(&p) {
        // y_hi^{G3} = p*/p_hi out of the normal range while p* may not be (p_hi far from 1):
        // the two-power form, which forms p*^{G1} itself.
        return by_weights(gas, l, r, num);
    }
    let (y_l, y_r) = if left_high { (y_hi, y_lo) } else { (y_lo, y_hi) };
    assemble(gas, l, r, p, (l.c() * y_l, r.c() * y_r), (y_l, y_r))
}

/// The two-rarefaction solution from p*, the star sound speeds c*_K = c_K y_K and y_K:
/// u* = ½(u_L + u_R) + ½(f_R − f_L) with f_K = 2/(γ − 1)·(c*_K − c_K) (Toro 2009 eqs. 4.6–4.9),
/// y_K kept where it is defined (p_K > 0 and p* > 0).
#[inline(always)]
fn assemble<T: Real>(gas: &IdealGas<T>, l: &State<T>, r: &State<T>, p: T, c: (T, T), y: (T, T)) -> TwoRarefactions<T> {
    let f_l = gas.g4 * (c.0 - l.c());
    let f_r = gas.g4 * (c.1 - r.c());
    let u = T::lit(0.5) * (l.u() + r.u()) + T::lit(0.5) * (f_r - f_l);
    let keep = |y: T, s: &State<T>| if s.p() > T::zero() && p > T::zero() { Some(y) } else { None };
    TwoRarefactions { p, u, y_l: keep(y.0, l), y_r: keep(y.1, r) }
}

/// x^{G3}, by multiplications when G3 is an integer.
#[inline(always)]
fn g3_power<T: Real>(gas: &IdealGas<T>, x: T) -> T {
    match gas.integer_g3() {
        Some(n) => super::star::powi_small(x, n),
        None => pow(x, gas.g3), // 1/G1 = G3
    }
}

/// Toro 2009 eq. 9.36 as written, p*^{G1} = N/(c_L/p_L^{G1} + c_R/p_R^{G1}), y_K = p*^{G1}
/// c_K^{-1}/p_K^{-G1}: for a p* below the normal range, where [`two_rarefactions`]' y_hi^{G3}
/// has lost its digits. `num` = N > 0.
#[cold]
#[inline(never)]
pub(crate) fn by_weights<T: Real>(gas: &IdealGas<T>, l: &State<T>, r: &State<T>, num: T) -> TwoRarefactions<T> {
    let (w_l, w_r) = (weight(gas, l), weight(gas, r));
    let base = num / (w_l + w_r); // = p*^{G1}
    let (c_l, c_r) = (w_l * base, w_r * base); // c*_K = c_K y_K
    // y_K = c*_K/c_K (NaN for a cold side, where `assemble` drops it).
    assemble(gas, l, r, g3_power(gas, base), (c_l, c_r), (c_l / l.c(), c_r / r.c()))
}

impl<T: Real> RiemannSolver<T> for Trrs {
    const NAME: &'static str = "trrs";

    #[inline]
    fn solve(&self, gas: &IdealGas<T>, left: &State<T>, right: &State<T>) -> Result<StarState<T>, RiemannError> {
        scale::solve(gas, left, right, |left, right| {
            if let Some(s) = special_case(gas, left, right) {
                return super::star::finish(s);
            }
            let e = two_rarefactions(gas, left, right);
            if !(e.p.is_finite() && e.u.is_finite()) {
                return Err(RiemannError::Overflow { side: None });
            }
            super::star::finish(complete_with(gas, left, right, e.p, e.u, 0, e.y_l, e.y_r))
        })
    }

    #[inline]
    fn pressure_velocity(&self, gas: &IdealGas<T>, left: &State<T>, right: &State<T>) -> Result<(T, T), RiemannError> {
        scale::pressure_velocity(gas, left, right, |left, right| {
            if let Some(s) = special_case(gas, left, right) {
                return super::star::finish(s).map(|s| (s.p, s.u));
            }
            let (p, u) = estimate(gas, left, right);
            super::star::pressure_velocity_from_estimate(p, u)
        })
    }
}

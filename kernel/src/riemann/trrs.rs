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
/// branches f_K(p) = 2c_K/(γ − 1)·((p/p_K)^{G1} − 1) (Toro 2009 eqs. 4.6–4.9); (p*/p_K)^{G1}
/// is the bracket above times p_K^{−G1}, so u* needs no further power. A cold state
/// (p_K = 0) contributes c_K/p_K^{G1} → 0.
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

/// Toro 2009 eq. 9.36 with y_K = p*^{G1}/p_K^{G1} = base·w_K/c_K, which costs no further power
/// (the isentropic star densities ρ_K y_K^{2/(γ−1)} then need none either). p* = base^{G3} is
/// base^n by multiplications when G3 is an integer n ([`IdealGas::integer_g3`]: γ = 5/3, 7/5,
/// …), so that TRRS evaluates two powers (p_K^{G1}), not five.
#[inline(always)]
pub(crate) fn two_rarefactions<T: Real>(gas: &IdealGas<T>, l: &State<T>, r: &State<T>) -> TwoRarefactions<T> {
    let du = r.u() - l.u();
    let num = (l.c() + r.c()) - gas.g7 * du;
    if num <= T::zero() {
        return TwoRarefactions { p: T::zero(), u: T::lit(0.5) * (l.u() + r.u()), y_l: None, y_r: None };
    }
    let (w_l, w_r) = (weight(gas, l), weight(gas, r));
    let base = num / (w_l + w_r); // = p*^{G1}
    let p = match gas.integer_g3() {
        Some(n) => super::star::powi_small(base, n),
        None => pow(base, gas.g3), // 1/G1 = G3
    };
    let (c_l, c_r) = (w_l * base, w_r * base); // c*_K = c_K y_K
    let f_l = gas.g4 * (c_l - l.c());
    let f_r = gas.g4 * (c_r - r.c());
    let u = T::lit(0.5) * (l.u() + r.u()) + T::lit(0.5) * (f_r - f_l);
    let y = |c_star: T, s: &State<T>| if s.p() > T::zero() && p > T::zero() { Some(c_star / s.c()) } else { None };
    TwoRarefactions { p, u, y_l: y(c_l, l), y_r: y(c_r, r) }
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

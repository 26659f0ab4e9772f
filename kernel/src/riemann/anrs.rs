//! The adaptive noniterative Riemann solver (ANRS).

use super::star::{from_estimate, special_case};
use super::{RiemannError, RiemannSolver, StarState, State, pvrs, scale, trrs, tsrs};
use crate::{IdealGas, Real};

/// The adaptive noniterative Riemann solver (Toro 2009 §9.5.1): with
/// Q = p_max/p_min and the PVRS pressure p_PVRS (Toro 2009 eq. 9.20),
///
/// - PVRS when Q < Q_user and p_min ≤ p_PVRS ≤ p_max (a weak wave pair);
/// - else TRRS (Toro 2009 eq. 9.36) when p_PVRS < p_min (both waves are rarefactions);
/// - else TSRS (Toro 2009 eq. 9.42) linearised about p_PVRS (at least one shock).
///
/// Q_user = [`Anrs::Q_USER`] = 2, Toro's value. This is also the exact solver's initial
/// guess.
///
/// Guarantees: p* ≥ 0; exact for identical states (PVRS branch) and, when TRRS applies,
/// whenever both waves are rarefactions. On Toro's tests p* is exact for Test 2, 0.7 % high
/// for Tests 3 and 4, 4 % high for Sod (Test 1) and 27 % low for the shock collision of
/// Test 5 (TSRS linearised about a poor PVRS pressure). No iteration: at most three powers
/// (the TRRS branch) or two square roots (the TSRS branch); none in the PVRS branch.
///
/// Representable domain: that of [`super::scale`] (densities, pressures and sound speeds each
/// spanning less than 2^84 ≈ 2e25 in `f32`, 1e204 in `f64`, Mach numbers below 2^63), solved
/// in the problem's own units; beyond it [`RiemannError::NotRepresentable`].
///
/// ```
/// use gdisph_kernel::IdealGas;
/// use gdisph_kernel::riemann::{Anrs, Exact, RiemannSolver, Side, State};
///
/// let gas = IdealGas::new(1.4_f64).unwrap();
/// let l = State::new(&gas, Side::Left, 1.0, 0.0, 1.0).unwrap();
/// let r = State::new(&gas, Side::Right, 0.125, 0.0, 0.1).unwrap();
/// let (a, e) = (Anrs.solve(&gas, &l, &r).unwrap(), Exact::default().solve(&gas, &l, &r).unwrap());
/// assert!((a.p - e.p).abs() < 0.05 * e.p); // TSRS branch: 4 % high for Sod
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Anrs;

impl Anrs {
    /// Q_user, the pressure ratio below which PVRS is trusted (Toro 2009 §9.5.1).
    pub const Q_USER: f64 = 2.0;
}

/// Toro 2009 §9.5.1 for (p*, u*) (p* ≥ 0 except in the PVRS branch, where it lies in
/// [p_min, p_max]). Needs the conditions after [`special_case`].
#[inline(always)]
pub(crate) fn estimate<T: Real>(gas: &IdealGas<T>, l: &State<T>, r: &State<T>) -> (T, T) {
    let (p_pv, u_pv) = pvrs::estimate(l, r);
    let p_min = l.p().min(r.p());
    let p_max = l.p().max(r.p());
    if p_max < T::lit(Anrs::Q_USER) * p_min && p_min <= p_pv && p_pv <= p_max {
        (p_pv, u_pv)
    } else if p_pv < p_min {
        trrs::estimate(gas, l, r)
    } else {
        tsrs::estimate(gas, l, r, tsrs::linearisation_pressure(p_pv, l, r))
    }
}

impl<T: Real> RiemannSolver<T> for Anrs {
    const NAME: &'static str = "anrs";

    #[inline]
    fn solve(&self, gas: &IdealGas<T>, left: &State<T>, right: &State<T>) -> Result<StarState<T>, RiemannError> {
        scale::solve(gas, left, right, |left, right| {
            if let Some(s) = special_case(gas, left, right) {
                return super::star::finish(s);
            }
            let (p, u) = estimate(gas, left, right);
            from_estimate(gas, left, right, p, u)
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

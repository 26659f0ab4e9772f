//! The two-shock Riemann solver (TSRS).

use super::star::{from_estimate, half_gamma_plus_one, special_case};
use super::{RiemannError, RiemannSolver, StarState, State, pvrs, scale};
use crate::{IdealGas, Real};

/// The two-shock Riemann solver (Toro 2009 §9.4.2, eq. 9.42): both waves are assumed to be
/// shocks, and the shock branch of the pressure function is linearised about an estimate p₀
/// (the PVRS pressure, Toro 2009 eq. 9.20):
///
/// p* = (g_L p_L + g_R p_R − (u_R − u_L)) / (g_L + g_R),  g_K = √(A_K/(p₀ + B_K)),
///
/// A_K = 2/((γ + 1)ρ_K), B_K = (γ − 1)/(γ + 1)·p_K, and
/// u* = ½(u_L + u_R) + ½[(p* − p_R) g_R − (p* − p_L) g_L] (Toro 2009 §9.4.2).
///
/// p₀ is max(p_PVRS, 0) (at least 2^−24·max(p_L, p_R) next to a cold state, so that g_K
/// stays finite), and p* is clamped to p* ≥ 0. g_K is evaluated as 1/(√(ρ_K(γ + 1)/2)·√(p₀ + B_K)) so that it does
/// not overflow in `f32` for very small ρ_K p₀.
///
/// Guarantees: p* ≥ 0; accurate for shocks, strong ones included (the main use of TSRS
/// inside [`super::Anrs`]); exact for identical states. Poor for strong rarefactions.
///
/// Representable domain: that of [`super::scale`] (densities, pressures and sound speeds each
/// spanning less than 2^84 ≈ 2e25 in `f32`, 1e204 in `f64`, Mach numbers below 2^63), solved
/// in the problem's own units; beyond it [`RiemannError::NotRepresentable`].
///
/// ```
/// use gdisph_kernel::IdealGas;
/// use gdisph_kernel::riemann::{RiemannSolver, Side, State, Tsrs, Wave};
///
/// let gas = IdealGas::new(1.4_f64).unwrap();
/// let l = State::new(&gas, Side::Left, 1.0, 1.0, 1.0).unwrap();
/// let r = State::new(&gas, Side::Right, 1.0, -1.0, 1.0).unwrap();
/// let star = Tsrs.solve(&gas, &l, &r).unwrap();
/// assert_eq!((star.left_wave, star.right_wave), (Wave::Shock, Wave::Shock));
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Tsrs;

/// The linearisation pressure p₀ from a PVRS estimate: max(p_PVRS, 0), except that with a
/// cold state (p_K = 0) it is at least [`COLD_LINEARISATION`]·max(p_L, p_R) (and the
/// smallest positive normal number), so that g_K = √(A_K/(p₀ + B_K)) stays finite.
#[inline(always)]
pub(crate) fn linearisation_pressure<T: Real>(p_pvrs: T, l: &State<T>, r: &State<T>) -> T {
    linearisation_pressure_between(p_pvrs, l.p().min(r.p()), l.p().max(r.p()))
}

/// [`linearisation_pressure`] for a caller that has p_min = min(p_L, p_R) and p_max already.
#[inline(always)]
pub(crate) fn linearisation_pressure_between<T: Real>(p_pvrs: T, p_min: T, p_max: T) -> T {
    let p0 = p_pvrs.max(T::zero());
    if p0 > T::zero() || p_min > T::zero() {
        p0
    } else {
        (T::lit(COLD_LINEARISATION) * p_max).max(T::min_positive_value())
    }
}

/// The fraction of max(p_L, p_R) that TSRS linearises about next to a cold state when the
/// PVRS pressure is not positive: 2^−24 in every precision (it was ε, which made the `f32`
/// and `f64` answers to the same problem different approximations, 12.7 against 5.6e-4 for
/// p_L = 900 expanding into a cold state).
pub(crate) const COLD_LINEARISATION: f64 = 1.0 / (1u64 << 24) as f64;

/// g_K = √(A_K/(p₀ + B_K)) (Toro 2009 eq. 9.42), as 1/(√(ρ_K (γ+1)/2) √(p₀ + B_K)).
#[inline(always)]
fn g<T: Real>(gas: &IdealGas<T>, s: &State<T>, p0: T) -> T {
    ((s.rho() * half_gamma_plus_one(gas)).sqrt() * (p0 + gas.g6 * s.p()).sqrt()).recip()
}

/// Toro 2009 eq. 9.42 for (p*, u*), p* clamped to ≥ 0, linearised about `p0` > 0.
#[inline(always)]
pub(crate) fn estimate<T: Real>(gas: &IdealGas<T>, l: &State<T>, r: &State<T>, p0: T) -> (T, T) {
    let (g_l, g_r) = (g(gas, l, p0), g(gas, r, p0));
    let du = r.u() - l.u();
    let p = ((g_l * l.p() + g_r * r.p()) - du) / (g_l + g_r);
    let p = p.max(T::zero());
    let u = T::lit(0.5) * (l.u() + r.u()) + T::lit(0.5) * ((p - r.p()) * g_r - (p - l.p()) * g_l);
    (p, u)
}

impl<T: Real> RiemannSolver<T> for Tsrs {
    const NAME: &'static str = "tsrs";

    #[inline]
    fn solve(&self, gas: &IdealGas<T>, left: &State<T>, right: &State<T>) -> Result<StarState<T>, RiemannError> {
        scale::solve(gas, left, right, |left, right| {
            if let Some(s) = special_case(gas, left, right) {
                return super::star::finish(s);
            }
            let p0 = linearisation_pressure(pvrs::estimate(left, right).0, left, right);
            let (p, u) = estimate(gas, left, right, p0);
            from_estimate(gas, left, right, p, u)
        })
    }

    #[inline]
    fn pressure_velocity(&self, gas: &IdealGas<T>, left: &State<T>, right: &State<T>) -> Result<(T, T), RiemannError> {
        scale::pressure_velocity(gas, left, right, |left, right| {
            if let Some(s) = special_case(gas, left, right) {
                return super::star::finish(s).map(|s| (s.p, s.u));
            }
            let p0 = linearisation_pressure(pvrs::estimate(left, right).0, left, right);
            let (p, u) = estimate(gas, left, right, p0);
            super::star::pressure_velocity_from_estimate(p, u)
        })
    }
}

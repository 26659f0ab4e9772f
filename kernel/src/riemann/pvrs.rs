//! The primitive-variable Riemann solver (PVRS).

use super::star::{from_estimate, special_case};
use super::{RiemannError, RiemannSolver, StarState, State, scale};
use crate::{IdealGas, Real};

/// The primitive-variable Riemann solver (Toro 2009 §9.3, eq. 9.20): the Euler equations in
/// primitive variables linearised about the mean state ρ̄ = ½(ρ_L + ρ_R), c̄ = ½(c_L + c_R):
///
/// p* = ½(p_L + p_R) − ½(u_R − u_L) ρ̄ c̄,  u* = ½(u_L + u_R) − ½(p_R − p_L)/(ρ̄ c̄),
///
/// with p* clamped to p* ≥ 0. (Toro's linearised star densities are not used: like every
/// solver here, PVRS completes (p*, u*) with the exact wave relations, which keeps
/// ρ*_K ≥ 0.)
///
/// Guarantees: p* ≥ 0 and ρ* ≥ 0; exact for identical states and accurate to second order in
/// the jump for weak waves (the case of neighbouring SPH particles); no powers or roots,
/// so it is the cheapest solver. It underestimates strong shocks and is wrong for strong
/// rarefactions (which is why [`super::Anrs`] uses it only for weak jumps).
///
/// Representable domain: that of [`super::scale`] (densities, pressures and sound speeds each
/// spanning less than 2^84 ≈ 2e25 in `f32`, 1e204 in `f64`, Mach numbers below 2^63), solved
/// in the problem's own units; beyond it [`RiemannError::NotRepresentable`].
///
/// ```
/// use gdisph_kernel::IdealGas;
/// use gdisph_kernel::riemann::{Pvrs, RiemannSolver, Side, State};
///
/// let gas = IdealGas::new(1.4_f64).unwrap();
/// let l = State::new(&gas, Side::Left, 1.0, 0.1, 1.0).unwrap();
/// let r = State::new(&gas, Side::Right, 1.0, -0.1, 1.0).unwrap();
/// let star = Pvrs.solve(&gas, &l, &r).unwrap();
/// assert!(star.p > 1.0 && star.u == 0.0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct Pvrs;

/// Toro 2009 eq. 9.20 for (p*, u*), p* not clamped. Needs ρ_L + ρ_R > 0 and c_L + c_R > 0
/// (guaranteed after [`special_case`]).
#[inline(always)]
pub(crate) fn estimate<T: Real>(l: &State<T>, r: &State<T>) -> (T, T) {
    let rho_sum = l.rho() + r.rho();
    let c_sum = l.c() + r.c();
    let du = r.u() - l.u();
    // ½ (u_R − u_L) ρ̄ c̄ = ⅛ (u_R − u_L)(ρ_L + ρ_R)(c_L + c_R)
    let p = T::lit(0.5) * (l.p() + r.p()) - T::lit(0.125) * (du * rho_sum * c_sum);
    let u = T::lit(0.5) * (l.u() + r.u()) - T::lit(2.0) * (r.p() - l.p()) / (rho_sum * c_sum);
    (p, u)
}

impl<T: Real> RiemannSolver<T> for Pvrs {
    const NAME: &'static str = "pvrs";

    #[inline]
    fn solve(&self, gas: &IdealGas<T>, left: &State<T>, right: &State<T>) -> Result<StarState<T>, RiemannError> {
        scale::solve(gas, left, right, |left, right| {
            if let Some(s) = special_case(gas, left, right) {
                return super::star::finish(s);
            }
            let (p, u) = estimate(left, right);
            from_estimate(gas, left, right, p, u)
        })
    }

    #[inline]
    fn pressure_velocity(&self, gas: &IdealGas<T>, left: &State<T>, right: &State<T>) -> Result<(T, T), RiemannError> {
        scale::pressure_velocity(gas, left, right, |left, right| {
            if let Some(s) = special_case(gas, left, right) {
                return super::star::finish(s).map(|s| (s.p, s.u));
            }
            let (p, u) = estimate(left, right);
            super::star::pressure_velocity_from_estimate(p, u)
        })
    }
}

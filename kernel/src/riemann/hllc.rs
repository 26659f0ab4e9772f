//! The HLLC solver.

use super::flux::Conserved;
use super::hll::wave_speeds_and_offsets;
use super::star::{finish, from_estimate, special_case};
use super::{Flux, RiemannError, RiemannSolver, SpeedEstimate, StarState, State, sample, scale};
use crate::{IdealGas, Real};

/// The HLLC solver (Toro, Spruce & Speares 1994; Toro 2009 §10.4): HLL with the contact
/// restored, two intermediate states separated by the contact speed
///
/// S* = (p_R − p_L + ρ_L u_L (S_L − u_L) − ρ_R u_R (S_R − u_R)) / (ρ_L (S_L − u_L) − ρ_R (S_R − u_R))
///
/// (Toro 2009 §10.4.2), clamped to [S_L, S_R], and the star pressure
/// p* = p_L + ρ_L (S_L − u_L)(S* − u_L) = p_R + ρ_R (S_R − u_R)(S* − u_R), which with
/// m_K = ρ_K (S_K − u_K) is p* = (m_L p_R − m_R p_L − m_L m_R (u_R − u_L))/(m_L − m_R): from the
/// same division as S* rather than after it (mirror-symmetric bit for bit), clamped to p* ≥ 0. The star state is (p*, u* = S*). Wave speeds: [`SpeedEstimate`], default Toro's
/// pressure-based [`SpeedEstimate::PressureBased`] (Toro 2009 §10.5.2). The flux overrides
/// the default with the HLLC flux F*_K = F_K + S_K (U*_K − U_K) (Toro 2009 eq. 10.39),
/// with E*_K = (E_K (S_K − u_K) + (S* − u_K)(ρ_K (S_K − u_K) S* + p_K))/(S_K − S*), an
/// algebraically equal form of Toro's that does not divide by ρ_K (S_K − u_K).
///
/// Guarantees: p* ≥ 0; exact for identical states and for an isolated contact or shear
/// (u_L = u_R, p_L = p_R: S* = u, p* = p), up to round-off; S* ∈ [S_L, S_R].
///
/// Representable domain: that of [`super::scale`] (densities, pressures and sound speeds each
/// spanning less than 2^84 ≈ 2e25 in `f32`, 1e204 in `f64`, Mach numbers below 2^63), solved
/// in the problem's own units; beyond it [`RiemannError::NotRepresentable`].
///
/// ```
/// use gdisph_kernel::IdealGas;
/// use gdisph_kernel::riemann::{Hllc, RiemannSolver, Side, State};
///
/// // An isolated contact is kept exactly.
/// let gas = IdealGas::new(1.4_f64).unwrap();
/// let l = State::new(&gas, Side::Left, 1.0, 0.5, 1.0).unwrap();
/// let r = State::new(&gas, Side::Right, 0.1, 0.5, 1.0).unwrap();
/// let star = Hllc::default().solve(&gas, &l, &r).unwrap();
/// assert!((star.p - 1.0).abs() < 1e-14 && (star.u - 0.5).abs() < 1e-14);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Hllc {
    /// The wave-speed estimate.
    pub speeds: SpeedEstimate,
}

impl Default for Hllc {
    /// Toro's pressure-based wave speeds.
    fn default() -> Self {
        Self { speeds: SpeedEstimate::PressureBased }
    }
}

/// S_L, S_R, S*, p* and the mass fluxes m_K = ρ_K (S_K − u_K).
struct Waves<T> {
    sl: T,
    sr: T,
    s_star: T,
    /// p* (unclamped).
    p: T,
    m_l: T,
    m_r: T,
}

#[inline(always)]
fn waves<T: Real>(gas: &IdealGas<T>, l: &State<T>, r: &State<T>, est: SpeedEstimate) -> Waves<T> {
    let (sl, sr, dl, dr) = wave_speeds_and_offsets(gas, l, r, est);
    let m_l = l.rho() * dl;
    let m_r = r.rho() * dr;
    // m_L ≤ 0 < m_R or m_L < 0 ≤ m_R after the special cases, so the denominator is < 0.
    let d = (m_l - m_r).recip();
    let s_star = ((r.p() - l.p()) + (m_l * l.u() - m_r * r.u())) * d;
    let p = ((m_l * r.p() - m_r * l.p()) - (m_l * m_r) * (r.u() - l.u())) * d;
    // 0/0 where both speeds round to the flow speeds (c_K below the velocities' ulp): the
    // midpoint and the mean pressure, which mirror exactly; `max`/`min` would return S_L here
    // and −S_R in the mirror.
    if s_star.is_nan() || p.is_nan() {
        let half = T::lit(0.5);
        return Waves { sl, sr, s_star: half * (sl + sr), p: half * (l.p() + r.p()), m_l, m_r };
    }
    // Clamped by comparisons: S* is not NaN here, and `max`/`min` would add NaN fix-ups to
    // the end of the critical path.
    let s_star = if s_star < sl { sl } else { s_star };
    let s_star = if s_star > sr { sr } else { s_star };
    Waves { sl, sr, s_star, p, m_l, m_r }
}

impl<T: Real> RiemannSolver<T> for Hllc {
    const NAME: &'static str = "hllc";

    #[inline]
    fn solve(&self, gas: &IdealGas<T>, left: &State<T>, right: &State<T>) -> Result<StarState<T>, RiemannError> {
        scale::solve(gas, left, right, |l, r| self.star(gas, l, r))
    }

    #[inline]
    fn pressure_velocity(&self, gas: &IdealGas<T>, left: &State<T>, right: &State<T>) -> Result<(T, T), RiemannError> {
        scale::pressure_velocity(gas, left, right, |l, r| self.star_pressure_velocity(gas, l, r))
    }

    #[inline]
    fn flux(&self, gas: &IdealGas<T>, left: &State<T>, right: &State<T>) -> Result<Flux<T>, RiemannError> {
        scale::flux(gas, left, right, |l, r| self.intercell_flux(gas, l, r))
    }
}

impl Hllc {
    /// The star state in the units of `scale::solve`.
    #[inline(always)]
    fn star<T: Real>(
        &self,
        gas: &IdealGas<T>,
        left: &State<T>,
        right: &State<T>,
    ) -> Result<StarState<T>, RiemannError> {
        if let Some(s) = special_case(gas, left, right) {
            return finish(s);
        }
        let w = waves(gas, left, right, self.speeds);
        from_estimate(gas, left, right, w.p, w.s_star)
    }

    /// (p*, u*) in the units of `scale::pressure_velocity`.
    #[inline(always)]
    fn star_pressure_velocity<T: Real>(
        &self,
        gas: &IdealGas<T>,
        left: &State<T>,
        right: &State<T>,
    ) -> Result<(T, T), RiemannError> {
        if let Some(s) = special_case(gas, left, right) {
            return super::star::finish(s).map(|s| (s.p, s.u));
        }
        let w = waves(gas, left, right, self.speeds);
        super::star::pressure_velocity_from_estimate(w.p, w.s_star)
    }

    /// The HLLC flux in the units of `scale::flux`.
    #[inline(always)]
    fn intercell_flux<T: Real>(
        &self,
        gas: &IdealGas<T>,
        left: &State<T>,
        right: &State<T>,
    ) -> Result<Flux<T>, RiemannError> {
        if let Some(s) = special_case(gas, left, right) {
            return Flux::euler(gas, &sample(gas, left, right, &finish(s)?, T::zero())).checked();
        }
        let w = waves(gas, left, right, self.speeds);
        let zero = T::zero();
        // F*_K = F_K + S_K (U*_K − U_K), Toro 2009 eq. 10.39.
        let star_flux = |s: &State<T>, sk: T, m: T| {
            let u = Conserved::from_primitive(gas, &s.primitive());
            let d = sk - w.s_star;
            let rho = m / d;
            let star = Conserved {
                mass: rho,
                momentum: rho * w.s_star,
                energy: (u.energy * (sk - s.u()) + (w.s_star - s.u()) * (m * w.s_star + s.p())) / d,
            };
            Flux::euler(gas, &s.primitive()).plus_scaled_difference(sk, &star, &u)
        };
        let f = if w.sl >= zero {
            Flux::euler(gas, &left.primitive())
        } else if w.s_star >= zero {
            star_flux(left, w.sl, w.m_l)
        } else if w.sr > zero {
            star_flux(right, w.sr, w.m_r)
        } else {
            Flux::euler(gas, &right.primitive())
        };
        f.checked()
    }
}

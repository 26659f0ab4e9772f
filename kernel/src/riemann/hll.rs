//! The HLL solver and the wave-speed estimates it shares with HLLC.

use super::flux::Conserved;
use super::star::{finish, from_estimate, special_case};
use super::{Anrs, Flux, RiemannError, RiemannSolver, StarState, State, sample, scale, tsrs};
use crate::{IdealGas, Real};

/// How an HLL-type solver estimates the fastest left- and right-going signal speeds S_L, S_R.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SpeedEstimate {
    /// Davis (1988; Toro 2009 §10.5.1): S_L = min(u_L − c_L, u_R − c_R),
    /// S_R = max(u_L + c_L, u_R + c_R).
    Davis,
    /// Einfeldt (1988), "HLLE" (Toro 2009 §10.5.1): S_L = min(u_L − c_L, ũ − c̃),
    /// S_R = max(u_R + c_R, ũ + c̃) with the Roe averages ũ = (√ρ_L u_L + √ρ_R u_R)/(√ρ_L + √ρ_R)
    /// and c̃² = (γ − 1)(H̃ − ũ²/2), evaluated as (√ρ_L c_L² + √ρ_R c_R²)/(√ρ_L + √ρ_R) +
    /// (γ − 1)/2 · √(ρ_L ρ_R)/(√ρ_L + √ρ_R)² (u_R − u_L)², which is the same number without
    /// the cancellation of H̃ − ũ²/2 at high Mach number. With these speeds HLL keeps ρ and p
    /// positive (Einfeldt et al. 1991).
    Einfeldt,
    /// Toro's pressure-based estimates (Toro 2009 §10.5.2): S_L = u_L − c_L q_L,
    /// S_R = u_R + c_R q_R, q_K = 1 for p̂ ≤ p_K and √(1 + (γ + 1)/(2γ)·(p̂/p_K − 1)) for a
    /// shock, with p̂ the adaptive estimate of [`super::Anrs`] (Toro 2009 §9.5.1) except for
    /// its TRRS branch, which cannot change q_K (below min(p_L, p_R) both q_K are 1 whatever
    /// p̂ is): the PVRS pressure (Toro 2009 eq. 9.20) clamped to p̂ ≥ 0 for weak jumps or
    /// p_PVRS < min(p_L, p_R), else the TSRS pressure (Toro 2009 eq. 9.42). (PVRS alone
    /// underestimates strong shocks enough to invert S_L and S_R.) No powers are evaluated.
    /// c_K q_K is evaluated as √((p̂ + G6 p_K)/(G5 ρ_K)), which holds for cold states. If
    /// the estimates come out with S_L ≥ S_R, the Davis speeds are used instead. The
    /// estimates are close to the exact fastest signals for most problems (median error 4 %
    /// of the fan's width over the benchmark ensemble) but can overestimate them many times
    /// for density ratios of ~1e6, where the PVRS pressure is poor.
    PressureBased,
}

/// S_L and S_R for states after [`special_case`] (not both cold, no vacuum), with S_L < S_R.
#[inline(always)]
pub(crate) fn wave_speeds<T: Real>(gas: &IdealGas<T>, l: &State<T>, r: &State<T>, est: SpeedEstimate) -> (T, T) {
    let (sl, sr, _, _) = wave_speeds_and_offsets(gas, l, r, est);
    (sl, sr)
}

/// [`wave_speeds`] with the offsets S_L − u_L and S_R − u_R: for the pressure-based speeds
/// −c_L q_L and c_R q_R themselves, which spares HLLC a subtraction on its critical path
/// (its mass fluxes m_K = ρ_K (S_K − u_K)); for the others the differences of the speeds.
#[inline(always)]
pub(crate) fn wave_speeds_and_offsets<T: Real>(
    gas: &IdealGas<T>,
    l: &State<T>,
    r: &State<T>,
    est: SpeedEstimate,
) -> (T, T, T, T) {
    let with_offsets = |(sl, sr): (T, T)| (sl, sr, sl - l.u(), sr - r.u());
    let davis = || with_offsets(davis_speeds(l, r));
    match est {
        SpeedEstimate::Davis => davis(),
        SpeedEstimate::Einfeldt => {
            let (wl, wr) = (l.rho().sqrt(), r.rho().sqrt());
            let w = wl + wr;
            let u = (wl * l.u() + wr * r.u()) / w;
            let du = r.u() - l.u();
            let c2 = (wl * (l.c() * l.c()) + wr * (r.c() * r.c())) / w
                + T::lit(0.5) * gas.g8 * ((wl / w) * (wr / w)) * (du * du);
            let c = c2.max(T::zero()).sqrt();
            with_offsets(((l.u() - l.c()).min(u - c), (r.u() + r.c()).max(u + c)))
        }
        SpeedEstimate::PressureBased => {
            // Toro's adaptive choice (§9.5.1) without its TRRS branch, which cannot change
            // q_K: below p_min both q_K are 1 whatever the estimate.
            let p_pv = pvrs_pressure(l, r);
            // By comparisons (no NaN fix-ups): the pressures are never NaN, and they tie only
            // where they are equal numbers (two zeros are the cold special case).
            let (p_min, p_max) = if l.p() < r.p() { (l.p(), r.p()) } else { (r.p(), l.p()) };
            // p̂ is carried as a fraction n/d (the TSRS pressure is one, with d = a_L + a_R), so
            // that the only division between p̂ and the speeds is the one each speed needs
            // anyway, 1/(G5 ρ_K):
            //
            // c_K q_K = √((max(p̂, p_K) + G6 p_K)/(G5 ρ_K)) = √((max(n, p_K d) + G6 p_K d)/(G5 ρ_K d)),
            //
            // which for p̂ ≤ p_K is √((1 + G6) p_K/(G5 ρ_K)) = √(γ p_K/ρ_K) = c_K (so no branch)
            // and holds for cold states.
            //
            // Whether p_PVRS < p_min is not predictable from problem to problem (a third of the
            // benchmark ensemble), and a mispredicted branch costs more than the square root
            // and the products of TSRS; a select between the estimates is turned back into
            // that branch by the compiler (to skip TSRS). But below p_min any p̂ gives
            // q_L = q_R = 1, so there the TSRS fraction capped at p_min serves as well. Only
            // the weak jumps inside [p_min, p_max] (well under 1 % of the ensemble: a
            // predictable branch) take p_PVRS itself.
            let weak = p_max < T::lit(Anrs::Q_USER) * p_min && p_min <= p_pv && p_pv <= p_max;
            let p0 = tsrs::linearisation_pressure_between(p_pv, p_min, p_max);
            let (n, d) = tsrs_fraction(gas, l, r, p0);
            // The fraction's products (p_K a_K, ρ_K d) reach the cube of the data's range, past
            // f32's largest number for problems the quotient form answers: those take it.
            let in_range = n.is_finite();
            let n = n.max(T::zero());
            let cap = if p_pv < p_min { p_min * d } else { T::infinity() };
            let (n, d) = if weak { (p_pv, T::one()) } else { (n.min(cap), d) };
            // The reciprocal 1/(G5 ρ_K d) is ready before the numerator (it needs d alone), so
            // multiplying by it takes the division off the path to the square root; `max` as a
            // comparison, since n is never NaN (no NaN fix-up on that path either).
            let cq = |s: &State<T>| {
                let pd = s.p() * d;
                let x = if n > pd { n } else { pd };
                ((x + gas.g6 * pd) * (gas.g5 * s.rho() * d).recip()).sqrt()
            };
            let (cq_l, cq_r) = (cq(l), cq(r));
            if !(in_range && cq_l.is_finite() && cq_r.is_finite()) {
                return with_offsets(pressure_based_in_quotients(gas, l, r).unwrap_or_else(|| davis_speeds(l, r)));
            }
            let (sl, sr) = (l.u() - cq_l, r.u() + cq_r);
            if sl < sr { (sl, sr, -cq_l, cq_r) } else { davis() }
        }
    }
}

/// The PVRS pressure (Toro 2009 eq. 9.20), p = ½(p_L + p_R) − ⅛ (u_R − u_L)(ρ_L + ρ_R)(c_L + c_R),
/// with the factor ⅛ (ρ_L + ρ_R)(c_L + c_R) formed from the data alone, off the path from the
/// velocity jump to the speeds.
#[inline(always)]
fn pvrs_pressure<T: Real>(l: &State<T>, r: &State<T>) -> T {
    let z = T::lit(0.125) * ((l.rho() + r.rho()) * (l.c() + r.c()));
    T::lit(0.5) * (l.p() + r.p()) - (r.u() - l.u()) * z
}

/// p* of TSRS (Toro 2009 eq. 9.42), p = (g_L p_L + g_R p_R − Δu)/(g_L + g_R) with g_K = 1/a_K,
/// a_K = √((γ + 1)ρ_K/2 · (p₀ + G6 p_K)), as the fraction n/d with
/// n = max(p_L a_R + p_R a_L − Δu a_L a_R, 0) and d = a_L + a_R > 0 (multiplying numerator and
/// denominator by a_L a_R): no division at all. Every term is a sum or product symmetric in the
/// sides (mirror symmetry bit for bit).
#[inline(always)]
fn tsrs_fraction<T: Real>(gas: &IdealGas<T>, l: &State<T>, r: &State<T>, p0: T) -> (T, T) {
    let a = |s: &State<T>| ((s.rho() * super::star::half_gamma_plus_one(gas)) * (p0 + gas.g6 * s.p())).sqrt();
    let (a_l, a_r) = (a(l), a(r));
    let n = (l.p() * a_r + r.p() * a_l) - (r.u() - l.u()) * (a_l * a_r);
    (n, a_l + a_r)
}

/// Davis's speeds, S_L = min(u_L − c_L, u_R − c_R), S_R = max(u_L + c_L, u_R + c_R) (Davis 1988;
/// Toro 2009 eq. 10.48).
#[inline(always)]
fn davis_speeds<T: Real>(l: &State<T>, r: &State<T>) -> (T, T) {
    ((l.u() - l.c()).min(r.u() - r.c()), (l.u() + l.c()).max(r.u() + r.c()))
}

/// The pressure-based speeds (Toro 2009 §9.5.1, §10.5.2) in the quotient form, whose every
/// intermediate stays within the square root of the data's range: the fallback of the fraction
/// form where its products overflow. `None` where S_L < S_R fails.
#[cold]
#[inline(never)]
fn pressure_based_in_quotients<T: Real>(gas: &IdealGas<T>, l: &State<T>, r: &State<T>) -> Option<(T, T)> {
    let (p_pv, _) = super::pvrs::estimate(l, r);
    let (p_min, p_max) = (l.p().min(r.p()), l.p().max(r.p()));
    let weak = p_pv < p_min || (p_max < T::lit(Anrs::Q_USER) * p_min && p_pv <= p_max);
    let p =
        if weak { p_pv.max(T::zero()) } else { tsrs::estimate(gas, l, r, tsrs::linearisation_pressure(p_pv, l, r)).0 };
    let cq = |s: &State<T>| ((p.max(s.p()) + gas.g6 * s.p()) / (gas.g5 * s.rho())).sqrt();
    let (sl, sr) = (l.u() - cq(l), r.u() + cq(r));
    (sl < sr).then_some((sl, sr))
}

/// The HLL solver (Harten, Lax & van Leer 1983; Toro 2009 §10.3): one intermediate state
/// between the fastest signals S_L and S_R, the integral average of the exact solution over
/// the wave fan,
///
/// U_hll = (S_R U_R − S_L U_L + F_L − F_R)/(S_R − S_L)  (Toro 2009 §10.3),
///
/// with the speeds of [`SpeedEstimate`] (default [`SpeedEstimate::Davis`]). Its star state
/// is the primitive state of U_hll: u* = (ρu)_hll/ρ_hll, p* = (γ − 1)(E_hll − ½(ρu)_hll u*),
/// clamped to p* ≥ 0 (with Einfeldt's speeds it is positive anyway). The flux overrides the
/// default with the HLL flux (Toro 2009 eq. 10.21).
///
/// Guarantees: ρ_hll > 0; p* ≥ 0; exact (to round-off) for identical states; the flux is
/// consistent (F(U, U) = F(U)) and, with Einfeldt's speeds, positivity preserving. HLL
/// smears contacts: u* and p* are averages over the whole fan, so p* ≠ p_L = p_R across an
/// isolated contact in general.
///
/// Representable domain: that of [`super::scale`] (densities, pressures and sound speeds each
/// spanning less than 2^84 ≈ 2e25 in `f32`, 1e204 in `f64`, Mach numbers below 2^63), solved
/// in the problem's own units; beyond it [`RiemannError::NotRepresentable`]; an energy flux ρu³ that overflows in those units is
/// `NotRepresentable` too, an answer that overflows in the caller's units
/// [`RiemannError::Overflow`].
///
/// ```
/// use gdisph_kernel::IdealGas;
/// use gdisph_kernel::riemann::{Hll, RiemannSolver, Side, SpeedEstimate, State};
///
/// let gas = IdealGas::new(1.4_f64).unwrap();
/// let l = State::new(&gas, Side::Left, 1.0, 0.0, 1.0).unwrap();
/// let r = State::new(&gas, Side::Right, 0.125, 0.0, 0.1).unwrap();
/// let hlle = Hll { speeds: SpeedEstimate::Einfeldt };
/// let f = hlle.flux(&gas, &l, &r).unwrap();
/// assert!(f.mass > 0.0);
/// assert!(Hll::default().solve(&gas, &l, &r).unwrap().p > 0.1);
/// ```
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Hll {
    /// The wave-speed estimate.
    pub speeds: SpeedEstimate,
}

impl Default for Hll {
    /// Davis wave speeds.
    fn default() -> Self {
        Self { speeds: SpeedEstimate::Davis }
    }
}

/// E_K = ½ρ_K u_K² + p_K/(γ − 1).
#[inline(always)]
fn energy<T: Real>(gas: &IdealGas<T>, s: &State<T>) -> T {
    Conserved::from_primitive(gas, &s.primitive()).energy
}

impl<T: Real> RiemannSolver<T> for Hll {
    const NAME: &'static str = "hll";

    #[inline]
    fn solve(&self, gas: &IdealGas<T>, left: &State<T>, right: &State<T>) -> Result<StarState<T>, RiemannError> {
        scale::solve(gas, left, right, |l, r| self.star(gas, l, r))
    }

    #[inline]
    fn flux(&self, gas: &IdealGas<T>, left: &State<T>, right: &State<T>) -> Result<Flux<T>, RiemannError> {
        scale::flux(gas, left, right, |l, r| self.intercell_flux(gas, l, r))
    }
}

impl Hll {
    /// The star state in the units of `scale::solve`.
    #[inline(always)]
    fn star<T: Real>(&self, gas: &IdealGas<T>, l: &State<T>, r: &State<T>) -> Result<StarState<T>, RiemannError> {
        if let Some(s) = special_case(gas, l, r) {
            return finish(s);
        }
        let (sl, sr) = wave_speeds(gas, l, r, self.speeds);
        // U_hll (Toro 2009 §10.3) arranged with m_K = ρ_K (S_K − u_K) so that the mirrored
        // problem is computed with exactly mirrored arithmetic.
        let (dl, dr) = (sl - l.u(), sr - r.u());
        let (m_l, m_r) = (l.rho() * dl, r.rho() * dr);
        let ds = sr - sl;
        let rho = (m_r - m_l) / ds;
        let mom = ((m_r * r.u() - m_l * l.u()) - (r.p() - l.p())) / ds;
        let en = ((energy(gas, r) * dr - energy(gas, l) * dl) - (r.u() * r.p() - l.u() * l.p())) / ds;
        let u = mom / rho;
        let p = gas.g8 * (en - T::lit(0.5) * (mom * u));
        from_estimate(gas, l, r, p, u)
    }

    /// The HLL flux in the units of `scale::flux`.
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
        let (sl, sr) = wave_speeds(gas, left, right, self.speeds);
        let zero = T::zero();
        let f = if sl >= zero {
            Flux::euler(gas, &left.primitive())
        } else if sr <= zero {
            Flux::euler(gas, &right.primitive())
        } else {
            // Toro 2009 eq. 10.21.
            let (fl, fr) = (Flux::euler(gas, &left.primitive()), Flux::euler(gas, &right.primitive()));
            let (ul, ur) =
                (Conserved::from_primitive(gas, &left.primitive()), Conserved::from_primitive(gas, &right.primitive()));
            let inv = (sr - sl).recip();
            Flux {
                mass: (sr * fl.mass - sl * fr.mass + sl * sr * (ur.mass - ul.mass)) * inv,
                momentum: (sr * fl.momentum - sl * fr.momentum + sl * sr * (ur.momentum - ul.momentum)) * inv,
                energy: (sr * fl.energy - sl * fr.energy + sl * sr * (ur.energy - ul.energy)) * inv,
            }
        };
        f.checked()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::riemann::Side;

    #[test]
    fn pressure_based_speeds_hold_where_the_fraction_overflows_f32() {
        // p_L a_R ≈ 1e28 · 1e14 is past f32's 3.4e38, though every quotient of the solve is in
        // range: the fraction form must hand over to the quotient form, not answer ±∞.
        let gas64 = IdealGas::new(5.0_f64 / 3.0).unwrap();
        let l64 = State::new(&gas64, Side::Left, 1e-6, 0.0, 1e28).unwrap();
        let r64 = State::new(&gas64, Side::Right, 1.0, 0.0, 1.0).unwrap();
        let gas = IdealGas::new(5.0_f32 / 3.0).unwrap();
        let l = State::new(&gas, Side::Left, 1e-6_f32, 0.0, 1e28).unwrap();
        let r = State::new(&gas, Side::Right, 1.0_f32, 0.0, 1.0).unwrap();
        let (n, _) = tsrs_fraction(&gas, &l, &r, 0.5e28);
        assert!(!n.is_finite(), "the case no longer overflows the fraction ({n}); pick a larger p_L");
        let (sl, sr) = wave_speeds(&gas, &l, &r, SpeedEstimate::PressureBased);
        let (sl64, sr64) = wave_speeds(&gas64, &l64, &r64, SpeedEstimate::PressureBased);
        for (a, b) in [(sl as f64, sl64), (sr as f64, sr64)] {
            assert!(((a - b) / b).abs() < 1e-5, "{a} against {b}");
        }
    }
}

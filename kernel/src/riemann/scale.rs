//! Solving in the problem's own units: the one place every solver goes through, so that `f32`
//! answers are as trustworthy as `f64` ones (docs/equations.md §3.7).
//!
//! # Why
//!
//! The Euler equations have no scale of their own: ρ → aρ, p → bp, u → √(b/a)·u maps a
//! solution to a solution (p* → b p*, u* → √(b/a) u*, ρ* → aρ*). The float type does have
//! one: a problem posed at ρ = 7e25, p = 2e-21 has c² = γp/ρ ≈ 6e-47, below the smallest
//! `f32`, and every solver answers p* = 0 for two identical such states. So every solver
//! solves the problem in units taken from the problem itself, where its numbers are of
//! order 1, and multiplies the answer back.
//!
//! # The units
//!
//! ρ₀ = 2^a, p₀ = 2^b, v₀ = √(p₀/ρ₀) = 2^((b − a)/2), with a the mean of the binary exponents
//! of the non-zero densities, b that of the non-zero pressures (of ρ₀·max|u_K|² for two cold
//! states), lowered by one if b − a is odd. Because they are powers of two, dividing by them
//! and multiplying back is exact (unless a result leaves the range), and:
//!
//! - the scaled problem of the mirrored problem is the mirror of the scaled problem (the units
//!   are symmetric in the two states), so mirror symmetry stays bit for bit;
//! - a Galilean shift u → u + w is the shift w/v₀ of the scaled problem (the units do not
//!   depend on the velocities);
//! - the problem scaled by ρ × 4^i, p × 4^j has the very same scaled problem, so its answer is
//!   exactly b p*, √(b/a) u*.
//!
//! In these units each non-zero density is within a factor 2√(ρ_max/ρ_min) of 1, each
//! non-zero pressure within 4√(p_max/p_min), and the sound speeds c'_K = c_K/v₀ are
//! recomputed from the scaled ρ'_K, p'_K, so that a sound speed which underflowed in the
//! caller's units (c² = γp/ρ below the smallest normal number) is recovered.
//!
//! # The representable domain
//!
//! The solvers' intermediate quantities are products of at most three factors of the size of
//! the data: ρ_K, p_K, c_K, u_K and their inverses, a velocity counting once (ρu² in the HLL
//! energy, ρ̄ c̄ Δu in PVRS, Toro 2009 eq. 9.20; the shock branch √A_K (p − p_K)/√(p + B_K) of
//! the pressure function at p ~ ρΔu², Toro 2009 eqs. 4.6–4.7; c_K/p_K^{G1} in TRRS, eq. 9.36;
//! g_K = √(A_K/(p₀ + B_K)) in TSRS, eq. 9.42; ρ_K (S_K − u_K)(S* − u_K) in HLLC, §10.4). So a
//! problem is solved when, in its units,
//!
//! - every non-zero ρ'_K and p'_K lies within [2^−K, 2^K],
//! - every c'_K within [2^−K, 2^K] (c'_K² within [2^−2K, 2^2K], still normal numbers),
//! - every |u'_K| is at most 2^(3K/2) (a velocity enters squared at most, with a density),
//!
//! with K = ⌊(MAX_EXP − 2)/3⌋ ([`domain_exp`]: 42 in `f32`, 340 in `f64`): products of three
//! such factors stay inside the normal range 2^±126 (2^±1022). That is roughly ρ_max/ρ_min
//! and p_max/p_min below 2^84 ≈ 2e25 in `f32` (1e204 in `f64`), c_max/c_min below about the
//! same, and Mach numbers below 2^63 ≈ 9e18. Outside it every solver returns
//! [`RiemannError::NotRepresentable`] naming the quantity out of range (so does a solve that
//! overflows in these units: the problem, not the answer, is then beyond the type), never a
//! silently wrong number; an answer that overflows only when multiplied back is
//! [`RiemannError::Overflow`].
//!
//! An answer far from the data can still lose digits in these units: p* many decades below
//! p_min next to a vacuum, below the smallest normal number in these units where the caller's units
//! (p₀ > 1) would hold it. The problem is then solved once more with the pressure unit
//! lowered towards p* (as long as the data stay in the domain). The star densities and sound
//! speeds behind a rarefaction are taken from y = (p*/p_K)^{G1}, which keeps its digits where
//! p* has none (`side_wave`).
//!
//! # The fast path
//!
//! Where the caller's own units are already safe — every non-zero ρ_K, p_K and every |u_K|
//! within [2^−S, 2^S], S = ⌊K/2⌋ − 2 ([`native_exp`]: 2^±19 ≈ 5e5 in `f32`, 2^±168 in
//! `f64`), which puts the data and c_K² = γp_K/ρ_K (γ ≤ 16) inside the domain — the solver
//! runs on the caller's states unchanged: six comparisons, no scaling, the same bits as
//! without this module. The SPH pair loops and the benchmark ensemble (ρ, p in [1e-3, 1e3])
//! take it.

use super::{RiemannError, StarState, State, Unrepresentable, WaveSpeeds};
use crate::{IdealGas, Real};
use num_traits::Float;

/// K = ⌊(MAX_EXP − 2)/3⌋: the scaled data must lie within [2^−K, 2^K] (42 in `f32`, 340 in
/// `f64`), so that products of three of them stay within the normal range.
pub const fn domain_exp<T: Real>() -> i32 {
    (T::MAX_EXP - 2) / 3
}

/// S = ⌊K/2⌋ − 2: data within [2^−S, 2^S] are solved unscaled (19 in `f32`, 168 in `f64`).
///
/// ```
/// use gdisph_kernel::riemann::scale::{domain_exp, native_exp};
/// assert_eq!((domain_exp::<f32>(), native_exp::<f32>()), (42, 19));
/// assert_eq!((domain_exp::<f64>(), native_exp::<f64>()), (340, 168));
/// ```
pub const fn native_exp<T: Real>() -> i32 {
    domain_exp::<T>() / 2 - 2
}

/// 2^k exactly, for |k| ≤ 1022, as `f64` (built from its bits: no power evaluated).
const fn pow2_f64(k: i32) -> f64 {
    f64::from_bits(((1023 + k) as u64) << 52)
}

/// 2^k in `T` (|k| within `T`'s normal range).
#[inline(always)]
fn pow2<T: Real>(k: i32) -> T {
    T::lit(pow2_f64(k))
}

/// ⌊log₂ x⌋ for finite x > 0, subnormals included, exactly.
#[inline]
fn exponent<T: Real>(x: T) -> i32 {
    let (m, e, _) = x.integer_decode();
    i32::from(e) + 63 - m.leading_zeros() as i32
}

/// a·(b/d)^e for a, b, d > 0, without forming b/d or (b/d)^e where they leave `T`'s range
/// while the product does not (ρ_K (p*/p_K)^{1/γ} for a dense state and a p* hundreds of
/// binades below p_K): the binary logarithm of the product is summed in `f64` and 2^that
/// built in exact steps, so a subnormal product keeps the digits it can hold. The relative
/// error is that of the logarithm, (|log₂ a| + |e|·|log₂ b − log₂ d|) times `f64`'s ε (≈ 2e-13
/// at worst in `f64`, far below ε in `f32`). Cold: only where a direct product has underflowed.
#[cold]
pub(crate) fn mul_pow<T: Real>(a: T, b: T, d: T, e: T) -> T {
    if !(a > T::zero() && b > T::zero() && d > T::zero()) {
        return T::zero();
    }
    let log2 = |x: T| Float::log2(x.as_f64());
    let l = log2(a) + e.as_f64() * (log2(b) - log2(d));
    let max = f64::from(T::MAX_EXP);
    // Below the smallest subnormal (2^(3 − MAX_EXP − digits) > 2^(−2·MAX_EXP)) or above the
    // largest number: 0 or ∞, as the direct product would give.
    if l.is_nan() || l <= -2.0 * max {
        return T::zero();
    }
    if l >= max {
        return T::infinity();
    }
    let n = Float::floor(l);
    let m = T::lit(Float::exp2(l - n));
    // 2^n in steps that are each normal numbers of T: exact until the last rounding.
    let (step, mut k, mut x) = (T::MAX_EXP - 2, n as i32, m);
    while k < -step {
        x *= pow2::<T>(-step);
        k += step;
    }
    x * pow2::<T>(k)
}

/// ⌊(a + b)/2⌋.
#[inline]
fn mean(a: i32, b: i32) -> i32 {
    (a + b).div_euclid(2)
}

/// Whether every non-zero density and pressure and every velocity of the two states lies
/// within [2^−S, 2^S] ([`native_exp`]): then the caller's units are safe as they are.
#[inline(always)]
pub(crate) fn native<T: Real>(l: &State<T>, r: &State<T>) -> bool {
    let hi = pow2::<T>(native_exp::<T>());
    let lo = pow2::<T>(-native_exp::<T>());
    // The common case first, every density and pressure non-zero: the smallest of them and
    // the largest of them and of the speeds against the bounds, two comparisons and one
    // predictable branch (`min`/`max` as comparisons: the data are never NaN). A zero (a
    // vacuum or a cold state) is rare, and testing for it on every solve costs a branch per
    // quantity.
    let min = |a: T, b: T| if a < b { a } else { b };
    let max = |a: T, b: T| if a > b { a } else { b };
    let smallest = min(min(l.rho(), r.rho()), min(l.p(), r.p()));
    let largest = max(max(max(l.rho(), r.rho()), max(l.p(), r.p())), max(l.u().abs(), r.u().abs()));
    if smallest >= lo && largest <= hi {
        return true;
    }
    let zero = T::zero();
    let ok = |x: T| x == zero || (x >= lo && x <= hi);
    ok(l.rho()) & ok(r.rho()) & ok(l.p()) & ok(r.p()) & (l.u().abs() <= hi) & (r.u().abs() <= hi)
}

/// The problem's units ρ₀ = 2^a, p₀ = 2^b, v₀ = 2^((b − a)/2) (module documentation).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Units {
    /// a.
    pub density: i32,
    /// b.
    pub pressure: i32,
}

impl Units {
    /// The units of the problem (`l`, `r`), or `None` for two vacuum states (nothing to
    /// scale).
    pub fn of<T: Real>(l: &State<T>, r: &State<T>) -> Option<Self> {
        let zero = T::zero();
        let ex = |a: T, b: T| match (a > zero, b > zero) {
            (true, true) => Some(mean(exponent(a), exponent(b))),
            (true, false) => Some(exponent(a)),
            (false, true) => Some(exponent(b)),
            (false, false) => None,
        };
        let a = ex(l.rho(), r.rho())?;
        let b = ex(l.p(), r.p()).unwrap_or_else(|| {
            // Two cold states: the dynamic pressure ρ₀ max|u_K|² sets the scale.
            let u = l.u().abs().max(r.u().abs());
            if u > zero { a + 2 * exponent(u) } else { a }
        });
        Some(Self::new::<T>(a, b))
    }

    /// The units 2^a, 2^b, clamped to `T`'s range and with b − a made even.
    pub fn new<T: Real>(a: i32, b: i32) -> Self {
        // The units and their inverses must be normal numbers of T.
        let m = T::MAX_EXP - 4;
        let a = a.clamp(-m, m);
        let b = b.clamp(-m, m);
        let b = if (b - a) % 2 != 0 { b - 1 } else { b };
        Self { density: a, pressure: b }
    }

    /// The velocity exponent (b − a)/2.
    #[inline]
    fn velocity(self) -> i32 {
        (self.pressure - self.density) / 2
    }

    /// The state `s` in these units, with its sound speed recomputed there; an error if it
    /// leaves the representable domain (module documentation).
    pub fn state<T: Real>(self, gas: &IdealGas<T>, s: &State<T>) -> Result<State<T>, RiemannError> {
        let k = domain_exp::<T>();
        let (hi, lo) = (pow2::<T>(k), pow2::<T>(-k));
        let zero = T::zero();
        let inside = |x: T| x == zero || (x >= lo && x <= hi);
        let rho = s.rho() * pow2::<T>(-self.density);
        let p = s.p() * pow2::<T>(-self.pressure);
        let u = s.u() * pow2::<T>(-self.velocity());
        if !inside(rho) {
            return Err(RiemannError::NotRepresentable(Unrepresentable::DensityRatio));
        }
        if !inside(p) {
            return Err(RiemannError::NotRepresentable(Unrepresentable::PressureRatio));
        }
        // A velocity enters the solvers squared (ρu², ρ(S − u)(S* − u)) or times a density and
        // a sound speed (PVRS), so it may reach 2^(3K/2); an overflow beyond is caught anyway
        // (a non-finite answer in these units is NotRepresentable).
        if u.abs() > pow2::<T>(3 * k / 2) {
            return Err(RiemannError::NotRepresentable(Unrepresentable::Velocity));
        }
        let c = if rho > zero && p > zero {
            // c' is a velocity (it enters as c', c'ρ', c'/p'^{G1}): c'² within [2^−2K, 2^2K],
            // which is still normal, so c' has all its digits.
            let c2 = gas.gamma() * p / rho;
            if !(c2 >= pow2::<T>(-2 * k) && c2 <= pow2::<T>(2 * k)) {
                return Err(RiemannError::NotRepresentable(Unrepresentable::SoundSpeed));
            }
            c2.sqrt()
        } else {
            zero
        };
        Ok(State::from_validated(rho, u, p, c))
    }

    /// The star state `s`, found in these units, in the caller's.
    pub fn star<T: Real>(self, s: StarState<T>) -> StarState<T> {
        let (rho, p, v) = (pow2::<T>(self.density), pow2::<T>(self.pressure), pow2::<T>(self.velocity()));
        let speeds = |w: WaveSpeeds<T>| WaveSpeeds { head: w.head * v, tail: w.tail * v };
        StarState {
            p: s.p * p,
            u: s.u * v,
            rho_left: s.rho_left * rho,
            rho_right: s.rho_right * rho,
            left_speeds: speeds(s.left_speeds),
            right_speeds: speeds(s.right_speeds),
            ..s
        }
    }

    /// (p*, u*), found in these units, in the caller's.
    pub fn pressure_velocity<T: Real>(self, (p, u): (T, T)) -> (T, T) {
        (p * pow2::<T>(self.pressure), u * pow2::<T>(self.velocity()))
    }

    /// A flux (ρu, ρu² + p, u(E + p)), found in these units, in the caller's: × ρ₀v₀, p₀, p₀v₀.
    pub fn flux<T: Real>(self, f: super::Flux<T>) -> super::Flux<T> {
        let (p, v) = (pow2::<T>(self.pressure), pow2::<T>(self.velocity()));
        super::Flux {
            mass: f.mass * pow2::<T>(self.density + self.velocity()),
            momentum: f.momentum * p,
            energy: f.energy * (p * v),
        }
    }
}

/// Whether a scaled answer p*' is so far below the smallest normal number that it has lost
/// digits which the caller's units could hold (p₀ > 1 lifts it): then it is worth solving
/// again with the pressure unit lowered.
#[inline]
fn lost_digits<T: Real>(units: Units, p: T) -> Option<Units> {
    if p > T::zero() && p < T::min_positive_value() && units.pressure > 0 {
        // Lower p₀ by as many binades as p*' is below 2^−K/2 (and at most as p₀ is above 1),
        // keeping the data in the domain (checked again by `state`).
        let target = -domain_exp::<T>() / 2;
        let shift = (target - exponent(p)).min(units.pressure);
        Some(Units::new::<T>(units.density, units.pressure - shift))
    } else {
        None
    }
}

/// `solve(l, r)` in the problem's units (module documentation): directly when the caller's
/// units are safe, else on the scaled states, with the answer multiplied back; an answer out
/// of range there is [`RiemannError::Overflow`], a problem outside the domain
/// [`RiemannError::NotRepresentable`].
#[inline(always)]
pub(crate) fn solve<T, F>(gas: &IdealGas<T>, l: &State<T>, r: &State<T>, solve: F) -> Result<StarState<T>, RiemannError>
where
    T: Real,
    F: Fn(&State<T>, &State<T>) -> Result<StarState<T>, RiemannError>,
{
    if native(l, r) { solve(l, r) } else { solve_scaled(gas, l, r, solve) }
}

#[inline(never)]
fn solve_scaled<T, F>(gas: &IdealGas<T>, l: &State<T>, r: &State<T>, solve: F) -> Result<StarState<T>, RiemannError>
where
    T: Real,
    F: Fn(&State<T>, &State<T>) -> Result<StarState<T>, RiemannError>,
{
    let Some(units) = Units::of(l, r) else { return solve(l, r) };
    let scaled = in_units(gas, l, r, units, &solve)?;
    if let Some(lower) = lost_digits(units, scaled.2.p)
        && let Ok(t) = in_units(gas, l, r, lower, &solve)
    {
        return super::star::finish(back(gas, l, r, lower, t));
    }
    super::star::finish(back(gas, l, r, units, scaled))
}

/// The answer `(l', r', s')` found in `units`, in the caller's units.
///
/// Behind a rarefaction ρ*_K = ρ_K (p*/p_K)^{1/γ}: in the scaled units both factors can be
/// tiny (ρ'_K = ρ_K/ρ₀ for the lighter side of a 10¹⁸⁵ density jump, the ratio for a p*
/// 10²⁶⁰ below p_K) and their product underflow, where the caller's ρ_K times the same ratio
/// is a normal number. There ρ*_K is formed again as the caller's ρ_K times the ratio, taken
/// in the scaled units (where it is scale-free and keeps its digits).
fn back<T: Real>(gas: &IdealGas<T>, l: &State<T>, r: &State<T>, units: Units, (sl, sr, s): Scaled<T>) -> StarState<T> {
    let mut out = units.star(s);
    let tiny = |rho: T| rho < T::min_positive_value();
    // ρ_K times the ratio (p*/p_K)^{1/γ} = ρ*'_K/ρ'_K, the ratio taken in the scaled units as
    // `side_wave` takes it (from a unit density), or, where the ratio itself is below the
    // range, as ρ_K (p*/p_K)^{1/γ} by logarithms.
    let again = |caller: T, outer: &State<T>, sign: T| {
        let unit = State::from_validated(T::one(), outer.u(), outer.p(), outer.c());
        let ratio = super::star::side_wave(gas, &unit, s.p, s.u, sign, None).0;
        if tiny(ratio) { mul_pow(caller, s.p, outer.p(), gas.gamma().recip()) } else { caller * ratio }
    };
    if out.p > T::zero() {
        if s.left_wave == super::Wave::Rarefaction && tiny(out.rho_left) {
            out.rho_left = again(l.rho(), &sl, super::star::left_sign());
        }
        if s.right_wave == super::Wave::Rarefaction && tiny(out.rho_right) {
            out.rho_right = again(r.rho(), &sr, super::star::right_sign());
        }
    }
    out
}

/// Two states and their star state, in the problem's units.
type Scaled<T> = (State<T>, State<T>, StarState<T>);

/// The scaled states and their answer in `units` (not yet multiplied back).
#[inline(always)]
fn in_units<T, F>(
    gas: &IdealGas<T>,
    l: &State<T>,
    r: &State<T>,
    units: Units,
    solve: &F,
) -> Result<Scaled<T>, RiemannError>
where
    T: Real,
    F: Fn(&State<T>, &State<T>) -> Result<StarState<T>, RiemannError>,
{
    let (sl, sr) = (units.state(gas, l)?, units.state(gas, r)?);
    let s = solve(&sl, &sr).map_err(the_problems)?;
    Ok((sl, sr, s))
}

/// In the problem's units an overflow is the problem's, not the answer's (which is checked
/// again in the caller's units): [`Unrepresentable::StarRegion`].
fn the_problems(e: RiemannError) -> RiemannError {
    match e {
        RiemannError::Overflow { side: None } => RiemannError::NotRepresentable(Unrepresentable::StarRegion),
        e => e,
    }
}

/// [`solve`] for (p*, u*) alone (the `pressure_velocity` fast path of the closed-form
/// solvers).
#[inline(always)]
pub(crate) fn pressure_velocity<T, F>(
    gas: &IdealGas<T>,
    l: &State<T>,
    r: &State<T>,
    solve: F,
) -> Result<(T, T), RiemannError>
where
    T: Real,
    F: Fn(&State<T>, &State<T>) -> Result<(T, T), RiemannError>,
{
    if native(l, r) { solve(l, r) } else { pressure_velocity_scaled(gas, l, r, solve) }
}

#[inline(never)]
fn pressure_velocity_scaled<T, F>(
    gas: &IdealGas<T>,
    l: &State<T>,
    r: &State<T>,
    solve: F,
) -> Result<(T, T), RiemannError>
where
    T: Real,
    F: Fn(&State<T>, &State<T>) -> Result<(T, T), RiemannError>,
{
    let Some(units) = Units::of(l, r) else { return solve(l, r) };
    let (sl, sr) = (units.state(gas, l)?, units.state(gas, r)?);
    let pu = solve(&sl, &sr).map_err(the_problems)?;
    let (p, u) = units.pressure_velocity(pu);
    if p.is_finite() && u.is_finite() { Ok((p, u)) } else { Err(RiemannError::Overflow { side: None }) }
}

/// [`solve`] for an intermediate flux (HLL, HLLC).
#[inline(always)]
pub(crate) fn flux<T, F>(gas: &IdealGas<T>, l: &State<T>, r: &State<T>, flux: F) -> Result<super::Flux<T>, RiemannError>
where
    T: Real,
    F: Fn(&State<T>, &State<T>) -> Result<super::Flux<T>, RiemannError>,
{
    if native(l, r) {
        return flux(l, r);
    }
    let Some(units) = Units::of(l, r) else { return flux(l, r) };
    let (sl, sr) = (units.state(gas, l)?, units.state(gas, r)?);
    units.flux(flux(&sl, &sr).map_err(the_problems)?).checked()
}

//! What every solver shares: the special cases solved exactly in closed form (a vacuum state,
//! vacuum generation, two cold states meeting; Toro 2009 §4.6), the completion of (p*, u*)
//! into a [`StarState`] with the exact wave relations (Toro 2009 §4.4), and the final check
//! that the answer is finite.
//!
//! Everything here is written so that the mirror image of a problem (left ↔ right, u → −u)
//! is computed with exactly mirrored arithmetic: commutative sums (`a + b` is `b + a` in IEEE
//! arithmetic), differences whose negation is exact, and one per-side function evaluated with
//! a sign for the side.

use super::{RiemannError, StarState, State, Wave, WaveSpeeds};
use crate::{IdealGas, Real};

/// x^e, as a call the optimiser cannot hoist out of the branch it is in.
///
/// `powf` lowers to an LLVM intrinsic that the optimiser considers cheap and speculates: a
/// power on a rarely taken branch (a fallback, a lazily cached value) would otherwise be
/// evaluated on every call. It costs ~40 ns here, more than the rest of a weak-wave solve.
#[inline(never)]
pub(crate) fn pow<T: Real>(x: T, e: T) -> T {
    x.powf(e)
}

/// x^k by repeated squaring, inlined (k ≤ 16 here: at most four squarings).
#[inline(always)]
pub(crate) fn powi_small<T: Real>(x: T, mut k: u32) -> T {
    let (mut base, mut acc) = (x, T::one());
    while k > 0 {
        if k & 1 == 1 {
            acc *= base;
        }
        k >>= 1;
        if k > 0 {
            base *= base;
        }
    }
    acc
}

/// −1 for the left side, +1 for the right: the direction a wave of that side travels into its
/// outer state.
#[inline(always)]
pub(crate) fn left_sign<T: Real>() -> T {
    -T::one()
}

/// See [`left_sign`].
#[inline(always)]
pub(crate) fn right_sign<T: Real>() -> T {
    T::one()
}

/// (γ + 1)/2 = 1/G5, the factor in the shock mass flux.
#[inline(always)]
pub(crate) fn half_gamma_plus_one<T: Real>(gas: &IdealGas<T>) -> T {
    T::lit(0.5) * (gas.gamma() + T::one())
}

/// The special cases every solver answers exactly, in closed form, before its own formula:
///
/// - a vacuum state on either side (Toro 2009 §4.6, "left/right state vacuum"): p* = 0, the
///   other side expands to vacuum with its front at u_K ∓ 2c_K/(γ − 1);
/// - vacuum generation, u_R − u_L > 2(c_L + c_R)/(γ − 1) (Toro 2009 §4.6; the
///   pressure-positivity condition of §4.3.1 violated): two rarefactions to vacuum;
/// - the critical case u_R − u_L = 2(c_L + c_R)/(γ − 1): the pressure function vanishes at
///   p = 0, so p* = 0 with the two rarefaction tails touching;
/// - two cold states (p_L = p_R = 0, ρ > 0) that approach: two shocks, with
///   √p* = (u_L − u_R)/(√A_L + √A_R) exactly (Toro 2009 eq. 4.6 with B_K = 0).
///
/// Returns `None` when none applies; the solver then sees ρ_L, ρ_R > 0, max(p_L, p_R) > 0
/// (so c_L + c_R > 0) and u_R − u_L < 2(c_L + c_R)/(γ − 1), i.e. p* > 0.
#[inline(always)]
pub(crate) fn special_case<T: Real>(gas: &IdealGas<T>, l: &State<T>, r: &State<T>) -> Option<StarState<T>> {
    // One predictable test inline (non-short-circuit `|`), the cases themselves out of line:
    // their completions would otherwise be inlined into every solver's hot path, where they
    // cost registers and spills on every solve.
    let zero = T::zero();
    let du = r.u() - l.u();
    let critical = gas.g4 * (l.c() + r.c());
    // A vacuum is a zero density, and two cold states are a zero sum of pressures (ρ, p ≥ 0).
    let rho_min = if l.rho() < r.rho() { l.rho() } else { r.rho() };
    let special = (rho_min == zero) | (l.p() + r.p() == zero) | (du >= critical);
    if special { special_case_cold(gas, l, r) } else { None }
}

/// [`special_case`] once one of its conditions holds.
#[cold]
#[inline(never)]
fn special_case_cold<T: Real>(gas: &IdealGas<T>, l: &State<T>, r: &State<T>) -> Option<StarState<T>> {
    let zero = T::zero();
    if l.is_vacuum() || r.is_vacuum() {
        return Some(vacuum_state(gas, l, r));
    }
    let du = r.u() - l.u();
    let critical = gas.g4 * (l.c() + r.c());
    if du >= critical {
        if du > critical {
            return Some(vacuum_generation(gas, l, r));
        }
        // f(0) = 0 exactly: p* = 0 and, by Toro 2009 eq. 4.9, u* = ½(u_L + u_R) + ½ G4 (c_L − c_R).
        let u = T::lit(0.5) * (l.u() + r.u()) + T::lit(0.5) * (gas.g4 * (l.c() - r.c()));
        return Some(complete(gas, l, r, zero, u, 0));
    }
    if l.p() == zero && r.p() == zero {
        // Two cold gases approaching (du < 0 here, since du ≥ 0 = critical was handled).
        let sa_l = (gas.g5 / l.rho()).sqrt();
        let sa_r = (gas.g5 / r.rho()).sqrt();
        let sqrt_p = -du / (sa_l + sa_r);
        let p = sqrt_p * sqrt_p;
        let u = T::lit(0.5) * (l.u() + r.u()) + T::lit(0.5) * (sqrt_p * sa_r - sqrt_p * sa_l);
        return Some(complete(gas, l, r, p, u, 0));
    }
    None
}

/// A vacuum on one or both sides (Toro 2009 §4.6).
#[cold]
fn vacuum_state<T: Real>(gas: &IdealGas<T>, l: &State<T>, r: &State<T>) -> StarState<T> {
    let zero = T::zero();
    let half = T::lit(0.5);
    let (u, left_wave, right_wave, left_speeds, right_speeds) = match (l.is_vacuum(), r.is_vacuum()) {
        (true, true) => {
            let u = half * (l.u() + r.u());
            let s = WaveSpeeds { head: u, tail: u };
            (u, Wave::Vacuum, Wave::Vacuum, s, s)
        }
        (true, false) => {
            // The right state expands into the vacuum on its left: front at u_R − G4 c_R.
            let front = r.u() - gas.g4 * r.c();
            let vac = WaveSpeeds { head: front, tail: front };
            (front, Wave::Vacuum, Wave::Rarefaction, vac, WaveSpeeds { head: r.u() + r.c(), tail: front })
        }
        (false, _) => {
            let front = l.u() + gas.g4 * l.c();
            let vac = WaveSpeeds { head: front, tail: front };
            (front, Wave::Rarefaction, Wave::Vacuum, WaveSpeeds { head: l.u() - l.c(), tail: front }, vac)
        }
    };
    StarState {
        p: zero,
        u,
        rho_left: zero,
        rho_right: zero,
        left_wave,
        right_wave,
        left_speeds,
        right_speeds,
        iterations: 0,
    }
}

/// Two rarefactions to a vacuum generated between them (Toro 2009 §4.6): fronts at
/// u_L + G4 c_L and u_R − G4 c_R; u* is reported as their midpoint.
#[cold]
fn vacuum_generation<T: Real>(gas: &IdealGas<T>, l: &State<T>, r: &State<T>) -> StarState<T> {
    let zero = T::zero();
    let front_l = l.u() + gas.g4 * l.c();
    let front_r = r.u() - gas.g4 * r.c();
    StarState {
        p: zero,
        u: T::lit(0.5) * (front_l + front_r),
        rho_left: zero,
        rho_right: zero,
        left_wave: Wave::Rarefaction,
        right_wave: Wave::Rarefaction,
        left_speeds: WaveSpeeds { head: l.u() - l.c(), tail: front_l },
        right_speeds: WaveSpeeds { head: r.u() + r.c(), tail: front_r },
        iterations: 0,
    }
}

/// The density behind, the type and the speeds of the wave on one side, from p* and u*
/// (Toro 2009 §4.4):
///
/// - p* > p_K, a shock: the Rankine–Hugoniot density ρ*_K = ρ_K (p* + G6 p_K)/(G6 p* + p_K)
///   and the shock speed u_K ∓ √((p* + G6 p_K)/(G5 ρ_K)) (= u_K ∓ c_K √(G2 p*/p_K + G1),
///   written without dividing by p_K so that it holds for a cold state);
/// - p* ≤ p_K, a rarefaction: the isentropic density ρ*_K = ρ_K (p*/p_K)^{1/γ}, c*_K =
///   c_K (p*/p_K)^{G1}, head u_K ∓ c_K and tail u* ∓ c*_K.
///
/// `sign` is −1 on the left and +1 on the right. `y` is (p*/p_K)^{G1} when the caller already
/// has it (the exact solver's last iteration), saving the power.
#[inline(always)]
pub(crate) fn side_wave<T: Real>(
    gas: &IdealGas<T>,
    s: &State<T>,
    p: T,
    u: T,
    sign: T,
    y: Option<T>,
) -> (T, Wave, WaveSpeeds<T>) {
    let zero = T::zero();
    if p > s.p() {
        // (p* + G6 p_K)/(G6 p* + p_K) as (1 + G6 x)/(G6 + x), x = p_K/p* ∈ [0, 1): no
        // underflow for a subnormal p*.
        let x = s.p() / p;
        let rho = s.rho() * ((T::one() + gas.g6 * x) / (gas.g6 + x));
        let speed = s.u() + sign * ((p + gas.g6 * s.p()) / (gas.g5 * s.rho())).sqrt();
        (rho, Wave::Shock, WaveSpeeds { head: speed, tail: speed })
    } else {
        let head = s.u() + sign * s.c();
        let (rho, c) = if p == s.p() {
            (s.rho(), s.c())
        } else if p > zero {
            let x = p / s.p();
            let y = match y {
                Some(y) => y,
                // (p*/p_K)^{G1} without forming a ratio below the normal range, where it has
                // lost its digits (or underflowed to 0 while p* has not).
                None if x < T::min_positive_value() => pow(p, gas.g1) / pow(s.p(), gas.g1),
                None => pow(x, gas.g1),
            };
            // (p*/p_K)^{1/γ} = x / y², since 1/γ = 1 − 2 G1; where x is below the smallest
            // normal number it has lost digits (to 0 for p*/p_K below the smallest
            // subnormal, with ρ*_K far above it: ρ*_K/ρ_K = x^{1/γ}), and
            // (p*/p_K)^{1/γ} = y^{G4} instead (1/γ = G1·G4), from y, which keeps them.
            let rho = if x >= T::min_positive_value() {
                let yy = y * y;
                if yy > zero { s.rho() * (x / yy) } else { zero }
            } else {
                let rho = s.rho() * pow(y, gas.g4);
                // y^{G4} below the range with ρ_K large enough to lift it back (γ → 1, G4 →
                // ∞): the product by logarithms.
                if rho < T::min_positive_value() { super::scale::mul_pow(s.rho(), y, T::one(), gas.g4) } else { rho }
            };
            (rho, s.c() * y)
        } else {
            (zero, zero)
        };
        (rho, Wave::Rarefaction, WaveSpeeds { head, tail: u + sign * c })
    }
}

/// The star state of (p*, u*) completed with the exact wave relations of both sides.
#[inline(always)]
pub(crate) fn complete<T: Real>(
    gas: &IdealGas<T>,
    l: &State<T>,
    r: &State<T>,
    p: T,
    u: T,
    iterations: u32,
) -> StarState<T> {
    complete_with(gas, l, r, p, u, iterations, None, None)
}

/// [`complete`] with the rarefaction powers (p*/p_K)^{G1} when the caller has them.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(crate) fn complete_with<T: Real>(
    gas: &IdealGas<T>,
    l: &State<T>,
    r: &State<T>,
    p: T,
    u: T,
    iterations: u32,
    y_left: Option<T>,
    y_right: Option<T>,
) -> StarState<T> {
    let (rho_left, left_wave, left_speeds) = side_wave(gas, l, p, u, left_sign(), y_left);
    let (rho_right, right_wave, right_speeds) = side_wave(gas, r, p, u, right_sign(), y_right);
    StarState { p, u, rho_left, rho_right, left_wave, right_wave, left_speeds, right_speeds, iterations }
}

/// The star state if every number in it is finite, else [`RiemannError::Overflow`].
#[inline(always)]
pub(crate) fn finish<T: Real>(s: StarState<T>) -> Result<StarState<T>, RiemannError> {
    let finite = s.p.is_finite()
        & s.u.is_finite()
        & s.rho_left.is_finite()
        & s.rho_right.is_finite()
        & s.left_speeds.head.is_finite()
        & s.left_speeds.tail.is_finite()
        & s.right_speeds.head.is_finite()
        & s.right_speeds.tail.is_finite();
    if finite { Ok(s) } else { Err(RiemannError::Overflow { side: None }) }
}

/// The result of a closed-form solver's formula, (p*, u*), checked, clamped to p* ≥ 0 and
/// completed; non-finite values give [`RiemannError::Overflow`].
#[inline(always)]
pub(crate) fn from_estimate<T: Real>(
    gas: &IdealGas<T>,
    l: &State<T>,
    r: &State<T>,
    p: T,
    u: T,
) -> Result<StarState<T>, RiemannError> {
    if !(p.is_finite() && u.is_finite()) {
        return Err(RiemannError::Overflow { side: None });
    }
    finish(complete(gas, l, r, p.max(T::zero()), u, 0))
}

/// (p*, u*) of a closed-form solver's formula, checked and clamped to p* ≥ 0, without the
/// star densities (the `pressure_velocity` fast path; same numbers as [`from_estimate`]).
#[inline(always)]
pub(crate) fn pressure_velocity_from_estimate<T: Real>(p: T, u: T) -> Result<(T, T), RiemannError> {
    if p.is_finite() && u.is_finite() { Ok((p.max(T::zero()), u)) } else { Err(RiemannError::Overflow { side: None }) }
}

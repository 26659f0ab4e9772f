//! The exact Riemann solver (Toro 2009, ch. 4).

use super::star::{complete, complete_with, finish, half_gamma_plus_one, pow, powi_small, special_case};
use super::{Anrs, RiemannError, RiemannSolver, StarState, State, pvrs, scale, trrs, tsrs};
use crate::{IdealGas, Real};

/// The exact solver: p* is the root of Toro's pressure function (Toro 2009 §4.2, eqs.
/// 4.5–4.8)
///
/// f(p) = f_L(p) + f_R(p) + (u_R − u_L),
///
/// f_K(p) = (p − p_K) √(A_K/(p + B_K))            for p > p_K (shock),
/// f_K(p) = 2c_K/(γ − 1) · ((p/p_K)^{G1} − 1)       for p ≤ p_K (rarefaction),
///
/// A_K = 2/((γ + 1)ρ_K), B_K = (γ − 1)/(γ + 1)·p_K, G1 = (γ − 1)/(2γ), and
/// u* = ½(u_L + u_R) + ½[f_R(p*) − f_L(p*)] (Toro 2009 eq. 4.9).
///
/// # The iteration
///
/// f is monotone increasing and concave in p (Toro 2009 §4.3.1), with f(0) < 0 unless a
/// vacuum forms. The root is found by Newton–Raphson (Toro 2009 §4.3.1) in Halley's
/// variant, x − 2f f′/(2f′² − f f″), which uses the second derivative (cheap here: it comes
/// from the same powers and roots as f and f′) for cubic instead of quadratic convergence,
/// and falls back to the plain Newton step x − f/f′ where the correction ½ f f″/f′² is not
/// small. It starts from Toro's adaptive initial guess (PVRS, TRRS or TSRS with
/// Q_user = 2, Toro 2009 §9.5.1; see [`super::Anrs`]) and is safeguarded by a bracket
/// [x_lo, x_hi] kept from the sign of f at every iterate: a step that leaves the bracket,
/// or that is more than half as long as the previous one (the iteration is not in its
/// fast regime), is replaced by a geometric bisection √(x_lo x_hi) (p* may lie anywhere in
/// many decades) or, while x_lo is still 0, by regula falsi on [0, x_hi] with the
/// closed-form f(0) = Δu − 2(c_L + c_R)/(γ − 1), which jumps decades at once where Newton
/// on a steep shock branch far above the root would creep. The chord is taken in
/// y = p^{G1}, where the rarefaction branches are linear (so it never overshoots, and for γ
/// near 1, where f is nearly flat in p and p* may be hundreds of decades below p_L, p_R, it
/// lands on the root at once). Points where p(x) under- or overflows are bisected away; a
/// root below the smallest normal number, where p has too few digits, is taken from the
/// two-rarefaction solution in p^{G1} instead (exact there, see `below_range`).
///
/// The iteration variable x is p itself, except when G3 = 2γ/(γ − 1) is an integer n ≤ 16
/// (γ = 7/5 → 7, 5/3 → 5, 3/2 → 6, 2 → 4, …): then x = z = p^{1/n} = p^{G1}. In z the
/// rarefaction branch f_K = 2c_K/(γ − 1)·(z/z_K − 1) is linear (the two-rarefaction
/// solution is exact after one step and Toro's TRRS guess is z itself), and p = z^n costs a
/// few multiplications, so an iteration evaluates no power at all: only z_K = p_K^{1/n} for
/// each side that turns out to be a rarefaction, and z of a PVRS or TSRS guess. (In x = p,
/// every evaluation of a rarefaction branch costs a power (p/p_K)^{G1}, shared by f_K,
/// f′_K = (p/p_K)^{G1} c_K/(γ p) and f″_K.) The per-state constants are computed once per
/// solve.
///
/// The iteration stops when a step changes p by at most `tolerance`·p (Toro's
/// relative-change criterion, Toro 2009 §4.3.1; in z, |Δz|/z ≤ `tolerance`/n), and returns
/// the result of that step; or when the bracket has shrunk to round-off. After
/// `max_iterations` evaluations of f it returns [`RiemannError::NoConvergence`]. Because
/// the convergence is cubic, the step that passes the test leaves an error of order
/// tolerance³, so the default `tolerance` = ε^{1/4} ([`Exact::default_tolerance`]: 1.2e-4
/// in `f64`, 0.019 in `f32`) gives p* to better than 1e-12 relative in `f64` (4e-14 at worst
/// over the benchmark ensemble, 2.2 evaluations of f on average) and to round-off, about
/// 2e-6 relative at worst, in `f32` (1.8 evaluations). u* and the rarefaction quantities at
/// p* are taken from the last evaluation by a second-order expansion in the last step
/// (exact to O(tolerance³)), so no further power is computed.
///
/// # Representable domain
///
/// It solves in the problem's units ([`super::scale`]) every problem whose densities,
/// pressures and sound speeds each span less than 2^84 ≈ 2e25 in `f32` (1e204 in `f64`), with
/// Mach numbers below 2^63, and answers [`RiemannError::NotRepresentable`] beyond; p* down to
/// the smallest subnormal number and the star densities behind a rarefaction to a near vacuum
/// (from y = (p*/p_K)^{G1}, which keeps its digits where p* has lost them) are kept.
///
/// # Special cases
///
/// Vacuum states, vacuum generation and two cold states are solved in closed form before
/// any iteration (Toro 2009 §4.6), see the module documentation, and so is a contact or a
/// uniform state (u_L = u_R and p_L = p_R: p* = p, u* = u exactly); `iterations` is then 0.
///
/// ```
/// use gdisph_kernel::IdealGas;
/// use gdisph_kernel::riemann::{Exact, RiemannSolver, Side, State, Wave};
///
/// // Toro's Test 3 (left half of the blast wave problem of Woodward & Colella).
/// let gas = IdealGas::new(1.4_f64).unwrap();
/// let l = State::new(&gas, Side::Left, 1.0, 0.0, 1000.0).unwrap();
/// let r = State::new(&gas, Side::Right, 1.0, 0.0, 0.01).unwrap();
/// let star = Exact::default().solve(&gas, &l, &r).unwrap();
/// assert!((star.p - 460.894).abs() < 5e-4 && (star.u - 19.5975).abs() < 5e-5);
/// assert_eq!(star.right_wave, Wave::Shock);
/// assert!(star.iterations > 0);
///
/// // A cap that is too small is an error, never an endless loop.
/// let tight = Exact { tolerance: 0.0, max_iterations: 1 };
/// assert!(tight.solve(&gas, &l, &r).is_err());
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Exact<T> {
    /// The relative change |Δp|/p of a step below which the iteration stops (see the type's
    /// documentation for the accuracy this gives).
    pub tolerance: T,
    /// The most evaluations of the pressure function before giving up with
    /// [`RiemannError::NoConvergence`].
    pub max_iterations: u32,
}

impl<T: Real> Default for Exact<T> {
    /// `tolerance` = [`Exact::default_tolerance`], `max_iterations` =
    /// [`Exact::DEFAULT_MAX_ITERATIONS`].
    fn default() -> Self {
        Self { tolerance: Self::default_tolerance(), max_iterations: Self::DEFAULT_MAX_ITERATIONS }
    }
}

impl<T: Real> Exact<T> {
    /// The default iteration cap. Toro's tests take 2–4 iterations and the benchmark
    /// ensemble at most 8; the cap only matters for pathological input.
    pub const DEFAULT_MAX_ITERATIONS: u32 = 64;

    /// The default tolerance ε^{1/4} (ε = `T::epsilon()`): 2^−13 ≈ 1.2e-4 for `f64`,
    /// 2^−5.75 ≈ 0.019 for `f32`, which by cubic convergence gives p* to better than 1e-12
    /// relative in `f64` and to round-off (~1e-6) in `f32`.
    pub fn default_tolerance() -> T {
        T::epsilon().powf(T::lit(0.25))
    }

    /// The solver with the given tolerance and iteration cap.
    pub fn new(tolerance: T, max_iterations: u32) -> Self {
        Self { tolerance, max_iterations }
    }
}

/// The largest integer G3 = 2γ/(γ − 1) for which the iteration runs in z = p^{1/G3}: above it
/// (γ < 8/7) the spacing of floats near z would limit p* to G3·ε/2 relative.
const MAX_ROOT: f64 = 16.0;

/// The iteration variable x.
#[derive(Clone, Copy, Debug)]
enum Space<T> {
    /// x = p: every evaluation of a rarefaction branch costs a power (p/p_K)^{G1}.
    Pressure,
    /// x = z = p^{1/n} with n = G3 an integer (γ = 7/5 → 7, 5/3 → 5, 3/2 → 6, 2 → 4): then
    /// G1 = 1/n, the rarefaction branch f_K = 2c_K/(γ − 1)·(z/z_K − 1) is linear in z, and
    /// p = z^n takes a few multiplications, so no power is evaluated per iteration (only
    /// z_K = p_K^{1/n}, once per rarefaction side). Toro's TRRS guess is z itself.
    Root { n: i32, n_t: T, inv_n: T },
}

impl<T: Real> Space<T> {
    #[inline(always)]
    fn of(gas: &IdealGas<T>) -> Self {
        // The nearest integer by truncation of g3 + ½ (g3 > 2): `round` is a library call on
        // baseline x86-64.
        let g3 = gas.g3;
        match (g3 + T::lit(0.5)).to_i32() {
            Some(ni) if T::from_count(ni.unsigned_abs() as usize) <= T::lit(MAX_ROOT) => {
                let n = T::from_count(ni.unsigned_abs() as usize);
                if (g3 - n).abs() <= T::lit(16.0) * T::epsilon() * g3 {
                    Space::Root { n: ni, n_t: n, inv_n: n.recip() }
                } else {
                    Space::Pressure
                }
            }
            _ => Space::Pressure,
        }
    }

    /// p(x) and its first two derivatives: p = x, or p = x^n (p′ = n x^{n−1},
    /// p″ = n(n − 1) x^{n−2}, all from one power by repeated squaring, no division).
    #[inline(always)]
    fn powers(self, x: T) -> Powers<T> {
        match self {
            Space::Pressure => Powers { p: x, dp: T::one(), d2p: T::zero() },
            Space::Root { n, n_t, .. } => {
                let xn2 = powi_small(x, n.unsigned_abs().saturating_sub(2));
                let xn1 = xn2 * x;
                Powers { p: xn1 * x, dp: n_t * xn1, d2p: n_t * (n_t - T::one()) * xn2 }
            }
        }
    }

    /// x(p).
    #[inline(always)]
    fn x_of(self, p: T) -> T {
        match self {
            Space::Pressure => p,
            Space::Root { inv_n, .. } => pow(p, inv_n),
        }
    }

    /// The relative change of x that corresponds to a relative change `tol` of p.
    #[inline(always)]
    fn x_tolerance(self, tol: T) -> T {
        match self {
            Space::Pressure => tol,
            Space::Root { inv_n, .. } => tol * inv_n,
        }
    }
}

/// p(x), dp/dx and d²p/dx².
#[derive(Clone, Copy)]
struct Powers<T> {
    p: T,
    dp: T,
    d2p: T,
}

/// One side's constants for the pressure function, computed once per solve.
#[derive(Clone, Copy)]
struct Branch<T> {
    p: T,
    c: T,
    /// B_K = G6 p_K.
    b: T,
    /// 1/√(ρ_K (γ + 1)/2) = √A_K, kept apart from 1/√(p + B_K) so that neither overflows.
    sqrt_a: T,
    /// z_K = p_K^{1/n} in [`Space::Root`], computed when first needed (NaN until then).
    root: T,
    /// 1/z_K, with `root`.
    inv_root: T,
}

/// f_K, df_K/dx, d²f_K/dx² and, on the rarefaction branch, y = (p/p_K)^{G1} (`None` on
/// the shock branch).
struct Value<T> {
    f: T,
    df: T,
    d2f: T,
    y: Option<T>,
}

impl<T: Real> Branch<T> {
    #[inline(always)]
    fn new(gas: &IdealGas<T>, s: &State<T>) -> Self {
        Self {
            p: s.p(),
            c: s.c(),
            b: gas.g6 * s.p(),
            sqrt_a: (s.rho() * half_gamma_plus_one(gas)).sqrt().recip(),
            root: T::nan(),
            inv_root: T::nan(),
        }
    }

    /// z_K = p_K^{1/n}.
    #[inline(always)]
    fn root(&mut self, space: Space<T>) -> T {
        if self.root.is_nan() {
            self.root = space.x_of(self.p);
            self.inv_root = self.root.recip();
        }
        self.root
    }

    /// c_K/z_K, the TRRS weight (0 for a cold state).
    #[inline(always)]
    fn trrs_weight(&mut self, space: Space<T>) -> T {
        if self.p > T::zero() { self.c / self.root(space) } else { T::zero() }
    }

    /// f_K (Toro 2009 eqs. 4.6–4.7) and its first two derivatives in x (Toro 2009 §4.3.1,
    /// by the chain rule in [`Space::Root`]) at x > 0 with p = p(x).
    #[inline(always)]
    fn eval(&mut self, gas: &IdealGas<T>, space: Space<T>, x: T, pw: &Powers<T>) -> Value<T> {
        let p = pw.p;
        if p > self.p {
            // f_K = √A_K (p − p_K)/√(p + B_K), in an order that neither overflows nor
            // underflows for p down to the smallest subnormal (1/√(p + B_K) ≤ 5e161) and ρ_K
            // down to 1e-300.
            let inv_s = (p + self.b).sqrt().recip();
            let r = (p - self.p) * inv_s;
            let q = self.sqrt_a * inv_s;
            let w = r * inv_s; // (p − p_K)/(p + B_K)
            let df_dp = q * (T::one() - T::lit(0.5) * w);
            // f″ = √A_K (p + B_K)^{−3/2} (¾ (p − p_K)/(p + B_K) − 1).
            let d2f_dp = q * inv_s * inv_s * (T::lit(0.75) * w - T::one());
            let (df, d2f) = match space {
                Space::Pressure => (df_dp, d2f_dp),
                Space::Root { .. } => (df_dp * pw.dp, d2f_dp * pw.dp * pw.dp + df_dp * pw.d2p),
            };
            Value { f: r * self.sqrt_a, df, d2f, y: None }
        } else {
            match space {
                Space::Pressure => {
                    let y = pow(p / self.p, gas.g1);
                    let df = self.c * y * gas.inv_gamma / p;
                    Value { f: gas.g4 * self.c * (y - T::one()), df, d2f: df * (gas.g1 - T::one()) / p, y: Some(y) }
                }
                Space::Root { .. } => {
                    self.root(space);
                    let y = x * self.inv_root;
                    let g4c = gas.g4 * self.c;
                    Value { f: g4c * (y - T::one()), df: g4c * self.inv_root, d2f: T::zero(), y: Some(y) }
                }
            }
        }
    }
}

impl<T: Real> Exact<T> {
    /// Toro's adaptive initial guess (Toro 2009 §9.5.1) in the iteration variable.
    #[inline(always)]
    fn guess(
        gas: &IdealGas<T>,
        space: Space<T>,
        l: &State<T>,
        r: &State<T>,
        bl: &mut Branch<T>,
        br: &mut Branch<T>,
    ) -> T {
        let (p_pv, _) = pvrs::estimate(l, r);
        let p_min = l.p().min(r.p());
        let p_max = l.p().max(r.p());
        let x = if p_max < T::lit(Anrs::Q_USER) * p_min && p_min <= p_pv && p_pv <= p_max {
            match space {
                Space::Pressure => p_pv,
                Space::Root { inv_n, .. } => {
                    // z_PVRS = z_max (p_PVRS/p_max)^{1/n} to second order in t = p_PVRS/p_max − 1
                    // ∈ [−½, 0]: a guess, so its error of ≲ 1 % needs no power. The side with
                    // p_max is a rarefaction (p* ≤ p_max) and needs z_max anyway.
                    let z_max = if l.p() >= r.p() { bl.root(space) } else { br.root(space) };
                    let t = p_pv / p_max - T::one();
                    z_max * (T::one() + inv_n * t * (T::one() + T::lit(0.5) * (inv_n - T::one()) * t))
                }
            }
        } else if p_pv < p_min {
            match space {
                Space::Pressure => trrs::estimate(gas, l, r).0,
                Space::Root { .. } => {
                    // Toro 2009 eq. 9.36: z_TRRS = (c_L + c_R − G7 Δu)/(c_L/z_L + c_R/z_R).
                    let num = (l.c() + r.c()) - gas.g7 * (r.u() - l.u());
                    num / (bl.trrs_weight(space) + br.trrs_weight(space))
                }
            }
        } else {
            space.x_of(tsrs::estimate(gas, l, r, tsrs::linearisation_pressure(p_pv, l, r)).0)
        };
        if x > T::zero() && x.is_finite() { x } else { space.x_of(T::lit(0.5) * (l.p() + r.p())) }
    }

    /// The star state at the converged x* = `x_star`, from the values at the last iterate
    /// `x` (p = p(x)), expanded to second order in x* − x.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn converged<const FULL: bool>(
        gas: &IdealGas<T>,
        space: Space<T>,
        l: &State<T>,
        r: &State<T>,
        x: T,
        x_star: T,
        vl: &Value<T>,
        vr: &Value<T>,
        branches: (&mut Branch<T>, &mut Branch<T>),
        iterations: u32,
    ) -> Result<StarState<T>, RiemannError> {
        let stalled = vl.y == Some(T::zero()) || vr.y == Some(T::zero());
        if matches!(space, Space::Pressure) && (x_star < T::min_positive_value() || stalled) {
            // A subnormal p* has too few digits for u* and the star sound speeds; and where
            // p/p_K underflowed to 0 at the last iterate, y_K = (p/p_K)^{G1} = 0 (γ near 1,
            // Δu ≫ c: the root hundreds of decades below p_K), the iteration in p has stalled
            // at the bottom of the range, short of the root.
            return below_range(gas, l, r, iterations);
        }
        let d = x_star - x;
        let pw_star = space.powers(x_star);
        let p_star = pw_star.p;
        // f_K(x*) ≈ f_K(x) + f′_K(x) d + ½ f″_K(x) d²; evaluated afresh where that is not
        // finite (a shock branch at a subnormal pressure, where f′_K overflows).
        let at_star = |v: &Value<T>, b: &mut Branch<T>| {
            let c = d * (v.df + T::lit(0.5) * v.d2f * d);
            if d == T::zero() {
                v.f
            } else if c.is_finite() {
                v.f + c
            } else {
                b.eval(gas, space, x_star, &pw_star).f
            }
        };
        let f_l = at_star(vl, branches.0);
        let f_r = at_star(vr, branches.1);
        let u = T::lit(0.5) * (l.u() + r.u()) + T::lit(0.5) * (f_r - f_l);
        if !FULL {
            // (p*, u*) alone: in the caller's own units (the only ones this is called in), the
            // rest of the answer is finite wherever p* and u* are.
            let (zero, speeds) = (T::zero(), super::WaveSpeeds { head: T::zero(), tail: T::zero() });
            let s = StarState {
                p: p_star,
                u,
                rho_left: zero,
                rho_right: zero,
                left_wave: super::Wave::Shock,
                right_wave: super::Wave::Shock,
                left_speeds: speeds,
                right_speeds: speeds,
                iterations,
            };
            return if p_star.is_finite() && u.is_finite() {
                Ok(s)
            } else {
                Err(RiemannError::Overflow { side: None })
            };
        }
        // y(x*) from y(x): exactly proportional to x in Space::Root; to second order in
        // δ = d/p, y (1 + G1 δ (1 + (G1 − 1) δ/2)), in Space::Pressure.
        let scale = match space {
            Space::Pressure => {
                let delta = d / x;
                T::one() + gas.g1 * delta * (T::one() + T::lit(0.5) * (gas.g1 - T::one()) * delta)
            }
            Space::Root { .. } => x_star / x,
        };
        let y_l = vl.y.filter(|_| p_star <= l.p()).map(|y| y * scale);
        let y_r = vr.y.filter(|_| p_star <= r.p()).map(|y| y * scale);
        finish(complete_with(gas, l, r, p_star, u, iterations, y_l, y_r))
    }
}

/// The star state when p* is below the range where p has its full precision (the smallest
/// subnormal in [`Space::Root`], which iterates in z = p^{G1} and keeps its digits; the
/// smallest normal number in [`Space::Pressure`]). Both waves are then rarefactions (a side
/// with p_K at or below that is cold to round-off: its f_K is negligible). For γ near 1 this
/// happens hundreds of decades below p_L and p_R, where y_K = (p*/p_K)^{G1} is still far
/// from 0 (G1 = (γ − 1)/(2γ) is small): u* and the star sound speeds c*_K = c_K y_K are not
/// those of a vacuum, and a subnormal p (or p = 0) cannot carry them. They come from the
/// two-rarefaction solution in y (Toro 2009 eq. 9.36), exact for two rarefactions:
/// p*^{G1} = (c_L + c_R − G7 Δu)/(c_L/p_L^{G1} + c_R/p_R^{G1}), y_K = p*^{G1}/p_K^{G1},
/// u* = ½(u_L + u_R) + ½(f_R − f_L) with f_K = 2c_K/(γ − 1)·(y_K − 1); p* is
/// (p*^{G1})^{G3} (subnormal or 0), the star densities follow from it, and each
/// rarefaction's tail moves at u* ∓ c*_K.
#[cold]
fn below_range<T: Real>(
    gas: &IdealGas<T>,
    left: &State<T>,
    right: &State<T>,
    iterations: u32,
) -> Result<StarState<T>, RiemannError> {
    let (w_l, w_r) = (trrs::weight(gas, left), trrs::weight(gas, right));
    let num = (left.c() + right.c()) - gas.g7 * (right.u() - left.u());
    let base = if num > T::zero() && w_l + w_r > T::zero() { num / (w_l + w_r) } else { T::zero() };
    let (c_l, c_r) = (w_l * base, w_r * base);
    let (f_l, f_r) = (gas.g4 * (c_l - left.c()), gas.g4 * (c_r - right.c()));
    let u = T::lit(0.5) * (left.u() + right.u()) + T::lit(0.5) * (f_r - f_l);
    let p = if base > T::zero() { pow(base, gas.g3) } else { T::zero() };
    // y_K = c*_K/c_K = (p*/p_K)^{G1}, which keeps its digits where p* has none.
    let y = |c_star: T, c: T| if c > T::zero() { Some(c_star / c) } else { None };
    let (y_l, y_r) = (y(c_l, left.c()), y(c_r, right.c()));
    let p = p.min(T::min_positive_value());
    let y_l = y_l.filter(|_| p <= left.p());
    let y_r = y_r.filter(|_| p <= right.p());
    let mut s = complete_with(gas, left, right, p, u, iterations, y_l, y_r);
    if s.left_wave == super::Wave::Rarefaction {
        s.left_speeds.tail = u - c_l;
    }
    if s.right_wave == super::Wave::Rarefaction {
        s.right_speeds.tail = u + c_r;
    }
    finish(s)
}

impl<T: Real> RiemannSolver<T> for Exact<T> {
    const NAME: &'static str = "exact";

    fn solve(&self, gas: &IdealGas<T>, left: &State<T>, right: &State<T>) -> Result<StarState<T>, RiemannError> {
        scale::solve(gas, left, right, |l, r| self.star::<true>(gas, l, r))
    }

    /// `solve`'s p* and u* without the star densities and wave speeds (the shock speeds cost
    /// a square root and a division per side, the densities a division each). Where the
    /// caller's units need scaling, the whole solve runs, so that the answer is the same
    /// whatever path `scale` takes.
    #[inline]
    fn pressure_velocity(&self, gas: &IdealGas<T>, left: &State<T>, right: &State<T>) -> Result<(T, T), RiemannError> {
        if scale::native(left, right) {
            self.star::<false>(gas, left, right).map(|s| (s.p, s.u))
        } else {
            self.solve(gas, left, right).map(|s| (s.p, s.u))
        }
    }
}

impl<T: Real> Exact<T> {
    /// The star state in the units of `scale::solve`; without `FULL` only its p* and u* are
    /// meaningful on the iterated path (the special cases are completed anyway: they are rare).
    #[inline(always)]
    fn star<const FULL: bool>(
        &self,
        gas: &IdealGas<T>,
        left: &State<T>,
        right: &State<T>,
    ) -> Result<StarState<T>, RiemannError> {
        if let Some(s) = special_case(gas, left, right) {
            return finish(s);
        }
        let du = right.u() - left.u();
        if du == T::zero() && left.p() == right.p() {
            // A contact (or no wave at all): p* = p, u* = u.
            return finish(complete(gas, left, right, left.p(), left.u(), 0));
        }
        // Here ρ_L, ρ_R > 0, max(p_L, p_R) > 0 and f(0) < 0, so p* > 0.
        let zero = T::zero();
        let half = T::lit(0.5);
        let space = Space::of(gas);
        let mut bl = Branch::new(gas, left);
        let mut br = Branch::new(gas, right);
        let tolerance = space.x_tolerance(self.tolerance);
        let round_off = T::lit(4.0) * T::epsilon();

        let mut x = Self::guess(gas, space, left, right, &mut bl, &mut br);
        // The bracket, with f at its ends: f(0) = Δu − G4 (c_L + c_R) < 0 is known in closed
        // form (x = 0 is p = 0).
        let (mut lo, mut f_lo) = (zero, du - gas.g4 * (left.c() + right.c()));
        let (mut hi, mut f_hi) = (T::infinity(), T::infinity());
        let mut last_newton = T::infinity();
        for k in 1..=self.max_iterations {
            let pw = space.powers(x);
            let p = pw.p;
            if p == zero {
                // x^n underflows: f(x) is f(0) < 0 to round-off. Bisect towards x_hi, which
                // is finite (only a bracketing step below it gets here).
                lo = x;
                if hi < T::infinity() && hi - lo <= round_off * hi {
                    // p* is below the smallest subnormal: it rounds to 0.
                    return below_range(gas, left, right, k);
                }
                x = if hi < T::infinity() { lo.sqrt() * hi.sqrt() } else { T::lit(8.0) * x };
                last_newton = T::infinity();
                continue;
            }
            if p == T::infinity() {
                // x^n overflows: f(x) = +∞ > 0. Bisect towards x_lo.
                (hi, f_hi) = (x, p);
                x = if lo > zero { lo.sqrt() * hi.sqrt() } else { half * x };
                last_newton = T::infinity();
                continue;
            }
            let vl = bl.eval(gas, space, x, &pw);
            let vr = br.eval(gas, space, x, &pw);
            let f = (vl.f + vr.f) + du;
            let df = vl.df + vr.df;
            if f == zero {
                return Self::converged::<FULL>(gas, space, left, right, x, x, &vl, &vr, (&mut bl, &mut br), k);
            }
            if f.is_nan() {
                return Err(RiemannError::Overflow { side: None });
            }
            if f < zero {
                (lo, f_lo) = (x, f);
            } else {
                (hi, f_hi) = (x, f);
                if matches!(space, Space::Pressure) && hi <= T::min_positive_value() {
                    // p* is below the smallest normal number, where p has too few digits.
                    return below_range(gas, left, right, k);
                }
            }
            // Halley's step x − 2 f f′/(2f′² − f f″) (cubic convergence; one division),
            // falling back to Newton's x − f/f′ where the correction ½ f f″/f′² is not small.
            let ff2 = f * (vl.d2f + vr.d2f);
            let df2 = df * df;
            let newton = if ff2.abs() < df2 { x - f * df / (df2 - half * ff2) } else { x - f / df };
            let step = (newton - x).abs();
            if step <= tolerance * x && df.is_finite() {
                // Toro's criterion (tested before the bracket: once converged, the step is
                // below round-off and may not move x at all).
                return Self::converged::<FULL>(gas, space, left, right, x, newton, &vl, &vr, (&mut bl, &mut br), k);
            }
            // The step is used while it stays inside the bracket and converges at least
            // linearly with ratio ½ (in the fast regime each step is far shorter than the
            // last); otherwise a bracketing step is taken.
            let use_newton =
                newton > lo && newton < hi && newton.is_finite() && (step <= half * last_newton || hi == T::infinity());
            let next = if use_newton {
                last_newton = step;
                newton
            } else {
                last_newton = T::infinity();
                if hi == T::infinity() {
                    // Only values below the root so far and no usable Newton step: expand.
                    T::lit(8.0) * x
                } else if lo > zero {
                    // Geometric bisection: p* may be anywhere in many decades.
                    lo.sqrt() * hi.sqrt()
                } else {
                    // Regula falsi on [0, x_hi] (f(0) is known), at most halving x_hi: with
                    // f steep at x_hi (a strong shock branch far above the root) it jumps
                    // decades at once, where Newton would creep. The chord is taken in
                    // y = p^{G1}, in which the rarefaction branches are linear and the shock
                    // branches convex, so that it never overshoots the root and is exact for
                    // two rarefactions: in Space::Root that is x itself; in Space::Pressure
                    // the point is p_hi·r^{G3}, which for γ near 1 (G1 → 0, f nearly flat in
                    // p) jumps the many decades that halving would creep through. Where it
                    // underflows, the smallest normal number is tried next.
                    let r = -f_lo / (f_hi - f_lo);
                    let t = match space {
                        Space::Pressure => hi * pow(r, gas.g3),
                        Space::Root { .. } => hi * r,
                    };
                    if t > zero {
                        t.min(half * hi)
                    } else if r > zero && T::min_positive_value() < half * hi {
                        T::min_positive_value()
                    } else {
                        half * hi
                    }
                }
            };
            // (The bracket's round-off is that of its ends, or the spacing of the subnormal
            // numbers for a subnormal p*.)
            if hi < T::infinity() && hi - lo <= round_off * hi.max(T::min_positive_value()) {
                return Self::converged::<FULL>(gas, space, left, right, x, next, &vl, &vr, (&mut bl, &mut br), k);
            }
            x = next;
        }
        Err(RiemannError::NoConvergence { iterations: self.max_iterations })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn root_of<T: Real>(gamma: f64) -> Option<i32> {
        match Space::of(&IdealGas::new(T::lit(gamma)).unwrap()) {
            Space::Root { n, .. } => Some(n),
            Space::Pressure => None,
        }
    }

    #[test]
    fn iteration_variable_is_z_for_small_integer_g3_in_both_precisions() {
        for (gamma, n) in [(1.4, Some(7)), (5.0 / 3.0, Some(5)), (1.5, Some(6)), (2.0, Some(4)), (3.0, Some(3))] {
            assert_eq!(root_of::<f64>(gamma), n, "γ = {gamma}");
            assert_eq!(root_of::<f32>(gamma), n, "γ = {gamma} (f32)");
        }
        // G3 = 22 (above the limit), 2·1.3/0.3 = 8.67 and γ near 1: x = p.
        for gamma in [1.1, 1.3, 1.0001, 1.45] {
            assert_eq!(root_of::<f64>(gamma), None, "γ = {gamma}");
            assert_eq!(root_of::<f32>(gamma), None, "γ = {gamma} (f32)");
        }
    }

    #[test]
    fn powers_by_repeated_squaring() {
        for k in 0..15 {
            assert_eq!(powi_small(1.5_f64, k), 1.5_f64.powi(k as i32), "k = {k}");
        }
        let pw = Space::Root { n: 7, n_t: 7.0, inv_n: 1.0 / 7.0 }.powers(2.0_f64);
        assert_eq!((pw.p, pw.dp, pw.d2p), (128.0, 7.0 * 64.0, 42.0 * 32.0));
    }
}

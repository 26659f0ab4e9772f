//! The laws checked on one case, for one solver in one precision (see the module
//! documentation of [`super`] for the laws and the justification of their tolerances).

use super::cases::Case;
use super::stats::{Failure, Problem, Tally};
use super::{Claims, Solver};
use gdisph_kernel::riemann::laws::{self, Law, Violation};
use gdisph_kernel::riemann::{Exact, Primitive, RiemannError, RiemannSolver, Side, StarState, State, Wave, sample};
use gdisph_kernel::{IdealGas, Real};

/// The relative size η of the probe perturbations that measure a solver's sensitivity.
pub const ETA: f64 = 1.0 / (1u64 << 30) as f64;
/// The factor on the probed sensitivity (the probes see two directions out of six, and
/// rounding adds up over the operations of a solve).
pub const K_PROBE: f64 = 32.0;
/// The factor on ε for the direct rounding of an answer (a few operations, each of
/// relative error ε/2, amplified by at most G3 = 2γ/(γ − 1) through a power p = z^G3).
pub const K_ROUND: f64 = 32.0;
/// The factor on ε in the exact solver's residual bound.
pub const K_RESIDUAL: f64 = 16.0;
/// The factor on τ³ = ε^{3/4}, the exact solver's convergence error (its tolerance ε^{1/4},
/// cubed by the Halley step that passes the test).
pub const K_CONVERGENCE: f64 = 8.0;
/// The f32-vs-f64 check is counted as ill-conditioned where its tolerance exceeds this
/// fraction of |p*|.
const ILL_CONDITIONED: f64 = 1e-2;

/// The arithmetic of precision `T`, as `f64` numbers.
#[derive(Clone, Copy)]
struct Arith {
    /// ε.
    eps: f64,
    /// τ³ = ε^{3/4}.
    tau3: f64,
    /// The smallest positive normal number.
    min_pos: f64,
    /// The largest finite number.
    max: f64,
    /// Significand bits (24 or 53).
    bits: i32,
}

impl Arith {
    fn of<T: Real>() -> Self {
        let eps = T::epsilon().as_f64();
        Self {
            eps,
            tau3: eps.powf(0.75),
            min_pos: T::min_positive_value().as_f64(),
            max: T::max_value().as_f64(),
            bits: 1 - eps.log2().round() as i32,
        }
    }
}

/// A broken law found while checking, before it becomes a [`Failure`].
pub(crate) struct Found {
    pub violation: Violation,
    pub problem: Problem,
    pub partner: Option<Problem>,
    pub partner_precision: Option<&'static str>,
    pub message: Option<String>,
}

/// What one case gave, besides the broken laws.
#[derive(Default)]
pub(crate) struct Observed {
    pub solved: bool,
    pub unrepresentable: bool,
    pub not_representable: bool,
    pub overflow: bool,
    pub non_finite: bool,
    pub ill_conditioned: bool,
    pub unresolved: bool,
    pub err_p: Option<f64>,
    pub err_u: Option<f64>,
}

/// The solver of `S` in both precisions, built once per chunk of cases.
pub(crate) struct Instances<S: Solver> {
    pub t32: S::Of<f32>,
    pub t64: S::Of<f64>,
}

/// The instance for precision `T`.
pub(crate) trait Pick<T: Real, S: Solver> {
    fn pick(&self) -> &S::Of<T>;
}

impl<S: Solver> Pick<f32, S> for Instances<S> {
    fn pick(&self) -> &S::Of<f32> {
        &self.t32
    }
}

impl<S: Solver> Pick<f64, S> for Instances<S> {
    fn pick(&self) -> &S::Of<f64> {
        &self.t64
    }
}

/// The problem of two states for a command line.
fn problem_of<T: Real>(gas: &IdealGas<T>, l: &State<T>, r: &State<T>) -> Problem {
    let (a, b) = (laws::widen(l), laws::widen(r));
    Problem { gamma: gas.gamma().as_f64(), left: [a.rho, a.u, a.p], right: [b.rho, b.u, b.p] }
}

/// The state (ρ, u, p) of `v` in precision `T`.
fn state_of<T: Real>(gas: &IdealGas<T>, side: Side, v: [f64; 3]) -> Result<State<T>, RiemannError> {
    State::new(gas, side, T::lit(v[0]), T::lit(v[1]), T::lit(v[2]))
}

/// Whether every number of the answer is at most `limit` in magnitude.
fn within(s: &StarState<f64>, limit: f64) -> bool {
    s.numbers().iter().all(|x| x.abs() <= limit)
}

/// The sensitivity of p* and u* to perturbations of the data, |Δp*|/η and |Δu*|/η, measured in
/// `f64` with two perturbations of relative size η: each density by ±η relative, each
/// velocity and each sound speed by ±η·`vw` absolute (the rounding of velocity-like
/// quantities at the scale `vw` of the problem's velocities) and, for a `conservative`
/// solver, each pressure by a further ±η·(γ − 1)·½ρ·`vw`² (the rounding of its energy at
/// that speed; a negative pressure is clamped to a cold state). +∞ where a perturbed problem
/// has no answer.
fn probe<S: RiemannSolver<f64>>(
    solver: &S,
    gas: &IdealGas<f64>,
    l: &Primitive<f64>,
    r: &Primitive<f64>,
    base: &StarState<f64>,
    vw: f64,
    conservative: bool,
) -> (f64, f64) {
    let (dp, du) = probe_at(solver, gas, l, r, base, vw, conservative, ETA, &PATTERNS[..2]);
    (dp / ETA, du / ETA)
}

/// The sign patterns of the probes (ρ, u, c on the left, then on the right): [`probe`]
/// uses the first two, [`probe_at`] for the f32-vs-f64 law all four (both signs of each, so
/// that a threshold close to the problem on either side is seen).
const PATTERNS: [[f64; 6]; 4] = [
    [1.0, 1.0, 1.0, -1.0, -1.0, -1.0],
    [1.0, -1.0, -1.0, 1.0, -1.0, 1.0],
    [-1.0, -1.0, -1.0, 1.0, 1.0, 1.0],
    [-1.0, 1.0, 1.0, -1.0, 1.0, -1.0],
];

/// The largest changes |Δp*|, |Δu*| of the `f64` answer under the perturbations of [`probe`]
/// of relative size `eta`, one per sign pattern; +∞ where a perturbed problem has no answer.
#[allow(clippy::too_many_arguments)]
fn probe_at<S: RiemannSolver<f64>>(
    solver: &S,
    gas: &IdealGas<f64>,
    l: &Primitive<f64>,
    r: &Primitive<f64>,
    base: &StarState<f64>,
    vw: f64,
    conservative: bool,
    eta: f64,
    patterns: &[[f64; 6]],
) -> (f64, f64) {
    let g = gas.gamma();
    let perturb = |s: &Primitive<f64>, sg: &[f64]| {
        let c = laws::sound_speed(g, s);
        let rho = s.rho * (1.0 + eta * sg[0]);
        let u = s.u + eta * sg[1] * vw;
        let p = if c > 0.0 {
            let c = (c + eta * sg[2] * vw).abs();
            let energy = if conservative { eta * sg[2] * (g - 1.0) * 0.5 * s.rho * vw * vw } else { 0.0 };
            (rho * c * c / g + energy).max(0.0)
        } else {
            0.0
        };
        (rho, u, p)
    };
    let (mut dp, mut du) = (0.0_f64, 0.0_f64);
    for pat in patterns {
        let (a, b) = (perturb(l, &pat[..3]), perturb(r, &pat[3..]));
        let states = (State::new(gas, Side::Left, a.0, a.1, a.2), State::new(gas, Side::Right, b.0, b.1, b.2));
        let (Ok(x), Ok(y)) = states else { return (f64::INFINITY, f64::INFINITY) };
        match solver.solve(gas, &x, &y) {
            Ok(s) => {
                dp = dp.max((s.p - base.p).abs());
                du = du.max((s.u - base.u).abs());
            }
            Err(_) => return (f64::INFINITY, f64::INFINITY),
        }
    }
    (dp, du)
}

/// The relative size of the f32-vs-f64 law's direct probes, in units of the `f32` ε: the
/// rounding of a few operations, as a perturbation of the data.
pub const K_DIRECT: f64 = 4.0;

/// The exact solver's error bound at p*: its residual bound R (velocity units) and
/// f′(p*), or `None` where the pressure function does not apply (a vacuum state, p* = 0).
struct ExactBound {
    r: f64,
    df: f64,
}

/// The bound R on |f(p*)| for the exact solver's answer in arithmetic `a` (see the module
/// documentation of [`super`]): K_RESIDUAL·ε·(|u_L| + |u_R| + 2(c_L + c_R)/(γ − 1) + |f_L| +
/// |f_R| + p* f′(p*)) for the rounding of the data and of f, plus K_CONVERGENCE·τ³·p* f′(p*)
/// for the convergence.
fn residual_bound(g: f64, l: &Primitive<f64>, r: &Primitive<f64>, res: &laws::Residual, p: f64, a: Arith) -> f64 {
    let g4 = 2.0 / (g - 1.0);
    let pf = res.p_df;
    let terms = l.u.abs() + r.u.abs() + g4 * (res.c_left + res.c_right) + res.f_left.abs() + res.f_right.abs();
    // A subnormal p* is rounded to the spacing ε·min_normal of the subnormals, not to ε·p*.
    let subnormal = if p > 0.0 && p < a.min_pos { pf * (a.eps * a.min_pos / p) } else { 0.0 };
    K_RESIDUAL * a.eps * (terms + pf) + K_RESIDUAL * subnormal + K_CONVERGENCE * a.tau3 * pf
}

/// The tolerance on p* for comparing two answers of a solver in arithmetic `a`: the probed
/// sensitivity scaled to ε, the direct rounding of p* amplified by G3, the exact solver's
/// accuracy (`acc_p`, for each of the two answers) and a floor at the smallest normal number.
///
/// `cons` is the scale of the terms a conservative solver's p* is a difference of,
/// p_L + p_R + (ρ_L + ρ_R)·V² ([`conservative_scale`]; 0 for the others): its rounding is
/// absolute at that scale, and survives where p* is clamped at 0 and the probes see nothing.
fn tol_p(a: Arith, g3: f64, sigma_p: f64, p: f64, acc_p: f64, cons: f64) -> f64 {
    K_PROBE * (a.eps / ETA) * sigma_p + K_ROUND * a.eps * ((1.0 + g3) * p.abs() + cons) + 2.0 * acc_p + 4.0 * a.min_pos
}

/// p_L + p_R + (ρ_L + ρ_R)·`v`² for a conservative solver (HLL, HLLC: p* is a difference of
/// pressures and momentum fluxes ρ(S − u)(S* − u) at the velocity scale `v`), else 0.
fn conservative_scale(conservative: bool, l: &Primitive<f64>, r: &Primitive<f64>, v: f64) -> f64 {
    if conservative { l.p + r.p + (l.rho + r.rho) * v * v } else { 0.0 }
}

/// The tolerance on u*, as [`tol_p`] with the rounding of u* relative to |u*| plus the
/// problem's velocity scale `vw`.
fn tol_u(a: Arith, g3: f64, sigma_u: f64, u: f64, vw: f64, acc_u: f64) -> f64 {
    K_PROBE * (a.eps / ETA) * sigma_u + K_ROUND * a.eps * (1.0 + g3) * (u.abs() + vw) + 2.0 * acc_u + 4.0 * a.min_pos
}

/// Rounds `x` to a multiple of `grid` (a power of two): exact.
fn quantise(x: f64, grid: f64) -> f64 {
    (x / grid).round() * grid
}

/// Checks every law on `case` for the solver in precision `T`, pushing the broken ones to
/// `found`; `compare` also checks f32 against f64 (for `T` = `f32`).
pub(crate) fn check<S: Solver, T: Real>(
    solver: &S,
    inst: &Instances<S>,
    case: &Case,
    compare: bool,
    found: &mut Vec<Found>,
) -> Observed
where
    Instances<S>: Pick<T, S>,
{
    let a = Arith::of::<T>();
    let a64 = Arith::of::<f64>();
    let sv: &S::Of<T> = inst.pick();
    let claims: Claims = solver.claims();
    let mut obs = Observed::default();
    let case_problem = Problem { gamma: case.gamma, left: case.left, right: case.right };
    let Ok(gas) = IdealGas::<T>::new(T::lit(case.gamma)) else {
        obs.unrepresentable = true;
        return obs;
    };
    let (Ok(l), Ok(r)) = (state_of(&gas, Side::Left, case.left), state_of(&gas, Side::Right, case.right)) else {
        obs.unrepresentable = true;
        return obs;
    };
    let g = gas.gamma().as_f64();
    let g3 = 2.0 * g / (g - 1.0);
    let gas64 = IdealGas::new(g).expect("γ > 1 in f64 when it is in T");
    let (lp, rp) = (laws::widen(&l), laws::widen(&r));
    let l64 = State::new(&gas64, Side::Left, lp.rho, lp.u, lp.p).expect("a T state is valid in f64");
    let r64 = State::new(&gas64, Side::Right, rp.rho, rp.u, rp.p).expect("a T state is valid in f64");
    let mut push = |violation: Violation, problem: Problem, partner: Option<Problem>, message: Option<String>| {
        found.push(Found { violation, problem, partner, partner_precision: None, message });
    };

    // The answer.
    let s = match sv.solve(&gas, &l, &r) {
        Ok(s) => s,
        // The solver's documented answer for a problem outside its type's representable
        // domain: counted, never a failure (a wrong number would be).
        Err(RiemannError::NotRepresentable(_)) => {
            obs.not_representable = true;
            return obs;
        }
        Err(e) => {
            let allowed = match e {
                RiemannError::Overflow { side: None } if claims.may_overflow => true,
                // The answer itself is out of T's range: the f64 answer of the same solver
                // shows it.
                RiemannError::Overflow { side: None } | RiemannError::NoConvergence { .. } if a.bits < 53 => {
                    inst.t64.solve(&gas64, &l64, &r64).map(|s| !within(&s, a.max / 4.0)).unwrap_or(false)
                }
                _ => false,
            };
            if allowed {
                obs.overflow = true;
            } else {
                let v = Violation { law: Law::Error, quantity: "solve", got: 0.0, expected: 0.0, tolerance: 0.0 };
                push(v, case_problem, None, Some(e.to_string()));
            }
            return obs;
        }
    };
    obs.solved = true;
    if let Err(v) = laws::finite(&s) {
        obs.non_finite = true;
        push(v, case_problem, None, None);
        return obs;
    }
    let sw = laws::widen_star(&s);
    let (c_l, c_r) = (l.c().as_f64(), r.c().as_f64());
    let vel = lp.u.abs() + rp.u.abs() + c_l + c_r;
    if let Err(v) = laws::positivity(&gas, &l, &r, &s) {
        push(v, case_problem, None, None);
    }

    // The exact solver's own laws; its accuracy feeds the tolerances of the comparisons.
    let mut bound: Option<ExactBound> = None;
    let mut exact_ok = true;
    if claims.exact && !l.is_vacuum() && !r.is_vacuum() {
        let p = sw.p;
        if p > 0.0 {
            let res = laws::residual(g, &lp, &rp, p);
            let rb = residual_bound(g, &lp, &rp, &res, p, a);
            if let Err(v) = laws::close(Law::Residual, "f(p*)", res.f, 0.0, rb) {
                exact_ok = false;
                push(v, case_problem, None, None);
            }
            obs.err_p = Some(res.f.abs() / res.p_df);
            let du_scale = c_l + c_r + res.du.abs();
            obs.err_u = Some(if du_scale > 0.0 {
                (0.5 * (res.df_right - res.df_left) * res.f / res.df).abs() / du_scale
            } else {
                0.0
            });
            // The wave relations, with u* uncertain by ½ R and the star values rounded in T
            // (the rarefaction's (p*/p_K)^{G1} is a second-order expansion, good to τ³).
            let eps_w = K_ROUND * a.eps + K_CONVERGENCE * a.tau3;
            let du = 0.5 * rb;
            for (outer, rho, wave, speeds, sign) in [
                (&lp, sw.rho_left, sw.left_wave, sw.left_speeds, -1.0),
                (&rp, sw.rho_right, sw.right_wave, sw.right_speeds, 1.0),
            ] {
                let checked = match wave {
                    Wave::Shock => laws::rankine_hugoniot(g, outer, rho, sw.u, p, speeds.head, eps_w, du),
                    Wave::Rarefaction if p > 4.0 * a.min_pos && rho > 4.0 * a.min_pos => {
                        laws::isentropic(g, outer, rho, sw.u, p, speeds.head, speeds.tail, sign, eps_w, du)
                    }
                    _ => Ok(()),
                };
                if let Err(v) = checked {
                    exact_ok = false;
                    push(v, case_problem, None, None);
                }
            }
            bound = Some(ExactBound { r: rb, df: res.df });
        } else {
            // p* = 0: the root must be at or below T's smallest normal number (or a vacuum
            // is generated), i.e. f there is not negative beyond round-off.
            let res = laws::residual(g, &lp, &rp, a.min_pos);
            let rb = residual_bound(g, &lp, &rp, &res, a.min_pos, a);
            if res.f < -rb {
                exact_ok = false;
                let v = Violation {
                    law: Law::Residual,
                    quantity: "f(smallest p) with p* = 0",
                    got: res.f,
                    expected: 0.0,
                    tolerance: rb,
                };
                push(v, case_problem, None, None);
            }
            obs.err_p = Some(0.0);
            obs.err_u = Some(0.0);
        }
    }
    let (acc_p, acc_u) = match &bound {
        Some(b) => (b.r / b.df, b.r),
        None => (0.0, 0.0),
    };
    // The wave structure, with the fan's head and tail ordered to the rounding of the speeds
    // and the uncertainty of u*.
    // (Only the exact solver claims an ordered fan: an approximate u* need not be consistent
    // with its p* through the rarefaction's relations.)
    let tol_w = if claims.exact { K_ROUND * a.eps * (vel + sw.u.abs()) + acc_u } else { f64::INFINITY };
    if let Err(v) = laws::wave_structure(&l, &r, &s, tol_w) {
        push(v, case_problem, None, None);
    }
    // The sampled solution is finite at the contact's foot, ξ = 0, and inside the fans.
    let mut xis = [T::zero(); 3];
    for (x, w, sp) in [(1, s.left_wave, s.left_speeds), (2, s.right_wave, s.right_speeds)] {
        xis[x] = if w == Wave::Rarefaction { T::lit(0.5) * sp.head + T::lit(0.5) * sp.tail } else { s.u };
    }
    for xi in xis {
        let w = sample(&gas, &l, &r, &s, xi);
        if !(w.rho.is_finite() && w.u.is_finite() && w.p.is_finite()) {
            let v = Violation {
                law: Law::Finite,
                quantity: "sampled solution",
                got: xi.as_f64(),
                expected: 0.0,
                tolerance: 0.0,
            };
            push(v, case_problem, None, None);
            break;
        }
    }

    // Mirror symmetry, bit for bit.
    let (ml, mr) = laws::mirrored(&l, &r);
    let mirror_problem = Some(problem_of(&gas, &ml, &mr));
    match sv.solve(&gas, &ml, &mr) {
        Ok(m) => {
            if let Err(v) = laws::mirror_symmetry(&s, &m) {
                push(v, case_problem, mirror_problem, None);
            }
        }
        Err(e) => {
            let v = Violation {
                law: Law::Mirror,
                quantity: "solve of the mirrored problem",
                got: 0.0,
                expected: 0.0,
                tolerance: 0.0,
            };
            push(v, case_problem, mirror_problem, Some(e.to_string()));
        }
    }

    // The f64 answer to the same (rounded) problem: the base of the probes, and the partner
    // of the f32-vs-f64 comparison.
    let s64 = if a.bits < 53 { inst.t64.solve(&gas64, &l64, &r64).ok() } else { Some(sw) };

    // Galilean invariance on an exact shift: the velocities and w on a common grid 2^q so
    // coarse that u_K + w is exact.
    let unit = if c_l + c_r > 0.0 { c_l + c_r } else { 1.0 + lp.u.abs() + rp.u.abs() };
    let w_raw = case.shift * unit;
    let big = lp.u.abs().max(rp.u.abs()).max(w_raw.abs()).max(f64::MIN_POSITIVE);
    let grid = 2f64.powi(big.log2().ceil() as i32 - (a.bits - 3));
    let (ul, ur, w) = (quantise(lp.u, grid), quantise(rp.u, grid), quantise(w_raw, grid));
    let vw = ul.abs() + ur.abs() + 2.0 * w.abs() + c_l + c_r;
    let (sigma_p, sigma_u) = match &s64 {
        Some(base) => probe(&inst.t64, &gas64, &lp, &rp, base, vw, claims.conservative),
        None => (f64::INFINITY, f64::INFINITY),
    };
    // The shifted problem must resolve both sound speeds: where the rounding (or the probes'
    // perturbation) of velocities at the scale V is not small against c_K, the shifted
    // frame cannot even represent u_K ± c_K, and solvers built on the wave speeds (HLL, HLLC)
    // lose the wave entirely there; the check is skipped (counted as unresolved).
    let resolved = [c_l, c_r].iter().all(|&c| c == 0.0 || a.eps.max(ETA) * vw <= c / 16.0);
    if !resolved {
        obs.unresolved = true;
    }
    if resolved && w != 0.0 && grid.is_finite() && grid > 0.0 {
        let (ql, qr) = (l.with_velocity(T::lit(ul)), r.with_velocity(T::lit(ur)));
        let (sl, sr) = (l.with_velocity(T::lit(ul + w)), r.with_velocity(T::lit(ur + w)));
        let base = if ul == lp.u && ur == rp.u { Ok(s) } else { sv.solve(&gas, &ql, &qr) };
        if let (Ok(x), Ok(y)) = (base, sv.solve(&gas, &sl, &sr)) {
            let (x, y) = (laws::widen_star(&x), laws::widen_star(&y));
            let (pa, pb) = (problem_of(&gas, &ql, &qr), Some(problem_of(&gas, &sl, &sr)));
            let tp = tol_p(a, g3, sigma_p, x.p, acc_p, conservative_scale(claims.conservative, &lp, &rp, vw));
            let tu = tol_u(a, g3, sigma_u, x.u, vw, acc_u);
            if let Err(v) = laws::close(Law::Galilean, "p*", y.p, x.p, tp)
                .and_then(|_| laws::close(Law::Galilean, "u*", y.u, x.u + w, tu))
            {
                push(v, pa, pb, None);
            }
        }
    }

    // Scaling invariance on an exact scaling: ρ × 4^i, p × 4^j, u × 2^(j−i).
    let (i, j) = case.scale;
    let (fa, fb, fv) = (4f64.powi(i), 4f64.powi(j), 2f64.powi(j - i));
    let in_range =
        |x: f64, f: f64| x == 0.0 || ((x * f).abs() >= 4096.0 * a.min_pos && (x * f).abs() <= a.max / 4096.0);
    let scalable = [(lp.rho, fa), (rp.rho, fa), (lp.p, fb), (rp.p, fb), (lp.u, fv), (rp.u, fv)]
        .iter()
        .all(|&(x, f)| in_range(x, f) && in_range(x, 1.0));
    if (i, j) != (0, 0)
        && scalable
        && let Some((xl, xr)) = laws::scaled(&gas, &l, &r, T::lit(fa), T::lit(fb))
        && let Ok(y) = sv.solve(&gas, &xl, &xr)
    {
        let y = laws::widen_star(&y);
        let cons = conservative_scale(claims.conservative, &lp, &rp, vel);
        let tp = fb * tol_p(a, g3, sigma_p, sw.p, acc_p, cons) + 4.0 * a.min_pos;
        let tu = fv * tol_u(a, g3, sigma_u, sw.u, vel, acc_u) + 4.0 * a.min_pos;
        let judge = |tp: f64, tu: f64| {
            laws::close(Law::Scaling, "p*", y.p, fb * sw.p, tp)
                .and_then(|_| laws::close(Law::Scaling, "u*", y.u, fv * sw.u, tu))
        };
        let mut verdict = judge(tp, tu);
        if verdict.is_err()
            && a.bits < 53
            && let Some(base) = &s64
        {
            // Each of the two answers may differ from the f64 answer by what T's own rounding
            // of the data moves it, which the η probes extrapolate linearly and a nonlinear
            // dependence escapes (p* ∝ (c_L + c_R − G7 Δu)^{G3} next to a vacuum, with that
            // difference below its rounding): the direct probes of the f32-vs-f64 law, asked
            // only where the linear tolerance did not suffice.
            let (dp, du) =
                probe_at(&inst.t64, &gas64, &lp, &rp, base, vel, claims.conservative, K_DIRECT * a.eps, &PATTERNS);
            verdict = judge(tp + 2.0 * fb * dp, tu + 2.0 * fv * du);
        }
        if let Err(v) = verdict {
            push(v, case_problem, Some(problem_of(&gas, &xl, &xr)), None);
        }
    }

    // Consistency: the left state on both sides.
    let twin = State::from_validated(l.rho(), l.u(), l.p(), l.c());
    if let Ok(c) = sv.solve(&gas, &l, &twin) {
        let (tp, tu) = if claims.exact_consistency || l.p() == T::zero() {
            (0.0, 0.0)
        } else {
            let ratio = if c_l > 0.0 { lp.u.abs() / c_l } else { 0.0 };
            let kinetic = lp.rho * lp.u * lp.u / lp.p;
            (16.0 * a.eps * (1.0 + g3 + kinetic) * (1.0 + ratio) * lp.p, 64.0 * a.eps * (lp.u.abs() + c_l))
        };
        if let Err(v) = laws::consistency(&l, &c, tp, tu) {
            push(v, case_problem, Some(problem_of(&gas, &l, &twin)), None);
        }
    }

    // Errors against the exact solver (f64, on the same rounded problem).
    if !claims.exact
        && let Ok(e) = Exact::<f64>::default().solve(&gas64, &l64, &r64)
    {
        obs.err_p = Some(if e.p > 0.0 {
            (sw.p - e.p).abs() / e.p
        } else if sw.p == 0.0 {
            0.0
        } else {
            1.0
        });
        let scale = c_l + c_r + (rp.u - lp.u).abs();
        obs.err_u = Some(if scale > 0.0 { (sw.u - e.u).abs() / scale } else { 0.0 });
    }

    // f32 against f64 on the same problem, within the sum of both answers' tolerances.
    if compare
        && a.bits < 53
        && let Some(x) = s64
    {
        let (acc_p64, acc_u64) = match (&bound, exact_ok) {
            (Some(b), true) => {
                let res = laws::residual(g, &lp, &rp, x.p.max(f64::MIN_POSITIVE));
                let rb = residual_bound(g, &lp, &rp, &res, x.p, a64);
                (rb / b.df, rb)
            }
            _ => (0.0, 0.0),
        };
        let cons = conservative_scale(claims.conservative, &lp, &rp, vel);
        // The f64 answers to the problem perturbed at f32's own rounding scale, in both
        // directions: the linear extrapolation from η of the other terms misses sensitivities
        // that are not linear at that scale (p* ∝ (c_L + c_R − G7 Δu)^{G3} next to a vacuum,
        // a threshold between η and ε away: vacuum generation, ANRS's and HLLC's switches).
        let (dp, du) = probe_at(&inst.t64, &gas64, &lp, &rp, &x, vel, claims.conservative, K_DIRECT * a.eps, &PATTERNS);
        let tp = tol_p(a, g3, sigma_p, x.p, acc_p, cons) + tol_p(a64, g3, sigma_p, x.p, acc_p64, cons) + 2.0 * dp;
        let tu = tol_u(a, g3, sigma_u, x.u, vel, acc_u) + tol_u(a64, g3, sigma_u, x.u, vel, acc_u64) + 2.0 * du;
        if !(tp <= ILL_CONDITIONED * x.p.abs()) && x.p != 0.0 {
            obs.ill_conditioned = true;
        }
        if let Err(v) = laws::close(Law::Precision, "p*", sw.p, x.p, tp)
            .and_then(|_| laws::close(Law::Precision, "u*", sw.u, x.u, tu))
        {
            found.push(Found {
                violation: v,
                problem: case_problem,
                partner: Some(case_problem),
                partner_precision: Some("f64"),
                message: None,
            });
        }
    }
    obs
}

/// Records the outcome of case `case` in `tally`.
pub(crate) fn record(tally: &mut Tally, case: &Case, precision: &'static str, obs: &Observed, found: &mut Vec<Found>) {
    if obs.unrepresentable {
        tally.unrepresentable += 1;
        return;
    }
    tally.cases += 1;
    if obs.not_representable {
        tally.not_representable += 1;
        tally.not_representable_by_family[case.family.index()] += 1;
    }
    tally.overflow += u64::from(obs.overflow);
    tally.non_finite += u64::from(obs.non_finite);
    tally.ill_conditioned += u64::from(obs.ill_conditioned);
    tally.unresolved += u64::from(obs.unresolved);
    if let Some(e) = obs.err_p {
        tally.err_p.add(e);
    }
    if let Some(e) = obs.err_u {
        tally.err_u.add(e);
    }
    if found.is_empty() {
        return;
    }
    tally.failures += 1;
    let mut seen = [false; Law::ALL.len()];
    for f in found.drain(..) {
        let law = f.violation.law.index();
        if seen[law] {
            continue;
        }
        seen[law] = true;
        tally.by_law[law] += 1;
        tally.keep(Failure {
            case: case.index,
            family: case.family,
            precision,
            violation: f.violation,
            problem: f.problem,
            partner: f.partner,
            partner_precision: f.partner_precision,
            message: f.message,
            shrunk: false,
        });
    }
}

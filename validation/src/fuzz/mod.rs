//! A property-based fuzzer for the Riemann solvers: the engine behind `gdisph fuzz riemann`.
//!
//! Each case is a Riemann problem drawn from a seeded mix of distributions, from easy to
//! pathological; every solver under test answers it in `f32`, `f64` or both, and the answer
//! is checked against the laws of [`gdisph_kernel::riemann::laws`]. Case k is a function of
//! (seed, k) alone (a counter-based generator, [`cases::case`]), the cases are checked in
//! parallel (rayon) and every count merges commutatively, so a run gives the same report
//! whatever the number of threads. A broken law is kept with the problem that broke it,
//! [`shrink`]s to a simpler problem that still breaks it, and prints as the `gdisph riemann`
//! command line that reproduces it ([`Problem::command`]).
//!
//! # The distributions
//!
//! γ is drawn from {7/5, 5/3, 4/3, 1.3, 1.2, 1.1, 3/2, 2, 3} for half of the cases and
//! γ − 1 log-uniformly from [1e-3, 4] for the other half. The states come from one of
//! ([`cases::FAMILIES`], weights in thousandths):
//!
//! | family | weight | states |
//! |---|---|---|
//! | `moderate` | 150 | ρ, p log-uniform in 10^[−3, 3], u = a·c, a uniform in [−2, 2] |
//! | `wide` | 200 | ρ, p log-uniform in 10^[−10, 10], a in [−4, 4] (vacuum generation included) |
//! | `extreme` | 50 | ρ, p log-uniform in 10^[−30, 30], a in [−4, 4] (mostly not representable in `f32`) |
//! | `strong-shock` | 80 | p_hi/p_lo = 10^[3, 12], p_lo in 10^[−6, 3], ρ in 10^[−2, 2], a in [−½, ½] |
//! | `collision` | 80 | moderate states, u_L − u_R = 10^[0, 2.5]·(c_L + c_R) |
//! | `strong-rarefaction` | 80 | moderate states, u_R − u_L = t·2(c_L + c_R)/(γ − 1), t in [0.3, 0.99] |
//! | `near-vacuum` | 60 | the same with t = 1 − 10^[−12, −1.5] |
//! | `vacuum-generation` | 40 | the same with t = 1 + 10^[−12, 0.5] |
//! | `vacuum-state` | 30 | a vacuum (ρ = p = 0) on one side (80 %) or both |
//! | `cold` | 40 | p = 0 (ρ > 0) on one side (70 %) or both |
//! | `equal` | 50 | identical `wide` states |
//! | `tiny-difference` | 100 | a state (±6 decades) and a copy perturbed by 10^[−15, −3] relative in each variable |
//! | `contact` | 40 | p_L = p_R, u_L = u_R, ρ in 10^[−6, 6] on each side |
//!
//! (the common velocity of the expansions and collisions is up to c_L + c_R). Each case also
//! draws the parameters of its invariance checks: a Galilean shift w = s·(c_L + c_R) with s
//! uniform in [−10, 10], and scaling exponents i, j uniform in {−5, …, 5}. The numbers are
//! drawn in `f64` and rounded once to the precision under test; a problem that does not
//! survive the rounding (a value or sound speed out of range) is counted as
//! `unrepresentable` and skipped.
//!
//! # The laws and their tolerances
//!
//! ε is the machine epsilon of the precision of the answer, G3 = 2γ/(γ − 1).
//!
//! - **No panic** (each case runs under `catch_unwind`, so a panic is reported, not fatal)
//!   **and no error for valid input**, except the documented [`RiemannError::Overflow`](gdisph_kernel::riemann::RiemannError::Overflow) of an
//!   approximate solver whose estimate leaves the float range, and an answer of the exact
//!   solver that is itself out of the range of `f32` (its `f64` answer shows it). Overflows are
//!   counted, not failed. So is [`RiemannError::NotRepresentable`](gdisph_kernel::riemann::RiemannError::NotRepresentable): a valid problem
//!   outside the domain the precision can solve even in the problem's own units
//!   (`gdisph_kernel::riemann::scale`: densities, pressures or sound speeds spanning more than
//!   about 2^84 ≈ 2e25 in `f32`), counted per family (`not_representable`), never a failure;
//!   a wrong number there would be one.
//! - **Finite** answers, and a finite sampled solution at ξ = 0 and inside each fan.
//! - **Positivity**: p* ≥ 0, ρ*_K ≥ 0, and ρ*_K > 0 behind a wave into a non-vacuum state
//!   at p* > 0 (unless the exact isentropic density is below the smallest normal number).
//! - **Wave structure**: the wave types agree with p* (shock ⟺ p* > p_K, no wave next to a
//!   vacuum); for the exact solver also head = tail for a shock and a rarefaction's head
//!   outside its tail, to K_ROUND·ε of the velocities plus the uncertainty of u* below.
//! - **Exact solver, residual**: |f(p*)| ≤ R with Toro's pressure function f evaluated
//!   independently in `f64` ([`laws::residual`](gdisph_kernel::riemann::laws::residual)) and
//!   R = K_RESIDUAL·ε·(|u_L| + |u_R| + 2(c_L + c_R)/(γ − 1) + |f_L| + |f_R| + p* f′(p*))
//!   plus K_CONVERGENCE·ε^{3/4}·p* f′(p*).
//!   The first term is the rounding: of the data (Δu to ε(|u_L| + |u_R|)), of f's terms
//!   (each of size |f_K| or, on a rarefaction branch 2c_K/(γ − 1)·(y − 1) with y ≤ 1,
//!   2c_K/(γ − 1)), and of p* itself (a relative error δ of p* moves f by δ·p* f′(p*)). The
//!   second is the convergence: the iteration stops when a Halley step changes p by at most
//!   the tolerance τ = ε^{1/4} relative, and the cubic convergence leaves an error of order
//!   τ³ = ε^{3/4} relative after that step (1.8e-12 in `f64`, 6e-6 in `f32`). Where p* = 0
//!   the root must lie below the smallest normal number: f there is ≥ −R.
//! - **Exact solver, Rankine–Hugoniot and isentropic relations** ([`laws::rankine_hugoniot`](gdisph_kernel::riemann::laws::rankine_hugoniot),
//!   [`laws::isentropic`](gdisph_kernel::riemann::laws::isentropic)) with a relative budget K_ROUND·ε + K_CONVERGENCE·ε^{3/4} (the star
//!   values are computed from p* in a few rounded operations, and the rarefaction's
//!   (p*/p_K)^{G1} by a second-order expansion in the last step, good to τ³) and u*
//!   uncertain by ½R (u* − u_K ∓ f_K(p*) = −½ f(p*) exactly).
//! - **Mirror symmetry**, bit for bit (documented for every solver).
//! - **Galilean invariance** on an *exact* shift: u_L, u_R and w are first rounded to a common
//!   grid 2^q so coarse that the sums u_K + w and the solvers' sums of them are exact, so
//!   that only the solver's own rounding at the larger velocities remains (the solvers whose
//!   p* depends on the velocities through u_R − u_L only give bit for bit the same p*). p*
//!   must agree within tol_p and u* + w within tol_u (below). The check needs the shifted
//!   frame to resolve both sound speeds, max(ε, η)·V ≤ c_K/16 (V below): beyond that u_K ± c_K
//!   is not even representable at the shifted velocities and the wave-speed solvers (HLL,
//!   HLLC) lose the wave; such cases are skipped and counted (`galilean_unresolved`).
//! - **Scaling invariance** on an *exact* scaling: ρ × 4^i, p × 4^j, u × 2^(j−i), so that the
//!   data, the sound speeds and every product and quotient of the solvers scale exactly, and
//!   only powers (TRRS's p_K^{G1}, the exact solver's p^{1/G3}) round differently; b·p* and
//!   √(b/a)·u* must agree within b·tol_p and √(b/a)·tol_u; in `f32`, where that fails,
//!   within it plus twice b (√(b/a)) times the change of the `f64` answer under the direct
//!   probes of the f32-against-f64 law below (each answer errs by what `f32`'s own rounding of
//!   the data moves it, which is not linear next to a vacuum).
//! - **Consistency**: identical states give that state, bit for bit for the solvers that
//!   claim it (exact, PVRS, ANRS: their formulas reduce exactly) and for cold states; within
//!   16ε(1 + G3 + ρu²/p)(1 + |u|/c)·p and 64ε(|u| + c) for the others (TRRS's p* = (p^{G1})^{G3}
//!   amplifies the rounding of the power by G3; HLL-type p* = (γ − 1)(E − ½ρu²) that of E by
//!   ρu²/p, and their wave speeds u ∓ c are rounded relative to |u|, not c).
//! - **f32 against f64** (`Precisions::Both`): the `f32` answer to the `f32`-rounded problem
//!   against the `f64` answer to the same problem, within the sum of the two precisions'
//!   tol_p and tol_u, plus twice the largest change of the `f64` answer under four direct
//!   probes at `f32`'s own rounding scale (the perturbations of the probes below with η =
//!   K_DIRECT·ε_f32, [`K_DIRECT`] = 4, in both signs of each pattern). The linear extrapolation
//!   from η = 2^−30 of the probed sensitivity misses what is not linear between η and ε: next to
//!   a vacuum TRRS's p* ∝ (c_L + c_R − G7 Δu)^{G3} (an `f32` p* of 1e-35 where `f64` finds a
//!   vacuum), and thresholds that `f32`'s rounding crosses and η does not (vacuum generation,
//!   ANRS's and HLLC's switches, where an answer jumps by O(p)). Where that sum exceeds 1 % of
//!   p* the case is ill-conditioned: counted, and in effect not flagged.
//!
//! The comparison tolerances need the problem's conditioning, which depends on the solver (a
//! near-vacuum p* is a small difference of large terms; HLL's p* cancels the kinetic energy;
//! ANRS and HLLC switch formula at thresholds). It is measured, not guessed: two probes solve
//! the problem in `f64` with the densities perturbed by ±η relative and the velocities and
//! sound speeds by ±η·V (η = 2^−30, V = |u_L| + |u_R| + 2|w| + c_L + c_R: the scale at which
//! the shifted problem's velocity-like quantities are rounded), giving the sensitivities
//! σ_p = max|Δp*|/η and σ_u = max|Δu*|/η. A solver whose rounding errors are equivalent to
//! perturbing its data by a few ε (backward stability, which every formula here has) then
//! errs by about ε·σ, so
//!
//! tol_p = K_PROBE·ε·σ_p + K_ROUND·ε·((1 + G3)·|p*| + P) + 2·acc_p + 4·min_normal,
//! tol_u = K_PROBE·ε·σ_u + K_ROUND·ε·(1 + G3)·(|u*| + V) + 2·acc_u + 4·min_normal,
//!
//! where the second terms are the direct rounding of the answer (a power amplifies it by at
//! most G3; for the conservative solvers, whose p* is a difference of terms of size
//! P = p_L + p_R + (ρ_L + ρ_R)·V², also that absolute rounding, which survives where p* is
//! clamped at 0 and the probes see nothing; P = 0 for the others), acc_p = R/f′(p*) and acc_u = R are the exact solver's accuracy (0 for the
//! others, whose formulas do not iterate), and the floor covers subnormal answers. Near a
//! threshold a probe that crosses it makes σ huge and the check vacuous there, as it should
//! be: the two answers may legitimately come from different formulas. K_PROBE = K_ROUND = 32
//! ([`K_PROBE`], [`K_ROUND`]) cover the probes seeing two of the six directions and the
//! accumulation over a solve's operations; over 10^8 cases the largest ratio of a difference
//! to its tolerance is reported by the README's fuzzing section.
//!
//! # Statistics
//!
//! For every approximate solver the relative error of p* against the exact solver (`f64`, on
//! the same rounded problem) and the error of u* relative to c_L + c_R + |u_R − u_L| (a
//! Galilean- and scale-invariant velocity scale) are histogrammed: their maximum, median and
//! 99th percentile are reported, not asserted. For the exact solver itself the p* error is the
//! Newton estimate |f(p*)|/(p* f′(p*)) of its distance to the root.

pub mod cases;
mod check;
pub mod invalid;
pub mod merge;
mod stats;
#[cfg(test)]
mod tests;

pub use cases::{Case, Family};
pub use check::{ETA, K_CONVERGENCE, K_DIRECT, K_PROBE, K_RESIDUAL, K_ROUND};
pub use stats::{Failure, Histogram, KEEP_PER_LAW, Problem, Tally};

use crate::shard::Shard;
use check::{Found, Instances, Observed, Pick};
use gdisph_kernel::Real;
use gdisph_kernel::riemann::laws::{Law, Violation};
use gdisph_kernel::riemann::{AnySolver, RiemannSolver, SolverKind};
use rayon::prelude::*;
use std::panic::{self, AssertUnwindSafe};
use std::time::{Duration, Instant};

/// What a solver claims, and so which laws are checked on it beyond those every solver obeys.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Claims {
    /// The solver is exact: the pressure-function laws (residual, Rankine–Hugoniot,
    /// isentropic relations, an ordered fan) apply.
    pub exact: bool,
    /// Identical states give that state bit for bit.
    pub exact_consistency: bool,
    /// The solver may return `Overflow` for valid input when its estimate leaves the float
    /// range.
    pub may_overflow: bool,
    /// The solver works in conserved variables (ρ, ρu, E): its p* carries the rounding of
    /// E = ½ρu² + p/(γ − 1), ε·½ρu² in pressure units, which a fast frame makes far larger
    /// than p (HLL, HLLC). Its sensitivity probes perturb p by that much too.
    pub conservative: bool,
}

impl Claims {
    /// What the library's solver `kind` claims (its documentation).
    pub fn of(kind: SolverKind) -> Self {
        match kind {
            SolverKind::Exact => {
                Claims { exact: true, exact_consistency: true, may_overflow: false, conservative: false }
            }
            SolverKind::Pvrs | SolverKind::Anrs => {
                Claims { exact: false, exact_consistency: true, may_overflow: true, conservative: false }
            }
            SolverKind::Trrs | SolverKind::Tsrs => {
                Claims { exact: false, exact_consistency: false, may_overflow: true, conservative: false }
            }
            SolverKind::Hll | SolverKind::Hllc => {
                Claims { exact: false, exact_consistency: false, may_overflow: true, conservative: true }
            }
        }
    }
}

/// A solver under test, in both precisions.
///
/// The library's solvers are tested through [`SolverKind`]; a test can implement this for a
/// solver of its own (a deliberately broken one, to see that the fuzzer catches it).
pub trait Solver: Sync {
    /// The solver in precision `T`.
    type Of<T: Real>: RiemannSolver<T>;
    /// The name `gdisph riemann --solver` takes.
    fn name(&self) -> &str;
    /// What it claims.
    fn claims(&self) -> Claims;
    /// The solver in precision `T`.
    fn of<T: Real>(&self) -> Self::Of<T>;
}

impl Solver for SolverKind {
    type Of<T: Real> = AnySolver<T>;

    fn name(&self) -> &str {
        SolverKind::name(*self)
    }

    fn claims(&self) -> Claims {
        Claims::of(*self)
    }

    fn of<T: Real>(&self) -> AnySolver<T> {
        self.solver()
    }
}

/// The precisions a run checks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Precisions {
    /// `f32` only.
    F32,
    /// `f64` only.
    F64,
    /// Both, and `f32` against `f64`.
    Both,
}

impl Precisions {
    /// The precisions' names, in the order they run.
    pub fn names(self) -> &'static [&'static str] {
        match self {
            Precisions::F32 => &["f32"],
            Precisions::F64 => &["f64"],
            Precisions::Both => &["f64", "f32"],
        }
    }
}

/// A fuzz run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Config {
    /// The seed.
    pub seed: u64,
    /// How many cases (each solved by every solver in every precision).
    pub cases: u64,
    /// The precisions.
    pub precisions: Precisions,
    /// Stop after the first batch of cases that ends after this long.
    pub time_limit: Option<Duration>,
    /// Cases per batch (the granularity of the time limit and the progress).
    pub batch: u64,
    /// The slice of the `cases` cases this run checks ([`Shard::range`]: a contiguous
    /// block); [`merge::merge`] puts the shards' reports back together.
    pub shard: Shard,
}

impl Config {
    /// `cases` cases of `seed` in `precisions`, no time limit, batches of 2^16 cases.
    pub fn new(seed: u64, cases: u64, precisions: Precisions) -> Self {
        Self { seed, cases, precisions, time_limit: None, batch: 1 << 16, shard: Shard::WHOLE }
    }
}

/// One solver's results.
#[derive(Clone, Debug, PartialEq)]
pub struct SolverReport {
    /// The solver's name.
    pub name: String,
    /// Its tally per precision, in [`Precisions::names`] order.
    pub tallies: Vec<(&'static str, Tally)>,
}

impl SolverReport {
    /// The tallies of every precision merged.
    pub fn combined(&self) -> Tally {
        let mut t = Tally::default();
        for (_, x) in &self.tallies {
            t.merge(x.clone());
        }
        t.finish();
        t
    }

    /// Every kept failure, in precision order then case order.
    pub fn failures(&self) -> impl Iterator<Item = &Failure> {
        self.tallies.iter().flat_map(|(_, t)| t.kept.iter())
    }
}

/// The results of a run.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// The seed.
    pub seed: u64,
    /// Cases drawn (fewer than the shard's if the time limit stopped the run).
    pub cases: u64,
    /// The cases of the whole run, every shard together ([`Config::cases`]).
    pub requested: u64,
    /// The shard this report covers ([`Shard::WHOLE`] for an unsharded or merged run).
    pub shard: Shard,
    /// Whether the time limit stopped the run.
    pub time_limit_reached: bool,
    /// Wall-clock time of the run.
    pub elapsed: Duration,
    /// Per solver, in the order given.
    pub solvers: Vec<SolverReport>,
}

impl Report {
    /// Cases (over every solver and precision) in which a law broke.
    pub fn failures(&self) -> u64 {
        self.solvers.iter().flat_map(|s| s.tallies.iter()).map(|(_, t)| t.failures).sum()
    }

    /// Solves of the cases' problems (each case by each solver in each precision), not
    /// counting the checks' own solves.
    pub fn solved(&self) -> u64 {
        self.solvers.iter().flat_map(|s| s.tallies.iter()).map(|(_, t)| t.cases).sum()
    }
}

/// The message of a panic payload.
fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "panic".to_owned())
}

/// Checks one case under `catch_unwind`: a panic becomes a [`Law::Panic`] finding.
fn guarded<S: Solver, T: Real>(
    solver: &S,
    inst: &Instances<S>,
    case: &Case,
    compare: bool,
    found: &mut Vec<Found>,
) -> Observed
where
    Instances<S>: Pick<T, S>,
{
    match panic::catch_unwind(AssertUnwindSafe(|| check::check::<S, T>(solver, inst, case, compare, found))) {
        Ok(obs) => obs,
        Err(payload) => {
            let violation = Violation { law: Law::Panic, quantity: "solve", got: 0.0, expected: 0.0, tolerance: 0.0 };
            let problem = Problem { gamma: case.gamma, left: case.left, right: case.right };
            let message = Some(panic_message(payload.as_ref()));
            found.push(Found { violation, problem, partner: None, partner_precision: None, message });
            Observed { solved: true, ..Observed::default() }
        }
    }
}

/// The cases [start, end) of `seed` for one solver in precision `T`, into a tally.
fn run_range<S: Solver, T: Real>(solver: &S, seed: u64, start: u64, end: u64, compare: bool) -> Tally
where
    Instances<S>: Pick<T, S>,
{
    let inst = Instances { t32: solver.of::<f32>(), t64: solver.of::<f64>() };
    let mut tally = Tally::default();
    let mut found = Vec::new();
    for k in start..end {
        let case = cases::case(seed, k);
        found.clear();
        let obs = guarded::<S, T>(solver, &inst, &case, compare, &mut found);
        check::record(&mut tally, &case, T::NAME, &obs, &mut found);
    }
    tally
}

/// Cases per parallel work item.
const CHUNK: u64 = 1024;

/// The cases [start, end) in parallel chunks.
fn run_parallel<S: Solver, T: Real>(
    solver: &S,
    seed: u64,
    start: u64,
    end: u64,
    compare: bool,
    progress: &(dyn Fn(u64) + Sync),
) -> Tally
where
    Instances<S>: Pick<T, S>,
{
    let chunks: Vec<(u64, u64)> = (start..end).step_by(CHUNK as usize).map(|a| (a, (a + CHUNK).min(end))).collect();
    let mut tally = chunks
        .into_par_iter()
        .map(|(a, b)| {
            let t = run_range::<S, T>(solver, seed, a, b, compare);
            progress(b - a);
            t
        })
        .reduce(Tally::default, |mut x, y| {
            x.merge(y);
            x
        });
    tally.finish();
    tally
}

/// Runs the fuzzer: every case of `config` through every solver of `solvers`, in the current
/// rayon pool. `progress` is told how many (case, solver, precision) checks completed, as
/// they complete.
pub fn run<S: Solver>(solvers: &[S], config: &Config, progress: &(dyn Fn(u64) + Sync)) -> Report {
    let start = Instant::now();
    let names = config.precisions.names();
    let compare = config.precisions == Precisions::Both;
    let mut reports: Vec<SolverReport> = solvers
        .iter()
        .map(|s| SolverReport {
            name: s.name().to_owned(),
            tallies: names.iter().map(|&n| (n, Tally::default())).collect(),
        })
        .collect();
    let slice = config.shard.range(config.cases);
    let mut done = slice.start;
    let mut time_limit_reached = false;
    while done < slice.end {
        if config.time_limit.is_some_and(|limit| start.elapsed() >= limit) {
            time_limit_reached = true;
            break;
        }
        let end = (done + config.batch.max(1)).min(slice.end);
        for (solver, report) in solvers.iter().zip(&mut reports) {
            for (name, tally) in &mut report.tallies {
                let t = if *name == "f32" {
                    run_parallel::<S, f32>(solver, config.seed, done, end, compare, progress)
                } else {
                    run_parallel::<S, f64>(solver, config.seed, done, end, compare, progress)
                };
                tally.merge(t);
            }
        }
        done = end;
    }
    for r in &mut reports {
        for (_, t) in &mut r.tallies {
            t.finish();
        }
    }
    Report {
        seed: config.seed,
        cases: done - slice.start,
        requested: config.cases,
        shard: config.shard,
        time_limit_reached,
        elapsed: start.elapsed(),
        solvers: reports,
    }
}

/// Checks one case with `solver` in `precision` (`"f32"` or `"f64"`; `compare`: also f32
/// against f64) and returns the broken laws, one failure per law.
pub fn check_case<S: Solver>(solver: &S, case: &Case, precision: &str, compare: bool) -> Vec<Failure> {
    let inst = Instances { t32: solver.of::<f32>(), t64: solver.of::<f64>() };
    let mut found = Vec::new();
    let mut tally = Tally::default();
    if precision == "f32" {
        let obs = guarded::<S, f32>(solver, &inst, case, compare, &mut found);
        check::record(&mut tally, case, "f32", &obs, &mut found);
    } else {
        let obs = guarded::<S, f64>(solver, &inst, case, compare, &mut found);
        check::record(&mut tally, case, "f64", &obs, &mut found);
    }
    tally.kept
}

/// `x` rounded to `digits` significant decimal digits.
fn round_significant(x: f64, digits: usize) -> f64 {
    format!("{:.*e}", digits.saturating_sub(1), x).parse().unwrap_or(x)
}

/// The simplest problem found that still breaks the same law as `failure` (case
/// `failure.case` of `seed`): each number in turn (γ, the states, the Galilean shift) is
/// replaced by a simpler value — 0 for a velocity, 1 for a density or pressure, 1.4 or 2
/// for γ — or else rounded to the fewest significant digits, 1 to 16, that keep the law
/// broken; the scaling exponents are moved towards 0; the passes repeat until nothing
/// changes. The returned failure is that of the simplest problem (`shrunk` set if it changed).
pub fn shrink<S: Solver>(solver: &S, seed: u64, failure: &Failure, compare: bool) -> Failure {
    let law = failure.violation.law;
    let precision = failure.precision;
    let fails = |c: &Case| check_case(solver, c, precision, compare).into_iter().find(|f| f.violation.law == law);
    let mut best = cases::case(seed, failure.case);
    let Some(mut best_failure) = fails(&best) else { return failure.clone() };
    let get = |c: &Case, i: usize| match i {
        0 => c.gamma,
        1..=3 => c.left[i - 1],
        4..=6 => c.right[i - 4],
        _ => c.shift,
    };
    let set = |c: &mut Case, i: usize, x: f64| match i {
        0 => c.gamma = x,
        1..=3 => c.left[i - 1] = x,
        4..=6 => c.right[i - 4] = x,
        _ => c.shift = x,
    };
    let mut changed_any = false;
    for _pass in 0..4 {
        let mut changed = false;
        for i in 0..8 {
            let x = get(&best, i);
            let simple: &[f64] = match i {
                0 => &[1.4, 2.0],
                2 | 5 | 7 => &[0.0],
                _ => &[1.0],
            };
            // Simple values first, then x rounded to fewer significant digits than it has.
            let digits = (1..=17).find(|&d| round_significant(x, d).to_bits() == x.to_bits()).unwrap_or(17);
            let candidates = simple.iter().copied().chain((1..digits).map(|d| round_significant(x, d)));
            for y in candidates {
                if y.to_bits() == x.to_bits() {
                    continue;
                }
                let mut c = best;
                set(&mut c, i, y);
                if let Some(f) = fails(&c) {
                    best = c;
                    best_failure = f;
                    changed = true;
                    break;
                }
            }
        }
        for target in [(0, best.scale.1), (best.scale.0, 0), (best.scale.0 / 2, best.scale.1 / 2)] {
            if target != best.scale {
                let mut c = best;
                c.scale = target;
                if let Some(f) = fails(&c) {
                    best = c;
                    best_failure = f;
                    changed = true;
                }
            }
        }
        changed_any |= changed;
        if !changed {
            break;
        }
    }
    best_failure.shrunk = changed_any;
    best_failure
}

/// A state's (ρ, u, p) widened to `f64`.
pub(crate) fn check_widen<T: Real>(s: &gdisph_kernel::riemann::State<T>) -> [f64; 3] {
    let p = gdisph_kernel::riemann::laws::widen(s);
    [p.rho, p.u, p.p]
}

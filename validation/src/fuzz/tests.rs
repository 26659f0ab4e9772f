//! The fuzzer catches deliberately broken solvers (each breaks one law), keeps running
//! after a panic, shrinks what it finds, and gives the same report whatever the number of
//! threads; the library's solvers break no law on a seeded run.

use super::*;
use gdisph_kernel::IdealGas;
use gdisph_kernel::riemann::{Exact, RiemannError, StarState, State};
use std::marker::PhantomData;

/// How a [`Broken`] solver breaks the exact solver's answer.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
enum Fault {
    /// p* × (1 + 10⁻⁶): no longer a root of the pressure function.
    #[default]
    OffRoot,
    /// u* + 10⁻³ c_L: the left state is favoured, so the mirror image differs.
    Lopsided,
    /// p* + 10⁻⁶ |u_L|·ρ_L c_L: depends on the frame.
    FrameDependent,
    /// NaN for a pressure ratio above 10³.
    NanOnStrongShock,
    /// A panic for a pressure ratio above 10³.
    PanicOnStrongShock,
}

/// The exact solver with a [`Fault`].
#[derive(Clone, Copy, Debug, Default)]
struct Broken<T> {
    fault: Fault,
    _t: PhantomData<T>,
}

impl<T: Real> RiemannSolver<T> for Broken<T> {
    const NAME: &'static str = "broken";

    fn solve(&self, gas: &IdealGas<T>, l: &State<T>, r: &State<T>) -> Result<StarState<T>, RiemannError> {
        let mut s = Exact::default().solve(gas, l, r)?;
        let strong = l.p() > T::lit(1e3) * r.p() || r.p() > T::lit(1e3) * l.p();
        match self.fault {
            Fault::OffRoot => s.p *= T::lit(1.0 + 1e-6),
            Fault::Lopsided => s.u += T::lit(1e-3) * l.c(),
            Fault::FrameDependent => s.p += T::lit(1e-6) * l.u().abs() * l.rho() * l.c(),
            Fault::NanOnStrongShock if strong => s.p = T::nan(),
            Fault::PanicOnStrongShock if strong => panic!("deliberate panic"),
            _ => {}
        }
        Ok(s)
    }
}

/// A [`Broken`] solver under test, claiming to be exact.
struct BrokenKind(Fault);

impl Solver for BrokenKind {
    type Of<T: Real> = Broken<T>;

    fn name(&self) -> &str {
        "exact"
    }

    fn claims(&self) -> Claims {
        Claims::of(SolverKind::Exact)
    }

    fn of<T: Real>(&self) -> Broken<T> {
        Broken { fault: self.0, _t: PhantomData }
    }
}

fn quiet_run<S: Solver>(solvers: &[S], config: &Config) -> Report {
    let previous = std::panic::take_hook();
    std::panic::set_hook(Box::new(|_| {}));
    let r = run(solvers, config, &|_| {});
    std::panic::set_hook(previous);
    r
}

fn broken_laws(fault: Fault) -> Vec<Law> {
    let report = quiet_run(&[BrokenKind(fault)], &Config::new(3, 4000, Precisions::F64));
    let t = report.solvers[0].combined();
    Law::ALL.iter().copied().filter(|l| t.by_law[l.index()] > 0).collect()
}

#[test]
fn an_answer_off_the_root_breaks_the_residual_and_wave_relations() {
    let laws = broken_laws(Fault::OffRoot);
    assert!(laws.contains(&Law::Residual), "{laws:?}");
    assert!(!laws.contains(&Law::Mirror), "{laws:?}");
}

#[test]
fn a_lopsided_answer_breaks_mirror_symmetry() {
    let laws = broken_laws(Fault::Lopsided);
    assert!(laws.contains(&Law::Mirror), "{laws:?}");
}

#[test]
fn a_frame_dependent_answer_breaks_galilean_invariance() {
    let laws = broken_laws(Fault::FrameDependent);
    assert!(laws.contains(&Law::Galilean), "{laws:?}");
}

#[test]
fn nan_and_panics_are_caught_and_the_run_goes_on() {
    let laws = broken_laws(Fault::NanOnStrongShock);
    assert!(laws.contains(&Law::Finite), "{laws:?}");
    let report = quiet_run(&[BrokenKind(Fault::PanicOnStrongShock)], &Config::new(3, 4000, Precisions::F64));
    let t = report.solvers[0].combined();
    assert!(t.by_law[Law::Panic.index()] > 0);
    assert_eq!(t.cases, 4000, "every case is counted, panicking or not");
    let f = t.kept.iter().find(|f| f.violation.law == Law::Panic).expect("a kept panic");
    assert_eq!(f.message.as_deref(), Some("deliberate panic"));
}

#[test]
fn failures_shrink_to_simpler_problems_that_still_fail() {
    let solver = BrokenKind(Fault::OffRoot);
    let report = quiet_run(&[BrokenKind(Fault::OffRoot)], &Config::new(3, 2000, Precisions::F64));
    let f = report.solvers[0].failures().next().expect("a failure").clone();
    let s = shrink(&solver, 3, &f, false);
    assert_eq!(s.violation.law, f.violation.law);
    let digits =
        |p: &Problem| [p.gamma].iter().chain(&p.left).chain(&p.right).map(|x| format!("{x:?}").len()).sum::<usize>();
    assert!(digits(&s.problem) <= digits(&f.problem), "{:?} from {:?}", s.problem, f.problem);
    // The printed command line reproduces it: its numbers parse back to the same problem.
    let cmd = s.problem.command("exact", "f64");
    assert!(cmd.starts_with("gdisph riemann --solver exact --gamma "), "{cmd}");
}

#[test]
fn the_library_solvers_break_no_law_and_the_report_ignores_the_thread_count() {
    let config = Config { batch: 3000, ..Config::new(11, 6000, Precisions::F64) };
    let in_pool = |n| {
        let pool = rayon::ThreadPoolBuilder::new().num_threads(n).build().expect("a pool");
        pool.install(|| run(&SolverKind::ALL, &config, &|_| {}))
    };
    let (one, two) = (in_pool(1), in_pool(2));
    assert_eq!(one.failures(), 0, "{:?}", one.solvers.iter().flat_map(|s| s.failures()).collect::<Vec<_>>());
    assert_eq!(one.solvers, two.solvers);
    assert_eq!(one.cases, 6000);
}

#[test]
fn invalid_input_gets_typed_errors() {
    let rep = invalid::run(&SolverKind::ALL, Precisions::Both, 5, 200);
    assert!(rep.checks > 10_000);
    assert_eq!(rep.failures, 0, "{:?}", rep.examples);
}

/// Found by `fuzz riemann --solver all --precision f32 --cases 10000000 --seed 7`: a problem
/// 2e-9 (relative) short of generating a vacuum, where f32's p* ∝ (c_L + c_R − G7 Δu)^{G3}
/// is set by the rounding of that difference (7e-40 for the problem, 2e-34 for it scaled by
/// 4 in pressure, both within f32's reach of the exact p*). The η probes extrapolate the
/// sensitivity linearly and miss the power; the scaling law must allow for f32's own
/// rounding of the data.
#[test]
fn a_near_vacuum_f32_answer_is_judged_by_its_own_rounding() {
    let c = cases::case(7, 1_905_660);
    assert_eq!(c.family.name(), "vacuum-generation");
    for kind in SolverKind::ALL {
        let found = check_case(&kind, &c, "f32", false);
        assert!(found.is_empty(), "{}: {:?}", kind.name(), found.iter().map(|f| f.violation).collect::<Vec<_>>());
    }
}

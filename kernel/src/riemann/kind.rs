//! Run-time selection of a solver: [`SolverKind`], [`SolverVisitor`] and [`AnySolver`].

use super::{Anrs, Exact, Flux, Hll, Hllc, Pvrs, RiemannError, RiemannSolver, StarState, State, Trrs, Tsrs};
use crate::{IdealGas, Real};

crate::registry! {
    /// The solvers by name, for run-time selection (command lines, snapshots, drivers).
    ///
    /// Hot loops should not match on this: use [`SolverKind::visit`] to turn the choice into one
    /// monomorphised call, or [`AnySolver`] where a single non-generic type is wanted.
    pub enum SolverKind: "Riemann solver" {
        /// [`Exact`].
        Exact = "exact" => Exact<T>,
        /// [`Hll`].
        Hll = "hll" => Hll,
        /// [`Hllc`].
        Hllc = "hllc" => Hllc,
        /// [`Pvrs`].
        Pvrs = "pvrs" => Pvrs,
        /// [`Trrs`].
        Trrs = "trrs" => Trrs,
        /// [`Tsrs`].
        Tsrs = "tsrs" => Tsrs,
        /// [`Anrs`].
        Anrs = "anrs" => Anrs,
    }
    /// Any solver, with its parameters, as one type: `solve` and `flux` dispatch with a `match`.
    ///
    /// For drivers that must not be monomorphised over every solver (one code path, the solver
    /// chosen at run time); the branch is perfectly predictable in a loop, but it keeps the
    /// solver from being inlined into the caller. `NAME` is `"any"`; [`AnySolver::kind`] tells
    /// which solver it holds. The default is the default [`Exact`] solver.
    ///
    /// ```
    /// use gdisph_kernel::IdealGas;
    /// use gdisph_kernel::riemann::{AnySolver, Hllc, RiemannSolver, Side, SolverKind, State};
    ///
    /// let gas = IdealGas::new(1.4_f64).unwrap();
    /// let l = State::new(&gas, Side::Left, 1.0, 0.0, 1.0).unwrap();
    /// let r = State::new(&gas, Side::Right, 0.125, 0.0, 0.1).unwrap();
    /// let any: AnySolver<f64> = "hllc".parse::<SolverKind>().unwrap().solver();
    /// assert_eq!(any.solve(&gas, &l, &r), Hllc::default().solve(&gas, &l, &r));
    /// assert_eq!(any.kind(), SolverKind::Hllc);
    /// ```
    any AnySolver<T: Real> dispatch dispatch_solver with $;
}

/// A generic computation to run with a solver chosen at run time (see [`SolverKind::visit`]).
pub trait SolverVisitor<T: Real> {
    /// What the computation returns.
    type Output;
    /// Run the computation with the concrete solver `solver`.
    fn visit<S: RiemannSolver<T>>(self, solver: S) -> Self::Output;
}

impl SolverKind {
    /// Run `visitor` with this solver, default-constructed.
    ///
    /// ```
    /// use gdisph_kernel::IdealGas;
    /// use gdisph_kernel::riemann::{RiemannSolver, Side, SolverKind, SolverVisitor, State};
    ///
    /// struct StarPressure<'a>(&'a IdealGas<f64>, State<f64>, State<f64>);
    /// impl SolverVisitor<f64> for StarPressure<'_> {
    ///     type Output = f64;
    ///     fn visit<S: RiemannSolver<f64>>(self, s: S) -> f64 {
    ///         s.solve(self.0, &self.1, &self.2).unwrap().p
    ///     }
    /// }
    /// let gas = IdealGas::new(1.4).unwrap();
    /// let l = State::new(&gas, Side::Left, 1.0, 0.0, 1.0).unwrap();
    /// let r = State::new(&gas, Side::Right, 0.125, 0.0, 0.1).unwrap();
    /// for kind in SolverKind::ALL {
    ///     let p = kind.visit(StarPressure(&gas, l, r));
    ///     assert!(p > 0.1 && p < 1.0, "{kind}: {p}");
    /// }
    /// ```
    pub fn visit<T: Real, V: SolverVisitor<T>>(self, visitor: V) -> V::Output {
        dispatch_solver!(self.solver::<T>(), |s| visitor.visit(s))
    }

    /// This solver, default-constructed, as an [`AnySolver`].
    pub fn solver<T: Real>(self) -> AnySolver<T> {
        match self {
            SolverKind::Exact => AnySolver::Exact(Exact::default()),
            SolverKind::Hll => AnySolver::Hll(Hll::default()),
            SolverKind::Hllc => AnySolver::Hllc(Hllc::default()),
            SolverKind::Pvrs => AnySolver::Pvrs(Pvrs),
            SolverKind::Trrs => AnySolver::Trrs(Trrs),
            SolverKind::Tsrs => AnySolver::Tsrs(Tsrs),
            SolverKind::Anrs => AnySolver::Anrs(Anrs),
        }
    }
}

impl<T: Real> Default for AnySolver<T> {
    fn default() -> Self {
        AnySolver::Exact(Exact::default())
    }
}

impl<T: Real> From<SolverKind> for AnySolver<T> {
    fn from(kind: SolverKind) -> Self {
        kind.solver()
    }
}

impl<T: Real> RiemannSolver<T> for AnySolver<T> {
    const NAME: &'static str = "any";

    #[inline]
    fn solve(&self, gas: &IdealGas<T>, left: &State<T>, right: &State<T>) -> Result<StarState<T>, RiemannError> {
        dispatch_solver!(self, |s| s.solve(gas, left, right))
    }

    #[inline]
    fn pressure_velocity(&self, gas: &IdealGas<T>, left: &State<T>, right: &State<T>) -> Result<(T, T), RiemannError> {
        dispatch_solver!(self, |s| s.pressure_velocity(gas, left, right))
    }

    #[inline]
    fn flux(&self, gas: &IdealGas<T>, left: &State<T>, right: &State<T>) -> Result<Flux<T>, RiemannError> {
        dispatch_solver!(self, |s| s.flux(gas, left, right))
    }
}

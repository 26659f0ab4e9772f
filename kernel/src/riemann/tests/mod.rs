//! Tests of the Riemann solvers: Toro's tables, the exact solver's physics, sampling, the
//! approximate solvers' guarantees, and properties of every solver (mirror symmetry,
//! Galilean and scaling invariance, consistency, robustness) as property tests.

extern crate std;

use super::*;
use crate::{IdealGas, Real};
use std::vec;
use std::vec::Vec;

mod approximate;
mod exact;
mod properties;
mod representable;
mod sampling;
mod selection;
mod toro;

/// The gas with adiabatic index `g`.
fn gas<T: Real>(g: f64) -> IdealGas<T> {
    IdealGas::new(T::lit(g)).unwrap()
}

/// A state from f64 values, rounded to `T`.
fn st<T: Real>(gas: &IdealGas<T>, side: Side, rho: f64, u: f64, p: f64) -> State<T> {
    State::new(gas, side, T::lit(rho), T::lit(u), T::lit(p)).unwrap()
}

/// The left and right states of a primitive pair.
fn pair<T: Real>(gas: &IdealGas<T>, l: Primitive<f64>, r: Primitive<f64>) -> (State<T>, State<T>) {
    (st(gas, Side::Left, l.rho, l.u, l.p), st(gas, Side::Right, r.rho, r.u, r.p))
}

/// Every solver's answer for one problem.
fn solve_all<T: Real>(
    gas: &IdealGas<T>,
    l: &State<T>,
    r: &State<T>,
) -> Vec<(SolverKind, Result<StarState<T>, RiemannError>)> {
    SolverKind::ALL.iter().map(|&k| (k, k.solver::<T>().solve(gas, l, r))).collect()
}

/// Toro's pressure function, independent of the solvers (shared with the fuzzer).
use super::laws::pressure_function;

/// f(p) = f_L + f_R + Δu, and the scale of its terms ([`laws::Residual::scale`]).
fn residual(g: f64, l: Primitive<f64>, r: Primitive<f64>, p: f64) -> (f64, f64) {
    let res = laws::residual(g, &l, &r, p);
    (res.f, res.scale(g))
}

/// p* by plain bisection on the independent pressure function ([`laws::reference_p_star`]).
fn reference_p_star(g: f64, l: Primitive<f64>, r: Primitive<f64>) -> f64 {
    laws::reference_p_star(g, &l, &r)
}

/// |a − b| ≤ tol·scale.
#[track_caller]
fn assert_close(what: &str, a: f64, b: f64, tol: f64, scale: f64) {
    assert!(
        (a - b).abs() <= tol * scale,
        "{what}: {a:e} vs {b:e} (diff {:e}, allowed {:e})",
        (a - b).abs(),
        tol * scale
    );
}

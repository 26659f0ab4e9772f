//! Toro's five Riemann problems with every solver, in f64 and f32: the star pressure and
//! velocity each solver gives beside Toro's exact values (Toro 2009 Tables 4.1 and 4.3, kept in
//! `riemann::reference`).
//!
//! The approximate solvers are not expected to match Toro's table; the exact one is, to the
//! printed digits. The columns show how far each approximation is from the exact star state
//! on problems from a gentle rarefaction–shock pair (Test 1) to a near-vacuum (Test 2) and
//! pressure ratios of 10⁵ (Tests 3–5), which is what an SPH pair loop feeds them.
//!
//! ```sh
//! cargo run --release -p gdisph-kernel --example toro_star_states
//! ```

use gdisph_kernel::riemann::reference::{TORO_GAMMA, TORO_TESTS, ToroTest};
use gdisph_kernel::riemann::{RiemannSolver, Side, SolverKind, SolverVisitor, State};
use gdisph_kernel::{IdealGas, Real};

/// The (p*, u*) of one problem with the solver it is visited with; `None` when the solver
/// refuses the problem (it says why through its error, printed by the caller).
struct StarOf<T: Real> {
    gas: IdealGas<T>,
    left: State<T>,
    right: State<T>,
}

impl<T: Real> SolverVisitor<T> for StarOf<T> {
    type Output = Result<(f64, f64), String>;
    fn visit<S: RiemannSolver<T>>(self, solver: S) -> Self::Output {
        solver
            .solve(&self.gas, &self.left, &self.right)
            .map(|s| (s.p.as_f64(), s.u.as_f64()))
            .map_err(|e| e.to_string())
    }
}

fn table<T: Real>(precision: &str, test: &ToroTest, left: [f64; 3], right: [f64; 3]) -> Result<(), String> {
    let gas = IdealGas::new(T::lit(TORO_GAMMA)).map_err(|e| e.to_string())?;
    let state = |side, [rho, u, p]: [f64; 3]| {
        State::new(&gas, side, T::lit(rho), T::lit(u), T::lit(p)).map_err(|e| e.to_string())
    };
    let (l, r) = (state(Side::Left, left)?, state(Side::Right, right)?);
    println!("Test {} ({precision}): Toro p* = {}, u* = {}", test.number, test.p_star.value, test.u_star.value);
    for kind in SolverKind::ALL {
        match kind.visit(StarOf { gas, left: l, right: r }) {
            Ok((p, u)) => {
                let dp = (p - test.p_star.value) / test.p_star.value;
                println!("  {:<6} p* = {p:<12.6} ({dp:+.1e})  u* = {u:<12.6}", kind.name());
            }
            Err(e) => println!("  {:<6} {e}", kind.name()),
        }
    }
    Ok(())
}

fn main() -> Result<(), String> {
    let gas = IdealGas::new(TORO_GAMMA).map_err(|e| e.to_string())?;
    let primitive = |w: gdisph_kernel::riemann::Primitive<f64>| [w.rho, w.u, w.p];
    // Test 5 collides the star states of Tests 3 and 4 (see `TORO_TESTS`): build its states
    // from our own exact solutions of those, as Toro's Table 4.3 does.
    let exact = |k: usize| -> Result<_, String> {
        let t = &TORO_TESTS[k];
        let l = State::new(&gas, Side::Left, t.left.rho, t.left.u, t.left.p).map_err(|e| e.to_string())?;
        let r = State::new(&gas, Side::Right, t.right.rho, t.right.u, t.right.p).map_err(|e| e.to_string())?;
        gdisph_kernel::riemann::Exact::default().solve(&gas, &l, &r).map_err(|e| e.to_string())
    };
    for test in &TORO_TESTS {
        let (left, right) = if test.number == 5 {
            let (s3, s4) = (exact(2)?, exact(3)?);
            ([s3.rho_right, s3.u, s3.p], [s4.rho_left, s4.u, s4.p])
        } else {
            (primitive(test.left), primitive(test.right))
        };
        table::<f64>("f64", test, left, right)?;
        table::<f32>("f32", test, left, right)?;
    }
    Ok(())
}

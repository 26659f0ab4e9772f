//! The Riemann solvers: `gdisph_riemann_<solver>_<T>` (the star state),
//! `gdisph_riemann_<solver>_sample_<T>` (the solution at n values of ξ = x/t), and
//! `gdisph_riemann_{solve,sample}_<T>` with the solver chosen at run time by a
//! `GDISPH_SOLVER_*` value.
//!
//! Every solver completes its (p*, u*) with the exact wave relations into the same star state,
//! and treats vacuum states, vacuum generation and cold states as answers (docs/equations.md §3).

use crate::error::{GDISPH_ERR_INVALID_ARGUMENT, GDISPH_ERR_INVALID_GAMMA, riemann_code, solver_kind};
use crate::ffi::{check, check_mut, guard, read, write};
use crate::types::{gdisph_primitive_f32, gdisph_primitive_f64, gdisph_star_state_f32, gdisph_star_state_f64};
use core::ffi::c_int;
use gdisph_kernel::riemann::{
    Anrs, AnySolver, Exact, Hll, Hllc, Primitive, Pvrs, RiemannSolver, Side, StarState, State, Trrs, Tsrs, sample,
};
use gdisph_kernel::{IdealGas, Real};

/// A solved problem: what sampling needs.
pub(crate) struct Solved<T> {
    gas: IdealGas<T>,
    left: State<T>,
    right: State<T>,
    star: StarState<T>,
}

/// The problem (γ, left, right) validated and solved with `solver`.
#[inline(always)]
pub(crate) fn solve<T: Real, S: RiemannSolver<T>>(
    solver: &S,
    gamma: T,
    left: Primitive<T>,
    right: Primitive<T>,
) -> Result<Solved<T>, c_int> {
    let gas = IdealGas::new(gamma).map_err(|_| GDISPH_ERR_INVALID_GAMMA)?;
    let left = State::new(&gas, Side::Left, left.rho, left.u, left.p).map_err(riemann_code)?;
    let right = State::new(&gas, Side::Right, right.rho, right.u, right.p).map_err(riemann_code)?;
    let star = solver.solve(&gas, &left, &right).map_err(riemann_code)?;
    Ok(Solved { gas, left, right, star })
}

/// Solves once and writes the solution at `xi[k]` to `out[k]` for k < n. Every ξ is checked
/// (no NaN) before anything is written.
///
/// # Safety
///
/// For n > 0, `xi` points to n readable values and `out` to n writable structs; the two do
/// not overlap.
#[inline(always)]
unsafe fn sample_into<T: Real, S: RiemannSolver<T>, C: From<Primitive<T>>>(
    solver: &S,
    gamma: T,
    left: Primitive<T>,
    right: Primitive<T>,
    xi: *const T,
    n: usize,
    out: *mut C,
) -> Result<(), c_int> {
    if n > isize::MAX as usize / core::mem::size_of::<C>() {
        return Err(GDISPH_ERR_INVALID_ARGUMENT);
    }
    if n > 0 {
        check(xi)?;
        check_mut(out)?;
    }
    // SAFETY (both loops): k < n, and `xi` holds n values by the caller's contract.
    if (0..n).any(|k| unsafe { xi.add(k).read() }.is_nan()) {
        return Err(GDISPH_ERR_INVALID_ARGUMENT);
    }
    let s = solve(solver, gamma, left, right)?;
    for k in 0..n {
        let w = sample(&s.gas, &s.left, &s.right, &s.star, unsafe { xi.add(k).read() });
        // SAFETY: k < n, and `out` holds n writable structs by the caller's contract.
        unsafe { out.add(k).write(w.into()) };
    }
    Ok(())
}

/// The entry points of one solver in one float type.
macro_rules! solver_fns {
    ($name:ident, $solver:expr, $title:literal, [$($equations:literal),*], $t:ident, $ctype:literal) => {
        pastey::paste! {
            #[doc = " @brief The star state of a Riemann problem by the " $title " (" $ctype ")."]
            #[doc = ""]
            #[doc = " The 1D Euler equations of an ideal gas with adiabatic index γ, left state (ρ_L, u_L, p_L)"]
            #[doc = " for x < 0 and right state (ρ_R, u_R, p_R) for x > 0 at t = 0:"]
            $(#[doc = " " $equations])*
            #[doc = " The star densities and wave speeds follow from p*, u* by the exact wave relations"]
            #[doc = " (Rankine–Hugoniot behind a shock, isentropic across a rarefaction; Toro 2009 §4.4)."]
            #[doc = ""]
            #[doc = " @param gamma the adiabatic index γ > 1."]
            #[doc = " @param left the left state (ρ ≥ 0, p ≥ 0, finite; ρ = p = 0 is a vacuum)."]
            #[doc = " @param right the right state."]
            #[doc = " @param star where to write p*, u*, ρ*_L, ρ*_R, the waves and their speeds."]
            #[doc = " @return GDISPH_OK; GDISPH_ERR_INVALID_GAMMA, GDISPH_ERR_INVALID_DENSITY,"]
            #[doc = " GDISPH_ERR_INVALID_PRESSURE, GDISPH_ERR_INVALID_VELOCITY for invalid input;"]
            #[doc = " GDISPH_ERR_NO_CONVERGENCE (exact solver only); GDISPH_ERR_OVERFLOW if the solution is not"]
            #[doc = " representable; GDISPH_ERR_NOT_REPRESENTABLE if the problem is outside the float type's"]
            #[doc = " domain even in its own units; GDISPH_ERR_NULL_POINTER."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " Each pointer must be NULL or valid for its struct (`star` writable)."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_riemann_ $name _ $t>](
                gamma: $t,
                left: *const [<gdisph_primitive_ $t>],
                right: *const [<gdisph_primitive_ $t>],
                star: *mut [<gdisph_star_state_ $t>],
            ) -> c_int {
                guard(|| {
                    // SAFETY: NULL or valid by the caller's contract; `read` checks for NULL.
                    let (l, r) = unsafe { (read(left)?, read(right)?) };
                    let star = check_mut(star)?;
                    let s = solve(&$solver, gamma, l.to_rust(), r.to_rust())?;
                    // SAFETY: checked above.
                    unsafe { write(star, s.star.into()) }
                })
            }

            #[doc = " @brief The solution of a Riemann problem at n values of ξ = x/t, by the " $title " (" $ctype ")."]
            #[doc = ""]
            #[doc = " Solves as gdisph_riemann_" $name "_" $t " once, then samples the self-similar solution"]
            #[doc = " (Toro 2009 §4.5): the outer states beyond the waves, the star states (ρ*_K, u*, p*)"]
            #[doc = " between the waves and the contact, and inside a rarefaction fan of the left wave"]
            #[doc = " c = 2/(γ+1)·(c_L + (γ−1)/2·(u_L − ξ)), u = 2/(γ+1)·(c_L + (γ−1)/2·u_L + ξ),"]
            #[doc = " ρ = ρ_L (c/c_L)^(2/(γ−1)), p = p_L (c/c_L)^(2γ/(γ−1)) (and the mirror image on the"]
            #[doc = " right); a vacuum is ρ = p = 0, u = ξ."]
            #[doc = ""]
            #[doc = " @param gamma the adiabatic index γ > 1."]
            #[doc = " @param left the left state."]
            #[doc = " @param right the right state."]
            #[doc = " @param xi n values of ξ = x/t (no NaN; ±infinity gives the outer states)."]
            #[doc = " @param n the number of values (0 is allowed: then xi and out may be NULL)."]
            #[doc = " @param out where to write the n states (ρ, u, p); it must not overlap xi."]
            #[doc = " @return as gdisph_riemann_" $name "_" $t ", plus GDISPH_ERR_INVALID_ARGUMENT for a NaN ξ or"]
            #[doc = " an n too large for memory; nothing is written on error."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " `left`, `right` must be NULL or valid; for n > 0, `xi` must hold n readable values"]
            #[doc = " and `out` n writable structs, not overlapping."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_riemann_ $name _sample_ $t>](
                gamma: $t,
                left: *const [<gdisph_primitive_ $t>],
                right: *const [<gdisph_primitive_ $t>],
                xi: *const $t,
                n: usize,
                out: *mut [<gdisph_primitive_ $t>],
            ) -> c_int {
                guard(|| {
                    // SAFETY: by the caller's contract; `read` checks for NULL.
                    let (l, r) = unsafe { (read(left)?, read(right)?) };
                    unsafe { sample_into(&$solver, gamma, l.to_rust(), r.to_rust(), xi, n, out) }
                })
            }
        }
    };
}

/// The run-time-selected entry points in one float type.
macro_rules! selected_fns {
    ($t:ident, $ctype:literal) => {
        pastey::paste! {
            #[doc = " @brief The star state of a Riemann problem by the solver `solver` (" $ctype ")."]
            #[doc = ""]
            #[doc = " The same as `gdisph_riemann_<solver>_" $t "` for the solver named by a GDISPH_SOLVER_* value"]
            #[doc = " (see each solver's function for its equations)."]
            #[doc = ""]
            #[doc = " @param solver GDISPH_SOLVER_EXACT, _HLL, _HLLC, _PVRS, _TRRS, _TSRS or _ANRS."]
            #[doc = " @param gamma the adiabatic index γ > 1."]
            #[doc = " @param left the left state."]
            #[doc = " @param right the right state."]
            #[doc = " @param star where to write the star state."]
            #[doc = " @return as the solver's own function, plus GDISPH_ERR_INVALID_ARGUMENT for an unknown solver."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " Each pointer must be NULL or valid for its struct (`star` writable)."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_riemann_solve_ $t>](
                solver: c_int,
                gamma: $t,
                left: *const [<gdisph_primitive_ $t>],
                right: *const [<gdisph_primitive_ $t>],
                star: *mut [<gdisph_star_state_ $t>],
            ) -> c_int {
                guard(|| {
                    let solver: AnySolver<$t> = solver_kind(solver)?.solver();
                    // SAFETY: NULL or valid by the caller's contract; `read` checks for NULL.
                    let (l, r) = unsafe { (read(left)?, read(right)?) };
                    let star = check_mut(star)?;
                    let s = solve(&solver, gamma, l.to_rust(), r.to_rust())?;
                    // SAFETY: checked above.
                    unsafe { write(star, s.star.into()) }
                })
            }

            #[doc = " @brief The solution of a Riemann problem at n values of ξ = x/t by the solver `solver` (" $ctype ")."]
            #[doc = ""]
            #[doc = " The same as `gdisph_riemann_<solver>_sample_" $t "` for the solver named by a GDISPH_SOLVER_* value."]
            #[doc = ""]
            #[doc = " @param solver a GDISPH_SOLVER_* value."]
            #[doc = " @param gamma the adiabatic index γ > 1."]
            #[doc = " @param left the left state."]
            #[doc = " @param right the right state."]
            #[doc = " @param xi n values of ξ = x/t (no NaN)."]
            #[doc = " @param n the number of values."]
            #[doc = " @param out where to write the n states; it must not overlap xi."]
            #[doc = " @return as the solver's own sampling function, plus GDISPH_ERR_INVALID_ARGUMENT for an"]
            #[doc = " unknown solver."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " As for `gdisph_riemann_<solver>_sample_" $t "`."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_riemann_sample_ $t>](
                solver: c_int,
                gamma: $t,
                left: *const [<gdisph_primitive_ $t>],
                right: *const [<gdisph_primitive_ $t>],
                xi: *const $t,
                n: usize,
                out: *mut [<gdisph_primitive_ $t>],
            ) -> c_int {
                guard(|| {
                    let solver: AnySolver<$t> = solver_kind(solver)?.solver();
                    // SAFETY: by the caller's contract; `read` checks for NULL.
                    let (l, r) = unsafe { (read(left)?, read(right)?) };
                    unsafe { sample_into(&solver, gamma, l.to_rust(), r.to_rust(), xi, n, out) }
                })
            }
        }
    };
}

/// Every solver in both float types.
macro_rules! solvers {
    ($(($name:ident, $solver:expr, $title:literal, [$($equations:literal),* $(,)?])),* $(,)?) => {
        $(
            solver_fns!($name, $solver, $title, [$($equations),*], f32, "float");
            solver_fns!($name, $solver, $title, [$($equations),*], f64, "double");
        )*
    };
}

solvers!(
    (
        exact,
        Exact::default(),
        "exact solver",
        [
            "p* is the root of f_L(p) + f_R(p) + u_R − u_L = 0, with f_K(p) = (p − p_K)·√(A_K/(p + B_K)) for",
            "p > p_K (shock) and f_K(p) = 2c_K/(γ−1)·((p/p_K)^((γ−1)/(2γ)) − 1) for p ≤ p_K (rarefaction),",
            "A_K = 2/((γ+1)ρ_K), B_K = (γ−1)p_K/(γ+1), c_K = √(γp_K/ρ_K); u* = ½(u_L + u_R) + ½(f_R(p*) − f_L(p*))",
            "(Toro 2009 §4.2–4.3, eqs. 4.5–4.9). p* is found by a bracketed Halley–Newton iteration from the",
            "ANRS guess to the relative tolerance ε^(1/4) (p* to 1e-12 relative in double, to round-off in",
            "float), with at most 64 evaluations of f.",
        ]
    ),
    (
        hll,
        Hll::default(),
        "HLL solver (Davis wave speeds)",
        [
            "the HLL average U_hll = (S_R U_R − S_L U_L + F_L − F_R)/(S_R − S_L) of the conserved variables over",
            "the fan (Harten, Lax & van Leer 1983; Toro 2009 §10.3) with Davis's speeds",
            "S_L = min(u_L − c_L, u_R − c_R), S_R = max(u_L + c_L, u_R + c_R), and its primitive state",
            "u* = (ρu)_hll/ρ_hll, p* = max(0, (γ − 1)(E_hll − ½(ρu)_hll u*)).",
        ]
    ),
    (
        hllc,
        Hllc::default(),
        "HLLC solver (pressure-based wave speeds)",
        [
            "u* = S* = (p_R − p_L + ρ_L u_L (S_L − u_L) − ρ_R u_R (S_R − u_R))/(ρ_L (S_L − u_L) − ρ_R (S_R − u_R)),",
            "p* = max(0, ½[p_L + ρ_L (S_L − u_L)(S* − u_L) + p_R + ρ_R (S_R − u_R)(S* − u_R)]) (Toro, Spruce &",
            "Speares 1994; Toro 2009 §10.4), with Toro's pressure-based wave speeds S_L, S_R (Toro 2009 §10.5.2).",
        ]
    ),
    (
        pvrs,
        Pvrs,
        "primitive-variable solver PVRS",
        [
            "p* = max(0, ½(p_L + p_R) − ½(u_R − u_L) ρ̄ c̄), u* = ½(u_L + u_R) − ½(p_R − p_L)/(ρ̄ c̄),",
            "ρ̄ = ½(ρ_L + ρ_R), c̄ = ½(c_L + c_R) (Toro 2009 §9.3, eq. 9.20).",
        ]
    ),
    (
        trrs,
        Trrs,
        "two-rarefaction solver TRRS",
        [
            "p* = [(c_L + c_R − ½(γ − 1)(u_R − u_L))/(c_L/p_L^G1 + c_R/p_R^G1)]^(1/G1), G1 = (γ − 1)/(2γ),",
            "u* = ½(u_L + u_R) + ½(f_R(p*) − f_L(p*)) with the rarefaction branches",
            "f_K(p) = 2c_K/(γ−1)·((p/p_K)^G1 − 1) (Toro 2009 §9.4.1, eq. 9.36); exact for two rarefactions.",
        ]
    ),
    (
        tsrs,
        Tsrs,
        "two-shock solver TSRS",
        [
            "p* = max(0, (g_L p_L + g_R p_R − (u_R − u_L))/(g_L + g_R)), g_K = √(A_K/(p₀ + B_K)),",
            "A_K = 2/((γ+1)ρ_K), B_K = (γ−1)p_K/(γ+1), p₀ = max(0, p_PVRS),",
            "u* = ½(u_L + u_R) + ½((p* − p_R) g_R − (p* − p_L) g_L) (Toro 2009 §9.4.2, eq. 9.42).",
        ]
    ),
    (
        anrs,
        Anrs,
        "adaptive noniterative solver ANRS",
        [
            "with Q = p_max/p_min and the PVRS pressure p_PVRS: PVRS when Q < 2 and p_min ≤ p_PVRS ≤ p_max,",
            "else TRRS when p_PVRS < p_min, else TSRS linearised about p_PVRS (Toro 2009 §9.5.1).",
        ]
    ),
);

selected_fns!(f32, "float");
selected_fns!(f64, "double");

//! The return codes of every entry point, the enumeration constants the entry points take
//! as `int`, and the message of a code.

use crate::ffi::{guard, write};
use core::ffi::{c_char, c_int};
use gdisph_kernel::kernels::KernelKind;
use gdisph_kernel::riemann::{RiemannError, SolverKind, Wave};
use gdisph_kernel::schemes::SchemeError;

/// Success.
pub const GDISPH_OK: c_int = 0;
/// A pointer argument is NULL (or not aligned for its type).
pub const GDISPH_ERR_NULL_POINTER: c_int = 1;
/// A number or enumeration value is outside its domain: a distance r that is negative or not
/// finite, a smoothing length h that is not positive and finite, a NaN ξ, an unknown
/// `GDISPH_KERNEL_*`, `GDISPH_SOLVER_*` or `GDISPH_SWITCH_*` value, a viscosity coefficient
/// or switch β out of range, a density sum with a non-finite field.
pub const GDISPH_ERR_INVALID_ARGUMENT: c_int = 2;
/// γ is not a finite number greater than 1.
pub const GDISPH_ERR_INVALID_GAMMA: c_int = 3;
/// A Riemann state's density is negative or not finite.
pub const GDISPH_ERR_INVALID_DENSITY: c_int = 4;
/// A Riemann state's pressure is negative or not finite, or positive where the density is 0.
pub const GDISPH_ERR_INVALID_PRESSURE: c_int = 5;
/// A Riemann state's velocity is not finite.
pub const GDISPH_ERR_INVALID_VELOCITY: c_int = 6;
/// The exact solver's pressure iteration did not converge within its iteration cap.
pub const GDISPH_ERR_NO_CONVERGENCE: c_int = 7;
/// A result is not representable in the float type (it would be infinite or NaN).
pub const GDISPH_ERR_OVERFLOW: c_int = 8;
/// A valid Riemann problem that cannot be solved in the float type of the call: its data, or
/// the quantities of its solution, span more of the type's exponent range than one solve can
/// hold even in the problem's own units (densities or pressures differing by more than about
/// 1e25 in `float`, 1e204 in `double`). Solve it in double precision.
pub const GDISPH_ERR_NOT_REPRESENTABLE: c_int = 13;
/// A particle's mass, u or h is negative, zero where it must be positive (h; the mass in a
/// force) or not finite, or one of the first D components of its position or velocity is not
/// finite. (A force does not read u.)
pub const GDISPH_ERR_INVALID_PARTICLE: c_int = 9;
/// A derived-quantities struct passed to a force is not what a density finish gives: ρ, y, x
/// or f_grad not positive and finite, P or c negative or not finite, or the Balsara factor
/// outside [0, 1].
pub const GDISPH_ERR_INVALID_DERIVED: c_int = 10;
/// The density finish found a smoothed quantity y_i (ρ_i or q_i) that is not positive and
/// finite: no mass (or no internal energy, in DISPH and GDISPH) within the support.
pub const GDISPH_ERR_NON_POSITIVE_DENSITY: c_int = 11;
/// The density finish found a particle weight x_i (m_i, or m_i u_i in DISPH and GDISPH) that
/// is not positive and finite.
pub const GDISPH_ERR_NON_POSITIVE_WEIGHT: c_int = 12;
/// Internal error: a Rust panic was caught at the boundary (a bug in gdisph; please report
/// it with the arguments of the call).
pub const GDISPH_ERR_PANIC: c_int = 99;

/// `GDISPH_KERNEL_*`: the cubic spline M4 (γ_K = H/h = 2).
pub const GDISPH_KERNEL_CUBIC_SPLINE: c_int = 0;
/// The Wendland C2 kernel (γ_K = 2).
pub const GDISPH_KERNEL_WENDLAND_C2: c_int = 1;
/// The Wendland C4 kernel (γ_K = 2).
pub const GDISPH_KERNEL_WENDLAND_C4: c_int = 2;
/// The Wendland C6 kernel (γ_K = 2).
pub const GDISPH_KERNEL_WENDLAND_C6: c_int = 3;
/// The Gaussian truncated at r = 3h and renormalised (γ_K = 3).
pub const GDISPH_KERNEL_GAUSSIAN: c_int = 4;
/// The quintic spline M6 (γ_K = 3).
pub const GDISPH_KERNEL_QUINTIC_SPLINE: c_int = 5;

/// `GDISPH_SOLVER_*`: the exact solver (Toro 2009 ch. 4, default tolerance and cap).
pub const GDISPH_SOLVER_EXACT: c_int = 0;
/// HLL with Davis wave speeds.
pub const GDISPH_SOLVER_HLL: c_int = 1;
/// HLLC with Toro's pressure-based wave speeds.
pub const GDISPH_SOLVER_HLLC: c_int = 2;
/// The primitive-variable linearisation PVRS.
pub const GDISPH_SOLVER_PVRS: c_int = 3;
/// The two-rarefaction solver TRRS.
pub const GDISPH_SOLVER_TRRS: c_int = 4;
/// The two-shock solver TSRS.
pub const GDISPH_SOLVER_TSRS: c_int = 5;
/// The adaptive noniterative solver ANRS (PVRS, TRRS or TSRS per problem).
pub const GDISPH_SOLVER_ANRS: c_int = 6;

/// `GDISPH_WAVE_*`: an outer wave that is a shock.
pub const GDISPH_WAVE_SHOCK: c_int = 0;
/// An outer wave that is a rarefaction fan.
pub const GDISPH_WAVE_RAREFACTION: c_int = 1;
/// No wave: the state on that side is a vacuum.
pub const GDISPH_WAVE_VACUUM: c_int = 2;

/// `GDISPH_SWITCH_*`: plain GDISPH, P̃ = p*_ij (Yuasa & Mori 2023 eqs. 15–16).
pub const GDISPH_SWITCH_OFF: c_int = 0;
/// The Balsara-switched GDISPH, P̃_i = P_i + F̄ (p*_ij − P_i), F̄ = ½(F_i + F_j) (Yuasa & Mori 2023 eqs. 17–18).
pub const GDISPH_SWITCH_BALSARA: c_int = 1;
/// The modified switch F'_i = 1 + β (F_i − 1) in place of F_i (Yuasa & Mori 2023 eq. 40), β = `switch_beta`.
pub const GDISPH_SWITCH_MODIFIED: c_int = 2;

/// The message of each code, NUL-terminated.
const MESSAGES: [(c_int, &core::ffi::CStr); 15] = [
    (GDISPH_OK, c"success"),
    (GDISPH_ERR_NULL_POINTER, c"a pointer argument is NULL or misaligned"),
    (GDISPH_ERR_INVALID_ARGUMENT, c"an argument is outside its domain"),
    (GDISPH_ERR_INVALID_GAMMA, c"gamma must be a finite number greater than 1"),
    (GDISPH_ERR_INVALID_DENSITY, c"a Riemann state's density is negative or not finite"),
    (GDISPH_ERR_INVALID_PRESSURE, c"a Riemann state's pressure is negative, not finite, or positive at zero density"),
    (GDISPH_ERR_INVALID_VELOCITY, c"a Riemann state's velocity is not finite"),
    (GDISPH_ERR_NO_CONVERGENCE, c"the exact solver's pressure iteration did not converge"),
    (GDISPH_ERR_OVERFLOW, c"a result is not representable in the float type"),
    (
        GDISPH_ERR_NOT_REPRESENTABLE,
        c"the Riemann problem is not representable in this float type, even in its own units (use double)",
    ),
    (GDISPH_ERR_INVALID_PARTICLE, c"a particle's mass, u, h, position or velocity is invalid"),
    (GDISPH_ERR_INVALID_DERIVED, c"a derived-quantities struct is invalid"),
    (GDISPH_ERR_NON_POSITIVE_DENSITY, c"the smoothed density is not positive and finite"),
    (GDISPH_ERR_NON_POSITIVE_WEIGHT, c"the particle weight (mass or mass times u) is not positive and finite"),
    (GDISPH_ERR_PANIC, c"internal error: a panic was caught at the C boundary"),
];

/// @brief The English message of a return code, as a static NUL-terminated string.
///
/// @param code a return code of any gdisph function.
/// @param message where to write the message's address (never to be freed).
/// @return GDISPH_OK, or GDISPH_ERR_INVALID_ARGUMENT for an unknown code (the message is then
/// "unknown error code"), or GDISPH_ERR_NULL_POINTER.
///
/// # Safety
///
/// `message` must be NULL or point to writable storage for one pointer.
#[unsafe(no_mangle)]
pub unsafe extern "C" fn gdisph_error_message(code: c_int, message: *mut *const c_char) -> c_int {
    guard(|| {
        let found = MESSAGES.iter().find(|(c, _)| *c == code).map(|(_, m)| *m);
        let text = found.unwrap_or(c"unknown error code");
        // SAFETY: the caller guarantees `message` is NULL or valid; `write` checks for NULL.
        unsafe { write(message, text.as_ptr())? };
        if found.is_some() { Ok(()) } else { Err(GDISPH_ERR_INVALID_ARGUMENT) }
    })
}

/// The code of a Riemann-solver error.
pub(crate) fn riemann_code(e: RiemannError) -> c_int {
    match e {
        RiemannError::InvalidGamma(_) => GDISPH_ERR_INVALID_GAMMA,
        RiemannError::InvalidDensity { .. } => GDISPH_ERR_INVALID_DENSITY,
        RiemannError::InvalidPressure { .. } => GDISPH_ERR_INVALID_PRESSURE,
        RiemannError::InvalidVelocity { .. } => GDISPH_ERR_INVALID_VELOCITY,
        RiemannError::NoConvergence { .. } => GDISPH_ERR_NO_CONVERGENCE,
        RiemannError::Overflow { .. } => GDISPH_ERR_OVERFLOW,
        RiemannError::NotRepresentable(_) => GDISPH_ERR_NOT_REPRESENTABLE,
    }
}

/// The code of a scheme error.
pub(crate) fn scheme_code(e: SchemeError) -> c_int {
    match e {
        SchemeError::NonPositiveDensity { .. } => GDISPH_ERR_NON_POSITIVE_DENSITY,
        SchemeError::NonPositiveWeight { .. } => GDISPH_ERR_NON_POSITIVE_WEIGHT,
        SchemeError::InvalidParticle => GDISPH_ERR_INVALID_PARTICLE,
        SchemeError::Riemann(e) => riemann_code(e),
    }
}

/// The kernel of a `GDISPH_KERNEL_*` value.
pub(crate) fn kernel_kind(kernel: c_int) -> Result<KernelKind, c_int> {
    usize::try_from(kernel).ok().and_then(|k| KernelKind::ALL.get(k).copied()).ok_or(GDISPH_ERR_INVALID_ARGUMENT)
}

/// The solver of a `GDISPH_SOLVER_*` value.
pub(crate) fn solver_kind(solver: c_int) -> Result<SolverKind, c_int> {
    usize::try_from(solver).ok().and_then(|k| SolverKind::ALL.get(k).copied()).ok_or(GDISPH_ERR_INVALID_ARGUMENT)
}

/// The `GDISPH_WAVE_*` value of a wave.
pub(crate) fn wave_code(w: Wave) -> c_int {
    match w {
        Wave::Shock => GDISPH_WAVE_SHOCK,
        Wave::Rarefaction => GDISPH_WAVE_RAREFACTION,
        Wave::Vacuum => GDISPH_WAVE_VACUUM,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn enumeration_values_follow_the_kernel_crate_order() {
        assert_eq!(kernel_kind(GDISPH_KERNEL_CUBIC_SPLINE), Ok(KernelKind::CubicSpline));
        assert_eq!(kernel_kind(GDISPH_KERNEL_WENDLAND_C2), Ok(KernelKind::WendlandC2));
        assert_eq!(kernel_kind(GDISPH_KERNEL_WENDLAND_C4), Ok(KernelKind::WendlandC4));
        assert_eq!(kernel_kind(GDISPH_KERNEL_WENDLAND_C6), Ok(KernelKind::WendlandC6));
        assert_eq!(kernel_kind(GDISPH_KERNEL_GAUSSIAN), Ok(KernelKind::Gaussian));
        assert_eq!(kernel_kind(GDISPH_KERNEL_QUINTIC_SPLINE), Ok(KernelKind::QuinticSpline));
        assert_eq!(kernel_kind(6), Err(GDISPH_ERR_INVALID_ARGUMENT));
        assert_eq!(kernel_kind(-1), Err(GDISPH_ERR_INVALID_ARGUMENT));
        let solvers = [
            (GDISPH_SOLVER_EXACT, SolverKind::Exact),
            (GDISPH_SOLVER_HLL, SolverKind::Hll),
            (GDISPH_SOLVER_HLLC, SolverKind::Hllc),
            (GDISPH_SOLVER_PVRS, SolverKind::Pvrs),
            (GDISPH_SOLVER_TRRS, SolverKind::Trrs),
            (GDISPH_SOLVER_TSRS, SolverKind::Tsrs),
            (GDISPH_SOLVER_ANRS, SolverKind::Anrs),
        ];
        for (code, kind) in solvers {
            assert_eq!(solver_kind(code), Ok(kind));
        }
        assert_eq!(solver_kind(7), Err(GDISPH_ERR_INVALID_ARGUMENT));
        assert_eq!(solver_kind(c_int::MIN), Err(GDISPH_ERR_INVALID_ARGUMENT));
    }

    #[test]
    fn every_code_has_a_distinct_message() {
        for (i, (a, ma)) in MESSAGES.iter().enumerate() {
            for (b, mb) in &MESSAGES[i + 1..] {
                assert!(a != b && ma != mb);
            }
        }
    }
}

//! The opaque scheme objects: the prepared scheme they hold, its construction from the C
//! parameters, and the entry points that make and free them.

use crate::error::{
    GDISPH_ERR_INVALID_ARGUMENT, GDISPH_ERR_INVALID_GAMMA, GDISPH_SWITCH_BALSARA, GDISPH_SWITCH_MODIFIED,
    GDISPH_SWITCH_OFF, kernel_kind, solver_kind,
};
use core::ffi::c_int;
use gdisph_kernel::kernels::KernelKind;
use gdisph_kernel::riemann::AnySolver;
use gdisph_kernel::schemes::{Gdisph, PressureSwitch, Viscosity};
use gdisph_kernel::{IdealGas, Real};

/// A scheme with its kernel: what an opaque `gdisph_<scheme>_<T>` object holds.
#[derive(Clone, Copy, Debug)]
pub struct Prepared<S> {
    pub(super) scheme: S,
    pub(super) kernel: KernelKind,
}

/// The gas of γ, or the γ error code.
#[inline]
fn gas<T: Real>(gamma: T) -> Result<IdealGas<T>, c_int> {
    IdealGas::new(gamma).map_err(|_| GDISPH_ERR_INVALID_GAMMA)
}

/// A Monaghan viscosity from its C parameters.
#[inline]
fn viscosity<T: Real>(alpha: T, beta: T, balsara: c_int) -> Result<Viscosity<T>, c_int> {
    let non_negative = |x: T| x >= T::zero() && x < T::infinity();
    if !(non_negative(alpha) && non_negative(beta) && (balsara == 0 || balsara == 1)) {
        return Err(GDISPH_ERR_INVALID_ARGUMENT);
    }
    Ok(Viscosity { alpha, beta, balsara: balsara == 1 })
}

/// A viscous scheme (SSPH, DISPH: a gas and a Monaghan viscosity) from its C parameters,
/// built by `make`.
#[inline]
pub(super) fn prepare_viscous<T: Real, S>(
    gamma: T,
    kernel: c_int,
    alpha: T,
    beta: T,
    balsara: c_int,
    make: impl FnOnce(IdealGas<T>, Viscosity<T>) -> S,
) -> Result<Prepared<S>, c_int> {
    let scheme = make(gas(gamma)?, viscosity(alpha, beta, balsara)?);
    Ok(Prepared { scheme, kernel: kernel_kind(kernel)? })
}

/// GDISPH from its C parameters.
#[inline]
pub(super) fn prepare_gdisph<T: Real>(
    gamma: T,
    kernel: c_int,
    solver: c_int,
    switch: c_int,
    beta: T,
) -> Result<Prepared<Gdisph<T, AnySolver<T>>>, c_int> {
    let switch = match switch {
        GDISPH_SWITCH_OFF => PressureSwitch::Off,
        GDISPH_SWITCH_BALSARA => PressureSwitch::Balsara,
        GDISPH_SWITCH_MODIFIED if beta >= T::zero() && beta <= T::one() => PressureSwitch::Modified(beta),
        _ => return Err(GDISPH_ERR_INVALID_ARGUMENT),
    };
    let solver: AnySolver<T> = solver_kind(solver)?.solver();
    let scheme = Gdisph::new(gas(gamma)?, solver).with_switch(switch);
    Ok(Prepared { scheme, kernel: kernel_kind(kernel)? })
}

/// The parameter structs and opaque objects of SSPH and DISPH in one float type.
macro_rules! viscous_scheme_types {
    ($s:ident, $S:ident, $title:literal, $t:ident, $ctype:literal) => {
        pastey::paste! {
            #[doc = " The parameters of " $title " (" $ctype "): the gas, the kernel and the Monaghan viscosity"]
            #[doc = " Π_ij = (−α c̄_ij μ_ij + β μ_ij²)/ρ̄_ij for approaching pairs, μ_ij = h̄ v_ij·r_ij/(r_ij² + 0.01 h̄²)."]
            #[repr(C)]
            #[derive(Clone, Copy, Debug, PartialEq)]
            pub struct [<gdisph_ $s _params_ $t>] {
                /// The adiabatic index γ > 1.
                pub gamma: $t,
                /// The kernel, a `GDISPH_KERNEL_*` value.
                pub kernel: c_int,
                /// α_AV ≥ 0, the linear viscosity coefficient (default 1).
                pub alpha_av: $t,
                /// β_AV ≥ 0, the quadratic viscosity coefficient (default 2).
                pub beta_av: $t,
                /// 1 to multiply Π_ij by the Balsara factor ½(F_i + F_j), 0 not to (default 0).
                pub balsara: c_int,
            }

            #[doc = " A prepared " $title " scheme (" $ctype "), opaque: made by gdisph_" $s "_new_" $t ", freed by"]
            #[doc = " gdisph_" $s "_free_" $t "."]
            pub struct [<gdisph_ $s _ $t>](Prepared<$S<$t>>);

            #[doc = " @brief The default parameters of " $title " (" $ctype "): γ = 5/3, the cubic spline,"]
            #[doc = " α_AV = 1, β_AV = 2, no Balsara switch."]
            #[doc = ""]
            #[doc = " @param params where to write the parameters."]
            #[doc = " @return GDISPH_OK, or GDISPH_ERR_NULL_POINTER."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " `params` must be NULL or point to a writable struct."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_ $s _params_default_ $t>](params: *mut [<gdisph_ $s _params_ $t>]) -> c_int {
                guard(|| {
                    let v = Viscosity::<$t>::default();
                    let p = [<gdisph_ $s _params_ $t>] {
                        gamma: 5.0 / 3.0,
                        kernel: GDISPH_KERNEL_CUBIC_SPLINE,
                        alpha_av: v.alpha,
                        beta_av: v.beta,
                        balsara: c_int::from(v.balsara),
                    };
                    // SAFETY: NULL or valid by the caller's contract; `write` checks for NULL.
                    unsafe { write(params, p) }
                })
            }

            #[doc = " @brief Prepares " $title " (" $ctype ") from its parameters."]
            #[doc = ""]
            #[doc = " @param params the parameters."]
            #[doc = " @param scheme where to write the new object's address (free it with gdisph_" $s "_free_" $t ")."]
            #[doc = " @return GDISPH_OK; GDISPH_ERR_INVALID_GAMMA; GDISPH_ERR_INVALID_ARGUMENT for an unknown kernel,"]
            #[doc = " a negative or non-finite α_AV or β_AV, or a balsara flag other than 0 or 1;"]
            #[doc = " GDISPH_ERR_NULL_POINTER. Nothing is allocated on error."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " `params` must be NULL or valid, `scheme` NULL or writable."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_ $s _new_ $t>](
                params: *const [<gdisph_ $s _params_ $t>],
                scheme: *mut *mut [<gdisph_ $s _ $t>],
            ) -> c_int {
                guard(|| {
                    // SAFETY: NULL or valid by the caller's contract; `read` checks for NULL.
                    let p = unsafe { read(params)? };
                    let scheme = check_mut(scheme)?;
                    let prepared = prepare_viscous(p.gamma, p.kernel, p.alpha_av, p.beta_av, p.balsara, |gas, viscosity| $S { gas, viscosity })?;
                    let object = Box::into_raw(Box::new([<gdisph_ $s _ $t>](prepared)));
                    // SAFETY: checked above.
                    unsafe { write(scheme, object) }
                })
            }
        }
    };
}

/// The parameter struct and opaque object of GDISPH in one float type.
macro_rules! gdisph_scheme_types {
    ($t:ident, $ctype:literal) => {
        pastey::paste! {
            #[doc = " The parameters of GDISPH (" $ctype "): the gas, the kernel, the pair Riemann solver and"]
            #[doc = " the pressure switch (first-order Riemann states)."]
            #[repr(C)]
            #[derive(Clone, Copy, Debug, PartialEq)]
            pub struct [<gdisph_gdisph_params_ $t>] {
                /// The adiabatic index γ > 1.
                pub gamma: $t,
                /// The kernel, a `GDISPH_KERNEL_*` value.
                pub kernel: c_int,
                /// The Riemann solver for p*_ij, a `GDISPH_SOLVER_*` value (default ANRS).
                pub solver: c_int,
                /// `GDISPH_SWITCH_OFF` (default), `GDISPH_SWITCH_BALSARA` or `GDISPH_SWITCH_MODIFIED`.
                pub pressure_switch: c_int,
                /// β ∈ [0, 1] of the modified switch F' = 1 + β(F − 1) (read for `GDISPH_SWITCH_MODIFIED` only).
                pub switch_beta: $t,
            }

            #[doc = " A prepared GDISPH scheme (" $ctype "), opaque: made by gdisph_gdisph_new_" $t ", freed by"]
            #[doc = " gdisph_gdisph_free_" $t "."]
            pub struct [<gdisph_gdisph_ $t>](Prepared<Gdisph<$t, AnySolver<$t>>>);

            #[doc = " @brief The default parameters of GDISPH (" $ctype "): γ = 5/3, the cubic spline, ANRS, no switch."]
            #[doc = ""]
            #[doc = " @param params where to write the parameters."]
            #[doc = " @return GDISPH_OK, or GDISPH_ERR_NULL_POINTER."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " `params` must be NULL or point to a writable struct."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_gdisph_params_default_ $t>](params: *mut [<gdisph_gdisph_params_ $t>]) -> c_int {
                guard(|| {
                    let p = [<gdisph_gdisph_params_ $t>] {
                        gamma: 5.0 / 3.0,
                        kernel: GDISPH_KERNEL_CUBIC_SPLINE,
                        solver: GDISPH_SOLVER_ANRS,
                        pressure_switch: GDISPH_SWITCH_OFF,
                        switch_beta: 1.0,
                    };
                    // SAFETY: NULL or valid by the caller's contract; `write` checks for NULL.
                    unsafe { write(params, p) }
                })
            }

            #[doc = " @brief Prepares GDISPH (" $ctype ") from its parameters."]
            #[doc = ""]
            #[doc = " @param params the parameters."]
            #[doc = " @param scheme where to write the new object's address (free it with gdisph_gdisph_free_" $t ")."]
            #[doc = " @return GDISPH_OK; GDISPH_ERR_INVALID_GAMMA; GDISPH_ERR_INVALID_ARGUMENT for an unknown kernel,"]
            #[doc = " solver or switch, or a switch β outside [0, 1]; GDISPH_ERR_NULL_POINTER. Nothing is"]
            #[doc = " allocated on error."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " `params` must be NULL or valid, `scheme` NULL or writable."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_gdisph_new_ $t>](
                params: *const [<gdisph_gdisph_params_ $t>],
                scheme: *mut *mut [<gdisph_gdisph_ $t>],
            ) -> c_int {
                guard(|| {
                    // SAFETY: NULL or valid by the caller's contract; `read` checks for NULL.
                    let p = unsafe { read(params)? };
                    let scheme = check_mut(scheme)?;
                    let prepared = prepare_gdisph(p.gamma, p.kernel, p.solver, p.pressure_switch, p.switch_beta)?;
                    let object = Box::into_raw(Box::new([<gdisph_gdisph_ $t>](prepared)));
                    // SAFETY: checked above.
                    unsafe { write(scheme, object) }
                })
            }
        }
    };
}

/// The free function of one scheme in one float type.
macro_rules! free_fn {
    ($s:ident, $title:literal, $t:ident, $ctype:literal) => {
        pastey::paste! {
            #[doc = " @brief Frees a " $title " object (" $ctype ") made by gdisph_" $s "_new_" $t "."]
            #[doc = ""]
            #[doc = " @param scheme the object; it must not be used afterwards."]
            #[doc = " @return GDISPH_OK, or GDISPH_ERR_NULL_POINTER (nothing is freed)."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " `scheme` must be NULL or an object from gdisph_" $s "_new_" $t " not yet freed."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_ $s _free_ $t>](scheme: *mut [<gdisph_ $s _ $t>]) -> c_int {
                guard(|| {
                    let scheme = check_mut(scheme)?;
                    // SAFETY: made by `Box::into_raw` in the `new` function, by the caller's contract.
                    drop(unsafe { Box::from_raw(scheme) });
                    Ok(())
                })
            }
        }
    };
}

pub(super) use {free_fn, gdisph_scheme_types, viscous_scheme_types};

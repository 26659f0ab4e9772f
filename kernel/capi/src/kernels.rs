//! The smoothing kernels: `gdisph_kernel_<kernel>_{w,dw_dr,dw_dh,evaluate}_<D>d_<T>` and
//! `gdisph_kernel_<kernel>_support_radius_<T>`.
//!
//! Every kernel is W(r, h) = σ_D / H^D · f(r/H) with support radius H = γ_K h (γ_K = 2 for
//! the cubic spline and the Wendland kernels, 3 for the quintic spline and the Gaussian), as in
//! [`gdisph_kernel::kernels`].

use crate::error::{GDISPH_ERR_INVALID_ARGUMENT, GDISPH_ERR_OVERFLOW};
use crate::ffi::{check_mut, guard, write};
use crate::types::{gdisph_kernel_value_f32, gdisph_kernel_value_f64};
use core::ffi::c_int;
use gdisph_kernel::Real;
use gdisph_kernel::kernels::{
    CubicSpline, Gaussian, Kernel, KernelValue, QuinticSpline, WendlandC2, WendlandC4, WendlandC6,
};

/// An error unless r ≥ 0 and h > 0 are finite.
#[inline(always)]
fn check_r_h<T: Real>(r: T, h: T) -> Result<(), c_int> {
    if r >= T::zero() && r.is_finite() && h > T::zero() && h.is_finite() {
        Ok(())
    } else {
        Err(GDISPH_ERR_INVALID_ARGUMENT)
    }
}

/// W, ∂W/∂r and ∂W/∂h of `K` at (r, h), validated.
#[inline(always)]
pub(crate) fn evaluate<T: Real, const D: usize, K: Kernel<T, D>>(r: T, h: T) -> Result<KernelValue<T>, c_int> {
    check_r_h(r, h)?;
    let v = K::default().evaluate(r, h);
    if v.w.is_finite() && v.dw_dr.is_finite() && v.dw_dh.is_finite() { Ok(v) } else { Err(GDISPH_ERR_OVERFLOW) }
}

/// One of W, ∂W/∂r, ∂W/∂h of `K` at (r, h), validated.
#[inline(always)]
fn value<T: Real, const D: usize, K: Kernel<T, D>>(r: T, h: T, f: impl FnOnce(&K, T, T) -> T) -> Result<T, c_int> {
    check_r_h(r, h)?;
    let v = f(&K::default(), r, h);
    if v.is_finite() { Ok(v) } else { Err(GDISPH_ERR_OVERFLOW) }
}

/// H = γ_K h of `K`, validated.
#[inline(always)]
fn support_radius<T: Real, K: Kernel<T, 3>>(h: T) -> Result<T, c_int> {
    if !(h > T::zero() && h.is_finite()) {
        return Err(GDISPH_ERR_INVALID_ARGUMENT);
    }
    let radius = K::default().support_radius(h);
    if radius.is_finite() { Ok(radius) } else { Err(GDISPH_ERR_OVERFLOW) }
}

/// The entry points of one kernel in one float type and one dimension.
macro_rules! kernel_fns {
    ($name:ident, $K:ident, $title:literal, $gamma:literal, $t:ident, $ctype:literal, $d:literal, $shape:literal) => {
        pastey::paste! {
            #[doc = " @brief W(r, h) of the " $title " kernel in " $d "D (" $ctype ")."]
            #[doc = ""]
            #[doc = " W(r, h) = σ_" $d " / H^" $d " · f(r/H), H = " $gamma " h, " $shape "; W = 0 for r ≥ H."]
            #[doc = ""]
            #[doc = " @param r the distance r ≥ 0."]
            #[doc = " @param h the smoothing length h > 0."]
            #[doc = " @param w where to write W(r, h)."]
            #[doc = " @return GDISPH_OK; GDISPH_ERR_INVALID_ARGUMENT unless r ≥ 0 and h > 0 are finite;"]
            #[doc = " GDISPH_ERR_OVERFLOW if W is not finite (h so small that H^−D overflows);"]
            #[doc = " GDISPH_ERR_NULL_POINTER if w is NULL."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " `w` must be NULL or point to writable storage for one " $ctype "."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_kernel_ $name _w_ $d d_ $t>](r: $t, h: $t, w: *mut $t) -> c_int {
                guard(|| {
                    let w = check_mut(w)?;
                    let v = value::<$t, $d, $K>(r, h, |k, r, h| Kernel::<$t, $d>::w(k, r, h))?;
                    // SAFETY: checked above; valid by the caller's contract.
                    unsafe { write(w, v) }
                })
            }

            #[doc = " @brief ∂W/∂r of the " $title " kernel in " $d "D (" $ctype ")."]
            #[doc = ""]
            #[doc = " ∂W/∂r = σ_" $d " / H^(" $d "+1) · f′(r/H), H = " $gamma " h, " $shape "; 0 for r ≥ H."]
            #[doc = ""]
            #[doc = " @param r the distance r ≥ 0."]
            #[doc = " @param h the smoothing length h > 0."]
            #[doc = " @param dw_dr where to write ∂W/∂r at fixed h."]
            #[doc = " @return GDISPH_OK; GDISPH_ERR_INVALID_ARGUMENT unless r ≥ 0 and h > 0 are finite;"]
            #[doc = " GDISPH_ERR_OVERFLOW if the value is not finite; GDISPH_ERR_NULL_POINTER if dw_dr is NULL."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " `dw_dr` must be NULL or point to writable storage for one " $ctype "."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_kernel_ $name _dw_dr_ $d d_ $t>](r: $t, h: $t, dw_dr: *mut $t) -> c_int {
                guard(|| {
                    let dw_dr = check_mut(dw_dr)?;
                    let v = value::<$t, $d, $K>(r, h, |k, r, h| Kernel::<$t, $d>::dw_dr(k, r, h))?;
                    // SAFETY: checked above; valid by the caller's contract.
                    unsafe { write(dw_dr, v) }
                })
            }

            #[doc = " @brief ∂W/∂h of the " $title " kernel in " $d "D (" $ctype ")."]
            #[doc = ""]
            #[doc = " ∂W/∂h = −(" $d " W + r ∂W/∂r)/h at fixed r (the scaling identity of W = h^−" $d " F(r/h)),"]
            #[doc = " with W(r, h) = σ_" $d " / H^" $d " · f(r/H), H = " $gamma " h, " $shape "."]
            #[doc = ""]
            #[doc = " @param r the distance r ≥ 0."]
            #[doc = " @param h the smoothing length h > 0."]
            #[doc = " @param dw_dh where to write ∂W/∂h at fixed r."]
            #[doc = " @return GDISPH_OK; GDISPH_ERR_INVALID_ARGUMENT unless r ≥ 0 and h > 0 are finite;"]
            #[doc = " GDISPH_ERR_OVERFLOW if the value is not finite; GDISPH_ERR_NULL_POINTER if dw_dh is NULL."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " `dw_dh` must be NULL or point to writable storage for one " $ctype "."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_kernel_ $name _dw_dh_ $d d_ $t>](r: $t, h: $t, dw_dh: *mut $t) -> c_int {
                guard(|| {
                    let dw_dh = check_mut(dw_dh)?;
                    let v = value::<$t, $d, $K>(r, h, |k, r, h| Kernel::<$t, $d>::dw_dh(k, r, h))?;
                    // SAFETY: checked above; valid by the caller's contract.
                    unsafe { write(dw_dh, v) }
                })
            }

            #[doc = " @brief W, ∂W/∂r and ∂W/∂h of the " $title " kernel in " $d "D together (" $ctype ")."]
            #[doc = ""]
            #[doc = " W = σ_" $d " / H^" $d " · f(r/H), ∂W/∂r = σ_" $d " / H^(" $d "+1) · f′(r/H),"]
            #[doc = " ∂W/∂h = −(" $d " W + r ∂W/∂r)/h, H = " $gamma " h, " $shape "."]
            #[doc = ""]
            #[doc = " @param r the distance r ≥ 0."]
            #[doc = " @param h the smoothing length h > 0."]
            #[doc = " @param value where to write the three values."]
            #[doc = " @return GDISPH_OK; GDISPH_ERR_INVALID_ARGUMENT unless r ≥ 0 and h > 0 are finite;"]
            #[doc = " GDISPH_ERR_OVERFLOW if a value is not finite; GDISPH_ERR_NULL_POINTER if value is NULL."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " `value` must be NULL or point to a writable gdisph_kernel_value_" $t "."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_kernel_ $name _evaluate_ $d d_ $t>](
                r: $t,
                h: $t,
                value: *mut [<gdisph_kernel_value_ $t>],
            ) -> c_int {
                guard(|| {
                    let value = check_mut(value)?;
                    let v = evaluate::<$t, $d, $K>(r, h)?;
                    // SAFETY: checked above; valid by the caller's contract.
                    unsafe { write(value, v.into()) }
                })
            }
        }
    };
}

/// The entry points of one kernel: every float type and dimension.
macro_rules! kernel {
    ($name:ident, $K:ident, $title:literal, $gamma:literal, [$shape1:literal, $shape2:literal, $shape3:literal]) => {
        kernel_fns!($name, $K, $title, $gamma, f32, "float", 1, $shape1);
        kernel_fns!($name, $K, $title, $gamma, f32, "float", 2, $shape2);
        kernel_fns!($name, $K, $title, $gamma, f32, "float", 3, $shape3);
        kernel_fns!($name, $K, $title, $gamma, f64, "double", 1, $shape1);
        kernel_fns!($name, $K, $title, $gamma, f64, "double", 2, $shape2);
        kernel_fns!($name, $K, $title, $gamma, f64, "double", 3, $shape3);
        support_radius_fn!($name, $K, $title, $gamma, f32, "float");
        support_radius_fn!($name, $K, $title, $gamma, f64, "double");
    };
}

/// The support-radius entry point of one kernel in one float type.
macro_rules! support_radius_fn {
    ($name:ident, $K:ident, $title:literal, $gamma:literal, $t:ident, $ctype:literal) => {
        pastey::paste! {
            #[doc = " @brief The support radius of the " $title " kernel (" $ctype "): H = " $gamma " h."]
            #[doc = ""]
            #[doc = " W(r, h) = 0 for r ≥ H in every dimension."]
            #[doc = ""]
            #[doc = " @param h the smoothing length h > 0."]
            #[doc = " @param radius where to write H."]
            #[doc = " @return GDISPH_OK; GDISPH_ERR_INVALID_ARGUMENT unless h > 0 is finite; GDISPH_ERR_OVERFLOW"]
            #[doc = " if H overflows; GDISPH_ERR_NULL_POINTER if radius is NULL."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " `radius` must be NULL or point to writable storage for one " $ctype "."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_kernel_ $name _support_radius_ $t>](h: $t, radius: *mut $t) -> c_int {
                guard(|| {
                    let radius = check_mut(radius)?;
                    let v = support_radius::<$t, $K>(h)?;
                    // SAFETY: checked above; valid by the caller's contract.
                    unsafe { write(radius, v) }
                })
            }
        }
    };
}

kernel!(
    cubic_spline,
    CubicSpline,
    "cubic spline M4",
    "2",
    [
        "f(q) = 1 − 6q² + 6q³ (q < ½), 2(1 − q)³ (½ ≤ q < 1), σ_1 = 4/3",
        "f(q) = 1 − 6q² + 6q³ (q < ½), 2(1 − q)³ (½ ≤ q < 1), σ_2 = 40/(7π)",
        "f(q) = 1 − 6q² + 6q³ (q < ½), 2(1 − q)³ (½ ≤ q < 1), σ_3 = 8/π"
    ]
);
kernel!(
    wendland_c2,
    WendlandC2,
    "Wendland C2",
    "2",
    [
        "f(q) = (1 − q)³(1 + 3q), σ_1 = 5/4",
        "f(q) = (1 − q)⁴(1 + 4q), σ_2 = 7/π",
        "f(q) = (1 − q)⁴(1 + 4q), σ_3 = 21/(2π)"
    ]
);
kernel!(
    wendland_c4,
    WendlandC4,
    "Wendland C4",
    "2",
    [
        "f(q) = (1 − q)⁵(1 + 5q + 8q²), σ_1 = 3/2",
        "f(q) = (1 − q)⁶(1 + 6q + 35q²/3), σ_2 = 9/π",
        "f(q) = (1 − q)⁶(1 + 6q + 35q²/3), σ_3 = 495/(32π)"
    ]
);
kernel!(
    wendland_c6,
    WendlandC6,
    "Wendland C6",
    "2",
    [
        "f(q) = (1 − q)⁷(1 + 7q + 19q² + 21q³), σ_1 = 55/32",
        "f(q) = (1 − q)⁸(1 + 8q + 25q² + 32q³), σ_2 = 78/(7π)",
        "f(q) = (1 − q)⁸(1 + 8q + 25q² + 32q³), σ_3 = 1365/(64π)"
    ]
);
kernel!(
    gaussian,
    Gaussian,
    "Gaussian (truncated at 3h, renormalised)",
    "3",
    [
        "f(q) = e^(−9q²) − e^(−9), σ_1 = 3/∫_{|s|<3}(e^(−s²) − e^(−9)) ds = 1.693313554",
        "f(q) = e^(−9q²) − e^(−9), σ_2 = 3²/∫_{|s|<3}(e^(−s²) − e^(−9)) d²s = 2.868328775",
        "f(q) = e^(−9q²) − e^(−9), σ_3 = 3³/∫_{|s|<3}(e^(−s²) − e^(−9)) d³s = 4.863181197"
    ]
);
kernel!(
    quintic_spline,
    QuinticSpline,
    "quintic spline M6",
    "3",
    [
        "f(q) = 243(1 − q)⁵ − 6(2 − 3q)⁵ + 15(1 − 3q)⁵, each term where its base is positive, σ_1 = 1/40",
        "f(q) = 243(1 − q)⁵ − 6(2 − 3q)⁵ + 15(1 − 3q)⁵, each term where its base is positive, σ_2 = 63/(478π)",
        "f(q) = 243(1 − q)⁵ − 6(2 − 3q)⁵ + 15(1 − 3q)⁵, each term where its base is positive, σ_3 = 9/(40π)"
    ]
);

//! The pair equations of SSPH, DISPH and GDISPH.
//!
//! A scheme is prepared once from its parameter struct (`gdisph_<scheme>_params_<T>`, with
//! defaults from `gdisph_<scheme>_params_default_<T>`) by `gdisph_<scheme>_new_<T>` into an
//! opaque object holding the gas constants, the kernel and (GDISPH) the Riemann solver, and
//! freed by `gdisph_<scheme>_free_<T>`. The two passes are then, for each particle i:
//!
//! 1. density: zero a `gdisph_density_sum_<T>`, call `gdisph_<scheme>_density_self_<D>d_<T>`
//!    once and `gdisph_<scheme>_density_neighbour_<D>d_<T>` for every neighbour j, then
//!    `gdisph_<scheme>_density_finish_<D>d_<T>` gives the particle's `gdisph_derived_<T>`;
//! 2. force: `gdisph_<scheme>_force_<D>d_<T>` for every neighbour j gives the pair's
//!    contribution to dv_i/dt and du_i/dt (sum them) and its signal velocity (keep the
//!    largest).
//!
//! The pair geometry is r_ij = r_i − r_j from the two positions' first D components: in a
//! periodic box pass j's nearest image. The pair functions are those of
//! [`gdisph_kernel::schemes`] with first-order (particle-value) Riemann states.

mod check;
mod concrete;
mod density;
mod force;
mod object;
mod pass;

pub use object::Prepared;

use self::concrete::Concrete;
use self::density::density_fns;
use self::force::force_fn;
use self::object::{free_fn, gdisph_scheme_types, prepare_gdisph, prepare_viscous, viscous_scheme_types};
use self::pass::{ForcePass, pass_fns};
use crate::error::{GDISPH_ERR_INVALID_ARGUMENT, GDISPH_KERNEL_CUBIC_SPLINE, GDISPH_SOLVER_ANRS, GDISPH_SWITCH_OFF};
use crate::ffi::{address, check_all, check_mut, deref, guard, read, slice, slice_mut, write};
use crate::types::{
    CDerived, CParticle, gdisph_density_sum_f32, gdisph_density_sum_f64, gdisph_derived_f32, gdisph_derived_f64,
    gdisph_force_f32, gdisph_force_f64, gdisph_pair, gdisph_particle_f32, gdisph_particle_f64,
};
use core::ffi::c_int;
use gdisph_kernel::riemann::AnySolver;
use gdisph_kernel::schemes::{Disph, Gdisph, Particle, Ssph, Viscosity};

/// The density and force entry points of one scheme in one float type and dimension.
macro_rules! pair_fns {
    (
        $s:ident, $title:literal, $t:ident, $ctype:literal, $d:literal,
        $weight:literal, $density:literal, [$($force:literal),*]
    ) => {
        density_fns!($s, $title, $t, $ctype, $d, $weight, $density);
        force_fn!($s, $title, $t, $ctype, $d, [$($force),*]);
        pass_fns!($s, $title, $t, $ctype, $d, $density);
    };
}

/// Every entry point of one scheme.
macro_rules! scheme {
    ($s:ident, $title:literal, $weight:literal, $density:literal, [$($force:literal),* $(,)?]) => {
        free_fn!($s, $title, f32, "float");
        free_fn!($s, $title, f64, "double");
        pair_fns!($s, $title, f32, "float", 1, $weight, $density, [$($force),*]);
        pair_fns!($s, $title, f32, "float", 2, $weight, $density, [$($force),*]);
        pair_fns!($s, $title, f32, "float", 3, $weight, $density, [$($force),*]);
        pair_fns!($s, $title, f64, "double", 1, $weight, $density, [$($force),*]);
        pair_fns!($s, $title, f64, "double", 2, $weight, $density, [$($force),*]);
        pair_fns!($s, $title, f64, "double", 3, $weight, $density, [$($force),*]);
    };
}

viscous_scheme_types!(ssph, Ssph, "SSPH", f32, "float");
viscous_scheme_types!(ssph, Ssph, "SSPH", f64, "double");
viscous_scheme_types!(disph, Disph, "DISPH", f32, "float");
viscous_scheme_types!(disph, Disph, "DISPH", f64, "double");
gdisph_scheme_types!(f32, "float");
gdisph_scheme_types!(f64, "double");

scheme!(
    ssph,
    "SSPH",
    "x = m",
    "y_i = ρ_i = Σ_j m_j W_ij(h_i)",
    [
        "dv_i/dt = −m_j [f_i P_i/ρ_i² ∇_i W_ij(h_i) + f_j P_j/ρ_j² ∇_i W_ij(h_j)] − m_j Π_ij ∇̄W_ij,",
        "du_i/dt = f_i P_i/ρ_i² m_j v_ij·∇_i W_ij(h_i) + ½ m_j Π_ij v_ij·∇̄W_ij,",
        "with ∇̄W_ij = ½[∇_i W_ij(h_i) + ∇_i W_ij(h_j)] and the Monaghan viscosity Π_ij of the parameters",
        "(standard SPH with grad-h terms; docs/equations.md §4);",
    ]
);
scheme!(
    disph,
    "DISPH",
    "x = U = m u",
    "y_i = q_i = Σ_j U_j W_ij(h_i) = P_i/(γ − 1)",
    [
        "m_i dv_i/dt = −[f_i P_i U_i U_j/q_i² ∇_i W_ij(h_i) + f_j P_j U_i U_j/q_j² ∇_i W_ij(h_j)] − m_i m_j Π_ij ∇̄W_ij,",
        "m_i du_i/dt = f_i P_i U_i U_j/q_i² v_ij·∇_i W_ij(h_i) + ½ m_i m_j Π_ij v_ij·∇̄W_ij,",
        "with U = m u, ∇̄W_ij = ½[∇_i W_ij(h_i) + ∇_i W_ij(h_j)] and the Monaghan viscosity Π_ij of the",
        "parameters evaluated with ρ = q/u (Saitoh & Makino 2013; Yuasa & Mori 2023 eqs. 12–13);",
    ]
);
scheme!(
    gdisph,
    "GDISPH",
    "x = U = m u",
    "y_i = q_i = Σ_j U_j W_ij(h_i) = P_i/(γ − 1)",
    [
        "m_i dv_i/dt = −[f_i P̃_i U_i U_j/q_i² ∇_i W_ij(h_i) + f_j P̃_j U_i U_j/q_j² ∇_i W_ij(h_j)],",
        "m_i du_i/dt = f_i P̃_i U_i U_j/q_i² v_ij·∇_i W_ij(h_i),",
        "with U = m u and P̃_i = P̃_j = p*_ij, the star pressure of the Riemann problem with i's state",
        "(ρ_i, v_i·e, P_i) on the left and j's (ρ_j, v_j·e, P_j) on the right along e = (r_j − r_i)/|r_j − r_i|",
        "(Yuasa & Mori 2023 eqs. 15–16); with GDISPH_SWITCH_BALSARA P̃_k = P_k + F̄ (p*_ij − P_k), F̄ = ½(F_i + F_j)",
        "(Yuasa & Mori 2023 eqs. 17–18), with GDISPH_SWITCH_MODIFIED F̄ = ½(F'_i + F'_j), F' = 1 + β(F − 1) (Yuasa & Mori 2023 eq. 40).",
        "No artificial viscosity, and p*_ij = p*_ji (a pair at r = 0 contributes only v_sig);",
    ]
);

//! The pair force shared by SSPH, DISPH and GDISPH (see the [module docs](super)).
//!
//! m_i dv_i/dt = −Σ_j [ x_i x_j f_ij P̃_i/y_i² ∇_i W_ij(h_i) + x_i x_j f_ji P̃_j/y_j² ∇_i W_ij(h_j) ],
//! m_i du_i/dt = Σ_j x_i x_j f_ij P̃_i/y_i² v_ij·∇_i W_ij(h_i),
//!
//! with x_j f_ij = x_j F_i − m_j C_i ([`Derived::f_grad`](super::Derived::f_grad),
//! [`Derived::grad_h_correction`](super::Derived::grad_h_correction); docs/equations.md §4.9).
//!
//! With x = m, y = ρ and P̃ = P this is SSPH with grad-h terms (Springel & Hernquist 2002;
//! docs/equations.md §4); with x = U, y = q it is DISPH (Saitoh & Makino 2013 eqs. 18–19; Yuasa & Mori 2023 eqs.
//! 12–13) and, with P̃ = p*_ij, GDISPH (Yuasa & Mori 2023 eqs. 15–16). Summing m_i v_i·dv_i/dt + m_i du_i/dt
//! over all particles cancels pair by pair for any per-particle f, x, y and any P̃ with
//! P̃_i(ij) = P̃_i(ji) (the term in P̃_i pairs with the j-side term of the (j, i) evaluation),
//! and the momentum change of each pair is antisymmetric whenever P̃ is, so both are conserved
//! to round-off.

use super::Side;
use crate::{Real, Vector};

/// The pressures the force uses for the two sides of a pair: P̃_i multiplies the h_i term,
/// P̃_j the h_j term.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairPressures<T> {
    /// P̃_i.
    pub i: T,
    /// P̃_j.
    pub j: T,
}

/// (dv_i/dt, du_i/dt) of the pair for the volume-element force with pressures `p`, given the
/// pair's kernel gradients (∇_i W_ij(h_i), ∇_i W_ij(h_j)) from [`pair_gradients`](super::pair_gradients).
#[inline(always)]
pub fn pair_force<T: Real, const D: usize>(
    i: &Side<'_, T, D>,
    j: &Side<'_, T, D>,
    (grad_i, grad_j): (Vector<T, D>, Vector<T, D>),
    p: PairPressures<T>,
) -> (Vector<T, D>, T) {
    let (di, dj) = (i.derived, j.derived);
    // x_i/m_i is exactly 1 for mass weights (and u_i for energy weights).
    let x_i_per_m = di.x / i.particle.mass;
    // x_j f_ij = x_j F_i − m_j C_i and x_i f_ji = x_i F_j − m_i C_j (Hopkins 2013); the
    // corrections are exactly zero for mass weights, which leaves F_i x_i x_j/m_i untouched.
    let p_i = p.i / (di.y * di.y);
    let p_j = p.j / (dj.y * dj.y);
    let (g_ij, g_ji) = grad_h_factors(i, j);
    let a_i = p_i * x_i_per_m * g_ij;
    let a_j = p_j * (dj.x / i.particle.mass) * g_ji;
    let dv_dt = -(grad_i * a_i + grad_j * a_j);
    let du_dt = a_i * (i.particle.velocity - j.particle.velocity).dot(grad_i);
    (dv_dt, du_dt)
}

/// (x_j f_ij, x_i f_ji) = (x_j F_i − m_j C_i, x_i F_j − m_i C_j) (Hopkins 2013; docs/equations.md §4.9).
#[inline(always)]
fn grad_h_factors<T: Real, const D: usize>(i: &Side<'_, T, D>, j: &Side<'_, T, D>) -> (T, T) {
    let (di, dj) = (i.derived, j.derived);
    (
        dj.x * di.f_grad - j.particle.mass * di.grad_h_correction,
        di.x * dj.f_grad - i.particle.mass * dj.grad_h_correction,
    )
}

/// The energy rates of the two sides' own terms, (du_i/dt from the h_i term with P̃_i = `p.i`,
/// du_j/dt from the h_j term with P̃_j = `p.j`): the `du_dt` of [`pair_force`] for each side of
/// the pair, linear in its pressure, so that a pressure difference (p*_ij − P_i) gives the part
/// of a side's heating that the Riemann pressure adds to DISPH's.
#[inline(always)]
pub fn own_term_energy_rates<T: Real, const D: usize>(
    i: &Side<'_, T, D>,
    j: &Side<'_, T, D>,
    (grad_i, grad_j): (Vector<T, D>, Vector<T, D>),
    p: PairPressures<T>,
) -> (T, T) {
    let (di, dj) = (i.derived, j.derived);
    let (g_ij, g_ji) = grad_h_factors(i, j);
    let v_ij = i.particle.velocity - j.particle.velocity;
    // j's own term is ∇_j W_ji(h_j)·v_ji = ∇_i W_ij(h_j)·v_ij.
    let du_i = p.i / (di.y * di.y) * (di.x / i.particle.mass) * g_ij * v_ij.dot(grad_i);
    let du_j = p.j / (dj.y * dj.y) * (dj.x / j.particle.mass) * g_ji * v_ij.dot(grad_j);
    (du_i, du_j)
}

/// The switched pressure F p* + (1 − F) P of Yuasa & Mori 2023 eqs. 17–18 and 40, written so that F = 1
/// gives p* and F = 0 gives P exactly (the reductions to GDISPH and DISPH are bit-for-bit).
#[inline(always)]
pub fn switched_pressure<T: Real>(f: T, p_star: T, p: T) -> T {
    f * p_star + (T::one() - f) * p
}

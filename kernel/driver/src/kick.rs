//! The kicks of the kick–drift–kick leapfrog (docs/equations.md §7.2), written as one update
//! at a particle's active time: the second half-kick of the step that ends there and the
//! first half-kick of the step that starts there.
//!
//! A step [t0, t1] of length τ starts with v_half = v(t0) + a(t0) k (k = τ/2, the kick) and
//! ends with v(t1) = v_half + a(t0)(τ/2 − k) + a(t1) τ/2, which is v_half + a(t1) τ/2 unless a
//! wake-up cut the step short (then τ/2 < k, and the excess of the first kick is taken back;
//! Durier & Dalla Vecchia 2012). u is integrated the same way.
//!
//! The kick is a *total-energy* update: the pair terms of every scheme satisfy
//! Σ_i m_i (v_i·dv_i/dt + du_i/dt) = 0 at the velocities v_i the force pass used, while a kick
//! Δv changes the kinetic energy by m (v + ½Δv)·Δv from the kicked velocity v. The difference
//! (v_used − v − ½Δv)·Δv, second order in the step, is added to u, so that with one step for
//! everybody total energy is conserved to round-off. Where it would take more than half of a
//! particle's u (a cold particle meeting a strong shock) the plain update is kept, and
//! counted.

use crate::state::Step;
use gdisph_kernel::schemes::{Force, Particle};
use gdisph_kernel::{Real, Vector};

/// A kick may lower u to this fraction of its value at most (counted in
/// [`Kicked::floor_hit`]): SWIFT's factor of 2. It replaces a cooling time-step criterion
/// (docs/equations.md §7.3), so a scheme that cools a particle faster than its energy allows
/// is held here and counted instead of collapsing the step.
pub const U_FLOOR: f64 = 0.5;

/// What a kick had to do besides the plain update.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Kicked {
    /// The energy residual was too large to return to u.
    pub correction_skipped: bool,
    /// u was held at [`U_FLOOR`] of its value.
    pub floor_hit: bool,
    /// u or v is not finite, or u is negative.
    pub unphysical: bool,
}

/// Ends the step of a particle at its active time with the force `f` just evaluated, after a
/// step of length `tau`, and starts its next step with a first half-kick of `next_kick`
/// (zero at the end of the run). `work` holds the velocity the force pass used and receives
/// v(t1) and u(t1); `step` receives the new step's state (the caller sets its ticks and bin).
#[inline]
pub fn kick<T: Real, const D: usize>(
    step: &mut Step<T, D>,
    work: &mut Particle<T, D>,
    f: &Force<T, D>,
    tau: T,
    next_kick: T,
) -> Kicked {
    let mut out = Kicked::default();
    let half = tau * T::lit(0.5);
    let v_used = work.velocity;
    let v_end = step.v_half + step.a * (half - step.kick) + f.dv_dt * half;
    let mut u_end = step.u_half + step.du * (half - step.kick) + f.du_dt * half;
    let floor = T::lit(U_FLOOR);
    if u_end < floor * step.u0 {
        u_end = floor * step.u0;
        out.floor_hit = true;
    }
    let dv2 = v_end - step.v_half;
    let dv1 = f.dv_dt * next_kick;
    let v_half = v_end + dv1;
    let mut u_half = u_end + f.du_dt * next_kick;
    if u_half < floor * u_end {
        u_half = floor * u_end;
        out.floor_hit = true;
    }
    let half_of = |v: Vector<T, D>| v * T::lit(0.5);
    let residual2 = (v_used - step.v_half - half_of(dv2)).dot(dv2);
    let residual1 = (v_used - v_end - half_of(dv1)).dot(dv1);
    if u_end + residual2 >= T::lit(0.5) * u_end && u_half + residual2 + residual1 >= T::lit(0.5) * u_half {
        u_end += residual2;
        u_half += residual2 + residual1;
    } else {
        out.correction_skipped = true;
    }
    out.unphysical = !(u_end >= T::zero() && u_end.is_finite() && u_half.is_finite() && v_half.is_finite());
    work.velocity = v_end;
    work.u = u_end;
    *step = Step { v_half, u_half, a: f.dv_dt, du: f.du_dt, kick: next_kick, u0: u_end, h0: work.h, ..*step };
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn a_step_of_constant_force_is_exact_and_conserves_energy() {
        // Constant a and the matching du = −v·a: KDK integrates v exactly and the residual
        // makes ½v² + u constant to round-off.
        let a = Vector::new([0.3_f64, -0.2]);
        let v0 = Vector::new([1.0, 0.5]);
        let mut step = Step { v_half: v0, u_half: 2.0, u0: 2.0, ..Step::default() };
        let mut work = Particle { velocity: v0, u: 2.0, mass: 1.0, h: 0.1, position: Vector::zero() };
        let e0 = 0.5 * v0.norm2() + 2.0;
        let dt = 0.01;
        let f = |v: Vector<f64, 2>| Force { dv_dt: a, du_dt: -v.dot(a), v_sig: 1.0, du_pair: 0.0 };
        // The start: a first half-kick only.
        let out = kick(&mut step, &mut work, &f(v0), 0.0, 0.5 * dt);
        assert_eq!(out, Kicked::default());
        for n in 1..=100 {
            // The force pass at t1 sees the predicted velocity v_half + a k.
            work.velocity = step.v_half + step.a * step.kick;
            let force = f(work.velocity);
            let out = kick(&mut step, &mut work, &force, dt, 0.5 * dt);
            assert_eq!(out, Kicked::default());
            assert_relative_eq!(work.velocity[0], v0[0] + a[0] * dt * n as f64, max_relative = 1e-12);
            assert_relative_eq!(0.5 * work.velocity.norm2() + work.u, e0, max_relative = 1e-13);
        }
    }

    #[test]
    fn a_cut_step_takes_back_the_excess_first_kick() {
        let a = Vector::new([1.0_f64]);
        let mut step = Step { v_half: Vector::zero(), u_half: 1.0, u0: 1.0, ..Step::default() };
        let mut work = Particle { velocity: Vector::zero(), u: 1.0, mass: 1.0, h: 0.1, position: Vector::zero() };
        let f = Force { dv_dt: a, du_dt: 0.0, v_sig: 1.0, du_pair: 0.0 };
        kick(&mut step, &mut work, &f, 0.0, 0.5);
        // Planned step 1, cut at 0.25 by a wake-up: v(0.25) = 0.25 exactly.
        kick(&mut step, &mut work, &f, 0.25, 0.0);
        assert_relative_eq!(work.velocity[0], 0.25, max_relative = 1e-15);
    }
}

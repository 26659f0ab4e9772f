//! The states of a pair's Riemann problem: first order (the particles' own values) or second
//! order (gradient-reconstructed, limited states at the pair midpoint; Inutsuka 2002 §3.3).

use super::{Derived, Pair, Particle, Side};
use crate::kernels::Kernel;
use crate::riemann::{RiemannError, RiemannSolver, State};
use crate::{IdealGas, Real, Vector};

/// How the left and right states of a pair's Riemann problem are formed.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum Reconstruction {
    /// The particles' own ρ, v·e, P (first order in space).
    #[default]
    FirstOrder,
    /// Each particle's values extrapolated along e with its gradients a fraction `reach` of the
    /// way to the pair midpoint (1: the midpoint, Inutsuka 2002's states), limited by minmod of
    /// the differences on either side of it ([`limited_states`]), so that the states stay
    /// between each particle's value and the pair mean (monotone and positive).
    SecondOrder {
        /// The fraction of the half-distance the states are extrapolated, in (0, 1].
        reach: f64,
    },
}

impl Reconstruction {
    /// The reach of the default second-order states, by measurement (docs/results.md,
    /// "Defaults"): at the midpoint (1) the pairs keep no dissipation in smooth flow, and in SPH,
    /// unlike on a grid, that dissipation is what damps the lattice's short acoustic waves: the
    /// start-up pulse that an initial discontinuity sends ahead of a rarefaction (2.7 % in ρ on
    /// SWIFT's Sod at t = 0.2, 1.7 % in SWIFT's own run) and the train of 4–6-spacing waves
    /// ahead of it for η ≥ 1.05. A reach of 0.7 keeps 30 % of the first-order jump in every
    /// pair: SWIFT's Sod 0.00246 against 0.00347 at the midpoint and 0.00411 first order (η
    /// 1.1), the strong shock 0.041 (0.040, 0.086), and a fitted convergence order of 0.95
    /// (0.88, 0.73).
    pub const DEFAULT_REACH: f64 = 0.7;

    /// Second-order states with the default reach.
    pub const SECOND_ORDER: Reconstruction = Reconstruction::SecondOrder { reach: Self::DEFAULT_REACH };

    /// Whether the states need the particles' gradients.
    pub fn is_second_order(self) -> bool {
        self.reach().is_some()
    }

    /// The reach of second-order states; `None` for first order.
    pub fn reach(self) -> Option<f64> {
        match self {
            Reconstruction::FirstOrder => None,
            Reconstruction::SecondOrder { reach } => Some(reach),
        }
    }
}

/// The gradients ∇ρ, ∇P and ∇v_k of one particle.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gradients<T, const D: usize> {
    /// ∇ρ.
    pub rho: Vector<T, D>,
    /// ∇P.
    pub p: Vector<T, D>,
    /// ∇v_k for each velocity component k.
    pub v: [Vector<T, D>; D],
}

impl<T: Default, const D: usize> Default for Gradients<T, D> {
    fn default() -> Self {
        Self { rho: Vector::default(), p: Vector::default(), v: core::array::from_fn(|_| Vector::default()) }
    }
}

/// The gradient pass's accumulator: ∇f_i = Σ_j V_j (f_j − f_i) ∇_i W_ij(h_i) with the volume
/// V_j = x_j/y_j (m_j/ρ_j or U_j/q_j), the difference form that is exact for constant f.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct GradientSum<T, const D: usize>(pub Gradients<T, D>);

impl<T: Real, const D: usize> GradientSum<T, D> {
    /// Adds neighbour j of particle i.
    #[inline(always)]
    pub fn add_neighbour<K: Kernel<T, D>>(
        &mut self,
        kernel: &K,
        i: (&Particle<T, D>, &Derived<T>),
        j: (&Particle<T, D>, &Derived<T>),
        pair: &Pair<T, D>,
    ) {
        if pair.r >= kernel.support_radius(i.0.h) || pair.r == T::zero() {
            return;
        }
        let grad = kernel.gradient(pair.r_ij, pair.r, i.0.h) * (j.1.x / j.1.y);
        let g = &mut self.0;
        g.rho += grad * (j.1.rho - i.1.rho);
        g.p += grad * (j.1.pressure - i.1.pressure);
        for k in 0..D {
            g.v[k] += grad * (j.0.velocity[k] - i.0.velocity[k]);
        }
    }

    /// The gradients.
    #[inline(always)]
    pub fn finish(self) -> Gradients<T, D> {
        self.0
    }
}

/// The states of a pair toward its midpoint from the particles' values f_i, f_j at distance r
/// and their slopes s_i, s_j along the pair axis, limited as a TVD scheme limits a cell face on
/// an unstructured grid (Darwish & Moukalled 2003; docs/equations.md §4.10): the slope of i is
/// taken as the mean of the differences on either side of i, so that 2 s_i r − (f_j − f_i)
/// is the difference on the far side of i from j, and the half-step to the midpoint is
/// minmod of the two, halved, and taken a fraction κ = `reach` of the way:
///
/// f_L = f_i + ½κ minmod(2 s_i r − Δ, Δ), f_R = f_j − ½κ minmod(2 s_j r − Δ, Δ), Δ = f_j − f_i.
///
/// Monotone for κ ≤ 1 (each state lies between its particle's value and the pair mean, so the
/// two never cross and no new extremum appears), exact at κ = 1 for a linear profile whose
/// slopes are exact, and first order across a jump between flat states (the far-side
/// differences vanish there), where limiting the particle slope against the central one,
/// minmod(s_i, Δ/r), still moved each state up to half-way to the mean.
#[inline(always)]
pub fn limited_states<T: Real>(f_i: T, f_j: T, slope_i: T, slope_j: T, r: T, reach: T) -> (T, T) {
    let d = f_j - f_i;
    let two_r = T::lit(2.0) * r;
    let half = T::lit(0.5) * reach;
    (f_i + half * minmod(two_r * slope_i - d, d), f_j - half * minmod(two_r * slope_j - d, d))
}

/// The minmod limiter of a difference `a` against the pair's difference `b`: the smaller in
/// magnitude when they agree in sign, else 0. With |minmod| ≤ |b| each half-step state stays
/// between its particle's value and the pair's mean, so the two states never cross.
#[inline(always)]
fn minmod<T: Real>(a: T, b: T) -> T {
    if a * b > T::zero() { if a.abs() < b.abs() { a } else { b } } else { T::zero() }
}

/// The pair's star pressure and velocity (p*, u*), with i on the left and j on the right along
/// e = (r_j − r_i)/|r_ij| (docs/equations.md §4).
#[inline(always)]
pub fn pair_star_state<T: Real, const D: usize, S: RiemannSolver<T>>(
    solver: &S,
    gas: &IdealGas<T>,
    reconstruction: Reconstruction,
    i: &Side<'_, T, D>,
    j: &Side<'_, T, D>,
    pair: &Pair<T, D>,
) -> Result<(T, T), RiemannError> {
    let e = pair.axis();
    let (di, dj) = (i.derived, j.derived);
    let u_i = i.particle.velocity.dot(e);
    let u_j = j.particle.velocity.dot(e);
    let (left, right) = match (reconstruction, i.gradients, j.gradients) {
        (Reconstruction::SecondOrder { reach }, Some(gi), Some(gj)) => {
            let reach = T::lit(reach);
            let limited =
                |f_i: T, f_j: T, slope_i: T, slope_j: T| limited_states(f_i, f_j, slope_i, slope_j, pair.r, reach);
            let axial = |g: &Gradients<T, D>| -> T {
                let mut s = T::zero();
                for k in 0..D {
                    s += e[k] * g.v[k].dot(e);
                }
                s
            };
            let (rho_l, rho_r) = limited(di.rho, dj.rho, gi.rho.dot(e), gj.rho.dot(e));
            let (p_l, p_r) = limited(di.pressure, dj.pressure, gi.p.dot(e), gj.p.dot(e));
            let (u_l, u_r) = limited(u_i, u_j, axial(gi), axial(gj));
            (
                State::from_validated(rho_l, u_l, p_l, gas.sound_speed(rho_l, p_l)),
                State::from_validated(rho_r, u_r, p_r, gas.sound_speed(rho_r, p_r)),
            )
        }
        _ => (
            State::from_validated(di.rho, u_i, di.pressure, di.sound_speed),
            State::from_validated(dj.rho, u_j, dj.pressure, dj.sound_speed),
        ),
    };
    solver.pressure_velocity(gas, &left, &right)
}

#[cfg(test)]
mod tests {
    extern crate std;
    use super::*;
    use crate::kernels::CubicSpline;
    use std::vec::Vec;

    /// The limited states of every neighbouring pair of a 1D lattice with profile f (unit
    /// weights, spacing dx): slopes from the SPH gradient pass, as the driver computes them.
    fn states(f: impl Fn(f64) -> f64, reach: f64) -> Vec<(f64, f64, f64, f64, f64)> {
        let dx = 0.01;
        let n = 60;
        let x: Vec<f64> = (0..n).map(|k| k as f64 * dx).collect();
        let h = 1.2 * dx;
        let k = CubicSpline;
        let slope = |i: usize| -> f64 {
            let mut s = 0.0;
            for j in 0..n {
                let r = x[i] - x[j];
                if j != i {
                    let g = Kernel::<f64, 1>::gradient(&k, Vector::new([r]), r.abs(), h)[0];
                    s += dx * (f(x[j]) - f(x[i])) * g;
                }
            }
            s
        };
        (10..n - 11)
            .map(|i| {
                let (l, r) = limited_states(f(x[i]), f(x[i + 1]), slope(i), slope(i + 1), dx, reach);
                (f(x[i]), f(x[i + 1]), l, r, f(x[i] + 0.5 * dx))
            })
            .collect()
    }

    fn between(v: f64, a: f64, b: f64) -> bool {
        v >= a.min(b) && v <= a.max(b)
    }

    #[test]
    fn a_step_gets_no_new_extrema_and_states_do_not_cross() {
        for (f_i, f_j, l, r, _) in states(|x| if x < 0.3 { 1.0 } else { 0.125 }, 1.0) {
            let mean = 0.5 * (f_i + f_j);
            assert!(between(l, f_i, mean) && between(r, mean, f_j), "{f_i} {f_j}: {l} {r}");
        }
    }

    #[test]
    fn a_step_between_flat_states_is_reconstructed_to_first_order() {
        // The SPH slope of the particle next to the jump is nonzero (its kernel reaches across);
        // the difference on its far side is zero, so the pair across the jump keeps its own
        // values, as a TVD scheme keeps a cell next to a discontinuity first order.
        for (f_i, f_j, l, r, _) in states(|x| if x < 0.3 { 1.0 } else { 0.125 }, 1.0) {
            assert_eq!((l, r), (f_i, f_j), "{f_i} {f_j}");
        }
    }

    #[test]
    fn a_smooth_ramp_is_reconstructed_to_second_order() {
        // A linear ramp: the lattice gradient is exact to the kernel's normalisation error
        // (below 1 % at η = 1.2), so both states meet at the midpoint value within 1 % of the
        // jump, where the first-order states are 50 % of the jump away.
        for (f_i, f_j, l, r, mid) in states(|x| 2.0 + 3.0 * x, 1.0) {
            let jump = (f_j - f_i).abs();
            assert!((l - mid).abs() < 0.01 * jump && (r - mid).abs() < 0.01 * jump, "{l} {r} vs {mid}");
            assert!(between(l, f_i, f_j) && between(r, f_i, f_j));
        }
    }

    #[test]
    fn a_shorter_reach_keeps_that_fraction_of_the_first_order_jump() {
        // On the ramp each state moves κ of the way from its particle's value to the midpoint
        // (to the lattice gradient's 1 %), so the pair's states differ by (1 − κ) of the jump.
        let reach = Reconstruction::DEFAULT_REACH;
        for (f_i, f_j, l, r, mid) in states(|x| 2.0 + 3.0 * x, reach) {
            let jump = f_j - f_i;
            let (l_expected, r_expected) = (f_i + reach * (mid - f_i), f_j - reach * (f_j - mid));
            assert!((l - l_expected).abs() < 0.01 * jump && (r - r_expected).abs() < 0.01 * jump, "{l} {r}");
            approx::assert_relative_eq!(r - l, (1.0 - reach) * jump, max_relative = 0.02);
        }
        // And across a jump between flat states it stays first order, with no new extrema.
        for (f_i, f_j, l, r, _) in states(|x| if x < 0.3 { 1.0 } else { 0.125 }, reach) {
            assert_eq!((l, r), (f_i, f_j));
        }
    }

    #[test]
    fn minmod_is_bounded_and_zero_at_extrema() {
        assert_eq!(minmod(1.0_f64, -1.0), 0.0);
        assert_eq!(minmod(0.0_f64, 3.0), 0.0);
        assert_eq!(minmod(2.0_f64, 3.0), 2.0);
        assert_eq!(minmod(-5.0_f64, -1.0), -1.0);
    }
}

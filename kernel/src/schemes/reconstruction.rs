//! The states of a pair's Riemann problem: first order (the particles' own values) or second
//! order (gradient-reconstructed, limited states at the pair midpoint; Inutsuka 2002 §3.3).

use super::{Derived, Pair, Particle, Side};
use crate::kernels::Kernel;
use crate::riemann::{RiemannError, RiemannSolver, State};
use crate::{IdealGas, Real, Vector};

/// How the left and right states of a pair's Riemann problem are formed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Reconstruction {
    /// The particles' own ρ, v·e, P (first order in space).
    #[default]
    FirstOrder,
    /// Each particle's values extrapolated to the pair midpoint along e with its gradients,
    /// slope-limited against the pair's central difference with van Leer's harmonic limiter so
    /// that the states stay between the two particles' values (monotone and positive).
    SecondOrder,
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

/// van Leer's harmonic limiter of a particle slope `a` against the central slope `b`:
/// 2ab/(a + b) when they agree in sign, else 0. Its magnitude is at most 2 min(|a|, |b|).
#[inline(always)]
fn van_leer<T: Real>(a: T, b: T) -> T {
    let ab = a * b;
    if ab > T::zero() { T::lit(2.0) * ab / (a + b) } else { T::zero() }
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
        (Reconstruction::SecondOrder, Some(gi), Some(gj)) => {
            let half = T::lit(0.5) * pair.r;
            let inv_r = pair.r.recip();
            let limited = |f_i: T, f_j: T, slope_i: T, slope_j: T| {
                let central = (f_j - f_i) * inv_r;
                (f_i + half * van_leer(slope_i, central), f_j - half * van_leer(slope_j, central))
            };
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
    use super::van_leer;

    #[test]
    fn van_leer_is_bounded_and_zero_at_extrema() {
        assert_eq!(van_leer(1.0_f64, -1.0), 0.0);
        assert_eq!(van_leer(0.0_f64, 3.0), 0.0);
        assert_eq!(van_leer(2.0_f64, 2.0), 2.0);
        let v = van_leer(10.0_f64, 1.0);
        assert!(v > 1.0 && v <= 2.0);
    }
}

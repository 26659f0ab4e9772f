//! Monaghan artificial viscosity and the Balsara switch (docs/equations.md §4).

use super::{Derived, Pair, Particle};
use crate::{Real, Vector};

/// Monaghan–Gingold artificial viscosity (Monaghan & Gingold 1983; Monaghan 1992 eq. 4.1):
///
/// Π_ij = (−α c̄_ij μ_ij + β μ_ij²)/ρ̄_ij for v_ij·r_ij < 0, else 0,
/// μ_ij = h̄_ij v_ij·r_ij/(r_ij² + ε h̄_ij²),
///
/// with bars the arithmetic means of the pair and ε = 0.01. It adds
/// dv_i/dt = −Σ_j m_j Π_ij ∇̄W_ij and du_i/dt = ½ Σ_j m_j Π_ij v_ij·∇̄W_ij,
/// ∇̄W_ij = ½[∇_i W_ij(h_i) + ∇_i W_ij(h_j)], which conserve momentum and energy pairwise.
/// With the Balsara switch, Π_ij is multiplied by ½(F_i + F_j).
///
/// ```
/// use gdisph_kernel::schemes::Viscosity;
/// let av = Viscosity::<f64>::default();
/// assert_eq!((av.alpha, av.beta, av.balsara), (1.0, 2.0, false));
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Viscosity<T> {
    /// α_AV, the linear (bulk) coefficient. Default 1 (Monaghan 1992; Phantom and SWIFT's
    /// Minimal SPH use 0.8–1).
    pub alpha: T,
    /// β_AV, the quadratic (von Neumann–Richtmyer) coefficient. Default 2 (= 2α).
    pub beta: T,
    /// Multiply Π_ij by ½(F_i + F_j), the Balsara (1995) switch. Default off.
    pub balsara: bool,
}

impl<T: Real> Default for Viscosity<T> {
    fn default() -> Self {
        Self { alpha: T::one(), beta: T::lit(2.0), balsara: false }
    }
}

/// ε in μ_ij's denominator r² + ε h̄², which keeps Π finite for close pairs.
pub const VISCOSITY_EPSILON: f64 = 0.01;

impl<T: Real> Viscosity<T> {
    /// No viscosity (α = β = 0).
    pub fn off() -> Self {
        Self { alpha: T::zero(), beta: T::zero(), balsara: false }
    }

    /// Π_ij for the pair (zero for receding pairs), Balsara factor included.
    #[inline(always)]
    pub fn pi_ij<const D: usize>(
        &self,
        i: (&Particle<T, D>, &Derived<T>),
        j: (&Particle<T, D>, &Derived<T>),
        pair: &Pair<T, D>,
    ) -> T {
        let v_dot_r = (i.0.velocity - j.0.velocity).dot(pair.r_ij);
        if v_dot_r >= T::zero() {
            return T::zero();
        }
        let half = T::lit(0.5);
        let h_bar = half * (i.0.h + j.0.h);
        let mu = h_bar * v_dot_r / (pair.r * pair.r + T::lit(VISCOSITY_EPSILON) * h_bar * h_bar);
        let c_bar = half * (i.1.sound_speed + j.1.sound_speed);
        let rho_bar = half * (i.1.rho + j.1.rho);
        let mut pi = (-self.alpha * c_bar * mu + self.beta * mu * mu) / rho_bar;
        if self.balsara {
            pi *= half * (i.1.balsara + j.1.balsara);
        }
        pi
    }

    /// The viscous contributions (dv_i/dt, du_i/dt) of the pair, given the mean gradient
    /// ∇̄W_ij.
    #[inline(always)]
    pub fn contribution<const D: usize>(
        &self,
        i: (&Particle<T, D>, &Derived<T>),
        j: (&Particle<T, D>, &Derived<T>),
        pair: &Pair<T, D>,
        mean_gradient: Vector<T, D>,
    ) -> (Vector<T, D>, T) {
        let pi = self.pi_ij(i, j, pair);
        if pi == T::zero() {
            return (Vector::zero(), T::zero());
        }
        let m_pi = j.0.mass * pi;
        let v_ij = i.0.velocity - j.0.velocity;
        (mean_gradient * (-m_pi), T::lit(0.5) * m_pi * v_ij.dot(mean_gradient))
    }
}

/// The Balsara (1995) factor F_i = |∇·v|/(|∇·v| + |∇×v| + 10⁻⁴ c_i/h_i) (Yuasa & Mori
/// 2023 eq. 39): ≈ 1 in compression, ≈ 0 in shear. When every term vanishes (a static, cold gas) it is
/// 1, which leaves the viscosity on; it has nothing to act on there anyway.
///
/// ```
/// use gdisph_kernel::schemes::balsara_factor;
/// assert!(balsara_factor(-3.0_f64, 0.0, 1.0, 0.1) > 0.99);
/// assert!(balsara_factor(0.0_f64, 2.0, 1.0, 0.1) == 0.0);
/// ```
#[inline(always)]
pub fn balsara_factor<T: Real>(div_v: T, curl_v: T, c: T, h: T) -> T {
    let d = div_v.abs();
    let denominator = d + curl_v + T::lit(1e-4) * c / h;
    if denominator > T::zero() { d / denominator } else { T::one() }
}

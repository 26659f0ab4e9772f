//! Godunov SPH (Inutsuka 2002) in the "Case 3" form of Cha & Whitworth (2003), and its
//! "Case 3-2" variant (Yuasa & Mori 2023 eqs. 32–36).

use super::reconstruction::{Reconstruction, pair_star_state};
use super::{Force, Pair, Scheme, SchemeError, Side, Weight, approach_speed, pair_gradients, signal_velocity};
use crate::kernels::Kernel;
use crate::riemann::RiemannSolver;
use crate::{IdealGas, Real};

/// The velocity GSPH's energy equation uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum GsphEnergy {
    /// v*_ij from the Riemann problem (Yuasa & Mori 2023 eq. 33): u* e plus a transverse part that drops out
    /// of the dot product with the kernel gradient.
    #[default]
    Case3,
    /// v*_ij = (v_i + v_j)/2 (Yuasa & Mori 2023 eqs. 35–36).
    Case3_2,
}

/// GSPH: with B_ij = ∇_i W_ij(h_i)/ρ_i² + ∇_i W_ij(h_j)/ρ_j²,
/// dv_i/dt = −Σ_j m_j p*_ij B_ij (Yuasa & Mori 2023 eq. 32),
/// du_i/dt = −Σ_j m_j p*_ij (v*_ij − v_i)·B_ij (Yuasa & Mori 2023 eq. 33; eq. 36 for Case 3-2).
/// p*_ij and u*_ij come from the Riemann problem along e = (r_j − r_i)/|r_ij| with i on the
/// left, so (v*_ij − v_i)·B_ij = (u*_ij − v_i·e)(e·B_ij). No viscosity parameter: the Riemann
/// solver supplies the dissipation. Yuasa & Mori (2023) use the Gaussian kernel with GSPH (docs/equations.md §4.5).
///
/// ```
/// use gdisph_kernel::IdealGas;
/// use gdisph_kernel::riemann::Exact;
/// use gdisph_kernel::schemes::{Gsph, GsphEnergy};
/// let s = Gsph::new(IdealGas::new(1.4_f64).unwrap(), Exact::default());
/// assert_eq!(s.energy, GsphEnergy::Case3);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gsph<T, S> {
    /// The gas.
    pub gas: IdealGas<T>,
    /// The Riemann solver.
    pub solver: S,
    /// Case 3 or Case 3-2.
    pub energy: GsphEnergy,
    /// First- or second-order Riemann states.
    pub reconstruction: Reconstruction,
}

impl<T: Real, S: RiemannSolver<T>> Gsph<T, S> {
    /// GSPH Case 3, first order, with `solver`.
    pub fn new(gas: IdealGas<T>, solver: S) -> Self {
        Self { gas, solver, energy: GsphEnergy::Case3, reconstruction: Reconstruction::FirstOrder }
    }
}

impl<T: Real, const D: usize, S: RiemannSolver<T>> Scheme<T, D> for Gsph<T, S> {
    const NAME: &'static str = "gsph";

    fn gas(&self) -> &IdealGas<T> {
        &self.gas
    }

    fn weight(&self) -> Weight {
        Weight::Mass
    }

    fn needs_gradients(&self) -> bool {
        self.reconstruction.is_second_order()
    }

    #[inline(always)]
    fn force<K: Kernel<T, D>>(
        &self,
        kernel: &K,
        i: &Side<'_, T, D>,
        j: &Side<'_, T, D>,
        pair: &Pair<T, D>,
    ) -> Result<Force<T, D>, SchemeError> {
        let (di, dj) = (i.derived, j.derived);
        let w = approach_speed(i.particle, j.particle, pair);
        let v_sig = signal_velocity(di.sound_speed, dj.sound_speed, w);
        if pair.r == T::zero() {
            return Ok(Force { v_sig, ..Force::default() });
        }
        let (p_star, u_star) = pair_star_state(&self.solver, &self.gas, self.reconstruction, i, j, pair)?;
        let (grad_i, grad_j) = pair_gradients(kernel, i.particle.h, j.particle.h, pair);
        let b = grad_i / (di.rho * di.rho) + grad_j / (dj.rho * dj.rho);
        let m_p = j.particle.mass * p_star;
        let dv_dt = b * (-m_p);
        let du_dt = match self.energy {
            GsphEnergy::Case3 => {
                let e = pair.axis();
                -m_p * (u_star - i.particle.velocity.dot(e)) * e.dot(b)
            }
            GsphEnergy::Case3_2 => T::lit(0.5) * m_p * (i.particle.velocity - j.particle.velocity).dot(b),
        };
        Ok(Force { dv_dt, du_dt, v_sig, du_pair: T::zero() })
    }
}

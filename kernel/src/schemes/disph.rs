//! Density-independent SPH (Saitoh & Makino 2013; Yuasa & Mori 2023 eqs. 10–13, 28–31).

use super::ssph::pressure_and_viscosity;
use super::{Force, Pair, Scheme, SchemeError, Side, Viscosity, Weight};
use crate::kernels::Kernel;
use crate::{IdealGas, Real};

/// DISPH: q_i = Σ_j U_j W_ij(h_i) = P_i/(γ − 1), U_j = m_j u_j;
/// m_i dv_i/dt = −Σ_j [ f_i P_i U_i U_j/q_i² ∇_i W_ij(h_i) + f_j P_j U_i U_j/q_j² ∇_i W_ij(h_j) ] + AV;
/// dU_i/dt = f_i Σ_j P_i U_i U_j/q_i² v_ij·∇_i W_ij(h_i) + AV heating,
/// with f_i = (1 + h_i/(D q_i) Σ_j U_j ∂W_ij(h_i)/∂h_i)^{−1} (Yuasa & Mori 2023 eq. 13). The viscosity uses
/// ρ_i = m_i q_i/U_i. Pressure is smooth across a contact discontinuity, so there is no
/// spurious surface tension; shocks still need the viscosity.
///
/// ```
/// use gdisph_kernel::IdealGas;
/// use gdisph_kernel::schemes::{Disph, Scheme, Weight};
/// let s = Disph::new(IdealGas::new(5.0 / 3.0_f32).unwrap());
/// assert_eq!(Scheme::<f32, 2>::weight(&s), Weight::InternalEnergy);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Disph<T> {
    /// The gas.
    pub gas: IdealGas<T>,
    /// The artificial viscosity (α = 1, β = 2, no Balsara switch by default).
    pub viscosity: Viscosity<T>,
}

impl<T: Real> Disph<T> {
    /// DISPH with the default viscosity.
    pub fn new(gas: IdealGas<T>) -> Self {
        Self { gas, viscosity: Viscosity::default() }
    }
}

impl<T: Real, const D: usize> Scheme<T, D> for Disph<T> {
    const NAME: &'static str = "disph";

    fn gas(&self) -> &IdealGas<T> {
        &self.gas
    }

    fn weight(&self) -> Weight {
        Weight::InternalEnergy
    }

    #[inline(always)]
    fn force<K: Kernel<T, D>>(
        &self,
        kernel: &K,
        i: &Side<'_, T, D>,
        j: &Side<'_, T, D>,
        pair: &Pair<T, D>,
    ) -> Result<Force<T, D>, SchemeError> {
        let grads = super::pair_gradients(kernel, i.particle.h, j.particle.h, pair);
        Ok(pressure_and_viscosity(&self.viscosity, i, j, pair, grads))
    }
}

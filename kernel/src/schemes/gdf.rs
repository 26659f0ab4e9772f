//! Geometric density-average force SPH (Wadsley et al. 2017, Gasoline2; Yuasa & Mori 2023 eqs. 22–27).

use super::{
    Force, Pair, Scheme, SchemeError, Side, Viscosity, Weight, approach_speed, pair_gradients, signal_velocity,
};
use crate::kernels::Kernel;
use crate::{IdealGas, Real};

/// GDF: dv_i/dt = −Σ_j m_j (P_i + P_j)/(ρ_i ρ_j) ∇̄W_ij + AV (Yuasa & Mori 2023 eq. 26),
/// du_i/dt = Σ_j m_j P_i/(ρ_i ρ_j) v_ij·∇̄W_ij + viscous heating (Yuasa & Mori 2023 eq. 27),
/// the σ = 1 form of Yuasa & Mori 2023 eq. 25, which avoids the density gradient of SSPH's σ = 2 form.
/// With variable h the kernel gradient is the pair mean ∇̄W_ij = ½[∇_i W_ij(h_i) + ∇_i W_ij(h_j)]
/// (as in Gasoline2), which keeps the force antisymmetric and the energy conserved.
///
/// ```
/// use gdisph_kernel::IdealGas;
/// use gdisph_kernel::schemes::Gdf;
/// assert_eq!(Gdf::new(IdealGas::new(1.4_f64).unwrap()).viscosity.alpha, 1.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gdf<T> {
    /// The gas.
    pub gas: IdealGas<T>,
    /// The artificial viscosity (α = 1, β = 2, no Balsara switch by default).
    pub viscosity: Viscosity<T>,
}

impl<T: Real> Gdf<T> {
    /// GDF with the default viscosity.
    pub fn new(gas: IdealGas<T>) -> Self {
        Self { gas, viscosity: Viscosity::default() }
    }
}

impl<T: Real, const D: usize> Scheme<T, D> for Gdf<T> {
    const NAME: &'static str = "gdf";

    fn gas(&self) -> &IdealGas<T> {
        &self.gas
    }

    fn weight(&self) -> Weight {
        Weight::Mass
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
        let (grad_i, grad_j) = pair_gradients(kernel, i.particle.h, j.particle.h, pair);
        let mean = (grad_i + grad_j) * T::lit(0.5);
        let m_over = j.particle.mass / (di.rho * dj.rho);
        let mut dv_dt = mean * (-(di.pressure + dj.pressure) * m_over);
        let mut du_dt = di.pressure * m_over * (i.particle.velocity - j.particle.velocity).dot(mean);
        let (av_dv, av_du) = self.viscosity.contribution((i.particle, di), (j.particle, dj), pair, mean);
        dv_dt += av_dv;
        du_dt += av_du;
        let w = approach_speed(i.particle, j.particle, pair);
        Ok(Force { dv_dt, du_dt, v_sig: signal_velocity(di.sound_speed, dj.sound_speed, w), du_pair: T::zero() })
    }
}

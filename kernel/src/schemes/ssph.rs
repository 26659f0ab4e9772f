//! Standard SPH with grad-h terms and Monaghan artificial viscosity (docs/equations.md §4; Yuasa & Mori 2023 eqs.
//! 1–4; Springel & Hernquist 2002; Monaghan 1992).

use super::volume_element::{PairPressures, pair_force};
use super::{Force, Pair, Scheme, SchemeError, Side, Viscosity, Weight, approach_speed, signal_velocity};
use crate::kernels::Kernel;
use crate::{IdealGas, Real, Vector};

/// Standard SPH: ρ_i = Σ_j m_j W_ij(h_i);
/// dv_i/dt = −Σ_j m_j [ f_i P_i/ρ_i² ∇_i W_ij(h_i) + f_j P_j/ρ_j² ∇_i W_ij(h_j) ] + AV;
/// du_i/dt = f_i P_i/ρ_i² Σ_j m_j v_ij·∇_i W_ij(h_i) + viscous heating.
///
/// ```
/// use gdisph_kernel::IdealGas;
/// use gdisph_kernel::schemes::{Scheme, Ssph, Weight};
/// let s = Ssph::new(IdealGas::new(1.4_f64).unwrap());
/// assert_eq!(Scheme::<f64, 3>::weight(&s), Weight::Mass);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ssph<T> {
    /// The gas.
    pub gas: IdealGas<T>,
    /// The artificial viscosity (α = 1, β = 2, no Balsara switch by default).
    pub viscosity: Viscosity<T>,
}

impl<T: Real> Ssph<T> {
    /// SSPH with the default viscosity.
    pub fn new(gas: IdealGas<T>) -> Self {
        Self { gas, viscosity: Viscosity::default() }
    }
}

impl<T: Real, const D: usize> Scheme<T, D> for Ssph<T> {
    const NAME: &'static str = "ssph";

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
        let grads = super::pair_gradients(kernel, i.particle.h, j.particle.h, pair);
        Ok(pressure_and_viscosity(&self.viscosity, i, j, pair, grads))
    }
}

/// The SSPH/DISPH force: the volume-element pressure force with P̃ = P plus Monaghan
/// viscosity with the mean gradient ∇̄W_ij, given the pair's two kernel gradients.
#[inline(always)]
pub(crate) fn pressure_and_viscosity<T: Real, const D: usize>(
    viscosity: &Viscosity<T>,
    i: &Side<'_, T, D>,
    j: &Side<'_, T, D>,
    pair: &Pair<T, D>,
    (grad_i, grad_j): (Vector<T, D>, Vector<T, D>),
) -> Force<T, D> {
    let p = PairPressures { i: i.derived.pressure, j: j.derived.pressure };
    let (mut dv_dt, mut du_dt) = pair_force(i, j, (grad_i, grad_j), p);
    let mean = (grad_i + grad_j) * T::lit(0.5);
    let (av_dv, av_du) = viscosity.contribution((i.particle, i.derived), (j.particle, j.derived), pair, mean);
    dv_dt += av_dv;
    du_dt += av_du;
    let w = approach_speed(i.particle, j.particle, pair);
    Force { dv_dt, du_dt, v_sig: signal_velocity(i.derived.sound_speed, j.derived.sound_speed, w), du_pair: T::zero() }
}

//! Standard SPH with Price (2008) artificial conductivity (Yuasa & Mori 2023,
//! unnumbered; docs/equations.md §4.2; Phantom's scheme).

use super::ssph::pressure_and_viscosity;
use super::{Force, Pair, Scheme, SchemeError, Side, Viscosity, Weight, pair_gradients};
use crate::kernels::Kernel;
use crate::{IdealGas, Real};

/// SSPH plus the artificial conductivity term of Price (2008, eq. 28):
/// du_i/dt += Σ_j m_j α_u v_sig^u (u_i − u_j)/ρ̄_ij e_ij·∇̄W_ij, v_sig^u = √(|P_i − P_j|/ρ̄_ij),
/// e_ij = r_ij/|r_ij|, ∇̄W_ij = ½[∇_i W_ij(h_i) + ∇_i W_ij(h_j)]. e_ij·∇̄W_ij ≤ 0, so heat flows
/// from the hotter particle; the term is antisymmetric in (i, j), so Σ m_i du_i/dt is unchanged.
///
/// ```
/// use gdisph_kernel::IdealGas;
/// use gdisph_kernel::schemes::SsphAc;
/// assert_eq!(SsphAc::new(IdealGas::new(1.4_f64).unwrap()).alpha_u, 1.0);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SsphAc<T> {
    /// The gas.
    pub gas: IdealGas<T>,
    /// The artificial viscosity (α = 1, β = 2, no Balsara switch by default).
    pub viscosity: Viscosity<T>,
    /// α_u, the conductivity coefficient. Default 1 (Price 2008).
    pub alpha_u: T,
}

impl<T: Real> SsphAc<T> {
    /// SSPH + AC with the default viscosity and α_u = 1.
    pub fn new(gas: IdealGas<T>) -> Self {
        Self { gas, viscosity: Viscosity::default(), alpha_u: T::one() }
    }
}

impl<T: Real, const D: usize> Scheme<T, D> for SsphAc<T> {
    const NAME: &'static str = "ssph-ac";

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
        let (grad_i, grad_j) = pair_gradients(kernel, i.particle.h, j.particle.h, pair);
        let mut f = pressure_and_viscosity(&self.viscosity, i, j, pair, (grad_i, grad_j));
        if pair.r > T::zero() {
            let (di, dj) = (i.derived, j.derived);
            let rho_bar = T::lit(0.5) * (di.rho + dj.rho);
            let v_sig_u = ((di.pressure - dj.pressure).abs() / rho_bar).sqrt();
            let e_dot_grad = (grad_i + grad_j).dot(pair.r_ij) * (T::lit(0.5) / pair.r);
            f.du_dt += j.particle.mass * self.alpha_u * v_sig_u * (i.particle.u - j.particle.u) / rho_bar * e_dot_grad;
        }
        Ok(f)
    }
}

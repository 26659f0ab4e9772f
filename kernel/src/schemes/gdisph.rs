//! Godunov DISPH (Yuasa & Mori 2023 eqs. 7–18 and 40).

use super::reconstruction::{Reconstruction, pair_star_state};
use super::volume_element::{PairPressures, own_term_energy_rates, pair_force, switched_pressure};
use super::{Force, Pair, Scheme, SchemeError, Side, Weight, approach_speed, signal_velocity};
use crate::kernels::Kernel;
use crate::riemann::RiemannSolver;
use crate::{IdealGas, Real, Vector};

/// Whether and how GDISPH mixes the Riemann pressure with the DISPH pressure.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub enum PressureSwitch<T> {
    /// Plain GDISPH: P̃ = p*_ij in both terms (Yuasa & Mori 2023 eqs. 15–16).
    #[default]
    Off,
    /// The Balsara-switched form (Yuasa & Mori 2023 eqs. 17–18): P̃_i = P_i + F̄ (p*_ij − P_i) with
    /// F̄ = ½(F_i + F_j), the DISPH term plus the switched Riemann correction.
    Balsara,
    /// The modified switch F'_i = 1 + β(F_i − 1) in place of F_i (Yuasa & Mori 2023 eq. 40): β = 1 is the
    /// Balsara form, β = 0 plain GDISPH. β should lie in [0, 1].
    Modified(T),
}

/// GDISPH: DISPH with the pressures replaced by the pair's Riemann pressure p*_ij,
/// dU_i/dt = f_i Σ_j p*_ij U_i U_j/q_i² v_ij·∇_i W_ij(h_i) (Yuasa & Mori 2023 eq. 15),
/// m_i dv_i/dt = −Σ_j [ f_i p*_ij U_i U_j/q_i² ∇_i W_ij(h_i) + f_j p*_ij U_i U_j/q_j² ∇_i W_ij(h_j) ]
/// (Yuasa & Mori 2023 eq. 16). There is no viscosity parameter: the Riemann solver supplies the
/// dissipation. The Riemann states use ρ_i = m_i q_i/U_i, P_i = (γ − 1) q_i and c_i.
///
/// The default solver type is [`Pvrs`](crate::riemann::Pvrs), Toro's primitive-variable
/// linearisation: a handful of flops, exact to second order in the jump, and chosen by
/// measurement (docs/results.md, "Defaults"). Across the strong cold/hot pairs of a blast wave it
/// gives a lower p* than the exact solver, and that is what keeps the pre-shock gas cold: with
/// the exact p* (or ANRS, which switches to the two-shock approximation there) the energy
/// equation heats the ambient particles within a kernel of the shock before it arrives (3D
/// Sedov at 32³: 1800 particles denser than 1.2 ρ0 beyond 1.1 r_s with ANRS, 3600 exact, 220
/// PVRS), while Sod and the strong shock tube are as accurate or better.
///
/// ```
/// use gdisph_kernel::IdealGas;
/// use gdisph_kernel::schemes::{Gdisph, PressureSwitch};
/// let s: Gdisph<f64> = Gdisph::new(IdealGas::new(5.0 / 3.0).unwrap(), Default::default());
/// assert_eq!(s.switch, PressureSwitch::Off);
/// ```
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Gdisph<T, S = crate::riemann::Pvrs> {
    /// The gas.
    pub gas: IdealGas<T>,
    /// The Riemann solver.
    pub solver: S,
    /// Plain, Balsara-switched or β-switched.
    pub switch: PressureSwitch<T>,
    /// First- or second-order Riemann states.
    pub reconstruction: Reconstruction,
    /// λ, the fraction of the pair's Riemann heating shared equally between its two sides
    /// (docs/equations.md §4.6): side i keeps (1 − λ)Δ_i of its own Δ_i = du_i(p*_ij) − du_i(P_i)
    /// and both sides gain λ(m_iΔ_i + m_jΔ_j)/(m_i + m_j), which goes to [`Force::du_pair`] so
    /// that a driver with time bins applies it to both over the same interval
    /// ([`Scheme::heats_by_pairs`]). 0 is Yuasa & Mori 2023 eq. 15. Momentum is eq. 16's and
    /// the pair's energy rate eq. 15's for every λ. λ should lie in [0, 1].
    ///
    /// Why: the two sides' own Δ differ from an equal share by an exchange first order in
    /// P_i − P_j, which behind a strong shock, where q changes 4600-fold across a pair, keeps an
    /// odd–even mode in u at η < 1.1 (docs/results.md, "Defaults"). λ ≥ 0.7 removes it at η = 1.05.
    pub share: T,
}

impl<T: Real, S: RiemannSolver<T>> Gdisph<T, S> {
    /// Plain first-order GDISPH with `solver`.
    pub fn new(gas: IdealGas<T>, solver: S) -> Self {
        Self { gas, solver, switch: PressureSwitch::Off, reconstruction: Reconstruction::FirstOrder, share: T::zero() }
    }

    /// The same scheme with `switch`.
    pub fn with_switch(self, switch: PressureSwitch<T>) -> Self {
        Self { switch, ..self }
    }
}

impl<T: Real, const D: usize, S: RiemannSolver<T>> Scheme<T, D> for Gdisph<T, S> {
    const NAME: &'static str = "gdisph";

    fn gas(&self) -> &IdealGas<T> {
        &self.gas
    }

    fn weight(&self) -> Weight {
        Weight::InternalEnergy
    }

    fn needs_gradients(&self) -> bool {
        self.reconstruction.is_second_order()
    }

    fn heats_by_pairs(&self) -> bool {
        self.share != T::zero()
    }

    #[inline(always)]
    fn force<K: Kernel<T, D>>(
        &self,
        kernel: &K,
        i: &Side<'_, T, D>,
        j: &Side<'_, T, D>,
        pair: &Pair<T, D>,
    ) -> Result<Force<T, D>, SchemeError> {
        Ok(self.pair_terms(kernel, i, j, pair)?.force_on_i(i, j))
    }

    /// One Riemann solve and one pair of kernel gradients for both sides: p*_ij = p*_ji bit
    /// for bit (every solver is mirror-exact, and the reversed pair negates e_ij and the
    /// velocities along it exactly), ∇_j W_ji(h) = −∇_i W_ij(h), and the switch's pressures
    /// swap sides.
    #[inline(always)]
    fn force_pair<K: Kernel<T, D>>(
        &self,
        kernel: &K,
        i: &Side<'_, T, D>,
        j: &Side<'_, T, D>,
        pair: &Pair<T, D>,
    ) -> Result<(Force<T, D>, Force<T, D>), SchemeError> {
        let t = self.pair_terms(kernel, i, j, pair)?;
        Ok((t.force_on_i(i, j), t.reversed().force_on_i(j, i)))
    }
}

/// What both sides of a GDISPH pair share, as seen from i: the signal velocity and, unless the
/// two particles coincide (r = 0, no direction and no force), the pressures each side's term
/// carries and the two kernel gradients.
#[derive(Clone, Copy)]
struct PairTerms<T, const D: usize> {
    v_sig: T,
    terms: Option<(PairPressures<T>, KernelGradients<T, D>)>,
    /// With a shared fraction λ > 0, (λ, P̃ − P of each side: the pressures of its Δ).
    excess: Option<(T, PairPressures<T>)>,
}

/// ∇_i W_ij(h_i) and ∇_i W_ij(h_j).
type KernelGradients<T, const D: usize> = (Vector<T, D>, Vector<T, D>);

impl<T: Real, const D: usize> PairTerms<T, D> {
    #[inline(always)]
    fn force_on_i(&self, i: &Side<'_, T, D>, j: &Side<'_, T, D>) -> Force<T, D> {
        match self.terms {
            Some((pressures, grads)) => {
                let (dv_dt, du_dt) = pair_force(i, j, grads, pressures);
                let (du_dt, du_pair) = match self.excess {
                    None => (du_dt, T::zero()),
                    Some((share, excess)) => {
                        let (m_i, m_j) = (i.particle.mass, j.particle.mass);
                        let (delta_i, delta_j) = own_term_energy_rates(i, j, grads, excess);
                        // Symmetric in i and j to the bit: both sides get the same number.
                        (du_dt - share * delta_i, share * (m_i * delta_i + m_j * delta_j) / (m_i + m_j))
                    }
                };
                Force { dv_dt, du_dt, v_sig: self.v_sig, du_pair }
            }
            None => Force { v_sig: self.v_sig, ..Force::default() },
        }
    }

    /// The same terms seen from j.
    #[inline(always)]
    fn reversed(&self) -> Self {
        let swap = |p: PairPressures<T>| PairPressures { i: p.j, j: p.i };
        Self {
            v_sig: self.v_sig,
            terms: self.terms.map(|(p, g)| (swap(p), (-g.1, -g.0))),
            excess: self.excess.map(|(share, p)| (share, swap(p))),
        }
    }
}

impl<T: Real, S: RiemannSolver<T>> Gdisph<T, S> {
    /// The pair's shared terms.
    #[inline(always)]
    fn pair_terms<K: Kernel<T, D>, const D: usize>(
        &self,
        kernel: &K,
        i: &Side<'_, T, D>,
        j: &Side<'_, T, D>,
        pair: &Pair<T, D>,
    ) -> Result<PairTerms<T, D>, SchemeError> {
        let (di, dj) = (i.derived, j.derived);
        let w = approach_speed(i.particle, j.particle, pair);
        let v_sig = signal_velocity(di.sound_speed, dj.sound_speed, w);
        if pair.r == T::zero() {
            return Ok(PairTerms { v_sig, terms: None, excess: None });
        }
        let p_star = pair_star_state(&self.solver, &self.gas, self.reconstruction, i, j, pair)?.0;
        let pressures = match self.switch {
            PressureSwitch::Off => PairPressures { i: p_star, j: p_star },
            PressureSwitch::Balsara => mixed(T::lit(0.5) * (di.balsara + dj.balsara), p_star, di.pressure, dj.pressure),
            PressureSwitch::Modified(beta) => {
                // F' = βF + (1 − β): bit-for-bit F at β = 1 and 1 at β = 0 (Yuasa & Mori 2023 eq. 40).
                let modified = |f: T| beta * f + (T::one() - beta);
                mixed(T::lit(0.5) * (modified(di.balsara) + modified(dj.balsara)), p_star, di.pressure, dj.pressure)
            }
        };
        let grads = super::pair_gradients(kernel, i.particle.h, j.particle.h, pair);
        let excess = (self.share != T::zero())
            .then(|| (self.share, PairPressures { i: pressures.i - di.pressure, j: pressures.j - dj.pressure }));
        Ok(PairTerms { v_sig, terms: Some((pressures, grads)), excess })
    }
}

/// The switched pressures of Yuasa & Mori 2023 eqs. 17–18 for the mean factor `f_bar`.
#[inline(always)]
fn mixed<T: Real>(f_bar: T, p_star: T, p_i: T, p_j: T) -> PairPressures<T> {
    PairPressures { i: switched_pressure(f_bar, p_star, p_i), j: switched_pressure(f_bar, p_star, p_j) }
}

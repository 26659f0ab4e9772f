//! The Sedov–Taylor point-blast similarity solution for a uniform, cold ambient medium.
//!
//! An energy E released at t = 0 at the origin (a plane in D = 1, a line in D = 2, a point in
//! D = 3) of an ideal gas (adiabatic index γ) at rest with uniform density ρ0 and zero pressure
//! drives a strong shock to the radius
//!
//! r_s(t) = (E t² / (α ρ0))^{1/(D+2)},   ṙ_s = 2 r_s / ((D + 2) t),
//!
//! with α(γ, D) fixed by energy conservation. Behind the shock the flow is self-similar in
//! λ = r / r_s: ρ = ρ2 g(λ), v = v2 f(λ), p = p2 h(λ), where (ρ2, v2, p2) is the strong-shock state
//! ([`Sedov::post_shock`]).
//!
//! # The closed form
//!
//! This follows Kamm & Timmes 2007 ("On efficient generation of numerically robust Sedov
//! solutions", LA-UR-07-2849) for the standard case ω = 0 (uniform ambient density), with j = D.
//! The solution is a curve parametrised by V = v t / r, from V0 = 2/((j+2)γ) at the origin to
//! V2 = 4/((j+2)(γ+1)) at the shock. With
//!
//! a = (j+2)(γ+1)/4, b = (γ+1)/(γ−1), c = (j+2)γ/2, d = 1/(1 − e V2), e = (2 + j(γ−1))/2,
//!
//! x1 = aV, x2 = b(cV − 1), x3 = d(1 − eV), x4 = b(1 − cV/γ) (all equal to 1 at the shock) and
//! the exponents
//!
//! α0 = 2/(j+2), α2 = −(γ−1)/(2(γ−1)+j), α3 = j/(2(γ−1)+j),
//! α1 = (j+2)γ/(2 + j(γ−1)) · [2j(2−γ)/(γ(j+2)²) − α2],
//! α4 = α1 (j+2)/(2−γ), α5 = 2/(γ−2),
//!
//! the profile is
//!
//! λ = x1^−α0 x2^−α2 x3^−α1,  f = x1 λ,  g = x2^α3 x3^α4 x4^α5,  h = x1^(jα0) x3^(α4−2α1) x4^(1+α5),
//!
//! and the energy integral gives (σ_1 = 2 for the two-sided slab, 1 for one side; σ_2 = 2π,
//! σ_3 = 4π)
//!
//! α = σ_j · 8 / ((j+2)² (γ² − 1)) · ∫_0^1 λ^(j−1) (g f² + h) dλ.
//!
//! # Numerics
//!
//! * The curve is parametrised by ln s with s = cV − 1 = x2/b, so that the origin (s → 0, where
//!   x2 → 0 and λ ∝ s^(−α2)) is approached without forming cV − 1 by subtraction; every factor
//!   is evaluated as a logarithm (`ln_1p`, `exp_m1`), and the small-argument behaviour is exact.
//! * α4 and α5 are each singular at γ = 2 (Kamm & Timmes's ω3 = j(2 − γ) = ω case) while g and
//!   h are not: the product x3^α4 x4^α5 is evaluated as exp(A ln x4 − α1(j+2) D) with
//!   A = (2 − α1(j+2))/(γ−2) written in closed form and D = ln(x3/x4)/(γ−2) from `ln_1p`, which
//!   is regular at γ = 2 (so γ = 2 exactly is an ordinary case here).
//! * The energy integral is adaptive Gauss–Kronrod in ln s ([`super::quadrature`]); its tail
//!   below λ = e^{−46/j} is added analytically.
//! * λ ↦ s is found by a bracketed Newton–bisection iteration on ln λ(ln s), which is monotone
//!   and asymptotically linear; the profile is never NaN on [0, r_s].
//!
//! # Special cases (ω = 0)
//!
//! Kamm & Timmes's special values ω1 = (3j − 2 + γ(2−j))/(γ+1), ω2 = (2(γ−1)+j)/γ and
//! ω3 = j(2−γ) meet ω = 0 only as follows:
//!
//! * ω2 > 0 for every γ > 1: never singular, and there is no vacuum from that side.
//! * ω3 = 0 at γ = 2, any j: handled by the regularised form above.
//! * ω1 = 0 only for j = 3, γ = 7, where d is infinite: the solution degenerates to the
//!   homologous flow f = λ, g = λ, h = λ³ (derived directly from the similarity equations;
//!   α = 4π/450), used for |γ − 7| ≤ 1e-9 ([`SedovBranch::Homologous`]).
//! * j = 3, γ > 7 (ω1 < ω): 1 − eV changes sign on [V0, V2] and the curve instead runs from V2
//!   to V* = 2/(j+2), where x4 = 0: the gas is swept into a shell λ* < λ ≤ 1 around a central
//!   vacuum (ρ = p = 0), [`SedovBranch::Vacuum`].
//!
//! # The planar (D = 1) energy convention
//!
//! In D = 1 the "blast" is a plane and the flow is symmetric about it. [`PlanarEnergy::TwoSided`]
//! (the default here, and what a 1D simulation that deposits E at x = 0 of a box [−L, L] has)
//! takes E to be the energy per unit area of the whole slab, both sides. Kamm & Timmes 2007 use
//! dV = dr in 1D, i.e. [`PlanarEnergy::OneSided`]: E is the energy of the half-space x > 0, and
//! their tabulated α(γ = 1.4) = 0.538548 is one-sided (this module gives 0.538743; the 3.6e-4
//! difference is in their pressure integral, see the tests). The two-sided α is exactly twice
//! the one-sided one: 1.07749 for γ = 1.4.
//! For D = 2 and 3 the convention is moot (E is the energy of the whole cylinder per unit length,
//! or of the whole sphere).
//!
//! Outside the shock the gas is at rest with ρ0 and the given ambient pressure p_a (which the
//! interior solution, a strong-shock solution, neglects).

mod curve;
mod energy;
mod invert;
mod profile;
mod types;

pub use energy::{alpha, alpha_with};
pub use profile::Sedov;
pub use types::{PlanarEnergy, SedovBranch, SedovError, SedovParams, SedovState, SimilarityPoint};

/// Published values of α used as test references, each with its source.
pub mod reference {
    /// Kamm & Timmes 2007, Table 4 (γ = 1.4, ω = 0): α for j = 1 (one-sided, dV = dr), j = 2 and
    /// j = 3, given to six figures (quoted the same in ExactPack's, LANL, regression tests). This
    /// module's values differ from them by 3.6e-4, 3.4e-5 and 1.4e-5 relatively; its own
    /// profile is verified against the Euler equations and its energy integral two ways.
    pub const KAMM_TIMMES_GAMMA_1_4: [(usize, f64); 3] = [(1, 0.538548), (2, 0.984041), (3, 0.851060)];

    /// The spherical γ = 5/3 shock-radius coefficient ξ0 = α^{−1/5} = 1.15167 usually quoted in
    /// the astrophysical literature (e.g. Ostriker & McKee 1988, Rev. Mod. Phys. 60, 1), i.e.
    /// α = ξ0^{−5} = 0.49361 (docs/equations.md §5.3: α ≈ 0.4936).
    pub const XI0_SPHERICAL_GAMMA_5_3: f64 = 1.15167;
}

#[cfg(test)]
mod tests;

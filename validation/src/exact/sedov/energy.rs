//! The energy integral and α(γ, D), the constant in the shock radius.

use super::curve::{Coefficients, CurvePoint};
use super::types::{PlanarEnergy, SedovBranch, SedovError};
use crate::exact::quadrature::{self, Tolerance};
use std::f64::consts::PI;

/// λ^j below which the energy integral is replaced by its analytic tail: e^{−46}.
const ENERGY_CUT_LN: f64 = -46.0;

impl Coefficients {
    /// ∫_0^1 λ^(j−1) (g f² + h) dλ.
    fn energy_integral(&self) -> Result<f64, SedovError> {
        let integrand = |p: CurvePoint| {
            let j = self.j;
            let kinetic = (p.ln_g + 2.0 * p.ln_f + j * p.ln_lambda).exp();
            let thermal = (p.ln_h + j * p.ln_lambda).exp();
            (kinetic + thermal) * p.dln_lambda
        };
        let tol = Tolerance { abs: 0.0, rel: 1e-13, max_intervals: 20_000 };
        match self.branch() {
            SedovBranch::Homologous => Ok(1.0 / 3.0),
            SedovBranch::Standard => {
                let lo = self.solve_standard(ENERGY_CUT_LN / self.j);
                let body = quadrature::integrate(|u| integrand(self.standard(u)), lo, self.ln_s2, tol)?;
                // Below λ_lo the integrand is λ^(j−1) h(0) to leading order.
                let p = self.standard(lo);
                let tail = (p.ln_h + self.j * p.ln_lambda).exp() / self.j;
                Ok(body.value + tail)
            }
            SedovBranch::Vacuum => {
                // Inner half in w = (W/2) τ⁴, which smooths the w^α5 behaviour of g at the vacuum
                // edge; outer half in dv, which resolves the shock side.
                let half = 0.5 * self.vacuum_width();
                let inner = quadrature::integrate(
                    |tau| {
                        let w = half * tau.powi(4);
                        if w == 0.0 { 0.0 } else { -integrand(self.vacuum_w(w)) * 4.0 * half * tau.powi(3) }
                    },
                    0.0,
                    1.0,
                    tol,
                )?;
                let outer = quadrature::integrate(|dv| -integrand(self.vacuum_dv(dv)), 0.0, half, tol)?;
                Ok(inner.value + outer.value)
            }
        }
    }

    /// σ_j · 8 / ((j+2)² (γ² − 1)) times the energy integral.
    pub(super) fn alpha(&self, planar: PlanarEnergy) -> Result<f64, SedovError> {
        let sigma = match (self.j as usize, planar) {
            (1, PlanarEnergy::TwoSided) => 2.0,
            (1, PlanarEnergy::OneSided) => 1.0,
            (2, _) => 2.0 * PI,
            _ => 4.0 * PI,
        };
        let jp2 = self.j + 2.0;
        Ok(sigma * 8.0 / (jp2 * jp2 * (self.gamma - 1.0) * (self.gamma + 1.0)) * self.energy_integral()?)
    }
}

/// α(γ, D) for the whole space: in D = 1 E is the energy of the whole (two-sided) slab.
///
/// Equivalent to [`alpha_with`]`(gamma, dim, PlanarEnergy::TwoSided)`; Kamm & Timmes's planar
/// value is [`PlanarEnergy::OneSided`], half of this.
pub fn alpha(gamma: f64, dim: usize) -> Result<f64, SedovError> {
    alpha_with(gamma, dim, PlanarEnergy::TwoSided)
}

/// α(γ, D) = σ_D · 8 / ((D+2)² (γ² − 1)) · ∫_0^1 λ^(D−1) (g f² + h) dλ, the constant in
/// r_s = (E t² / (α ρ0))^{1/(D+2)}, with the planar convention `planar`.
pub fn alpha_with(gamma: f64, dim: usize, planar: PlanarEnergy) -> Result<f64, SedovError> {
    Coefficients::new(gamma, dim)?.alpha(planar)
}

//! The blast wave in physical units: the shock, the post-shock and ambient states, and the
//! profile sampled at any (r, t).

use super::curve::Coefficients;
use super::types::{SedovBranch, SedovError, SedovParams, SedovState, SimilarityPoint};

/// A Sedov–Taylor blast wave: α computed once, then the shock and the profile at any (r, t).
#[derive(Debug, Clone, Copy)]
pub struct Sedov {
    params: SedovParams,
    coefficients: Coefficients,
    alpha: f64,
}

impl Sedov {
    /// Validates the parameters and computes α.
    pub fn new(params: SedovParams) -> Result<Self, SedovError> {
        let coefficients = Coefficients::new(params.gamma, params.dim)?;
        if !(params.energy.is_finite() && params.energy > 0.0) {
            return Err(SedovError::InvalidEnergy(params.energy));
        }
        if !(params.rho0.is_finite() && params.rho0 > 0.0) {
            return Err(SedovError::InvalidDensity(params.rho0));
        }
        if !(params.ambient_pressure.is_finite() && params.ambient_pressure >= 0.0) {
            return Err(SedovError::InvalidAmbientPressure(params.ambient_pressure));
        }
        let alpha = coefficients.alpha(params.planar)?;
        Ok(Self { params, coefficients, alpha })
    }

    /// The parameters this solution was built from.
    pub fn params(&self) -> &SedovParams {
        &self.params
    }

    /// α(γ, D) in this problem's convention.
    pub fn alpha(&self) -> f64 {
        self.alpha
    }

    /// Which form of the solution applies.
    pub fn branch(&self) -> SedovBranch {
        self.coefficients.branch()
    }

    fn check_time(t: f64) -> Result<(), SedovError> {
        if t.is_finite() && t > 0.0 { Ok(()) } else { Err(SedovError::InvalidTime(t)) }
    }

    /// r_s(t) = (E t² / (α ρ0))^{1/(D+2)} (evaluated in logarithms, so it cannot overflow early;
    /// [`SedovError::Unrepresentable`] if it is still 0 or ∞ in f64).
    pub fn shock_radius(&self, t: f64) -> Result<f64, SedovError> {
        Self::check_time(t)?;
        let ln = (self.params.energy.ln() + 2.0 * t.ln() - self.alpha.ln() - self.params.rho0.ln())
            / (self.coefficients.j + 2.0);
        let radius = ln.exp();
        if radius.is_finite() && radius > 0.0 { Ok(radius) } else { Err(SedovError::Unrepresentable { t, radius }) }
    }

    /// ṙ_s(t) = 2 r_s / ((D + 2) t).
    pub fn shock_speed(&self, t: f64) -> Result<f64, SedovError> {
        Ok(2.0 * self.shock_radius(t)? / ((self.coefficients.j + 2.0) * t))
    }

    /// The strong-shock (Rankine–Hugoniot, p_a → 0) state just behind the shock:
    /// ρ2 = ρ0 (γ+1)/(γ−1), v2 = 2 ṙ_s/(γ+1), p2 = 2 ρ0 ṙ_s²/(γ+1), u2 = p2/((γ−1) ρ2) = v2²/2.
    pub fn post_shock(&self, t: f64) -> Result<SedovState, SedovError> {
        let speed = self.shock_speed(t)?;
        let g = self.params.gamma;
        let rho = self.params.rho0 * (g + 1.0) / (g - 1.0);
        let v = 2.0 * speed / (g + 1.0);
        let p = 2.0 * self.params.rho0 * speed * speed / (g + 1.0);
        let state = SedovState { rho, v, p, u: p / ((g - 1.0) * rho) };
        if [state.rho, state.v, state.p, state.u].iter().all(|x| x.is_finite() && *x > 0.0) {
            Ok(state)
        } else {
            Err(SedovError::Unrepresentable { t, radius: self.shock_radius(t)? })
        }
    }

    /// The ambient state ahead of the shock: ρ0, v = 0, p_a, u = p_a/((γ−1) ρ0).
    pub fn ambient(&self) -> SedovState {
        let p = self.params.ambient_pressure;
        SedovState { rho: self.params.rho0, v: 0.0, p, u: p / ((self.params.gamma - 1.0) * self.params.rho0) }
    }

    /// The dimensionless profile at λ ∈ [0, 1] (λ = 1 is just behind the shock, λ = 0 the
    /// centre). Inside the vacuum of [`SedovBranch::Vacuum`] f = g = h = h/g = 0, V = V*.
    pub fn similarity(&self, lambda: f64) -> Result<SimilarityPoint, SedovError> {
        if !(0.0..=1.0).contains(&lambda) {
            return Err(SedovError::InvalidLambda(lambda));
        }
        Ok(match self.coefficients.point(lambda) {
            Some(p) => SimilarityPoint { lambda, ..p.similarity() },
            None => SimilarityPoint { lambda, v_sedov: self.coefficients.vstar, f: 0.0, g: 0.0, h: 0.0, h_over_g: 0.0 },
        })
    }

    /// The inner edge λ* of the shell in the vacuum branch (0 otherwise).
    pub fn vacuum_radius_fraction(&self) -> f64 {
        match self.branch() {
            SedovBranch::Vacuum => self.coefficients.vacuum(self.coefficients.vacuum_width(), 0.0).ln_lambda.exp(),
            _ => 0.0,
        }
    }

    /// The state at distance r ≥ 0 from the centre at time t > 0: ρ2 g, v2 f, p2 h and
    /// u = p2/((γ−1)ρ2) · h/g for r ≤ r_s (r = r_s gives the post-shock state), the ambient state
    /// for r > r_s.
    pub fn state(&self, r: f64, t: f64) -> Result<SedovState, SedovError> {
        if !(r.is_finite() && r >= 0.0) {
            return Err(SedovError::InvalidRadius(r));
        }
        let rs = self.shock_radius(t)?;
        if r > rs {
            return Ok(self.ambient());
        }
        let shock = self.post_shock(t)?;
        let s = self.similarity((r / rs).min(1.0))?;
        Ok(SedovState { rho: shock.rho * s.g, v: shock.v * s.f, p: shock.p * s.h, u: shock.u * s.h_over_g })
    }

    /// The state at a particle position `x` for a blast centred at `centre` (r = |x − centre|
    /// over the D components given; in the planar problem pass the x coordinates only, or
    /// positions whose other components equal the centre's), with the velocity vector
    /// v (x − centre)/r (zero at the centre).
    pub fn state_at<const D: usize>(
        &self,
        x: [f64; D],
        centre: [f64; D],
        t: f64,
    ) -> Result<(SedovState, [f64; D]), SedovError> {
        let mut offset = [0.0; D];
        for k in 0..D {
            offset[k] = x[k] - centre[k];
        }
        let r = offset.iter().map(|d| d * d).sum::<f64>().sqrt();
        let state = self.state(r, t)?;
        let velocity = if r > 0.0 { offset.map(|d| state.v * d / r) } else { [0.0; D] };
        Ok((state, velocity))
    }
}

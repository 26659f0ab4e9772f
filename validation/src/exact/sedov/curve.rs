//! The closed-form similarity solution: the constants of Kamm & Timmes's curve and its
//! evaluation at a curve parameter (standard, vacuum and homologous branches).

use super::types::{SedovBranch, SedovError, SimilarityPoint};

/// Validated parameters and the constants of the closed form (ω = 0).
#[derive(Debug, Clone, Copy)]
pub(super) struct Coefficients {
    pub(super) j: f64,
    pub(super) gamma: f64,
    pub(super) a: f64,
    pub(super) b: f64,
    pub(super) c: f64,
    pub(super) e: f64,
    pub(super) k: f64,
    pub(super) v2: f64,
    pub(super) vstar: f64,
    pub(super) a0: f64,
    pub(super) a1: f64,
    pub(super) a2: f64,
    pub(super) a3: f64,
    /// (2 − α1(j+2)) / (γ − 2), closed form.
    pub(super) a_reg: f64,
    /// α1 (j + 2).
    pub(super) q: f64,
    /// 1 − e V2 = (3j − 2 + γ(2−j)) / ((j+2)(γ+1)).
    pub(super) one_m_ev2: f64,
    /// s2 = c V2 − 1 = (γ−1)/(γ+1).
    pub(super) s2: f64,
    pub(super) ln_s2: f64,
    pub(super) ln_a_over_c: f64,
    pub(super) ln_b: f64,
}

/// Logarithms of the solution at one point of the curve.
#[derive(Debug, Clone, Copy)]
pub(super) struct CurvePoint {
    pub(super) ln_lambda: f64,
    /// d ln λ / d(parameter).
    pub(super) dln_lambda: f64,
    pub(super) v_sedov: f64,
    pub(super) ln_f: f64,
    pub(super) ln_g: f64,
    pub(super) ln_h: f64,
    pub(super) ln_h_over_g: f64,
}

impl CurvePoint {
    pub(super) fn similarity(&self) -> SimilarityPoint {
        SimilarityPoint {
            lambda: self.ln_lambda.exp(),
            v_sedov: self.v_sedov,
            f: self.ln_f.exp(),
            g: self.ln_g.exp(),
            h: self.ln_h.exp(),
            h_over_g: self.ln_h_over_g.exp(),
        }
    }
}

/// ln(1 + y) / y, equal to 1 at y = 0 (accurate for small y because `ln_1p` is).
fn ln_1p_over(y: f64) -> f64 {
    if y == 0.0 { 1.0 } else { y.ln_1p() / y }
}

/// Values of γ within this distance of 7 in 3D use the homologous solution.
const HOMOLOGOUS_GAMMA_TOLERANCE: f64 = 1e-9;

impl Coefficients {
    pub(super) fn new(gamma: f64, dim: usize) -> Result<Self, SedovError> {
        if !(gamma.is_finite() && gamma > 1.0) {
            return Err(SedovError::InvalidGamma(gamma));
        }
        if !(1..=3).contains(&dim) {
            return Err(SedovError::InvalidDimension(dim));
        }
        let j = dim as f64;
        let g = gamma;
        let gm1 = g - 1.0;
        let a = (j + 2.0) * (g + 1.0) / 4.0;
        let b = (g + 1.0) / gm1;
        let c = (j + 2.0) * g / 2.0;
        let e = (2.0 + j * gm1) / 2.0;
        let k = (j + 2.0) / 2.0;
        let v2 = 4.0 / ((j + 2.0) * (g + 1.0));
        let a0 = 2.0 / (j + 2.0);
        let a2 = -gm1 / (2.0 * gm1 + j);
        let a3 = j / (2.0 * gm1 + j);
        let a1 = (j + 2.0) * g / (2.0 + j * gm1) * (2.0 * j * (2.0 - g) / (g * (j + 2.0) * (j + 2.0)) - a2);
        let a_reg = 2.0 * j / (2.0 + j * gm1)
            + ((j - 2.0) * (j - 2.0) - (j * j + 4.0) * g) / ((2.0 + j * gm1) * (2.0 * gm1 + j));
        let one_m_ev2 = (3.0 * j - 2.0 + g * (2.0 - j)) / ((j + 2.0) * (g + 1.0));
        let s2 = gm1 / (g + 1.0);
        Ok(Self {
            j,
            gamma,
            a,
            b,
            c,
            e,
            k,
            v2,
            vstar: 2.0 / (j + 2.0),
            a0,
            a1,
            a2,
            a3,
            a_reg,
            q: a1 * (j + 2.0),
            one_m_ev2,
            s2,
            ln_s2: s2.ln(),
            ln_a_over_c: (a / c).ln(),
            ln_b: b.ln(),
        })
    }

    pub(super) fn branch(&self) -> SedovBranch {
        if self.j != 3.0 || self.gamma < 7.0 - HOMOLOGOUS_GAMMA_TOLERANCE {
            SedovBranch::Standard
        } else if self.gamma <= 7.0 + HOMOLOGOUS_GAMMA_TOLERANCE {
            SedovBranch::Homologous
        } else {
            SedovBranch::Vacuum
        }
    }

    /// The standard curve at parameter u = ln s, s = cV − 1 ∈ [0, s2]; u = −∞ is the origin.
    pub(super) fn standard(&self, u: f64) -> CurvePoint {
        let s = u.exp();
        // s − s2 without cancellation, and V − V2 = (s − s2)/c.
        let ds = self.s2 * (u - self.ln_s2).min(0.0).exp_m1();
        let dv = ds / self.c;
        let v = (1.0 + s) / self.c;
        let ln_x1 = self.ln_a_over_c + s.ln_1p();
        let ln_x2 = self.ln_b + u;
        let one_m_ev = self.one_m_ev2 - self.e * dv;
        let ln_x3 = (-self.e * dv / self.one_m_ev2).ln_1p();
        // 1 − k V2 = 1/b.
        let one_m_kv = 1.0 / self.b - self.k * dv;
        let ln_x4 = (-self.k * self.b * dv).ln_1p();
        let ln_lambda = -self.a0 * ln_x1 - self.a2 * ln_x2 - self.a1 * ln_x3;
        let dln_lambda = -self.a0 * s / (1.0 + s) - self.a2 + self.a1 * self.e * s / (self.c * one_m_ev);
        // x3^α4 x4^α5, regular at γ = 2.
        let eps = self.gamma - 2.0;
        let y_over_eps = -0.5 * self.j * dv / (self.one_m_ev2 * one_m_kv);
        let d = y_over_eps * ln_1p_over(eps * y_over_eps);
        let ln_s34 = self.a_reg * ln_x4 - self.q * d;
        let ln_h_over_g = self.a0 * self.j * ln_x1 - 2.0 * self.a1 * ln_x3 + ln_x4 - self.a3 * ln_x2;
        let ln_g = self.a3 * ln_x2 + ln_s34;
        CurvePoint {
            ln_lambda,
            dln_lambda,
            v_sedov: v,
            ln_f: ln_x1 + ln_lambda,
            ln_g,
            ln_h: self.a0 * self.j * ln_x1 + ln_s34 - 2.0 * self.a1 * ln_x3 + ln_x4,
            ln_h_over_g,
        }
    }

    /// The vacuum curve (j = 3, γ > 7) at V = V2 + dv = V* − w, dv + w = V* − V2, each given
    /// directly so that neither end point is approached by subtraction; w = 0 is the inner
    /// (vacuum) edge, dv = 0 the shock.
    pub(super) fn vacuum(&self, dv: f64, w: f64) -> CurvePoint {
        let v = self.v2 + dv;
        let ln_x1 = (self.a * v).ln();
        let cv_m1 = self.c * v - 1.0;
        let ln_x2 = (self.b * cv_m1).ln();
        let one_m_ev = self.one_m_ev2 - self.e * dv;
        let ln_x3 = (one_m_ev / self.one_m_ev2).ln();
        let ln_x4 = (self.k * self.b * w).ln();
        let eps = self.gamma - 2.0;
        let ln_lambda = -self.a0 * ln_x1 - self.a2 * ln_x2 - self.a1 * ln_x3;
        // d ln λ / dV.
        let dln_lambda = -self.a0 / v - self.a2 * self.c / cv_m1 + self.a1 * self.e / one_m_ev;
        // Far from γ = 2 here: the direct exponents α4 = −α1(j+2)/(γ−2), α5 = 2/(γ−2).
        let ln_s34 = (-self.q * ln_x3 + 2.0 * ln_x4) / eps;
        let ln_h_over_g = self.a0 * self.j * ln_x1 - 2.0 * self.a1 * ln_x3 + ln_x4 - self.a3 * ln_x2;
        let ln_g = self.a3 * ln_x2 + ln_s34;
        CurvePoint {
            ln_lambda,
            dln_lambda,
            v_sedov: v,
            ln_f: ln_x1 + ln_lambda,
            ln_g,
            ln_h: self.a0 * self.j * ln_x1 + ln_s34 - 2.0 * self.a1 * ln_x3 + ln_x4,
            ln_h_over_g,
        }
    }

    /// The homologous solution (j = 3, γ = 7) at λ.
    pub(super) fn homologous(&self, lambda: f64) -> CurvePoint {
        let l = lambda.ln();
        CurvePoint {
            ln_lambda: l,
            dln_lambda: 1.0,
            v_sedov: self.v2,
            ln_f: l,
            ln_g: l,
            ln_h: 3.0 * l,
            ln_h_over_g: 2.0 * l,
        }
    }
}

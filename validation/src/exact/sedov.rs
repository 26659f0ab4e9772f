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

use super::quadrature::{self, QuadratureError, Tolerance};
use std::f64::consts::PI;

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

/// Which energy E means in the planar (D = 1) problem; ignored for D = 2, 3.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum PlanarEnergy {
    /// E is the energy per unit area of the whole symmetric slab (x < 0 and x > 0): σ_1 = 2.
    #[default]
    TwoSided,
    /// E is the energy per unit area of one side, x > 0 (Kamm & Timmes's dV = dr): σ_1 = 1.
    OneSided,
}

/// Which form of the similarity solution applies (see the module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SedovBranch {
    /// The curve V0 ≤ V ≤ V2 reaching the origin (every j = 1, 2, and j = 3 with γ < 7).
    Standard,
    /// j = 3, γ = 7: f = λ, g = λ, h = λ³.
    Homologous,
    /// j = 3, γ > 7: a shell λ* < λ ≤ 1 around a vacuum.
    Vacuum,
}

/// Invalid parameters, or a failed energy integral.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum SedovError {
    /// γ must be finite and greater than 1.
    #[error("adiabatic index gamma must be finite and > 1, got {0}")]
    InvalidGamma(f64),
    /// D must be 1, 2 or 3.
    #[error("dimension must be 1, 2 or 3, got {0}")]
    InvalidDimension(usize),
    /// E must be finite and positive.
    #[error("blast energy must be finite and > 0, got {0}")]
    InvalidEnergy(f64),
    /// ρ0 must be finite and positive.
    #[error("ambient density must be finite and > 0, got {0}")]
    InvalidDensity(f64),
    /// The ambient pressure must be finite and non-negative.
    #[error("ambient pressure must be finite and >= 0, got {0}")]
    InvalidAmbientPressure(f64),
    /// t must be finite and positive.
    #[error("time must be finite and > 0, got {0}")]
    InvalidTime(f64),
    /// r must be finite and non-negative.
    #[error("radius must be finite and >= 0, got {0}")]
    InvalidRadius(f64),
    /// λ = r / r_s must be in [0, 1].
    #[error("similarity coordinate lambda must be in [0, 1], got {0}")]
    InvalidLambda(f64),
    /// The shock radius or the post-shock state overflows or underflows f64 for these E, ρ0, t.
    #[error("shock radius or post-shock state is not representable at t = {t} (r_s = {radius})")]
    Unrepresentable {
        /// The time asked for.
        t: f64,
        /// The shock radius computed (0 or ∞).
        radius: f64,
    },
    /// The energy integral did not converge.
    #[error("Sedov energy integral failed: {0}")]
    Quadrature(#[from] QuadratureError),
}

/// Parameters of a Sedov problem.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SedovParams {
    /// Adiabatic index γ > 1.
    pub gamma: f64,
    /// Dimension D = j ∈ {1, 2, 3}.
    pub dim: usize,
    /// Blast energy E > 0 (per unit area in D = 1, per unit length in D = 2).
    pub energy: f64,
    /// Ambient density ρ0 > 0.
    pub rho0: f64,
    /// Ambient pressure p_a ≥ 0, used outside the shock only.
    pub ambient_pressure: f64,
    /// What E means in D = 1.
    pub planar: PlanarEnergy,
}

impl Default for SedovParams {
    /// Yuasa & Mori (2023)'s 3D point explosion (docs/equations.md §5): γ = 5/3, D = 3, E = 1, ρ0 = 1,
    /// p_a = 0.
    fn default() -> Self {
        Self { gamma: 5.0 / 3.0, dim: 3, energy: 1.0, rho0: 1.0, ambient_pressure: 0.0, planar: PlanarEnergy::TwoSided }
    }
}

/// The fluid state at a point: density, radial velocity, pressure, specific internal energy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SedovState {
    /// Density ρ.
    pub rho: f64,
    /// Radial velocity v (along the outward normal of the blast, |x| direction in D = 1).
    pub v: f64,
    /// Pressure p.
    pub p: f64,
    /// Specific internal energy u = p / ((γ − 1) ρ); +∞ at the origin of the standard branch,
    /// where ρ → 0 with p finite; 0 in a vacuum.
    pub u: f64,
}

/// The dimensionless solution at one λ: the Kamm & Timmes functions f, g, h and V.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SimilarityPoint {
    /// λ = r / r_s.
    pub lambda: f64,
    /// Sedov's velocity variable V = v t / r (V0 at the origin, V2 at the shock).
    pub v_sedov: f64,
    /// f = v / v2.
    pub f: f64,
    /// g = ρ / ρ2.
    pub g: f64,
    /// h = p / p2.
    pub h: f64,
    /// h / g, computed without dividing small numbers (+∞ at the origin of the standard branch).
    pub h_over_g: f64,
}

/// Validated parameters and the constants of the closed form (ω = 0).
#[derive(Debug, Clone, Copy)]
struct Coefficients {
    j: f64,
    gamma: f64,
    a: f64,
    b: f64,
    c: f64,
    e: f64,
    k: f64,
    v2: f64,
    vstar: f64,
    a0: f64,
    a1: f64,
    a2: f64,
    a3: f64,
    /// (2 − α1(j+2)) / (γ − 2), closed form.
    a_reg: f64,
    /// α1 (j + 2).
    q: f64,
    /// 1 − e V2 = (3j − 2 + γ(2−j)) / ((j+2)(γ+1)).
    one_m_ev2: f64,
    /// s2 = c V2 − 1 = (γ−1)/(γ+1).
    s2: f64,
    ln_s2: f64,
    ln_a_over_c: f64,
    ln_b: f64,
}

/// Logarithms of the solution at one point of the curve.
#[derive(Debug, Clone, Copy)]
struct CurvePoint {
    ln_lambda: f64,
    /// d ln λ / d(parameter).
    dln_lambda: f64,
    v_sedov: f64,
    ln_f: f64,
    ln_g: f64,
    ln_h: f64,
    ln_h_over_g: f64,
}

impl CurvePoint {
    fn similarity(&self) -> SimilarityPoint {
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

/// λ^j below which the energy integral is replaced by its analytic tail: e^{−46}.
const ENERGY_CUT_LN: f64 = -46.0;

impl Coefficients {
    fn new(gamma: f64, dim: usize) -> Result<Self, SedovError> {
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

    fn branch(&self) -> SedovBranch {
        if self.j != 3.0 || self.gamma < 7.0 - HOMOLOGOUS_GAMMA_TOLERANCE {
            SedovBranch::Standard
        } else if self.gamma <= 7.0 + HOMOLOGOUS_GAMMA_TOLERANCE {
            SedovBranch::Homologous
        } else {
            SedovBranch::Vacuum
        }
    }

    /// The standard curve at parameter u = ln s, s = cV − 1 ∈ [0, s2]; u = −∞ is the origin.
    fn standard(&self, u: f64) -> CurvePoint {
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
    fn vacuum(&self, dv: f64, w: f64) -> CurvePoint {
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
    fn homologous(&self, lambda: f64) -> CurvePoint {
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

    /// ln s on the standard curve where ln λ = `ell` (≤ 0).
    fn solve_standard(&self, ell: f64) -> f64 {
        if ell >= 0.0 {
            return self.ln_s2;
        }
        if ell == f64::NEG_INFINITY {
            return f64::NEG_INFINITY;
        }
        let hi = self.ln_s2;
        // As s → 0, ln λ → C0 − α2 ln s: start from that asymptote.
        let c0 = self.standard(f64::NEG_INFINITY);
        let guess = ((ell - c0.ln_lambda) / -self.a2).min(hi);
        let mut lo = guess - 1.0;
        let mut width = hi - lo;
        for _ in 0..1100 {
            if self.standard(lo).ln_lambda <= ell {
                break;
            }
            width *= 2.0;
            lo = hi - width;
        }
        newton_bisect(|u| self.standard(u), ell, lo, hi, guess)
    }

    /// V* − V2, the parameter range of the vacuum curve.
    fn vacuum_width(&self) -> f64 {
        self.vstar - self.v2
    }

    /// The vacuum curve as a function of w = V* − V alone (for w not near V* − V2).
    fn vacuum_w(&self, w: f64) -> CurvePoint {
        self.vacuum(self.vacuum_width() - w, w)
    }

    /// The vacuum curve as a function of dv = V − V2 alone (for dv not near V* − V2).
    fn vacuum_dv(&self, dv: f64) -> CurvePoint {
        self.vacuum(dv, self.vacuum_width() - dv)
    }

    /// The point of the vacuum curve where ln λ = `ell`, or None inside the vacuum (λ < λ*).
    fn solve_vacuum(&self, ell: f64) -> Option<CurvePoint> {
        let width = self.vacuum_width();
        if ell >= 0.0 {
            return Some(self.vacuum(0.0, width));
        }
        let inner = self.vacuum(width, 0.0).ln_lambda;
        if ell < inner {
            return None;
        }
        // λ decreases with dv (from 1 at the shock to λ* at the vacuum edge): solve in x = −dv.
        let guess = -width * ell / inner;
        let neg = newton_bisect(
            |x| {
                let p = self.vacuum_dv(-x);
                CurvePoint { dln_lambda: -p.dln_lambda, ..p }
            },
            ell,
            -width,
            0.0,
            guess,
        );
        Some(self.vacuum_dv(-neg))
    }

    fn point(&self, lambda: f64) -> Option<CurvePoint> {
        match self.branch() {
            SedovBranch::Standard => Some(self.standard(self.solve_standard(lambda.ln()))),
            SedovBranch::Homologous => Some(self.homologous(lambda)),
            SedovBranch::Vacuum => self.solve_vacuum(lambda.ln()),
        }
    }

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
    fn alpha(&self, planar: PlanarEnergy) -> Result<f64, SedovError> {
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

/// Root of the increasing function ln λ(x) − ell on [lo, hi] by Newton steps kept inside a
/// shrinking bracket (bisection when a step would leave it).
fn newton_bisect(curve: impl Fn(f64) -> CurvePoint, ell: f64, mut lo: f64, mut hi: f64, start: f64) -> f64 {
    let mut x = start.clamp(lo, hi);
    for _ in 0..400 {
        let p = curve(x);
        let fx = p.ln_lambda - ell;
        if fx == 0.0 {
            return x;
        }
        if fx < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let newton = x - fx / p.dln_lambda;
        let next = if p.dln_lambda > 0.0 && newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
        let scale = x.abs().max(next.abs()).max(1e-300);
        if (next - x).abs() <= 4.0 * f64::EPSILON * scale || hi - lo <= 4.0 * f64::EPSILON * scale {
            return next;
        }
        x = next;
    }
    x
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

#[cfg(test)]
#[path = "sedov_tests.rs"]
mod tests;

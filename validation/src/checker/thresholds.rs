//! The pass/fail thresholds of `validate`: the defaults per problem, kept here and only here.
//!
//! A default threshold is a fraction of a scale, so that it applies to any parameters of the
//! problem: threshold_f = fraction_f × scale_f, with scale_f = max |f_exact| over the compared
//! particles (for the velocity of the static pressure equilibrium, where f_exact = 0, the
//! largest sound speed √(γ P0/ρ_min)). The report states the resulting absolute thresholds,
//! which compare with the absolute L1 = (1/N) Σ |f_i − f_exact(x_i)|. Thresholds given by the
//! user (`--max-l1 rho=…,v=…`) are absolute L1 values and replace the defaults field by field.
//!
//! # How the defaults were chosen
//!
//! From measured runs of the default set-ups (`gdisph run <problem> --scheme S`, default n,
//! dimension, kernel and end time) with GDISPH, GSPH, DISPH and SSPH: each fraction is about
//! 1.5–2 × the largest normalised L1 that a correct run of a scheme without a known defect of
//! the problem gave, rounded up to one significant figure. A correct GDISPH default run passes
//! with margin; a broken one (wrong γ, a wrong time, waves in the wrong place, a scheme that
//! rings, a blast at the wrong radius) fails. The measured values are in the table of each
//! constant below (normalised L1 of ρ, v, p, u).
//!
//! The Kelvin–Helmholtz problems have no pointwise exact solution after the linear phase, so
//! they have no L1 thresholds: `validate` reports the McNally et al. (2012) mode amplitude
//! instead and always passes unless thresholds are given (which is an error).

use super::{CheckError, Quantity};
use gdisph_driver::problems::{Problem, ShockTube};

/// One threshold per compared quantity; `None` means "not checked".
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Thresholds {
    /// ρ.
    pub rho: Option<f64>,
    /// The velocity (see [`Quantity::V`]).
    pub v: Option<f64>,
    /// p.
    pub p: Option<f64>,
    /// u.
    pub u: Option<f64>,
}

impl Thresholds {
    /// No thresholds.
    pub const NONE: Thresholds = Thresholds { rho: None, v: None, p: None, u: None };

    /// All four.
    pub const fn all(rho: f64, v: f64, p: f64, u: f64) -> Self {
        Thresholds { rho: Some(rho), v: Some(v), p: Some(p), u: Some(u) }
    }

    /// The threshold of `q`.
    pub fn get(&self, q: Quantity) -> Option<f64> {
        match q {
            Quantity::Rho => self.rho,
            Quantity::V => self.v,
            Quantity::P => self.p,
            Quantity::U => self.u,
        }
    }

    /// Sets the threshold of `q`.
    pub fn set(&mut self, q: Quantity, value: Option<f64>) {
        match q {
            Quantity::Rho => self.rho = value,
            Quantity::V => self.v = value,
            Quantity::P => self.p = value,
            Quantity::U => self.u = value,
        }
    }

    /// Whether no threshold is set.
    pub fn is_empty(&self) -> bool {
        Quantity::ALL.iter().all(|&q| self.get(q).is_none())
    }

    /// `self` with every threshold that `overrides` sets replaced.
    pub fn overridden_by(mut self, overrides: &Thresholds) -> Self {
        for q in Quantity::ALL {
            if let Some(t) = overrides.get(q) {
                self.set(q, Some(t));
            }
        }
        self
    }

    /// Parses `rho=A,v=B,p=C,u=D` (any subset, any order; each value a finite number ≥ 0).
    pub fn parse(s: &str) -> Result<Self, CheckError> {
        let mut t = Thresholds::NONE;
        for item in s.split(',').map(str::trim).filter(|i| !i.is_empty()) {
            let (key, value) = item
                .split_once('=')
                .ok_or_else(|| CheckError::Threshold(format!("'{item}' is not FIELD=VALUE (fields rho, v, p, u)")))?;
            let q = Quantity::from_name(key.trim()).ok_or_else(|| {
                CheckError::Threshold(format!("unknown field '{}' (expected rho, v, p or u)", key.trim()))
            })?;
            let x: f64 = value
                .trim()
                .parse()
                .map_err(|_| CheckError::Threshold(format!("{}: '{}' is not a number", key.trim(), value.trim())))?;
            if !(x.is_finite() && x >= 0.0) {
                return Err(CheckError::Threshold(format!("{}: {x} must be finite and not negative", key.trim())));
            }
            if t.get(q).is_some() {
                return Err(CheckError::Threshold(format!("{} is given twice", q.name())));
            }
            t.set(q, Some(x));
        }
        if t.is_empty() {
            return Err(CheckError::Threshold(format!("'{s}' sets no threshold")));
        }
        Ok(t)
    }
}

/// The default thresholds of one problem, as fractions of each quantity's scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DefaultThresholds {
    /// The problem's label ([`problem_label`]).
    pub problem: &'static str,
    /// threshold_f / scale_f.
    pub fractions: Thresholds,
}

/// Sod's shock tube (1D, n = 400, t = 0.2; the validation region [−½, ½]).
///
/// Measured normalised L1 (ρ, v_x, p, u): GDISPH 6.6e-3, 1.3e-2, 7.2e-3, 6.4e-3; GSPH 8.2e-3,
/// 1.7e-2, 8.7e-3, 8.1e-3; DISPH 8.3e-3, 1.6e-2, 1.0e-2, 6.1e-3; SSPH 8.3e-3, 1.5e-2, 1.0e-2,
/// 6.1e-3. Fractions 1.5 × the largest.
pub const SOD: DefaultThresholds =
    DefaultThresholds { problem: "sod", fractions: Thresholds::all(0.0125, 0.026, 0.015, 0.012) };

/// The strong shock (1D, n = 400, t = 0.012; the validation region [−½, ½]).
///
/// Measured normalised L1 (ρ, v_x, p, u): GDISPH 2.5e-2, 1.1e-2, 1.1e-2, 3.5e-2; GSPH 1.5e-2,
/// 1.8e-2, 1.0e-2, 9.8e-3; DISPH 2.8e-2, 1.7e-2, 1.0e-2, 1.0e-2; SSPH 8.4e-3, 1.6e-2, 1.4e-2,
/// 1.1e-2. Fractions 1.5 × the largest.
pub const STRONG_SHOCK: DefaultThresholds =
    DefaultThresholds { problem: "strong-shock", fractions: Thresholds::all(0.042, 0.027, 0.021, 0.052) };

/// Any other shock tube: Sod's fractions.
pub const RIEMANN: DefaultThresholds = DefaultThresholds { problem: "riemann", fractions: SOD.fractions };

/// The 3D Sedov–Taylor blast (n = 32, t = 0.05, every particle; u for r ≥ ½ r_s, see
/// [`super::SEDOV_U_MIN_LAMBDA`]).
///
/// Measured normalised L1 (ρ, |v|, p, u): SSPH 3.5e-2, 6.7e-2, 5.2e-2, 1.2e-2 when the
/// fractions were set (1.5 × SSPH's; GDISPH then stopped early in the driver). With today's
/// defaults: GDISPH 3.6e-2, 7.4e-2, 5.2e-2, 1.5e-2; SSPH 3.5e-2, 7.1e-2, 5.6e-2, 1.5e-2; GSPH
/// 2.8e-2, 4.1e-2, 4.0e-2, 3.4e-3; DISPH 6.3e-2, 2.2e-1, 1.2e-1, 3.7e-2 fails. On SWIFT's IC
/// (its deposit: E shared equally by the 56 central particles) GDISPH's u is 2.1e-2 and
/// fails this set-up's fraction.
pub const SEDOV: DefaultThresholds =
    DefaultThresholds { problem: "sedov", fractions: Thresholds::all(0.053, 0.1, 0.078, 0.018) };

/// The 2D pressure equilibrium (n = 64, every particle; velocity scale the largest sound
/// speed).
///
/// Measured at t = 1 (the default t = 8 takes about an hour on two cores), normalised L1
/// (ρ, |v|/c_max, p, u): GDISPH 7.0e-3, 9.4e-4, 6.8e-3, 3.5e-3; SSPH 4.8e-2, 5.7e-3, 3.6e-2,
/// 4.7e-2 (its surface-tension error at the square's edges, Yuasa & Mori (2023)'s
/// observation). Fractions about 3 × GDISPH's, for the longer default run: SSPH fails, as it
/// should.
pub const PRESSURE_EQUILIBRIUM: DefaultThresholds =
    DefaultThresholds { problem: "pressure-equilibrium", fractions: Thresholds::all(0.02, 0.003, 0.02, 0.012) };

/// The Kelvin–Helmholtz set-ups: no L1 thresholds (see the module documentation).
pub const KELVIN_HELMHOLTZ: DefaultThresholds =
    DefaultThresholds { problem: "kelvin-helmholtz", fractions: Thresholds::NONE };

/// Every default, one per label.
pub const DEFAULTS: [DefaultThresholds; 6] =
    [SOD, STRONG_SHOCK, RIEMANN, SEDOV, PRESSURE_EQUILIBRIUM, KELVIN_HELMHOLTZ];

/// The label a problem's defaults are filed under: `sod` and `strong-shock` for shock tubes
/// with those left and right states (any γ and x0: SWIFT's Sod is run with γ = 5/3), `riemann`
/// for any other tube; `sedov`, `pressure-equilibrium`, `kelvin-helmholtz` (both variants).
pub fn problem_label(problem: &Problem) -> &'static str {
    match problem {
        Problem::ShockTube(t) => {
            let same = |a: &ShockTube| a.left == t.left && a.right == t.right;
            if same(&ShockTube::sod()) {
                "sod"
            } else if same(&ShockTube::strong_shock()) {
                "strong-shock"
            } else {
                "riemann"
            }
        }
        Problem::Sedov(_) => "sedov",
        Problem::PressureEquilibrium(_) => "pressure-equilibrium",
        Problem::KelvinHelmholtz(_) => "kelvin-helmholtz",
    }
}

/// The default fractions for `problem`.
pub fn default_fractions(problem: &Problem) -> Thresholds {
    let label = problem_label(problem);
    DEFAULTS.iter().find(|d| d.problem == label).map(|d| d.fractions).unwrap_or(Thresholds::NONE)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parsing() {
        let t = Thresholds::parse("rho=0.01, u=2e-3").unwrap();
        assert_eq!(t, Thresholds { rho: Some(0.01), v: None, p: None, u: Some(2e-3) });
        for bad in ["", "rho", "rho=x", "w=1", "rho=-1", "rho=inf", "rho=1,rho=2"] {
            assert!(matches!(Thresholds::parse(bad), Err(CheckError::Threshold(_))), "{bad}");
        }
        let merged = Thresholds::all(1.0, 1.0, 1.0, 1.0).overridden_by(&t);
        assert_eq!(merged, Thresholds::all(0.01, 1.0, 1.0, 2e-3));
    }

    #[test]
    fn labels_and_one_default_per_label() {
        assert_eq!(
            problem_label(&Problem::ShockTube(ShockTube { gamma: 5.0 / 3.0, x0: 1.0, ..ShockTube::sod() })),
            "sod"
        );
        assert_eq!(problem_label(&Problem::ShockTube(ShockTube::strong_shock())), "strong-shock");
        let other = ShockTube { right: [0.5, 0.0, 0.5], ..ShockTube::sod() };
        assert_eq!(problem_label(&Problem::ShockTube(other)), "riemann");
        for (i, a) in DEFAULTS.iter().enumerate() {
            assert!(DEFAULTS[i + 1..].iter().all(|b| b.problem != a.problem));
        }
    }
}

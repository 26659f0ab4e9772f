//! The problem names and the problem flags shared by `run`, `reference`, `validate` and
//! `converge`: the same words everywhere (shock tubes `--left --right --gamma --x0`, Sedov
//! `--gamma --energy --rho0 --center`, pressure equilibrium `--p0`).

use crate::cmd::riemann::primitive_triple;
use crate::{CliError, args};
use clap::{Args, ValueEnum};
use gdisph_driver::problems::{KelvinHelmholtz, PressureEquilibrium, Problem, Sedov, ShockTube};

/// A test problem by name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub enum ProblemName {
    /// Sod's shock tube (Yuasa & Mori 2023 eq. 20).
    Sod,
    /// The seed's strong shock, pressure ratio 10⁴ (Yuasa & Mori 2023 eq. 21).
    StrongShock,
    /// Any shock tube: give `--left` and `--right`.
    Riemann,
    /// The Sedov–Taylor point explosion.
    Sedov,
    /// The 2D pressure-equilibrium square.
    PressureEquilibrium,
    /// The seed's 2D Kelvin–Helmholtz set-up.
    KelvinHelmholtz,
    /// McNally et al. (2012)'s Kelvin–Helmholtz set-up.
    KelvinHelmholtzMcnally,
}

impl ProblemName {
    /// The CLI spelling.
    pub fn name(self) -> &'static str {
        match self {
            ProblemName::Sod => "sod",
            ProblemName::StrongShock => "strong-shock",
            ProblemName::Riemann => "riemann",
            ProblemName::Sedov => "sedov",
            ProblemName::PressureEquilibrium => "pressure-equilibrium",
            ProblemName::KelvinHelmholtz => "kelvin-helmholtz",
            ProblemName::KelvinHelmholtzMcnally => "kelvin-helmholtz-mcnally",
        }
    }

    /// The dimension a run uses unless `--dim` says otherwise.
    pub fn default_dim(self) -> usize {
        match self {
            ProblemName::Sod | ProblemName::StrongShock | ProblemName::Riemann => 1,
            ProblemName::Sedov => 3,
            _ => 2,
        }
    }

    /// Particles per unit length (at density 1) unless `--n` says otherwise: chosen so that the
    /// default run of every problem takes seconds to a minute on two cores.
    pub fn default_n(self, dim: usize) -> usize {
        match (self, dim) {
            (ProblemName::Sod | ProblemName::StrongShock | ProblemName::Riemann, 1) => 400,
            (ProblemName::Sod | ProblemName::StrongShock | ProblemName::Riemann, 2) => 64,
            (ProblemName::Sod | ProblemName::StrongShock | ProblemName::Riemann, _) => 32,
            (ProblemName::Sedov, 1) => 400,
            (ProblemName::Sedov, 2) => 64,
            (ProblemName::Sedov, _) => 32,
            _ => 64,
        }
    }
}

impl std::fmt::Display for ProblemName {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// "X,Y,Z" (or fewer components, the rest zero).
pub fn point(s: &str) -> Result<[f64; 3], String> {
    let parts: Vec<&str> = s.split(',').collect();
    if parts.is_empty() || parts.len() > 3 {
        return Err(format!("'{s}' is not one to three comma-separated numbers X,Y,Z"));
    }
    let mut v = [0.0; 3];
    for (x, part) in v.iter_mut().zip(&parts) {
        *x = args::finite(part)?;
    }
    Ok(v)
}

/// The region flags `--xmin`/`--xmax`: the compared (or shown) range of x for shock tubes, of
/// the radius for Sedov; the 2D problems use every particle.
#[derive(Clone, Copy, Debug, Default, Args)]
pub struct RegionArgs {
    /// Region: the smallest x (shock tubes, default x0 − 1/2; Sedov: the smallest radius).
    #[arg(long, value_parser = args::finite, allow_hyphen_values = true)]
    pub xmin: Option<f64>,
    /// Region: the largest x (shock tubes, default x0 + 1/2; Sedov: the largest radius).
    #[arg(long, value_parser = args::finite, allow_hyphen_values = true)]
    pub xmax: Option<f64>,
}

impl RegionArgs {
    /// The region for `problem`: `None` when neither flag is given; one alone keeps the
    /// problem's default other end (shock tubes [x0 − ½, x0 + ½], Sedov [0, ∞)).
    pub fn region(&self, problem: &Problem) -> Result<Option<(f64, f64)>, CliError> {
        let default = match problem {
            Problem::ShockTube(t) => t.validation_region(),
            _ => (0.0, f64::INFINITY),
        };
        let r = match (self.xmin, self.xmax) {
            (None, None) => return Ok(None),
            (a, b) => (a.unwrap_or(default.0), b.unwrap_or(default.1)),
        };
        if !(r.0 < r.1) {
            return Err(CliError::input(format!("--xmin {} must be below --xmax {}", r.0, r.1)));
        }
        Ok(Some(r))
    }
}

/// The problem parameters, each overriding the problem's default.
#[derive(Clone, Debug, Default, Args)]
pub struct ProblemArgs {
    /// Shock tubes: the left state RHO,U,P.
    #[arg(long, value_name = "RHO,U,P", value_parser = primitive_triple, allow_hyphen_values = true)]
    pub left: Option<[f64; 3]>,
    /// Shock tubes: the right state RHO,U,P.
    #[arg(long, value_name = "RHO,U,P", value_parser = primitive_triple, allow_hyphen_values = true)]
    pub right: Option<[f64; 3]>,
    /// The adiabatic index γ (every problem; a number or a fraction such as 5/3).
    #[arg(long, value_parser = args::gamma, allow_hyphen_values = true)]
    pub gamma: Option<f64>,
    /// Shock tubes: the diaphragm position.
    #[arg(long, value_parser = args::finite, allow_hyphen_values = true)]
    pub x0: Option<f64>,
    /// Sedov: the blast energy E.
    #[arg(long, value_parser = args::positive)]
    pub energy: Option<f64>,
    /// Sedov: the ambient density ρ0.
    #[arg(long, value_parser = args::positive)]
    pub rho0: Option<f64>,
    /// Sedov: the explosion centre X,Y,Z.
    #[arg(long, value_name = "X,Y,Z", value_parser = point, allow_hyphen_values = true)]
    pub center: Option<[f64; 3]>,
    /// Pressure equilibrium and Kelvin–Helmholtz: the uniform pressure P0.
    #[arg(long, value_parser = args::positive)]
    pub p0: Option<f64>,
}

impl ProblemArgs {
    /// The problem `name` with these overrides. A flag that does not apply to the problem is an
    /// error, so that a typo never silently runs the default.
    pub fn problem(&self, name: ProblemName) -> Result<Problem, CliError> {
        let tube = matches!(name, ProblemName::Sod | ProblemName::StrongShock | ProblemName::Riemann);
        let unused = |flag: &str, set: bool, applies: bool| {
            if set && !applies {
                Err(CliError::input(format!("{flag} does not apply to the {name} problem")))
            } else {
                Ok(())
            }
        };
        unused("--left", self.left.is_some(), tube)?;
        unused("--right", self.right.is_some(), tube)?;
        unused("--x0", self.x0.is_some(), tube)?;
        unused("--energy", self.energy.is_some(), name == ProblemName::Sedov)?;
        unused("--rho0", self.rho0.is_some(), name == ProblemName::Sedov)?;
        unused("--center", self.center.is_some(), name == ProblemName::Sedov)?;
        unused(
            "--p0",
            self.p0.is_some(),
            matches!(
                name,
                ProblemName::PressureEquilibrium | ProblemName::KelvinHelmholtz | ProblemName::KelvinHelmholtzMcnally
            ),
        )?;
        if let Some(g) = self.gamma
            && !(g > 1.0)
        {
            return Err(CliError::input(format!("--gamma {g:?} must be greater than 1")));
        }
        let problem = match name {
            ProblemName::Sod | ProblemName::StrongShock | ProblemName::Riemann => {
                let mut t = match name {
                    ProblemName::Sod => ShockTube::sod(),
                    ProblemName::StrongShock => ShockTube::strong_shock(),
                    _ => {
                        let (Some(_), Some(_)) = (self.left, self.right) else {
                            return Err(CliError::input(
                                "the riemann problem needs --left RHO,U,P and --right RHO,U,P",
                            ));
                        };
                        ShockTube { t_end: 0.2, ..ShockTube::sod() }
                    }
                };
                if let Some(l) = self.left {
                    t.left = l;
                }
                if let Some(r) = self.right {
                    t.right = r;
                }
                for (flag, st) in [("--left", t.left), ("--right", t.right)] {
                    if !(st[0] > 0.0 && st[2] > 0.0) {
                        return Err(CliError::input(format!(
                            "{flag} {},{},{}: a shock tube needs positive density and pressure",
                            st[0], st[1], st[2]
                        )));
                    }
                }
                t.gamma = self.gamma.unwrap_or(t.gamma);
                t.x0 = self.x0.unwrap_or(t.x0);
                Problem::ShockTube(t)
            }
            ProblemName::Sedov => {
                let d = Sedov::default();
                Problem::Sedov(Sedov {
                    gamma: self.gamma.unwrap_or(d.gamma),
                    energy: self.energy.unwrap_or(d.energy),
                    rho0: self.rho0.unwrap_or(d.rho0),
                    center: self.center.unwrap_or(d.center),
                    ..d
                })
            }
            ProblemName::PressureEquilibrium => {
                let d = PressureEquilibrium::default();
                Problem::PressureEquilibrium(PressureEquilibrium {
                    gamma: self.gamma.unwrap_or(d.gamma),
                    p0: self.p0.unwrap_or(d.p0),
                    ..d
                })
            }
            ProblemName::KelvinHelmholtz | ProblemName::KelvinHelmholtzMcnally => {
                let d = if name == ProblemName::KelvinHelmholtz {
                    KelvinHelmholtz::seed()
                } else {
                    KelvinHelmholtz::mcnally()
                };
                Problem::KelvinHelmholtz(KelvinHelmholtz {
                    gamma: self.gamma.unwrap_or(d.gamma),
                    p0: self.p0.unwrap_or(d.p0),
                    ..d
                })
            }
        };
        Ok(problem)
    }
}

//! The test problems of Yuasa & Mori (2023) (docs/equations.md §5): parameters with their defaults in one place, and
//! lattice initial conditions in 1D, 2D and 3D.
//!
//! `n` is the number of particles per unit length along x in the region at the problem's
//! reference density ρ = 1 (the left state of a shock tube, the background of the other boxes),
//! so `sedov` in 3D with n = 32 has 32³ particles.

mod equilibrium;
mod from_file;
mod kelvin_helmholtz;
mod lattice;
mod layout;
mod metadata;
mod sedov;
mod shock_tube;

pub use equilibrium::PressureEquilibrium;
pub use from_file::from_snapshot;
pub use kelvin_helmholtz::{KelvinHelmholtz, KelvinHelmholtzVariant, mcnally_profile};
pub use lattice::{LatticeKind, MAX_PARTICLES, Region, Site, fill};
pub use sedov::{Deposit, Sedov};
pub use shock_tube::ShockTube;

use crate::domain::Domain;
use gdisph_kernel::schemes::Particle;
use gdisph_kernel::{IdealGas, Real, Vector};

/// A test problem with its parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Problem {
    /// A shock tube (Sod, the strong shock, or any Riemann problem).
    ShockTube(ShockTube),
    /// The Sedov–Taylor blast.
    Sedov(Sedov),
    /// The 2D pressure-equilibrium square.
    PressureEquilibrium(PressureEquilibrium),
    /// The 2D Kelvin–Helmholtz instability.
    KelvinHelmholtz(KelvinHelmholtz),
}

/// A problem's particles, box and gas.
#[derive(Clone, Debug)]
pub struct InitialConditions<T, const D: usize> {
    /// The particles, with h = η × the local lattice spacing.
    pub particles: Vec<Particle<T, D>>,
    /// Particle ids 1..=N.
    pub ids: Vec<u64>,
    /// The box.
    pub domain: Domain<T, D>,
    /// The gas.
    pub gamma: f64,
}

/// Why initial conditions could not be made.
#[derive(Debug, thiserror::Error, PartialEq)]
pub enum ProblemError {
    /// The problem does not exist in this dimension.
    #[error("{problem} is a {expected} problem, not {dim}D")]
    Dimension {
        /// The problem's name.
        problem: &'static str,
        /// The dimensions it exists in.
        expected: &'static str,
        /// The dimension asked for.
        dim: usize,
    },
    /// A parameter is out of range.
    #[error("{0}")]
    Parameter(String),
}

impl Problem {
    /// The problem's name as the CLI spells it.
    pub fn name(&self) -> &'static str {
        match self {
            Problem::ShockTube(_) => "shock-tube",
            Problem::Sedov(_) => "sedov",
            Problem::PressureEquilibrium(_) => "pressure-equilibrium",
            Problem::KelvinHelmholtz(k) => match k.variant {
                KelvinHelmholtzVariant::Seed => "kelvin-helmholtz",
                KelvinHelmholtzVariant::McNally => "kelvin-helmholtz-mcnally",
            },
        }
    }

    /// γ of the problem's gas.
    pub fn gamma(&self) -> f64 {
        match self {
            Problem::ShockTube(s) => s.gamma,
            Problem::Sedov(s) => s.gamma,
            Problem::PressureEquilibrium(p) => p.gamma,
            Problem::KelvinHelmholtz(k) => k.gamma,
        }
    }

    /// The default end time.
    pub fn t_end(&self) -> f64 {
        match self {
            Problem::ShockTube(s) => s.t_end,
            Problem::Sedov(s) => s.t_end,
            Problem::PressureEquilibrium(p) => p.t_end,
            Problem::KelvinHelmholtz(k) => k.t_end,
        }
    }

    /// The initial conditions with `n` particles per unit length at density 1, smoothing
    /// lengths η × spacing.
    pub fn initial_conditions<T: Real, const D: usize>(
        &self,
        n: usize,
        lattice: LatticeKind,
        eta: f64,
    ) -> Result<InitialConditions<T, D>, ProblemError> {
        if n < 2 {
            return Err(ProblemError::Parameter(format!("n = {n}: at least 2 particles per unit length")));
        }
        // n^D is the count of a unit volume at density 1: refuse a hopeless n before the layout
        // (the lattices check their exact counts as well).
        let estimate = (n as f64).powi(D as i32);
        if estimate > MAX_PARTICLES as f64 {
            return Err(lattice::too_many(format!("n = {n} in {D}D asks for about {estimate:.3e} particles")));
        }
        let gas = IdealGas::new(self.gamma()).map_err(|e| ProblemError::Parameter(e.to_string()))?;
        let unit_mass = (1.0 / n as f64).powi(D as i32);
        let layout = match self {
            Problem::ShockTube(s) => s.layout::<D>(unit_mass, lattice)?,
            Problem::Sedov(s) => s.layout::<D>(unit_mass)?,
            Problem::PressureEquilibrium(p) => p.layout::<D>(unit_mass, lattice)?,
            Problem::KelvinHelmholtz(k) => k.layout::<D>(unit_mass, lattice)?,
        };
        let domain =
            Domain::periodic(Vector::from_fn(|k| T::lit(layout.lo[k])), Vector::from_fn(|k| T::lit(layout.size[k])));
        let mut particles: Vec<Particle<T, D>> = layout
            .sites
            .iter()
            .map(|site| {
                let rho = site.m / site.spacing.powi(D as i32);
                let (v, p) = (layout.state)(&site.x);
                Particle {
                    position: Vector::from_fn(|k| T::lit(site.x[k])),
                    velocity: Vector::from_fn(|k| T::lit(v[k])),
                    mass: T::lit(site.m),
                    u: T::lit(p / (gas.g8 * rho)),
                    h: T::lit(eta * site.spacing),
                }
            })
            .collect();
        if let Problem::Sedov(s) = self {
            s.deposit(&mut particles, eta / n as f64);
        }
        let ids = (1..=particles.len() as u64).collect();
        Ok(InitialConditions { particles, ids, domain, gamma: self.gamma() })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sod_in_1d_has_the_right_mass_and_counts() {
        let ic = Problem::ShockTube(ShockTube::sod())
            .initial_conditions::<f64, 1>(400, LatticeKind::EqualMass, 1.2)
            .unwrap();
        let mass: f64 = ic.particles.iter().map(|p| p.mass).sum();
        assert!((mass - (1.0 + 0.125)).abs() < 1e-12);
        assert_eq!(ic.particles.len(), 400 + 50);
        // Equal masses: 0.125·400 = 50 particles on the right.
        assert!(ic.particles.iter().all(|p| (p.mass - 1.0 / 400.0).abs() < 1e-15));
        let p_left = (1.4 - 1.0) * 1.0 * ic.particles[0].u;
        assert!((p_left - 1.0).abs() < 1e-12);
    }

    #[test]
    fn sedov_deposits_exactly_the_energy() {
        let s = Sedov::default();
        let ic = Problem::Sedov(s).initial_conditions::<f64, 3>(16, LatticeKind::EqualMass, 1.2).unwrap();
        let gas = IdealGas::new(s.gamma).unwrap();
        let ambient = 1.0 * s.ambient_pressure / gas.g8;
        let e: f64 = ic.particles.iter().map(|p| p.mass * p.u).sum::<f64>() - ambient;
        assert!((e - 1.0).abs() < 1e-12, "E = {e}");
        assert_eq!(ic.particles.len(), 16 * 16 * 16);
    }

    #[test]
    fn two_dimensional_problems_refuse_other_dimensions() {
        let p = Problem::PressureEquilibrium(PressureEquilibrium::default());
        assert!(matches!(
            p.initial_conditions::<f64, 3>(16, LatticeKind::EqualMass, 1.2),
            Err(ProblemError::Dimension { .. })
        ));
        let ic = p.initial_conditions::<f32, 2>(16, LatticeKind::EqualMass, 1.2).unwrap();
        let mass: f64 = ic.particles.iter().map(|p| p.mass as f64).sum();
        assert!((mass - (0.75 + 4.0 * 0.25)).abs() < 1e-5);
        assert!((KelvinHelmholtz::seed().growth_time() - 0.3536).abs() < 1e-3);
    }
}

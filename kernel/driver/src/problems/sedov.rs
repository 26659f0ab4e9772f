//! The Sedov–Taylor point explosion.

use super::layout::Layout;
use super::{ProblemError, Region, fill};
use gdisph_kernel::kernels::{CubicSpline, Kernel};
use gdisph_kernel::schemes::Particle;
use gdisph_kernel::{Real, Vector};

/// The Sedov–Taylor point explosion: energy E at `center` of the periodic box [−½, ½)^D, in
/// a uniform gas at rest.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sedov {
    /// γ. Default 5/3 (Yuasa & Mori 2023).
    pub gamma: f64,
    /// The blast energy E. Default 1.
    pub energy: f64,
    /// The ambient density ρ0. Default 1.
    pub rho0: f64,
    /// The explosion centre. Default the box centre (0, 0, 0).
    pub center: [f64; 3],
    /// The ambient pressure, small against the blast's: 10⁻⁵ by default ("≈ 0 elsewhere").
    pub ambient_pressure: f64,
    /// Default end time 0.05: the 3D shock radius is then (E t²/(α ρ0))^{1/5} ≈ 0.35, inside the
    /// unit box.
    pub t_end: f64,
    /// How E is shared among the central particles.
    pub deposit: Deposit,
}

/// How the Sedov blast energy is given to the particles.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Deposit {
    /// E shared equally among the particles within the central kernel support 2h0 (h0 = η ×
    /// spacing), as SWIFT's Sedov example does: the 56 particles around the centre of a cubic
    /// lattice at η = 1.2.
    #[default]
    Equal,
    /// E weighted by the cubic spline W(r, h0) within 2h0: smoother, but the 8 central particles
    /// get 5 times the energy of the equal share, and set the finest time step of the run.
    Kernel,
}

impl Deposit {
    /// The command-line names.
    pub const NAMES: [&'static str; 2] = ["equal", "kernel"];

    /// The command-line name.
    pub fn name(self) -> &'static str {
        match self {
            Deposit::Equal => "equal",
            Deposit::Kernel => "kernel",
        }
    }
}

impl core::str::FromStr for Deposit {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s {
            "equal" => Ok(Deposit::Equal),
            "kernel" => Ok(Deposit::Kernel),
            _ => Err(format!("unknown deposit '{s}' (expected equal or kernel)")),
        }
    }
}

impl Default for Sedov {
    fn default() -> Self {
        Self {
            gamma: 5.0 / 3.0,
            energy: 1.0,
            rho0: 1.0,
            center: [0.0; 3],
            ambient_pressure: 1e-5,
            t_end: 0.05,
            deposit: Deposit::default(),
        }
    }
}

impl Sedov {
    pub(super) fn layout<const D: usize>(&self, unit_mass: f64) -> Result<Layout<D>, ProblemError> {
        if !(self.energy > 0.0 && self.rho0 > 0.0 && self.ambient_pressure > 0.0) {
            return Err(ProblemError::Parameter(
                "Sedov: energy, rho0 and the ambient pressure must be positive".into(),
            ));
        }
        if self.center[..D].iter().any(|c| !(c.abs() < 0.5)) {
            return Err(ProblemError::Parameter(format!(
                "Sedov centre {:?} is outside the box [-0.5, 0.5)",
                self.center
            )));
        }
        let sites = fill(&Region { lo: [-0.5; D], hi: [0.5; D] }, self.rho0, unit_mass * self.rho0)?;
        let p = self.ambient_pressure;
        Ok(Layout { lo: [-0.5; D], size: [1.0; D], sites, state: Box::new(move |_| ([0.0; D], p)) })
    }

    /// Adds the blast energy E to the particles within 2h0 of the centre (h0 = η × spacing),
    /// equally or weighted by the cubic spline W(r, h0) ([`Deposit`]), symmetric on the lattice:
    /// Σ m_i Δu_i = E.
    pub(super) fn deposit<T: Real, const D: usize>(&self, particles: &mut [Particle<T, D>], h0: f64) {
        let centre = Vector::<f64, D>::from_fn(|k| self.center[k]);
        let support = Kernel::<f64, D>::support_radius(&CubicSpline, h0);
        let weights: Vec<f64> = particles
            .iter()
            .map(|p| {
                let r = (p.position.cast::<f64>() - centre).norm();
                match self.deposit {
                    Deposit::Kernel => Kernel::<f64, D>::w(&CubicSpline, r, h0),
                    Deposit::Equal => {
                        if r < support {
                            1.0 / p.mass.as_f64()
                        } else {
                            0.0
                        }
                    }
                }
            })
            .collect();
        let total: f64 = weights.iter().zip(particles.iter()).map(|(w, p)| w * p.mass.as_f64()).sum();
        if total > 0.0 {
            for (p, w) in particles.iter_mut().zip(weights) {
                p.u = T::lit(p.u.as_f64() + self.energy * w / total);
            }
        }
    }
}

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
}

impl Default for Sedov {
    fn default() -> Self {
        Self { gamma: 5.0 / 3.0, energy: 1.0, rho0: 1.0, center: [0.0; 3], ambient_pressure: 1e-5, t_end: 0.05 }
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
        let sites = fill(&Region { lo: [-0.5; D], hi: [0.5; D] }, self.rho0, unit_mass * self.rho0);
        let p = self.ambient_pressure;
        Ok(Layout { lo: [-0.5; D], size: [1.0; D], sites, state: Box::new(move |_| ([0.0; D], p)) })
    }

    /// Adds the blast energy E to the particles within 2h0 of the centre, weighted by the
    /// cubic spline W(r, h0), h0 = η × spacing, so that the injection is smooth and symmetric
    /// on the lattice: Σ m_i Δu_i = E.
    pub(super) fn deposit<T: Real, const D: usize>(&self, particles: &mut [Particle<T, D>], h0: f64) {
        let centre = Vector::<f64, D>::from_fn(|k| self.center[k]);
        let weights: Vec<f64> = particles
            .iter()
            .map(|p| Kernel::<f64, D>::w(&CubicSpline, (p.position.cast::<f64>() - centre).norm(), h0))
            .collect();
        let total: f64 = weights.iter().zip(particles.iter()).map(|(w, p)| w * p.mass.as_f64()).sum();
        if total > 0.0 {
            for (p, w) in particles.iter_mut().zip(weights) {
                p.u = T::lit(p.u.as_f64() + self.energy * w / total);
            }
        }
    }
}

//! The 2D pressure-equilibrium square (Saitoh & Makino 2013 §4.2; Yuasa & Mori 2023; docs/equations.md §5.2).

use super::layout::Layout;
use super::{LatticeKind, ProblemError, Region, fill};

/// ρ = `rho_in` in 0.25 < x, y < 0.75, `rho_out` outside, P = `p0` everywhere, at rest, in the
/// periodic unit box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PressureEquilibrium {
    /// The pressure. Default 2.5.
    pub p0: f64,
    /// The density of the square. Default 4.
    pub rho_in: f64,
    /// The density outside. Default 1.
    pub rho_out: f64,
    /// γ. Default 5/3 (sound speed ≈ 1.02 in the square).
    pub gamma: f64,
    /// Default end time 8 (eight sound crossings of the box).
    pub t_end: f64,
}

impl Default for PressureEquilibrium {
    fn default() -> Self {
        Self { p0: 2.5, rho_in: 4.0, rho_out: 1.0, gamma: 5.0 / 3.0, t_end: 8.0 }
    }
}

impl PressureEquilibrium {
    pub(super) fn layout<const D: usize>(
        &self,
        unit_mass: f64,
        lattice: LatticeKind,
    ) -> Result<Layout<D>, ProblemError> {
        if D != 2 {
            return Err(ProblemError::Dimension { problem: "pressure-equilibrium", expected: "2D", dim: D });
        }
        if !(self.p0 > 0.0 && self.rho_in > 0.0 && self.rho_out > 0.0) {
            return Err(ProblemError::Parameter("pressure equilibrium: p0 and the densities must be positive".into()));
        }
        let (m_out, m_in) = match lattice {
            LatticeKind::EqualMass => (unit_mass * self.rho_out, unit_mass * self.rho_out),
            LatticeKind::EqualSpacing => (unit_mass * self.rho_out, unit_mass * self.rho_in),
        };
        let region = |lo: [f64; 2], hi: [f64; 2]| Region {
            lo: core::array::from_fn(|k| lo[k]),
            hi: core::array::from_fn(|k| hi[k]),
        };
        // The background as four strips around the square, then the square.
        let mut sites = Vec::new();
        for (lo, hi) in [
            ([0.0, 0.0], [1.0, 0.25]),
            ([0.0, 0.75], [1.0, 1.0]),
            ([0.0, 0.25], [0.25, 0.75]),
            ([0.75, 0.25], [1.0, 0.75]),
        ] {
            sites.extend(fill(&region(lo, hi), self.rho_out, m_out)?);
        }
        sites.extend(fill(&region([0.25, 0.25], [0.75, 0.75]), self.rho_in, m_in)?);
        let p0 = self.p0;
        Ok(Layout { lo: [0.0; D], size: [1.0; D], sites, state: Box::new(move |_| ([0.0; D], p0)) })
    }
}

//! The 2D Kelvin–Helmholtz instability: Yuasa & Mori (2023)'s set-up (eqs. 37–38) and McNally, Lyra
//! & Passy (2012)'s.

use super::layout::Layout;
use super::{LatticeKind, ProblemError, Region, fill};
use core::f64::consts::PI;

/// Which Kelvin–Helmholtz set-up.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum KelvinHelmholtzVariant {
    /// Yuasa & Mori (2023)'s: a sharp density step ρ = 2 in 0.25 < y < 0.75 (1 outside), shear v_x = ±½
    /// smoothed by R(y) (Yuasa & Mori 2023 eqs. 37–38), six wavelengths of v_y at y = 0.25 and 0.75.
    #[default]
    Seed,
    /// McNally et al. (2012): density and shear both smoothed over L = 0.025, one mode
    /// v_y = A sin(4πx); equal spacing with unequal masses.
    McNally,
}

/// The Kelvin–Helmholtz instability in the periodic unit box.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KelvinHelmholtz {
    /// The set-up.
    pub variant: KelvinHelmholtzVariant,
    /// The pressure. Default 2.5.
    pub p0: f64,
    /// γ. Default 5/3.
    pub gamma: f64,
    /// The perturbation amplitude of v_y. Default 0.01 (McNally's).
    pub amplitude: f64,
    /// Default end time: 2.8 = 8 τ_KH (seed) or 1.5 (McNally).
    pub t_end: f64,
}

impl KelvinHelmholtz {
    /// Yuasa & Mori (2023)'s set-up.
    pub fn seed() -> Self {
        Self { variant: KelvinHelmholtzVariant::Seed, p0: 2.5, gamma: 5.0 / 3.0, amplitude: 0.01, t_end: 2.8 }
    }

    /// McNally et al. (2012)'s set-up.
    pub fn mcnally() -> Self {
        Self { variant: KelvinHelmholtzVariant::McNally, p0: 2.5, gamma: 5.0 / 3.0, amplitude: 0.01, t_end: 1.5 }
    }

    /// The perturbation's wavelength: 1/6 (Yuasa & Mori 2023: six wavelengths) or 1/2 (McNally).
    pub fn wavelength(&self) -> f64 {
        match self.variant {
            KelvinHelmholtzVariant::Seed => 1.0 / 6.0,
            KelvinHelmholtzVariant::McNally => 0.5,
        }
    }

    /// The linear growth time τ_KH = λ (ρ_h + ρ_l)/(√(ρ_h ρ_l) |v_h − v_l|), ρ_h = 2, ρ_l = 1,
    /// |Δv| = 1 (≈ 0.35 for Yuasa & Mori (2023)'s set-up; eq. 41).
    pub fn growth_time(&self) -> f64 {
        let (rho_h, rho_l, dv) = (2.0_f64, 1.0_f64, 1.0_f64);
        self.wavelength() * (rho_h + rho_l) / ((rho_h * rho_l).sqrt() * dv)
    }

    pub(super) fn layout<const D: usize>(
        &self,
        unit_mass: f64,
        lattice: LatticeKind,
    ) -> Result<Layout<D>, ProblemError> {
        if D != 2 {
            return Err(ProblemError::Dimension { problem: "kelvin-helmholtz", expected: "2D", dim: D });
        }
        if !(self.p0 > 0.0 && self.amplitude.is_finite()) {
            return Err(ProblemError::Parameter(
                "Kelvin-Helmholtz: p0 must be positive and the amplitude finite".into(),
            ));
        }
        let band = |y0: f64, y1: f64| Region {
            lo: core::array::from_fn(|k| [0.0, y0][k]),
            hi: core::array::from_fn(|k| [1.0, y1][k]),
        };
        let sites = match self.variant {
            KelvinHelmholtzVariant::Seed => {
                let m_dense = if lattice == LatticeKind::EqualSpacing { 2.0 * unit_mass } else { unit_mass };
                let mut v = fill(&band(0.0, 0.25), 1.0, unit_mass)?;
                v.extend(fill(&band(0.25, 0.75), 2.0, m_dense)?);
                v.extend(fill(&band(0.75, 1.0), 1.0, unit_mass)?);
                v
            }
            KelvinHelmholtzVariant::McNally => {
                let mut v = fill(&band(0.0, 1.0), 1.0, unit_mass)?;
                v.iter_mut().for_each(|s| s.m *= mcnally_profile(s.x[1]).0);
                v
            }
        };
        let kh = *self;
        Ok(Layout {
            lo: [0.0; D],
            size: [1.0; D],
            sites,
            state: Box::new(move |x: &[f64; D]| {
                let (vx, vy) = kh.velocity(x[0], x[1]);
                let mut v = [0.0; D];
                v[0] = vx;
                v[1] = vy;
                (v, kh.p0)
            }),
        })
    }

    /// (v_x, v_y) of the initial flow at (x, y).
    pub fn velocity(&self, x: f64, y: f64) -> (f64, f64) {
        match self.variant {
            KelvinHelmholtzVariant::Seed => {
                // Yuasa & Mori 2023 eqs. 37–38 with v_l = −½ outside and v_h = +½ in the band.
                let r = 1.0 / (1.0 + (-2.0 * (y - 0.25) / 0.025).exp()) / (1.0 + (2.0 * (y - 0.75) / 0.025).exp());
                let vx = -0.5 + r * (0.5 - -0.5);
                // Six wavelengths at both interfaces, confined by Gaussians of width 0.05/√2
                // (Robertson et al. 2010).
                let s2 = 2.0 * (0.05_f64 / 2.0_f64.sqrt()).powi(2);
                let envelope = (-(y - 0.25).powi(2) / s2).exp() + (-(y - 0.75).powi(2) / s2).exp();
                (vx, self.amplitude * (2.0 * PI * x / self.wavelength()).sin() * envelope)
            }
            KelvinHelmholtzVariant::McNally => (mcnally_profile(y).1, self.amplitude * (4.0 * PI * x).sin()),
        }
    }
}

/// McNally et al. (2012) eqs. 1–4: the smoothed density and shear velocity at height y
/// (ρ1 = 1, ρ2 = 2, U1 = ½, U2 = −½, L = 0.025).
pub fn mcnally_profile(y: f64) -> (f64, f64) {
    let (rho1, rho2, u1, u2, l) = (1.0, 2.0, 0.5, -0.5, 0.025);
    let (rho_m, u_m) = ((rho1 - rho2) / 2.0, (u1 - u2) / 2.0);
    if y < 0.25 {
        (rho1 - rho_m * ((y - 0.25) / l).exp(), u1 - u_m * ((y - 0.25) / l).exp())
    } else if y < 0.5 {
        (rho2 + rho_m * ((0.25 - y) / l).exp(), u2 + u_m * ((0.25 - y) / l).exp())
    } else if y < 0.75 {
        (rho2 + rho_m * ((y - 0.75) / l).exp(), u2 + u_m * ((y - 0.75) / l).exp())
    } else {
        (rho1 - rho_m * ((0.75 - y) / l).exp(), u1 - u_m * ((0.75 - y) / l).exp())
    }
}

//! The static pressure-equilibrium state ("square test", docs/equations.md §5; Saitoh & Makino 2013).
//!
//! A periodic box [0, L)^D holds a dense block lower < x_k < upper (every k) of density ρ_in in a
//! lighter medium ρ_out, at one pressure P0 everywhere and at rest. It is an exact steady state
//! of the Euler equations: ρ(x, t) = ρ(x, 0), v = 0, p = P0, u = P0 / ((γ − 1) ρ). Yuasa & Mori
//! (2023)'s 2D set-up is ρ_in = 4, ρ_out = 1, P0 = 2.5, γ = 5/3, block 0.25 < x, y < 0.75, L = 1
//! ([`PressureEquilibrium::default`]).

/// Yuasa & Mori (2023)'s values (docs/equations.md §5, "2D pressure equilibrium").
pub mod defaults {
    /// Density inside the block, ρ_in = 4.
    pub const RHO_INSIDE: f64 = 4.0;
    /// Density outside the block, ρ_out = 1.
    pub const RHO_OUTSIDE: f64 = 1.0;
    /// The uniform pressure P0 = 2.5.
    pub const PRESSURE: f64 = 2.5;
    /// γ = 5/3.
    pub const GAMMA: f64 = 5.0 / 3.0;
    /// The block's lower edge, 0.25 (every axis).
    pub const LOWER: f64 = 0.25;
    /// The block's upper edge, 0.75 (every axis).
    pub const UPPER: f64 = 0.75;
    /// The periodic box's side, L = 1.
    pub const BOX_SIZE: f64 = 1.0;
}

/// Invalid parameters for [`PressureEquilibrium`].
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum EquilibriumError {
    /// A density is not finite and positive.
    #[error("densities must be finite and > 0, got inside {inside}, outside {outside}")]
    InvalidDensity {
        /// ρ_in.
        inside: f64,
        /// ρ_out.
        outside: f64,
    },
    /// P0 is not finite and positive.
    #[error("pressure must be finite and > 0, got {0}")]
    InvalidPressure(f64),
    /// γ is not finite and greater than 1.
    #[error("adiabatic index gamma must be finite and > 1, got {0}")]
    InvalidGamma(f64),
    /// The box or the block is degenerate: need 0 ≤ lower < upper ≤ L, L finite and > 0.
    #[error("need 0 <= lower < upper <= box size, got lower {lower}, upper {upper}, box {box_size}")]
    InvalidGeometry {
        /// The block's lower edge.
        lower: f64,
        /// The block's upper edge.
        upper: f64,
        /// The box side L.
        box_size: f64,
    },
}

/// The exact state at a point: density, pressure and specific internal energy (v = 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EquilibriumState {
    /// ρ: ρ_in inside the block, ρ_out outside.
    pub rho: f64,
    /// p = P0.
    pub p: f64,
    /// u = P0 / ((γ − 1) ρ).
    pub u: f64,
}

/// The pressure-equilibrium problem. Build it with [`PressureEquilibrium::new`] (validated) or
/// start from [`PressureEquilibrium::default`] (Yuasa & Mori (2023)'s values).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PressureEquilibrium {
    rho_inside: f64,
    rho_outside: f64,
    pressure: f64,
    gamma: f64,
    lower: f64,
    upper: f64,
    box_size: f64,
}

impl Default for PressureEquilibrium {
    fn default() -> Self {
        use defaults::*;
        Self {
            rho_inside: RHO_INSIDE,
            rho_outside: RHO_OUTSIDE,
            pressure: PRESSURE,
            gamma: GAMMA,
            lower: LOWER,
            upper: UPPER,
            box_size: BOX_SIZE,
        }
    }
}

impl PressureEquilibrium {
    /// A block `lower < x_k < upper` of density `rho_inside` in `rho_outside`, pressure
    /// `pressure`, adiabatic index `gamma`, periodic box [0, `box_size`)^D.
    pub fn new(
        rho_inside: f64,
        rho_outside: f64,
        pressure: f64,
        gamma: f64,
        lower: f64,
        upper: f64,
        box_size: f64,
    ) -> Result<Self, EquilibriumError> {
        let positive = |x: f64| x.is_finite() && x > 0.0;
        if !(positive(rho_inside) && positive(rho_outside)) {
            return Err(EquilibriumError::InvalidDensity { inside: rho_inside, outside: rho_outside });
        }
        if !positive(pressure) {
            return Err(EquilibriumError::InvalidPressure(pressure));
        }
        if !(gamma.is_finite() && gamma > 1.0) {
            return Err(EquilibriumError::InvalidGamma(gamma));
        }
        if !(positive(box_size) && lower.is_finite() && upper.is_finite() && 0.0 <= lower && lower < upper)
            || upper > box_size
        {
            return Err(EquilibriumError::InvalidGeometry { lower, upper, box_size });
        }
        Ok(Self { rho_inside, rho_outside, pressure, gamma, lower, upper, box_size })
    }

    /// The same problem with another uniform pressure P0 (the CLI's `--p0`).
    pub fn with_pressure(self, pressure: f64) -> Result<Self, EquilibriumError> {
        Self::new(self.rho_inside, self.rho_outside, pressure, self.gamma, self.lower, self.upper, self.box_size)
    }

    /// P0.
    pub fn pressure(&self) -> f64 {
        self.pressure
    }

    /// γ.
    pub fn gamma(&self) -> f64 {
        self.gamma
    }

    /// (ρ_in, ρ_out).
    pub fn densities(&self) -> (f64, f64) {
        (self.rho_inside, self.rho_outside)
    }

    /// Whether x lies strictly inside the block after wrapping each coordinate into [0, L)
    /// (points on the block's faces are outside, as in `0.25 < x < 0.75`). Non-finite
    /// coordinates are outside.
    pub fn inside<const D: usize>(&self, x: [f64; D]) -> bool {
        x.iter().all(|&xk| {
            let w = xk.rem_euclid(self.box_size);
            self.lower < w && w < self.upper
        })
    }

    /// The exact state at x (any time): ρ_in or ρ_out, p = P0, u = P0/((γ−1)ρ); v = 0.
    pub fn state<const D: usize>(&self, x: [f64; D]) -> EquilibriumState {
        let rho = if self.inside(x) { self.rho_inside } else { self.rho_outside };
        EquilibriumState { rho, p: self.pressure, u: self.pressure / ((self.gamma - 1.0) * rho) }
    }

    /// The exact velocity, zero.
    pub fn velocity<const D: usize>(&self, _x: [f64; D]) -> [f64; D] {
        [0.0; D]
    }

    /// The sound speeds (inside, outside), c = √(γ P0 / ρ): ≈ 1.02 and 2.04 for the defaults.
    pub fn sound_speeds(&self) -> (f64, f64) {
        let c = |rho: f64| (self.gamma * self.pressure / rho).sqrt();
        (c(self.rho_inside), c(self.rho_outside))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn seed_state() {
        let eq = PressureEquilibrium::default();
        let centre = eq.state([0.5, 0.5]);
        assert_eq!((centre.rho, centre.p), (4.0, 2.5));
        assert!((centre.u - 0.9375).abs() < 1e-15);
        let corner = eq.state([0.1, 0.9]);
        assert_eq!((corner.rho, corner.p), (1.0, 2.5));
        assert!((corner.u - 3.75).abs() < 1e-15);
        // Only one coordinate inside is not enough; faces are outside.
        assert_eq!(eq.state([0.5, 0.9]).rho, 1.0);
        assert_eq!(eq.state([0.25, 0.5]).rho, 1.0);
        assert_eq!(eq.state([0.75, 0.5]).rho, 1.0);
        assert_eq!(eq.state([0.2500001, 0.7499999]).rho, 4.0);
        // Periodic wrapping.
        assert_eq!(eq.state([1.5, -0.5]).rho, 4.0);
        assert_eq!(eq.state([f64::NAN, 0.5]).rho, 1.0);
        assert_eq!(eq.velocity([0.5, 0.5]), [0.0, 0.0]);
        // Yuasa & Mori (2023): c_s = 1.02 in the dense square.
        let (c_in, c_out) = eq.sound_speeds();
        assert!((c_in - 1.0206).abs() < 1e-4 && (c_out - 2.0412).abs() < 1e-4);
        // Pressure is the same on both sides: p = (γ−1) ρ u.
        for x in [[0.5, 0.5], [0.05, 0.05]] {
            let s = eq.state(x);
            assert!(((eq.gamma() - 1.0) * s.rho * s.u - 2.5).abs() < 1e-15);
        }
    }

    #[test]
    fn other_dimensions_and_parameters() {
        let eq = PressureEquilibrium::new(8.0, 2.0, 1.0, 1.4, 0.2, 0.6, 2.0).unwrap();
        assert_eq!(eq.state([0.3]).rho, 8.0);
        assert_eq!(eq.state([0.3, 0.3, 0.7]).rho, 2.0);
        assert_eq!(eq.state([2.3, 0.3, 0.5]).rho, 8.0);
        let p = PressureEquilibrium::default().with_pressure(10.0).unwrap();
        assert_eq!(p.state([0.5, 0.5]).p, 10.0);
    }

    #[test]
    fn invalid_parameters() {
        use EquilibriumError::*;
        let new = |r_in, r_out, p, g, lo, hi, l| PressureEquilibrium::new(r_in, r_out, p, g, lo, hi, l).unwrap_err();
        assert!(matches!(new(0.0, 1.0, 1.0, 1.4, 0.2, 0.6, 1.0), InvalidDensity { .. }));
        assert!(matches!(new(1.0, f64::NAN, 1.0, 1.4, 0.2, 0.6, 1.0), InvalidDensity { .. }));
        assert!(matches!(new(1.0, 1.0, -1.0, 1.4, 0.2, 0.6, 1.0), InvalidPressure(_)));
        assert!(matches!(new(1.0, 1.0, 1.0, 1.0, 0.2, 0.6, 1.0), InvalidGamma(_)));
        assert!(matches!(new(1.0, 1.0, 1.0, 1.4, 0.6, 0.2, 1.0), InvalidGeometry { .. }));
        assert!(matches!(new(1.0, 1.0, 1.0, 1.4, 0.2, 1.6, 1.0), InvalidGeometry { .. }));
        assert!(matches!(new(1.0, 1.0, 1.0, 1.4, -0.1, 0.6, 1.0), InvalidGeometry { .. }));
        assert!(matches!(new(1.0, 1.0, 1.0, 1.4, 0.2, 0.6, 0.0), InvalidGeometry { .. }));
        assert!(PressureEquilibrium::default().with_pressure(f64::INFINITY).is_err());
    }
}

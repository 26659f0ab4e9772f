//! The public types of the Sedov solution: its parameters, branches, errors and states.

use crate::exact::quadrature::QuadratureError;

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

//! The Kelvin–Helmholtz mode-amplitude diagnostic of McNally, Lyra & Passy 2012 (ApJS 201, 18;
//! their eqs. 10–13), for particle data, and the linear growth-rate fit.
//!
//! With k = 2π/λ, interfaces at y_lo and y_hi (0.25 and 0.75) and the domain split at
//! y_split = (y_lo + y_hi)/2, each particle i of volume V_i (= m_i/ρ_i) gets the weight
//! w_i = exp(−κ |y_i − y_int(i)|), y_int(i) = y_lo if y_i < y_split else y_hi, and
//!
//! s_i = v_{y,i} V_i sin(k x_i) w_i,  c_i = v_{y,i} V_i cos(k x_i) w_i,  d_i = V_i w_i,
//!
//! M = 2 √( (Σ s_i / Σ d_i)² + (Σ c_i / Σ d_i)² ).
//!
//! McNally et al. use λ = 0.5 and κ = 4π (= k); for another λ the default here is κ = k, the
//! decay rate of the linear eigenfunction ∝ e^{−k|y − y_int|} (κ is settable). For
//! v_y = A sin(kx + φ) independent of y, M = A; for v_y = A sin(kx) e^{−k|y − y_int|} on a fine
//! lattice, M → (A/2)(1 + e^{−k/4}) (with the interfaces a quarter box from the split).
//!
//! [`growth_rate`] fits ln M = ln M0 + σ t over a time window (linear phase), on the faer
//! least squares of [`super::fit`].

use super::fit::{FitError, linear_least_squares, logarithms};
use std::f64::consts::PI;

/// Yuasa & Mori (2023)'s perturbation wavelength: 6 wavelengths in the unit box, λ = 1/6
/// (docs/equations.md §5).
pub const SEED_WAVELENGTH: f64 = 1.0 / 6.0;

/// McNally, Lyra & Passy 2012's wavelength, λ = 0.5 (their §2, v_y ∝ sin(4πx)).
pub const MCNALLY_WAVELENGTH: f64 = 0.5;

/// The two shear interfaces of both set-ups, y = 0.25 and y = 0.75 (docs/equations.md §5; McNally et
/// al. 2012 §2).
pub const INTERFACES: (f64, f64) = (0.25, 0.75);

/// Why a diagnostic could not be computed.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum KhError {
    /// λ must be finite and positive.
    #[error("wavelength must be finite and > 0, got {0}")]
    InvalidWavelength(f64),
    /// The interfaces must be finite with lower < upper.
    #[error("interfaces must be finite with lower < upper, got ({0}, {1})")]
    InvalidInterfaces(f64, f64),
    /// κ must be finite and non-negative.
    #[error("weight decay rate must be finite and >= 0, got {0}")]
    InvalidDecay(f64),
    /// Parallel arrays differ in length.
    #[error("length mismatch: {expected} particles but {found} entries in {what}")]
    LengthMismatch {
        /// Number of particles (positions).
        expected: usize,
        /// The other array's length.
        found: usize,
        /// Which array.
        what: &'static str,
    },
    /// A position, velocity, volume, mass or density is not finite.
    #[error("non-finite {what} for particle {index}")]
    NonFinite {
        /// Particle index.
        index: usize,
        /// Which quantity.
        what: &'static str,
    },
    /// A volume, mass or density is not positive.
    #[error("non-positive {what} for particle {index}")]
    NonPositive {
        /// Particle index.
        index: usize,
        /// Which quantity.
        what: &'static str,
    },
    /// No particles (Σ d_i = 0).
    #[error("no particles to project")]
    Empty,
    /// The time window is not finite and increasing.
    #[error("time window must be finite with start < end, got [{0}, {1}]")]
    InvalidWindow(f64, f64),
    /// Fewer than two samples fall in the window.
    #[error("only {0} samples in the time window; need at least 2")]
    TooFewSamples(usize),
    /// The least-squares fit failed (e.g. a non-positive amplitude in the window).
    #[error("growth-rate fit failed: {0}")]
    Fit(#[from] FitError),
}

/// How each particle's volume V_i is given.
#[derive(Debug, Clone, Copy)]
pub enum ParticleWeights<'a> {
    /// V_i directly (e.g. U_i/q_i in DISPH).
    Volumes(&'a [f64]),
    /// V_i = m_i / ρ_i.
    MassesDensities {
        /// m_i.
        masses: &'a [f64],
        /// ρ_i.
        densities: &'a [f64],
    },
}

/// The projection sums and the amplitude M.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeProjection {
    /// M = 2 √((Σs/Σd)² + (Σc/Σd)²).
    pub amplitude: f64,
    /// Σ s_i.
    pub sin_sum: f64,
    /// Σ c_i.
    pub cos_sum: f64,
    /// Σ d_i.
    pub weight_sum: f64,
    /// Number of particles.
    pub count: usize,
}

/// The mode-amplitude diagnostic's parameters: wavelength, interfaces, split and weight decay.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModeAmplitude {
    wavelength: f64,
    lower: f64,
    upper: f64,
    decay: f64,
}

impl ModeAmplitude {
    /// Wavelength λ, interfaces [`INTERFACES`], weight decay κ = 2π/λ.
    pub fn new(wavelength: f64) -> Result<Self, KhError> {
        if !(wavelength.is_finite() && wavelength > 0.0) {
            return Err(KhError::InvalidWavelength(wavelength));
        }
        Ok(Self { wavelength, lower: INTERFACES.0, upper: INTERFACES.1, decay: 2.0 * PI / wavelength })
    }

    /// Exactly McNally et al.'s eqs. 10–13: λ = 0.5, κ = 4π, interfaces 0.25 and 0.75.
    pub fn mcnally() -> Self {
        Self { wavelength: MCNALLY_WAVELENGTH, lower: INTERFACES.0, upper: INTERFACES.1, decay: 4.0 * PI }
    }

    /// Yuasa & Mori (2023)'s set-up: λ = 1/6 (κ = 12π), interfaces 0.25 and 0.75.
    pub fn seed() -> Self {
        Self { wavelength: SEED_WAVELENGTH, lower: INTERFACES.0, upper: INTERFACES.1, decay: 12.0 * PI }
    }

    /// Other interface positions (the split moves to their midpoint).
    pub fn with_interfaces(self, lower: f64, upper: f64) -> Result<Self, KhError> {
        if !(lower.is_finite() && upper.is_finite() && lower < upper) {
            return Err(KhError::InvalidInterfaces(lower, upper));
        }
        Ok(Self { lower, upper, ..self })
    }

    /// Another weight decay rate κ (κ = 4π reproduces McNally et al.'s weight for any λ).
    pub fn with_decay(self, decay: f64) -> Result<Self, KhError> {
        if !(decay.is_finite() && decay >= 0.0) {
            return Err(KhError::InvalidDecay(decay));
        }
        Ok(Self { decay, ..self })
    }

    /// λ.
    pub fn wavelength(&self) -> f64 {
        self.wavelength
    }

    /// κ.
    pub fn decay(&self) -> f64 {
        self.decay
    }

    /// (y_lo, y_hi).
    pub fn interfaces(&self) -> (f64, f64) {
        (self.lower, self.upper)
    }

    /// The weight w(y) = exp(−κ |y − y_int|), y_int the interface of y's half.
    pub fn weight(&self, y: f64) -> f64 {
        let split = 0.5 * (self.lower + self.upper);
        let interface = if y < split { self.lower } else { self.upper };
        (-self.decay * (y - interface).abs()).exp()
    }

    /// M and the sums Σs, Σc, Σd for particles at `positions` (x, y) with vertical velocities
    /// `vy` and volumes from `weights`.
    pub fn project(
        &self,
        positions: &[[f64; 2]],
        vy: &[f64],
        weights: ParticleWeights<'_>,
    ) -> Result<ModeProjection, KhError> {
        let n = positions.len();
        let check_len = |found: usize, what: &'static str| {
            if found == n { Ok(()) } else { Err(KhError::LengthMismatch { expected: n, found, what }) }
        };
        check_len(vy.len(), "vy")?;
        match weights {
            ParticleWeights::Volumes(v) => check_len(v.len(), "volumes")?,
            ParticleWeights::MassesDensities { masses, densities } => {
                check_len(masses.len(), "masses")?;
                check_len(densities.len(), "densities")?;
            }
        }
        let positive = |index: usize, value: f64, what: &'static str| {
            if !value.is_finite() {
                Err(KhError::NonFinite { index, what })
            } else if value <= 0.0 {
                Err(KhError::NonPositive { index, what })
            } else {
                Ok(value)
            }
        };
        let k = 2.0 * PI / self.wavelength;
        let (mut s, mut c, mut d) = (0.0, 0.0, 0.0);
        for (i, (&[x, y], &v)) in positions.iter().zip(vy).enumerate() {
            if !(x.is_finite() && y.is_finite()) {
                return Err(KhError::NonFinite { index: i, what: "position" });
            }
            if !v.is_finite() {
                return Err(KhError::NonFinite { index: i, what: "vy" });
            }
            let volume = match weights {
                ParticleWeights::Volumes(vol) => positive(i, vol[i], "volume")?,
                ParticleWeights::MassesDensities { masses, densities } => {
                    positive(i, masses[i], "mass")? / positive(i, densities[i], "density")?
                }
            };
            let dw = volume * self.weight(y);
            let (sin, cos) = (k * x).sin_cos();
            s += v * sin * dw;
            c += v * cos * dw;
            d += dw;
        }
        if n == 0 || d <= 0.0 {
            return Err(KhError::Empty);
        }
        let amplitude = 2.0 * ((s / d).powi(2) + (c / d).powi(2)).sqrt();
        Ok(ModeProjection { amplitude, sin_sum: s, cos_sum: c, weight_sum: d, count: n })
    }
}

/// A fit of ln M = ln M0 + σ t.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrowthFit {
    /// The growth rate σ.
    pub rate: f64,
    /// M0, the fitted amplitude at t = 0.
    pub initial_amplitude: f64,
    /// Standard error of σ; `None` with exactly two samples.
    pub rate_standard_error: Option<f64>,
    /// r² of the fit of ln M.
    pub r_squared: f64,
    /// Number of samples in the window.
    pub points: usize,
}

/// Fits ln M = ln M0 + σ t by least squares to the samples with `window.0 ≤ t ≤ window.1`.
pub fn growth_rate(times: &[f64], amplitudes: &[f64], window: (f64, f64)) -> Result<GrowthFit, KhError> {
    let (t0, t1) = window;
    if !(t0.is_finite() && t1.is_finite() && t0 < t1) {
        return Err(KhError::InvalidWindow(t0, t1));
    }
    if times.len() != amplitudes.len() {
        return Err(KhError::LengthMismatch { expected: times.len(), found: amplitudes.len(), what: "amplitudes" });
    }
    if let Some(index) = times.iter().position(|t| !t.is_finite()) {
        return Err(KhError::NonFinite { index, what: "time" });
    }
    let (t, m): (Vec<f64>, Vec<f64>) =
        times.iter().zip(amplitudes).filter(|&(&t, _)| t0 <= t && t <= t1).map(|(&t, &m)| (t, m)).unzip();
    if t.len() < 2 {
        return Err(KhError::TooFewSamples(t.len()));
    }
    let ln_m = logarithms(&m, None)?;
    let ones = vec![1.0; t.len()];
    let fit = linear_least_squares(&[&ones, &t], &ln_m)?;
    Ok(GrowthFit {
        rate: fit.coefficients[1],
        initial_amplitude: fit.coefficients[0].exp(),
        rate_standard_error: fit.standard_errors.as_ref().map(|se| se[1]),
        r_squared: fit.r_squared,
        points: fit.points,
    })
}

/// τ_KH = λ (ρ_h + ρ_l) / (√(ρ_h ρ_l) |v_h − v_l|) (Yuasa & Mori 2023 eq. 41; docs/equations.md §5;
/// ≈ 0.35 for their λ = 1/6, ρ = 2 and 1, v = ±0.5). The linear growth rate of a sharp
/// interface is 2π/τ_KH = k |Δv| √(ρ_h ρ_l)/(ρ_h + ρ_l). Returns `None` unless the densities
/// are positive, the velocities differ and everything is finite.
pub fn kh_timescale(wavelength: f64, rho_h: f64, rho_l: f64, v_h: f64, v_l: f64) -> Option<f64> {
    let dv = (v_h - v_l).abs();
    let ok = [wavelength, rho_h, rho_l, v_h, v_l].iter().all(|x| x.is_finite())
        && wavelength > 0.0
        && rho_h > 0.0
        && rho_l > 0.0
        && dv > 0.0;
    ok.then(|| wavelength * (rho_h + rho_l) / ((rho_h * rho_l).sqrt() * dv))
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A cell-centred n×n lattice on the unit square, with equal volumes 1/n².
    fn lattice(n: usize) -> Vec<[f64; 2]> {
        (0..n * n).map(|i| [((i % n) as f64 + 0.5) / n as f64, ((i / n) as f64 + 0.5) / n as f64]).collect()
    }

    #[test]
    fn y_independent_sine_gives_its_amplitude_for_any_phase() {
        // Σ_m sin²(k x_m) = n/2 and Σ sin cos = 0 exactly on the lattice (12 half-waves, n = 120),
        // so Σs/Σd = A/2 cos φ, Σc/Σd = A/2 sin φ and M = A.
        let n = 120;
        let pos = lattice(n);
        let volumes = vec![1.0 / (n * n) as f64; n * n];
        let mode = ModeAmplitude::seed();
        let k = 2.0 * PI / SEED_WAVELENGTH;
        for phase in [0.0, 0.3, PI / 2.0, 2.0] {
            let vy: Vec<f64> = pos.iter().map(|p| 0.01 * (k * p[0] + phase).sin()).collect();
            let m = mode.project(&pos, &vy, ParticleWeights::Volumes(&volumes)).unwrap();
            assert!((m.amplitude - 0.01).abs() < 1e-14, "φ = {phase}: {}", m.amplitude);
        }
    }

    #[test]
    fn localised_eigenfunction_gives_the_lattice_sum() {
        // v_y = A sin(kx) e^{−k|y − y_int|}: M = A Σ_rows w² / Σ_rows w over the rows, and the
        // row distances to the interface are (j + ½)/n, j = 0 … n/4 − 1, twice each per half,
        // so both sums are geometric series:
        //   Σ w = 2 q^{1/2} (1 − q^{n/4}) / (1 − q), q = e^{−k/n}; Σ w² the same with q².
        for (mode, n) in [(ModeAmplitude::seed(), 120), (ModeAmplitude::mcnally(), 64)] {
            let k = 2.0 * PI / mode.wavelength();
            let pos = lattice(n);
            let vy: Vec<f64> = pos.iter().map(|p| 0.05 * (k * p[0]).sin() * mode.weight(p[1])).collect();
            // Masses ∝ density with equal volumes: the same V_i = m_i/ρ_i.
            let rho: Vec<f64> = pos.iter().map(|p| if (0.25..0.75).contains(&p[1]) { 2.0 } else { 1.0 }).collect();
            let mass: Vec<f64> = rho.iter().map(|r| r / (n * n) as f64).collect();
            let got =
                mode.project(&pos, &vy, ParticleWeights::MassesDensities { masses: &mass, densities: &rho }).unwrap();
            let series = |q: f64| 2.0 * q.sqrt() * (1.0 - q.powf(n as f64 / 4.0)) / (1.0 - q);
            let q = (-k / n as f64).exp();
            let expected = 0.05 * series(q * q) / series(q);
            assert!((got.amplitude / expected - 1.0).abs() < 1e-12, "{} vs {expected}", got.amplitude);
            // The continuum limit (A/2)(1 + e^{−k/4}) is within the lattice's O((k/n)²) of it.
            let continuum = 0.025 * (1.0 + (-k / 4.0).exp());
            assert!((got.amplitude / continuum - 1.0).abs() < 0.3 * (k / n as f64).powi(2), "{}", got.amplitude);
            assert!(got.cos_sum.abs() < 1e-15);
        }
    }

    #[test]
    fn other_wavelengths_do_not_register() {
        // Discrete orthogonality: a mode with 3 or 5 waves projects to zero on the 6-wave mode.
        let n = 120;
        let pos = lattice(n);
        let volumes = vec![1.0; n * n];
        for waves in [3.0, 5.0, 12.0] {
            let vy: Vec<f64> = pos.iter().map(|p| (2.0 * PI * waves * p[0]).sin()).collect();
            let m = ModeAmplitude::seed().project(&pos, &vy, ParticleWeights::Volumes(&volumes)).unwrap();
            assert!(m.amplitude < 1e-13, "{waves} waves: {}", m.amplitude);
        }
    }

    #[test]
    fn exponential_growth_rate_is_recovered() {
        // M = 1e-3 e^{σ t} for t ≤ 1.5, then saturating; the window [0.19, 1.21] (21 samples) sees only the
        // exponential, so σ comes back to rounding.
        let sigma = 2.0 * PI / kh_timescale(SEED_WAVELENGTH, 2.0, 1.0, 0.5, -0.5).unwrap();
        let times: Vec<f64> = (0..60).map(|i| i as f64 * 0.05).collect();
        let amps: Vec<f64> = times.iter().map(|&t| if t <= 1.5 { 1e-3 * (sigma * t).exp() } else { 0.3 }).collect();
        let fit = growth_rate(&times, &amps, (0.19, 1.21)).unwrap();
        assert!((fit.rate / sigma - 1.0).abs() < 1e-12, "{} vs {sigma}", fit.rate);
        assert!((fit.initial_amplitude / 1e-3 - 1.0).abs() < 1e-11);
        assert_eq!(fit.points, 21);
        assert!(fit.rate_standard_error.unwrap() < 1e-10 && fit.r_squared > 1.0 - 1e-12);
        // Including the saturated part lowers the fitted rate: the window matters.
        let all = growth_rate(&times, &amps, (0.0, 3.0)).unwrap();
        assert!(all.rate < 0.8 * sigma);
    }

    #[test]
    fn kh_timescale_of_the_seed() {
        // docs/equations.md §5: τ_KH ≈ 0.35.
        let tau = kh_timescale(SEED_WAVELENGTH, 2.0, 1.0, 0.5, -0.5).unwrap();
        assert!((tau - 0.353_553_390_593_273_8).abs() < 1e-15);
        assert_eq!(kh_timescale(0.1, 1.0, 1.0, 0.5, 0.5), None);
        assert_eq!(kh_timescale(0.1, -1.0, 1.0, 0.5, 0.0), None);
    }

    #[test]
    fn bad_input_is_an_error() {
        assert_eq!(ModeAmplitude::new(0.0), Err(KhError::InvalidWavelength(0.0)));
        assert!(ModeAmplitude::new(f64::NAN).is_err());
        assert!(matches!(ModeAmplitude::seed().with_interfaces(0.7, 0.3), Err(KhError::InvalidInterfaces(..))));
        assert!(matches!(ModeAmplitude::seed().with_decay(-1.0), Err(KhError::InvalidDecay(_))));
        let mode = ModeAmplitude::mcnally();
        let pos = [[0.1, 0.2], [0.3, 0.9]];
        let vol = [1.0, 1.0];
        let w = ParticleWeights::Volumes(&vol);
        assert!(matches!(mode.project(&pos, &[0.0], w), Err(KhError::LengthMismatch { what: "vy", .. })));
        assert!(matches!(mode.project(&pos, &[0.0, f64::NAN], w), Err(KhError::NonFinite { index: 1, what: "vy" })));
        assert!(matches!(
            mode.project(&[[0.1, f64::INFINITY], [0.3, 0.9]], &[0.0, 0.0], w),
            Err(KhError::NonFinite { index: 0, what: "position" })
        ));
        assert!(matches!(
            mode.project(&pos, &[0.0, 0.0], ParticleWeights::Volumes(&[1.0, 0.0])),
            Err(KhError::NonPositive { index: 1, what: "volume" })
        ));
        assert!(matches!(
            mode.project(
                &pos,
                &[0.0, 0.0],
                ParticleWeights::MassesDensities { masses: &[1.0, 1.0], densities: &[1.0] }
            ),
            Err(KhError::LengthMismatch { what: "densities", .. })
        ));
        assert!(matches!(
            mode.project(
                &pos,
                &[0.0, 0.0],
                ParticleWeights::MassesDensities { masses: &[1.0, 1.0], densities: &[1.0, -2.0] }
            ),
            Err(KhError::NonPositive { index: 1, what: "density" })
        ));
        assert_eq!(mode.project(&[], &[], ParticleWeights::Volumes(&[])), Err(KhError::Empty));
        assert_eq!(growth_rate(&[0.0, 1.0], &[1.0, 2.0], (1.0, 0.0)), Err(KhError::InvalidWindow(1.0, 0.0)));
        assert_eq!(growth_rate(&[0.0, 1.0], &[1.0, 2.0], (0.5, 2.0)), Err(KhError::TooFewSamples(1)));
        assert!(matches!(
            growth_rate(&[0.0, 1.0], &[1.0, 0.0], (0.0, 2.0)),
            Err(KhError::Fit(FitError::NonPositive { .. }))
        ));
        assert!(matches!(growth_rate(&[0.0, 1.0], &[1.0], (0.0, 2.0)), Err(KhError::LengthMismatch { .. })));
    }
}

//! Error norms of particle data against an exact solution.
//!
//! For N particles with values f_i and exact values f_exact(x_i):
//!
//! * L1 = (1/N) Σ_i |f_i − f_exact(x_i)|,
//! * L∞ = max_i |f_i − f_exact(x_i)|,
//! * both normalised by max_i |f_exact(x_i)| over the same particles (undefined, `None`, when
//!   the exact field is zero there, e.g. the velocity of a static state).
//!
//! For the pressure-equilibrium test: the L1 and maximum of |v_i| and of |p_i − P0|/P0.
//!
//! Every function rejects empty input, mismatched lengths and non-finite numbers with a
//! [`NormError`] naming the offending particle.

/// Why norms could not be computed.
#[derive(Debug, Clone, Copy, PartialEq, thiserror::Error)]
pub enum NormError {
    /// No particles.
    #[error("no particles to compute a norm over")]
    Empty,
    /// Two arrays that must be parallel have different lengths.
    #[error("length mismatch: {expected} particles but {found} values")]
    LengthMismatch {
        /// The number of particles.
        expected: usize,
        /// The length of the other array.
        found: usize,
    },
    /// A data value is NaN or infinite.
    #[error("value of particle {index} is not finite ({value})")]
    NonFiniteValue {
        /// Particle index.
        index: usize,
        /// The value.
        value: f64,
    },
    /// The exact solution is NaN or infinite at a particle (e.g. u at the Sedov centre).
    #[error("exact solution at particle {index} is not finite ({value})")]
    NonFiniteExact {
        /// Particle index.
        index: usize,
        /// The exact value.
        value: f64,
    },
    /// The reference pressure P0 is not finite and positive.
    #[error("reference pressure must be finite and > 0, got {0}")]
    InvalidReference(f64),
}

/// L1 and L∞ errors of one field.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorNorms {
    /// Number of particles N.
    pub count: usize,
    /// L1 = (1/N) Σ |f_i − f_exact,i|.
    pub l1: f64,
    /// L∞ = max |f_i − f_exact,i|.
    pub linf: f64,
    /// The root mean square, [(1/N) Σ (f_i − f_exact,i)²]^½.
    pub rms: f64,
    /// max |f_exact,i|, the normalisation.
    pub max_exact: f64,
    /// L1 / max |f_exact|, or `None` when max |f_exact| = 0.
    pub l1_normalised: Option<f64>,
    /// L∞ / max |f_exact|, or `None` when max |f_exact| = 0.
    pub linf_normalised: Option<f64>,
}

/// Norms from (value, exact) pairs, in particle order (indices in errors count from 0).
pub fn error_norms_from_pairs(pairs: impl IntoIterator<Item = (f64, f64)>) -> Result<ErrorNorms, NormError> {
    let (mut count, mut linf, mut max_exact) = (0usize, 0.0f64, 0.0f64);
    let (mut sum, mut squares) = (CompensatedSum::default(), CompensatedSum::default());
    for (index, (value, exact)) in pairs.into_iter().enumerate() {
        if !value.is_finite() {
            return Err(NormError::NonFiniteValue { index, value });
        }
        if !exact.is_finite() {
            return Err(NormError::NonFiniteExact { index, value: exact });
        }
        let e = (value - exact).abs();
        sum.add(e);
        squares.add(e * e);
        linf = linf.max(e);
        max_exact = max_exact.max(exact.abs());
        count += 1;
    }
    if count == 0 {
        return Err(NormError::Empty);
    }
    let l1 = sum.value() / count as f64;
    let rms = (squares.value() / count as f64).sqrt();
    let normalise = |x: f64| if max_exact > 0.0 { Some(x / max_exact) } else { None };
    Ok(ErrorNorms { count, l1, linf, rms, max_exact, l1_normalised: normalise(l1), linf_normalised: normalise(linf) })
}

/// Kahan–Babuška (Neumaier) summation: N can be 10^7 and a mean must not drift.
#[derive(Clone, Copy, Debug, Default)]
struct CompensatedSum {
    sum: f64,
    compensation: f64,
}

impl CompensatedSum {
    fn add(&mut self, x: f64) {
        let t = self.sum + x;
        self.compensation += if self.sum.abs() >= x.abs() { (self.sum - t) + x } else { (x - t) + self.sum };
        self.sum = t;
    }

    fn value(&self) -> f64 {
        self.sum + self.compensation
    }
}

/// Norms of `values[i]` against `exact(&points[i])`: the exact solution is any closure of the
/// particle's position (or of any per-particle data `P`).
///
/// ```
/// use gdisph_validation::analysis::norms::error_norms;
/// let x = [0.0, 0.5, 1.0];
/// let f = [0.0, 0.6, 2.0];
/// let n = error_norms(&x, &f, |&x| 2.0 * x).unwrap();
/// assert!((n.l1 - 0.4 / 3.0).abs() < 1e-15);
/// assert_eq!(n.linf_normalised, Some(0.2));
/// ```
pub fn error_norms<P>(points: &[P], values: &[f64], mut exact: impl FnMut(&P) -> f64) -> Result<ErrorNorms, NormError> {
    if points.len() != values.len() {
        return Err(NormError::LengthMismatch { expected: points.len(), found: values.len() });
    }
    error_norms_from_pairs(points.iter().zip(values).map(|(p, &v)| (v, exact(p))))
}

/// How far particle data are from the static pressure equilibrium v = 0, p = P0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EquilibriumNorms {
    /// Number of particles N.
    pub count: usize,
    /// L1 of the speed, (1/N) Σ |v_i|.
    pub l1_speed: f64,
    /// max |v_i|.
    pub max_speed: f64,
    /// (1/N) Σ |p_i − P0| / P0.
    pub l1_pressure_deviation: f64,
    /// max |p_i − P0| / P0.
    pub max_pressure_deviation: f64,
    /// The root mean square of (p_i − P0)/P0.
    pub rms_pressure_deviation: f64,
}

/// The speed and pressure-deviation norms of particle velocities and pressures against the
/// static state v = 0, p = `p0` (P0 > 0).
pub fn equilibrium_norms<const D: usize>(
    velocities: &[[f64; D]],
    pressures: &[f64],
    p0: f64,
) -> Result<EquilibriumNorms, NormError> {
    if !(p0.is_finite() && p0 > 0.0) {
        return Err(NormError::InvalidReference(p0));
    }
    if velocities.len() != pressures.len() {
        return Err(NormError::LengthMismatch { expected: velocities.len(), found: pressures.len() });
    }
    for (index, v) in velocities.iter().enumerate() {
        if let Some(&value) = v.iter().find(|c| !c.is_finite()) {
            return Err(NormError::NonFiniteValue { index, value });
        }
    }
    // |v| − 0 and p/P0 − 1 through the generic norms (exact values 0 and 1 are finite).
    let speed = error_norms_from_pairs(velocities.iter().map(|v| (v.iter().map(|c| c * c).sum::<f64>().sqrt(), 0.0)))?;
    let pressure = error_norms_from_pairs(pressures.iter().map(|&p| (p / p0, 1.0)))?;
    Ok(EquilibriumNorms {
        count: speed.count,
        l1_speed: speed.l1,
        max_speed: speed.linf,
        l1_pressure_deviation: pressure.l1,
        max_pressure_deviation: pressure.linf,
        rms_pressure_deviation: pressure.rms,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::exact::equilibrium::PressureEquilibrium;
    use crate::exact::sedov::{Sedov, SedovParams};
    use approx::assert_relative_eq;

    #[test]
    fn exact_data_gives_zero_and_known_perturbation_gives_known_norm() {
        // A Sedov profile sampled at radii: the exact data give L1 = 0; adding δ to every third
        // particle gives L1 = δ/3 exactly (N divisible by 3), L∞ = δ.
        let s = Sedov::new(SedovParams::default()).unwrap();
        let rs = s.shock_radius(1.0).unwrap();
        let r: Vec<f64> = (0..300).map(|i| 1.2 * rs * (i as f64 + 0.5) / 300.0).collect();
        let rho = |r: &f64| s.state(*r, 1.0).unwrap().rho;
        let exact: Vec<f64> = r.iter().map(rho).collect();
        let n = error_norms(&r, &exact, rho).unwrap();
        assert_eq!((n.l1, n.linf), (0.0, 0.0));
        let delta = 0.03;
        let perturbed: Vec<f64> =
            exact.iter().enumerate().map(|(i, &v)| if i % 3 == 0 { v + delta } else { v }).collect();
        let n = error_norms(&r, &perturbed, rho).unwrap();
        assert!((n.l1 - delta / 3.0).abs() < 1e-15, "{}", n.l1);
        assert!((n.linf - delta).abs() < 1e-15);
        let rho2 = s.post_shock(1.0).unwrap().rho;
        // The largest exact density is the sample nearest behind the shock, below ρ2 = 4 ρ0.
        assert!(n.max_exact <= rho2 && n.max_exact > 0.5 * rho2, "{} vs {rho2}", n.max_exact);
        assert_eq!(n.l1_normalised, Some(n.l1 / n.max_exact));
        assert_eq!(n.count, 300);
    }

    #[test]
    fn normalisation_is_none_for_a_zero_exact_field() {
        let n = error_norms_from_pairs([(0.1, 0.0), (-0.3, 0.0)]).unwrap();
        assert!((n.l1 - 0.2).abs() < 1e-16);
        assert_eq!((n.l1_normalised, n.linf_normalised), (None, None));
    }

    #[test]
    fn compensated_mean_of_many_values() {
        // 10^6 errors of 0.1 plus one of 1e6: naive summation loses digits, the compensated sum
        // gives the mean to rounding.
        let pairs = std::iter::once((1e6, 0.0)).chain(std::iter::repeat_n((0.1, 0.0), 1_000_000));
        let n = error_norms_from_pairs(pairs).unwrap();
        let exact = (1e6 + 0.1 * 1e6) / 1_000_001.0;
        assert!((n.l1 - exact).abs() < 4.0 * f64::EPSILON * exact, "{} vs {exact}", n.l1);
    }

    #[test]
    fn equilibrium_norms_of_a_perturbed_state() {
        let eq = PressureEquilibrium::default();
        let p0 = eq.pressure();
        let v = [[0.3, 0.4], [0.0, 0.0], [0.0, -1.0], [0.0, 0.0]];
        let p = [p0, p0 * 1.02, p0 * 0.99, p0];
        let n = equilibrium_norms(&v, &p, p0).unwrap();
        assert!((n.l1_speed - 1.5 / 4.0).abs() < 1e-15);
        assert_eq!(n.max_speed, 1.0);
        assert!((n.max_pressure_deviation - 0.02).abs() < 1e-15);
        assert!((n.l1_pressure_deviation - 0.03 / 4.0).abs() < 1e-15);
        // ((0.02² + 0.01²)/4)^½: the rms weighs the larger deviation more than the mean does.
        assert_relative_eq!(n.rms_pressure_deviation, (5e-4_f64 / 4.0).sqrt(), max_relative = 1e-12);
        let exact = equilibrium_norms(&[[0.0; 2]; 3], &[p0; 3], p0).unwrap();
        assert_eq!((exact.l1_speed, exact.max_pressure_deviation), (0.0, 0.0));
    }

    #[test]
    fn bad_input_is_an_error() {
        assert_eq!(error_norms::<f64>(&[], &[], |_| 0.0), Err(NormError::Empty));
        assert_eq!(error_norms(&[1.0], &[], |_| 0.0), Err(NormError::LengthMismatch { expected: 1, found: 0 }));
        assert!(matches!(
            error_norms(&[1.0, 2.0], &[0.0, f64::NAN], |_| 0.0),
            Err(NormError::NonFiniteValue { index: 1, .. })
        ));
        assert!(matches!(
            error_norms(&[1.0], &[0.0], |_| f64::INFINITY),
            Err(NormError::NonFiniteExact { index: 0, .. })
        ));
        assert_eq!(equilibrium_norms(&[[0.0; 2]], &[1.0], 0.0), Err(NormError::InvalidReference(0.0)));
        assert!(matches!(
            equilibrium_norms(&[[0.0, f64::NAN]], &[1.0], 1.0),
            Err(NormError::NonFiniteValue { index: 0, .. })
        ));
        assert!(matches!(
            equilibrium_norms(&[[0.0; 3]; 2], &[1.0], 1.0),
            Err(NormError::LengthMismatch { expected: 2, found: 1 })
        ));
        assert_eq!(equilibrium_norms::<2>(&[], &[], 1.0), Err(NormError::Empty));
    }
}

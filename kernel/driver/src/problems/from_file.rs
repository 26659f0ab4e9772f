//! Initial conditions from a file in the SWIFT/GADGET layout (another code's set-up, so that a
//! comparison runs on the same particles): positions, velocities, masses, internal energies
//! and smoothing lengths, in the periodic box [0, BoxSize).

use super::{InitialConditions, ProblemError};
use crate::domain::Domain;
use gdisph_kernel::schemes::Particle;
use gdisph_kernel::{Real, Vector};
use gdisph_snapshot::{Field, Snapshot};

/// The particles of `snapshot` in dimension D, for a gas of `gamma`.
///
/// Smoothing lengths are converted to this crate's convention (support H = γ_K h) from the
/// file's (`HydroScheme/Kernel gamma` when present; SWIFT's H = γ_K^SWIFT h) with the kernel's
/// `support_factor`; they are only the starting guesses of the smoothing-length solve. A file
/// without smoothing lengths gets η times the mean spacing.
pub fn from_snapshot<T: Real, const D: usize>(
    snapshot: &Snapshot,
    gamma: f64,
    eta: f64,
    support_factor: f64,
) -> Result<InitialConditions<T, D>, ProblemError> {
    let invalid = |what: String| ProblemError::Parameter(format!("initial conditions: {what}"));
    if snapshot.dimension != D {
        return Err(invalid(format!("the file is {}D, the run {D}D", snapshot.dimension)));
    }
    let n = snapshot.len();
    if n == 0 {
        return Err(invalid("the file has no gas particles".into()));
    }
    let size = &snapshot.box_size[..D];
    if size.iter().any(|&l| !(l > 0.0 && l.is_finite())) {
        return Err(invalid(format!("Header/BoxSize {:?} is not a positive box", snapshot.box_size)));
    }
    for field in [Field::Positions, Field::Masses, Field::InternalEnergies] {
        if snapshot.absent.contains(&field) {
            return Err(invalid(format!("the dataset {} is missing", field.hdf5_name())));
        }
    }
    let volume: f64 = size.iter().product();
    let spacing = (volume / n as f64).powf(1.0 / D as f64);
    let h_scale = snapshot.kernel_gamma.map_or(1.0, |g| g / support_factor);
    let has_h = !snapshot.absent.contains(&Field::SmoothingLengths);
    let mut particles = Vec::with_capacity(n);
    for i in 0..n {
        let x = snapshot.positions[i];
        for k in 0..D {
            if !(x[k] >= 0.0 && x[k] < size[k]) {
                return Err(invalid(format!(
                    "particle {} (id {}) has coordinate {} = {} outside [0, {})",
                    i,
                    snapshot.ids[i],
                    ["x", "y", "z"][k],
                    x[k],
                    size[k]
                )));
            }
        }
        let (m, u) = (snapshot.masses[i], snapshot.internal_energies[i]);
        let h = if has_h { snapshot.smoothing_lengths[i] * h_scale } else { eta * spacing };
        if !(m > 0.0 && u >= 0.0 && h > 0.0 && m.is_finite() && u.is_finite() && h.is_finite()) {
            return Err(invalid(format!(
                "particle {i} (id {}) has mass {m}, internal energy {u}, smoothing length {h}: they must be positive",
                snapshot.ids[i]
            )));
        }
        let v = snapshot.velocities[i];
        particles.push(Particle {
            position: Vector::from_fn(|k| T::lit(x[k])),
            velocity: Vector::from_fn(|k| T::lit(v[k])),
            mass: T::lit(m),
            u: T::lit(u),
            h: T::lit(h),
        });
    }
    let mut ids = snapshot.ids.clone();
    ids.sort_unstable();
    if ids.windows(2).any(|w| w[0] == w[1]) {
        return Err(invalid("ParticleIDs are not unique".into()));
    }
    let domain = Domain::periodic(Vector::zero(), Vector::from_fn(|k| T::lit(size[k])));
    Ok(InitialConditions { particles, ids: snapshot.ids.clone(), domain, gamma })
}

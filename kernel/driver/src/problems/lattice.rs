//! Cartesian lattices filling boxes at a given density, the building block of every initial
//! condition.

use super::ProblemError;

/// How a density contrast is represented.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum LatticeKind {
    /// Equal-mass particles, the density set by the spacing (the default).
    #[default]
    EqualMass,
    /// One spacing everywhere (that of density 1), the density set by the masses.
    EqualSpacing,
}

/// A rectangular region [lo, hi) of a lattice, with the density it must have.
#[derive(Clone, Copy, Debug)]
pub struct Region<const D: usize> {
    /// Lower corner.
    pub lo: [f64; D],
    /// Upper corner.
    pub hi: [f64; D],
}

/// One lattice site: position, mass, and the lattice spacing there.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Site<const D: usize> {
    /// Position.
    pub x: [f64; D],
    /// Mass.
    pub m: f64,
    /// The mean spacing (volume per particle)^{1/D}.
    pub spacing: f64,
}

/// Fills `region` with a lattice whose particles have mass close to `mass` at density `rho`.
///
/// The spacing s = (m/ρ)^{1/D} is rounded, direction by direction, to a whole number of
/// cells across the region (so that periodic regions tile exactly), and the mass is then set
/// to ρ × (cell volume) so that the density is exact; masses therefore equal `mass` up to that
/// rounding (exactly when ρ·V/m is a whole D-th power).
///
/// A lattice of more than [`MAX_PARTICLES`] sites is refused before anything is allocated.
pub fn fill<const D: usize>(region: &Region<D>, rho: f64, mass: f64) -> Result<Vec<Site<D>>, ProblemError> {
    let target = (mass / rho).powf(1.0 / D as f64);
    let mut counts = [0usize; D];
    let mut widths = [0.0; D];
    for k in 0..D {
        let l = region.hi[k] - region.lo[k];
        counts[k] = ((l / target).round() as usize).max(1);
        widths[k] = l / counts[k] as f64;
    }
    let volume: f64 = widths.iter().product();
    let m = rho * volume;
    let spacing = volume.powf(1.0 / D as f64);
    let total =
        counts.iter().try_fold(1usize, |a, &c| a.checked_mul(c)).filter(|&t| t <= MAX_PARTICLES).ok_or_else(|| {
            let wanted: f64 = counts.iter().map(|&c| c as f64).product();
            too_many(format!("a lattice of {wanted:.3e} particles"))
        })?;
    Ok((0..total)
        .map(|mut index| {
            let mut x = [0.0; D];
            for k in 0..D {
                let c = index % counts[k];
                index /= counts[k];
                x[k] = region.lo[k] + (c as f64 + 0.5) * widths[k];
            }
            Site { x, m, spacing }
        })
        .collect())
}

/// The most particles a problem's initial conditions may have: 2³¹ (2 147 483 648). The driver
/// keeps of the order of a kilobyte per particle, so a larger set could not be run on any machine
/// this code targets; a request above it (`n = 100000` in 3D asks for 10¹⁵) is refused as
/// invalid input before anything is allocated, rather than aborting in the allocator. The
/// driver refuses larger initial conditions too: its neighbour lists keep a flag in the top bit
/// of a 32-bit index.
pub const MAX_PARTICLES: usize = 1 << 31;

/// The error for a request of more than [`MAX_PARTICLES`] particles; `what` says how many.
pub(super) fn too_many(what: String) -> ProblemError {
    ProblemError::Parameter(format!(
        "too many particles: {what}, more than the limit of {MAX_PARTICLES} (2^31); lower n"
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lattice_has_the_density_it_was_asked_for() {
        let r = Region { lo: [0.0, 0.0], hi: [1.0, 0.5] };
        let sites = fill(&r, 4.0, 1.0 / 400.0).unwrap();
        let total: f64 = sites.iter().map(|s| s.m).sum();
        assert!((total - 4.0 * 0.5).abs() < 1e-12);
        assert_eq!(sites.len(), 40 * 20);
        assert!(sites.iter().all(|s| s.x[0] > 0.0 && s.x[0] < 1.0 && s.x[1] < 0.5));
        assert!((sites[0].spacing - 0.025).abs() < 1e-12);
    }
}

//! The checker's error type.

use crate::analysis::kelvin_helmholtz::KhError;
use crate::analysis::norms::NormError;
use crate::exact::sedov::SedovError;
use gdisph_snapshot::SnapshotError;

/// Why a snapshot could not be checked, or a reference could not be made.
///
/// Messages name the dataset (`PartType0/Densities`) where there is one; callers that read the
/// snapshot from a file prefix the file's name.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum CheckError {
    /// A field the check needs is not in the snapshot (its reader filled in defaults).
    #[error("dataset `{dataset}` is missing: {needed_for}")]
    MissingDataset {
        /// The dataset, as in the HDF5 layout (`PartType0/Densities`).
        dataset: String,
        /// What it is needed for.
        needed_for: &'static str,
    },
    /// The snapshot does not fit the problem (a 1D snapshot for the 2D pressure equilibrium, a
    /// Sedov snapshot at t = 0, no particle in the region).
    #[error("{0}")]
    Mismatch(String),
    /// The problem's parameters are invalid (a negative density, γ ≤ 1).
    #[error("invalid problem parameters: {0}")]
    Parameters(String),
    /// A threshold is not a finite non-negative number, or names an unknown field.
    #[error("threshold: {0}")]
    Threshold(String),
    /// The snapshot itself is inconsistent (lengths, NaN): the snapshot layer's error.
    #[error(transparent)]
    Snapshot(#[from] SnapshotError),
    /// The Sedov–Taylor solution could not be evaluated.
    #[error("Sedov solution: {0}")]
    Sedov(#[from] SedovError),
    /// An error norm could not be computed.
    #[error("error norm: {0}")]
    Norm(#[from] NormError),
    /// The Kelvin–Helmholtz diagnostic could not be computed.
    #[error("Kelvin-Helmholtz mode amplitude: {0}")]
    KelvinHelmholtz(#[from] KhError),
    /// A reference table could not be parsed.
    #[error("reference table line {line}: {message}")]
    Table {
        /// The 1-based line.
        line: usize,
        /// What is wrong.
        message: String,
    },
}

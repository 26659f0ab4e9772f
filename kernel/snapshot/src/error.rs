//! The one error type of the snapshot layer.
//!
//! Every variant names the file it is about (`path`; `<memory>` for an in-memory snapshot,
//! `<bytes>` for [`Snapshot::from_bytes`](super::Snapshot::from_bytes)) and, where there is one,
//! the HDF5 object (`Header/Time`, `PartType0/Densities`) or the CSV line and column.

use std::path::PathBuf;

/// What went wrong while reading, writing or checking a snapshot.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SnapshotError {
    /// The file could not be opened, read, written or renamed.
    #[error("{path}: {source}", path = path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// The operating system's error.
        source: std::io::Error,
    },
    /// An HDF5 read was asked for a file that does not start with the HDF5 signature.
    #[error("{path}: not an HDF5 file (no HDF5 signature at the start)", path = path.display())]
    NotHdf5 {
        /// The file.
        path: PathBuf,
    },
    /// The HDF5 library could not parse or write the file (truncated or malformed file, an
    /// unsupported feature, a failed write); `object` is the HDF5 path it was working on.
    #[error("{path}: {object}: {message}", path = path.display())]
    Hdf5 {
        /// The file.
        path: PathBuf,
        /// The group, dataset or attribute (`/` for the file itself).
        object: String,
        /// The library's message.
        message: String,
    },
    /// A group that the layout requires (`Header`, `PartType0`) is not in the file.
    #[error("{path}: missing group `{group}`", path = path.display())]
    MissingGroup {
        /// The file.
        path: PathBuf,
        /// The group.
        group: String,
    },
    /// A dataset that the layout requires is not in the file.
    #[error("{path}: missing dataset `{dataset}`", path = path.display())]
    MissingDataset {
        /// The file.
        path: PathBuf,
        /// The dataset, with the names that were tried (`PartType0/Masses` or `PartType0/Mass`).
        dataset: String,
    },
    /// An attribute that the layout requires (`Header/Time`, `Header/BoxSize`) is not in the file.
    #[error("{path}: missing attribute `{attribute}`", path = path.display())]
    MissingAttribute {
        /// The file.
        path: PathBuf,
        /// The attribute, as `Group/Name`.
        attribute: String,
    },
    /// An attribute has the wrong type, length or value (a `Dimension` of 4, a string `Time`).
    #[error("{path}: attribute `{attribute}`: {reason}", path = path.display())]
    BadAttribute {
        /// The file.
        path: PathBuf,
        /// The attribute, as `Group/Name`.
        attribute: String,
        /// What is wrong with it.
        reason: String,
    },
    /// A dataset (or an in-memory column) has the wrong shape or a length that disagrees with
    /// the other particle fields.
    #[error("{path}: dataset `{dataset}`: expected shape {expected}, found {found:?}", path = path.display())]
    Shape {
        /// The file.
        path: PathBuf,
        /// The dataset (`PartType0/Coordinates`).
        dataset: String,
        /// The shape that was expected, in words (`[900, 3]`, `[N] or [N, 1]`).
        expected: String,
        /// The shape found.
        found: Vec<u64>,
    },
    /// A value is NaN or infinite.
    #[error("{path}: dataset `{dataset}`: non-finite value {value} at particle index {index}", path = path.display())]
    NonFinite {
        /// The file.
        path: PathBuf,
        /// The dataset (`PartType0/Densities`; `Header/Time` for a header value).
        dataset: String,
        /// The particle index (0-based, in file order).
        index: usize,
        /// The value found.
        value: f64,
    },
    /// A value is finite but physically impossible (a density ≤ 0, a negative internal energy
    /// or pressure, a mass ≤ 0); found by [`Snapshot::check_physical`](super::Snapshot::check_physical).
    #[error("{path}: dataset `{dataset}`: value {value} at particle index {index} {requirement}", path = path.display())]
    Unphysical {
        /// The file.
        path: PathBuf,
        /// The dataset (`PartType0/Densities`).
        dataset: String,
        /// The particle index (0-based, in file order).
        index: usize,
        /// The value found.
        value: f64,
        /// What the value must satisfy, in words (`must be positive`).
        requirement: &'static str,
    },
    /// A coordinate lies outside the periodic box along a direction; found by
    /// [`Snapshot::check_in_box`](super::Snapshot::check_in_box).
    #[error(
        "{path}: dataset `PartType0/Coordinates`: particle index {index} has {axis} = {value}, outside the periodic box [{lo}, {hi}) along {axis} (the coordinates span [{min}, {max}]): shift the coordinates by {shift:+} along {axis} into [box_lo, box_lo + BoxSize)",
        path = path.display(),
        hi = lo + size
    )]
    OutsideBox {
        /// The file.
        path: PathBuf,
        /// The particle index (0-based, in file order).
        index: usize,
        /// The axis (`x`, `y`, `z`).
        axis: &'static str,
        /// The coordinate found.
        value: f64,
        /// The box's lower corner along the axis.
        lo: f64,
        /// The box's side length along the axis.
        size: f64,
        /// The smallest coordinate along the axis.
        min: f64,
        /// The largest coordinate along the axis.
        max: f64,
        /// The suggested shift: BoxSize/2 for a domain centred on box_lo ([−L/2, L/2), as PySPH
        /// writes it), else box_lo minus the smallest coordinate.
        shift: f64,
    },
    /// A CSV file could not be parsed.
    #[error("{path}:{line}: {}{message}", column.as_ref().map(|c| format!("column `{c}`: ")).unwrap_or_default(), path = path.display())]
    Csv {
        /// The file.
        path: PathBuf,
        /// The line, 1-based.
        line: usize,
        /// The column name, when the error is about one cell or column.
        column: Option<String>,
        /// What is wrong.
        message: String,
    },
    /// The snapshot (or file) is valid HDF5 or CSV but not something this layer can represent
    /// or write: a dimension outside 1..=3, a multi-file snapshot, a reserved metadata key.
    #[error("{path}: {reason}", path = path.display())]
    Unsupported {
        /// The file.
        path: PathBuf,
        /// Why.
        reason: String,
    },
    /// The backend asked for is not compiled in (the `libhdf5` cargo feature is off).
    #[error("{path}: the {backend} HDF5 backend is not available: build gdisph-validation with --features libhdf5", path = path.display())]
    BackendUnavailable {
        /// The file.
        path: PathBuf,
        /// The backend's name.
        backend: &'static str,
    },
    /// The HDF5 library panicked on this input (caught and turned into an error).
    #[error("{path}: the HDF5 reader failed on malformed input: {message}", path = path.display())]
    Panic {
        /// The file.
        path: PathBuf,
        /// The panic's message.
        message: String,
    },
}

/// The result type of the snapshot layer.
pub type Result<T, E = SnapshotError> = std::result::Result<T, E>;

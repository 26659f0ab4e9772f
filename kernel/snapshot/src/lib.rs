//! # gdisph-snapshot
//!
//! Particle snapshots: one in-memory [`Snapshot`], read from and written to HDF5 (SWIFT/GADGET
//! layout) and CSV.
//!
//! May depend on: `gdisph-kernel` (for [`Precision`] only, without its `std` feature), hdf5-pure
//! (or the system libhdf5 through hdf5-metno, feature `libhdf5`), flate2, thiserror. Never on
//! the driver, validation or the CLI: any SPH code can read and write these files with it.
//!
//! # The HDF5 layout (docs/equations.md §6)
//!
//! What we write, which is what SWIFT writes for its gas particles (type 0):
//!
//! | object | content |
//! |---|---|
//! | `Header` attributes | `BoxSize` (3 × f64), `Time` (\[f64; 1\]), `Dimension` (\[i32; 1\]), `NumPart_ThisFile` (7 × i64), `NumPart_Total` and `NumPart_Total_HighWord` (7 × u32, GADGET's split of a 64-bit count), `MassTable` (7 × f64, zeros: masses are per particle), `NumFilesPerSnapshot` (\[i32; 1\] = 1) |
//! | `PartType0` datasets | `Coordinates` (N × 3, always f64), `Velocities` (N × 3), `Masses`, `Densities`, `InternalEnergies`, `Pressures`, `SchemeDensities` (ours: the scheme's own density), `SmoothingLengths` (N; these seven in the [`Precision`] asked for), `ParticleIDs` (N × u64) |
//! | `HydroScheme` attribute | `Kernel gamma` (\[f64; 1\]), when [`Snapshot::kernel_gamma`] is known |
//! | `Parameters` attributes | [`Snapshot::metadata`], one attribute per key: a string, an f64 or an i64 scalar. SWIFT keeps its run-time parameters in this group too (as strings), so reading a SWIFT file gives them as metadata. |
//!
//! Entry 0 of the 7-entry `Header` arrays is particle type 0 (gas); the others are zero. In
//! 1D and 2D files the unused coordinate and velocity columns are zero, as in SWIFT's files.
//! A [`Field`] listed in [`Snapshot::absent`] and a `None` [`Snapshot::pressures`] are not
//! written. Files are written to a temporary file in the same directory, flushed to disk and
//! renamed over the target, so a crash never leaves a half-written snapshot.
//!
//! What we read, besides our own files:
//! - datasets stored as f32 or f64 (integers too), chunked, gzip-compressed with shuffle and
//!   with SWIFT's Fletcher-32 checksums;
//! - `Header` attributes as 7-entry arrays (entry 0 is used), 1-entry arrays or scalars; a
//!   scalar `BoxSize` (GADGET's cubic box) is repeated on the three axes;
//! - plural dataset names (snapshots: `Masses`, `Densities`, `InternalEnergies`, `Pressures`,
//!   `SmoothingLengths`) or singular ones (SWIFT initial-condition files: `Mass`, `Density`,
//!   `InternalEnergy`, `Pressure`, `SmoothingLength`);
//! - optional data and their fallbacks: no `Densities` → zeros and [`Field::Densities`] in
//!   [`Snapshot::absent`]; no `Pressures` → `pressures = None`; no `Masses` → every mass is
//!   `Header/MassTable[0]` when that is non-zero (GADGET's convention); no `Header/Dimension`
//!   (GADGET) → 3; no `HydroScheme/Kernel gamma` → `kernel_gamma = None`;
//! - `Coordinates`/`Velocities` of shape N × 3 or N × D (padded with zeros), or N in 1D.
//!
//! Only one file of a snapshot is read: `NumFilesPerSnapshot` > 1 is an
//! [`SnapshotError::Unsupported`] error. Every value read must be finite: a NaN or an infinity is
//! a [`SnapshotError::NonFinite`] naming the dataset and the particle index.
//!
//! # CSV
//!
//! See [`csv`] for the format: a header row of column names `x,y,z,vx,vy,vz,rho,u,p,h,m,id` and
//! `# key = value` comment lines for the header values and the metadata.
//!
//! # Backends
//!
//! [`Backend::Pure`] (the default) is the pure-Rust `hdf5-pure` crate: it builds with cargo alone.
//! [`Backend::LibHdf5`] is the system libhdf5 through `hdf5-metno`, compiled in with the
//! `libhdf5` cargo feature. Both read and write the same layout and each reads what the other
//! writes. [`Snapshot::from_bytes`] always uses the pure-Rust backend and is safe on untrusted
//! input; the C library is not hardened against malformed files, so read untrusted files with
//! the default backend.

#![deny(missing_docs)]

mod assemble;
mod atomic;
mod backend;
mod checks;
pub mod csv;
mod error;
mod hdf5_pure;
mod io;
mod layout;
#[cfg(feature = "libhdf5")]
mod libhdf5;
mod pure_filters;

use std::collections::{BTreeMap, BTreeSet};
use std::fmt;

pub use backend::{Backend, Precision, WriteOptions};
pub use error::{Result, SnapshotError};
pub use io::Format;

/// A metadata value: the attribute types our snapshots record.
#[derive(Clone, Debug, PartialEq)]
pub enum MetaValue {
    /// A string (an HDF5 fixed-length string attribute; SWIFT's `Parameters` are all strings).
    Str(String),
    /// A 64-bit float (an HDF5 f64 attribute; f32 attributes are widened).
    F64(f64),
    /// A 64-bit signed integer (an HDF5 integer attribute).
    I64(i64),
}

impl MetaValue {
    /// The value as a string, if it is one.
    pub fn as_str(&self) -> Option<&str> {
        match self {
            MetaValue::Str(s) => Some(s),
            _ => None,
        }
    }

    /// The value as an f64: an F64, an I64 converted, or a string that parses as a number
    /// (SWIFT's parameters are strings such as `"1.2348"`).
    pub fn as_f64(&self) -> Option<f64> {
        match self {
            MetaValue::F64(x) => Some(*x),
            MetaValue::I64(i) => Some(*i as f64),
            MetaValue::Str(s) => s.trim().parse().ok(),
        }
    }
}

impl fmt::Display for MetaValue {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            MetaValue::Str(s) => f.write_str(s),
            MetaValue::F64(x) => write!(f, "{x:?}"),
            MetaValue::I64(i) => write!(f, "{i}"),
        }
    }
}

impl From<&str> for MetaValue {
    fn from(s: &str) -> Self {
        MetaValue::Str(s.to_owned())
    }
}

impl From<String> for MetaValue {
    fn from(s: String) -> Self {
        MetaValue::Str(s)
    }
}

impl From<f64> for MetaValue {
    fn from(x: f64) -> Self {
        MetaValue::F64(x)
    }
}

impl From<i64> for MetaValue {
    fn from(i: i64) -> Self {
        MetaValue::I64(i)
    }
}

/// Our own attributes (scheme, kernel, solver, γ, precision, problem parameters, git revision …),
/// ordered by key. Stored as the attributes of the HDF5 group `Parameters`.
pub type Metadata = BTreeMap<String, MetaValue>;

/// A particle field, named as in the HDF5 layout.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Field {
    /// `Coordinates`.
    Positions,
    /// `Velocities`.
    Velocities,
    /// `Masses` (ICs: `Mass`).
    Masses,
    /// `Densities` (ICs: `Density`).
    Densities,
    /// `InternalEnergies` (ICs: `InternalEnergy`).
    InternalEnergies,
    /// `Pressures` (ICs: `Pressure`).
    Pressures,
    /// `SchemeDensities`: the density the scheme's own equations use (ours only).
    SchemeDensities,
    /// `SmoothingLengths` (ICs: `SmoothingLength`).
    SmoothingLengths,
    /// `ParticleIDs`.
    Ids,
}

impl Field {
    /// Every field, in the order they are written.
    pub const ALL: [Field; 9] = [
        Field::Positions,
        Field::Velocities,
        Field::Masses,
        Field::Densities,
        Field::InternalEnergies,
        Field::Pressures,
        Field::SchemeDensities,
        Field::SmoothingLengths,
        Field::Ids,
    ];

    /// The dataset names this field is read from, in `PartType0`: the snapshot (plural) name
    /// first, which is the one we write, then SWIFT's initial-condition (singular) name.
    pub const fn hdf5_names(self) -> &'static [&'static str] {
        match self {
            Field::Positions => &["Coordinates"],
            Field::Velocities => &["Velocities"],
            Field::Masses => &["Masses", "Mass"],
            Field::Densities => &["Densities", "Density"],
            Field::InternalEnergies => &["InternalEnergies", "InternalEnergy"],
            Field::Pressures => &["Pressures", "Pressure"],
            Field::SchemeDensities => &["SchemeDensities"],
            Field::SmoothingLengths => &["SmoothingLengths", "SmoothingLength"],
            Field::Ids => &["ParticleIDs"],
        }
    }

    /// The name we write (`Coordinates`, `Masses`, …).
    pub const fn hdf5_name(self) -> &'static str {
        self.hdf5_names()[0]
    }
}

/// A snapshot of gas particles: header values, metadata and the particle columns, all in f64
/// (ids in u64) whatever the file stored.
///
/// The columns are parallel: particle `i` is `positions[i]`, `velocities[i]`, … `ids[i]`.
/// [`Snapshot::validate`] checks that they agree in length and hold finite values.
#[derive(Clone, Debug, PartialEq)]
pub struct Snapshot {
    /// The simulation time (`Header/Time`; SWIFT: internal units, the scale factor in
    /// cosmological runs, which we do not interpret).
    pub time: f64,
    /// The box's side lengths (`Header/BoxSize`, SWIFT's 3-vector; a GADGET scalar is repeated).
    /// Zeros mean "unknown" (a CSV without `# box_size`).
    pub box_size: [f64; 3],
    /// The number of spatial dimensions, 1..=3 (`Header/Dimension`; SWIFT writes it, GADGET files
    /// are 3D). Coordinates beyond it are zero.
    pub dimension: usize,
    /// SWIFT's kernel support factor γ_K (`HydroScheme/Kernel gamma`): the kernel support radius
    /// is H = γ_K · h. `None` when the file does not record it.
    pub kernel_gamma: Option<f64>,
    /// Our own attributes (`Parameters` group; see [`Metadata`]).
    pub metadata: Metadata,
    /// Particle positions (`PartType0/Coordinates`, N × 3; zero beyond `dimension`).
    pub positions: Vec<[f64; 3]>,
    /// Particle velocities (`PartType0/Velocities`, N × 3; zero beyond `dimension`).
    pub velocities: Vec<[f64; 3]>,
    /// Particle masses (`PartType0/Masses`; SWIFT ICs: `Mass`).
    pub masses: Vec<f64>,
    /// Mass densities ρ (`PartType0/Densities`; SWIFT ICs: `Density`).
    pub densities: Vec<f64>,
    /// Specific internal energies u (`PartType0/InternalEnergies`; SWIFT ICs: `InternalEnergy`).
    pub internal_energies: Vec<f64>,
    /// Pressures P (`PartType0/Pressures`; SWIFT ICs: `Pressure`), `None` when the file has none
    /// (SWIFT initial conditions).
    pub pressures: Option<Vec<f64>>,
    /// The density the scheme's own equations use (`PartType0/SchemeDensities`; our snapshots
    /// only): y_i for SSPH-type schemes (equal to [`densities`](Self::densities)), m_i q_i/U_i
    /// for DISPH-type ones (docs/equations.md §1). `None` when the file has none.
    pub scheme_densities: Option<Vec<f64>>,
    /// Smoothing lengths h (`PartType0/SmoothingLengths`; SWIFT ICs: `SmoothingLength`), in the
    /// file's own convention: for a SWIFT file H = [`kernel_gamma`](Self::kernel_gamma) · h.
    pub smoothing_lengths: Vec<f64>,
    /// Particle ids (`PartType0/ParticleIDs`, u64). SWIFT stores particles in cell order: match
    /// particles on ids (see [`Snapshot::sort_by_id`]).
    pub ids: Vec<u64>,
    /// The fields that the source did not have and that hold defaults instead (see the module
    /// documentation for HDF5, and [`csv`] for CSV). They are not written back.
    pub absent: BTreeSet<Field>,
}

impl Snapshot {
    /// An empty snapshot (no particles, no metadata) with the given header values.
    pub fn new(dimension: usize, time: f64, box_size: [f64; 3]) -> Self {
        Snapshot {
            time,
            box_size,
            dimension,
            kernel_gamma: None,
            metadata: Metadata::new(),
            positions: Vec::new(),
            velocities: Vec::new(),
            masses: Vec::new(),
            densities: Vec::new(),
            internal_energies: Vec::new(),
            pressures: None,
            scheme_densities: None,
            smoothing_lengths: Vec::new(),
            ids: Vec::new(),
            absent: BTreeSet::new(),
        }
    }

    /// The number of particles (the length of [`positions`](Self::positions); `NumPart_ThisFile[0]`).
    pub fn len(&self) -> usize {
        self.positions.len()
    }

    /// Whether the snapshot has no particles.
    pub fn is_empty(&self) -> bool {
        self.positions.is_empty()
    }
}

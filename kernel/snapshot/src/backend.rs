//! The choice of HDF5 library and the options of an HDF5 write.

/// The HDF5 library that reads or writes a file. Both give the same [`Snapshot`](super::Snapshot)
/// and write the same layout.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Backend {
    /// The pure-Rust `hdf5-pure` crate (pinned in the workspace). Always available; the only one
    /// used by [`Snapshot::from_bytes`](super::Snapshot::from_bytes).
    #[default]
    Pure,
    /// The system libhdf5 through `hdf5-metno`; needs the `libhdf5` cargo feature (and, on
    /// Debian, `libhdf5-dev` and `pkg-config`). Otherwise every call with it returns
    /// [`SnapshotError::BackendUnavailable`](super::SnapshotError::BackendUnavailable).
    LibHdf5,
}

impl Backend {
    /// Both backends, the default first.
    pub const ALL: [Backend; 2] = [Backend::Pure, Backend::LibHdf5];

    /// The backend's name: `hdf5-pure` or `libhdf5`.
    pub const fn name(self) -> &'static str {
        match self {
            Backend::Pure => "hdf5-pure",
            Backend::LibHdf5 => "libhdf5",
        }
    }

    /// Whether the backend is compiled in.
    pub const fn is_available(self) -> bool {
        match self {
            Backend::Pure => true,
            Backend::LibHdf5 => cfg!(feature = "libhdf5"),
        }
    }
}

pub use gdisph_kernel::Precision;

/// How an HDF5 snapshot is written.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub struct WriteOptions {
    /// The float type of the particle fields other than `Coordinates` (`Velocities`,
    /// `Masses`, `Densities`, `InternalEnergies`, `Pressures`, `SmoothingLengths`):
    /// [`Precision::F32`] as SWIFT stores them (rounded to nearest), [`Precision::F64`] for a
    /// bit-for-bit round trip. `Coordinates` are always f64, as SWIFT writes them; in memory
    /// everything is f64.
    pub precision: Precision,
    /// `Some(level)` (0..=9) stores the particle datasets chunked and gzip-compressed with the
    /// shuffle filter, as SWIFT does with compression on; `None` (the default) stores them
    /// contiguous and uncompressed.
    pub deflate: Option<u8>,
}

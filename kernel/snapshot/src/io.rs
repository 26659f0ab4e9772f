//! Reading and writing files: format detection, backend dispatch, panic containment.

use std::io::Read;
use std::panic::{self, AssertUnwindSafe};
use std::path::Path;

use super::assemble;
use super::layout::{self, Hdf5Source};
use super::{Backend, Precision, Result, Snapshot, SnapshotError, WriteOptions, atomic, checks, csv, hdf5_pure};

/// The label used in errors about [`Snapshot::from_bytes`] input.
const BYTES: &str = "<bytes>";

/// A snapshot file format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Format {
    /// HDF5 in the SWIFT/GADGET layout.
    Hdf5,
    /// CSV (see [`csv`]).
    Csv,
}

impl Format {
    /// The 8-byte signature every HDF5 file starts with (after an optional user block).
    pub const HDF5_SIGNATURE: [u8; 8] = *b"\x89HDF\r\n\x1a\n";

    /// [`Format::Hdf5`] if the HDF5 signature is at offset 0 or at a user-block boundary (512,
    /// 1024, 2048, … bytes, where the HDF5 specification allows it), else [`Format::Csv`].
    pub fn detect(bytes: &[u8]) -> Format {
        let mut offset = 0usize;
        loop {
            if bytes.get(offset..offset + 8) == Some(&Self::HDF5_SIGNATURE[..]) {
                return Format::Hdf5;
            }
            offset = if offset == 0 { 512 } else { offset * 2 };
            if offset + 8 > bytes.len() {
                return Format::Csv;
            }
        }
    }

    /// [`Format::Csv`] for a `.csv` or `.txt` extension (any case), else [`Format::Hdf5`].
    pub fn from_extension(path: &Path) -> Format {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("csv" | "txt") => Format::Csv,
            _ => Format::Hdf5,
        }
    }
}

fn io_error(path: &Path, source: std::io::Error) -> SnapshotError {
    SnapshotError::Io { path: path.to_owned(), source }
}

/// Runs a parse, turning a panic of the HDF5 library into [`SnapshotError::Panic`].
///
/// `hdf5-pure` is written not to panic on malformed input, but it is a large parser of an
/// intricate format and we promise callers (and the fuzzer) an error, never a crash; the
/// closure only reads its inputs, so nothing is left half-updated if it unwinds.
fn guarded<T>(path: &Path, parse: impl FnOnce() -> Result<T>) -> Result<T> {
    panic::catch_unwind(AssertUnwindSafe(parse)).unwrap_or_else(|payload| {
        let message = payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_owned())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "panic".to_owned());
        Err(SnapshotError::Panic { path: path.to_owned(), message })
    })
}

/// Parses HDF5 bytes with the pure-Rust backend.
fn parse_hdf5(bytes: Vec<u8>, path: &Path) -> Result<Snapshot> {
    guarded(path, || {
        let source = hdf5_pure::PureSource::from_bytes(bytes).map_err(|message| SnapshotError::Hdf5 {
            path: path.to_owned(),
            object: "/".into(),
            message,
        })?;
        assemble::assemble(&source as &dyn Hdf5Source, path)
    })
}

/// Parses CSV bytes, which must be UTF-8.
fn parse_csv(bytes: &[u8], path: &Path) -> Result<Snapshot> {
    let text = std::str::from_utf8(bytes).map_err(|e| {
        let line = bytes[..e.valid_up_to()].iter().filter(|&&b| b == b'\n').count() + 1;
        SnapshotError::Csv { path: path.to_owned(), line, column: None, message: "not UTF-8 text".into() }
    })?;
    csv::parse(text, path)
}

impl Snapshot {
    /// Reads a snapshot, HDF5 (by its signature, with the default backend) or else CSV.
    pub fn read(path: impl AsRef<Path>) -> Result<Snapshot> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|e| io_error(path, e))?;
        match Format::detect(&bytes) {
            Format::Hdf5 => parse_hdf5(bytes, path),
            Format::Csv => parse_csv(&bytes, path),
        }
    }

    /// Reads an HDF5 snapshot with the default backend ([`Backend::Pure`]).
    pub fn read_hdf5(path: impl AsRef<Path>) -> Result<Snapshot> {
        Self::read_hdf5_with(path, Backend::default())
    }

    /// Reads an HDF5 snapshot with the given backend. A file without the HDF5 signature is a
    /// [`SnapshotError::NotHdf5`] error.
    pub fn read_hdf5_with(path: impl AsRef<Path>, backend: Backend) -> Result<Snapshot> {
        let path = path.as_ref();
        match backend {
            Backend::Pure => {
                let bytes = std::fs::read(path).map_err(|e| io_error(path, e))?;
                if Format::detect(&bytes) != Format::Hdf5 {
                    return Err(SnapshotError::NotHdf5 { path: path.to_owned() });
                }
                parse_hdf5(bytes, path)
            }
            Backend::LibHdf5 => {
                // The C library reads the file itself: look at its start only (user blocks up
                // to 32 KiB).
                let mut start = Vec::new();
                std::fs::File::open(path)
                    .and_then(|f| f.take(1 << 16).read_to_end(&mut start))
                    .map_err(|e| io_error(path, e))?;
                if Format::detect(&start) != Format::Hdf5 {
                    return Err(SnapshotError::NotHdf5 { path: path.to_owned() });
                }
                read_libhdf5(path)
            }
        }
    }

    /// Reads a CSV snapshot (see [`csv`]).
    pub fn read_csv(path: impl AsRef<Path>) -> Result<Snapshot> {
        let path = path.as_ref();
        let bytes = std::fs::read(path).map_err(|e| io_error(path, e))?;
        parse_csv(&bytes, path)
    }

    /// Parses a snapshot from the bytes of a file, HDF5 (with the pure-Rust backend) or CSV, as
    /// [`Snapshot::read`] does; errors name the file `<bytes>`. Any input gives a snapshot or an
    /// error, never a panic: this is the fuzzing entry point.
    pub fn from_bytes(bytes: &[u8]) -> Result<Snapshot> {
        let path = Path::new(BYTES);
        match Format::detect(bytes) {
            Format::Hdf5 => parse_hdf5(bytes.to_vec(), path),
            Format::Csv => guarded(path, || parse_csv(bytes, path)),
        }
    }

    /// Writes the snapshot as CSV if `path` ends in `.csv` or `.txt`, else as HDF5 with the
    /// default backend and options (f64 fields, no compression).
    pub fn write(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        match Format::from_extension(path) {
            Format::Csv => self.write_csv(path),
            Format::Hdf5 => self.write_hdf5(path, &WriteOptions::default()),
        }
    }

    /// Writes an HDF5 snapshot with the default backend.
    pub fn write_hdf5(&self, path: impl AsRef<Path>, options: &WriteOptions) -> Result<()> {
        self.write_hdf5_with(path, Backend::default(), options)
    }

    /// Writes an HDF5 snapshot with the given backend, atomically (temporary file, then rename).
    /// The snapshot is validated first: a NaN, or a value too large for an f32 field, is an
    /// error rather than a file that no reader accepts.
    pub fn write_hdf5_with(&self, path: impl AsRef<Path>, backend: Backend, options: &WriteOptions) -> Result<()> {
        let path = path.as_ref();
        self.checked_for_writing(path, options)?;
        let plan = layout::plan(self, options);
        match backend {
            Backend::Pure => {
                let bytes = hdf5_pure::to_bytes(&plan).map_err(|message| SnapshotError::Hdf5 {
                    path: path.to_owned(),
                    object: "/".into(),
                    message,
                })?;
                atomic::write_bytes(path, &bytes)
            }
            Backend::LibHdf5 => write_libhdf5(&plan, path),
        }
    }

    /// The bytes of the HDF5 file [`Snapshot::write_hdf5`] would write (pure-Rust backend).
    pub fn to_hdf5_bytes(&self, options: &WriteOptions) -> Result<Vec<u8>> {
        let path = Path::new(BYTES);
        self.checked_for_writing(path, options)?;
        hdf5_pure::to_bytes(&layout::plan(self, options)).map_err(|message| SnapshotError::Hdf5 {
            path: path.to_owned(),
            object: "/".into(),
            message,
        })
    }

    /// [`Snapshot::validate`], and for an f32 write, that the values fit in an f32.
    fn checked_for_writing(&self, path: &Path, options: &WriteOptions) -> Result<()> {
        self.validate_at(path)?;
        if options.precision == Precision::F32 {
            checks::fits_f32(self, path)?;
        }
        Ok(())
    }

    /// Writes a CSV snapshot atomically.
    pub fn write_csv(&self, path: impl AsRef<Path>) -> Result<()> {
        let path = path.as_ref();
        let text = csv::render(self, path)?;
        atomic::write_bytes(path, text.as_bytes())
    }

    /// The CSV text [`Snapshot::write_csv`] would write.
    pub fn to_csv_string(&self) -> Result<String> {
        csv::render(self, Path::new(BYTES))
    }
}

#[cfg(feature = "libhdf5")]
fn read_libhdf5(path: &Path) -> Result<Snapshot> {
    let source = super::libhdf5::LibSource::open(path).map_err(|message| SnapshotError::Hdf5 {
        path: path.to_owned(),
        object: "/".into(),
        message,
    })?;
    assemble::assemble(&source as &dyn Hdf5Source, path)
}

#[cfg(not(feature = "libhdf5"))]
fn read_libhdf5(path: &Path) -> Result<Snapshot> {
    Err(SnapshotError::BackendUnavailable { path: path.to_owned(), backend: Backend::LibHdf5.name() })
}

#[cfg(feature = "libhdf5")]
fn write_libhdf5(plan: &layout::FilePlan, path: &Path) -> Result<()> {
    atomic::write_with(path, |tmp| {
        super::libhdf5::write(plan, tmp).map_err(|message| SnapshotError::Hdf5 {
            path: path.to_owned(),
            object: "/".into(),
            message,
        })
    })
}

#[cfg(not(feature = "libhdf5"))]
fn write_libhdf5(_plan: &layout::FilePlan, path: &Path) -> Result<()> {
    Err(SnapshotError::BackendUnavailable { path: path.to_owned(), backend: Backend::LibHdf5.name() })
}

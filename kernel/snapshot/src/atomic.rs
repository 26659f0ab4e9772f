//! Writing a file so that it either appears whole or not at all: write a temporary file in the
//! same directory (so the rename stays on one file system), flush it to disk, rename it over the
//! target. A crash leaves at worst a stray `.NAME.PID-K.tmp` beside the target, never a
//! truncated snapshot under the target's name.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};

use super::{Result, SnapshotError};

static COUNTER: AtomicU64 = AtomicU64::new(0);

fn io_error(path: &Path, source: std::io::Error) -> SnapshotError {
    SnapshotError::Io { path: path.to_owned(), source }
}

/// A fresh temporary name beside `path`.
fn temporary(path: &Path) -> Result<PathBuf> {
    let name = path.file_name().ok_or_else(|| {
        io_error(path, std::io::Error::new(std::io::ErrorKind::InvalidInput, "the path has no file name"))
    })?;
    let k = COUNTER.fetch_add(1, Ordering::Relaxed);
    let tmp = format!(".{}.{}-{k}.tmp", name.to_string_lossy(), std::process::id());
    Ok(path.with_file_name(tmp))
}

/// Lets `write` create the temporary file at the path it is given, then moves it to `path`.
/// The temporary file is removed if anything fails.
pub(crate) fn write_with(path: &Path, write: impl FnOnce(&Path) -> Result<()>) -> Result<()> {
    let tmp = temporary(path)?;
    let outcome = write(&tmp).and_then(|()| {
        fs::File::open(&tmp).and_then(|f| f.sync_all()).map_err(|e| io_error(&tmp, e))?;
        fs::rename(&tmp, path).map_err(|e| io_error(path, e))
    });
    if outcome.is_err() {
        let _ = fs::remove_file(&tmp);
    } else if let Some(dir) = path.parent().filter(|d| !d.as_os_str().is_empty()) {
        // Make the rename itself durable; not every platform can open a directory.
        let _ = fs::File::open(dir).and_then(|d| d.sync_all());
    }
    outcome
}

/// Writes `bytes` to `path` atomically.
pub(crate) fn write_bytes(path: &Path, bytes: &[u8]) -> Result<()> {
    write_with(path, |tmp| {
        let mut file = fs::File::create_new(tmp).map_err(|e| io_error(tmp, e))?;
        file.write_all(bytes).map_err(|e| io_error(tmp, e))
    })
}

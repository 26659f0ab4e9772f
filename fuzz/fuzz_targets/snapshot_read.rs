//! Arbitrary bytes into the snapshot readers (HDF5 with the pure-Rust backend, CSV):
//! `Snapshot::from_bytes` gives a snapshot or an error, never a panic or an abort. The first
//! byte chooses the reader: odd bytes are prefixed with the HDF5 signature so that the HDF5
//! parser sees most inputs, even ones go to whichever reader the content selects.
#![no_main]

use gdisph_snapshot::{Format, Snapshot};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Some((&selector, rest)) = data.split_first() else { return };
    if selector & 1 == 1 {
        let mut bytes = Format::HDF5_SIGNATURE.to_vec();
        bytes.extend_from_slice(rest);
        let _ = Snapshot::from_bytes(&bytes);
    } else {
        let _ = Snapshot::from_bytes(rest);
    }
});

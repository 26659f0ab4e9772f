//! Each HDF5 backend reads what the other wrote (needs `--features libhdf5`).
#![cfg(feature = "libhdf5")]

mod snapshot_support;

use gdisph_snapshot::{Backend, Field, Precision, Snapshot, WriteOptions};
use snapshot_support::{assert_identical, fixture, hdf5_file, ic_datasets, ic_header, sample, scratch};

const OPTIONS: [WriteOptions; 3] = [
    WriteOptions { precision: Precision::F64, deflate: None },
    WriteOptions { precision: Precision::F32, deflate: None },
    WriteOptions { precision: Precision::F64, deflate: Some(5) },
];

#[test]
fn each_backend_reads_what_the_other_wrote() {
    let dir = scratch("cross");
    for dim in 1..=3 {
        let mut s = sample(dim, 1000);
        if dim == 2 {
            s.pressures = None;
            s.absent.insert(Field::Densities);
            s.densities = vec![0.0; s.len()];
        }
        for (k, options) in OPTIONS.iter().enumerate() {
            let written: Vec<Snapshot> = Backend::ALL
                .iter()
                .map(|&writer| {
                    let path = dir.join(format!("{}-{dim}-{k}.hdf5", writer.name()));
                    s.write_hdf5_with(&path, writer, options).unwrap();
                    let by_pure = Snapshot::read_hdf5_with(&path, Backend::Pure).unwrap();
                    let by_lib = Snapshot::read_hdf5_with(&path, Backend::LibHdf5).unwrap();
                    assert_identical(&by_pure, &by_lib);
                    by_pure
                })
                .collect();
            assert_identical(&written[0], &written[1]);
            if options.precision == Precision::F64 {
                assert_identical(&s, &written[0]);
            }
        }
    }
}

#[test]
fn libhdf5_reads_the_swift_fixture_as_hdf5_pure_does() {
    let a = Snapshot::read_hdf5_with(fixture(), Backend::Pure).unwrap();
    let b = Snapshot::read_hdf5_with(fixture(), Backend::LibHdf5).unwrap();
    assert_identical(&a, &b);
    assert_eq!(b.len(), 900);
}

#[test]
fn libhdf5_reads_swift_initial_conditions_and_reports_missing_datasets() {
    let dir = scratch("lib-ics");
    let path = dir.join("ics.hdf5");
    std::fs::write(&path, hdf5_file(ic_header(30), ic_datasets(30), |_| {})).unwrap();
    let a = Snapshot::read_hdf5_with(&path, Backend::Pure).unwrap();
    let b = Snapshot::read_hdf5_with(&path, Backend::LibHdf5).unwrap();
    assert_identical(&a, &b);
    let mut datasets = ic_datasets(30);
    datasets.retain(|d| d.name != "SmoothingLength");
    std::fs::write(&path, hdf5_file(ic_header(30), datasets, |_| {})).unwrap();
    let e = Snapshot::read_hdf5_with(&path, Backend::LibHdf5).unwrap_err().to_string();
    assert!(e.contains("PartType0/SmoothingLengths") && e.contains("ics.hdf5"), "{e}");
    // Truncated: an error, not a crash.
    let bytes = sample(1, 100).to_hdf5_bytes(&WriteOptions::default()).unwrap();
    std::fs::write(&path, &bytes[..bytes.len() / 2]).unwrap();
    let e = Snapshot::read_hdf5_with(&path, Backend::LibHdf5).unwrap_err().to_string();
    assert!(e.contains("ics.hdf5"), "{e}");
}

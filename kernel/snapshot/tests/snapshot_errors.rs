//! Bad files give the right error variant, and a message naming the file and the dataset (HDF5)
//! or the line and column (CSV).

mod snapshot_support;

use std::path::{Path, PathBuf};

use gdisph_snapshot::{Snapshot, SnapshotError};
use hdf5_pure::AttrValue;
use snapshot_support::{Ds, DsData, hdf5_file, ic_datasets, ic_header, sample, scratch};

/// Writes `bytes` to `dir/name` and reads it back with [`Snapshot::read`].
fn read_written(dir: &Path, name: &str, bytes: &[u8]) -> (PathBuf, SnapshotError) {
    let path = dir.join(name);
    std::fs::write(&path, bytes).unwrap();
    let e = Snapshot::read(&path).expect_err("the file must be rejected");
    (path, e)
}

fn message_names(e: &SnapshotError, parts: &[&str]) {
    let m = e.to_string();
    for p in parts {
        assert!(m.contains(p), "{m:?} should name {p:?}");
    }
}

#[test]
fn a_missing_dataset_is_named_with_both_of_its_spellings() {
    let dir = scratch("missing");
    let mut datasets = ic_datasets(10);
    datasets.retain(|d| d.name != "InternalEnergy");
    let (path, e) = read_written(&dir, "ics.hdf5", &hdf5_file(ic_header(10), datasets, |_| {}));
    assert!(matches!(&e, SnapshotError::MissingDataset { dataset, .. } if dataset.contains("InternalEnergies")));
    message_names(&e, &[path.to_str().unwrap(), "PartType0/InternalEnergies", "PartType0/InternalEnergy"]);
    // No coordinates at all.
    let mut datasets = ic_datasets(10);
    datasets.retain(|d| d.name != "Coordinates");
    let (_, e) = read_written(&dir, "nocoords.hdf5", &hdf5_file(ic_header(10), datasets, |_| {}));
    assert!(matches!(&e, SnapshotError::MissingDataset { dataset, .. } if dataset == "PartType0/Coordinates"));
}

#[test]
fn a_nan_inside_a_dataset_names_the_dataset_and_the_particle() {
    let dir = scratch("nan");
    let mut datasets = ic_datasets(50);
    for d in &mut datasets {
        if let ("SmoothingLength", DsData::F32(v)) = (d.name, &mut d.data) {
            v[17] = f32::NAN;
        }
    }
    let (path, e) = read_written(&dir, "nan.hdf5", &hdf5_file(ic_header(50), datasets, |_| {}));
    assert!(
        matches!(&e, SnapshotError::NonFinite { index: 17, dataset, .. } if dataset == "PartType0/SmoothingLength")
    );
    message_names(&e, &[path.to_str().unwrap(), "PartType0/SmoothingLength", "17"]);
    // In a compressed N × 3 dataset, the index is the particle's (row), not the value's.
    let mut datasets = ic_datasets(50);
    for d in &mut datasets {
        if let ("Velocities", DsData::F32(v)) = (d.name, &mut d.data) {
            v[3 * 20 + 2] = f32::INFINITY;
        }
    }
    let (_, e) = read_written(&dir, "inf.hdf5", &hdf5_file(ic_header(50), datasets, |_| {}));
    assert!(matches!(&e, SnapshotError::NonFinite { index: 20, dataset, .. } if dataset == "PartType0/Velocities"));
}

#[test]
fn wrong_shapes_and_lengths_are_shape_errors() {
    let dir = scratch("shape");
    let n = 12;
    let mut datasets = ic_datasets(n);
    datasets[0] =
        Ds { name: "Coordinates", shape: vec![n as u64, 4], data: DsData::F64(vec![0.0; 4 * n]), gzip: false };
    let (path, e) = read_written(&dir, "wide.hdf5", &hdf5_file(ic_header(n), datasets, |_| {}));
    assert!(matches!(&e, SnapshotError::Shape { found, .. } if found == &[n as u64, 4]));
    message_names(&e, &[path.to_str().unwrap(), "PartType0/Coordinates"]);

    let mut datasets = ic_datasets(n);
    for d in &mut datasets {
        if d.name == "Mass" {
            *d = Ds { name: "Mass", shape: vec![n as u64 - 1], data: DsData::F32(vec![1.0; n - 1]), gzip: false };
        }
    }
    let (_, e) = read_written(&dir, "short.hdf5", &hdf5_file(ic_header(n), datasets, |_| {}));
    assert!(matches!(&e, SnapshotError::Shape { dataset, .. } if dataset == "PartType0/Mass"));

    // The header's particle count disagrees with the datasets.
    let (_, e) = read_written(&dir, "count.hdf5", &hdf5_file(ic_header(n + 1), ic_datasets(n), |_| {}));
    assert!(matches!(&e, SnapshotError::Shape { dataset, .. } if dataset == "PartType0/Coordinates"));
}

#[test]
fn bad_header_attributes_are_named() {
    let dir = scratch("header");
    let with = |name: &'static str, value: Option<AttrValue>| {
        let mut h = ic_header(4);
        h.retain(|(k, _)| *k != name);
        if let Some(v) = value {
            h.push((name, v));
        }
        hdf5_file(h, ic_datasets(4), |_| {})
    };
    let (_, e) = read_written(&dir, "notime.hdf5", &with("Time", None));
    assert!(matches!(&e, SnapshotError::MissingAttribute { attribute, .. } if attribute == "Header/Time"));
    let (_, e) = read_written(&dir, "dim.hdf5", &with("Dimension", Some(AttrValue::I32(5))));
    assert!(matches!(&e, SnapshotError::BadAttribute { attribute, .. } if attribute == "Header/Dimension"));
    let (_, e) = read_written(&dir, "strtime.hdf5", &with("Time", Some(AttrValue::String("soon".into()))));
    assert!(matches!(&e, SnapshotError::BadAttribute { attribute, .. } if attribute == "Header/Time"));
    let (_, e) = read_written(&dir, "nantime.hdf5", &with("Time", Some(AttrValue::F64(f64::NAN))));
    assert!(matches!(&e, SnapshotError::NonFinite { dataset, .. } if dataset == "Header/Time"));
    let (_, e) = read_written(&dir, "files.hdf5", &with("NumFilesPerSnapshot", Some(AttrValue::I32Array(vec![4]))));
    assert!(matches!(&e, SnapshotError::Unsupported { .. }), "{e}");
    // No Header at all.
    let mut b = hdf5_pure::FileBuilder::new();
    b.create_dataset("x").with_f64_data(&[1.0]);
    let (_, e) = read_written(&dir, "noheader.hdf5", &b.finish().unwrap());
    assert!(matches!(&e, SnapshotError::MissingGroup { group, .. } if group == "Header"));
}

#[test]
fn truncated_hdf5_files_are_errors_naming_the_file() {
    let dir = scratch("truncated");
    let bytes = sample(3, 300).to_hdf5_bytes(&Default::default()).unwrap();
    // (Not the last bytes: they may be the unused end of a global heap, which no reader needs.)
    for (k, len) in [8, 100, bytes.len() / 3, bytes.len() / 2, bytes.len() * 3 / 4].into_iter().enumerate() {
        let (path, e) = read_written(&dir, &format!("cut{k}.hdf5"), &bytes[..len]);
        assert!(matches!(e, SnapshotError::Hdf5 { .. } | SnapshotError::Panic { .. }), "{e:?}");
        message_names(&e, &[path.to_str().unwrap()]);
    }
    let fixture = std::fs::read(snapshot_support::fixture()).unwrap();
    let (path, e) = read_written(&dir, "swift.hdf5", &fixture[..fixture.len() * 3 / 4]);
    message_names(&e, &[path.to_str().unwrap()]);
}

#[test]
fn a_text_file_with_garbage_is_a_csv_error_and_not_hdf5() {
    let dir = scratch("garbage");
    let (path, e) = read_written(&dir, "garbage.txt", b"hello, world\nthis is not a snapshot\n");
    assert!(matches!(e, SnapshotError::Csv { line: 1, .. }), "{e:?}");
    message_names(&e, &[path.to_str().unwrap(), "x"]);
    let e = Snapshot::read_hdf5(&path).unwrap_err();
    assert!(matches!(e, SnapshotError::NotHdf5 { .. }), "{e:?}");
    message_names(&e, &[path.to_str().unwrap(), "not an HDF5 file"]);
    let (_, e) = read_written(&dir, "binary.bin", &[0xff, 0xfe, b'\n', 0x00, 0x80]);
    assert!(matches!(e, SnapshotError::Csv { line: 1, .. }), "{e:?}");
    let e = Snapshot::read(dir.join("does-not-exist.h5")).unwrap_err();
    assert!(matches!(e, SnapshotError::Io { .. }), "{e:?}");
    message_names(&e, &["does-not-exist.h5"]);
}

#[test]
fn csv_errors_name_the_line_and_the_column() {
    let dir = scratch("csv");
    let cases: [(&str, usize, Option<&str>); 7] = [
        ("# time = 1\nx,rho\n0.1,1\n0.2,oops\n", 4, Some("rho")),
        ("x,rho\n0.1,1\n0.2\n", 3, None),
        ("x,rho,x\n", 1, Some("x")),
        ("rho,u\n1,2\n", 1, Some("x")),
        ("x,id\n0.5,-3\n", 2, Some("id")),
        ("x,h\n0.5,NaN\n", 2, Some("h")),
        ("# time = later\nx\n1\n", 1, None),
    ];
    for (k, (text, line, column)) in cases.into_iter().enumerate() {
        let (path, e) = read_written(&dir, &format!("bad{k}.csv"), text.as_bytes());
        match &e {
            SnapshotError::Csv { line: l, column: c, .. } => {
                assert_eq!((*l, c.as_deref()), (line, column), "{text:?}: {e}");
            }
            other => panic!("{text:?}: expected a CSV error, got {other:?}"),
        }
        message_names(&e, &[&format!("{}:{line}", path.display())]);
    }
    // A well-formed CSV whose header values are invalid fails validation.
    let (_, e) = read_written(&dir, "dim.csv", b"# dimension = 4\nx\n1\n");
    assert!(matches!(e, SnapshotError::BadAttribute { .. }), "{e:?}");
}

#[test]
fn validate_names_the_dataset_and_the_index() {
    let mut s = sample(2, 20);
    s.validate().unwrap();
    s.internal_energies[11] = f64::NAN;
    let e = s.validate().unwrap_err();
    assert!(
        matches!(&e, SnapshotError::NonFinite { index: 11, dataset, .. } if dataset == "PartType0/InternalEnergies")
    );
    message_names(&e, &["<memory>", "PartType0/InternalEnergies", "11"]);
    let mut s = sample(2, 20);
    s.positions[4][1] = f64::NEG_INFINITY;
    assert!(matches!(s.validate(), Err(SnapshotError::NonFinite { index: 4, .. })));
    let mut s = sample(2, 20);
    s.ids.pop();
    assert!(matches!(s.validate(), Err(SnapshotError::Shape { dataset, .. }) if dataset == "PartType0/ParticleIDs"));
    let mut s = sample(2, 20);
    s.dimension = 0;
    assert!(matches!(s.validate(), Err(SnapshotError::BadAttribute { .. })));
}

#[test]
fn values_too_large_for_f32_fields_are_refused_before_writing() {
    use gdisph_snapshot::{Precision, WriteOptions};
    let mut s = sample(1, 10);
    s.pressures.as_mut().unwrap()[6] = 1e39;
    let f32_options = WriteOptions { precision: Precision::F32, deflate: None };
    let e = s.to_hdf5_bytes(&f32_options).unwrap_err();
    assert!(matches!(e, SnapshotError::Unsupported { .. }), "{e:?}");
    message_names(&e, &["PartType0/Pressures", "particle 6", "f64"]);
    // In f64 the same snapshot is fine.
    assert!(s.to_hdf5_bytes(&WriteOptions::default()).is_ok());
}

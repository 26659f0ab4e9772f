//! Write → read round trips: HDF5 (f64 bit-for-bit, f32 rounded, compressed) and CSV.

mod snapshot_support;

use gdisph_snapshot::{Field, Format, Precision, Snapshot, WriteOptions};
use snapshot_support::{assert_bits, assert_identical, f32_rounded, sample, scratch};

#[test]
fn hdf5_f64_round_trip_is_bit_for_bit_in_every_dimension() {
    let dir = scratch("hdf5_f64");
    for dim in 1..=3 {
        let s = sample(dim, 257);
        let path = dir.join(format!("s{dim}.h5"));
        s.write(&path).unwrap();
        assert_eq!(Format::detect(&std::fs::read(&path).unwrap()), Format::Hdf5);
        let back = Snapshot::read(&path).unwrap();
        assert_identical(&s, &back);
        assert_eq!(back, s);
    }
}

#[test]
fn hdf5_f32_fields_read_back_as_the_f32_rounded_input() {
    let s = sample(2, 100);
    let options = WriteOptions { precision: Precision::F32, deflate: None };
    let back = Snapshot::from_bytes(&s.to_hdf5_bytes(&options).unwrap()).unwrap();
    // Coordinates stay f64, as in SWIFT.
    snapshot_support::assert_bits3("positions", &s.positions, &back.positions);
    let rounded = |v: &[f64]| v.iter().copied().map(f32_rounded).collect::<Vec<_>>();
    let rounded3 = |v: &[[f64; 3]]| v.iter().flatten().copied().map(f32_rounded).collect::<Vec<_>>();
    let flat = |v: &[[f64; 3]]| v.iter().flatten().copied().collect::<Vec<_>>();
    assert_bits("velocities", &rounded3(&s.velocities), &flat(&back.velocities));
    assert_bits("masses", &rounded(&s.masses), &back.masses);
    assert_bits("densities", &rounded(&s.densities), &back.densities);
    assert_bits("internal_energies", &rounded(&s.internal_energies), &back.internal_energies);
    assert_bits("pressures", &rounded(s.pressures.as_ref().unwrap()), back.pressures.as_ref().unwrap());
    assert_bits(
        "scheme_densities",
        &rounded(s.scheme_densities.as_ref().unwrap()),
        back.scheme_densities.as_ref().unwrap(),
    );
    assert_bits("smoothing_lengths", &rounded(&s.smoothing_lengths), &back.smoothing_lengths);
    assert_eq!(back.ids, s.ids);
    assert_eq!(back.metadata, s.metadata);
    assert_eq!(back.kernel_gamma, s.kernel_gamma);
}

#[test]
fn hdf5_compressed_round_trip_spans_several_chunks() {
    // 70 000 rows: two chunks of 65 536 rows, the second partial.
    let s = sample(3, 70_000);
    let options = WriteOptions { precision: Precision::F64, deflate: Some(4) };
    let compressed = s.to_hdf5_bytes(&options).unwrap();
    let plain = s.to_hdf5_bytes(&WriteOptions::default()).unwrap();
    assert!(compressed.len() < plain.len(), "{} vs {}", compressed.len(), plain.len());
    assert_identical(&s, &Snapshot::from_bytes(&compressed).unwrap());
}

#[test]
fn absent_densities_and_missing_pressures_stay_absent() {
    let mut s = sample(1, 10);
    s.pressures = None;
    s.absent.insert(Field::Densities);
    s.densities = vec![0.0; 10];
    let back = Snapshot::from_bytes(&s.to_hdf5_bytes(&WriteOptions::default()).unwrap()).unwrap();
    assert_eq!(back.pressures, None);
    assert!(back.absent.contains(&Field::Densities));
    assert_identical(&s, &back);
}

#[test]
fn empty_snapshots_round_trip() {
    let s = Snapshot::new(3, 1.5, [1.0; 3]);
    for options in [WriteOptions::default(), WriteOptions { precision: Precision::F32, deflate: Some(6) }] {
        let back = Snapshot::from_bytes(&s.to_hdf5_bytes(&options).unwrap()).unwrap();
        assert!(back.is_empty());
        assert_eq!(back.time, 1.5);
    }
    let back = Snapshot::from_bytes(s.to_csv_string().unwrap().as_bytes()).unwrap();
    assert!(back.is_empty());
    assert_eq!(back.dimension, 3);
}

#[test]
fn csv_round_trip_keeps_values_header_and_metadata() {
    let dir = scratch("csv");
    for dim in 1..=3 {
        let s = sample(dim, 50);
        let path = dir.join(format!("s{dim}.csv"));
        s.write(&path).unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        let header = text.lines().find(|l| !l.starts_with('#')).unwrap();
        let expected = match dim {
            1 => "x,vx,rho,u,p,rho_scheme,h,m,id",
            2 => "x,y,vx,vy,rho,u,p,rho_scheme,h,m,id",
            _ => "x,y,z,vx,vy,vz,rho,u,p,rho_scheme,h,m,id",
        };
        assert_eq!(header, expected);
        assert!(text.contains("# dimension = "), "{text}");
        let back = Snapshot::read(&path).unwrap();
        assert_identical(&s, &back);
    }
}

#[test]
fn csv_with_a_subset_of_columns_in_any_order_fills_defaults() {
    let text = "# free text comment\n# time = 0.5\n\nrho, x ,id,whatever\n1.0,0.25,7,abc\n0.5,0.75,3,def\n";
    let s = Snapshot::from_bytes(text.as_bytes()).unwrap();
    assert_eq!(s.len(), 2);
    assert_eq!(s.time, 0.5);
    assert_eq!(s.dimension, 1);
    assert_eq!(s.box_size, [0.0; 3]);
    assert_eq!(s.positions, vec![[0.25, 0.0, 0.0], [0.75, 0.0, 0.0]]);
    assert_eq!(s.densities, vec![1.0, 0.5]);
    assert_eq!(s.ids, vec![7, 3]);
    assert_eq!(s.pressures, None);
    let absent: Vec<Field> = s.absent.iter().copied().collect();
    assert_eq!(absent, [Field::Velocities, Field::Masses, Field::InternalEnergies, Field::SmoothingLengths]);
    // Written back, the absent columns stay out.
    let again = s.to_csv_string().unwrap();
    assert!(again.lines().any(|l| l == "x,rho,id"), "{again}");
    assert_identical(&s, &Snapshot::from_bytes(again.as_bytes()).unwrap());
    // Without ids, 1..=N.
    let s = Snapshot::from_bytes(b"x,y\n0,1\n2,3\n4,5\n").unwrap();
    assert_eq!((s.dimension, s.ids.clone()), (2, vec![1, 2, 3]));
    assert!(s.absent.contains(&Field::Ids));
}

#[test]
fn csv_metadata_values_keep_their_types() {
    let text = "# gamma = 1.4\n# n = 12\n# two = 2.0\n# name = sod\n# quoted = \"12\"\n# box_size = 3\nx\n1\n";
    let s = Snapshot::from_bytes(text.as_bytes()).unwrap();
    use gdisph_snapshot::MetaValue::*;
    assert_eq!(s.metadata["gamma"], F64(1.4));
    assert_eq!(s.metadata["n"], I64(12));
    assert_eq!(s.metadata["two"], F64(2.0));
    assert_eq!(s.metadata["name"], Str("sod".into()));
    assert_eq!(s.metadata["quoted"], Str("12".into()));
    assert_eq!(s.box_size, [3.0; 3]);
}

#[test]
fn csv_rejects_metadata_keys_it_cannot_write() {
    let mut s = sample(1, 3);
    s.metadata.insert("time".into(), 1.0.into());
    let e = s.to_csv_string().unwrap_err().to_string();
    assert!(e.contains("\"time\"") && e.contains("reserved"), "{e}");
}

#[test]
fn sort_by_id_reorders_every_column_together() {
    let mut s = sample(3, 40);
    let before = s.clone();
    s.sort_by_id();
    assert!(s.ids.windows(2).all(|w| w[0] <= w[1]));
    for (k, &id) in s.ids.iter().enumerate() {
        let i = before.ids.iter().position(|&j| j == id).unwrap();
        assert_eq!(s.positions[k], before.positions[i]);
        assert_eq!(s.velocities[k], before.velocities[i]);
        assert_eq!(s.densities[k], before.densities[i]);
        assert_eq!(s.pressures.as_ref().unwrap()[k], before.pressures.as_ref().unwrap()[i]);
        assert_eq!(s.smoothing_lengths[k], before.smoothing_lengths[i]);
    }
}

#[test]
fn writes_replace_the_target_whole_and_leave_no_temporary_files() {
    let dir = scratch("atomic");
    let path = dir.join("snap.hdf5");
    sample(1, 1000).write(&path).unwrap();
    let small = sample(1, 5);
    small.write(&path).unwrap();
    assert_eq!(Snapshot::read(&path).unwrap().len(), 5);
    small.write(dir.join("snap.csv")).unwrap();
    let names: Vec<String> =
        std::fs::read_dir(&dir).unwrap().map(|e| e.unwrap().file_name().to_string_lossy().into_owned()).collect();
    let mut sorted = names.clone();
    sorted.sort();
    assert_eq!(sorted, ["snap.csv", "snap.hdf5"], "{names:?}");
    // A write that fails validation leaves the old file in place and nothing else.
    let mut bad = sample(1, 5);
    bad.densities[2] = f64::NAN;
    assert!(bad.write(&path).is_err());
    assert_eq!(Snapshot::read(&path).unwrap().len(), 5);
    assert_eq!(std::fs::read_dir(&dir).unwrap().count(), 2);
    // A directory that does not exist is an I/O error naming the file.
    let missing = dir.join("no/such/dir/snap.h5");
    let e = small.write(&missing).unwrap_err().to_string();
    assert!(e.contains("no/such/dir"), "{e}");
}

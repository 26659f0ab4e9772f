//! Reading SWIFT's and GADGET's files: the real SWIFT fixture, and SWIFT/GADGET-layout files
//! written here.

mod snapshot_support;

use gdisph_snapshot::{Backend, Field, Format, MetaValue, Snapshot};
use hdf5_pure::AttrValue;
use snapshot_support::{fixture, hdf5_file, ic_datasets, ic_header};

#[test]
fn the_swift_fixture_is_read_with_its_header_and_particles() {
    let s = Snapshot::read(fixture()).unwrap();
    assert_eq!(Format::detect(&std::fs::read(fixture()).unwrap()), Format::Hdf5);
    assert_eq!(s.len(), 900);
    assert_eq!(s.time, 0.2);
    assert_eq!(s.dimension, 1);
    assert_eq!(s.box_size, [2.0; 3]);
    // An f32 attribute: 1.732051 to f32 precision.
    let gamma = s.kernel_gamma.unwrap();
    assert!((gamma - 1.732_051).abs() < 1e-6, "{gamma}");
    assert!(s.absent.is_empty());
    // File (cell) order: the first particle is id 105, with the f32 density SWIFT stored.
    assert_eq!(s.ids[0], 105);
    assert_eq!(s.densities[0], f64::from(0.599_883_14_f32));
    let (lo, hi) = s.densities.iter().fold((f64::MAX, f64::MIN), |(a, b), &r| (a.min(r), b.max(r)));
    assert!((0.12..0.13).contains(&lo) && (1.0..1.05).contains(&hi), "density range [{lo}, {hi}]");
    let mut ids = s.ids.clone();
    ids.sort_unstable();
    assert_eq!(ids, (1..=900).collect::<Vec<u64>>());
    // 1D: zero y and z; equal masses; positive h, u and P inside the box.
    assert!(s.positions.iter().all(|r| r[1] == 0.0 && r[2] == 0.0 && (0.0..=2.0).contains(&r[0])));
    assert!(s.velocities.iter().all(|v| v[1] == 0.0 && v[2] == 0.0));
    assert!(s.masses.iter().all(|&m| m == f64::from(0.001_25_f32)));
    assert!(s.smoothing_lengths.iter().all(|&h| h > 0.0));
    assert!(s.internal_energies.iter().all(|&u| u > 0.0));
    let p = s.pressures.as_ref().unwrap();
    assert!(p.iter().all(|&p| p > 0.05 && p < 1.1), "pressures");
    // SWIFT's run-time parameters arrive as string metadata.
    assert_eq!(s.metadata.get("InitialConditions:file_name"), Some(&MetaValue::Str("./sodShock.hdf5".into())));
    // The default HDF5 reader gives the same snapshot.
    assert_eq!(Snapshot::read_hdf5(fixture()).unwrap(), s);
}

#[test]
fn the_fixture_sorted_by_id_runs_left_to_right_in_each_state() {
    let mut s = Snapshot::read(fixture()).unwrap();
    s.sort_by_id();
    assert_eq!(s.ids, (1..=900).collect::<Vec<u64>>());
    // Far from the interfaces (x = 0 ≡ 2 and x = 1) the states are the initial ones.
    for (r, rho) in s.positions.iter().zip(&s.densities) {
        if (0.4..0.6).contains(&r[0]) {
            assert!((rho - 1.0).abs() < 0.02, "left state at x = {}: {rho}", r[0]);
        }
    }
}

#[test]
fn a_swift_initial_conditions_file_with_singular_names_and_f32_fields_is_read() {
    let n = 200;
    let bytes = hdf5_file(ic_header(n), ic_datasets(n), |_| {});
    let s = Snapshot::from_bytes(&bytes).unwrap();
    assert_eq!((s.len(), s.dimension, s.time, s.box_size), (n, 1, 0.0, [2.0, 1.0, 1.0]));
    assert_eq!(s.ids, (1..=n as u64).collect::<Vec<_>>());
    assert!(s.masses.iter().all(|&m| m == f64::from(0.001_25_f32)));
    assert_eq!(s.smoothing_lengths[7], f64::from(0.003_f32 + 7.0 * 1e-6_f32));
    assert_eq!(s.internal_energies[0], 1.5);
    assert_eq!(s.internal_energies[n - 1], f64::from(1.2_f32));
    assert_eq!(s.positions[3], [3.5 * 2.0 / n as f64, 0.0, 0.0]);
    // ICs have no densities or pressures, and no HydroScheme group.
    assert_eq!(s.pressures, None);
    assert!(s.absent.contains(&Field::Densities) && s.densities.iter().all(|&r| r == 0.0));
    assert_eq!(s.kernel_gamma, None);
}

#[test]
fn a_gadget_style_file_takes_its_masses_from_the_mass_table_and_is_3d() {
    let n = 8;
    let header = vec![
        ("BoxSize", AttrValue::F64(10.0)),
        ("Time", AttrValue::F64Array(vec![1.25])),
        ("NumPart_ThisFile", AttrValue::U32Array(vec![n as u32, 0, 0, 0, 0, 0])),
        ("MassTable", AttrValue::F64Array(vec![0.5, 0.0, 0.0, 0.0, 0.0, 0.0])),
    ];
    let mut datasets = ic_datasets(n);
    datasets.retain(|d| d.name != "Mass");
    let s = Snapshot::from_bytes(&hdf5_file(header, datasets, |_| {})).unwrap();
    assert_eq!((s.dimension, s.time, s.box_size), (3, 1.25, [10.0; 3]));
    assert_eq!(s.masses, vec![0.5; n]);
}

#[test]
fn plural_names_with_densities_pressures_and_kernel_gamma_in_f32() {
    let n = 16;
    let mut datasets = ic_datasets(n);
    for d in &mut datasets {
        d.name = match d.name {
            "Mass" => "Masses",
            "SmoothingLength" => "SmoothingLengths",
            "InternalEnergy" => "InternalEnergies",
            other => other,
        };
    }
    let column = |x: f32| snapshot_support::DsData::F32(vec![x; n]);
    datasets.push(snapshot_support::Ds { name: "Densities", shape: vec![n as u64], data: column(0.125), gzip: true });
    datasets.push(snapshot_support::Ds { name: "Pressures", shape: vec![n as u64], data: column(0.1), gzip: false });
    let bytes = hdf5_file(ic_header(n), datasets, |b| {
        let mut g = b.create_group("HydroScheme");
        g.set_attr("Kernel gamma", AttrValue::F32Array(vec![1.825_742]));
        b.add_group(g.finish());
    });
    let s = Snapshot::from_bytes(&bytes).unwrap();
    assert_eq!(s.densities, vec![0.125; n]);
    assert_eq!(s.pressures, Some(vec![f64::from(0.1_f32); n]));
    assert_eq!(s.kernel_gamma, Some(f64::from(1.825_742_f32)));
    assert!(s.absent.is_empty());
}

#[test]
fn the_libhdf5_backend_is_unavailable_without_its_feature() {
    if Backend::LibHdf5.is_available() {
        return;
    }
    let e = Snapshot::read_hdf5_with(fixture(), Backend::LibHdf5).unwrap_err().to_string();
    assert!(e.contains("--features libhdf5") && e.contains("sod1d"), "{e}");
}

//! Shared helpers of the snapshot tests.
#![allow(dead_code)]

use std::path::PathBuf;

use gdisph_snapshot::{MetaValue, Snapshot};

/// A fresh, empty directory for one test under cargo's per-target temporary directory.
pub fn scratch(test: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("snapshot").join(test);
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("create the scratch directory");
    dir
}

/// The SWIFT fixture.
pub fn fixture() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("tests/data/sod1d_sphenix_cubic-spline.hdf5")
}

/// A snapshot with `n` particles in `dim` dimensions whose values use all 52 mantissa bits
/// (so that a lossy f64 path shows up), unused coordinates zero, ids shuffled.
pub fn sample(dim: usize, n: usize) -> Snapshot {
    let mut s = Snapshot::new(dim, 0.2 + 1.0 / 3.0, [2.0, 1.0 / 7.0, 3.5]);
    s.kernel_gamma = Some(1.732_050_807_568_877_2);
    s.metadata.insert("scheme".into(), MetaValue::from("gdisph"));
    s.metadata.insert("kernel".into(), "wendland-c2".into());
    s.metadata.insert("gamma".into(), MetaValue::F64(1.4));
    s.metadata.insert("n".into(), MetaValue::I64(-42));
    s.metadata.insert("note".into(), "a \"quoted\" line\nand a second, with = and #".into());
    for i in 0..n {
        let x = (i as f64 + 0.5) / n as f64 * 2.0 + 1e-17 * i as f64;
        let mut r = [0.0; 3];
        let mut v = [0.0; 3];
        for d in 0..dim {
            r[d] = x / (d as f64 + 1.0) + 1.0 / 3.0;
            v[d] = (x * 7.1 + d as f64).sin() * 1e-3;
        }
        s.positions.push(r);
        s.velocities.push(v);
        s.masses.push(0.001_25 * (1.0 + 1e-9 * i as f64));
        s.densities.push(1.0 / (1.0 + x * x) + 0.125);
        s.internal_energies.push(2.5 + x.sqrt());
        s.smoothing_lengths.push(0.031_234_567_890_123 + 1e-7 * i as f64);
        s.ids.push(((i * 7919) % n.max(1)) as u64 + 1);
    }
    s.pressures = Some(s.densities.iter().zip(&s.internal_energies).map(|(r, u)| 0.4 * r * u).collect());
    s.scheme_densities = Some(s.densities.iter().map(|r| 1.5 * r).collect());
    s
}

/// `x` as seen through an f32 field.
pub fn f32_rounded(x: f64) -> f64 {
    f64::from(x as f32)
}

/// Asserts bit-for-bit equality of two f64 columns.
pub fn assert_bits(name: &str, a: &[f64], b: &[f64]) {
    assert_eq!(a.len(), b.len(), "{name}: lengths");
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        assert_eq!(x.to_bits(), y.to_bits(), "{name}[{i}]: {x} vs {y}");
    }
}

/// Asserts bit-for-bit equality of two N × 3 columns.
pub fn assert_bits3(name: &str, a: &[[f64; 3]], b: &[[f64; 3]]) {
    let flat = |v: &[[f64; 3]]| v.iter().flatten().copied().collect::<Vec<_>>();
    assert_bits(name, &flat(a), &flat(b));
}

/// Asserts that every column and header value of `b` is bit-for-bit that of `a`.
pub fn assert_identical(a: &Snapshot, b: &Snapshot) {
    assert_eq!(a.time.to_bits(), b.time.to_bits(), "time");
    assert_eq!(a.dimension, b.dimension, "dimension");
    assert_bits("box_size", &a.box_size, &b.box_size);
    assert_eq!(a.kernel_gamma.map(f64::to_bits), b.kernel_gamma.map(f64::to_bits), "kernel_gamma");
    assert_eq!(a.metadata, b.metadata, "metadata");
    assert_bits3("positions", &a.positions, &b.positions);
    assert_bits3("velocities", &a.velocities, &b.velocities);
    assert_bits("masses", &a.masses, &b.masses);
    assert_bits("densities", &a.densities, &b.densities);
    assert_bits("internal_energies", &a.internal_energies, &b.internal_energies);
    assert_eq!(a.scheme_densities.is_some(), b.scheme_densities.is_some(), "scheme densities present");
    if let (Some(p), Some(q)) = (&a.scheme_densities, &b.scheme_densities) {
        assert_bits("scheme_densities", p, q);
    }
    assert_eq!(a.pressures.is_some(), b.pressures.is_some(), "pressures present");
    if let (Some(p), Some(q)) = (&a.pressures, &b.pressures) {
        assert_bits("pressures", p, q);
    }
    assert_bits("smoothing_lengths", &a.smoothing_lengths, &b.smoothing_lengths);
    assert_eq!(a.ids, b.ids, "ids");
    assert_eq!(a.absent, b.absent, "absent");
}

/// Values of a dataset in a hand-made HDF5 file.
pub enum DsData {
    F64(Vec<f64>),
    F32(Vec<f32>),
    U64(Vec<u64>),
}

/// A dataset of `PartType0` in a hand-made HDF5 file.
pub struct Ds {
    pub name: &'static str,
    pub shape: Vec<u64>,
    pub data: DsData,
    /// Chunked, shuffled and gzip-compressed.
    pub gzip: bool,
}

/// The `Header` of a SWIFT initial-condition file, as SWIFT's Python IC scripts write it:
/// scalars where SWIFT's snapshots have 1-entry arrays, 7-entry particle counts.
pub fn ic_header(n: usize) -> Vec<(&'static str, hdf5_pure::AttrValue)> {
    use hdf5_pure::AttrValue;
    vec![
        ("BoxSize", AttrValue::F64Array(vec![2.0, 1.0, 1.0])),
        ("Time", AttrValue::F64(0.0)),
        ("Dimension", AttrValue::I32(1)),
        ("NumPart_ThisFile", AttrValue::I64Array(vec![n as i64, 0, 0, 0, 0, 0, 0])),
        ("NumPart_Total", AttrValue::U32Array(vec![n as u32, 0, 0, 0, 0, 0, 0])),
        ("NumPart_Total_HighWord", AttrValue::U32Array(vec![0; 7])),
        ("MassTable", AttrValue::F64Array(vec![0.0; 7])),
        ("Flag_Entropy_ICs", AttrValue::I32Array(vec![0; 7])),
        ("NumFilesPerSnapshot", AttrValue::I32(1)),
    ]
}

/// The `PartType0` datasets of a SWIFT initial-condition file for a 1D tube of `n` particles:
/// singular names, f32 fields of shape N × 1 (as SWIFT's `makeIC.py` scripts create them), f64
/// coordinates, velocities and ids compressed.
pub fn ic_datasets(n: usize) -> Vec<Ds> {
    let x: Vec<f64> = (0..n).flat_map(|i| [(i as f64 + 0.5) * 2.0 / n as f64, 0.0, 0.0]).collect();
    let column = |f: &dyn Fn(usize) -> f32| (0..n).map(f).collect::<Vec<f32>>();
    let n1 = vec![n as u64, 1];
    vec![
        Ds { name: "Coordinates", shape: vec![n as u64, 3], data: DsData::F64(x), gzip: false },
        Ds { name: "Velocities", shape: vec![n as u64, 3], data: DsData::F32(vec![0.0; 3 * n]), gzip: true },
        Ds { name: "Mass", shape: n1.clone(), data: DsData::F32(column(&|_| 0.001_25)), gzip: false },
        Ds {
            name: "SmoothingLength",
            shape: n1.clone(),
            data: DsData::F32(column(&|i| 0.003 + i as f32 * 1e-6)),
            gzip: false,
        },
        Ds {
            name: "InternalEnergy",
            shape: n1.clone(),
            data: DsData::F32(column(&|i| if i < n / 2 { 1.5 } else { 1.2 })),
            gzip: true,
        },
        Ds { name: "ParticleIDs", shape: n1, data: DsData::U64((1..=n as u64).collect()), gzip: true },
    ]
}

/// An HDF5 file with `header` as the `Header` attributes and `datasets` in `PartType0`; `extra`
/// may add more groups.
pub fn hdf5_file(
    header: Vec<(&'static str, hdf5_pure::AttrValue)>,
    datasets: Vec<Ds>,
    extra: impl FnOnce(&mut hdf5_pure::FileBuilder),
) -> Vec<u8> {
    let mut b = hdf5_pure::FileBuilder::new();
    let mut h = b.create_group("Header");
    for (k, v) in header {
        h.set_attr(k, v);
    }
    b.add_group(h.finish());
    let mut g = b.create_group("PartType0");
    for d in datasets {
        let ds = g.create_dataset(d.name);
        match &d.data {
            DsData::F64(v) => ds.with_f64_data(v),
            DsData::F32(v) => ds.with_f32_data(v),
            DsData::U64(v) => ds.with_u64_data(v),
        };
        ds.with_shape(&d.shape);
        if d.gzip {
            let mut chunk = d.shape.clone();
            chunk[0] = chunk[0].clamp(1, 64);
            ds.with_chunks(&chunk).with_shuffle().with_deflate(4);
        }
    }
    b.add_group(g.finish());
    extra(&mut b);
    b.finish().expect("the test file serialises")
}

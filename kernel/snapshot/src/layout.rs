//! The SWIFT/GADGET layout, shared by the backends: the names, what to write ([`plan`]) and the
//! interface through which [`assemble`](super::assemble::assemble) reads a file. The backends
//! only move bytes.

use super::{Field, MetaValue, Precision, Snapshot, WriteOptions};

/// Group names.
pub(crate) const HEADER: &str = "Header";
pub(crate) const PARTICLES: &str = "PartType0";
pub(crate) const PARAMETERS: &str = "Parameters";
pub(crate) const HYDRO: &str = "HydroScheme";
pub(crate) const KERNEL_GAMMA: &str = "Kernel gamma";

/// An attribute value to write.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum AttrData {
    F64s(Vec<f64>),
    I32s(Vec<i32>),
    I64s(Vec<i64>),
    U32s(Vec<u32>),
    F64(f64),
    I64(i64),
    Str(String),
}

/// An attribute value read: numbers widened, strings of any HDF5 flavour.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum AttrRead {
    Floats(Vec<f64>),
    Ints(Vec<i64>),
    Str(String),
    /// Anything else (compound, string array, reference …), by type name.
    Other(String),
}

/// A dataset's values to write, row-major.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Data {
    F64(Vec<f64>),
    F32(Vec<f32>),
    U64(Vec<u64>),
}

/// One dataset to write.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct DatasetPlan {
    pub name: &'static str,
    pub shape: Vec<u64>,
    pub data: Data,
}

/// One group to write, with its attributes and datasets.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct GroupPlan {
    pub name: &'static str,
    pub attrs: Vec<(String, AttrData)>,
    pub datasets: Vec<DatasetPlan>,
}

/// A whole file to write.
#[derive(Clone, Debug, PartialEq)]
pub(crate) struct FilePlan {
    pub groups: Vec<GroupPlan>,
    pub deflate: Option<u8>,
}

/// How a backend exposes a file to [`assemble`](super::assemble::assemble). Errors are the
/// library's messages.
pub(crate) trait Hdf5Source {
    /// Whether the group exists.
    fn has_group(&self, group: &str) -> std::result::Result<bool, String>;
    /// One attribute of a group, `None` if it does not exist.
    fn attr(&self, group: &str, name: &str) -> std::result::Result<Option<AttrRead>, String>;
    /// Every attribute of a group.
    fn attrs(&self, group: &str) -> std::result::Result<Vec<(String, AttrRead)>, String>;
    /// A dataset's shape, `None` if it does not exist.
    fn shape(&self, dataset: &str) -> std::result::Result<Option<Vec<u64>>, String>;
    /// A dataset's values converted to f64, row-major.
    fn read_f64(&self, dataset: &str) -> std::result::Result<Vec<f64>, String>;
    /// A dataset's values converted to u64.
    fn read_u64(&self, dataset: &str) -> std::result::Result<Vec<u64>, String>;
}

/// What to write for `snapshot` (which must have passed [`Snapshot::validate`]).
pub(crate) fn plan(snapshot: &Snapshot, options: &WriteOptions) -> FilePlan {
    let n = snapshot.len();
    let mut counts = [0i64; 7];
    counts[0] = n as i64;
    let (low, high) = ((n as u64 & 0xffff_ffff) as u32, (n as u64 >> 32) as u32);
    let header = GroupPlan {
        name: HEADER,
        attrs: vec![
            ("BoxSize".into(), AttrData::F64s(snapshot.box_size.to_vec())),
            ("Time".into(), AttrData::F64s(vec![snapshot.time])),
            ("Dimension".into(), AttrData::I32s(vec![snapshot.dimension as i32])),
            ("NumPart_ThisFile".into(), AttrData::I64s(counts.to_vec())),
            ("NumPart_Total".into(), AttrData::U32s(vec![low, 0, 0, 0, 0, 0, 0])),
            ("NumPart_Total_HighWord".into(), AttrData::U32s(vec![high, 0, 0, 0, 0, 0, 0])),
            ("MassTable".into(), AttrData::F64s(vec![0.0; 7])),
            ("NumFilesPerSnapshot".into(), AttrData::I32s(vec![1])),
        ],
        datasets: Vec::new(),
    };
    let parameters = GroupPlan {
        name: PARAMETERS,
        attrs: snapshot
            .metadata
            .iter()
            .map(|(k, v)| {
                let a = match v {
                    MetaValue::Str(s) => AttrData::Str(s.clone()),
                    MetaValue::F64(x) => AttrData::F64(*x),
                    MetaValue::I64(i) => AttrData::I64(*i),
                };
                (k.clone(), a)
            })
            .collect(),
        datasets: Vec::new(),
    };
    let float = |values: Vec<f64>| match options.precision {
        Precision::F64 => Data::F64(values),
        Precision::F32 => Data::F32(values.into_iter().map(|x| x as f32).collect()),
    };
    let rows = |v: &[[f64; 3]]| v.iter().flatten().copied().collect::<Vec<f64>>();
    let vector = vec![n as u64, 3];
    let scalar = vec![n as u64];
    let mut datasets = vec![
        DatasetPlan { name: "Coordinates", shape: vector.clone(), data: Data::F64(rows(&snapshot.positions)) },
        DatasetPlan { name: "Velocities", shape: vector, data: float(rows(&snapshot.velocities)) },
        DatasetPlan { name: "Masses", shape: scalar.clone(), data: float(snapshot.masses.clone()) },
    ];
    if !snapshot.absent.contains(&Field::Densities) {
        datasets.push(DatasetPlan {
            name: "Densities",
            shape: scalar.clone(),
            data: float(snapshot.densities.clone()),
        });
    }
    datasets.push(DatasetPlan {
        name: "InternalEnergies",
        shape: scalar.clone(),
        data: float(snapshot.internal_energies.clone()),
    });
    if let Some(p) = &snapshot.pressures {
        datasets.push(DatasetPlan { name: "Pressures", shape: scalar.clone(), data: float(p.clone()) });
    }
    if let Some(d) = &snapshot.scheme_densities {
        datasets.push(DatasetPlan { name: "SchemeDensities", shape: scalar.clone(), data: float(d.clone()) });
    }
    datasets.push(DatasetPlan {
        name: "SmoothingLengths",
        shape: scalar.clone(),
        data: float(snapshot.smoothing_lengths.clone()),
    });
    datasets.push(DatasetPlan { name: "ParticleIDs", shape: scalar, data: Data::U64(snapshot.ids.clone()) });
    let particles = GroupPlan { name: PARTICLES, attrs: Vec::new(), datasets };
    let mut groups = vec![header, parameters];
    if let Some(g) = snapshot.kernel_gamma {
        groups.push(GroupPlan {
            name: HYDRO,
            attrs: vec![(KERNEL_GAMMA.into(), AttrData::F64s(vec![g]))],
            datasets: vec![],
        });
    }
    groups.push(particles);
    FilePlan { groups, deflate: options.deflate }
}

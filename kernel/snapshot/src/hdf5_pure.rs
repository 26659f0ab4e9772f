//! The default backend: the pure-Rust `hdf5-pure` crate.

use hdf5_pure::{AttrValue, Dataset, File, FileBuilder, FormatError};

use super::layout::{AttrData, AttrRead, Data, FilePlan, Hdf5Source};
use super::pure_filters;

type Res<T> = std::result::Result<T, String>;

/// The rows per chunk of a compressed dataset (SWIFT uses 2^16 too).
pub(crate) const CHUNK_ROWS: u64 = 1 << 16;

/// Serialises `plan` into the bytes of an HDF5 file.
pub(crate) fn to_bytes(plan: &FilePlan) -> Res<Vec<u8>> {
    let mut builder = FileBuilder::new();
    for group in &plan.groups {
        let mut g = builder.create_group(group.name);
        for (name, value) in &group.attrs {
            g.set_attr(name, attr_value(value));
        }
        for d in &group.datasets {
            let ds = g.create_dataset(d.name);
            match &d.data {
                Data::F64(v) => ds.with_f64_data(v),
                Data::F32(v) => ds.with_f32_data(v),
                Data::U64(v) => ds.with_u64_data(v),
            };
            ds.with_shape(&d.shape);
            if let (Some(level), Some(&rows)) = (plan.deflate, d.shape.first())
                && rows > 0
            {
                let mut chunk = d.shape.clone();
                chunk[0] = rows.min(CHUNK_ROWS);
                ds.with_chunks(&chunk).with_shuffle().with_deflate(u32::from(level.min(9)));
            }
        }
        builder.add_group(g.finish());
    }
    builder.finish().map_err(|e| e.to_string())
}

fn attr_value(value: &AttrData) -> AttrValue {
    match value {
        AttrData::F64s(v) => AttrValue::F64Array(v.clone()),
        AttrData::I32s(v) => AttrValue::I32Array(v.clone()),
        AttrData::I64s(v) => AttrValue::I64Array(v.clone()),
        AttrData::U32s(v) => AttrValue::U32Array(v.clone()),
        AttrData::F64(x) => AttrValue::F64(*x),
        AttrData::I64(i) => AttrValue::I64(*i),
        AttrData::Str(s) => AttrValue::String(s.clone()),
    }
}

/// A file parsed by `hdf5-pure`, seen through [`Hdf5Source`].
pub(crate) struct PureSource {
    file: File,
}

impl PureSource {
    /// Parses the bytes of an HDF5 file.
    pub(crate) fn from_bytes(bytes: Vec<u8>) -> Res<Self> {
        File::from_bytes(bytes).map(|file| PureSource { file }).map_err(|e| e.to_string())
    }

    fn dataset(&self, path: &str) -> Res<Dataset> {
        self.file.dataset(path).map_err(|e| e.to_string())
    }
}

fn not_found(e: &hdf5_pure::Error) -> bool {
    matches!(e, hdf5_pure::Error::Format(FormatError::PathNotFound(_)))
}

fn attr_read(value: &AttrValue) -> AttrRead {
    if let Some(s) = value.as_str() {
        return AttrRead::Str(s.to_owned());
    }
    if let Some(v) = value.to_f64s() {
        return AttrRead::Floats(v);
    }
    if let Some(v) = value.to_i64s() {
        return AttrRead::Ints(v);
    }
    if let Some(v) = value.to_u64s() {
        // Above i64::MAX: keep the magnitude as a float.
        return AttrRead::Floats(v.into_iter().map(|u| u as f64).collect());
    }
    AttrRead::Other(value.type_name().to_owned())
}

impl Hdf5Source for PureSource {
    fn has_group(&self, group: &str) -> Res<bool> {
        match self.file.group(group) {
            Ok(_) => Ok(true),
            Err(e) if not_found(&e) => Ok(false),
            Err(e) => Err(e.to_string()),
        }
    }

    fn attr(&self, group: &str, name: &str) -> Res<Option<AttrRead>> {
        let attrs = self.file.group(group).and_then(|g| g.attrs()).map_err(|e| e.to_string())?;
        Ok(attrs.get(name).map(attr_read))
    }

    fn attrs(&self, group: &str) -> Res<Vec<(String, AttrRead)>> {
        let attrs = self.file.group(group).and_then(|g| g.attrs()).map_err(|e| e.to_string())?;
        Ok(attrs.iter().map(|(k, v)| (k.clone(), attr_read(v))).collect())
    }

    fn shape(&self, dataset: &str) -> Res<Option<Vec<u64>>> {
        match self.file.dataset(dataset) {
            Ok(ds) => ds.shape().map(Some).map_err(|e| e.to_string()),
            Err(e) if not_found(&e) => Ok(None),
            Err(e) => Err(e.to_string()),
        }
    }

    fn read_f64(&self, dataset: &str) -> Res<Vec<f64>> {
        let ds = self.dataset(dataset)?;
        if pure_filters::needs_own_decoder(&ds) {
            return pure_filters::read_f64(&self.file, &ds);
        }
        ds.read_f64().map_err(|e| e.to_string())
    }

    fn read_u64(&self, dataset: &str) -> Res<Vec<u64>> {
        let ds = self.dataset(dataset)?;
        if pure_filters::needs_own_decoder(&ds) {
            return pure_filters::read_u64(&self.file, &ds);
        }
        ds.read_u64().map_err(|e| e.to_string())
    }
}

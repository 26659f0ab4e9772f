//! The `libhdf5` backend: the system HDF5 C library through `hdf5-metno`.
//!
//! String attributes are fixed-length UTF-8, as SWIFT and `hdf5-pure` write them (stored inside the
//! attribute, so no global heap that a truncated file could lose); strings are written and read
//! up to [`MAX_STRING`] bytes.

use std::path::Path;

use hdf5::types::{FixedAscii, FixedUnicode, TypeDescriptor, VarLenAscii, VarLenUnicode};
use hdf5::{Attribute, Group, H5Type, Location};
use hdf5_metno as hdf5;

use super::hdf5_pure::CHUNK_ROWS;
use super::layout::{AttrData, AttrRead, Data, DatasetPlan, FilePlan, Hdf5Source};

type Res<T> = std::result::Result<T, String>;

/// The longest string attribute written or read whole (longer ones are cut when read, and an
/// error when written).
const MAX_STRING: usize = 4096;

fn msg(e: hdf5::Error) -> String {
    e.to_string()
}

/// A file opened read-only with libhdf5.
pub(crate) struct LibSource {
    file: hdf5::File,
}

impl LibSource {
    pub(crate) fn open(path: &Path) -> Res<Self> {
        hdf5::File::open(path).map(|file| LibSource { file }).map_err(msg)
    }

    /// Whether `path` names an existing link, checking each component (as `H5Lexists` needs).
    fn exists(&self, path: &str) -> bool {
        let mut prefix = String::new();
        for part in path.split('/') {
            if !prefix.is_empty() {
                prefix.push('/');
            }
            prefix.push_str(part);
            if !self.file.link_exists(&prefix) {
                return false;
            }
        }
        true
    }

    fn group(&self, group: &str) -> Res<Group> {
        self.file.group(group).map_err(msg)
    }
}

fn read_attr(attr: &Attribute) -> Res<AttrRead> {
    let descriptor = attr.dtype().and_then(|t| t.to_descriptor()).map_err(msg)?;
    fn single<T: H5Type>(attr: &Attribute, text: impl Fn(&T) -> String) -> Res<AttrRead> {
        let values = attr.read_raw::<T>().map_err(msg)?;
        match &values[..] {
            [v] => Ok(AttrRead::Str(text(v))),
            _ => Ok(AttrRead::Other(format!("an array of {} strings", values.len()))),
        }
    }
    match descriptor {
        TypeDescriptor::Float(_) => attr.read_raw::<f64>().map(AttrRead::Floats).map_err(msg),
        TypeDescriptor::Integer(_) | TypeDescriptor::Unsigned(_) => {
            attr.read_raw::<i64>().map(AttrRead::Ints).map_err(msg)
        }
        TypeDescriptor::FixedAscii(_) => single::<FixedAscii<MAX_STRING>>(attr, |s| s.as_str().to_owned()),
        TypeDescriptor::FixedUnicode(_) => single::<FixedUnicode<MAX_STRING>>(attr, |s| s.as_str().to_owned()),
        TypeDescriptor::VarLenAscii => single::<VarLenAscii>(attr, |s| s.as_str().to_owned()),
        TypeDescriptor::VarLenUnicode => single::<VarLenUnicode>(attr, |s| s.as_str().to_owned()),
        other => Ok(AttrRead::Other(format!("{other:?}"))),
    }
}

impl Hdf5Source for LibSource {
    fn has_group(&self, group: &str) -> Res<bool> {
        Ok(self.exists(group) && self.file.group(group).is_ok())
    }

    fn attr(&self, group: &str, name: &str) -> Res<Option<AttrRead>> {
        let g = self.group(group)?;
        if !g.attr_names().map_err(msg)?.iter().any(|n| n == name) {
            return Ok(None);
        }
        read_attr(&g.attr(name).map_err(msg)?).map(Some)
    }

    fn attrs(&self, group: &str) -> Res<Vec<(String, AttrRead)>> {
        let g = self.group(group)?;
        let names = g.attr_names().map_err(msg)?;
        names.into_iter().map(|n| Ok((n.clone(), read_attr(&g.attr(&n).map_err(msg)?)?))).collect()
    }

    fn shape(&self, dataset: &str) -> Res<Option<Vec<u64>>> {
        if !self.exists(dataset) {
            return Ok(None);
        }
        let ds = self.file.dataset(dataset).map_err(msg)?;
        Ok(Some(ds.shape().into_iter().map(|d| d as u64).collect()))
    }

    fn read_f64(&self, dataset: &str) -> Res<Vec<f64>> {
        self.file.dataset(dataset).and_then(|d| d.read_raw::<f64>()).map_err(msg)
    }

    fn read_u64(&self, dataset: &str) -> Res<Vec<u64>> {
        self.file.dataset(dataset).and_then(|d| d.read_raw::<u64>()).map_err(msg)
    }
}

/// Writes `plan` to a new file at `path` (which must not exist) and closes it.
pub(crate) fn write(plan: &FilePlan, path: &Path) -> Res<()> {
    let file = hdf5::File::create_excl(path).map_err(msg)?;
    for group in &plan.groups {
        let g = file.create_group(group.name).map_err(msg)?;
        for (name, value) in &group.attrs {
            write_attr(&g, name, value).map_err(|e| format!("{}/{name}: {e}", group.name))?;
        }
        for d in &group.datasets {
            write_dataset(&g, d, plan.deflate).map_err(|e| format!("{}/{}: {e}", group.name, d.name))?;
        }
    }
    file.close().map_err(msg)
}

fn write_attr(loc: &Location, name: &str, value: &AttrData) -> Res<()> {
    fn array<T: H5Type>(loc: &Location, name: &str, v: &[T]) -> hdf5::Result<()> {
        loc.new_attr::<T>().shape(v.len()).create(name)?.write_raw(v)
    }
    fn scalar<T: H5Type>(loc: &Location, name: &str, v: &T) -> hdf5::Result<()> {
        loc.new_attr::<T>().create(name)?.write_scalar(v)
    }
    match value {
        AttrData::F64s(v) => array(loc, name, v),
        AttrData::I32s(v) => array(loc, name, v),
        AttrData::I64s(v) => array(loc, name, v),
        AttrData::U32s(v) => array(loc, name, v),
        AttrData::F64(x) => scalar(loc, name, x),
        AttrData::I64(i) => scalar(loc, name, i),
        AttrData::Str(s) => {
            // A fixed-length string of the string's own size, as SWIFT and hdf5-pure write them.
            let v: FixedUnicode<MAX_STRING> = s.parse().map_err(|e| format!("{e:?}"))?;
            let file_type = TypeDescriptor::FixedUnicode(s.len().max(1));
            loc.new_attr_builder().empty_as(&file_type).create(name).and_then(|a| a.write_scalar(&v))
        }
    }
    .map_err(msg)
}

fn write_dataset(g: &Group, d: &DatasetPlan, deflate: Option<u8>) -> hdf5::Result<()> {
    fn create<T: H5Type>(g: &Group, d: &DatasetPlan, deflate: Option<u8>, v: &[T]) -> hdf5::Result<()> {
        let shape: Vec<usize> = d.shape.iter().map(|&s| s as usize).collect();
        let mut builder = g.new_dataset::<T>().shape(shape.clone());
        if let Some(level) = deflate
            && shape.first().is_some_and(|&rows| rows > 0)
        {
            let mut chunk = shape;
            chunk[0] = chunk[0].min(CHUNK_ROWS as usize);
            builder = builder.chunk(chunk).shuffle().deflate(level.min(9));
        }
        builder.create(d.name)?.write_raw(v)
    }
    match &d.data {
        Data::F64(v) => create(g, d, deflate, v),
        Data::F32(v) => create(g, d, deflate, v),
        Data::U64(v) => create(g, d, deflate, v),
    }
}

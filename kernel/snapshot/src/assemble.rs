//! Making a [`Snapshot`] out of what an HDF5 file holds, whatever the backend: SWIFT's and
//! GADGET's conventions (array or scalar attributes, singular or plural names, optional fields).

use std::path::Path;

use super::checks::finite;
use super::layout::{AttrRead, HEADER, HYDRO, Hdf5Source, KERNEL_GAMMA, PARAMETERS, PARTICLES};
use super::{Field, MetaValue, Metadata, Result, Snapshot, SnapshotError};

/// Reads a snapshot out of `source` (the file `path`), following the SWIFT/GADGET conventions
/// described in the module documentation of [`snapshot`](super).
pub(crate) fn assemble(source: &dyn Hdf5Source, path: &Path) -> Result<Snapshot> {
    Reader { source, path }.snapshot()
}

struct Reader<'a> {
    source: &'a dyn Hdf5Source,
    path: &'a Path,
}

impl Reader<'_> {
    fn lib(&self, object: &str, message: String) -> SnapshotError {
        SnapshotError::Hdf5 { path: self.path.to_owned(), object: object.to_owned(), message }
    }

    fn bad(&self, attribute: &str, reason: String) -> SnapshotError {
        SnapshotError::BadAttribute { path: self.path.to_owned(), attribute: attribute.to_owned(), reason }
    }

    fn has_group(&self, group: &str) -> Result<bool> {
        self.source.has_group(group).map_err(|m| self.lib(group, m))
    }

    /// A numeric attribute as f64s; `None` if absent.
    fn numbers(&self, group: &str, name: &str) -> Result<Option<Vec<f64>>> {
        let full = format!("{group}/{name}");
        match self.source.attr(group, name).map_err(|m| self.lib(&full, m))? {
            None => Ok(None),
            Some(AttrRead::Floats(v)) => Ok(Some(v)),
            Some(AttrRead::Ints(v)) => Ok(Some(v.into_iter().map(|i| i as f64).collect())),
            Some(AttrRead::Str(s)) => Err(self.bad(&full, format!("expected a number, found the string {s:?}"))),
            Some(AttrRead::Other(t)) => Err(self.bad(&full, format!("expected a number, found {t}"))),
        }
    }

    /// The first entry of a numeric attribute (SWIFT's 1- and 7-entry arrays, or a scalar).
    fn first(&self, group: &str, name: &str) -> Result<Option<f64>> {
        match self.numbers(group, name)? {
            None => Ok(None),
            Some(v) => match v.first() {
                Some(&x) => Ok(Some(x)),
                None => Err(self.bad(&format!("{group}/{name}"), "empty array".into())),
            },
        }
    }

    fn required(&self, group: &str, name: &str) -> Result<f64> {
        self.first(group, name)?.ok_or_else(|| SnapshotError::MissingAttribute {
            path: self.path.to_owned(),
            attribute: format!("{group}/{name}"),
        })
    }

    /// A count-like attribute entry 0 as a usize.
    fn count(&self, group: &str, name: &str) -> Result<Option<usize>> {
        match self.first(group, name)? {
            None => Ok(None),
            Some(x) if x >= 0.0 && x.fract() == 0.0 && x < 2f64.powi(53) => Ok(Some(x as usize)),
            Some(x) => Err(self.bad(&format!("{group}/{name}"), format!("{x} is not a particle count"))),
        }
    }

    fn snapshot(&self) -> Result<Snapshot> {
        if !self.has_group(HEADER)? {
            return Err(SnapshotError::MissingGroup { path: self.path.to_owned(), group: HEADER.into() });
        }
        let time = self.required(HEADER, "Time")?;
        finite(self.path, "Header/Time", [time].into_iter())?;
        let box_size = match self.numbers(HEADER, "BoxSize")? {
            None => {
                return Err(SnapshotError::MissingAttribute {
                    path: self.path.to_owned(),
                    attribute: "Header/BoxSize".into(),
                });
            }
            Some(v) => match v[..] {
                [b] => [b, b, b],
                [a, b] => [a, b, 0.0],
                [a, b, c] => [a, b, c],
                _ => return Err(self.bad("Header/BoxSize", format!("expected 1 to 3 entries, found {}", v.len()))),
            },
        };
        let dimension = match self.count(HEADER, "Dimension")? {
            None => 3,
            Some(d @ 1..=3) => d,
            Some(d) => return Err(self.bad("Header/Dimension", format!("dimension {d} is not 1, 2 or 3"))),
        };
        if let Some(files) = self.count(HEADER, "NumFilesPerSnapshot")?
            && files > 1
        {
            return Err(SnapshotError::Unsupported {
                path: self.path.to_owned(),
                reason: format!("a snapshot split over {files} files (Header/NumFilesPerSnapshot); read one file each"),
            });
        }
        let n_header = self.count(HEADER, "NumPart_ThisFile")?;
        let mass_table = self.first(HEADER, "MassTable")?.unwrap_or(0.0);
        let kernel_gamma = if self.has_group(HYDRO)? { self.first(HYDRO, KERNEL_GAMMA)? } else { None };
        let metadata = self.metadata()?;

        let mut snapshot = Snapshot::new(dimension, time, box_size);
        snapshot.kernel_gamma = kernel_gamma;
        snapshot.metadata = metadata;
        if !self.has_group(PARTICLES)? {
            if n_header.unwrap_or(0) == 0 {
                snapshot.validate_at(self.path)?;
                return Ok(snapshot);
            }
            return Err(SnapshotError::MissingGroup { path: self.path.to_owned(), group: PARTICLES.into() });
        }
        let positions = self.vectors(Field::Positions, n_header)?;
        let n = positions.len();
        let count = Some(n);
        snapshot.positions = positions;
        snapshot.velocities = self.vectors(Field::Velocities, count)?;
        snapshot.masses = match self.scalars(Field::Masses, n)? {
            Some(m) => m,
            None if mass_table > 0.0 && mass_table.is_finite() => vec![mass_table; n],
            None => return Err(self.missing(Field::Masses)),
        };
        snapshot.densities = self.scalars(Field::Densities, n)?.unwrap_or_else(|| {
            snapshot.absent.insert(Field::Densities);
            vec![0.0; n]
        });
        snapshot.internal_energies =
            self.scalars(Field::InternalEnergies, n)?.ok_or_else(|| self.missing(Field::InternalEnergies))?;
        snapshot.pressures = self.scalars(Field::Pressures, n)?;
        snapshot.scheme_densities = self.scalars(Field::SchemeDensities, n)?;
        snapshot.smoothing_lengths =
            self.scalars(Field::SmoothingLengths, n)?.ok_or_else(|| self.missing(Field::SmoothingLengths))?;
        snapshot.ids = self.ids(n)?;
        snapshot.validate_at(self.path)?;
        Ok(snapshot)
    }

    /// The `Parameters` attributes that are strings or single numbers.
    fn metadata(&self) -> Result<Metadata> {
        let mut metadata = Metadata::new();
        if !self.has_group(PARAMETERS)? {
            return Ok(metadata);
        }
        for (name, value) in self.source.attrs(PARAMETERS).map_err(|m| self.lib(PARAMETERS, m))? {
            let value = match value {
                AttrRead::Str(s) => MetaValue::Str(s),
                AttrRead::Floats(v) if v.len() == 1 => MetaValue::F64(v[0]),
                AttrRead::Ints(v) if v.len() == 1 => MetaValue::I64(v[0]),
                _ => continue,
            };
            metadata.insert(name, value);
        }
        Ok(metadata)
    }

    fn missing(&self, field: Field) -> SnapshotError {
        let names: Vec<String> = field.hdf5_names().iter().map(|n| format!("{PARTICLES}/{n}")).collect();
        SnapshotError::MissingDataset { path: self.path.to_owned(), dataset: names.join(" or ") }
    }

    /// The first of the field's names that exists, with its shape.
    fn find(&self, field: Field) -> Result<Option<(String, Vec<u64>)>> {
        for name in field.hdf5_names() {
            let full = format!("{PARTICLES}/{name}");
            if let Some(shape) = self.source.shape(&full).map_err(|m| self.lib(&full, m))? {
                return Ok(Some((full, shape)));
            }
        }
        Ok(None)
    }

    fn shape_error(&self, dataset: &str, expected: String, found: &[u64]) -> SnapshotError {
        SnapshotError::Shape {
            path: self.path.to_owned(),
            dataset: dataset.to_owned(),
            expected,
            found: found.to_vec(),
        }
    }

    /// Reads a dataset's f64 values, checking that there are as many as the shape says and that
    /// every one is finite.
    fn values(&self, dataset: &str, shape: &[u64]) -> Result<Vec<f64>> {
        let values = self.source.read_f64(dataset).map_err(|m| self.lib(dataset, m))?;
        let expected = shape.iter().try_fold(1u64, |a, &b| a.checked_mul(b));
        if expected != Some(values.len() as u64) {
            return Err(self.lib(dataset, format!("{} values read for shape {shape:?}", values.len())));
        }
        Ok(values)
    }

    /// An N × 3 field (N × D and, in 1D, N accepted), checked against `n` particles if given.
    fn vectors(&self, field: Field, n: Option<usize>) -> Result<Vec<[f64; 3]>> {
        let Some((name, shape)) = self.find(field)? else { return Err(self.missing(field)) };
        let expected = || format!("[{}, 3]", n.map_or("N".to_string(), |n| n.to_string()));
        let width = match shape[..] {
            [_, k @ 1..=3] => k as usize,
            [_] => 1,
            _ => return Err(self.shape_error(&name, expected(), &shape)),
        };
        if n.is_some_and(|n| n as u64 != shape[0]) {
            return Err(self.shape_error(&name, expected(), &shape));
        }
        let values = self.values(&name, &shape)?;
        for (i, v) in values.iter().enumerate() {
            if !v.is_finite() {
                return Err(SnapshotError::NonFinite {
                    path: self.path.to_owned(),
                    dataset: name,
                    index: i / width,
                    value: *v,
                });
            }
        }
        let rows = values
            .chunks_exact(width)
            .map(|r| {
                let mut row = [0.0; 3];
                row[..width].copy_from_slice(r);
                row
            })
            .collect();
        Ok(rows)
    }

    /// An N (or N × 1) field; `None` if it is not in the file.
    fn scalars(&self, field: Field, n: usize) -> Result<Option<Vec<f64>>> {
        let Some((name, shape)) = self.find(field)? else { return Ok(None) };
        if !matches!(shape[..], [m] | [m, 1] if m == n as u64) {
            return Err(self.shape_error(&name, format!("[{n}] (as PartType0/Coordinates)"), &shape));
        }
        let values = self.values(&name, &shape)?;
        finite(self.path, &name, values.iter().copied())?;
        Ok(Some(values))
    }

    fn ids(&self, n: usize) -> Result<Vec<u64>> {
        let Some((name, shape)) = self.find(Field::Ids)? else { return Err(self.missing(Field::Ids)) };
        if !matches!(shape[..], [m] | [m, 1] if m == n as u64) {
            return Err(self.shape_error(&name, format!("[{n}] (as PartType0/Coordinates)"), &shape));
        }
        let ids = self.source.read_u64(&name).map_err(|m| self.lib(&name, m))?;
        if ids.len() != n {
            return Err(self.lib(&name, format!("{} values read for shape {shape:?}", ids.len())));
        }
        Ok(ids)
    }
}

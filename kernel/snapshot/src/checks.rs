//! Consistency checks and reordering of an in-memory snapshot.

use std::path::Path;

use super::{Field, Result, Snapshot, SnapshotError};

/// The label used in errors about a snapshot that is not tied to a file.
pub(crate) const MEMORY: &str = "<memory>";

impl Snapshot {
    /// Checks that the snapshot is well-formed: `dimension` in 1..=3, finite header values, every
    /// particle column as long as `positions`, and every value finite.
    ///
    /// Errors name the dataset as in the HDF5 layout (`PartType0/Densities`) and, for a NaN or an
    /// infinity, the particle index; the path is `<memory>`. Readers run the same check and name
    /// the file instead.
    pub fn validate(&self) -> Result<()> {
        self.validate_at(Path::new(MEMORY))
    }

    /// [`Snapshot::validate`], naming `path` in the errors.
    pub(crate) fn validate_at(&self, path: &Path) -> Result<()> {
        let bad = |attribute: &str, reason: String| SnapshotError::BadAttribute {
            path: path.to_owned(),
            attribute: attribute.to_owned(),
            reason,
        };
        if !(1..=3).contains(&self.dimension) {
            return Err(bad("Header/Dimension", format!("dimension {} is not 1, 2 or 3", self.dimension)));
        }
        finite(path, "Header/Time", [self.time].iter().copied())?;
        finite(path, "Header/BoxSize", self.box_size.iter().copied())?;
        if self.box_size.iter().any(|&b| b < 0.0) {
            return Err(bad("Header/BoxSize", format!("negative side length in {:?}", self.box_size)));
        }
        if let Some(g) = self.kernel_gamma
            && !(g.is_finite() && g > 0.0)
        {
            return Err(bad("HydroScheme/Kernel gamma", format!("{g} is not a positive finite number")));
        }
        let n = self.len();
        let columns: [(Field, Option<usize>); 8] = [
            (Field::Velocities, Some(self.velocities.len())),
            (Field::Masses, Some(self.masses.len())),
            (Field::Densities, Some(self.densities.len())),
            (Field::InternalEnergies, Some(self.internal_energies.len())),
            (Field::Pressures, self.pressures.as_ref().map(Vec::len)),
            (Field::SchemeDensities, self.scheme_densities.as_ref().map(Vec::len)),
            (Field::SmoothingLengths, Some(self.smoothing_lengths.len())),
            (Field::Ids, Some(self.ids.len())),
        ];
        for (field, len) in columns {
            if let Some(len) = len
                && len != n
            {
                return Err(SnapshotError::Shape {
                    path: path.to_owned(),
                    dataset: dataset_name(field),
                    expected: format!("{n} entries (the length of PartType0/Coordinates)"),
                    found: vec![len as u64],
                });
            }
        }
        finite3(path, Field::Positions, &self.positions)?;
        finite3(path, Field::Velocities, &self.velocities)?;
        finite(path, &dataset_name(Field::Masses), self.masses.iter().copied())?;
        finite(path, &dataset_name(Field::Densities), self.densities.iter().copied())?;
        finite(path, &dataset_name(Field::InternalEnergies), self.internal_energies.iter().copied())?;
        if let Some(p) = &self.pressures {
            finite(path, &dataset_name(Field::Pressures), p.iter().copied())?;
        }
        if let Some(d) = &self.scheme_densities {
            finite(path, &dataset_name(Field::SchemeDensities), d.iter().copied())?;
        }
        finite(path, &dataset_name(Field::SmoothingLengths), self.smoothing_lengths.iter().copied())?;
        Ok(())
    }

    /// Checks that the values are physical, naming the dataset and the particle index of the
    /// first one that is not: densities > 0, masses > 0, internal energies ≥ 0 and pressures
    /// ≥ 0 (fields the source did not have, see [`absent`](Self::absent), are not checked).
    /// [`Snapshot::validate`] (run by the readers) checks that they are finite.
    pub fn check_physical(&self, path: &Path) -> Result<()> {
        let columns: [(Field, Option<&[f64]>, bool); 4] = [
            (Field::Densities, Some(&self.densities), true),
            (Field::Masses, Some(&self.masses), true),
            (Field::InternalEnergies, Some(&self.internal_energies), false),
            (Field::Pressures, self.pressures.as_deref(), false),
        ];
        for (field, values, strict) in columns {
            let Some(values) = values else { continue };
            if self.absent.contains(&field) {
                continue;
            }
            finite(path, &dataset_name(field), values.iter().copied())?;
            if let Some((index, &value)) =
                values.iter().enumerate().find(|(_, v)| if strict { !(**v > 0.0) } else { !(**v >= 0.0) })
            {
                return Err(SnapshotError::Unphysical {
                    path: path.to_owned(),
                    dataset: dataset_name(field),
                    index,
                    value,
                    requirement: if strict { "must be positive" } else { "must not be negative" },
                });
            }
        }
        Ok(())
    }

    /// Checks that every coordinate lies in the periodic box [lo, lo + BoxSize) along each of the
    /// first [`dimension`](Self::dimension) axes whose `BoxSize` is known (not 0); `lo` is the
    /// box's lower corner (0 for SWIFT and GADGET files; our snapshots record it as the metadata
    /// `box_lo_x/y/z`). A round-off of 10⁻⁶ BoxSize beyond either end is accepted (single
    /// precision). The error names the first particle outside and the shift that would move
    /// the coordinates into the box.
    pub fn check_in_box(&self, path: &Path, lo: [f64; 3]) -> Result<()> {
        const AXES: [&str; 3] = ["x", "y", "z"];
        for k in 0..self.dimension.min(3) {
            let size = self.box_size[k];
            if !(size > 0.0) {
                continue;
            }
            let slack = 1e-6 * size;
            let outside = |x: f64| !(x >= lo[k] - slack && x < lo[k] + size + slack);
            if let Some(index) = self.positions.iter().position(|p| outside(p[k])) {
                let (min, max) = self
                    .positions
                    .iter()
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| (a.min(p[k]), b.max(p[k])));
                return Err(SnapshotError::OutsideBox {
                    path: path.to_owned(),
                    index,
                    axis: AXES[k],
                    value: self.positions[index][k],
                    lo: lo[k],
                    size,
                    min,
                    max,
                    shift: if min >= lo[k] - 0.5 * size - slack && max < lo[k] + 0.5 * size + slack {
                        0.5 * size
                    } else {
                        lo[k] - min
                    },
                });
            }
        }
        Ok(())
    }

    /// Wraps every coordinate into the periodic box [lo, lo + BoxSize) along each of the first
    /// [`dimension`](Self::dimension) axes whose `BoxSize` is known (not 0).
    pub fn wrap_into_box(&mut self, lo: [f64; 3]) {
        for k in 0..self.dimension.min(3) {
            let size = self.box_size[k];
            if size > 0.0 {
                for p in &mut self.positions {
                    p[k] = lo[k] + (p[k] - lo[k]).rem_euclid(size);
                }
            }
        }
    }

    /// Reorders every particle column by increasing id (a stable sort: equal ids keep their
    /// order). SWIFT writes particles in cell order; sorting two snapshots by id lines them up.
    pub fn sort_by_id(&mut self) {
        let mut order: Vec<usize> = (0..self.ids.len()).collect();
        order.sort_by_key(|&i| self.ids[i]);
        permute(&mut self.positions, &order);
        permute(&mut self.velocities, &order);
        permute(&mut self.masses, &order);
        permute(&mut self.densities, &order);
        permute(&mut self.internal_energies, &order);
        if let Some(p) = &mut self.pressures {
            permute(p, &order);
        }
        if let Some(d) = &mut self.scheme_densities {
            permute(d, &order);
        }
        permute(&mut self.smoothing_lengths, &order);
        permute(&mut self.ids, &order);
    }
}

/// `PartType0/<name>` for a field.
pub(crate) fn dataset_name(field: Field) -> String {
    format!("PartType0/{}", field.hdf5_name())
}

/// Applies `order` to a column, leaving a column of another length untouched (it is already
/// inconsistent, which [`Snapshot::validate`] reports).
fn permute<T: Copy>(column: &mut Vec<T>, order: &[usize]) {
    if column.len() == order.len() {
        *column = order.iter().map(|&i| column[i]).collect();
    }
}

/// The first non-finite value of `values`, as an error.
pub(crate) fn finite(path: &Path, dataset: &str, values: impl Iterator<Item = f64>) -> Result<()> {
    for (index, value) in values.enumerate() {
        if !value.is_finite() {
            return Err(SnapshotError::NonFinite { path: path.to_owned(), dataset: dataset.to_owned(), index, value });
        }
    }
    Ok(())
}

/// [`finite`] for an N × 3 column: the index is the particle's.
fn finite3(path: &Path, field: Field, values: &[[f64; 3]]) -> Result<()> {
    for (index, row) in values.iter().enumerate() {
        if let Some(&value) = row.iter().find(|v| !v.is_finite()) {
            return Err(SnapshotError::NonFinite { path: path.to_owned(), dataset: dataset_name(field), index, value });
        }
    }
    Ok(())
}

/// Checks that every value written as f32 (all fields but the coordinates) fits in an f32, so
/// that an [`Precision::F32`](super::Precision) write never stores an infinity.
pub(crate) fn fits_f32(snapshot: &Snapshot, path: &Path) -> Result<()> {
    let check = |field: Field, values: &mut dyn Iterator<Item = f64>, width: usize| match values
        .enumerate()
        .find(|(_, x)| (*x as f32).is_infinite())
    {
        None => Ok(()),
        Some((k, x)) => Err(SnapshotError::Unsupported {
            path: path.to_owned(),
            reason: format!(
                "{} of particle {} is {x}, too large for an f32 field: write it in f64",
                dataset_name(field),
                k / width
            ),
        }),
    };
    let pressures = snapshot.pressures.as_deref().unwrap_or_default();
    let scheme_densities = snapshot.scheme_densities.as_deref().unwrap_or_default();
    check(Field::Velocities, &mut snapshot.velocities.iter().flatten().copied(), 3)?;
    check(Field::Masses, &mut snapshot.masses.iter().copied(), 1)?;
    check(Field::Densities, &mut snapshot.densities.iter().copied(), 1)?;
    check(Field::InternalEnergies, &mut snapshot.internal_energies.iter().copied(), 1)?;
    check(Field::Pressures, &mut pressures.iter().copied(), 1)?;
    check(Field::SchemeDensities, &mut scheme_densities.iter().copied(), 1)?;
    check(Field::SmoothingLengths, &mut snapshot.smoothing_lengths.iter().copied(), 1)
}

//! Writing the CSV form (see [`super`]).

use std::fmt::Write;
use std::path::Path;

use super::{COLUMNS, RESERVED_KEYS};
use crate::{Field, MetaValue, Result, Snapshot, SnapshotError};

/// The CSV text of `snapshot`, which is validated first; errors name `path`.
pub(crate) fn render(snapshot: &Snapshot, path: &Path) -> Result<String> {
    snapshot.validate_at(path)?;
    let mut out = String::new();
    out.push_str("# gdisph snapshot\n");
    let _ = writeln!(out, "# time = {:?}", snapshot.time);
    let _ = writeln!(out, "# dimension = {}", snapshot.dimension);
    let [a, b, c] = snapshot.box_size;
    let _ = writeln!(out, "# box_size = {a:?},{b:?},{c:?}");
    if let Some(g) = snapshot.kernel_gamma {
        let _ = writeln!(out, "# kernel_gamma = {g:?}");
    }
    for (key, value) in &snapshot.metadata {
        check_key(key, path)?;
        let _ = writeln!(out, "# {key} = {}", meta(value));
    }
    let columns: Vec<&str> = COLUMNS.into_iter().filter(|c| written(snapshot, c)).collect();
    out.push_str(&columns.join(","));
    out.push('\n');
    for i in 0..snapshot.len() {
        for (k, column) in columns.iter().enumerate() {
            if k > 0 {
                out.push(',');
            }
            let _ = match cell(snapshot, column, i) {
                Cell::F(x) => write!(out, "{x:?}"),
                Cell::U(u) => write!(out, "{u}"),
            };
        }
        out.push('\n');
    }
    Ok(out)
}

fn check_key(key: &str, path: &Path) -> Result<()> {
    let reason = if RESERVED_KEYS.contains(&key) {
        "is reserved for a header value in CSV"
    } else if key.trim().is_empty() || key.trim() != key {
        "is empty or has surrounding blanks"
    } else if key.contains(['=', '#', '\n', '\r']) {
        "holds `=`, `#` or a line break"
    } else {
        return Ok(());
    };
    Err(SnapshotError::Unsupported { path: path.to_owned(), reason: format!("metadata key {key:?} {reason}") })
}

/// A metadata value as written after `key = `.
fn meta(value: &MetaValue) -> String {
    match value {
        MetaValue::F64(x) => format!("{x:?}"),
        MetaValue::I64(i) => i.to_string(),
        MetaValue::Str(s) => {
            let mut q = String::with_capacity(s.len() + 2);
            q.push('"');
            for ch in s.chars() {
                match ch {
                    '"' => q.push_str("\\\""),
                    '\\' => q.push_str("\\\\"),
                    '\n' => q.push_str("\\n"),
                    '\r' => q.push_str("\\r"),
                    '\t' => q.push_str("\\t"),
                    c => q.push(c),
                }
            }
            q.push('"');
            q
        }
    }
}

/// Whether a column is written for this snapshot.
fn written(s: &Snapshot, column: &str) -> bool {
    let has = |f: Field| !s.absent.contains(&f);
    match column {
        "x" => true,
        "y" => s.dimension >= 2,
        "z" => s.dimension >= 3,
        "vx" => has(Field::Velocities),
        "vy" => has(Field::Velocities) && s.dimension >= 2,
        "vz" => has(Field::Velocities) && s.dimension >= 3,
        "rho" => has(Field::Densities),
        "u" => has(Field::InternalEnergies),
        "p" => s.pressures.is_some(),
        "rho_scheme" => s.scheme_densities.is_some(),
        "h" => has(Field::SmoothingLengths),
        "m" => has(Field::Masses),
        "id" => has(Field::Ids),
        _ => false,
    }
}

enum Cell {
    F(f64),
    U(u64),
}

fn cell(s: &Snapshot, column: &str, i: usize) -> Cell {
    match column {
        "x" => Cell::F(s.positions[i][0]),
        "y" => Cell::F(s.positions[i][1]),
        "z" => Cell::F(s.positions[i][2]),
        "vx" => Cell::F(s.velocities[i][0]),
        "vy" => Cell::F(s.velocities[i][1]),
        "vz" => Cell::F(s.velocities[i][2]),
        "rho" => Cell::F(s.densities[i]),
        "u" => Cell::F(s.internal_energies[i]),
        "p" => Cell::F(s.pressures.as_ref().map_or(0.0, |p| p[i])),
        "rho_scheme" => Cell::F(s.scheme_densities.as_ref().map_or(0.0, |d| d[i])),
        "h" => Cell::F(s.smoothing_lengths[i]),
        "m" => Cell::F(s.masses[i]),
        _ => Cell::U(s.ids[i]),
    }
}

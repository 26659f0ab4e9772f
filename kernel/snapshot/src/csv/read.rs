//! Reading the CSV form (see [`super`]).

use std::path::Path;

use super::COLUMNS;
use crate::{Field, MetaValue, Metadata, Result, Snapshot, SnapshotError};

/// Header values and metadata collected from the comment lines.
#[derive(Default)]
struct Header {
    time: Option<f64>,
    dimension: Option<usize>,
    box_size: Option<[f64; 3]>,
    kernel_gamma: Option<f64>,
    metadata: Metadata,
}

/// Parses CSV text; errors name `path`.
pub(crate) fn parse(text: &str, path: &Path) -> Result<Snapshot> {
    let err = |line: usize, column: Option<&str>, message: String| SnapshotError::Csv {
        path: path.to_owned(),
        line,
        column: column.map(str::to_owned),
        message,
    };
    let mut header = Header::default();
    let mut names: Option<Vec<Option<usize>>> = None;
    let mut columns: [Vec<f64>; 12] = Default::default();
    let mut ids: Vec<u64> = Vec::new();
    for (k, raw) in text.lines().enumerate() {
        let line = k + 1;
        let trimmed = raw.trim();
        if trimmed.is_empty() {
            continue;
        }
        if let Some(comment) = trimmed.strip_prefix('#') {
            if names.is_none() {
                header_line(&mut header, comment).map_err(|m| err(line, None, m))?;
            }
            continue;
        }
        let cells: Vec<&str> = trimmed.split(',').map(str::trim).collect();
        let Some(slots) = &names else {
            names = Some(header_row(&cells).map_err(|(c, m)| err(line, c.as_deref(), m))?);
            continue;
        };
        if cells.len() != slots.len() {
            return Err(err(line, None, format!("{} cells for {} columns", cells.len(), slots.len())));
        }
        for (cell, slot) in cells.iter().zip(slots) {
            let Some(c) = *slot else { continue };
            let name = COLUMNS[c];
            if name == "id" {
                let id = cell.parse::<u64>().map_err(|e| err(line, Some(name), format!("{cell:?}: {e}")))?;
                ids.push(id);
            } else {
                let x = cell.parse::<f64>().map_err(|e| err(line, Some(name), format!("{cell:?}: {e}")))?;
                if !x.is_finite() {
                    return Err(err(line, Some(name), format!("non-finite value {cell}")));
                }
                columns[c].push(x);
            }
        }
    }
    let Some(slots) = names else {
        return Err(err(text.lines().count().max(1), None, "no header row (column names) found".into()));
    };
    let has = |name: &str| slots.iter().flatten().any(|&c| COLUMNS[c] == name);
    let dimension = header.dimension.unwrap_or(if has("z") || has("vz") {
        3
    } else if has("y") || has("vy") {
        2
    } else {
        1
    });
    let mut s = Snapshot::new(dimension, header.time.unwrap_or(0.0), header.box_size.unwrap_or([0.0; 3]));
    s.kernel_gamma = header.kernel_gamma;
    s.metadata = header.metadata;
    let n = columns[0].len();
    let mut absent = std::collections::BTreeSet::new();
    let mut take = |name: &str, field: Option<Field>| -> Vec<f64> {
        match COLUMNS.iter().position(|&x| x == name) {
            Some(c) if has(name) => std::mem::take(&mut columns[c]),
            _ => {
                absent.extend(field);
                vec![0.0; n]
            }
        }
    };
    let xyz = [take("x", None), take("y", None), take("z", None)];
    let v = [take("vx", None), take("vy", None), take("vz", None)];
    s.positions = (0..n).map(|i| [xyz[0][i], xyz[1][i], xyz[2][i]]).collect();
    s.velocities = (0..n).map(|i| [v[0][i], v[1][i], v[2][i]]).collect();
    s.densities = take("rho", Some(Field::Densities));
    s.internal_energies = take("u", Some(Field::InternalEnergies));
    s.pressures = has("p").then(|| take("p", None));
    s.scheme_densities = has("rho_scheme").then(|| take("rho_scheme", None));
    s.smoothing_lengths = take("h", Some(Field::SmoothingLengths));
    s.masses = take("m", Some(Field::Masses));
    if !(has("vx") || has("vy") || has("vz")) {
        absent.insert(Field::Velocities);
    }
    s.ids = if has("id") {
        ids
    } else {
        absent.insert(Field::Ids);
        (1..=n as u64).collect()
    };
    s.absent = absent;
    s.validate_at(path)?;
    Ok(s)
}

/// The column index in [`COLUMNS`] of each header cell (`None`: unknown, skipped).
fn header_row(cells: &[&str]) -> std::result::Result<Vec<Option<usize>>, (Option<String>, String)> {
    let mut slots = Vec::with_capacity(cells.len());
    for cell in cells {
        let slot = COLUMNS.iter().position(|c| c == cell);
        if slot.is_some() && slots.contains(&slot) {
            return Err((Some((*cell).to_owned()), "column named twice".into()));
        }
        slots.push(slot);
    }
    if !slots.contains(&Some(0)) {
        let found = cells.join(",");
        return Err((Some("x".into()), format!("the header row {found:?} has no `x` column")));
    }
    Ok(slots)
}

/// Interprets one comment line before the header row (without its `#`).
fn header_line(header: &mut Header, comment: &str) -> std::result::Result<(), String> {
    let Some((key, value)) = comment.split_once('=') else { return Ok(()) };
    let (key, value) = (key.trim(), value.trim());
    if key.is_empty() {
        return Ok(());
    }
    let number = |v: &str| v.parse::<f64>().map_err(|e| format!("`{key}`: {v:?}: {e}"));
    match key {
        "time" => header.time = Some(number(value)?),
        "kernel_gamma" => header.kernel_gamma = Some(number(value)?),
        "dimension" => {
            header.dimension = Some(value.parse::<usize>().map_err(|e| format!("`dimension`: {value:?}: {e}"))?)
        }
        "box_size" => {
            let v = value.split(',').map(|x| number(x.trim())).collect::<std::result::Result<Vec<f64>, _>>()?;
            header.box_size = Some(match v[..] {
                [b] => [b, b, b],
                [a, b, c] => [a, b, c],
                _ => return Err(format!("`box_size`: expected 1 or 3 numbers, found {}", v.len())),
            });
        }
        _ => {
            header.metadata.insert(key.to_owned(), meta_value(value).map_err(|m| format!("`{key}`: {m}"))?);
        }
    }
    Ok(())
}

/// A metadata value: a quoted string, an integer, a float or a bare string.
fn meta_value(value: &str) -> std::result::Result<MetaValue, String> {
    if let Some(body) = value.strip_prefix('"') {
        let body = body.strip_suffix('"').ok_or("unterminated string")?;
        let mut s = String::with_capacity(body.len());
        let mut chars = body.chars();
        while let Some(c) = chars.next() {
            if c != '\\' {
                s.push(c);
                continue;
            }
            s.push(match chars.next() {
                Some('n') => '\n',
                Some('r') => '\r',
                Some('t') => '\t',
                Some(c @ ('"' | '\\')) => c,
                other => return Err(format!("bad escape \\{}", other.map(String::from).unwrap_or_default())),
            });
        }
        return Ok(MetaValue::Str(s));
    }
    if let Ok(i) = value.parse::<i64>() {
        return Ok(MetaValue::I64(i));
    }
    if let Ok(x) = value.parse::<f64>() {
        return Ok(MetaValue::F64(x));
    }
    Ok(MetaValue::Str(value.to_owned()))
}

//! Reference tables: an exact profile sampled on a grid, as CSV with a header recording how it
//! was made.
//!
//! ```text
//! # gdisph reference table
//! # problem = sod
//! # left = 1.0,0.0,1.0
//! # right = 0.125,0.0,0.1
//! # gamma = 1.4
//! # x0 = 0.0
//! # t = 0.2
//! # n = 500
//! # range = -0.5,0.5
//! # generator = gdisph-validation 0.1.0 (git 0123456789ab)
//! x,rho,v,p,u
//! -0.499,1.0,0.0,1.0,2.5
//! ```
//!
//! - Shock tubes: x at the N cell centres of [a, b] (default the validation region
//!   [x0 − ½, x0 + ½]); v is v_x. The exact Riemann solver ([`super::ShockTubeReference`]).
//! - Sedov: r at the N cell centres of [a, b] (default [0, ½], the half-width of the unit box
//!   the problem lives in); v is the radial velocity. Also records `dimension`, `energy`,
//!   `rho0`, `ambient_pressure`, `alpha` and `shock_radius`.
//!
//! Numbers are written in the shortest form that reads back to the same f64. Two tables are
//! compared ([`ReferenceTable::compare`]) line by line: the header exactly except `generator`
//! (the revision changes with every commit), the values to a relative tolerance of the
//! column's scale, |a − b| ≤ tol · (max(|a|, |b|) + max |column|), so that last-bit libm
//! differences between platforms (`powf`, `exp`, `ln` are not correctly rounded) pass at tol ≈
//! 1e-12 while any real change fails.

use super::CheckError;
use super::reference::{SedovReference, ShockTubeReference};
use gdisph_driver::problems::{Sedov, ShockTube};
use gdisph_driver::run::GIT_REVISION;

/// The first line of every table.
pub const TITLE: &str = "gdisph reference table";

/// The header key whose value depends on the build and is not compared.
pub const GENERATOR_KEY: &str = "generator";

/// The value of the `generator` key: the crate version and the git revision of the build.
pub fn generator() -> String {
    format!("gdisph-validation {} (git {GIT_REVISION})", env!("CARGO_PKG_VERSION"))
}

/// A sampled exact profile.
#[derive(Clone, Debug, PartialEq)]
pub struct ReferenceTable {
    /// `key = value` header lines, in order.
    pub header: Vec<(String, String)>,
    /// The column names: `x` or `r`, then `rho`, `v`, `p`, `u`.
    pub columns: [String; 5],
    /// One row per sample.
    pub rows: Vec<[f64; 5]>,
}

fn f(x: f64) -> String {
    format!("{x:?}")
}

fn triple(s: [f64; 3]) -> String {
    format!("{:?},{:?},{:?}", s[0], s[1], s[2])
}

fn centres(n: usize, (a, b): (f64, f64)) -> Result<Vec<f64>, CheckError> {
    if n == 0 {
        return Err(CheckError::Parameters("a table needs at least one row".into()));
    }
    if !(a.is_finite() && b.is_finite() && a < b) {
        return Err(CheckError::Parameters(format!("the range [{a}, {b}] is not a finite interval with min < max")));
    }
    Ok((0..n).map(|i| a + (b - a) * (i as f64 + 0.5) / n as f64).collect())
}

fn check_time(t: f64) -> Result<(), CheckError> {
    if t.is_finite() && t > 0.0 { Ok(()) } else { Err(CheckError::Parameters(format!("time {t} must be positive"))) }
}

impl ReferenceTable {
    /// The shock tube `tube` (named `label` in the header) at time t on `n` cell centres of
    /// `range` (default the validation region).
    pub fn shock_tube(
        label: &str,
        tube: &ShockTube,
        t: f64,
        n: usize,
        range: Option<(f64, f64)>,
    ) -> Result<Self, CheckError> {
        check_time(t)?;
        let reference = ShockTubeReference::new(tube)?;
        let range = range.unwrap_or(tube.validation_region());
        let rows = centres(n, range)?
            .into_iter()
            .map(|x| {
                let s = reference.state(x, t);
                [x, s.rho, s.v, s.p, s.u]
            })
            .collect();
        let header = vec![
            ("problem", label.to_string()),
            ("left", triple(tube.left)),
            ("right", triple(tube.right)),
            ("gamma", f(tube.gamma)),
            ("x0", f(tube.x0)),
            ("t", f(t)),
            ("n", n.to_string()),
            ("range", format!("{:?},{:?}", range.0, range.1)),
            ("velocity", "v_x".into()),
        ];
        Self::new(header, "x", rows)
    }

    /// The default outer radius of a Sedov table at time t: max(0.5, 1.2 r_s(t)), so that the
    /// table always covers the shock (r_s ≈ 1.15 at t = 1 for E = ρ0 = 1, γ = 5/3 in 3D).
    pub fn sedov_default_rmax(problem: &Sedov, dim: usize, t: f64) -> Result<f64, CheckError> {
        check_time(t)?;
        Ok(0.5f64.max(1.2 * SedovReference::new(problem, dim)?.shock_radius(t)?))
    }

    /// The Sedov–Taylor blast of `problem` in `dim` dimensions at time t on `n` cell centres of
    /// the radius range `range` (default [0, [`sedov_default_rmax`](Self::sedov_default_rmax)]).
    pub fn sedov(problem: &Sedov, dim: usize, t: f64, n: usize, range: Option<(f64, f64)>) -> Result<Self, CheckError> {
        check_time(t)?;
        let reference = SedovReference::new(problem, dim)?;
        let range = range.unwrap_or((0.0, Self::sedov_default_rmax(problem, dim, t)?));
        if range.0 < 0.0 {
            return Err(CheckError::Parameters(format!("radius {} must not be negative", range.0)));
        }
        let rows = centres(n, range)?
            .into_iter()
            .map(|r| reference.state(r, t).map(|s| [r, s.rho, s.v, s.p, s.u]))
            .collect::<Result<_, _>>()?;
        let header = vec![
            ("problem", "sedov".to_string()),
            ("dimension", dim.to_string()),
            ("gamma", f(problem.gamma)),
            ("energy", f(problem.energy)),
            ("rho0", f(problem.rho0)),
            ("ambient_pressure", f(problem.ambient_pressure)),
            ("energy_convention", if dim == 1 { "two-sided slab" } else { "whole blast" }.into()),
            ("alpha", f(reference.exact().alpha())),
            ("shock_radius", f(reference.shock_radius(t)?)),
            ("t", f(t)),
            ("n", n.to_string()),
            ("range", format!("{:?},{:?}", range.0, range.1)),
            ("velocity", "radial".into()),
        ];
        Self::new(header, "r", rows)
    }

    fn new(header: Vec<(&str, String)>, coordinate: &str, rows: Vec<[f64; 5]>) -> Result<Self, CheckError> {
        if let Some((i, row)) = rows.iter().enumerate().find(|(_, r)| r.iter().any(|v| !v.is_finite())) {
            return Err(CheckError::Parameters(format!("row {i} of the table is not finite: {row:?}")));
        }
        let mut header: Vec<(String, String)> = header.into_iter().map(|(k, v)| (k.to_string(), v)).collect();
        header.push((GENERATOR_KEY.into(), generator()));
        let columns = [coordinate, "rho", "v", "p", "u"].map(String::from);
        Ok(Self { header, columns, rows })
    }

    /// The header value of `key`.
    pub fn get(&self, key: &str) -> Option<&str> {
        self.header.iter().find(|(k, _)| k == key).map(|(_, v)| v.as_str())
    }

    /// The CSV text.
    pub fn render(&self) -> String {
        let mut s = format!("# {TITLE}\n");
        for (k, v) in &self.header {
            s.push_str(&format!("# {k} = {v}\n"));
        }
        s.push_str(&self.columns.join(","));
        s.push('\n');
        for row in &self.rows {
            let cells: Vec<String> = row.iter().map(|v| f(*v)).collect();
            s.push_str(&cells.join(","));
            s.push('\n');
        }
        s
    }

    /// Parses [`render`](Self::render)'s output.
    pub fn parse(text: &str) -> Result<Self, CheckError> {
        let err = |line: usize, message: String| CheckError::Table { line, message };
        let mut header = Vec::new();
        let mut columns: Option<[String; 5]> = None;
        let mut rows = Vec::new();
        for (k, line) in text.lines().enumerate() {
            let n = k + 1;
            let line = line.trim();
            if line.is_empty() {
                continue;
            }
            if let Some(comment) = line.strip_prefix('#') {
                if columns.is_some() {
                    return Err(err(n, "a comment after the column names".into()));
                }
                if let Some((key, value)) = comment.split_once('=') {
                    header.push((key.trim().to_string(), value.trim().to_string()));
                }
                continue;
            }
            let cells: Vec<&str> = line.split(',').map(str::trim).collect();
            if cells.len() != 5 {
                return Err(err(n, format!("{} cells, expected 5", cells.len())));
            }
            match &columns {
                None => columns = Some(core::array::from_fn(|i| cells[i].to_string())),
                Some(_) => {
                    let mut row = [0.0; 5];
                    for (v, c) in row.iter_mut().zip(&cells) {
                        *v = c.parse().map_err(|_| err(n, format!("'{c}' is not a number")))?;
                    }
                    rows.push(row);
                }
            }
        }
        let columns = columns.ok_or_else(|| err(0, "no column names".into()))?;
        Ok(Self { header, columns, rows })
    }

    /// Whether `other` is the same table: the same header (except `generator`), columns and
    /// number of rows, and every value within `tol` of the column's scale (see the module
    /// documentation). The error says what differs first.
    pub fn compare(&self, other: &ReferenceTable, tol: f64) -> Result<(), String> {
        let strip = |t: &ReferenceTable| -> Vec<(String, String)> {
            t.header.iter().filter(|(k, _)| k != GENERATOR_KEY).cloned().collect()
        };
        let (a, b) = (strip(self), strip(other));
        if a != b {
            return Err(format!("headers differ: {a:?} vs {b:?}"));
        }
        if self.columns != other.columns {
            return Err(format!("columns differ: {:?} vs {:?}", self.columns, other.columns));
        }
        if self.rows.len() != other.rows.len() {
            return Err(format!("{} rows vs {}", self.rows.len(), other.rows.len()));
        }
        for c in 0..5 {
            let scale = self.rows.iter().chain(&other.rows).map(|r| r[c].abs()).fold(0.0, f64::max);
            for (i, (x, y)) in self.rows.iter().zip(&other.rows).enumerate() {
                let (x, y) = (x[c], y[c]);
                if (x - y).abs() > tol * (x.abs().max(y.abs()) + scale) {
                    return Err(format!("row {i}, column {}: {x:?} vs {y:?}", self.columns[c]));
                }
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tables_round_trip_and_compare() {
        let t = ReferenceTable::shock_tube("sod", &ShockTube::sod(), 0.2, 50, None).unwrap();
        assert_eq!(t.get("problem"), Some("sod"));
        assert_eq!(t.rows.len(), 50);
        assert_eq!(t.rows[0][0], -0.49);
        let back = ReferenceTable::parse(&t.render()).unwrap();
        assert_eq!(back, t);
        t.compare(&back, 0.0).unwrap();
        let mut changed = back.clone();
        changed.rows[10][1] *= 1.0 + 1e-9;
        assert!(t.compare(&changed, 1e-12).unwrap_err().contains("row 10, column rho"));
        let mut header = back;
        header.header[3].1 = "1.6".into();
        assert!(t.compare(&header, 1e-12).is_err());

        let s = ReferenceTable::sedov(&Sedov::default(), 3, 0.05, 40, None).unwrap();
        assert_eq!(s.columns[0], "r");
        let rs: f64 = s.get("shock_radius").unwrap().parse().unwrap();
        // Behind the shock the density is above ambient, beyond it ambient.
        assert!(s.rows.iter().filter(|r| r[0] > rs).all(|r| r[1] == 1.0 && r[2] == 0.0));
        assert!(s.rows.iter().any(|r| r[0] < rs && r[1] > 2.0));
        assert!(ReferenceTable::sedov(&Sedov::default(), 3, 0.0, 40, None).is_err());
        assert!(ReferenceTable::shock_tube("sod", &ShockTube::sod(), 0.2, 0, None).is_err());
        assert!(matches!(ReferenceTable::parse("# x\nx,rho\n"), Err(CheckError::Table { line: 2, .. })));
    }
}

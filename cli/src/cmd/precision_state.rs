//! The mergeable state of `gdisph precision kernels` and `precision riemann` (the `"state"`
//! object of their `--json` output) and `gdisph precision merge`, which puts the shards back
//! together: the error histograms' bins and the counts add, so the merge is exactly the report
//! of the unsharded run.

use crate::CliError;
use crate::cmd::fuzz_state::{array, histogram_from, histogram_json, text, uint};
use gdisph_kernel::kernels::KernelKind;
use gdisph_kernel::riemann::SolverKind;
use gdisph_validation::shard::{Shard, check_cover};
use gdisph_validation::study::precision::{ErrorStats, KernelPrecision, SolverPrecision, merge_kernels, merge_riemann};
use serde_json::{Value, json};
use std::path::PathBuf;

/// The state of `precision kernels`.
pub fn kernels_json(samples: usize, shard: Shard, rows: &[KernelPrecision]) -> Value {
    json!({
        "target": "kernels",
        "samples": samples,
        "shard": shard.to_string(),
        "rows": rows.iter().map(|r| json!({
            "kernel": r.kernel.name(), "dim": r.dim,
            "w": histogram_json(&r.w.histogram),
            "gradient": histogram_json(&r.gradient.histogram),
            "dw_dh": histogram_json(&r.dw_dh.histogram),
        })).collect::<Vec<_>>(),
    })
}

/// The state of `precision riemann`.
pub fn riemann_json(cases: u64, seed: u64, shard: Shard, rows: &[SolverPrecision]) -> Value {
    json!({
        "target": "riemann",
        "cases": cases,
        "seed": seed,
        "shard": shard.to_string(),
        "rows": rows.iter().map(|r| json!({
            "solver": r.solver.name(),
            "p_star": histogram_json(&r.p_star.histogram),
            "u_star": histogram_json(&r.u_star.histogram),
            "disagreements": r.disagreements,
            "not_representable": r.not_representable,
            "unrepresentable": r.unrepresentable,
        })).collect::<Vec<_>>(),
    })
}

/// The merged rows of every shard.
pub enum Merged {
    /// `precision kernels` over `samples` + 1 points.
    Kernels {
        /// The sample count.
        samples: usize,
        /// Every kernel in every dimension.
        rows: Vec<KernelPrecision>,
    },
    /// `precision riemann` over `cases` cases of `seed`.
    Riemann {
        /// The cases.
        cases: u64,
        /// The seed.
        seed: u64,
        /// Every solver.
        rows: Vec<SolverPrecision>,
    },
}

fn stats(v: &Value, at: &str) -> Result<ErrorStats, String> {
    Ok(ErrorStats { histogram: histogram_from(v, at)? })
}

fn kernel_rows(v: &Value) -> Result<Vec<KernelPrecision>, String> {
    let mut rows = Vec::new();
    for (i, r) in array(&v["rows"], "state.rows")?.iter().enumerate() {
        let at = format!("state.rows[{i}]");
        let name = text(&r["kernel"], &format!("{at}.kernel"))?;
        let kernel: KernelKind = name.parse().map_err(|e| format!("{at}.kernel: {e}"))?;
        rows.push(KernelPrecision {
            kernel,
            dim: uint(&r["dim"], &format!("{at}.dim"))? as usize,
            w: stats(&r["w"], &format!("{at}.w"))?,
            gradient: stats(&r["gradient"], &format!("{at}.gradient"))?,
            dw_dh: stats(&r["dw_dh"], &format!("{at}.dw_dh"))?,
        });
    }
    Ok(rows)
}

fn riemann_rows(v: &Value) -> Result<Vec<SolverPrecision>, String> {
    let mut rows = Vec::new();
    for (i, r) in array(&v["rows"], "state.rows")?.iter().enumerate() {
        let at = format!("state.rows[{i}]");
        let name = text(&r["solver"], &format!("{at}.solver"))?;
        let solver: SolverKind = name.parse().map_err(|e| format!("{at}.solver: {e}"))?;
        rows.push(SolverPrecision {
            solver,
            p_star: stats(&r["p_star"], &format!("{at}.p_star"))?,
            u_star: stats(&r["u_star"], &format!("{at}.u_star"))?,
            disagreements: uint(&r["disagreements"], &format!("{at}.disagreements"))?,
            not_representable: uint(&r["not_representable"], &format!("{at}.not_representable"))?,
            unrepresentable: uint(&r["unrepresentable"], &format!("{at}.unrepresentable"))?,
        });
    }
    Ok(rows)
}

/// One part: what identifies its run (target, sizes, seed, row names), its shard and rows.
struct Part {
    name: String,
    identity: String,
    shard: Shard,
    merged: Merged,
}

fn parse_part(name: String, bytes: &[u8]) -> Result<Part, CliError> {
    let v: Value =
        serde_json::from_slice(bytes).map_err(|e| CliError::input(format!("{name}: not a precision report: {e}")))?;
    let v = &v["state"];
    let fail = |e: String| CliError::input(format!("{name}: {e}"));
    if !v.is_object() {
        return Err(fail("no \"state\" object (written by `gdisph precision kernels|riemann --json`?)".into()));
    }
    let shard = Shard::parse(text(&v["shard"], "state.shard").map_err(fail)?)
        .map_err(|e| CliError::input(format!("{name}: state.shard: {e}")))?;
    let (identity, merged) = match text(&v["target"], "state.target").map_err(fail)? {
        "kernels" => {
            let samples = uint(&v["samples"], "state.samples").map_err(fail)? as usize;
            (
                format!("kernels over {samples} samples"),
                Merged::Kernels { samples, rows: kernel_rows(v).map_err(fail)? },
            )
        }
        "riemann" => {
            let cases = uint(&v["cases"], "state.cases").map_err(fail)?;
            let seed = uint(&v["seed"], "state.seed").map_err(fail)?;
            let rows = riemann_rows(v).map_err(fail)?;
            (format!("riemann with {cases} cases of seed {seed}"), Merged::Riemann { cases, seed, rows })
        }
        other => return Err(fail(format!("state.target: '{other}' is not kernels or riemann"))),
    };
    let names: Vec<String> = match &merged {
        Merged::Kernels { rows, .. } => rows.iter().map(|r| format!("{}/{}D", r.kernel.name(), r.dim)).collect(),
        Merged::Riemann { rows, .. } => rows.iter().map(|r| r.solver.name().to_string()).collect(),
    };
    Ok(Part { name, identity: format!("{identity} ({})", names.join(", ")), shard, merged })
}

/// Reads and merges the shards' outputs `paths`: every shard of one run exactly once.
pub fn read_parts(paths: &[PathBuf]) -> Result<Merged, CliError> {
    let mut parts = Vec::new();
    for path in paths {
        let name = path.display().to_string();
        let bytes = std::fs::read(path).map_err(|e| CliError::input(format!("{name}: cannot read: {e}")))?;
        parts.push((name, bytes));
    }
    merge_parts(parts)
}

/// Merges the shards' `--json` outputs `parts` (each named by its source — a file, an MPI
/// rank — for errors): the one path of `precision merge` and the MPI reduction.
pub fn merge_parts(parts: Vec<(String, Vec<u8>)>) -> Result<Merged, CliError> {
    let parts = parts.into_iter().map(|(name, bytes)| parse_part(name, &bytes)).collect::<Result<Vec<_>, _>>()?;
    if parts.is_empty() {
        return Err(CliError::input("nothing to merge"));
    }
    let first = &parts[0];
    for p in &parts[1..] {
        if p.identity != first.identity {
            return Err(CliError::input(format!(
                "{} is precision {}, but {} is precision {}: not shards of one run",
                p.name, p.identity, first.name, first.identity
            )));
        }
    }
    let shards: Vec<(String, Shard)> = parts.iter().map(|p| (p.name.clone(), p.shard)).collect();
    check_cover(&shards).map_err(CliError::input)?;
    let mut parts = parts.into_iter();
    let mut merged = parts.next().map(|p| p.merged).ok_or_else(|| CliError::input("nothing to merge"))?;
    for p in parts {
        match (&mut merged, p.merged) {
            (Merged::Kernels { rows, .. }, Merged::Kernels { rows: more, .. }) => merge_kernels(rows, &more),
            (Merged::Riemann { rows, .. }, Merged::Riemann { rows: more, .. }) => merge_riemann(rows, &more),
            _ => unreachable!("the identities agree, so the targets do"),
        }
    }
    Ok(merged)
}

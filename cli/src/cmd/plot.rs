//! `gdisph plot`: snapshots against the exact solution as a PNG.
//!
//! Shock tubes: ρ, v_x, p and u against x with the exact solution as a line; Sedov: the same
//! four against r (|v| against the radial velocity) as scatter plots with the exact curve; the
//! 2D problems: a density map per snapshot (particles coloured by ρ, with a colour bar). Several
//! snapshots are overlaid (profiles) or set side by side (maps), labelled by the scheme their
//! metadata records, else by the file name. The drawing is in the crate's `figure::snapshots`.

use crate::CliError;
use crate::cmd::validate::{read_snapshot, resolve_problem};
use crate::figure::snapshots::{Canvas, draw};
use crate::problem::{ProblemArgs, ProblemName, RegionArgs};
use clap::Args;
use gdisph_snapshot::{MetaValue, Snapshot};
use std::io::Write;
use std::path::{Path, PathBuf};

/// Arguments of `gdisph plot`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct PlotArgs {
    /// The snapshots (overlaid, or side by side for the 2D problems).
    #[arg(required = true)]
    pub snapshots: Vec<PathBuf>,
    /// The problem (default: the one the snapshots record).
    #[arg(long, value_enum)]
    pub problem: Option<ProblemName>,
    /// Problem parameters.
    #[command(flatten)]
    pub params: ProblemArgs,
    /// The region compared (`--xmin`, `--xmax`).
    #[command(flatten)]
    pub region: RegionArgs,
    /// The figure's width in pixels.
    #[arg(long, value_parser = crate::cmd::riemann::count, default_value_t = 1400)]
    pub width: usize,
    /// The figure's height in pixels.
    #[arg(long, value_parser = crate::cmd::riemann::count, default_value_t = 1000)]
    pub height: usize,
    /// The PNG file.
    #[arg(long)]
    pub out: PathBuf,
}

/// The label of a snapshot: its recorded scheme, else its file name.
fn label(snapshot: &Snapshot, path: &Path) -> String {
    let file = path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
    match snapshot.metadata.get("scheme").and_then(MetaValue::as_str) {
        Some(s) => s.to_string(),
        None => file,
    }
}

/// Runs `gdisph plot`.
pub fn run(a: &PlotArgs, _out: &mut dyn Write) -> Result<(), CliError> {
    let mut loaded = Vec::new();
    for path in &a.snapshots {
        let s = read_snapshot(path)?;
        let (problem, name) = resolve_problem(a.problem, &a.params, &s, path)?;
        loaded.push((path.clone(), s, problem, name));
    }
    let (first_path, first, problem, name) = &loaded[0];
    for (path, s, p, _) in &loaded[1..] {
        if p != problem {
            return Err(CliError::input(format!(
                "{}: a different problem than {} ({p:?} vs {problem:?})",
                path.display(),
                first_path.display()
            )));
        }
        if (s.time - first.time).abs() > 1e-9 * first.time.abs().max(1e-300) {
            return Err(CliError::input(format!(
                "{}: time {} differs from {}'s {}: one exact solution per figure",
                path.display(),
                s.time,
                first_path.display(),
                first.time
            )));
        }
    }
    // Unique labels: the scheme, with the file name when two snapshots share it.
    let mut labels: Vec<String> = loaded.iter().map(|(p, s, _, _)| label(s, p)).collect();
    for i in 0..labels.len() {
        if labels.iter().filter(|l| **l == labels[i]).count() > 1 {
            let file = loaded[i].0.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
            if labels[i] != file {
                labels[i] = format!("{} ({file})", labels[i]);
            }
        }
    }
    let snapshots: Vec<(&Snapshot, String)> = loaded.iter().zip(labels).map(|((_, s, _, _), l)| (s, l)).collect();
    let canvas = Canvas { region: a.region, width: a.width, height: a.height, out: &a.out };
    draw(&canvas, &snapshots, problem, name)
}

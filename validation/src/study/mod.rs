//! Studies: a problem run with several schemes, or in both precisions, each run validated
//! against its exact solution and summarised by the figures Yuasa & Mori (2023)'s comparisons use.
//!
//! - [`run_validated`]: one run ([`gdisph_driver::run::run`]) whose final frame is checked
//!   ([`crate::checker::validate`]), with its wall time, peak heap ([`memory`]) and, for
//!   Kelvin–Helmholtz, the mode amplitude of every output;
//! - [`figures`]: the problem-specific figure of merit of a run (post-shock velocity ringing,
//!   pressure deviation, shock-radius error, mode growth and particle noise);
//! - [`claims`]: Yuasa & Mori (2023)'s observations (docs/equations.md §5) as checks on a study's rows;
//! - [`precision`]: f32 against f64: the difference of two runs, and of every kernel and Riemann
//!   solver evaluated in both precisions.
//!
//! `gdisph study` and `gdisph precision` are thin layers over this module.

pub mod claims;
pub mod figures;
pub mod memory;
pub mod precision;

use crate::checker::{self, CheckError, Extras, Options, Report};
use gdisph_driver::problems::Problem;
use gdisph_driver::run::{Frame, Progress, RunError, RunSpec, Summary, run};
use gdisph_snapshot::Snapshot;

/// Why a study run failed.
#[derive(Debug, thiserror::Error)]
pub enum StudyError {
    /// The run failed.
    #[error(transparent)]
    Run(#[from] RunError),
    /// Its output could not be checked.
    #[error(transparent)]
    Check(#[from] CheckError),
    /// Two runs that should be compared particle by particle do not match.
    #[error("{0}")]
    Mismatch(String),
}

/// One output of a run, reduced to what a study tracks over time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// The output time.
    pub time: f64,
    /// Kelvin–Helmholtz: McNally et al.'s mode amplitude M of v_y at this time.
    pub mode_amplitude: Option<f64>,
}

/// A finished, validated run.
#[derive(Clone, Debug)]
pub struct Outcome {
    /// What was run.
    pub spec: RunSpec,
    /// The driver's summary: wall time, energy and momentum drift, counters.
    pub summary: Summary,
    /// The final frame as a snapshot with the run's metadata.
    pub snapshot: Snapshot,
    /// The final frame checked against the exact solution.
    pub report: Report,
    /// Every output, t = 0 first.
    pub series: Vec<Sample>,
    /// The peak heap bytes the run held (particles, neighbour data and the frames it handed
    /// out), when [`memory::CountingAllocator`] is the global allocator.
    pub peak_heap_bytes: Option<usize>,
}

/// One row of a study: a labelled, validated run and its figure of merit.
#[derive(Clone, Debug)]
pub struct Entry {
    /// The scheme's name in the study (`gdisph`, `gdisph-beta`, …).
    pub label: String,
    /// The run.
    pub outcome: Outcome,
    /// Its figure of merit.
    pub figure: figures::Figure,
}

/// Runs `spec` and validates its final frame with `options`; for Kelvin–Helmholtz every output
/// is projected on the seeded mode as well (run with `spec.snapshots` > 1 for a time series).
pub fn run_validated(
    spec: &RunSpec,
    options: &Options,
    progress: impl FnMut(&Progress) + Send,
) -> Result<Outcome, StudyError> {
    let kh = matches!(spec.problem, Problem::KelvinHelmholtz(_));
    let mut last: Option<Frame> = None;
    let mut series = Vec::new();
    let (summary, peak_heap_bytes) = memory::measure(|| {
        run(
            spec,
            |f| {
                let mode_amplitude = if kh {
                    let report = checker::validate(&f.snapshot, &spec.problem, options)
                        .map_err(|e| format!("t = {}: {e}", f.snapshot.time))?;
                    match report.extras {
                        Extras::KelvinHelmholtz { mode_amplitude, .. } => Some(mode_amplitude),
                        _ => None,
                    }
                } else {
                    None
                };
                series.push(Sample { time: f.snapshot.time, mode_amplitude });
                last = Some(f);
                Ok(())
            },
            progress,
        )
    });
    let summary = summary?;
    let frame = last.ok_or_else(|| StudyError::Mismatch("the run gave no frame".into()))?;
    let snapshot = frame.snapshot;
    let report = checker::validate(&snapshot, &spec.problem, options)?;
    Ok(Outcome { spec: *spec, summary, snapshot, report, series, peak_heap_bytes })
}

#[cfg(test)]
mod tests;

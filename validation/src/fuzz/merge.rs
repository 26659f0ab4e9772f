//! The reports of a run's shards ([`super::Config::shard`]) merged into the report of the
//! whole run.
//!
//! Every part of a [`Tally`] merges without loss: the counts add, the error histograms are
//! fixed log-binned ones whose bins add and whose maximum is exact ([`super::Histogram`]), and
//! the failures kept are the [`super::KEEP_PER_LAW`] of lowest case index per law, which are
//! among the lowest of the shard holding them. So the merge of the shards of a run is the
//! report of the unsharded run, field for field (its elapsed time aside, which is the longest
//! shard's): the same cases, counts, quantiles and failures, in the same order. The kept
//! failures are merged as they are, shrunk or not: shrinking is a function of the failure
//! alone, so shards may shrink theirs before the merge.

use super::{Report, SolverReport, Tally};
use crate::shard::{CoverError, Shard, check_cover};

/// Why reports do not merge.
#[derive(Debug, thiserror::Error)]
pub enum MergeError {
    /// The parts are not every shard of one run exactly once.
    #[error(transparent)]
    Cover(#[from] CoverError),
    /// A part is of another run than the first.
    #[error("{source_name} has {what} {got}, but {first} has {expected}: not shards of one run")]
    Mismatch {
        /// The part that differs.
        source_name: String,
        /// What differs (`seed`, `cases`, `solvers`, `precisions`).
        what: &'static str,
        /// Its value there.
        got: String,
        /// The first part.
        first: String,
        /// The first part's value.
        expected: String,
    },
}

/// What identifies a run beyond its shard: (seed, cases, solvers, precisions per solver).
fn identity(r: &Report) -> [(&'static str, String); 4] {
    let names: Vec<&str> = r.solvers.iter().map(|s| s.name.as_str()).collect();
    let precisions: Vec<Vec<&str>> = r.solvers.iter().map(|s| s.tallies.iter().map(|t| t.0).collect()).collect();
    [
        ("seed", r.seed.to_string()),
        ("cases", r.requested.to_string()),
        ("solvers", names.join(",")),
        ("precisions", format!("{precisions:?}")),
    ]
}

/// Merges the reports `parts` (each with the name of its source, for the errors) of the
/// shards of one run into the report of the whole run ([`Shard::WHOLE`]).
///
/// Errors: parts of different runs (seed, cases, solvers or precisions differ), a shard given
/// twice, a shard missing, or parts cut into different numbers of shards.
pub fn merge(parts: Vec<(String, Report)>) -> Result<Report, MergeError> {
    let shards: Vec<(String, Shard)> = parts.iter().map(|(n, r)| (n.clone(), r.shard)).collect();
    let Some((first_name, first)) = parts.first() else { return Err(CoverError::Empty.into()) };
    let expected = identity(first);
    for (name, r) in &parts[1..] {
        for ((what, got), (_, want)) in identity(r).into_iter().zip(&expected) {
            if &got != want {
                return Err(MergeError::Mismatch {
                    source_name: name.clone(),
                    what,
                    got,
                    first: first_name.clone(),
                    expected: want.clone(),
                });
            }
        }
    }
    check_cover(&shards)?;
    let mut merged = Report {
        seed: first.seed,
        cases: 0,
        requested: first.requested,
        shard: Shard::WHOLE,
        time_limit_reached: false,
        elapsed: Default::default(),
        solvers: first
            .solvers
            .iter()
            .map(|s| SolverReport {
                name: s.name.clone(),
                tallies: s.tallies.iter().map(|(p, _)| (*p, Tally::default())).collect(),
            })
            .collect(),
    };
    for (_, r) in parts {
        merged.cases += r.cases;
        merged.time_limit_reached |= r.time_limit_reached;
        merged.elapsed = merged.elapsed.max(r.elapsed);
        for (into, from) in merged.solvers.iter_mut().zip(r.solvers) {
            for ((_, a), (_, b)) in into.tallies.iter_mut().zip(from.tallies) {
                a.merge(b);
            }
        }
    }
    for s in &mut merged.solvers {
        for (_, t) in &mut s.tallies {
            t.finish();
        }
    }
    Ok(merged)
}

#[cfg(test)]
mod tests {
    use super::super::{Config, Precisions, run};
    use super::*;
    use gdisph_kernel::riemann::SolverKind;

    fn shard_run(k: u64, n: u64) -> Report {
        let config = Config { shard: Shard::new(k, n).unwrap(), batch: 700, ..Config::new(7, 3000, Precisions::Both) };
        run(&[SolverKind::Exact, SolverKind::Hllc], &config, &|_| {})
    }

    #[test]
    fn the_merged_shards_are_the_whole_run() {
        let mut whole = shard_run(0, 1);
        let parts: Vec<(String, Report)> = [2, 0, 1].iter().map(|&k| (format!("part{k}"), shard_run(k, 3))).collect();
        assert_eq!(parts.iter().map(|p| p.1.cases).sum::<u64>(), 3000);
        let mut merged = merge(parts).expect("a cover");
        merged.elapsed = Default::default();
        whole.elapsed = Default::default();
        assert_eq!(merged, whole);
    }

    #[test]
    fn parts_of_other_runs_or_a_missing_shard_are_refused() {
        let a = shard_run(0, 2);
        let mut other = shard_run(1, 2);
        other.seed = 8;
        let e = merge(vec![("a.json".into(), a.clone()), ("b.json".into(), other)]).unwrap_err();
        assert_eq!(e.to_string(), "b.json has seed 8, but a.json has 7: not shards of one run");
        let e = merge(vec![("a.json".into(), a.clone())]).unwrap_err();
        assert!(matches!(e, MergeError::Cover(CoverError::Missing { .. })), "{e}");
        let e = merge(vec![("a.json".into(), a.clone()), ("c.json".into(), a)]).unwrap_err();
        assert!(matches!(e, MergeError::Cover(CoverError::Overlap { .. })), "{e}");
    }
}

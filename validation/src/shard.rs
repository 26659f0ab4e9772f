//! Deterministic shards: the K-th of N disjoint slices of a fixed sequence of work, so that N
//! processes (a Slurm job array, MPI ranks, or N commands by hand) together do exactly the work
//! of one, and their partial results merge into the one-process result.
//!
//! Shards are numbered from 1 on the command line (`--shard 1/2`, `--shard 2/2`, as Slurm's
//! `--array=1-N` numbers its tasks) and from 0 inside ([`Shard::index`]). Two partitions are
//! used, both balanced to within one item:
//!
//! - [`Shard::range`]: a contiguous block of a sequence of cheap, statistically identical items
//!   (the fuzzer's cases, the precision study's samples): shard k of n holds
//!   [⌊k·C/n⌋, ⌊(k + 1)·C/n⌋), so that a shard's cases stream through the generator in order;
//! - [`Shard::owns`]: item i belongs to shard i mod n, for short lists of runs of very
//!   different cost (a convergence study's resolutions grow geometrically), where blocks would
//!   give the last shard all the expensive runs.
//!
//! [`check_cover`] is what a merge asks of its parts: the same n everywhere, and every shard
//! exactly once.

use std::fmt;
use std::ops::Range;

/// One of N disjoint slices of a sequence of work.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct Shard {
    index: u64,
    count: u64,
}

/// Why a shard could not be formed or parsed.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum ShardError {
    /// The text is not `K/N` with 1 ≤ K ≤ N.
    #[error("'{text}' is not a shard K/N with 1 ≤ K ≤ N (shards are numbered from 1)")]
    Syntax {
        /// The text given.
        text: String,
    },
}

impl Shard {
    /// The whole sequence: shard 1 of 1.
    pub const WHOLE: Shard = Shard { index: 0, count: 1 };

    /// Shard `index` (0-based) of `count`; `None` unless `index < count`.
    pub fn new(index: u64, count: u64) -> Option<Shard> {
        (index < count).then_some(Shard { index, count })
    }

    /// Parses `K/N`, 1-based: `1/2` and `2/2` are the two halves.
    ///
    /// ```
    /// use gdisph_validation::shard::Shard;
    /// let s = Shard::parse("2/3").unwrap();
    /// assert_eq!((s.index(), s.count()), (1, 3));
    /// assert_eq!(s.to_string(), "2/3");
    /// assert!(Shard::parse("0/3").is_err() && Shard::parse("4/3").is_err());
    /// ```
    pub fn parse(text: &str) -> Result<Shard, ShardError> {
        let err = || ShardError::Syntax { text: text.to_owned() };
        let (k, n) = text.trim().split_once('/').ok_or_else(err)?;
        let k: u64 = k.trim().parse().map_err(|_| err())?;
        let n: u64 = n.trim().parse().map_err(|_| err())?;
        if k == 0 {
            return Err(err());
        }
        Shard::new(k - 1, n).ok_or_else(err)
    }

    /// The shard's 0-based index.
    pub fn index(self) -> u64 {
        self.index
    }

    /// How many shards there are.
    pub fn count(self) -> u64 {
        self.count
    }

    /// Whether this is the whole sequence (1/1).
    pub fn is_whole(self) -> bool {
        self.count == 1
    }

    /// The contiguous block of `0..items` this shard holds: [⌊k·C/n⌋, ⌊(k + 1)·C/n⌋), sizes
    /// within one of each other, the blocks of k = 0 … n − 1 tiling `0..items` in order.
    ///
    /// ```
    /// use gdisph_validation::shard::Shard;
    /// let blocks: Vec<_> = (0..3).map(|k| Shard::new(k, 3).unwrap().range(10)).collect();
    /// assert_eq!(blocks, [0..3, 3..6, 6..10]);
    /// ```
    pub fn range(self, items: u64) -> Range<u64> {
        // In u128: k·C overflows u64 for C near 2^64.
        let edge = |k: u64| (k as u128 * items as u128 / self.count as u128) as u64;
        edge(self.index)..edge(self.index + 1)
    }

    /// Whether item `i` of a list of runs belongs to this shard (i mod n = k).
    pub fn owns(self, i: usize) -> bool {
        i as u64 % self.count == self.index
    }
}

impl fmt::Display for Shard {
    /// `K/N`, 1-based, as [`Shard::parse`] reads it.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}/{}", self.index + 1, self.count)
    }
}

/// Why a set of shards does not cover the work exactly once.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum CoverError {
    /// No part was given.
    #[error("nothing to merge")]
    Empty,
    /// Two parts were cut into different numbers of shards.
    #[error("{source_name} is shard {shard}, but {first} is a shard of {count}")]
    Count {
        /// The part that disagrees.
        source_name: String,
        /// Its shard.
        shard: Shard,
        /// The first part.
        first: String,
        /// The first part's number of shards.
        count: u64,
    },
    /// The same shard was given twice.
    #[error("{second} and {first} are both shard {shard}: overlapping shards")]
    Overlap {
        /// The shard.
        shard: Shard,
        /// The first part holding it.
        first: String,
        /// The second.
        second: String,
    },
    /// A shard is missing.
    #[error("shard {shard} is missing (have {have})")]
    Missing {
        /// The first missing shard.
        shard: Shard,
        /// The shards given, e.g. `1/3, 3/3`.
        have: String,
    },
}

/// Checks that `parts` (each a source name — a file, a folder, an MPI rank — and its shard)
/// are every shard of one partition exactly once.
pub fn check_cover(parts: &[(String, Shard)]) -> Result<(), CoverError> {
    let Some((first, s0)) = parts.first() else { return Err(CoverError::Empty) };
    let n = s0.count;
    let mut seen: Vec<Option<&str>> = vec![None; usize::try_from(n).unwrap_or(usize::MAX).min(parts.len() + 1)];
    for (name, s) in parts {
        if s.count != n {
            return Err(CoverError::Count { source_name: name.clone(), shard: *s, first: first.clone(), count: n });
        }
        // More shards than parts: one is missing, reported below once the rest is checked.
        let Some(slot) = seen.get_mut(s.index as usize) else { continue };
        if let Some(prev) = slot {
            return Err(CoverError::Overlap { shard: *s, first: (*prev).to_owned(), second: name.clone() });
        }
        *slot = Some(name);
    }
    let missing = (0..n).find(|&k| seen.get(k as usize).is_none_or(|s| s.is_none()));
    if let Some(k) = missing {
        let mut have: Vec<Shard> = parts.iter().map(|p| p.1).collect();
        have.sort();
        let have = have.iter().map(Shard::to_string).collect::<Vec<_>>().join(", ");
        return Err(CoverError::Missing { shard: Shard { index: k, count: n }, have });
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_tile_the_sequence_and_are_balanced() {
        for (items, n) in [(0u64, 1u64), (10, 3), (7, 7), (3, 5), (200_000, 2), (u64::MAX, 3)] {
            let mut next = 0;
            let mut sizes = Vec::new();
            for k in 0..n {
                let r = Shard::new(k, n).unwrap().range(items);
                assert_eq!(r.start, next);
                next = r.end;
                sizes.push(r.end - r.start);
            }
            assert_eq!(next, items);
            assert!(sizes.iter().max().unwrap() - sizes.iter().min().unwrap() <= 1, "{sizes:?}");
        }
    }

    #[test]
    fn parsing_is_one_based_and_strict() {
        assert_eq!(Shard::parse("1/1"), Ok(Shard::WHOLE));
        for bad in ["0/2", "3/2", "1/0", "1", "a/2", "1/2/3", "-1/2", ""] {
            assert!(Shard::parse(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn a_cover_needs_every_shard_once() {
        let p = |k, n| (format!("part{k}"), Shard::new(k, n).unwrap());
        assert_eq!(check_cover(&[p(1, 2), p(0, 2)]), Ok(()));
        assert!(matches!(check_cover(&[p(0, 2)]), Err(CoverError::Missing { .. })));
        assert!(matches!(check_cover(&[p(0, 2), p(0, 2)]), Err(CoverError::Overlap { .. })));
        assert!(matches!(check_cover(&[p(0, 2), p(1, 3)]), Err(CoverError::Count { .. })));
        assert_eq!(check_cover(&[]), Err(CoverError::Empty));
        let e = check_cover(&[p(0, 3), p(2, 3)]).unwrap_err().to_string();
        assert_eq!(e, "shard 2/3 is missing (have 1/3, 3/3)");
    }
}

//! The processes a command runs in: this one alone, or the ranks of an MPI job
//! (`mpirun -n R gdisph …`, with the CLI built with `--features mpi`).
//!
//! Under MPI each rank runs one shard of the work ([`Ranks::shard`]: rank r of R is shard
//! r + 1 of R), serialises its partial result as the JSON (or bundle of files) a `--shard` run
//! writes, and [`Ranks::gather`] brings them to rank 0, which merges them with the same code as
//! `gdisph fuzz merge` / `--merge` and alone prints. There is one merge path: MPI is only a
//! transport for the parts.
//!
//! MPI is initialised only when the process was started by an MPI launcher (Open MPI's
//! `OMPI_COMM_WORLD_SIZE`, or a PMI/PMIx environment), so that the same binary run by hand is
//! an ordinary one-process command.

use crate::CliError;
use gdisph_validation::shard::Shard;
use std::sync::OnceLock;

/// This process's rank and the number of ranks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Ranks {
    /// 0 … size − 1.
    pub rank: u64,
    /// The number of ranks (1 without MPI).
    pub size: u64,
}

static RANKS: OnceLock<Ranks> = OnceLock::new();

impl Ranks {
    /// One process.
    pub const ONE: Ranks = Ranks { rank: 0, size: 1 };

    /// The ranks of this process ([`Ranks::ONE`] unless [`init`] started MPI).
    pub fn current() -> Ranks {
        RANKS.get().copied().unwrap_or(Ranks::ONE)
    }

    /// Whether this process is one of several ranks.
    pub fn is_parallel(self) -> bool {
        self.size > 1
    }

    /// Whether this process prints (rank 0).
    pub fn is_root(self) -> bool {
        self.rank == 0
    }

    /// The shard this rank runs: rank r of R is shard r + 1 of R (`Shard::new(r, R)`).
    pub fn shard(self) -> Shard {
        Shard::new(self.rank, self.size).unwrap_or(Shard::WHOLE)
    }

    /// The shard a command runs: its `--shard`, or under MPI the rank's; both at once is an
    /// error (an MPI job is already split).
    pub fn shard_of(self, flag: Option<Shard>) -> Result<Shard, CliError> {
        match (flag, self.is_parallel()) {
            (Some(_), true) => Err(CliError::input("--shard: not under MPI (the ranks are the shards)")),
            (Some(s), false) => Ok(s),
            (None, _) => Ok(self.shard()),
        }
    }

    /// Every rank's `part`, in rank order, on rank 0 (`Some`); `None` on the other ranks. With
    /// one process, `Some(vec![part])`.
    pub fn gather(self, part: Vec<u8>) -> Result<Option<Vec<Vec<u8>>>, CliError> {
        if !self.is_parallel() {
            return Ok(Some(vec![part]));
        }
        gather_mpi(self, part)
    }
}

#[cfg(feature = "mpi")]
fn gather_mpi(ranks: Ranks, part: Vec<u8>) -> Result<Option<Vec<Vec<u8>>>, CliError> {
    use mpi::datatype::PartitionMut;
    use mpi::topology::{Communicator, SimpleCommunicator};
    use mpi::traits::Root;
    let world = SimpleCommunicator::world();
    let root = world.process_at_rank(0);
    // MPI counts are C ints: a part of 2 GiB or more cannot be sent in one gather.
    let len = i32::try_from(part.len())
        .map_err(|_| CliError::Internal(format!("rank {}: a part of {} bytes is too large", ranks.rank, part.len())))?;
    if !ranks.is_root() {
        root.gather_into(&len);
        root.gather_varcount_into(&part[..]);
        return Ok(None);
    }
    let mut counts = vec![0i32; world.size() as usize];
    root.gather_into_root(&len, &mut counts[..]);
    let mut displs = Vec::with_capacity(counts.len());
    let mut total: i64 = 0;
    for &c in &counts {
        displs.push(i32::try_from(total).map_err(|_| CliError::Internal("the parts exceed 2 GiB together".into()))?);
        total += i64::from(c);
    }
    let mut all = vec![0u8; total as usize];
    {
        let mut partition = PartitionMut::new(&mut all[..], &counts[..], &displs[..]);
        root.gather_varcount_into_root(&part[..], &mut partition);
    }
    Ok(Some(counts.iter().zip(&displs).map(|(&c, &d)| all[d as usize..(d + c) as usize].to_vec()).collect()))
}

#[cfg(not(feature = "mpi"))]
fn gather_mpi(_: Ranks, _: Vec<u8>) -> Result<Option<Vec<Vec<u8>>>, CliError> {
    Err(CliError::Internal("several ranks, but this gdisph was built without the mpi feature".into()))
}

/// Whether an MPI launcher started this process.
#[cfg(feature = "mpi")]
fn launched_by_mpi() -> bool {
    ["OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK"].iter().any(|v| std::env::var_os(v).is_some())
}

/// Starts MPI when an MPI launcher started this process; the returned guard finalises it when
/// dropped (after the command, before the process exits).
#[cfg(feature = "mpi")]
pub fn init() -> Option<mpi::environment::Universe> {
    use mpi::topology::Communicator;
    if !launched_by_mpi() {
        return None;
    }
    let universe = mpi::initialize()?;
    let world = universe.world();
    let _ = RANKS.set(Ranks { rank: world.rank() as u64, size: world.size() as u64 });
    Some(universe)
}

/// Without the `mpi` feature there is nothing to start.
#[cfg(not(feature = "mpi"))]
pub fn init() -> Option<()> {
    None
}

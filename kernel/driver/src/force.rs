//! The force pass for the active particles: the scheme's pair force summed over every
//! neighbour j with |r_ij| < max(H_i, H_j), with the neighbours' current (fresh or
//! predicted) states.
//!
//! A pair both of whose particles are active is evaluated once, by its lower index, with
//! [`Scheme::force_pair`] (one Riemann solve and one pair of kernel gradients for both sides,
//! as SWIFT's symmetric interactions do): in a blast wave's time bins most pairs are of two
//! active particles (86 % of them in 3D Sedov at 32³). The higher index's share is sent back
//! and added after its own sum, in the senders' order, so that the result does not depend on
//! the thread count.
//!
//! A scheme that [heats by pairs](Scheme::heats_by_pairs) has every evaluated pair's heating
//! listed, with the time since the pair was last evaluated (now − the later of the two steps'
//! starts), for [`pair_heat::deliver`](crate::pair_heat::deliver) once the new bins are known
//! (docs/equations.md §7.8).

use crate::density::NeighbourLists;
use crate::error::DriverError;
use crate::neighbours::Neighbours;
use crate::pair_heat::{Heated, HeatedPair, HeatedPiece};
use crate::state::{ActiveSlots, Owners, Particles, take_exact};
use crate::timeline::{Tick, TimeLine};
use gdisph_kernel::kernels::Kernel;
use gdisph_kernel::schemes::{Force, Pair, Scheme, SchemeVisitor, Side};
use gdisph_kernel::{Real, Vector};
use rayon::prelude::*;

/// One active particle's force-pass result.
#[derive(Clone, Copy, Debug)]
pub struct ForceSum<T, const D: usize> {
    /// dv/dt, du/dt and the largest pair signal velocity.
    pub force: Force<T, D>,
    /// The finest and the coarsest bin among the neighbours (for the limiter).
    pub finest_neighbour: u8,
    /// See `finest_neighbour`.
    pub coarsest_neighbour: u8,
    /// Pair terms summed into `force` (a pair of two active particles gives one to each).
    pub pairs: u64,
}

/// The force pass's results: one sum per active particle, and, for a scheme that heats by
/// pairs, every evaluated pair's heating in a deterministic order, as the pieces listed them
/// (not copied into one list: that copy was the pass's largest serial part), each piece's
/// listed for the threads that will deliver them.
pub type ForcePass<T, const D: usize> = (Vec<ForceSum<T, D>>, Heated<T>);

/// The event the force pass evaluates: it tells the time each pair has gone unevaluated, for a
/// scheme that heats by pairs.
#[derive(Clone, Copy, Debug)]
pub struct PairClock<'a> {
    /// The time line.
    pub line: &'a TimeLine,
    /// This event's tick.
    pub now: Tick,
}

/// A view of particle k for the scheme.
#[inline(always)]
pub fn side<T: Real, const D: usize>(p: &Particles<T, D>, k: usize, gradients: bool) -> Side<'_, T, D> {
    Side {
        particle: &p.work[k],
        derived: &p.derived[k],
        gradients: if gradients { Some(&p.gradients[k]) } else { None },
    }
}

/// The active particles handled at once per worker thread: bounds the memory of the shares
/// sent back (≈ 50 bytes per pair of two active particles, ≈ 1 kB per active particle in 3D)
/// to a few MB per thread while leaving each chunk enough work for every thread.
const CHUNK_PER_THREAD: usize = 2048;

/// The active particles one task sums in turn, into one set of buffers: a buffer per particle
/// cost a dozen allocations per update as the shares grew (5 % of a Sedov run), while pieces
/// this small still balance the load of a chunk across the threads.
const PIECE: usize = 32;

/// A worker's reused buffer of candidate neighbours (index, r_ij, |r_ij|²).
type Candidates<T, const D: usize> = Vec<(usize, Vector<T, D>, T)>;

/// One piece's results: the sums of its particles in order, the shares sent back to active
/// partners (slot, force), listed for the owners of the slots, and the pair heatings.
type Piece<T, const D: usize> = (Vec<ForceSum<T, D>>, Vec<Vec<(usize, Force<T, D>)>>, HeatedPiece<T>);

/// The summed pair forces on every particle of `active` (in increasing index order, as the
/// event loop makes it; `slots` its [`ActiveSlots`]), `supports` the current support radii, at
/// the event `clock`. The pairs are those of a scan of the cells, taken from the density
/// pass's `lists` when they reach the pair partners ([`NeighbourLists::pair_candidates`]).
///
/// The pass is compiled for the [concrete](Scheme::concrete) scheme behind `scheme`: compiled
/// for a run-time choice, the per-pair code held every scheme's force at once.
#[allow(clippy::too_many_arguments)]
pub fn force_pass<T: Real, const D: usize, K: Kernel<T, D>, S: Scheme<T, D>>(
    kernel: &K,
    scheme: &S,
    neighbours: &Neighbours<T, D>,
    lists: Option<&NeighbourLists>,
    p: &Particles<T, D>,
    supports: &[T],
    active: &[u32],
    slots: &ActiveSlots,
    clock: PairClock<'_>,
) -> Result<ForcePass<T, D>, DriverError> {
    scheme.concrete(Pass { kernel, neighbours, lists, p, supports, active, slots, clock })
}

/// [`force_pass`]'s arguments but the scheme.
struct Pass<'a, T, const D: usize, K> {
    kernel: &'a K,
    neighbours: &'a Neighbours<T, D>,
    lists: Option<&'a NeighbourLists>,
    p: &'a Particles<T, D>,
    supports: &'a [T],
    active: &'a [u32],
    slots: &'a ActiveSlots,
    clock: PairClock<'a>,
}

impl<T: Real, const D: usize, K: Kernel<T, D>> SchemeVisitor<T, D> for Pass<'_, T, D, K> {
    type Output = Result<ForcePass<T, D>, DriverError>;

    /// [`force_pass`] for a concrete scheme.
    fn visit<S: Scheme<T, D>>(self, scheme: &S) -> Self::Output {
        let Pass { kernel, neighbours, lists, p, supports, active, slots, clock } = self;
        debug_assert!(active.windows(2).all(|w| w[0] < w[1]), "active particles in increasing order");
        let gradients = scheme.needs_gradients();
        let heats = scheme.heats_by_pairs();
        // Both particles were active at the later of their steps' starts, and neither since.
        let half_before =
            |i: usize, j: usize| T::lit(0.5 * clock.line.interval(p.steps[i].t0.max(p.steps[j].t0), clock.now));
        let mut sums = Vec::with_capacity(active.len());
        let owners = Owners::new(p.len(), rayon::current_num_threads());
        let slot_owners = Owners::new(active.len(), rayon::current_num_threads());
        let mut heated = Vec::new();
        let one = |i: usize, candidates: &mut Candidates<T, D>, (sums, sent, given): &mut Piece<T, D>| {
            let me = side(p, i, gradients);
            let mut sum = ForceSum {
                force: Force { v_sig: p.derived[i].sound_speed, ..Force::default() },
                finest_neighbour: 0,
                coarsest_neighbour: u8::MAX,
                pairs: 0,
            };
            let mut error = None;
            let listed = lists.and_then(|l| l.pair_candidates(slots.slot(i).expect("i is active")));
            let each = |j: usize, d: Vector<T, D>| {
                let b = p.steps[j].bin;
                sum.finest_neighbour = sum.finest_neighbour.max(b);
                sum.coarsest_neighbour = sum.coarsest_neighbour.min(b);
                sum.pairs += 1;
                let to = slots.slot(j);
                if error.is_some() || (to.is_some() && j < i) {
                    // j, active and lower, evaluates this pair and sends i its share.
                    return;
                }
                let pair = Pair::new(d);
                let them = side(p, j, gradients);
                let result = match to {
                    None => scheme.force(kernel, &me, &them, &pair).map(|f| (f, None)),
                    Some(to) => scheme.force_pair(kernel, &me, &them, &pair).map(|(f, g)| (f, Some((to, g)))),
                };
                match result {
                    Ok((f, share)) => {
                        sum.force.accumulate(&f);
                        if let Some((to, g)) = share {
                            sent[slot_owners.of(to)].push((to, g));
                        }
                        if heats {
                            let half_before = half_before(i, j);
                            given.push(&owners, HeatedPair { i: i as u32, j: j as u32, rate: f.du_pair, half_before });
                        }
                    }
                    Err(source) => error = Some(DriverError::Scheme { id: p.ids[i], source }),
                }
            };
            match listed {
                Some(listed) => neighbours.for_each_pair_listed(&p.positions, supports, i, listed, each),
                None => neighbours.for_each_pair_buffered(&p.positions, supports, i, candidates, each),
            }
            sums.push(sum);
            error.map_or(Ok(()), Err::<(), DriverError>)
        };
        let mut received = vec![Force::<T, D>::default(); active.len()];
        for chunk in active.chunks(CHUNK_PER_THREAD * rayon::current_num_threads()) {
            let pieces: Vec<Result<Piece<T, D>, DriverError>> = chunk
                .par_chunks(PIECE)
                .map_init(
                    || (Vec::new(), (Vec::new(), vec![Vec::new(); slot_owners.count()], HeatedPiece::new(&owners))),
                    |(candidates, scratch), piece| {
                        // Summed into the worker's buffers and copied out at their final
                        // lengths: grown from empty per piece, the lists cost a dozen
                        // reallocations each.
                        for &i in piece {
                            one(i as usize, candidates, scratch)?;
                        }
                        let (sums, sent, given) = scratch;
                        Ok((core::mem::take(sums), sent.iter_mut().map(take_exact).collect(), given.take_exact()))
                    },
                )
                .collect();
            let pieces = pieces.into_iter().collect::<Result<Vec<_>, _>>()?;
            // Each owner of a range of slots adds the shares sent to it, in the pieces' order.
            slot_owners.split_mut(&mut received).into_par_iter().enumerate().for_each(|(k, mine)| {
                let first = slot_owners.range(k).start;
                for (_, sent, _) in &pieces {
                    for (to, g) in &sent[k] {
                        mine[to - first].accumulate(g);
                    }
                }
            });
            for (piece_sums, _, given) in pieces {
                sums.extend(piece_sums);
                if !given.is_empty() {
                    heated.push(given);
                }
            }
        }
        for (sum, r) in sums.iter_mut().zip(&received) {
            sum.force.accumulate(r);
        }
        Ok((sums, Heated { owners, pieces: heated }))
    }
}

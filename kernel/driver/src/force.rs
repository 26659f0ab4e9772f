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
//! A scheme that [heats by pairs](Scheme::heats_by_pairs) has that heating applied as an
//! amount, not a rate (docs/equations.md §7.8): each evaluated pair adds du_pair × τ_ij to
//! the u of both its particles, the inactive partner's too, τ_ij the time since the pair was
//! last evaluated (now − the later of the two steps' starts). Over any time both particles of
//! a pair have then received the pair's heating for the same intervals, whatever their bins.

use crate::error::DriverError;
use crate::neighbours::Neighbours;
use crate::state::{ActiveSlots, Particles};
use crate::timeline::{Tick, TimeLine};
use gdisph_kernel::Real;
use gdisph_kernel::kernels::Kernel;
use gdisph_kernel::schemes::{Force, Pair, Scheme, Side};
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
    /// The pairs' heating delivered at this event (per unit mass), Σ_j du_pair,ij τ_ij.
    pub pair_heat: T,
}

/// The force pass's results: one sum per active particle, and the pairs' heating (per unit
/// mass) delivered to inactive particles, in a deterministic order, to be added to their u.
pub type ForcePass<T, const D: usize> = (Vec<ForceSum<T, D>>, Vec<(u32, T, u32)>);

/// What tells the time each pair has gone unevaluated, for a scheme that heats by pairs.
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

/// The summed pair forces on every particle of `active` (in increasing index order, as the
/// event loop makes it; `slots` its [`ActiveSlots`]), `supports` the current support radii;
/// `clock` is needed when the scheme heats by pairs (without it no pair heating is applied).
#[allow(clippy::too_many_arguments)]
pub fn force_pass<T: Real, const D: usize, K: Kernel<T, D>, S: Scheme<T, D>>(
    kernel: &K,
    scheme: &S,
    neighbours: &Neighbours<T, D>,
    p: &Particles<T, D>,
    supports: &[T],
    active: &[u32],
    slots: &ActiveSlots,
    clock: Option<PairClock<'_>>,
) -> Result<ForcePass<T, D>, DriverError> {
    debug_assert!(active.windows(2).all(|w| w[0] < w[1]), "active particles in increasing order");
    let gradients = scheme.needs_gradients();
    let clock = clock.filter(|_| scheme.heats_by_pairs());
    // τ_ij: both particles were active at the later of their steps' starts, and neither since.
    let unevaluated = |i: usize, j: usize| match clock {
        Some(e) => T::lit(e.line.interval(p.steps[i].t0.max(p.steps[j].t0), e.now)),
        None => T::zero(),
    };
    let mut sums = Vec::with_capacity(active.len());
    let mut received = vec![(Force::<T, D>::default(), T::zero()); active.len()];
    let mut to_inactive = Vec::new();
    for chunk in active.chunks(CHUNK_PER_THREAD * rayon::current_num_threads()) {
        type Own<T, const D: usize> = (ForceSum<T, D>, Vec<(usize, Force<T, D>, T)>, Vec<(u32, T, u32)>);
        let own: Vec<Result<Own<T, D>, DriverError>> = chunk
            .par_iter()
            .map(|&i| {
                let i = i as usize;
                let me = side(p, i, gradients);
                let mut sum = ForceSum {
                    force: Force { v_sig: p.derived[i].sound_speed, ..Force::default() },
                    finest_neighbour: 0,
                    coarsest_neighbour: u8::MAX,
                    pairs: 0,
                    pair_heat: T::zero(),
                };
                let mut sent = Vec::new();
                let mut given = Vec::new();
                let mut error = None;
                neighbours.for_each_pair(&p.positions, supports, i, |j, d| {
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
                            let tau = if clock.is_some() { unevaluated(i, j) } else { T::zero() };
                            sum.pair_heat += f.du_pair * tau;
                            match share {
                                Some((to, g)) => sent.push((to, g, g.du_pair * tau)),
                                None if clock.is_some() => given.push((j as u32, f.du_pair * tau, i as u32)),
                                None => {}
                            }
                        }
                        Err(source) => error = Some(DriverError::Scheme { id: p.ids[i], source }),
                    }
                });
                match error {
                    Some(e) => Err(e),
                    None => Ok((sum, sent, given)),
                }
            })
            .collect();
        for r in own {
            let (sum, sent, given) = r?;
            sums.push(sum);
            for (to, g, e) in sent {
                received[to].0.accumulate(&g);
                received[to].1 += e;
            }
            to_inactive.extend(given);
        }
    }
    for (sum, (r, e)) in sums.iter_mut().zip(&received) {
        sum.force.accumulate(r);
        sum.pair_heat += *e;
    }
    Ok((sums, to_inactive))
}

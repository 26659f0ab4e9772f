//! The particle arrays: what the density and force passes read (current positions, predicted
//! velocities and energies, the density-pass results) and what the integrator carries between
//! a particle's active times.

use crate::timeline::Tick;
use gdisph_kernel::schemes::{Derived, Gradients, Particle};
use gdisph_kernel::{Real, Vector};
use rayon::prelude::*;

/// What the integrator carries for one particle over its current step [t0, t1]
/// (docs/equations.md §7.2).
#[derive(Clone, Copy, Debug)]
pub struct Step<T, const D: usize> {
    /// The drift velocity: v(t0) plus the first half-kick, v(t0) + a·`kick`.
    pub v_half: Vector<T, D>,
    /// u(t0) plus the first half-kick.
    pub u_half: T,
    /// dv/dt at t0.
    pub a: Vector<T, D>,
    /// du/dt at t0.
    pub du: T,
    /// The length of the first half-kick (half the step planned at t0).
    pub kick: T,
    /// u(t0), the base of the energy-weight prediction.
    pub u0: T,
    /// h at t0, the base of the smoothing-length prediction.
    pub h0: T,
    /// Where the step started.
    pub t0: Tick,
    /// Where it ends: the particle is active there (earlier than planned after a wake-up).
    pub t1: Tick,
    /// The step's bin.
    pub bin: u8,
}

impl<T: Real, const D: usize> Default for Step<T, D> {
    fn default() -> Self {
        Self {
            v_half: Vector::zero(),
            u_half: T::zero(),
            a: Vector::zero(),
            du: T::zero(),
            kick: T::zero(),
            u0: T::zero(),
            h0: T::zero(),
            t0: 0,
            t1: 0,
            bin: 0,
        }
    }
}

/// All particle arrays, in one order (the cell order of the last neighbour-grid build).
#[derive(Clone, Debug)]
pub struct Particles<T, const D: usize> {
    /// The positions, drifted to now (a copy of `work`'s, contiguous for the neighbour
    /// search); between two grid builds they may leave the periodic box by up to the drift.
    pub positions: Vec<Vector<T, D>>,
    /// What the passes read: positions drifted to now, velocities and u predicted to now,
    /// h solved (active) or predicted (inactive).
    pub work: Vec<Particle<T, D>>,
    /// The density-pass results, fresh (active) or predicted (inactive).
    pub derived: Vec<Derived<T>>,
    /// The density-pass results at each particle's t0, the base of the predictions.
    pub fresh: Vec<Derived<T>>,
    /// ∇ρ, ∇P, ∇v at each particle's last active time (second-order schemes only).
    pub gradients: Vec<Gradients<T, D>>,
    /// The integrator's state.
    pub steps: Vec<Step<T, D>>,
    /// Particle ids.
    pub ids: Vec<u64>,
}

impl<T: Real, const D: usize> Particles<T, D> {
    /// The arrays of `particles` (with `ids`), everything else zero.
    pub fn new(particles: Vec<Particle<T, D>>, ids: Vec<u64>, gradients: bool) -> Self {
        let n = particles.len();
        Self {
            positions: particles.iter().map(|p| p.position).collect(),
            work: particles,
            derived: vec![Derived::default(); n],
            fresh: vec![Derived::default(); n],
            gradients: if gradients { vec![Gradients::default(); n] } else { Vec::new() },
            steps: vec![Step::default(); n],
            ids,
        }
    }

    /// The number of particles.
    pub fn len(&self) -> usize {
        self.work.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.work.is_empty()
    }

    /// Reorders every array so that the k-th particle is the `order[k]`-th one.
    pub fn permute(&mut self, order: &[u32]) {
        fn apply<X: Copy + Send + Sync>(v: &mut Vec<X>, order: &[u32]) {
            if !v.is_empty() {
                *v = order.par_iter().map(|&i| v[i as usize]).collect();
            }
        }
        apply(&mut self.positions, order);
        apply(&mut self.work, order);
        apply(&mut self.derived, order);
        apply(&mut self.fresh, order);
        apply(&mut self.gradients, order);
        apply(&mut self.steps, order);
        apply(&mut self.ids, order);
    }
}

/// Contiguous index ranges over n items (particles, or active slots), one per thread, each owned
/// by one thread: what is added to an item is added by its range's thread alone, in a fixed
/// order, so that sums do not depend on the thread count.
#[derive(Clone, Debug)]
pub struct Owners {
    /// Owner k has the particles `bounds[k]..bounds[k + 1]`.
    bounds: Vec<usize>,
}

impl Owners {
    /// `count` (at least one) ranges of about equal length over `n` items.
    pub fn new(n: usize, count: usize) -> Self {
        let count = count.max(1);
        Self { bounds: (0..=count).map(|k| n * k / count).collect() }
    }

    /// How many ranges.
    pub fn count(&self) -> usize {
        self.bounds.len() - 1
    }

    /// The owner of item `x`.
    #[inline(always)]
    pub fn of(&self, x: usize) -> usize {
        match self.count() {
            1 => 0,
            2 => (x >= self.bounds[1]) as usize,
            c => self.bounds[1..c].partition_point(|&b| b <= x),
        }
    }

    /// Owner k's items.
    pub fn range(&self, k: usize) -> core::ops::Range<usize> {
        self.bounds[k]..self.bounds[k + 1]
    }

    /// `data` (one entry per item) cut into the owners' ranges, in order.
    pub fn split_mut<'a, X>(&self, data: &'a mut [X]) -> Vec<&'a mut [X]> {
        debug_assert_eq!(data.len(), self.bounds[self.count()]);
        split_at_starts(data, &self.bounds[..self.count()])
    }
}

/// The entries of `buffer` in a vector of their exact length, leaving `buffer` empty with its
/// capacity: a worker's buffer reused over many small pieces costs one allocation per piece
/// instead of the dozen a vector grown from empty takes.
pub fn take_exact<X: Clone>(buffer: &mut Vec<X>) -> Vec<X> {
    let out = buffer.to_vec();
    buffer.clear();
    out
}

/// `data` cut into consecutive pieces, piece k from `starts[k]` (increasing, the first 0) to the
/// next start (the last to the end).
pub fn split_at_starts<'a, X>(mut data: &'a mut [X], starts: &[usize]) -> Vec<&'a mut [X]> {
    debug_assert!(starts.first() == Some(&0) && starts.windows(2).all(|w| w[0] <= w[1]));
    let ends = starts.iter().skip(1).copied().chain([data.len()]);
    starts
        .iter()
        .zip(ends)
        .map(|(&start, end)| {
            let (piece, rest) = core::mem::take(&mut data).split_at_mut(end - start);
            data = rest;
            piece
        })
        .collect()
}

/// Where to cut the particle arrays so that each chunk of `chunk` particles of `active` (in
/// increasing index order) has a piece of its own ([`split_at_starts`]): a piece runs from its
/// chunk's first index (0 for the first) to the next chunk's, so the chunks can be updated in
/// parallel.
pub fn active_chunk_starts(active: &[u32], chunk: usize) -> Vec<usize> {
    core::iter::once(0).chain(active.chunks(chunk.max(1)).skip(1).map(|c| c[0] as usize)).collect()
}

/// Where each particle stands in the list of the active ones (`None` when inactive): assigned
/// once per evaluation, it tells the density pass which partners are inactive and the force pass
/// where to send an active partner's share. One value serves the whole run: each assignment
/// clears the previous list's entries and sets the new list's, O(active) per event instead of
/// filling N entries.
#[derive(Clone, Debug, Default)]
pub struct ActiveSlots {
    slots: Vec<u32>,
    /// The list the slots were assigned from.
    active: Vec<u32>,
}

impl ActiveSlots {
    const INACTIVE: u32 = u32::MAX;

    /// The slots of the `n` particles with `active` (indices, each at most once) active.
    pub fn new(n: usize, active: &[u32]) -> Self {
        let mut slots = Self::default();
        slots.assign(n, active);
        slots
    }

    /// Makes these the slots of `n` particles with `active` active: the previous list's entries
    /// are cleared first, and the array is refilled only when `n` has changed.
    pub fn assign(&mut self, n: usize, active: &[u32]) {
        for &i in &self.active {
            self.slots[i as usize] = Self::INACTIVE;
        }
        if self.slots.len() != n {
            self.slots.clear();
            self.slots.resize(n, Self::INACTIVE);
        }
        debug_assert!(self.slots.iter().all(|&s| s == Self::INACTIVE), "entries left active");
        for (k, &i) in active.iter().enumerate() {
            self.slots[i as usize] = k as u32;
        }
        self.active.clear();
        self.active.extend_from_slice(active);
    }

    /// Particle j's position in the active list, if it is active.
    #[inline(always)]
    pub fn slot(&self, j: usize) -> Option<usize> {
        let s = self.slots[j];
        (s != Self::INACTIVE).then_some(s as usize)
    }

    /// Whether particle j is active.
    #[inline(always)]
    pub fn is_active(&self, j: usize) -> bool {
        self.slots[j] != Self::INACTIVE
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slots_assigned_over_earlier_ones_equal_fresh_ones() {
        let n = 50;
        let mut slots = ActiveSlots::default();
        for active in [vec![3u32, 7, 8, 49], vec![0, 7], vec![], (0..50).collect(), vec![12]] {
            slots.assign(n, &active);
            assert_eq!(slots.slots, ActiveSlots::new(n, &active).slots);
            assert!((0..n).all(|j| slots.is_active(j) == active.contains(&(j as u32))));
        }
        // Another particle count refills the array.
        slots.assign(3, &[1]);
        assert_eq!(slots.slots, ActiveSlots::new(3, &[1]).slots);
    }

    #[test]
    fn each_item_has_one_owner_whose_range_holds_it() {
        for (n, count) in [(1, 1), (5, 2), (7, 3), (1000, 2), (1001, 7), (3, 8)] {
            let owners = Owners::new(n, count);
            assert_eq!(owners.range(0).start, 0);
            assert_eq!(owners.range(owners.count() - 1).end, n);
            for x in 0..n {
                let k = owners.of(x);
                assert!(owners.range(k).contains(&x), "n {n}, {count} owners: item {x} given to {k}");
            }
        }
    }

    #[test]
    fn the_pieces_cut_at_the_active_chunks_hold_each_chunk_and_cover_the_array() {
        let n = 100;
        for (active, chunk) in
            [(vec![], 4), (vec![0u32], 4), (vec![3, 4, 9, 10, 50, 51, 52, 99], 3), ((0..100).collect(), 7)]
        {
            let mut data: Vec<usize> = (0..n).collect();
            let starts = active_chunk_starts(&active, chunk);
            let pieces = split_at_starts(&mut data, &starts);
            assert_eq!(pieces.len(), active.len().div_ceil(chunk).max(1));
            assert_eq!(pieces.iter().map(|p| p.len()).sum::<usize>(), n, "the pieces cover the array");
            for ((&first, piece), c) in starts.iter().zip(&pieces).zip(active.chunks(chunk)) {
                assert!(piece.iter().enumerate().all(|(k, &x)| x == first + k), "a piece starts at its first index");
                assert!(c.iter().all(|&i| (first..first + piece.len()).contains(&(i as usize))), "its chunk is in it");
            }
        }
    }
}

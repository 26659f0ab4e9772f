//! The pair heating of a scheme that [heats by pairs](gdisph_kernel::schemes::Scheme::heats_by_pairs)
//! (docs/equations.md §7.8): each pair the force pass evaluates at tick t heats both of its
//! particles by u̇_pair,ij × ½(τ_before + τ_after), τ_before the time since the pair was last
//! evaluated and τ_after the time to its next evaluation, the earlier of the two particles' step
//! ends once the active ones have their new bins. That is the kick's own weight on a rate taken
//! at t (the second half of the step that ends, the first half of the one that starts), so with
//! one step for all the pair heating is integrated exactly as the particles' own rates are and
//! total energy is conserved to round-off; with time bins both particles of a pair are heated
//! for the same times, whatever their bins.

use crate::config::Defaults;
use crate::kick::U_FLOOR;
use crate::state::{ActiveSlots, Owners, Particles, Step, split_at_starts, take_exact};
use crate::timeline::{Tick, TimeLine};
use gdisph_kernel::Real;
use rayon::prelude::*;

/// One evaluated pair's heating: `i` is active (it evaluated the pair), `j` active or not.
#[derive(Clone, Copy, Debug)]
pub struct HeatedPair<T> {
    /// The evaluating (active) particle.
    pub i: u32,
    /// Its partner.
    pub j: u32,
    /// u̇_pair,ij, the same for both.
    pub rate: T,
    /// ½ τ_before.
    pub half_before: T,
}

/// What the delivery did besides heating the active particles.
#[derive(Clone, Debug, Default)]
pub struct Delivered<T> {
    /// The heating of each active particle (per unit mass), in the order of the active list:
    /// (the part before now, which joins u at now; the part after, which joins the first
    /// half-kick), as a rate's two halves do in the kick.
    pub active: Vec<(T, T)>,
    /// Inactive particles heated by more than [`Defaults::PAIR_HEAT_SYNC`] of their u, with
    /// the bin their heater allows them ([`Defaults::PAIR_HEAT_GAP`] coarser than its new one).
    pub to_wake: Vec<(usize, u8)>,
    /// Inactive particles whose u was held at [`U_FLOOR`] of its value.
    pub floor_hits: u64,
}

impl<T: Real> Delivered<T> {
    /// No heating for any of `active` particles.
    pub fn nothing(active: usize) -> Self {
        Self { active: vec![(T::zero(), T::zero()); active], ..Self::default() }
    }
}

/// Below this many heated pairs an event's delivery runs on one thread.
const PARALLEL_PAIRS: usize = 1 << 14;

/// The pairs one piece of the force pass heated, listed for the owners of their particles: a
/// pair is in the list of each owner of one of its two particles, in the order of evaluation,
/// so that each owner reads only the pairs that heat its particles.
#[derive(Clone, Debug)]
pub struct HeatedPiece<T> {
    lists: Vec<Vec<HeatedPair<T>>>,
}

impl<T: Copy> HeatedPiece<T> {
    /// No pairs yet, for `owners`.
    pub fn new(owners: &Owners) -> Self {
        Self { lists: vec![Vec::new(); owners.count()] }
    }

    /// Lists `pair` for the owners of its particles.
    #[inline(always)]
    pub fn push(&mut self, owners: &Owners, pair: HeatedPair<T>) {
        let (a, b) = (owners.of(pair.i as usize), owners.of(pair.j as usize));
        self.lists[a].push(pair);
        if b != a {
            self.lists[b].push(pair);
        }
    }

    /// The pairs listed so far, in lists of their exact lengths, leaving these lists empty
    /// (with their capacity).
    pub fn take_exact(&mut self) -> Self {
        Self { lists: self.lists.iter_mut().map(take_exact).collect() }
    }

    /// Whether no pair was listed.
    pub fn is_empty(&self) -> bool {
        self.lists.iter().all(Vec::is_empty)
    }
}

/// The pairs a force pass heated, in its pieces' order, and the owners they are listed for.
#[derive(Clone, Debug)]
pub struct Heated<T> {
    /// The index ranges the pieces list their pairs for.
    pub owners: Owners,
    /// The pieces that heated a pair.
    pub pieces: Vec<HeatedPiece<T>>,
}

impl<T: Copy> Heated<T> {
    /// Whether no pair was heated.
    pub fn is_empty(&self) -> bool {
        self.pieces.is_empty()
    }

    /// How many pair heatings (a pair between two owners counted for both).
    fn listed(&self) -> usize {
        self.pieces.iter().flat_map(|p| &p.lists).map(Vec::len).sum()
    }
}

/// Delivers the `heated` pairs (`slots` the force pass's [`ActiveSlots`]) at tick `now`: the
/// active particles (`active`, in index order, with their new `bins` and step ends `t1`) get
/// their heating in [`Delivered::active`]; an inactive partner's joins its u at once (its
/// prediction and its next kick start from `u_half`).
///
/// Every particle receives its pairs' heatings in the force pass's order of the pairs, whatever
/// the threads: the owner of its index range applies them, walking its own list of each piece
/// in the pieces' order, so the sums are the one-thread sums bit for bit; the owners run in
/// parallel when there are enough pairs, each reading only the pairs that heat its particles.
pub fn deliver<T: Real, const D: usize>(
    heated: &Heated<T>,
    slots: &ActiveSlots,
    p: &mut Particles<T, D>,
    line: &TimeLine,
    now: Tick,
    (active, bins, t1): (&[u32], &[u8], &[Tick]),
) -> Delivered<T> {
    debug_assert!(active.windows(2).all(|w| w[0] < w[1]), "the active list is in index order");
    let mut out = Delivered::nothing(active.len());
    let owners = &heated.owners;
    let steps = &mut p.steps;
    let at = Clock { line, now, t1 };
    if owners.count() == 1 || heated.listed() < PARALLEL_PAIRS {
        // One owner of everything walks the lists in turn: each particle's heatings are all
        // in its own range's list, in order.
        let mut owner = Owner::new(0, steps, &mut out.active, 0);
        for k in 0..owners.count() {
            owner.walk(heated, k, owners.range(k), (&at, slots, bins), &[]);
        }
        (out.to_wake, out.floor_hits) = (owner.to_wake, owner.floor_hits);
        return out;
    }
    // The step ends, for the owners to read their partners' while the partners' own owners
    // heat them (the delivery changes no step end).
    let ends: Vec<Tick> = steps.par_iter().map(|s| s.t1).collect();
    // The active slots of a contiguous index range are contiguous.
    let slot_starts: Vec<usize> =
        (0..owners.count()).map(|k| active.partition_point(|&i| (i as usize) < owners.range(k).start)).collect();
    let mut owned: Vec<Owner<'_, T, D>> = owners
        .split_mut(steps)
        .into_iter()
        .zip(split_at_starts(&mut out.active, &slot_starts))
        .enumerate()
        .map(|(k, (steps, slots))| Owner::new(owners.range(k).start, steps, slots, slot_starts[k]))
        .collect();
    owned.par_iter_mut().enumerate().for_each(|(k, owner)| {
        owner.walk(heated, k, owners.range(k), (&at, slots, bins), &ends);
    });
    for owner in owned {
        out.to_wake.extend(owner.to_wake);
        out.floor_hits += owner.floor_hits;
    }
    out
}

/// A pair's heating `h` as its two credits, the evaluating particle's first, each passed to
/// `f` with the index of the particle it is for.
#[inline]
fn credits<T: Real>(
    pair: &HeatedPair<T>,
    h: Heating<T>,
    slots: &ActiveSlots,
    bins: &[u8],
    mut f: impl FnMut(usize, Credit<T>),
) {
    let (i, j) = (pair.i as usize, pair.j as usize);
    f(i, Credit::Active { slot: h.slot_i as u32, before: h.before, after: h.after });
    f(
        j,
        match slots.slot(j) {
            Some(s) => Credit::Active { slot: s as u32, before: h.before, after: h.after },
            None => Credit::Inactive {
                j: pair.j,
                e: h.before + h.after,
                bin: bins[h.slot_i].saturating_sub(Defaults::PAIR_HEAT_GAP),
            },
        },
    );
}

/// A pair's heating of one of its particles.
#[derive(Clone, Copy)]
enum Credit<T> {
    /// Of an active particle, by slot: the parts before and after now.
    Active { slot: u32, before: T, after: T },
    /// Of an inactive particle, by index: the whole heating, and the bin its heater allows it.
    Inactive { j: u32, e: T, bin: u8 },
}

/// One pair's heating per unit mass before now (u̇_pair ½τ_before) and after it (u̇_pair
/// ½τ_after, to the earlier of the two step ends), with the evaluating particle's slot.
#[derive(Clone, Copy)]
struct Heating<T> {
    slot_i: usize,
    before: T,
    after: T,
}

/// What a pair's energies depend on besides the pair.
struct Clock<'a> {
    line: &'a TimeLine,
    now: Tick,
    /// The active particles' new step ends, by slot.
    t1: &'a [Tick],
}

impl Clock<'_> {
    /// The pair's [`Heating`], with `inactive_end(j)` the step end of an inactive partner j;
    /// `None` if the evaluating particle is not active (never).
    #[inline]
    fn energies<T: Real>(
        &self,
        pair: &HeatedPair<T>,
        slots: &ActiveSlots,
        inactive_end: impl Fn(usize) -> Tick,
    ) -> Option<Heating<T>> {
        let (i, j) = (pair.i as usize, pair.j as usize);
        let Some(si) = slots.slot(i) else {
            debug_assert!(false, "the evaluating particle {i} is active");
            return None;
        };
        let end_j = slots.slot(j).map_or_else(|| inactive_end(j), |s| self.t1[s]);
        let half_after = T::lit(0.5 * self.line.interval(self.now, self.t1[si].min(end_j)));
        Some(Heating { slot_i: si, before: pair.rate * pair.half_before, after: pair.rate * half_after })
    }
}

/// The particles of one index range `first..first + steps.len()` and their active slots
/// `slot0..slot0 + active.len()`, receiving their pairs' heatings.
struct Owner<'a, T, const D: usize> {
    first: usize,
    steps: &'a mut [Step<T, D>],
    slot0: usize,
    active: &'a mut [(T, T)],
    to_wake: Vec<(usize, u8)>,
    floor_hits: u64,
}

impl<'a, T: Real, const D: usize> Owner<'a, T, D> {
    fn new(first: usize, steps: &'a mut [Step<T, D>], active: &'a mut [(T, T)], slot0: usize) -> Self {
        Self { first, steps, slot0, active, to_wake: Vec::new(), floor_hits: 0 }
    }

    /// Applies the credits of list `list` of every piece of `heated` to the particles of
    /// `filter` (within this range), reading the step ends of the partners outside this range
    /// from `foreign_ends` (by index).
    fn walk(
        &mut self,
        heated: &Heated<T>,
        list: usize,
        filter: core::ops::Range<usize>,
        (at, slots, bins): (&Clock<'_>, &ActiveSlots, &[u8]),
        foreign_ends: &[Tick],
    ) {
        let range = self.first..self.first + self.steps.len();
        for pair in heated.pieces.iter().flat_map(|piece| &piece.lists[list]) {
            let end = |j: usize| if range.contains(&j) { self.steps[j - self.first].t1 } else { foreign_ends[j] };
            if let Some(h) = at.energies(pair, slots, end) {
                credits(pair, h, slots, bins, |x, c| {
                    if filter.contains(&x) {
                        self.apply(c);
                    }
                });
            }
        }
    }

    /// Applies one credit to its particle, which is this range's.
    #[inline]
    fn apply(&mut self, c: Credit<T>) {
        match c {
            Credit::Active { slot, before, after } => {
                let a = &mut self.active[slot as usize - self.slot0];
                a.0 += before;
                a.1 += after;
            }
            Credit::Inactive { j, e, bin } => {
                let u = &mut self.steps[j as usize - self.first].u_half;
                if e.abs() > T::lit(Defaults::PAIR_HEAT_SYNC) * *u {
                    self.to_wake.push((j as usize, bin));
                }
                self.floor_hits += add_pair_heat(u, e) as u64;
            }
        }
    }
}

/// Adds a pair heating `e` (per unit mass) to `u`, holding u at [`U_FLOOR`] of its value at
/// most, as a kick does; returns whether the floor held it.
#[inline]
pub fn add_pair_heat<T: Real>(u: &mut T, e: T) -> bool {
    let floor = T::lit(U_FLOOR) * *u;
    *u += e;
    let hit = *u < floor;
    if hit {
        *u = floor;
    }
    hit
}

#[cfg(test)]
mod tests {
    use super::*;
    use gdisph_kernel::Vector;
    use gdisph_kernel::schemes::Particle;

    /// A reproducible stream of numbers in [0, 1).
    fn uniform(state: &mut u64) -> f64 {
        *state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        (*state >> 11) as f64 / (1u64 << 53) as f64
    }

    #[test]
    fn two_threads_deliver_the_one_thread_heatings_bit_for_bit() {
        let n = 3000;
        let line = TimeLine::new(0.0, 1.0, 1e-3);
        let now = 64 * TimeLine::ticks(10);
        let mut seed = 7;
        let particles: Vec<Particle<f64, 3>> = (0..n)
            .map(|_| Particle { position: Vector::zero(), velocity: Vector::zero(), mass: 1.0, u: 1.0, h: 0.1 })
            .collect();
        let mut p = Particles::new(particles, (0..n as u64).collect(), false);
        for s in &mut p.steps {
            s.u_half = 0.5 + uniform(&mut seed);
            s.t1 = now + TimeLine::ticks(6 + (uniform(&mut seed) * 4.0) as u8);
        }
        let active: Vec<u32> = (0..n as u32).filter(|_| uniform(&mut seed) < 0.3).collect();
        let slots = ActiveSlots::new(n, &active);
        let bins: Vec<u8> = active.iter().map(|_| 8 + (uniform(&mut seed) * 4.0) as u8).collect();
        let ends: Vec<Tick> = bins.iter().map(|&b| line.step_end(now, b)).collect();
        // Pieces of active evaluators with partners anywhere (every piece reaches both
        // threads' ranges) or near them in index, as the cell order makes them (most pieces
        // reach one range only), heatings of both signs, some large enough to wake their
        // partner or to meet the floor.
        for spread in [2.0 * n as f64, 200.0] {
            let pairs: Vec<Vec<HeatedPair<f64>>> = active
                .chunks(32)
                .map(|piece| {
                    piece
                        .iter()
                        .flat_map(|&i| (0..40).map(move |k| (i, k)))
                        .map(|(i, _)| HeatedPair {
                            i,
                            j: (f64::from(i) + (uniform(&mut seed) - 0.5) * spread).clamp(0.0, (n - 1) as f64) as u32,
                            rate: (uniform(&mut seed) - 0.45) * 200.0,
                            half_before: uniform(&mut seed) * 1e-3,
                        })
                        .collect()
                })
                .collect();
            check_two_threads(&pairs, &p, &slots, &line, now, (&active, &bins, &ends));
        }
    }

    fn check_two_threads(
        pairs: &[Vec<HeatedPair<f64>>],
        p: &Particles<f64, 3>,
        slots: &ActiveSlots,
        line: &TimeLine,
        now: Tick,
        (active, bins, ends): (&[u32], &[u8], &[Tick]),
    ) {
        let run = |threads: usize| {
            // The pieces listed for one owner per thread, as the force pass lists them.
            let owners = Owners::new(p.len(), threads);
            let pieces = pairs
                .iter()
                .map(|piece| {
                    let mut listed = HeatedPiece::new(&owners);
                    piece.iter().for_each(|&pair| listed.push(&owners, pair));
                    listed
                })
                .collect();
            let heated = Heated { owners, pieces };
            assert!(heated.listed() > 2 * PARALLEL_PAIRS);
            let mut q = p.clone();
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            let out = pool.install(|| deliver(&heated, slots, &mut q, line, now, (active, bins, ends)));
            (out, q.steps.iter().map(|s| s.u_half.to_bits()).collect::<Vec<_>>())
        };
        let (one, u_one) = run(1);
        let (two, u_two) = run(2);
        assert_eq!(u_one, u_two, "the inactive partners' energies");
        let bits = |d: &Delivered<f64>| d.active.iter().map(|(a, b)| (a.to_bits(), b.to_bits())).collect::<Vec<_>>();
        assert_eq!(bits(&one), bits(&two), "the active particles' heatings");
        assert_eq!(one.floor_hits, two.floor_hits);
        assert!(one.floor_hits > 0 && !one.to_wake.is_empty(), "the test reaches the floor and wakes");
        // Each particle's wake-ups in the same order (across particles the order may differ,
        // and does not matter: each particle's bin is set by its own sequence).
        let by_particle = |d: &Delivered<f64>| {
            let mut w = d.to_wake.clone();
            w.sort_by_key(|&(j, _)| j);
            w
        };
        assert_eq!(by_particle(&one), by_particle(&two));
    }
}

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
use crate::state::{ActiveSlots, Particles, Step};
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

/// Below this many heated pairs an event's delivery runs as one pass on one thread.
const PARALLEL_PAIRS: usize = 1 << 14;

/// Delivers `pairs` (in pieces, as the force pass listed them, `slots` that pass's
/// [`ActiveSlots`]) at tick `now`: the active particles (`active`, in index order, with their
/// new `bins` and step ends `t1`) get their heating in [`Delivered::active`]; an inactive
/// partner's joins its u at once (its prediction and its next kick start from `u_half`).
///
/// Every particle receives its pairs' heatings in the order of `pairs`, whatever the threads:
/// the energies are computed in parallel over the pieces, then each thread adds those of the
/// particles of one contiguous index range (its active slots are contiguous too), reading the
/// pairs of every piece that reaches its range and keeping its own, so the sums are the
/// one-thread sums bit for bit.
pub fn deliver<T: Real, const D: usize>(
    pairs: &[Vec<HeatedPair<T>>],
    slots: &ActiveSlots,
    p: &mut Particles<T, D>,
    line: &TimeLine,
    now: Tick,
    (active, bins, t1): (&[u32], &[u8], &[Tick]),
) -> Delivered<T> {
    debug_assert!(active.windows(2).all(|w| w[0] < w[1]), "the active list is in index order");
    let mut out = Delivered::nothing(active.len());
    let total: usize = pairs.iter().map(Vec::len).sum();
    let owners = rayon::current_num_threads().min(total / PARALLEL_PAIRS).max(1);
    let steps = &mut p.steps;
    let at = Clock { line, now, t1 };
    if owners == 1 {
        let mut owner = Owner::new(0, steps, &mut out.active, 0);
        for pair in pairs.iter().flatten() {
            if let Some(h) = at.energies(pair, slots, owner.steps) {
                owner.add(pair, h, slots, bins);
            }
        }
        (out.to_wake, out.floor_hits) = (owner.to_wake, owner.floor_hits);
        return out;
    }
    // Each piece's energies, with the index range its pairs touch: an owner skips the pieces
    // outside its range (with the particles in cell order, most pieces lie in one range, so
    // each owner walks about its share of the pairs, not all of them).
    let energies: Vec<PieceEnergies<T>> = {
        let steps: &[Step<T, D>] = steps;
        pairs
            .par_iter()
            .map(|piece| {
                let (mut lo, mut hi) = (usize::MAX, 0);
                let e = piece
                    .iter()
                    .map(|pair| {
                        let (i, j) = (pair.i as usize, pair.j as usize);
                        (lo, hi) = (lo.min(i.min(j)), hi.max(i.max(j)));
                        at.energies(pair, slots, steps)
                    })
                    .collect();
                (e, lo..=hi)
            })
            .collect()
    };
    // Contiguous index ranges, and the active slots within each.
    let n = steps.len();
    let mut owned: Vec<Owner<'_, T, D>> = Vec::with_capacity(owners);
    let (mut rest_steps, mut rest_active) = (&mut steps[..], &mut out.active[..]);
    let (mut lo, mut s_lo) = (0, 0);
    for k in 1..=owners {
        let hi = n * k / owners;
        let s_hi = active.partition_point(|&i| (i as usize) < hi);
        let (a, b) = core::mem::take(&mut rest_steps).split_at_mut(hi - lo);
        let (c, d) = core::mem::take(&mut rest_active).split_at_mut(s_hi - s_lo);
        owned.push(Owner::new(lo, a, c, s_lo));
        (rest_steps, rest_active, lo, s_lo) = (b, d, hi, s_hi);
    }
    owned.par_iter_mut().for_each(|owner| {
        let range = owner.first..owner.first + owner.steps.len();
        for (piece, (e, touched)) in pairs.iter().zip(&energies) {
            if *touched.end() < range.start || *touched.start() >= range.end {
                continue;
            }
            for (pair, h) in piece.iter().zip(e) {
                if let Some(h) = *h {
                    owner.add(pair, h, slots, bins);
                }
            }
        }
    });
    for owner in owned {
        out.to_wake.extend(owner.to_wake);
        out.floor_hits += owner.floor_hits;
    }
    out
}

/// One pair's heating per unit mass before now (u̇_pair ½τ_before) and after it (u̇_pair
/// ½τ_after, to the earlier of the two step ends), with the evaluating particle's slot.
#[derive(Clone, Copy)]
struct Heating<T> {
    slot_i: usize,
    before: T,
    after: T,
}

/// A piece's pair energies, and the particle indices its pairs touch.
type PieceEnergies<T> = (Vec<Option<Heating<T>>>, core::ops::RangeInclusive<usize>);

/// What a pair's energies depend on besides the pair.
struct Clock<'a> {
    line: &'a TimeLine,
    now: Tick,
    /// The active particles' new step ends, by slot.
    t1: &'a [Tick],
}

impl Clock<'_> {
    /// The pair's [`Heating`]; `None` if the evaluating particle is not active (never).
    #[inline]
    fn energies<T: Real, const D: usize>(
        &self,
        pair: &HeatedPair<T>,
        slots: &ActiveSlots,
        steps: &[Step<T, D>],
    ) -> Option<Heating<T>> {
        let (i, j) = (pair.i as usize, pair.j as usize);
        let Some(si) = slots.slot(i) else {
            debug_assert!(false, "the evaluating particle {i} is active");
            return None;
        };
        let end_j = slots.slot(j).map_or(steps[j].t1, |s| self.t1[s]);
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

    /// Adds the pair's heating `h` to those of its two particles that are this range's.
    #[inline]
    fn add(&mut self, pair: &HeatedPair<T>, h: Heating<T>, slots: &ActiveSlots, bins: &[u8]) {
        let range = self.first..self.first + self.steps.len();
        let (i, j) = (pair.i as usize, pair.j as usize);
        let mut credit = |slot: usize| {
            let a = &mut self.active[slot - self.slot0];
            a.0 += h.before;
            a.1 += h.after;
        };
        if range.contains(&i) {
            credit(h.slot_i);
        }
        if range.contains(&j) {
            match slots.slot(j) {
                Some(s) => credit(s),
                None => {
                    let e = h.before + h.after;
                    let u = &mut self.steps[j - self.first].u_half;
                    if e.abs() > T::lit(Defaults::PAIR_HEAT_SYNC) * *u {
                        self.to_wake.push((j, bins[h.slot_i].saturating_sub(Defaults::PAIR_HEAT_GAP)));
                    }
                    self.floor_hits += add_pair_heat(u, e) as u64;
                }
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
        assert!(pairs.iter().map(Vec::len).sum::<usize>() > 2 * PARALLEL_PAIRS);
        let run = |threads: usize| {
            let mut q = p.clone();
            let pool = rayon::ThreadPoolBuilder::new().num_threads(threads).build().unwrap();
            let out = pool.install(|| deliver(pairs, slots, &mut q, line, now, (active, bins, ends)));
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

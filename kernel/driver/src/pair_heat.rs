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
use crate::state::{ActiveSlots, Particles};
use crate::timeline::{Tick, TimeLine};
use gdisph_kernel::Real;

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

/// Delivers `pairs` (in pieces, as the force pass listed them, `slots` that pass's
/// [`ActiveSlots`]) at tick `now`: the active particles (`active`, with their new `bins` and
/// step ends `t1`) get their heating in [`Delivered::active`]; an inactive partner's joins its u
/// at once (its prediction and its next kick start from `u_half`).
pub fn deliver<T: Real, const D: usize>(
    pairs: &[Vec<HeatedPair<T>>],
    slots: &ActiveSlots,
    p: &mut Particles<T, D>,
    line: &TimeLine,
    now: Tick,
    (active, bins, t1): (&[u32], &[u8], &[Tick]),
) -> Delivered<T> {
    let mut out = Delivered::nothing(active.len());
    let sync = T::lit(Defaults::PAIR_HEAT_SYNC);
    for pair in pairs.iter().flatten() {
        let (i, j) = (pair.i as usize, pair.j as usize);
        let Some(si) = slots.slot(i) else {
            debug_assert!(false, "the evaluating particle {i} is active");
            continue;
        };
        let sj = slots.slot(j);
        let end_j = sj.map_or(p.steps[j].t1, |s| t1[s]);
        let half_after = T::lit(0.5 * line.interval(now, t1[si].min(end_j)));
        let (before, after) = (pair.rate * pair.half_before, pair.rate * half_after);
        let mut add = |s: usize| {
            out.active[s].0 += before;
            out.active[s].1 += after;
        };
        add(si);
        match sj {
            Some(s) => add(s),
            None => {
                let e = before + after;
                let u = &mut p.steps[j].u_half;
                if e.abs() > sync * *u {
                    out.to_wake.push((j, bins[si].saturating_sub(Defaults::PAIR_HEAT_GAP)));
                }
                out.floor_hits += add_pair_heat(u, e) as u64;
            }
        }
    }
    out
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

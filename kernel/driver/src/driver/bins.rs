//! Hierarchical (power-of-two) time-step bins on an integer clock.
//!
//! Each interval between two output times (a *cycle*, length Δ) is divided into 2^DEPTH ticks.
//! A particle in bin b steps dt_b = Δ/2^b, i.e. 2^(DEPTH − b) ticks, and can change bin only at
//! the end of its step; it can move to a coarser bin b′ only at a tick that is a multiple of
//! the coarser step. Bins are limited against neighbours' bins (Saitoh & Makino 2009): no
//! particle steps more than 2^MAX_BIN_GAP = 4 times longer than a neighbour.

/// log2 of the ticks per cycle.
pub const DEPTH: u32 = 40;

/// The finest usable bin: its half-step must still be a whole number of ticks.
pub const FINEST: u8 = (DEPTH - 1) as u8;

/// The Saitoh–Makino limiter: a particle's bin is at least its neighbours' finest bin minus this.
pub const MAX_BIN_GAP: u8 = 2;

/// Ticks per cycle.
pub const CYCLE: u64 = 1 << DEPTH;

/// The step of bin `b` in ticks.
#[inline(always)]
pub fn step(b: u8) -> u64 {
    1u64 << (DEPTH - b as u32)
}

/// Whether a particle in bin `b` ends (and starts) a step at tick `tick`.
#[inline(always)]
pub fn is_synchronised(b: u8, tick: u64) -> bool {
    tick.is_multiple_of(step(b))
}

/// The bin whose steps have their midpoints at `tick` (each tick in (0, CYCLE) is the midpoint
/// of exactly one bin's steps: `tick` is an odd multiple of that bin's half-step).
#[inline(always)]
pub fn midpoint_bin(tick: u64) -> Option<u8> {
    if tick == 0 || tick >= CYCLE {
        return None;
    }
    let tz = tick.trailing_zeros();
    // tick = odd × 2^tz = odd × step(b)/2 with step(b) = 2^(tz + 1).
    if tz + 1 > DEPTH { None } else { Some((DEPTH - tz - 1) as u8) }
}

/// The coarsest bin a particle may start a step in at `tick`.
#[inline(always)]
pub fn coarsest_allowed(tick: u64) -> u8 {
    if tick.is_multiple_of(CYCLE) { 0 } else { (DEPTH - tick.trailing_zeros()) as u8 }
}

/// The finest-half-step grid: the next tick after `tick` on the grid of half-steps of bin
/// `finest` (where the next midpoint or synchronisation can happen).
#[inline(always)]
pub fn next_event(tick: u64, finest: u8) -> u64 {
    let half = step(finest) / 2;
    (tick / half + 1) * half
}

/// The bin for a desired step `dt` in a cycle of length `cycle` (the coarsest bin whose step
/// does not exceed `dt`), or `None` when even the finest bin is too long.
pub fn bin_for(dt: f64, cycle: f64) -> Option<u8> {
    if !(dt > 0.0) {
        return None;
    }
    if dt >= cycle {
        return Some(0);
    }
    let b = (cycle / dt).log2().ceil();
    // Guard against log2 rounding: the step must not exceed dt.
    let mut b = b as i64;
    while b > 0 && cycle / (1u64 << (b - 1).min(62)) as f64 <= dt {
        b -= 1;
    }
    while (b as u32) <= DEPTH && cycle / (1u64 << b) as f64 > dt {
        b += 1;
    }
    if b > FINEST as i64 { None } else { Some(b as u8) }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tick_arithmetic() {
        assert_eq!(step(0), CYCLE);
        assert!(is_synchronised(3, 3 * step(3)));
        assert!(!is_synchronised(3, step(4)));
        assert_eq!(midpoint_bin(CYCLE / 2), Some(0));
        assert_eq!(midpoint_bin(CYCLE / 4), Some(1));
        assert_eq!(midpoint_bin(3 * CYCLE / 4), Some(1));
        assert_eq!(midpoint_bin(1), Some(FINEST));
        assert_eq!(coarsest_allowed(0), 0);
        assert_eq!(coarsest_allowed(CYCLE / 2), 1);
        assert_eq!(coarsest_allowed(step(5)), 5);
        assert_eq!(next_event(0, 0), CYCLE / 2);
        assert_eq!(next_event(step(3), 2), step(3) + step(3));
        assert_eq!(next_event(step(3), 3), step(3) + step(4));
    }

    #[test]
    fn bins_never_exceed_the_requested_step() {
        assert_eq!(bin_for(2.0, 1.0), Some(0));
        assert_eq!(bin_for(1.0, 1.0), Some(0));
        assert_eq!(bin_for(0.5, 1.0), Some(1));
        assert_eq!(bin_for(0.49, 1.0), Some(2));
        assert_eq!(bin_for(0.0, 1.0), None);
        assert_eq!(bin_for(1e-30, 1.0), None);
        for k in 1..200 {
            let dt = 1.0 / (k as f64 * 1.37);
            let b = bin_for(dt, 1.0).unwrap();
            let s = 1.0 / (1u64 << b) as f64;
            assert!(s <= dt && (b == 0 || 2.0 * s > dt), "dt {dt} bin {b}");
        }
    }
}

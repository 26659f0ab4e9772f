//! The time-step criteria and the choice of bins (docs/equations.md §7.3–7.4).
//!
//! At its active time a particle asks for the smallest of C_CFL h/v_sig (v_sig the largest
//! pair signal velocity it saw, at least its sound speed) and C_a √(h/|a|). There is no
//! cooling criterion C_u u/|du/dt|: a scheme whose energy equation can drive u negative
//! faster than any step (GSPH Case 3-2 at a strong shock) would collapse the step to nothing;
//! the kick caps the loss of u instead ([`crate::kick::U_FLOOR`]), as SWIFT does. Its bin is the coarsest whose step does not exceed that, no coarser than the
//! time line allows at that tick, and no more than [`RunConfig::max_bin_gap`] bins coarser
//! than its finest neighbour (Saitoh & Makino 2009). A neighbour left more than that gap
//! coarser is woken up: its step is cut at the next tick of the allowed bin (Durier & Dalla
//! Vecchia 2012), where it becomes active and the excess of its first half-kick is taken
//! back (see [`crate::kick`]).

use crate::config::RunConfig;
use crate::timeline::{FINEST, Tick, TimeLine};
use gdisph_kernel::Real;
use gdisph_kernel::schemes::Force;

/// The step a particle of smoothing length `h` and sound speed `c` asks for after a force
/// pass that gave `f`.
pub fn wanted_dt<T: Real, const D: usize>(config: &RunConfig, h: T, c: T, f: &Force<T, D>) -> f64 {
    let h = h.as_f64();
    let v_sig = f.v_sig.as_f64().max(c.as_f64());
    let mut dt = if v_sig > 0.0 { config.courant * h / v_sig } else { f64::INFINITY };
    let a = f.dv_dt.norm().as_f64();
    if a > 0.0 {
        dt = dt.min(config.force_factor * (h / a).sqrt());
    }
    dt
}

/// The bin for a step of `dt` starting at `now` whose finest neighbour is in `finest_neighbour`,
/// or `None` when even the finest bin is too long.
pub fn bin_at(line: &TimeLine, config: &RunConfig, dt: f64, now: Tick, finest_neighbour: u8) -> Option<u8> {
    let b = line.bin_for(dt)?;
    Some(b.max(TimeLine::coarsest_at(now)).max(finest_neighbour.saturating_sub(config.max_bin_gap)).min(FINEST))
}

/// Where a woken particle's step now ends: the next tick of `bin` after `now`, if that is
/// before its current end.
pub fn woken_end(line: &TimeLine, now: Tick, bin: u8, current_end: Tick) -> Tick {
    line.step_end(now, bin).min(current_end)
}

#[cfg(test)]
mod tests {
    use super::*;
    use gdisph_kernel::Vector;

    #[test]
    fn the_criteria_take_the_smallest_step() {
        let config = RunConfig::default();
        let f = Force { dv_dt: Vector::new([0.0_f64]), du_dt: 0.0, v_sig: 2.0, du_pair: 0.0 };
        assert_eq!(wanted_dt(&config, 0.1, 1.0, &f), config.courant * 0.1 / 2.0);
        let f = Force { dv_dt: Vector::new([1e6_f64]), du_dt: 0.0, v_sig: 2.0, du_pair: 0.0 };
        assert_eq!(wanted_dt(&config, 0.1, 1.0, &f), config.force_factor * (0.1 / 1e6_f64).sqrt());
        // Fast cooling does not shorten the step: the kick caps it.
        let cooling = Force { du_dt: -1e12, ..f };
        assert_eq!(wanted_dt(&config, 0.1, 1.0, &cooling), wanted_dt(&config, 0.1, 1.0, &f));
    }

    #[test]
    fn bins_respect_the_line_and_the_neighbours() {
        let config = RunConfig::default();
        let line = TimeLine::new(0.0, 1.0, 1.0);
        // A coarse step at a tick where only fine steps may start.
        let now = TimeLine::ticks(6);
        assert_eq!(bin_at(&line, &config, 1.0, now, 0), Some(6));
        // The limiter: at most 2 bins coarser than the finest neighbour.
        assert_eq!(bin_at(&line, &config, 1.0, 0, 10), Some(8));
        assert_eq!(bin_at(&line, &config, 0.0, 0, 0), None);
        assert_eq!(woken_end(&line, now + 1, 8, TimeLine::ticks(5)), now + TimeLine::ticks(8));
    }
}

//! The integer time line and its power-of-two time bins (docs/equations.md §7.1; SWIFT's
//! `timeline.h`).
//!
//! The run [t_begin, t_end] is laid on a line of 2^[`DEPTH`] ticks of length L ≥ t_end − t_begin.
//! A particle in bin b steps 2^(DEPTH − b) ticks, i.e. dt_b = L/2^b, and starts a step only at a
//! multiple of its step, so that the steps of all bins nest and every coarse step ends where
//! the finer ones do. The line is not tied to the output times (outputs are predictions, they
//! do not synchronise anybody), and its length is fitted to the run instead of being the run:
//! L = (1 − [`HEADROOM`]) dt_min 2^B with dt_min the smallest step any particle asks for at the
//! start, so that the finest bin starts within a few percent of what the criteria allow
//! instead of up to a factor 2 below it. The last steps are cut at t_end, where every particle
//! ends its step.

/// log2 of the ticks on the line.
pub const DEPTH: u32 = 56;

/// The finest usable bin (a step of 2 ticks, so that a half-step is still a tick).
pub const FINEST: u8 = (DEPTH - 1) as u8;

/// The fraction by which the finest starting step is shortened when the line is fitted to it:
/// the criteria fluctuate by a few percent from step to step, and a particle whose step falls
/// just below its bin's would otherwise take twice the steps it needs.
pub const HEADROOM: f64 = 0.05;

/// A position on the time line.
pub type Tick = u64;

/// The time line of one run.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TimeLine {
    t_begin: f64,
    t_end: f64,
    length: f64,
    end: Tick,
}

impl TimeLine {
    /// The line for a run from `t_begin` to `t_end` whose smallest starting step is
    /// `dt_min` (infinite when nothing limits it: then one step covers the run).
    pub fn new(t_begin: f64, t_end: f64, dt_min: f64) -> Self {
        let span = t_end - t_begin;
        let fitted = dt_min * (1.0 - HEADROOM);
        let length = if !(fitted < span) {
            span
        } else {
            // The smallest power-of-two multiple of the fitted step covering the run.
            let mut b = (span / fitted).log2().ceil().max(0.0) as i32;
            while fitted * 2f64.powi(b) < span {
                b += 1;
            }
            fitted * 2f64.powi(b.min(FINEST as i32))
        };
        let end = if length <= span {
            1 << DEPTH
        } else {
            // The tick of t_end, rounded up so that t_end is never cut short.
            ((span / length) * (1u64 << DEPTH) as f64).ceil().min((1u64 << DEPTH) as f64) as Tick
        };
        Self { t_begin, t_end, length, end }
    }

    /// The tick at which the run ends (every particle ends its step there).
    pub fn end(&self) -> Tick {
        self.end
    }

    /// The time at `tick` (exactly t_end at [`end`](Self::end)).
    pub fn time(&self, tick: Tick) -> f64 {
        if tick >= self.end { self.t_end } else { self.t_begin + self.length * (tick as f64 / (1u64 << DEPTH) as f64) }
    }

    /// The line's length L (the step of bin 0).
    pub fn length(&self) -> f64 {
        self.length
    }

    /// The step of bin `b` in ticks.
    #[inline(always)]
    pub fn ticks(b: u8) -> Tick {
        1 << (DEPTH - b as u32)
    }

    /// The step of bin `b` in time units.
    pub fn dt(&self, b: u8) -> f64 {
        self.length / (1u64 << b) as f64
    }

    /// The coarsest bin whose step does not exceed `dt`, or `None` when even the finest bin's
    /// step is longer (the time step has collapsed).
    pub fn bin_for(&self, dt: f64) -> Option<u8> {
        if !(dt > 0.0) {
            return None;
        }
        if dt >= self.length {
            return Some(0);
        }
        let mut b = (self.length / dt).log2().ceil() as i64;
        // Guard the logarithm's rounding on both sides: dt(b) ≤ dt < dt(b − 1).
        while b > 0 && self.dt((b - 1).min(FINEST as i64) as u8) <= dt {
            b -= 1;
        }
        while b <= FINEST as i64 && self.dt(b as u8) > dt {
            b += 1;
        }
        if b > FINEST as i64 { None } else { Some(b as u8) }
    }

    /// The coarsest bin a step may start in at `tick` (the tick must be a multiple of the
    /// step).
    #[inline(always)]
    pub fn coarsest_at(tick: Tick) -> u8 {
        if tick == 0 { 0 } else { DEPTH.saturating_sub(tick.trailing_zeros()) as u8 }
    }

    /// Where a step of bin `b` starting at `tick` ends: the next multiple of its step, or the
    /// end of the run.
    #[inline(always)]
    pub fn step_end(&self, tick: Tick, b: u8) -> Tick {
        let s = Self::ticks(b);
        ((tick / s + 1) * s).min(self.end)
    }

    /// The time between two ticks.
    pub fn interval(&self, from: Tick, to: Tick) -> f64 {
        self.time(to) - self.time(from)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_line_fits_the_finest_step_and_covers_the_run() {
        let line = TimeLine::new(0.0, 0.2, 1.74e-4);
        let b = line.bin_for(1.74e-4).unwrap();
        let steps = (0.2 / line.dt(b)).ceil();
        // 1150 steps of 1.74e-4 fit 0.2; the line gives at most HEADROOM more, never 2×.
        assert!(steps <= (0.2 / 1.74e-4 / (1.0 - HEADROOM)).ceil() + 1.0, "{steps}");
        assert!(line.length() >= 0.2 && line.time(line.end()) == 0.2);
        assert!(line.time(line.end() / 2) < 0.2);
    }

    #[test]
    fn bins_never_exceed_the_requested_step() {
        let line = TimeLine::new(0.0, 1.0, 10.0);
        assert_eq!(line.length(), 1.0);
        assert_eq!(line.bin_for(2.0), Some(0));
        assert_eq!(line.bin_for(0.5), Some(1));
        assert_eq!(line.bin_for(0.49), Some(2));
        assert_eq!(line.bin_for(0.0), None);
        assert_eq!(line.bin_for(1e-30), None);
        for k in 1..200 {
            let dt = 1.0 / (k as f64 * 1.37);
            let b = line.bin_for(dt).unwrap();
            assert!(line.dt(b) <= dt && (b == 0 || 2.0 * line.dt(b) > dt), "dt {dt} bin {b}");
        }
    }

    #[test]
    fn steps_nest_and_end_at_the_end() {
        let line = TimeLine::new(0.0, 0.3, 0.01);
        assert_eq!(TimeLine::coarsest_at(0), 0);
        assert_eq!(TimeLine::coarsest_at(TimeLine::ticks(5)), 5);
        assert_eq!(TimeLine::coarsest_at(3 * TimeLine::ticks(7)), 7);
        let b = 6;
        let t = 5 * TimeLine::ticks(b);
        assert_eq!(line.step_end(t, b), 6 * TimeLine::ticks(b));
        assert_eq!(line.step_end(line.end() - 1, 0), line.end());
    }
}

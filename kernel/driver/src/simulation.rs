//! The simulation: kick–drift–kick on the integer time line with individual time bins
//! (docs/equations.md §7).
//!
//! An *event* is a tick at which some particles end their steps (the *active* ones). At each
//! event every particle is drifted, x ← x + v_half δt, and the others' velocities, energies,
//! smoothing lengths and densities are predicted to the event ([`Derived::predicted`]); the
//! active particles then get a density pass, a force pass against their neighbours' current
//! states, the kicks that end their steps and start the next ones ([`crate::kick`]), new bins
//! ([`crate::timestep`]) and the limiter's wake-ups. Only active particles are updated, as in
//! SWIFT: the work per event is the active particles' plus one O(N) sweep that drifts and
//! predicts everybody and finds, on the way, the event's active set, the grid's drift and its
//! large particles. With one bin for everybody (`global_dt`) this is exactly the KDK
//! leapfrog, and momentum and energy are
//! conserved to round-off (the pair terms are antisymmetric, the kicks total-energy updates).
//! With individual bins each particle is kicked with its whole force at its own rate.
//!
//! The time line is fitted to the run, not to the outputs: outputs are predictions at the
//! output time and never change the dynamics, so the final state is the same for any number
//! of outputs.

use crate::config::RunConfig;
use crate::density::{HaloQuery, density_pass, gradient_pass, refresh_pass};
use crate::domain::Domain;
use crate::error::DriverError;
use crate::force::{ForceSum, PairClock, force_pass};
use crate::kick::{U_FLOOR, kick};
use crate::neighbours::Neighbours;
use crate::pair_heat::{Delivered, Heated, add_pair_heat, deliver};
use crate::state::{ActiveSlots, Particles, Step, active_chunk_starts, split_at_starts};
use crate::timeline::{Tick, TimeLine};
use crate::timestep::{bin_at, wanted_dt, woken_end};
use gdisph_kernel::kernels::Kernel;
use gdisph_kernel::schemes::{Derived, Particle, Scheme, Weight};
use gdisph_kernel::{IdealGas, Real, Vector};
use rayon::prelude::*;
use std::time::Instant;

/// Work counters, for progress reports and benchmarks.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Counters {
    /// Events (ticks with active particles), the first evaluation included.
    pub steps: u64,
    /// Particle updates: active particles summed over events (each gets one density and one
    /// force pass), as SWIFT counts them.
    pub particle_updates: u64,
    /// Pair terms summed over the active particles (a pair of two active particles is evaluated
    /// once and counts once for each).
    pub pair_evaluations: u64,
    /// Density sums recomputed for inactive neighbours of active particles (DISPH-type
    /// schemes; see [`crate::density::refresh_pass`]).
    pub halo_updates: u64,
    /// Particles whose step was cut short by the limiter.
    pub wake_ups: u64,
    /// Kicks whose energy residual was too large to return to u (see [`crate::kick`]).
    pub energy_corrections_skipped: u64,
    /// Kicks held at the cooling floor ([`crate::kick::U_FLOOR`]).
    pub cooling_floor_hits: u64,
    /// Neighbour-grid builds.
    pub grid_builds: u64,
    /// The finest bin used so far.
    pub finest_bin: u8,
    /// Wall seconds in the density passes (h solve, sums, gradients).
    pub seconds_density: f64,
    /// Wall seconds in the force passes.
    pub seconds_force: f64,
    /// Wall seconds in everything else (drift, prediction, grid, kicks, bins).
    pub seconds_other: f64,
}

/// Conserved totals of the particle set.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Totals<const D: usize> {
    /// Σ m.
    pub mass: f64,
    /// Σ m v.
    pub momentum: [f64; D],
    /// Σ m v²/2.
    pub kinetic: f64,
    /// Σ m u.
    pub internal: f64,
}

impl<const D: usize> Totals<D> {
    /// Kinetic plus internal energy.
    pub fn energy(&self) -> f64 {
        self.kinetic + self.internal
    }
}

/// The particles' state at one time, predicted where they are between active times.
#[derive(Clone, Debug)]
pub struct State<T, const D: usize> {
    /// The time.
    pub time: f64,
    /// The particles (positions wrapped into the box).
    pub particles: Vec<Particle<T, D>>,
    /// Their density-pass quantities.
    pub derived: Vec<Derived<T>>,
    /// Their ids.
    pub ids: Vec<u64>,
}

/// A particle simulation with scheme `S` and kernel `K` in dimension `D`, computing in `T`.
pub struct Simulation<T: Real, const D: usize, K, S> {
    kernel: K,
    scheme: S,
    domain: Domain<T, D>,
    config: RunConfig,
    p: Particles<T, D>,
    neighbours: Neighbours<T, D>,
    /// γ_K h of every particle (current).
    supports: Vec<T>,
    line: TimeLine,
    /// The last event.
    now: Tick,
    /// The pairs the last force pass heated, for `start_steps` to deliver (docs/equations.md
    /// §7.8); `None` when no pair heats.
    heated: Option<Heated<T>>,
    /// The last evaluation's active slots (assigned afresh by each), for the delivery.
    slots: ActiveSlots,
    /// The next event's tick as the last event left the steps (`None`: not known, scan them).
    next: Option<Tick>,
    counters: Counters,
}

impl<T: Real, const D: usize, K: Kernel<T, D>, S: Scheme<T, D>> Simulation<T, D, K, S> {
    /// A simulation of `particles` (with `ids`) from `t_begin` to `t_end`: solves h and the
    /// density of every particle, evaluates every force, fits the time line to the steps the
    /// particles ask for and gives them their first half-kicks.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        kernel: K,
        scheme: S,
        domain: Domain<T, D>,
        particles: Vec<Particle<T, D>>,
        ids: Vec<u64>,
        t_begin: f64,
        t_end: f64,
        config: RunConfig,
    ) -> Result<Self, DriverError> {
        validate(&particles, &ids, t_begin, t_end)?;
        let mut p = Particles::new(particles, ids, scheme.needs_gradients());
        for (x, w) in p.positions.iter_mut().zip(&mut p.work) {
            *x = domain.wrap(*x);
            w.position = *x;
        }
        let supports: Vec<T> = p.work.iter().map(|w| kernel.support_radius(w.h)).collect();
        let (neighbours, order) = Neighbours::build(&domain, &p.positions, &supports);
        p.permute(&order);
        let supports = order.iter().map(|&i| supports[i as usize]).collect();
        for (s, w) in p.steps.iter_mut().zip(&p.work) {
            *s = Step { v_half: w.velocity, u_half: w.u, u0: w.u, h0: w.h, ..Step::default() };
        }
        let mut sim = Self {
            kernel,
            scheme,
            domain,
            config,
            p,
            neighbours,
            supports,
            line: TimeLine::new(t_begin, t_end, f64::INFINITY),
            now: 0,
            counters: Counters { grid_builds: 1, ..Counters::default() },
            heated: None,
            slots: ActiveSlots::default(),
            next: None,
        };
        let all: Vec<u32> = (0..sim.p.len() as u32).collect();
        let sums = sim.evaluate(&all)?;
        let start = Instant::now();
        let wanted = sim.wanted(&all, &sums);
        let dt_min = wanted.iter().copied().fold(f64::INFINITY, f64::min);
        sim.line = TimeLine::new(t_begin, t_end, dt_min);
        let mut bins = sim.choose_bins(&all, &sums, &wanted)?;
        if !config.global_dt {
            // Everybody starts at once: spread the limiter a few rings out so that a fine
            // region starts wrapped in a smooth transition of bins.
            for _ in 0..4 {
                bins = sim.limited(&bins);
            }
        }
        sim.start_steps(&all, &sums, &bins)?;
        sim.counters.seconds_other += start.elapsed().as_secs_f64();
        Ok(sim)
    }

    /// One density pass and one force pass over every particle at the current state (what the
    /// first event does), without kicks: the passes alone, for benchmarks
    /// (`cargo bench -p gdisph-driver --bench passes`). Returns the pair evaluations.
    pub fn evaluate_everybody(&mut self) -> Result<u64, DriverError> {
        let all: Vec<u32> = (0..self.p.len() as u32).collect();
        Ok(self.evaluate(&all)?.iter().map(|s| s.pairs).sum())
    }

    /// The time of the last event.
    pub fn time(&self) -> f64 {
        self.line.time(self.now)
    }

    /// The end of the run.
    pub fn t_end(&self) -> f64 {
        self.line.time(self.line.end())
    }

    /// The time line.
    pub fn line(&self) -> &TimeLine {
        &self.line
    }

    /// The box.
    pub fn domain(&self) -> &Domain<T, D> {
        &self.domain
    }

    /// Work counters.
    pub fn counters(&self) -> Counters {
        self.counters
    }

    /// The number of particles.
    pub fn len(&self) -> usize {
        self.p.len()
    }

    /// Whether there are no particles (never: a simulation has at least one).
    pub fn is_empty(&self) -> bool {
        self.p.is_empty()
    }

    /// Each particle's current bin, in the arrays' order.
    pub fn bins(&self) -> impl Iterator<Item = u8> + '_ {
        self.p.steps.iter().map(|s| s.bin)
    }

    /// Whether the run has reached its end.
    pub fn finished(&self) -> bool {
        self.now >= self.line.end()
    }

    /// Runs every event up to time `t` (to the end of the run at most), calling `progress`
    /// after each.
    pub fn advance_to(&mut self, t: f64, mut progress: impl FnMut(&Self)) -> Result<(), DriverError> {
        while !self.finished() {
            let next = self.next_event();
            if self.line.time(next) > t {
                break;
            }
            self.event(next)?;
            progress(self);
        }
        Ok(())
    }

    /// The particles at time `t` (between the last event and the next one): positions drifted,
    /// the rest predicted, nothing changed.
    pub fn state_at(&self, t: f64) -> State<T, D> {
        let drift = T::lit(t - self.time());
        let gas = *self.scheme.gas();
        let weight = self.scheme.weight();
        let n = self.p.len();
        let mut particles = Vec::with_capacity(n);
        let mut derived = Vec::with_capacity(n);
        for k in 0..n {
            let step = &self.p.steps[k];
            let tau = T::lit(t - self.line.time(step.t0));
            let (w, d) = predict::<T, D>(step, &self.p.work[k], &self.p.fresh[k], tau, &gas, weight);
            let x = self.domain.wrap(self.p.positions[k] + step.v_half * drift);
            particles.push(Particle { position: x, ..w });
            derived.push(d);
        }
        State { time: t, particles, derived, ids: self.p.ids.clone() }
    }

    /// Mass, momentum and energy totals at time `t`, summed in f64 in the arrays' order.
    pub fn totals_at(&self, t: f64) -> Totals<D> {
        totals(&self.state_at(t).particles)
    }

    fn next_event(&self) -> Tick {
        self.next
            .unwrap_or_else(|| self.p.steps.par_iter().map(|s| s.t1).min().unwrap_or(self.line.end()))
            .max(self.now + 1)
            .min(self.line.end())
    }

    /// One event at tick `next`.
    fn event(&mut self, next: Tick) -> Result<(), DriverError> {
        let start = Instant::now();
        let dt = T::lit(self.line.interval(self.now, next));
        self.now = next;
        let sweep = self.drift_and_predict(next, dt);
        self.neighbours.record(&self.p.positions, &self.supports, sweep.drift2, sweep.large);
        let mut active = sweep.active;
        if self.neighbours.stale() {
            self.rebuild_grid();
            let steps = &self.p.steps;
            active = (0..self.p.len() as u32).into_par_iter().filter(|&k| steps[k as usize].t1 == next).collect();
        }
        self.counters.seconds_other += start.elapsed().as_secs_f64();
        let sums = self.evaluate(&active)?;
        let start = Instant::now();
        let wanted = self.wanted(&active, &sums);
        let bins = self.choose_bins(&active, &sums, &wanted)?;
        let heated = self.start_steps(&active, &sums, &bins)?;
        let woken = if self.config.global_dt { Tick::MAX } else { self.wake_neighbours(&active, &sums, heated) };
        let restarted = active.iter().map(|&i| self.p.steps[i as usize].t1).min().unwrap_or(Tick::MAX);
        self.next = Some(sweep.next_other.min(restarted).min(woken));
        self.counters.seconds_other += start.elapsed().as_secs_f64();
        Ok(())
    }

    /// Drifts every particle by `dt` to the event at tick `next` and predicts its velocity,
    /// energy, h, densities and support there, in one pass over the arrays that also finds
    /// what the neighbour grid and the event need from all of them (a sweep over N particles
    /// per event is memory-bound: reading the arrays once instead of six times is what keeps
    /// the events of a few active particles cheap).
    fn drift_and_predict(&mut self, next: Tick, dt: T) -> Sweep<T> {
        const CHUNK: usize = 2048;
        let gas = *self.scheme.gas();
        let weight = self.scheme.weight();
        let now_time = self.line.time(next);
        let (line, kernel) = (&self.line, &self.kernel);
        let width = self.neighbours.small_reach();
        let built_at = self.neighbours.built_at();
        let Particles { positions, work, derived, fresh, steps, .. } = &mut self.p;
        let parts: Vec<Sweep<T>> = positions
            .par_chunks_mut(CHUNK)
            .zip(work.par_chunks_mut(CHUNK))
            .zip(derived.par_chunks_mut(CHUNK))
            .zip(self.supports.par_chunks_mut(CHUNK))
            .zip(fresh.par_chunks(CHUNK).zip(steps.par_chunks(CHUNK)).zip(built_at.par_chunks(CHUNK)))
            .enumerate()
            .map(|(c, ((((x, w), d), h), ((fresh, steps), x0)))| {
                let mut out = Sweep::<T>::empty();
                for (k, step) in steps.iter().enumerate() {
                    let index = (c * CHUNK + k) as u32;
                    let tau = T::lit(now_time - line.time(step.t0));
                    let (predicted, pd) = predict::<T, D>(step, &w[k], &fresh[k], tau, &gas, weight);
                    x[k] += step.v_half * dt;
                    w[k] = Particle { position: x[k], ..predicted };
                    d[k] = pd;
                    h[k] = kernel.support_radius(w[k].h);
                    out.drift2 = out.drift2.max((x[k] - x0[k]).norm2());
                    if h[k] > width {
                        out.large.push(index);
                    }
                    if step.t1 == next {
                        out.active.push(index);
                    } else {
                        out.next_other = out.next_other.min(step.t1);
                    }
                }
                out
            })
            .collect();
        let mut sweep = Sweep::<T>::empty();
        for part in parts {
            sweep.drift2 = sweep.drift2.max(part.drift2);
            sweep.large.extend(part.large);
            sweep.active.extend(part.active);
            sweep.next_other = sweep.next_other.min(part.next_other);
        }
        sweep
    }

    fn rebuild_grid(&mut self) {
        let domain = &self.domain;
        self.p.positions.par_iter_mut().zip(self.p.work.par_iter_mut()).for_each(|(x, w)| {
            *x = domain.wrap(*x);
            w.position = *x;
        });
        let (neighbours, order) = Neighbours::build(&self.domain, &self.p.positions, &self.supports);
        self.p.permute(&order);
        self.supports = order.par_iter().map(|&i| self.supports[i as usize]).collect();
        self.neighbours = neighbours;
        self.counters.grid_builds += 1;
    }

    /// The density and force passes of `active`.
    fn evaluate(&mut self, active: &[u32]) -> Result<Vec<ForceSum<T, D>>, DriverError> {
        let start = Instant::now();
        // DISPH-type schemes in time bins: the inactive partners' q_j is set by their
        // neighbours' energies, which a prediction does not follow (a hot neighbour arriving),
        // so their sums are recomputed (`refresh_pass`) before the active particles' forces.
        let refresh = self.scheme.weight() == Weight::InternalEnergy && !self.config.global_dt;
        self.slots.assign(self.p.len(), active);
        let slots = &self.slots;
        let gradients = self.scheme.needs_gradients();
        let (halo, lists) = density_pass(
            &self.kernel,
            &self.scheme,
            &self.config.smoothing,
            &self.neighbours,
            &mut self.p,
            active,
            refresh.then_some(HaloQuery { supports: &self.supports, active: slots }),
            gradients,
        )?;
        if !halo.is_empty() {
            refresh_pass(&self.kernel, &self.scheme, &self.neighbours, &mut self.p, &halo)?;
            self.counters.halo_updates += halo.len() as u64;
        }
        for &i in active {
            let i = i as usize;
            self.supports[i] = self.kernel.support_radius(self.p.work[i].h);
        }
        // Solved supports may have outgrown the cells.
        self.neighbours.resupport(&self.p.positions, &self.supports, active);
        if let (Some(lists), true) = (&lists, gradients) {
            gradient_pass(&self.kernel, &self.neighbours, &mut self.p, active, lists);
        }
        let middle = Instant::now();
        self.counters.seconds_density += (middle - start).as_secs_f64();
        let clock = PairClock { line: &self.line, now: self.now };
        let (sums, heated) = force_pass(
            &self.kernel,
            &self.scheme,
            &self.neighbours,
            lists.as_ref(),
            &self.p,
            &self.supports,
            active,
            slots,
            clock,
        )?;
        self.heated = (!heated.is_empty()).then_some(heated);
        self.counters.seconds_force += middle.elapsed().as_secs_f64();
        self.counters.steps += 1;
        self.counters.particle_updates += active.len() as u64;
        self.counters.pair_evaluations += sums.iter().map(|s| s.pairs).sum::<u64>();
        Ok(sums)
    }

    fn wanted(&self, active: &[u32], sums: &[ForceSum<T, D>]) -> Vec<f64> {
        active
            .par_iter()
            .zip(sums)
            .map(|(&i, s)| {
                let (w, d) = (&self.p.work[i as usize], &self.p.derived[i as usize]);
                wanted_dt(&self.config, w.h, d.sound_speed, &s.force)
            })
            .collect()
    }

    /// The next bins of `active`, from the steps they ask for.
    fn choose_bins(&self, active: &[u32], sums: &[ForceSum<T, D>], wanted: &[f64]) -> Result<Vec<u8>, DriverError> {
        let chosen: Vec<Option<u8>> = sums
            .par_iter()
            .zip(wanted)
            .map(|(s, &dt)| {
                let neighbour = if self.config.global_dt { 0 } else { s.finest_neighbour };
                bin_at(&self.line, &self.config, dt, self.now, neighbour)
            })
            .collect();
        // The first particle, in the active list's order, whose step collapsed.
        let mut bins = Vec::with_capacity(active.len());
        for ((&i, b), &dt) in active.iter().zip(chosen).zip(wanted) {
            match b {
                Some(b) => bins.push(b),
                None => {
                    return Err(DriverError::TimeStepTooSmall { id: self.p.ids[i as usize], dt, time: self.time() });
                }
            }
        }
        if self.config.global_dt {
            let b = bins.iter().copied().max().unwrap_or(0);
            bins.iter_mut().for_each(|x| *x = b);
        }
        Ok(bins)
    }

    /// One ring of the limiter over everybody (the start of the run): every particle is raised
    /// to at least (its finest pair partner's bin − the allowed gap). Pairs are symmetric, so
    /// the partners that can raise anybody push instead of everybody pulling: only particles
    /// more than the gap finer than the coarsest bin walk their pairs (the blast's centre, a
    /// few percent of a Sedov set-up; nobody in a uniform one), with the same result.
    fn limited(&self, bins: &[u8]) -> Vec<u8> {
        let gap = self.config.max_bin_gap;
        let coarsest = bins.par_iter().copied().min().unwrap_or(0);
        let proposals: Vec<(usize, u8)> = (0..bins.len())
            .into_par_iter()
            .filter(|&j| bins[j].saturating_sub(gap) > coarsest)
            .flat_map_iter(|j| {
                let want = bins[j] - gap;
                let mut v = Vec::new();
                self.neighbours.for_each_pair(&self.p.positions, &self.supports, j, |i, _| {
                    if bins[i] < want {
                        v.push((i, want));
                    }
                });
                v
            })
            .collect();
        let mut out = bins.to_vec();
        for (i, want) in proposals {
            out[i] = out[i].max(want);
        }
        out
    }

    /// [`limited`](Self::limited) as every particle pulling from its pairs, for the test that
    /// the two agree.
    #[cfg(test)]
    fn limited_by_pulling(&self, bins: &[u8]) -> Vec<u8> {
        (0..bins.len())
            .into_par_iter()
            .map(|i| {
                let mut finest = bins[i];
                self.neighbours.for_each_pair(&self.p.positions, &self.supports, i, |j, _| {
                    finest = finest.max(bins[j].saturating_sub(self.config.max_bin_gap));
                });
                finest
            })
            .collect()
    }

    /// Ends the steps of `active` at now and starts their next ones in `bins`, with the pairs'
    /// heating delivered; returns the inactive particles the pair heating wakes, with the bins
    /// their heaters allow them.
    fn start_steps(
        &mut self,
        active: &[u32],
        sums: &[ForceSum<T, D>],
        bins: &[u8],
    ) -> Result<Vec<(usize, u8)>, DriverError> {
        let now = self.now;
        let end = self.line.end();
        // At the end of the run no step starts: the bins the criteria chose there (bounded by
        // the end tick's alignment, `TimeLine::coarsest_at`, not by any step) are not taken.
        let starting = now < end;
        let ends: Vec<Tick> = bins.iter().map(|&b| if starting { self.line.step_end(now, b) } else { end }).collect();
        let heat = match self.heated.take() {
            Some(pairs) => deliver(&pairs, &self.slots, &mut self.p, &self.line, now, (active, bins, &ends)),
            None => Delivered::nothing(active.len()),
        };
        self.counters.cooling_floor_hits += heat.floor_hits;
        // The kicks, in parallel over chunks of the active list, each on the pieces of the
        // arrays that hold its particles.
        const KICKS: usize = 512;
        let line = &self.line;
        let Particles { steps, work, fresh, derived, ids, .. } = &mut self.p;
        let (derived, ids) = (&*derived, &*ids);
        let starts = active_chunk_starts(active, KICKS);
        let pieces: Vec<_> = split_at_starts(steps, &starts)
            .into_iter()
            .zip(split_at_starts(work, &starts))
            .zip(split_at_starts(fresh, &starts))
            .zip(active.chunks(KICKS))
            .enumerate()
            .collect();
        let tallies: Vec<KickTally> = pieces
            .into_par_iter()
            .map(|(c, (((steps, work), fresh), chunk))| {
                let first = starts[c];
                let mut tally = KickTally::default();
                for (m, &i) in chunk.iter().enumerate() {
                    let (k, i) = (c * KICKS + m, i as usize);
                    let (step, w) = (&mut steps[i - first], &mut work[i - first]);
                    let tau = T::lit(line.interval(step.t0, now));
                    let t1 = ends[k];
                    let next_kick = T::lit(0.5 * line.interval(now, t1));
                    let (before, after) = heat.active[k];
                    let before_floor = add_pair_heat(&mut step.u_half, before);
                    let out = kick(step, w, &sums[k].force, tau, next_kick);
                    let pair_floor = before_floor | add_pair_heat(&mut step.u_half, after);
                    step.t0 = now;
                    step.t1 = t1;
                    if starting {
                        step.bin = bins[k];
                        tally.finest_bin = tally.finest_bin.max(bins[k]);
                    }
                    fresh[i - first] = derived[i];
                    tally.corrections_skipped += out.correction_skipped as u64;
                    tally.floor_hits += (out.floor_hit || pair_floor) as u64;
                    if out.unphysical {
                        tally.unphysical = Some((ids[i], w.u.as_f64()));
                        break;
                    }
                }
                tally
            })
            .collect();
        for t in tallies {
            self.counters.finest_bin = self.counters.finest_bin.max(t.finest_bin);
            self.counters.energy_corrections_skipped += t.corrections_skipped;
            self.counters.cooling_floor_hits += t.floor_hits;
            if let Some((id, u)) = t.unphysical {
                return Err(DriverError::Unphysical { id, time: self.time(), u });
            }
        }
        Ok(heat.to_wake)
    }

    /// The limiter's wake-ups: every neighbour of an active particle more than the allowed
    /// gap coarser has its step cut at the next tick of the allowed bin, and so has every
    /// particle of `heated` (index, the bin allowed by the active partner whose pair heated it)
    /// at the next tick of that bin. Returns the earliest step end it set (`Tick::MAX` if none).
    fn wake_neighbours(&mut self, active: &[u32], sums: &[ForceSum<T, D>], heated: Vec<(usize, u8)>) -> Tick {
        let gap = self.config.max_bin_gap;
        let proposals: Vec<(usize, u8)> = active
            .par_iter()
            .zip(sums)
            .filter(|(i, s)| self.p.steps[**i as usize].bin.saturating_sub(gap) > s.coarsest_neighbour)
            .flat_map_iter(|(&i, _)| {
                let want = self.p.steps[i as usize].bin.saturating_sub(gap);
                let mut v = Vec::new();
                self.neighbours.for_each_pair(&self.p.positions, &self.supports, i as usize, |j, _| {
                    if self.p.steps[j].bin < want {
                        v.push((j, want));
                    }
                });
                v
            })
            .collect();
        let mut earliest = Tick::MAX;
        for (j, want) in proposals.into_iter().chain(heated) {
            let step = &mut self.p.steps[j];
            if step.bin < want && step.t1 > self.now {
                let t1 = woken_end(&self.line, self.now, want, step.t1);
                if t1 < step.t1 {
                    step.t1 = t1;
                    earliest = earliest.min(t1);
                    self.counters.wake_ups += 1;
                }
                step.bin = want;
            }
        }
        earliest
    }
}

/// What the kicks of one chunk of active particles counted, and the first particle whose kick
/// gave an unphysical state (id, u).
#[derive(Default)]
struct KickTally {
    finest_bin: u8,
    corrections_skipped: u64,
    floor_hits: u64,
    unphysical: Option<(u64, f64)>,
}

/// What [`Simulation::drift_and_predict`] finds besides the drifted and predicted particles.
struct Sweep<T> {
    /// The largest squared distance of a particle from where the grid was built.
    drift2: T,
    /// The particles whose support exceeds the grid's cells, in index order.
    large: Vec<u32>,
    /// The particles whose step ends at the event, in index order.
    active: Vec<u32>,
    /// The earliest step end among the others.
    next_other: Tick,
}

impl<T: Real> Sweep<T> {
    fn empty() -> Self {
        Self { drift2: T::zero(), large: Vec::new(), active: Vec::new(), next_other: Tick::MAX }
    }
}

/// A particle's velocity, u, h and derived quantities predicted a time `tau` after its step
/// started (docs/equations.md §7.5): v and u from their rates at t0, the densities and h from
/// ∇·v at t0 ([`Derived::predicted`]).
#[inline]
fn predict<T: Real, const D: usize>(
    s: &Step<T, D>,
    w: &Particle<T, D>,
    fresh: &Derived<T>,
    tau: T,
    gas: &IdealGas<T>,
    weight: Weight,
) -> (Particle<T, D>, Derived<T>) {
    if tau == T::zero() {
        return (Particle { velocity: s.v_half - s.a * s.kick, u: s.u0, h: s.h0, ..*w }, *fresh);
    }
    let velocity = s.v_half + s.a * (tau - s.kick);
    let u = (s.u_half + s.du * (tau - s.kick)).max(T::lit(U_FLOOR) * s.u0);
    let g = (-fresh.div_v * tau).exp();
    let h = s.h0 * (fresh.div_v * tau / T::from_count(D)).exp();
    (Particle { velocity, u, h, ..*w }, fresh.predicted(gas, weight, g, s.u0, u))
}

fn validate<T: Real, const D: usize>(
    particles: &[Particle<T, D>],
    ids: &[u64],
    t_begin: f64,
    t_end: f64,
) -> Result<(), DriverError> {
    if particles.is_empty() || particles.len() != ids.len() {
        return Err(DriverError::InvalidInitialConditions("the particle set is empty or its ids do not match".into()));
    }
    if particles.len() > crate::problems::MAX_PARTICLES {
        return Err(DriverError::InvalidInitialConditions(format!(
            "{} particles, more than the limit of {} (2^31)",
            particles.len(),
            crate::problems::MAX_PARTICLES
        )));
    }
    if !(t_begin.is_finite() && t_end.is_finite() && t_end > t_begin) {
        return Err(DriverError::InvalidInitialConditions(format!("the run [{t_begin}, {t_end}] is empty")));
    }
    for (p, id) in particles.iter().zip(ids) {
        let ok = p.position.is_finite()
            && p.velocity.is_finite()
            && p.mass > T::zero()
            && p.mass.is_finite()
            && p.u >= T::zero()
            && p.u.is_finite()
            && p.h > T::zero()
            && p.h.is_finite();
        if !ok {
            return Err(DriverError::InvalidInitialConditions(format!(
                "particle {id} has a non-finite or non-positive mass, internal energy, h, position or velocity"
            )));
        }
    }
    Ok(())
}

/// Mass, momentum and energy totals of `particles`, summed in f64 in their order.
pub fn totals<T: Real, const D: usize>(particles: &[Particle<T, D>]) -> Totals<D> {
    let mut t = Totals { mass: 0.0, momentum: [0.0; D], kinetic: 0.0, internal: 0.0 };
    for p in particles {
        let m = p.mass.as_f64();
        let v: Vector<f64, D> = p.velocity.cast();
        t.mass += m;
        for k in 0..D {
            t.momentum[k] += m * v[k];
        }
        t.kinetic += 0.5 * m * v.norm2();
        t.internal += m * p.u.as_f64();
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::problems::{LatticeKind, Problem, Sedov};
    use gdisph_kernel::kernels::CubicSpline;
    use gdisph_kernel::riemann::Pvrs;
    use gdisph_kernel::schemes::{Gdisph, Reconstruction};

    /// First-order GDISPH on the n³ Sedov set-up to t = 0.05, with the default configuration.
    fn sedov(n: usize) -> Simulation<f64, 3, CubicSpline, Gdisph<f64, Pvrs>> {
        sedov_with(n, Reconstruction::FirstOrder)
    }

    /// [`sedov`] with the Riemann states of `reconstruction`.
    fn sedov_with(n: usize, reconstruction: Reconstruction) -> Simulation<f64, 3, CubicSpline, Gdisph<f64, Pvrs>> {
        let config = RunConfig::default();
        let ic = Problem::Sedov(Sedov::default())
            .initial_conditions::<f64, 3>(n, LatticeKind::EqualMass, config.smoothing.eta)
            .unwrap();
        let scheme = Gdisph { reconstruction, ..Gdisph::new(IdealGas::new(ic.gamma).unwrap(), Pvrs) };
        Simulation::new(CubicSpline, scheme, ic.domain, ic.particles, ic.ids, 0.0, 0.05, config).unwrap()
    }

    /// The finest bin counted is the finest any particle stepped in: the end of the run, whose
    /// tick is not a multiple of the fine steps (it was counted as bin 49–52 in Sedov 32³,
    /// whose finest step is bin 10), starts no step and leaves the bins as they were.
    #[test]
    fn the_finest_bin_counted_is_the_finest_stepped_in() {
        let mut sim = sedov(8);
        let (mut finest, mut last) = (sim.bins().max().unwrap(), Vec::new());
        sim.advance_to(f64::INFINITY, |s| {
            if !s.finished() {
                finest = finest.max(s.bins().max().unwrap());
                last = s.bins().collect();
            }
        })
        .unwrap();
        assert!(sim.finished() && sim.counters().steps > 5, "{:?}", sim.counters());
        assert_eq!(sim.counters().finest_bin, finest);
        let coarsest_at_end = TimeLine::coarsest_at(sim.line().end());
        assert!(finest < coarsest_at_end, "bin {finest}, end tick's {coarsest_at_end}");
        assert!(sim.bins().eq(last), "the last event changed the bins");
    }

    /// The gradient pass sums over the density pass's neighbour lists: its gradients are, bit
    /// for bit, those of a scan of the cells within each particle's support, as it made them
    /// before (with the particles drifted off their lattice, and pairs across the periodic
    /// faces).
    #[test]
    fn the_gradients_over_the_density_lists_equal_a_fresh_scan_s() {
        use gdisph_kernel::kernels::Kernel;
        use gdisph_kernel::schemes::{GradientSum, Pair};
        let mut sim = sedov_with(12, Reconstruction::SecondOrder { reach: Reconstruction::DEFAULT_REACH });
        sim.advance_to(0.03, |_| {}).unwrap();
        assert!(sim.counters().steps > 3, "{:?}", sim.counters());
        let everybody: Vec<u32> = (0..sim.len() as u32).collect();
        sim.evaluate(&everybody).unwrap();
        let p = &sim.p;
        let mut candidates = Vec::new();
        let mut across = 0;
        for i in 0..p.len() {
            candidates.clear();
            let support = Kernel::<f64, 3>::support_radius(&sim.kernel, p.work[i].h);
            sim.neighbours.gather_into(&p.positions, i, support, &mut candidates);
            let mut g = GradientSum::<f64, 3>::default();
            for &(j, d, r) in candidates.iter().filter(|c| c.0 != i) {
                across += usize::from((0..3).any(|k| (p.positions[i][k] - p.positions[j][k]).abs() > 0.5));
                g.add_neighbour(
                    &sim.kernel,
                    (&p.work[i], &p.derived[i]),
                    (&p.work[j], &p.derived[j]),
                    &Pair { r_ij: d, r },
                );
            }
            assert_eq!(format!("{:?}", g.finish()), format!("{:?}", p.gradients[i]), "particle {i}");
        }
        assert!(across > 1000, "{across} pairs across a periodic face");
    }

    /// The force pass over the density pass's lists finds the pairs a scan of the cells finds,
    /// in its order and with its separations: the sums are the scan's bit for bit (a third of
    /// the particles active, the rest refreshed, GDISPH's pair heating on).
    #[test]
    fn the_forces_over_the_density_lists_equal_a_fresh_scan_s() {
        let mut sim = sedov_with(12, Reconstruction::SecondOrder { reach: Reconstruction::DEFAULT_REACH });
        sim.scheme.share = 0.8;
        sim.advance_to(0.03, |_| {}).unwrap();
        assert!(sim.counters().steps > 3, "{:?}", sim.counters());
        // What makes the density pass list the pair partners: the halo is refreshed.
        assert!(Scheme::<f64, 3>::weight(&sim.scheme) == Weight::InternalEnergy && !sim.config.global_dt);
        let active: Vec<u32> = (0..sim.len() as u32).filter(|k| k % 3 == 0).collect();
        let listed = sim.evaluate(&active).unwrap();
        let clock = PairClock { line: &sim.line, now: sim.now };
        let (scanned, _) = force_pass(
            &sim.kernel,
            &sim.scheme,
            &sim.neighbours,
            None,
            &sim.p,
            &sim.supports,
            &active,
            &sim.slots,
            clock,
        )
        .unwrap();
        assert_eq!(listed.len(), active.len());
        for (k, (a, b)) in listed.iter().zip(&scanned).enumerate() {
            assert_eq!(format!("{a:?}"), format!("{b:?}"), "active particle {k}");
        }
    }

    #[test]
    fn pushing_the_limiter_from_the_fine_particles_equals_everybody_pulling() {
        let sim = sedov(16);
        // A fine spot at the centre and a second, coarser one off it, in a coarse background.
        let centre = Vector::<f64, 3>::zero();
        let spot = Vector::<f64, 3>::new([0.25, -0.2, 0.1]);
        let mut bins: Vec<u8> = sim
            .p
            .positions
            .iter()
            .map(|x| {
                let (r, s) = ((*x - centre).norm(), (*x - spot).norm());
                if r < 0.08 {
                    20
                } else if s < 0.05 {
                    11
                } else {
                    3
                }
            })
            .collect();
        let before = bins.clone();
        for _ in 0..4 {
            let pushed = sim.limited(&bins);
            assert_eq!(pushed, sim.limited_by_pulling(&bins));
            bins = pushed;
        }
        // The rings did spread: the limiter raised some of the background.
        assert!(bins.iter().zip(&before).filter(|(a, b)| a > b).count() > 100);
    }
}

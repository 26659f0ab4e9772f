//! The time integrator: pairwise drift–kick–drift leapfrog on hierarchical time-step bins.
//!
//! # Integration
//!
//! Every particle is drifted, x ← x + v δt, at every event of the finest bin in use, so
//! positions are always current. Velocities and internal energies change only through *pair
//! kicks*: a pair (i, j) lives in the finer of its particles' bins, b_ij = max(b_i, b_j), and at
//! the midpoint of each of its steps both particles receive the pair's contribution times the
//! step, v_i += dt_b (dv_i/dt)_ij, u_i += dt_b (du_i/dt)_ij, and the same for j from the (j, i)
//! evaluation. With one bin for everybody (`--global-dt`) this is exactly the drift–kick–drift
//! leapfrog. Because each pair's two impulses are applied at the same instant with the same
//! weight, and m_i (dv_i/dt)_ij = −m_j (dv_j/dt)_ji to round-off for every scheme, momentum is
//! conserved to round-off with individual time steps too, and energy to the integrator's
//! accuracy. A particle next to a shock interacts with it at the shock's (fine) rate even while
//! its own bin is coarse, and bins are limited between neighbours (Saitoh & Makino 2009).
//!
//! The velocity-dependent terms (du/dt, the viscosity, the Riemann states) are evaluated with
//! time-centred velocities v_c = v + ½ dt_b â, â the particle's acceleration at its previous
//! bin-b kick, and the kick is a *total-energy* update: every scheme's pair terms satisfy
//! Σ m v_c·Δv + m Δu = 0 exactly, while the kinetic energy changes by m (v + ½Δv)·Δv, so the
//! difference ½(dt â − Δv)·Δv (second order in dt) is added to u. Total energy is then conserved
//! to round-off whatever the bins; only where the residual would take more than half of a
//! particle's u (a cold particle meeting a strong shock) is the plain update kept, and counted
//! in [`Counters::energy_corrections_skipped`].
//!
//! At the midpoint of a bin-b step, the density pass runs for the particles of bin b and their
//! neighbours (the *involved* set), and the force pass for the pairs of bin b only; particles
//! elsewhere keep their last density. Output times end a cycle, where every bin is synchronised.
//!
//! # Time steps
//!
//! At the end of its step a particle's next step is the smallest of
//! C_CFL h_i / v_sig,i (Courant, v_sig,i the largest pair signal velocity it saw),
//! C_a √(h_i/|a_i|) (force criterion, a_i its mean acceleration over the step) and
//! C_u u_i/|du_i/dt| while it cools (so that u stays positive), rounded down to a bin, no coarser
//! than 4× its finest neighbour's step, and coarser than before only where the clock allows.

use super::bins::{self, CYCLE, FINEST, MAX_BIN_GAP};
use super::cells::CellGrid;
use super::pairs::Pairs;
use super::smoothing::{SmoothingLength, Solved};
use super::{Domain, DriverError};
use gdisph_kernel::kernels::Kernel;
use gdisph_kernel::schemes::{DensitySum, Derived, Force, GradientSum, Gradients, Pair, Particle, Scheme, Side};
use gdisph_kernel::{Real, Vector};
use rayon::prelude::*;

/// A kick may lower u to this fraction of its value at most (see [`Counters::cooling_floor_hits`]).
pub const U_FLOOR: f64 = 0.1;

/// Time-stepping and neighbour-search parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunConfig {
    /// The smoothing-length solve.
    pub smoothing: SmoothingLength,
    /// C_CFL in dt ≤ C_CFL h / v_sig. Default 0.3.
    pub courant: f64,
    /// C_a in dt ≤ C_a √(h/|a|). Default 0.3.
    pub force_factor: f64,
    /// C_u in dt ≤ C_u u/|du/dt| for cooling particles. Default 0.3.
    pub energy_factor: f64,
    /// One bin for all particles (the finest any of them needs). Default off.
    pub global_dt: bool,
}

impl Default for RunConfig {
    fn default() -> Self {
        Self {
            smoothing: SmoothingLength::default(),
            courant: 0.3,
            force_factor: 0.3,
            energy_factor: 0.3,
            global_dt: false,
        }
    }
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

/// Counters for progress reports and benchmarks.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Counters {
    /// Kick events (midpoints with at least one active pair).
    pub steps: u64,
    /// All events: kicks and synchronisations on the finest bin's half-step grid.
    pub events: u64,
    /// Particles kicked as the finer particle of their pairs, summed over steps.
    pub particle_updates: u64,
    /// Pair force evaluations (one per side).
    pub pair_evaluations: u64,
    /// Density evaluations (particles whose h and density were solved).
    pub density_updates: u64,
    /// Particles moved to a finer bin in the middle of their step by the limiter.
    pub wake_ups: u64,
    /// Kicks whose kinetic-energy residual was too large to return to u (see the module docs).
    pub energy_corrections_skipped: u64,
    /// Kicks that would have cooled a particle below [`U_FLOOR`] of its u, held at that floor
    /// (energy is then not conserved exactly; the summary's energy error shows by how much).
    pub cooling_floor_hits: u64,
    /// Wall seconds in the density passes (h solve and density sums).
    pub seconds_density: f64,
    /// Wall seconds in the force passes.
    pub seconds_force: f64,
    /// Wall seconds in everything else (drifts, neighbour rings, bins, limiter, wake-ups).
    pub seconds_other: f64,
}

/// What a particle accumulates over its current step, for its next time step.
#[derive(Clone, Copy, Debug, Default)]
struct StepStats<T, const D: usize> {
    dv: Vector<T, D>,
    du: T,
    v_sig: T,
}

/// The accelerations a particle received at its last kicks, by pair bin, for the velocity
/// prediction of its next kick in the same bin.
#[derive(Clone, Copy, Debug)]
struct Predictor<T, const D: usize> {
    slots: [(u8, Vector<T, D>); 3],
    /// The slot set last: the fallback for a bin not seen yet (after a bin change, the pairs
    /// of the new bin are mostly those of the old one).
    last: usize,
}

impl<T: Real, const D: usize> Default for Predictor<T, D> {
    fn default() -> Self {
        Self { slots: [(u8::MAX, Vector::zero()); 3], last: 0 }
    }
}

impl<T: Real, const D: usize> Predictor<T, D> {
    fn get(&self, bin: u8) -> Vector<T, D> {
        self.slots.iter().find(|s| s.0 == bin).map_or(self.slots[self.last].1, |s| s.1)
    }

    fn set(&mut self, bin: u8, a: Vector<T, D>) {
        // Replace this bin's slot, else the slot of the coarsest bin (the least recently used
        // when bins move towards finer ones, as they do when a shock arrives).
        let index = self
            .slots
            .iter()
            .position(|s| s.0 == bin)
            .or_else(|| self.slots.iter().position(|s| s.0 == u8::MAX))
            .unwrap_or_else(|| (0..3).min_by_key(|&i| self.slots[i].0).unwrap_or(0));
        self.slots[index] = (bin, a);
        self.last = index;
    }
}

/// A particle simulation with scheme `S` and kernel `K` in dimension `D`, computing in `T`.
pub struct Simulation<T: Real, const D: usize, K, S> {
    kernel: K,
    scheme: S,
    domain: Domain<T, D>,
    config: RunConfig,
    particles: Vec<Particle<T, D>>,
    ids: Vec<u64>,
    derived: Vec<Derived<T>>,
    gradients: Vec<Gradients<T, D>>,
    bins: Vec<u8>,
    stats: Vec<StepStats<T, D>>,
    /// The next step each particle asked for, in time units.
    wanted_dt: Vec<f64>,
    predictors: Vec<Predictor<T, D>>,
    /// The accelerations of the initial force evaluation, to seed the predictors of the first
    /// cycle (taken by it).
    initial_accelerations: Option<Vec<Vector<T, D>>>,
    time: f64,
    cycle_start: f64,
    cycle_length: f64,
    tick: u64,
    counters: Counters,
}

/// A density worker's reused buffers: the candidate neighbours (index, r_ij, r) and their
/// (m_j, r) for the h solve.
type Gathered<T, const D: usize> = (Vec<(usize, Vector<T, D>, T)>, Vec<(T, T)>);

/// Per-particle result of the density pass.
enum DensityOutcome<T> {
    Done(T, Derived<T>),
    Unsolved(Solved<T>),
    Scheme(gdisph_kernel::schemes::SchemeError),
}

impl<T: Real, const D: usize, K: Kernel<T, D>, S: Scheme<T, D>> Simulation<T, D, K, S> {
    /// A simulation of `particles` (with `ids`) at time `time`. Solves h and the density for
    /// every particle and evaluates every pair force once for the first time steps.
    pub fn new(
        kernel: K,
        scheme: S,
        domain: Domain<T, D>,
        particles: Vec<Particle<T, D>>,
        ids: Vec<u64>,
        time: f64,
        config: RunConfig,
    ) -> Result<Self, DriverError> {
        if particles.is_empty() || particles.len() != ids.len() || particles.len() > u32::MAX as usize {
            return Err(DriverError::InvalidInitialConditions(
                "the particle set is empty or its ids do not match".into(),
            ));
        }
        for (p, id) in particles.iter().zip(&ids) {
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
        let n = particles.len();
        let mut sim = Self {
            kernel,
            scheme,
            domain,
            config,
            particles,
            ids,
            derived: vec![Derived::default(); n],
            gradients: vec![Gradients::default(); n],
            bins: vec![0; n],
            stats: vec![StepStats::default(); n],
            wanted_dt: vec![f64::INFINITY; n],
            predictors: vec![Predictor::default(); n],
            initial_accelerations: None,
            time,
            cycle_start: time,
            cycle_length: 0.0,
            tick: 0,
            counters: Counters::default(),
        };
        for p in &mut sim.particles {
            p.position = domain.wrap(p.position);
        }
        sim.sort_by_cell();
        let all: Vec<u32> = (0..n as u32).collect();
        let grid = sim.density(&all)?;
        // One full force evaluation, not applied, for the first time steps (a unit-weight
        // "step" so that the statistics are the accelerations themselves).
        let flags = vec![true; n];
        let forces = sim.forces(&grid, &all, &flags, |_, _| true)?;
        for (&k, (f, _)) in all.iter().zip(&forces) {
            sim.stats[k as usize] = StepStats { dv: f.dv_dt, du: f.du_dt, v_sig: f.v_sig };
        }
        for k in 0..n {
            sim.wanted_dt[k] = sim.criterion(k, 1.0);
        }
        sim.initial_accelerations = Some(forces.iter().map(|(f, _)| f.dv_dt).collect());
        Ok(sim)
    }

    /// The simulation time.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// The particles (positions wrapped into the box).
    pub fn particles(&self) -> &[Particle<T, D>] {
        &self.particles
    }

    /// The particles' ids, in the order of [`particles`](Self::particles).
    pub fn ids(&self) -> &[u64] {
        &self.ids
    }

    /// The density-pass results of the last pass each particle took part in.
    pub fn derived(&self) -> &[Derived<T>] {
        &self.derived
    }

    /// The box.
    pub fn domain(&self) -> &Domain<T, D> {
        &self.domain
    }

    /// Work counters.
    pub fn counters(&self) -> Counters {
        self.counters
    }

    /// Each particle's current time-step bin (0 = one step per output interval).
    pub fn bins(&self) -> &[u8] {
        &self.bins
    }

    /// Mass, momentum and energy totals, summed in f64 in particle order (deterministic).
    pub fn totals(&self) -> Totals<D> {
        let mut t = Totals { mass: 0.0, momentum: [0.0; D], kinetic: 0.0, internal: 0.0 };
        for p in &self.particles {
            let m = p.mass.as_f64();
            let v = p.velocity.cast::<f64>();
            t.mass += m;
            for k in 0..D {
                t.momentum[k] += m * v[k];
            }
            t.kinetic += 0.5 * m * v.norm2();
            t.internal += m * p.u.as_f64();
        }
        t
    }

    /// Recomputes h and the density of every particle at the current positions (for output).
    pub fn refresh_density(&mut self) -> Result<(), DriverError> {
        let all: Vec<u32> = (0..self.particles.len() as u32).collect();
        self.density(&all).map(|_| ())
    }

    /// Advances to time `t_out` (a cycle: every particle is synchronised at its end), calling
    /// `progress` after each kick event.
    pub fn advance_to(&mut self, t_out: f64, mut progress: impl FnMut(&Self)) -> Result<(), DriverError> {
        if !(t_out > self.time) {
            return Ok(());
        }
        self.cycle_start = self.time;
        self.cycle_length = t_out - self.time;
        self.tick = 0;
        self.sort_by_cell();
        let n = self.particles.len();
        // Everybody starts a step at the start of a cycle.
        for k in 0..n {
            self.bins[k] = self.bin_for(self.wanted_dt[k])?;
        }
        self.limit_bins_at_start()?;
        for s in &mut self.stats {
            *s = StepStats::default();
        }
        if let Some(a) = self.initial_accelerations.take() {
            for ((predictor, &bin), a) in self.predictors.iter_mut().zip(&self.bins).zip(a) {
                predictor.set(bin, a);
            }
        }
        while self.tick < CYCLE {
            self.counters.events += 1;
            let event_start = std::time::Instant::now();
            let (density_before, force_before) = (self.counters.seconds_density, self.counters.seconds_force);
            let finest = self.bins.iter().copied().max().unwrap_or(0);
            let next = bins::next_event(self.tick, finest).min(CYCLE);
            self.drift_to(next);
            if let Some(b) = bins::midpoint_bin(self.tick)
                && self.bins.contains(&b)
            {
                self.kick_bin(b)?;
                progress(self);
            }
            self.synchronise()?;
            let spent = event_start.elapsed().as_secs_f64();
            let inner = (self.counters.seconds_density - density_before) + (self.counters.seconds_force - force_before);
            self.counters.seconds_other += (spent - inner).max(0.0);
        }
        self.time = t_out;
        Ok(())
    }

    fn bin_for(&self, dt: f64) -> Result<u8, DriverError> {
        bins::bin_for(dt, self.cycle_length).ok_or(DriverError::TimeStepTooSmall { dt, time: self.time })
    }

    fn time_at(&self, tick: u64) -> f64 {
        self.cycle_start + self.cycle_length * (tick as f64 / CYCLE as f64)
    }

    fn drift_to(&mut self, tick: u64) {
        let t_new = if tick == CYCLE { self.cycle_start + self.cycle_length } else { self.time_at(tick) };
        let dt = T::lit(t_new - self.time);
        let domain = self.domain;
        self.particles.par_iter_mut().for_each(|p| p.position = domain.wrap(p.position + p.velocity * dt));
        self.time = t_new;
        self.tick = tick;
    }

    /// Reorders the particle arrays in cell order, for memory locality.
    fn sort_by_cell(&mut self) {
        let positions: Vec<Vector<T, D>> = self.particles.iter().map(|p| p.position).collect();
        let grid = self.grid(&positions);
        let order: Vec<usize> = grid.order().iter().map(|&i| i as usize).collect();
        fn permute<X: Clone>(v: &mut Vec<X>, order: &[usize]) {
            *v = order.iter().map(|&i| v[i].clone()).collect();
        }
        permute(&mut self.particles, &order);
        permute(&mut self.ids, &order);
        permute(&mut self.derived, &order);
        permute(&mut self.gradients, &order);
        permute(&mut self.bins, &order);
        permute(&mut self.stats, &order);
        permute(&mut self.wanted_dt, &order);
        permute(&mut self.predictors, &order);
    }

    /// Every particle's support radius H = γ_K h, times `factor`.
    fn supports(&self, factor: T) -> Vec<T> {
        self.particles.iter().map(|p| self.kernel.support_radius(p.h) * factor).collect()
    }

    /// A cell grid sized for the typical support H (the 75th percentile): cells of 1.25 H, the
    /// density pass's gather radius, so that most queries visit 3^D cells and the few
    /// particles with larger supports visit more.
    fn grid(&self, positions: &[Vector<T, D>]) -> CellGrid<T, D> {
        let mut supports = self.supports(T::lit(1.25));
        let q = (supports.len() * 3 / 4).min(supports.len() - 1);
        let (_, typical, _) =
            supports.select_nth_unstable_by(q, |a, b| a.partial_cmp(b).unwrap_or(core::cmp::Ordering::Equal));
        let width = (*typical).min(T::lit(0.5) * self.domain.smallest_periodic_size());
        CellGrid::new(&self.domain, positions, width)
    }

    fn positions(&self) -> Vec<Vector<T, D>> {
        self.particles.iter().map(|p| p.position).collect()
    }

    /// Solves h and the density pass for the particles in `set`; returns the cell grid it used.
    fn density(&mut self, set: &[u32]) -> Result<CellGrid<T, D>, DriverError> {
        let start = std::time::Instant::now();
        let result = self.density_timed(set);
        self.counters.seconds_density += start.elapsed().as_secs_f64();
        result
    }

    fn density_timed(&mut self, set: &[u32]) -> Result<CellGrid<T, D>, DriverError> {
        let positions = self.positions();
        let grid = self.grid(&positions);
        {
            let results = self.density_on(&grid, set);
            for (&k, r) in set.iter().zip(results) {
                let k = k as usize;
                match r {
                    DensityOutcome::Done(h, d) => {
                        self.particles[k].h = h;
                        self.derived[k] = d;
                    }
                    DensityOutcome::Unsolved(solved) => {
                        let reason = match solved {
                            Solved::NotConverged { h } => format!(
                                "no convergence in {} iterations (last h = {:e})",
                                self.config.smoothing.max_iterations,
                                h.as_f64()
                            ),
                            _ => "its support would exceed half the periodic box (too few neighbours)".into(),
                        };
                        return Err(DriverError::SmoothingLength { id: self.ids[k], reason });
                    }
                    DensityOutcome::Scheme(e) => return Err(DriverError::Scheme { id: self.ids[k], source: e }),
                }
            }
            self.counters.density_updates += set.len() as u64;
            if self.scheme.needs_gradients() {
                self.gradient_pass(&grid, set);
            }
            Ok(grid)
        }
    }

    fn density_on(&self, grid: &CellGrid<T, D>, set: &[u32]) -> Vec<DensityOutcome<T>> {
        let weight = self.scheme.weight();
        set.par_iter()
            .map_init(
                || (Vec::new(), Vec::new()),
                |(candidates, masses): &mut Gathered<T, D>, &k| {
                    let k = k as usize;
                    let pk = &self.particles[k];
                    // Gather within 1.25 H of the current h; a solve that grows beyond gathers again.
                    let limit = T::lit(0.5 * 0.999_999) * self.domain.smallest_periodic_size();
                    let mut reach = (self.kernel.support_radius(pk.h) * T::lit(1.25)).min(limit);
                    let h = loop {
                        candidates.clear();
                        grid.for_each_within(pk.position, reach, |j, d| candidates.push((j, d, d.norm())));
                        masses.clear();
                        masses.extend(candidates.iter().map(|&(j, _, r)| (self.particles[j].mass, r)));
                        match self.config.smoothing.solve(&self.kernel, pk.mass, pk.h, masses, reach) {
                            Solved::Converged { h, .. } => break h,
                            Solved::OutOfReach if reach < limit => reach = (reach * T::lit(1.5)).min(limit),
                            other => return DensityOutcome::Unsolved(other),
                        }
                    };
                    let pk = Particle { h, ..*pk };
                    let mut sum = DensitySum::default();
                    for &(j, d, r) in candidates.iter() {
                        if j == k {
                            sum.add_self(&self.kernel, weight.of(&pk), &pk);
                        } else {
                            sum.add_neighbour(
                                &self.kernel,
                                weight.of(&self.particles[j]),
                                &pk,
                                &self.particles[j],
                                &Pair { r_ij: d, r },
                            );
                        }
                    }
                    match self.scheme.finish_density(&pk, &sum) {
                        Ok(d) => DensityOutcome::Done(h, d),
                        Err(e) => DensityOutcome::Scheme(e),
                    }
                },
            )
            .collect()
    }

    fn gradient_pass(&mut self, grid: &CellGrid<T, D>, set: &[u32]) {
        let gradients: Vec<Gradients<T, D>> = set
            .par_iter()
            .map(|&k| {
                let k = k as usize;
                let pk = &self.particles[k];
                let mut g = GradientSum::default();
                grid.for_each_within(pk.position, self.kernel.support_radius(pk.h), |j, d| {
                    if j != k {
                        let pair = Pair { r_ij: d, r: d.norm() };
                        g.add_neighbour(
                            &self.kernel,
                            (pk, &self.derived[k]),
                            (&self.particles[j], &self.derived[j]),
                            &pair,
                        );
                    }
                });
                g.finish()
            })
            .collect();
        for (&k, g) in set.iter().zip(gradients) {
            self.gradients[k as usize] = g;
        }
    }

    /// The summed pair forces on each particle of `set` over its neighbours j with
    /// `involved[j]` and `active(k, j)`, with the number of pairs evaluated.
    fn forces(
        &self,
        grid: &CellGrid<T, D>,
        set: &[u32],
        involved: &[bool],
        active: impl Fn(usize, usize) -> bool + Sync,
    ) -> Result<Vec<(Force<T, D>, u64)>, DriverError> {
        let positions = self.positions();
        let supports = self.supports(T::one());
        let pairs = Pairs::new(grid, &positions, &supports);
        let gradients = self.scheme.needs_gradients();
        let side = |k: usize| Side {
            particle: &self.particles[k],
            derived: &self.derived[k],
            gradients: if gradients { Some(&self.gradients[k]) } else { None },
        };
        set.par_iter()
            .map(|&k| {
                let k = k as usize;
                let mut acc = Force::default();
                let mut error = None;
                let mut evaluations = 0u64;
                pairs.for_each(k, |j, d| {
                    if !involved[j] || !active(k, j) || error.is_some() {
                        return;
                    }
                    let r = d.norm();
                    match self.scheme.force(&self.kernel, &side(k), &side(j), &Pair { r_ij: d, r }) {
                        Ok(f) => acc.accumulate(&f),
                        Err(e) => error = Some(DriverError::Scheme { id: self.ids[k], source: e }),
                    }
                    evaluations += 1;
                });
                match error {
                    Some(e) => Err(e),
                    None => Ok((acc, evaluations)),
                }
            })
            .collect::<Result<Vec<_>, _>>()
    }

    /// The kick at the midpoint of the bin-b steps.
    fn kick_bin(&mut self, b: u8) -> Result<(), DriverError> {
        let n = self.particles.len();
        let core: Vec<u32> = (0..n as u32).filter(|&k| self.bins[k as usize] == b).collect();
        // Involved: the core and every particle within interaction range of it (with a margin
        // for the h that is about to be solved); a second ring for the gradients of schemes
        // that reconstruct.
        let positions = self.positions();
        let grid = self.grid(&positions);
        let supports = self.supports(T::lit(1.1));
        let pairs = Pairs::new(&grid, &positions, &supports);
        let ring = |set: &[u32], marks: &mut Vec<bool>| {
            let mut added = Vec::new();
            for &k in set {
                pairs.for_each(k as usize, |j, _| {
                    if !marks[j] {
                        marks[j] = true;
                        added.push(j as u32);
                    }
                });
            }
            added
        };
        let mut involved = vec![false; n];
        for &k in &core {
            involved[k as usize] = true;
        }
        let halo = ring(&core, &mut involved);
        let mut kicked: Vec<u32> = core.iter().chain(&halo).copied().collect();
        let mut density_set = kicked.clone();
        if self.scheme.needs_gradients() {
            let mut marks = involved.clone();
            density_set.extend(ring(&kicked, &mut marks));
        }
        density_set.sort_unstable();
        kicked.sort_unstable();
        let dt = T::lit(self.cycle_length / (1u64 << b) as f64);
        // Time-centred velocities for the velocity-dependent terms (du/dt, viscosity, the
        // Riemann states): v + ½ dt_b â with â the particle's acceleration at its last bin-b
        // kick. With them the per-pair identity Σ m v_c·Δv + m Δu = 0 leaves an energy error of
        // ½ m dt²(a − â)·a per kick, second order, where the uncentred v would leave ½ m |Δv|².
        let original: Vec<Vector<T, D>> = density_set.iter().map(|&k| self.particles[k as usize].velocity).collect();
        for &k in &density_set {
            let k = k as usize;
            let a_hat = self.predictors[k].get(b);
            self.particles[k].velocity += a_hat * (T::lit(0.5) * dt);
        }
        let grid = self.density(&density_set);
        let bins_now = &self.bins;
        let force_start = std::time::Instant::now();
        let forces = match &grid {
            Ok(grid) => Some(self.forces(grid, &kicked, &involved, |k, j| bins_now[k].max(bins_now[j]) == b)),
            Err(_) => None,
        };
        self.counters.seconds_force += force_start.elapsed().as_secs_f64();
        for (&k, v) in density_set.iter().zip(&original) {
            self.particles[k as usize].velocity = *v;
        }
        grid?;
        let forces = forces.expect("forces are computed when the density pass succeeds")?;
        for (&k, (f, evaluations)) in kicked.iter().zip(&forces) {
            if *evaluations == 0 {
                // A neighbour of the core whose pairs are all in other bins.
                continue;
            }
            self.counters.pair_evaluations += evaluations;
            let k = k as usize;
            let a_hat = self.predictors[k].get(b);
            self.predictors[k].set(b, f.dv_dt);
            self.apply_kick(k, f.dv_dt * dt, f.du_dt * dt, a_hat * (T::lit(0.5) * dt))?;
            let s = &mut self.stats[k];
            s.v_sig = s.v_sig.max(f.v_sig);
        }
        self.counters.steps += 1;
        self.counters.particle_updates += core.len() as u64;
        Ok(())
    }

    /// Applies a kick Δv, Δu to particle k as a total-energy update: the pair work went into u at
    /// the centred velocity v + `centring` (`centring` = ½ dt â, or zero), the kinetic energy
    /// changes at v + ½Δv, so (centring − ½Δv)·Δv, second order in dt, is added to u, unless
    /// that would take more than half of u (counted in `energy_corrections_skipped`). A kick
    /// that would cool below [`U_FLOOR`] of u is held there (counted in `cooling_floor_hits`).
    fn apply_kick(&mut self, k: usize, dv: Vector<T, D>, du: T, centring: Vector<T, D>) -> Result<(), DriverError> {
        let p = &mut self.particles[k];
        let u_before = p.u;
        p.velocity += dv;
        p.u += du;
        if p.u < T::lit(U_FLOOR) * u_before {
            p.u = T::lit(U_FLOOR) * u_before;
            self.counters.cooling_floor_hits += 1;
        }
        let correction = (centring - dv * T::lit(0.5)).dot(dv);
        if p.u + correction >= T::lit(0.5) * p.u {
            p.u += correction;
        } else {
            self.counters.energy_corrections_skipped += 1;
        }
        if !(p.u >= T::zero() && p.u.is_finite() && p.velocity.is_finite()) {
            return Err(DriverError::Unphysical { id: self.ids[k], time: self.time, u: p.u.as_f64() });
        }
        let s = &mut self.stats[k];
        s.dv += dv;
        s.du += du;
        Ok(())
    }

    /// The next step particle k asks for after a step of length `dt_step` (its statistics).
    fn criterion(&self, k: usize, dt_step: f64) -> f64 {
        let p = &self.particles[k];
        let s = &self.stats[k];
        let h = p.h.as_f64();
        let v_sig = s.v_sig.as_f64().max(self.derived[k].sound_speed.as_f64());
        let mut dt = if v_sig > 0.0 { self.config.courant * h / v_sig } else { f64::INFINITY };
        let a = s.dv.norm().as_f64() / dt_step;
        if a > 0.0 {
            dt = dt.min(self.config.force_factor * (h / a).sqrt());
        }
        let du = s.du.as_f64() / dt_step;
        if du < 0.0 {
            dt = dt.min(self.config.energy_factor * p.u.as_f64() / -du);
        }
        dt
    }

    /// Ends the steps of the particles synchronised now and chooses their next bins.
    fn synchronise(&mut self) -> Result<(), DriverError> {
        let tick = self.tick;
        let n = self.particles.len();
        let synced: Vec<usize> = (0..n).filter(|&k| bins::is_synchronised(self.bins[k], tick)).collect();
        if synced.is_empty() {
            return Ok(());
        }
        for &k in &synced {
            let step = self.cycle_length / (1u64 << self.bins[k]) as f64;
            self.wanted_dt[k] = self.criterion(k, step);
            self.stats[k] = StepStats::default();
        }
        if tick == CYCLE {
            return Ok(());
        }
        let allowed = bins::coarsest_allowed(tick);
        if self.config.global_dt {
            // Everybody is synchronised together in global mode.
            let mut b = allowed;
            for k in 0..n {
                b = b.max(self.bin_for(self.wanted_dt[k])?);
            }
            self.bins.iter_mut().for_each(|x| *x = b);
            return Ok(());
        }
        let old: Vec<u8> = synced.iter().map(|&k| self.bins[k]).collect();
        let mut new_bins = Vec::with_capacity(synced.len());
        for &k in &synced {
            new_bins.push(self.bin_for(self.wanted_dt[k])?.max(allowed));
        }
        for (&k, &b) in synced.iter().zip(&new_bins) {
            self.bins[k] = b;
        }
        // The neighbour limiter for the particles starting a step now.
        let limited = self.limited_bins(&synced);
        for (&k, b) in synced.iter().zip(limited) {
            self.bins[k] = self.bins[k].max(b.max(allowed)).min(FINEST);
        }
        let refined: Vec<usize> =
            synced.iter().zip(&old).filter(|&(&k, &b)| self.bins[k] > b).map(|(&k, _)| k).collect();
        if !refined.is_empty() {
            self.wake_up(&refined)?;
        }
        Ok(())
    }

    /// Saitoh & Makino (2009)'s wake-up: a particle in the middle of a step whose neighbour has
    /// just moved to a bin more than [`MAX_BIN_GAP`] finer is moved to a finer bin now, instead
    /// of at the end of its step. Each of its pairs whose bin changes has its current step cut
    /// at this tick: a pair not yet kicked (before its midpoint) receives the kick for the
    /// elapsed part, a pair already kicked for its whole step gives back the part not lived, both
    /// with the forces of now, on both particles with the same weight (so momentum stays exact).
    fn wake_up(&mut self, refined: &[usize]) -> Result<(), DriverError> {
        let tick = self.tick;
        let n = self.particles.len();
        let positions = self.positions();
        let grid = self.grid(&positions);
        let supports = self.supports(T::one());
        let pairs = Pairs::new(&grid, &positions, &supports);
        let allowed = bins::coarsest_allowed(tick);
        let mut target = vec![0u8; n];
        let mut woken = Vec::new();
        for &k in refined {
            let want = self.bins[k].saturating_sub(MAX_BIN_GAP).max(allowed);
            pairs.for_each(k, |j, _| {
                if self.bins[j] < want && !bins::is_synchronised(self.bins[j], tick) {
                    if target[j] == 0 {
                        woken.push(j);
                    }
                    target[j] = target[j].max(want);
                }
            });
        }
        if woken.is_empty() {
            return Ok(());
        }
        woken.sort_unstable();
        let old_bins = self.bins.clone();
        for &j in &woken {
            self.bins[j] = target[j];
            self.stats[j] = StepStats::default();
        }
        let new_bins = self.bins.clone();
        // The weight (in ticks, signed) with which a pair's current step is cut now.
        let cut = move |a: usize, c: usize| -> i64 {
            let old = old_bins[a].max(old_bins[c]);
            if new_bins[a].max(new_bins[c]) == old {
                return 0;
            }
            let s = bins::step(old);
            let elapsed = tick % s;
            if elapsed == 0 {
                0
            } else if 2 * elapsed >= s {
                elapsed as i64 - s as i64
            } else {
                elapsed as i64
            }
        };
        // Affected: the woken particles and their neighbours (whose pairs with them change).
        let mut affected_mark = vec![false; n];
        for &j in &woken {
            affected_mark[j] = true;
        }
        let mut affected = woken.clone();
        let margin = self.supports(T::lit(1.1));
        let ring = Pairs::new(&grid, &positions, &margin);
        for &j in &woken {
            ring.for_each(j, |l, _| {
                if !affected_mark[l] {
                    affected_mark[l] = true;
                    affected.push(l);
                }
            });
        }
        affected.sort_unstable();
        let set: Vec<u32> = affected.iter().map(|&k| k as u32).collect();
        let grid = self.density(&set)?;
        let tick_time = self.cycle_length / CYCLE as f64;
        // Forces per weight class: the weight differs by pair, so accumulate weighted sums.
        let weighted: Vec<(Vector<T, D>, T)> = {
            let positions = self.positions();
            let supports = self.supports(T::one());
            let pairs = Pairs::new(&grid, &positions, &supports);
            let gradients = self.scheme.needs_gradients();
            let side = |k: usize| Side {
                particle: &self.particles[k],
                derived: &self.derived[k],
                gradients: if gradients { Some(&self.gradients[k]) } else { None },
            };
            let results: Result<Vec<(Vector<T, D>, T)>, DriverError> = set
                .par_iter()
                .map(|&a| {
                    let a = a as usize;
                    let (mut dv, mut du) = (Vector::zero(), T::zero());
                    let mut error = None;
                    pairs.for_each(a, |c, d| {
                        if !affected_mark[c] || error.is_some() {
                            return;
                        }
                        let w = cut(a, c);
                        let r = d.norm();
                        if w == 0 {
                            return;
                        }
                        match self.scheme.force(&self.kernel, &side(a), &side(c), &Pair { r_ij: d, r }) {
                            Ok(f) => {
                                let weight = T::lit(w as f64 * tick_time);
                                dv += f.dv_dt * weight;
                                du += f.du_dt * weight;
                            }
                            Err(e) => error = Some(DriverError::Scheme { id: self.ids[a], source: e }),
                        }
                    });
                    match error {
                        Some(e) => Err(e),
                        None => Ok((dv, du)),
                    }
                })
                .collect();
            results?
        };
        for (&a, (dv, du)) in affected.iter().zip(weighted) {
            // As in a kick, with the uncentred velocity (no prediction).
            self.apply_kick(a, dv, du, Vector::zero())?;
            if woken.contains(&a) {
                self.stats[a] = StepStats::default();
            }
        }
        self.counters.wake_ups += woken.len() as u64;
        Ok(())
    }

    /// For each particle of `set`: the finest neighbour bin minus the allowed gap.
    fn limited_bins(&self, set: &[usize]) -> Vec<u8> {
        let positions = self.positions();
        let grid = self.grid(&positions);
        let supports = self.supports(T::one());
        let pairs = Pairs::new(&grid, &positions, &supports);
        set.par_iter()
            .map(|&k| {
                let mut finest = 0u8;
                pairs.for_each(k, |j, _| finest = finest.max(self.bins[j]));
                finest.saturating_sub(MAX_BIN_GAP)
            })
            .collect()
    }

    /// At the start of a cycle everybody starts a step: apply the global or limiter rule.
    fn limit_bins_at_start(&mut self) -> Result<(), DriverError> {
        if self.config.global_dt {
            let b = self.bins.iter().copied().max().unwrap_or(0);
            self.bins.iter_mut().for_each(|x| *x = b);
            return Ok(());
        }
        // Propagate the limiter a few rings out so that a fine region is wrapped in a smooth
        // transition of bins.
        let all: Vec<usize> = (0..self.particles.len()).collect();
        for _ in 0..4 {
            let limited = self.limited_bins(&all);
            let mut changed = false;
            for (k, b) in limited.into_iter().enumerate() {
                if b > self.bins[k] {
                    self.bins[k] = b;
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        Ok(())
    }
}

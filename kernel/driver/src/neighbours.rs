//! The neighbour search: a cell grid over all particles, kept across steps while the particles
//! drift less than a fraction of a cell, and a small grid of the particles whose support is
//! larger than a cell, rebuilt at every step.
//!
//! Pairs are symmetric: (i, j) interact when |r_ij| < max(H_i, H_j). A query from i covers
//! max(H_i, w) on the main grid (w its cell width): it finds every j within H_i, and every
//! "small" j (H_j ≤ w) whose support covers i; the "large" ones (H_j > w, e.g. in a rarefied
//! blast bubble) are found from the small grid of large particles within the largest such
//! support.

use crate::cells::{CellGrid, Keep, PairReach, PositionColumns, SubGrid};
use crate::domain::Domain;
use gdisph_kernel::{Real, Vector};
use rayon::prelude::*;

/// When the main grid is rebuilt: once the largest drift since the build exceeds this
/// fraction of a cell (a query then visits cells within r + drift), or once more than
/// [`LARGE_FRACTION`] of the particles have outgrown the cells.
pub const DRIFT_FRACTION: f64 = 0.15;

/// See [`DRIFT_FRACTION`].
pub const LARGE_FRACTION: f64 = 0.15;

/// The main grid's cells: this factor times the typical support (the 75th percentile), the
/// density pass's gather radius, so that most queries visit 3^D cells.
pub const CELL_FACTOR: f64 = 1.25;

/// The neighbour structures of one configuration.
#[derive(Debug)]
pub struct Neighbours<T, const D: usize> {
    grid: CellGrid<T, D>,
    /// The positions at the build, to bound the drift.
    built_at: Vec<Vector<T, D>>,
    /// The positions last recorded, as columns: what the gathers scan.
    columns: PositionColumns<T, D>,
    /// The largest drift since the build (an upper bound).
    drift: T,
    /// The particles with supports larger than a cell (in index order), their grid, and the
    /// largest support among them.
    large_members: Vec<u32>,
    large: SubGrid<T, D>,
    large_reach: T,
    /// Grid builds so far.
    pub builds: u64,
}

impl<T: Real, const D: usize> Neighbours<T, D> {
    /// The width of cells for these supports.
    fn width(domain: &Domain<T, D>, supports: &[T]) -> T {
        let mut s: Vec<T> = supports.to_vec();
        let q = (s.len() * 3 / 4).min(s.len().saturating_sub(1));
        let (_, typical, _) =
            s.select_nth_unstable_by(q, |a, b| a.partial_cmp(b).unwrap_or(core::cmp::Ordering::Equal));
        (*typical * T::lit(CELL_FACTOR)).min(T::lit(0.5) * domain.smallest_periodic_size())
    }

    /// Builds the structures for `positions` (wrapped into the box) with support radii
    /// `supports`; returns them with the permutation into cell order, which the caller applies
    /// to its arrays (and to `positions` and `supports`) before the first query.
    pub fn build(domain: &Domain<T, D>, positions: &[Vector<T, D>], supports: &[T]) -> (Self, Vec<u32>) {
        let width = Self::width(domain, supports);
        let (grid, order) = CellGrid::build(domain, positions, width);
        let built_at: Vec<Vector<T, D>> = order.par_iter().map(|&i| positions[i as usize]).collect();
        let sorted_supports: Vec<T> = order.par_iter().map(|&i| supports[i as usize]).collect();
        let mut columns = PositionColumns::default();
        columns.assign(&built_at);
        let mut n = Self {
            grid,
            built_at,
            columns,
            drift: T::zero(),
            large_members: Vec::new(),
            large: SubGrid::new(domain, &[], Vec::new(), width),
            large_reach: T::zero(),
            builds: 1,
        };
        let large = n.large_of(&sorted_supports);
        n.set_large(&n.built_at.clone(), &sorted_supports, large);
        (n, order)
    }

    /// The positions at the last build (in cell order), from which the drift is measured.
    pub fn built_at(&self) -> &[Vector<T, D>] {
        &self.built_at
    }

    /// Whether the structures must be rebuilt for the positions and supports last recorded
    /// ([`update`](Self::update), [`record`](Self::record), [`resupport`](Self::resupport)).
    pub fn stale(&self) -> bool {
        let w = self.grid.width();
        self.drift > T::lit(DRIFT_FRACTION) * w
            || self.large_members.len() as f64 > LARGE_FRACTION * self.built_at.len() as f64
    }

    /// Records the particles' current `positions` (in cell order; also copied into the columns
    /// the buffered gathers scan) and rebuilds the grid of large particles for the current
    /// `supports`.
    pub fn update(&mut self, positions: &[Vector<T, D>], supports: &[T]) {
        let drift2 = positions
            .par_iter()
            .zip(self.built_at.par_iter())
            .map(|(x, x0)| (*x - *x0).norm2())
            .reduce(T::zero, T::max);
        let large = self.large_of(supports);
        self.record(positions, supports, drift2, large);
    }

    /// [`update`](Self::update) from a sweep the caller made over every particle (fused with
    /// its own work, so that an event reads the arrays once): `drift2` the largest squared
    /// distance of `positions` from [`built_at`](Self::built_at), `large` the particles, in
    /// index order, whose support exceeds [`small_reach`](Self::small_reach).
    pub fn record(&mut self, positions: &[Vector<T, D>], supports: &[T], drift2: T, large: Vec<u32>) {
        self.drift = drift2.sqrt();
        self.columns.assign(positions);
        self.set_large(positions, supports, large);
    }

    /// [`update`](Self::update) when only the supports of `changed` (in index order) have
    /// changed since the last one, and no position: the large set is updated from theirs, in
    /// O(changed + large) instead of O(N), with the same result.
    pub fn resupport(&mut self, positions: &[Vector<T, D>], supports: &[T], changed: &[u32]) {
        let w = self.grid.width();
        let old = core::mem::take(&mut self.large_members);
        let mut large = Vec::with_capacity(old.len() + changed.len());
        let mut k = 0;
        for &c in changed {
            while k < old.len() && old[k] < c {
                large.push(old[k]);
                k += 1;
            }
            k += usize::from(k < old.len() && old[k] == c);
            if supports[c as usize] > w {
                large.push(c);
            }
        }
        large.extend_from_slice(&old[k..]);
        self.set_large(positions, supports, large);
    }

    /// The particles, in index order, whose support exceeds the cells.
    fn large_of(&self, supports: &[T]) -> Vec<u32> {
        let w = self.grid.width();
        (0..supports.len() as u32).into_par_iter().filter(|&j| supports[j as usize] > w).collect()
    }

    fn set_large(&mut self, positions: &[Vector<T, D>], supports: &[T], members: Vec<u32>) {
        let w = self.grid.width();
        self.large_reach = members.iter().map(|&j| supports[j as usize]).fold(T::zero(), T::max);
        self.large = SubGrid::new(self.grid.domain(), positions, members.clone(), self.large_reach.max(w));
        self.large_members = members;
    }

    /// The box.
    pub fn domain(&self) -> &Domain<T, D> {
        self.grid.domain()
    }

    /// The largest drift since the build.
    pub fn drift(&self) -> T {
        self.drift
    }

    /// Calls `f(j, r_ij)` for every j (i itself included, with r_ij = 0) within `radius` of
    /// `positions[i]`.
    #[inline]
    pub fn gather(&self, positions: &[Vector<T, D>], i: usize, radius: T, f: impl FnMut(usize, Vector<T, D>)) {
        self.grid.for_each_within(positions, positions[i], radius, self.drift, f);
    }

    /// Appends `(j, r_ij, |r_ij|)` to `out` for every j that [`gather`](Self::gather) visits,
    /// in the same order, without a branch per candidate (see [`CellGrid::gather_within`]).
    /// The candidates are scanned in the positions last [recorded](Self::record), held as
    /// columns, which `positions` (whose i-th gives the query point) must equal.
    #[inline]
    pub fn gather_into(
        &self,
        positions: &[Vector<T, D>],
        i: usize,
        radius: T,
        out: &mut Vec<(usize, Vector<T, D>, T)>,
    ) {
        debug_assert_eq!(self.columns.len(), positions.len(), "positions not recorded");
        self.grid.gather_within(&self.columns, positions[i], radius, self.drift, out);
    }

    /// The radius a query must cover to find every j whose support (at most the small-support
    /// threshold, the main grid's cell width) reaches i; larger ones are listed by
    /// [`for_each_large_reaching`](Self::for_each_large_reaching).
    pub fn small_reach(&self) -> T {
        self.grid.width()
    }

    /// Calls `f(j, r_ij)` for every "large" j ≠ i (support above
    /// [`small_reach`](Self::small_reach)) whose support reaches i, |r_ij| < H_j, and that lies
    /// at `h_i` or beyond.
    #[inline]
    pub fn for_each_large_reaching(
        &self,
        positions: &[Vector<T, D>],
        supports: &[T],
        i: usize,
        h_i: T,
        mut f: impl FnMut(usize, Vector<T, D>),
    ) {
        if self.large_reach > T::zero() {
            let h2 = h_i * h_i;
            self.large.for_each_within(positions[i], self.large_reach, |j, d| {
                let r2 = d.norm2();
                if j != i && r2 >= h2 && r2 < supports[j] * supports[j] {
                    f(j, d);
                }
            });
        }
    }

    /// The test the pair queries of a particle with support `h_i` apply to the small
    /// candidates: within H_i, or within their own H_j ≤ the cells' width (the larger ones
    /// come from [`for_each_large_reaching`](Self::for_each_large_reaching)).
    #[inline(always)]
    fn pair_reach<'a>(&self, supports: &'a [T], h_i: T) -> PairReach<'a, T> {
        PairReach { own2: h_i * h_i, supports, small: self.grid.width() }
    }

    /// Calls `f(j, r_ij)` once for every j ≠ i with |r_ij| < max(H_i, H_j), `supports` the
    /// current support radii H.
    #[inline]
    pub fn for_each_pair(
        &self,
        positions: &[Vector<T, D>],
        supports: &[T],
        i: usize,
        mut f: impl FnMut(usize, Vector<T, D>),
    ) {
        let (w, h_i) = (self.grid.width(), supports[i]);
        let pairs = self.pair_reach(supports, h_i);
        self.grid.for_each_pair_within(positions, positions[i], h_i.max(w), self.drift, pairs, |j, d| {
            if j != i {
                f(j, d);
            }
        });
        self.for_each_large_reaching(positions, supports, i, h_i, f);
    }

    /// [`for_each_pair`](Self::for_each_pair) in the same order, the candidates gathered first
    /// into `buffer` without a branch per candidate ([`CellGrid::gather_pairs_squared`]): the hot
    /// loops' form, where a mispredicted test for each of the 3^D cells' particles costs more
    /// than the write. Scans the recorded positions, as [`gather_into`](Self::gather_into).
    #[inline]
    pub fn for_each_pair_buffered(
        &self,
        positions: &[Vector<T, D>],
        supports: &[T],
        i: usize,
        buffer: &mut Vec<(usize, Vector<T, D>, T)>,
        mut f: impl FnMut(usize, Vector<T, D>),
    ) {
        let (w, h_i) = (self.grid.width(), supports[i]);
        buffer.clear();
        debug_assert_eq!(self.columns.len(), positions.len(), "positions not recorded");
        let pairs = self.pair_reach(supports, h_i);
        self.grid.gather_pairs_squared(&self.columns, positions[i], h_i.max(w), self.drift, pairs, buffer);
        for &(j, d, _) in buffer.iter() {
            if j != i {
                f(j, d);
            }
        }
        self.for_each_large_reaching(positions, supports, i, h_i, f);
    }

    /// [`for_each_pair`](Self::for_each_pair) in the same order, the small partners taken from
    /// `listed` (in the scan's order, a superset of those within max(H_i, H_j) with H_j at most
    /// [`small_reach`](Self::small_reach), as the density pass lists them) instead of a scan of
    /// the cells, their separations redone as the scan forms them
    /// ([`Domain::scanned_separation`]): the same pairs and the same r_ij bit for bit unless the
    /// scan wraps the whole box.
    #[inline]
    pub fn for_each_pair_listed(
        &self,
        positions: &[Vector<T, D>],
        supports: &[T],
        i: usize,
        listed: impl Iterator<Item = usize>,
        mut f: impl FnMut(usize, Vector<T, D>),
    ) {
        let h_i = supports[i];
        let pairs = self.pair_reach(supports, h_i);
        let (domain, x_i) = (self.grid.domain(), positions[i]);
        // A branch per entry, not a scan's bit mask over blocks: the mask took more
        // instructions (2 % of a run) than the mispredictions it saved.
        for j in listed {
            let d = domain.scanned_separation(x_i, positions[j]);
            if pairs.keeps(j, d.norm2()) {
                f(j, d);
            }
        }
        self.for_each_large_reaching(positions, supports, i, h_i, f);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn resupporting_a_few_particles_finds_the_large_set_a_full_update_finds() {
        let domain = Domain { lo: Vector::splat(0.0), size: Vector::splat(1.0), periodic: [true; 2] };
        let n = 500;
        let positions: Vec<Vector<f64, 2>> =
            (0..n).map(|k| Vector::new([(k as f64 * 0.618_034).fract(), (k as f64 * 0.414_214).fract()])).collect();
        let mut supports: Vec<f64> = (0..n).map(|k| if k % 23 == 0 { 0.3 } else { 0.05 }).collect();
        let (mut nb, order) = Neighbours::build(&domain, &positions, &supports);
        let x: Vec<Vector<f64, 2>> = order.iter().map(|&i| positions[i as usize]).collect();
        supports = order.iter().map(|&i| supports[i as usize]).collect();
        let w = nb.small_reach();
        // Some large ones shrink, some small ones grow, some change and stay what they were.
        let changed: Vec<u32> = (0..n as u32).filter(|k| k % 7 == 0).collect();
        for &k in &changed {
            let h = &mut supports[k as usize];
            *h = if *h > w {
                0.5 * w
            } else if k % 2 == 0 {
                2.0 * w
            } else {
                0.9 * w
            };
        }
        nb.resupport(&x, &supports, &changed);
        let (resupported, reach) = (nb.large_members.clone(), nb.large_reach);
        nb.update(&x, &supports);
        assert!(resupported.len() > n / 23, "the grown ones joined");
        assert_eq!(resupported, nb.large_members);
        assert_eq!(reach, nb.large_reach);
    }

    #[test]
    fn pairs_are_exactly_the_symmetric_brute_force_pairs() {
        let domain = Domain { lo: Vector::splat(0.0), size: Vector::splat(1.0), periodic: [true; 2] };
        let n = 400;
        let positions: Vec<Vector<f64, 2>> =
            (0..n).map(|k| Vector::new([(k as f64 * 0.618_034).fract(), (k as f64 * 0.414_214).fract()])).collect();
        // A few particles with much larger supports.
        let supports: Vec<f64> =
            (0..n).map(|k| if k % 37 == 0 { 0.3 } else { 0.06 + 0.02 * ((k % 5) as f64) }).collect();
        let (nb, order) = Neighbours::build(&domain, &positions, &supports);
        let x: Vec<Vector<f64, 2>> = order.iter().map(|&i| positions[i as usize]).collect();
        let h: Vec<f64> = order.iter().map(|&i| supports[i as usize]).collect();
        let mut listed_checks = 0;
        for i in 0..n {
            let mut found = Vec::new();
            nb.for_each_pair(&x, &h, i, |j, _| found.push(j));
            let mut buffered = Vec::new();
            nb.for_each_pair_buffered(&x, &h, i, &mut Vec::new(), |j, d| buffered.push((j, d)));
            assert_eq!(found, buffered.iter().map(|p| p.0).collect::<Vec<_>>(), "particle {i}: the two forms");
            // From a list as the density pass makes it (a wider gather cut to max(H_i, w)): the
            // same pairs, in the same order, with the same separations bit for bit; for the
            // small i, whose wider gather does not wrap this small box (the large ones' does).
            let cut = h[i].max(nb.small_reach());
            if h[i] <= nb.small_reach() {
                let mut gathered = Vec::new();
                nb.gather_into(&x, i, 1.25 * cut, &mut gathered);
                let listed = gathered.iter().filter(|&&(j, d, _)| j != i && d.norm2() < cut * cut).map(|c| c.0);
                let mut from_list = Vec::new();
                nb.for_each_pair_listed(&x, &h, i, listed, |j, d| from_list.push((j, d)));
                assert_eq!(from_list, buffered, "particle {i}: from the list");
                listed_checks += usize::from(buffered.iter().any(|&(j, _)| h[j] > h[i]));
            }
            found.sort();
            let mut expected: Vec<usize> =
                (0..n).filter(|&j| j != i && domain.minimum_image(x[i] - x[j]).norm() < h[i].max(h[j])).collect();
            expected.sort();
            assert_eq!(found, expected, "particle {i}");
        }
        // Lists that must reach partners beyond the query's own support.
        assert!(listed_checks > n / 2, "{listed_checks} small queries with larger partners");
    }
}

//! Cell-linked lists: particles binned into a regular grid by a counting sort, O(N).
//!
//! The grid does not own the particles: [`CellGrid::build`] returns the permutation that puts
//! them in cell order, the caller stores its arrays in that order, and a cell is then a
//! contiguous index range of the caller's arrays, read sequentially by a query. Between two
//! builds the particles drift; a query of radius r visits the cells within r + δ, δ the
//! largest drift since the build, and tests the current positions, so the grid stays exact
//! until it is rebuilt (when δ grows beyond a fraction of a cell, as SWIFT does).

use crate::domain::Domain;
use gdisph_kernel::{Real, Vector};
use rayon::prelude::*;

/// Particles (in cell order) sorted into a regular grid of cells.
#[derive(Clone, Debug)]
pub struct CellGrid<T, const D: usize> {
    domain: Domain<T, D>,
    lo: Vector<T, D>,
    inv_width: Vector<T, D>,
    cells: [usize; D],
    /// `start[c]..start[c + 1]`: the particles of cell c.
    start: Vec<u32>,
    /// The width the grid was asked for (a query of this radius visits 3^D cells).
    width: T,
}

impl<T: Real, const D: usize> CellGrid<T, D> {
    /// Bins `positions` (inside the box along its periodic directions) into cells of width at
    /// least `width`, in a box whose periodic directions are `domain`'s and whose open ones
    /// span the particles. Returns the grid, valid for the particles reordered by the returned
    /// permutation (`order[k]` is the index, in `positions`, of the k-th particle in cell
    /// order).
    pub fn build(domain: &Domain<T, D>, positions: &[Vector<T, D>], width: T) -> (Self, Vec<u32>) {
        let mut lo = domain.lo;
        let mut extent = domain.size;
        for k in 0..D {
            if !domain.periodic[k] {
                // Open directions: the particles' bounding box.
                let (mut a, mut b) = (T::infinity(), T::neg_infinity());
                for x in positions {
                    a = a.min(x[k]);
                    b = b.max(x[k]);
                }
                if a > b {
                    (a, b) = (T::zero(), T::zero());
                }
                lo[k] = a;
                extent[k] = (b - a).max(width);
            }
        }
        let mut cells = [1usize; D];
        let mut inv_width = Vector::zero();
        for k in 0..D {
            let n = (extent[k] / width).floor().as_f64();
            // Cap the grid so that a tiny width cannot ask for billions of cells.
            cells[k] = (n as usize).clamp(1, 1 << 20);
            inv_width[k] = T::from_count(cells[k]) / extent[k];
        }
        let mut grid = Self { domain: *domain, lo, inv_width, cells, start: Vec::new(), width };
        let total: usize = cells.iter().product();
        let index: Vec<u32> = positions.par_iter().map(|x| grid.cell_of(*x) as u32).collect();
        let mut start = vec![0u32; total + 1];
        for &c in &index {
            start[c as usize + 1] += 1;
        }
        for c in 0..total {
            start[c + 1] += start[c];
        }
        let mut fill = start.clone();
        let mut order = vec![0u32; positions.len()];
        for (i, &c) in index.iter().enumerate() {
            order[fill[c as usize] as usize] = i as u32;
            fill[c as usize] += 1;
        }
        grid.start = start;
        (grid, order)
    }

    /// The width the cells were built for.
    pub fn width(&self) -> T {
        self.width
    }

    /// The box.
    pub fn domain(&self) -> &Domain<T, D> {
        &self.domain
    }

    fn coordinate(&self, x: Vector<T, D>, k: usize) -> usize {
        let c = ((x[k] - self.lo[k]) * self.inv_width[k]).floor().as_f64();
        if c <= 0.0 { 0 } else { (c as usize).min(self.cells[k] - 1) }
    }

    fn cell_of(&self, x: Vector<T, D>) -> usize {
        let mut c = 0;
        for k in (0..D).rev() {
            c = c * self.cells[k] + self.coordinate(x, k);
        }
        c
    }

    /// Calls `f(j, r_ij)` for every particle j (including i itself, with r_ij = 0) whose
    /// minimum-image separation from `x_i` is below `radius`, reading the particles' current
    /// `positions` (in the cell order of the build), each within `drift` of where it was
    /// binned. Any radius works: the search covers as many cells as it takes (every cell once
    /// when the radius spans the box).
    #[inline]
    pub fn for_each_within(
        &self,
        positions: &(impl Positions<T, D> + ?Sized),
        x_i: Vector<T, D>,
        radius: T,
        drift: T,
        mut f: impl FnMut(usize, Vector<T, D>),
    ) {
        self.scan_within(positions, x_i, radius, drift, Within(radius * radius), |r2| r2, |j, d, _| f(j, d));
    }

    /// Calls `f(j, r_ij)` for every particle j (i itself included) that `pairs` keeps among
    /// those [`for_each_within`](Self::for_each_within) `radius` visits, in the same order: the
    /// support test made over each scanned block at once, without a branch per candidate.
    #[inline]
    pub fn for_each_pair_within(
        &self,
        positions: &(impl Positions<T, D> + ?Sized),
        x_i: Vector<T, D>,
        radius: T,
        drift: T,
        pairs: PairReach<'_, T>,
        mut f: impl FnMut(usize, Vector<T, D>),
    ) {
        self.scan_within(positions, x_i, radius, drift, pairs, |r2| r2, |j, d, _| f(j, d));
    }

    /// Appends to `out` every `(j, r_ij, |r_ij|)` that [`for_each_within`](Self::for_each_within)
    /// visits, in the same order, scanned as [`gather_pairs_squared`](Self::gather_pairs_squared)
    /// does, with the square roots taken over each scanned block at once (a vector instruction).
    #[inline]
    pub fn gather_within(
        &self,
        positions: &(impl Positions<T, D> + ?Sized),
        x_i: Vector<T, D>,
        radius: T,
        drift: T,
        out: &mut Vec<(usize, Vector<T, D>, T)>,
    ) {
        self.scan_within(positions, x_i, radius, drift, Within(radius * radius), T::sqrt, |j, d, r| {
            out.push((j, d, r))
        });
    }

    /// Appends to `out` every `(j, r_ij, |r_ij|²)` that
    /// [`for_each_pair_within`](Self::for_each_pair_within) visits, in the same order. A cell's
    /// particles are scanned [`SCAN`] at a time: their |r_ij|² first, in a loop the compiler
    /// vectorises (twice as many f32 lanes as f64), then a bit mask of the pairs, whose set
    /// bits are written out. Fewer than half the candidates of a force query pair in 3D, so a
    /// branch per candidate would be mispredicted for many of them, and writing every
    /// candidate and advancing the count by the comparison makes each write wait for the
    /// previous comparison.
    #[inline]
    pub fn gather_pairs_squared(
        &self,
        positions: &(impl Positions<T, D> + ?Sized),
        x_i: Vector<T, D>,
        radius: T,
        drift: T,
        pairs: PairReach<'_, T>,
        out: &mut Vec<(usize, Vector<T, D>, T)>,
    ) {
        self.scan_within(positions, x_i, radius, drift, pairs, |r2| r2, |j, d, r2| out.push((j, d, r2)));
    }

    /// Calls `sink(j, r_ij, of_r2(|r_ij|²))` for every j that `keep` keeps among the particles
    /// of the cells within `radius` (+ `drift`), in the order of the cells and, within a cell
    /// row, of the particles ([`scan`]); `of_r2` is applied to a whole block at once (a vector
    /// square root for [`gather_within`](Self::gather_within)).
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn scan_within(
        &self,
        positions: &(impl Positions<T, D> + ?Sized),
        x_i: Vector<T, D>,
        radius: T,
        drift: T,
        keep: impl Keep<T>,
        of_r2: impl Fn(T) -> T + Copy,
        mut sink: impl FnMut(usize, Vector<T, D>, T),
    ) {
        self.for_each_cell(x_i, radius + drift, |range, image| match image {
            Image::Shifted(x) => scan(positions, range, keep, of_r2, |k, x_j| x[k] - x_j, &mut sink),
            Image::Minimum(x) => scan(
                positions,
                range,
                keep,
                of_r2,
                |k, x_j| self.domain.minimum_image_component(k, x[k] - x_j),
                &mut sink,
            ),
        });
    }

    /// Calls `f(range, image)` for the cells within `reach` of `x_i`, `range` their particles
    /// and `image` how their separations from `x_i` are formed. The cells of one row along the
    /// first direction are contiguous in the particle order, so a row's cells that share a
    /// periodic image come as one range: a query of about one cell's reach in 3D makes 9–16
    /// calls instead of 27–64, in the same order of particles.
    #[inline(always)]
    fn for_each_cell(&self, x_i: Vector<T, D>, reach: T, mut f: impl FnMut(core::ops::Range<usize>, Image<T, D>)) {
        // Per direction: the first cell and the count of cells to visit (each once), and
        // whether the search wraps around the whole periodic box.
        let mut first = [0i64; D];
        let mut span = [0usize; D];
        let mut spans_box = false;
        for k in 0..D {
            let n = self.cells[k] as i64;
            // The cells that [x_i − reach, x_i + reach] overlaps: 2 or 3 per direction for a
            // reach of about one cell, not the 5 of a symmetric count around x_i's cell.
            let t = ((x_i[k] - self.lo[k]) * self.inv_width[k]).as_f64();
            let r = (reach * self.inv_width[k]).as_f64();
            let (a, b) = ((t - r).floor(), (t + r).floor());
            let (lo, hi) = if self.domain.periodic[k] {
                if b - a + 1.0 >= n as f64 || reach + reach >= self.domain.size[k] {
                    spans_box = true;
                    (0, n - 1)
                } else {
                    (a as i64, b as i64)
                }
            } else {
                (a.clamp(0.0, (n - 1) as f64) as i64, b.clamp(0.0, (n - 1) as f64) as i64)
            };
            first[k] = lo;
            span[k] = (hi - lo + 1) as usize;
        }
        let image = |x: Vector<T, D>| if spans_box { Image::Minimum(x_i) } else { Image::Shifted(x) };
        // The first direction's visited cells, cut where the index runs past the box: at most
        // three pieces (before, inside, beyond), each a contiguous run of cells in one image.
        let n0 = self.cells[0] as i64;
        let (a0, b0) = (first[0], first[0] + span[0] as i64 - 1);
        let pieces: [(i64, i64, i8); 3] = [(a0, b0.min(-1), -1), (a0.max(0), b0.min(n0 - 1), 0), (a0.max(n0), b0, 1)];
        let mut idx = [0usize; D];
        loop {
            // The row, and the period by which its particles are imaged towards x_i when the
            // visited index ran past the box: one subtraction per particle and component then
            // gives the minimum image (particles stay within `drift` of their cell, and the
            // reach is below half the box here).
            let mut row = 0;
            let mut x_row = x_i;
            for k in (1..D).rev() {
                let (wrapped, period) = wrap(first[k] + idx[k] as i64, self.cells[k] as i64);
                row = row * self.cells[k] + wrapped;
                x_row[k] = unshifted(x_row[k], self.domain.size[k], period);
            }
            row *= self.cells[0];
            for &(lo, hi, side) in &pieces {
                if lo > hi {
                    continue;
                }
                let shift = n0 * i64::from(side);
                let (c_lo, c_hi) = (row + (lo - shift) as usize, row + (hi - shift) as usize);
                let range = self.start[c_lo] as usize..self.start[c_hi + 1] as usize;
                if !range.is_empty() {
                    let mut x = x_row;
                    x[0] = unshifted(x[0], self.domain.size[0], side);
                    f(range, image(x));
                }
            }
            let mut k = 1;
            loop {
                if k >= D {
                    return;
                }
                idx[k] += 1;
                if idx[k] < span[k] {
                    break;
                }
                idx[k] = 0;
                k += 1;
            }
        }
    }
}

/// The cell index `raw` wrapped into [0, n), and the periods it ran past: 0 inside, −1 or +1
/// one box before or beyond (a search reaching less than half the box goes no further).
#[inline(always)]
fn wrap(raw: i64, n: i64) -> (usize, i8) {
    if raw < 0 {
        ((raw + n) as usize, -1)
    } else if raw >= n {
        ((raw - n) as usize, 1)
    } else {
        (raw as usize, 0)
    }
}

/// The query coordinate `x` moved by `period` boxes of `size` the other way, so that it
/// images the cells one box before (−1) or beyond (+1) the box; `x` itself for 0 (where the
/// size of an open direction is never read).
#[inline(always)]
fn unshifted<T: Real>(x: T, size: T, period: i8) -> T {
    match period {
        0 => x,
        p if p > 0 => x - size,
        _ => x + size,
    }
}

/// The particles of a cell a scan tests together ([`CellGrid::gather_pairs_squared`]).
pub const SCAN: usize = 8;

/// Which of the scanned candidates a query keeps, by their squared separations.
pub trait Keep<T: Real>: Copy {
    /// Whether candidate `k`, at `r2`, is kept.
    fn keeps(&self, k: usize, r2: T) -> bool;

    /// The bit mask (bit l for candidate `base + l`) of the kept ones of a block.
    #[inline(always)]
    fn block(&self, base: usize, r2: &[T; SCAN]) -> u32 {
        r2.iter().enumerate().fold(0u32, |bits, (l, &r2)| bits | u32::from(self.keeps(base + l, r2)) << l)
    }
}

/// The candidates closer than a radius (given squared).
#[derive(Clone, Copy, Debug)]
pub struct Within<T>(pub T);

impl<T: Real> Keep<T> for Within<T> {
    #[inline(always)]
    fn keeps(&self, _: usize, r2: T) -> bool {
        r2 < self.0
    }
}

/// The candidates j that pair with the query particle i: within its support H_i, or small
/// (H_j at most `small`, the larger ones being listed apart) and within their own H_j.
#[derive(Clone, Copy, Debug)]
pub struct PairReach<'a, T> {
    /// H_i².
    pub own2: T,
    /// H of every candidate, by index.
    pub supports: &'a [T],
    /// The largest H_j tested here.
    pub small: T,
}

impl<T: Real> PairReach<'_, T> {
    #[inline(always)]
    fn keeps_with(&self, h_j: T, r2: T) -> bool {
        // `|` and `&`, not `||` and `&&`: no branch, so that a block's tests are one vector
        // operation each.
        (r2 < self.own2) | ((h_j <= self.small) & (r2 < h_j * h_j))
    }
}

impl<T: Real> Keep<T> for PairReach<'_, T> {
    #[inline(always)]
    fn keeps(&self, k: usize, r2: T) -> bool {
        self.keeps_with(self.supports[k], r2)
    }

    #[inline(always)]
    fn block(&self, base: usize, r2: &[T; SCAN]) -> u32 {
        let h: &[T; SCAN] = self.supports[base..base + SCAN].try_into().expect("a block of SCAN");
        (0..SCAN).fold(0u32, |bits, l| bits | u32::from(self.keeps_with(h[l], r2[l])) << l)
    }
}

/// Particle positions as a query reads them: an array of vectors, or [`PositionColumns`].
pub trait Positions<T: Real, const D: usize> {
    /// The position of particle `k`.
    fn at(&self, k: usize) -> Vector<T, D>;

    /// The positions of particles `base..base + N`, component by component (one bounds check
    /// per component, not one per particle).
    #[inline(always)]
    fn block<const N: usize>(&self, base: usize) -> [[T; N]; D] {
        core::array::from_fn(|c| core::array::from_fn(|l| self.at(base + l)[c]))
    }
}

impl<T: Real, const D: usize> Positions<T, D> for [Vector<T, D>] {
    #[inline(always)]
    fn at(&self, k: usize) -> Vector<T, D> {
        self[k]
    }
}

/// Positions as one array per component (a structure of arrays): the form whose scan
/// ([`CellGrid::gather_pairs_squared`]) loads a cell's x, y and z each with one vector load.
#[derive(Clone, Debug)]
pub struct PositionColumns<T, const D: usize> {
    columns: [Vec<T>; D],
}

impl<T: Real, const D: usize> Default for PositionColumns<T, D> {
    fn default() -> Self {
        Self { columns: core::array::from_fn(|_| Vec::new()) }
    }
}

impl<T: Real, const D: usize> PositionColumns<T, D> {
    /// Copies `positions` into the columns (in parallel).
    pub fn assign(&mut self, positions: &[Vector<T, D>]) {
        for (c, column) in self.columns.iter_mut().enumerate() {
            column.resize(positions.len(), T::zero());
            column.par_iter_mut().zip(positions.par_iter()).for_each(|(x, p)| *x = p[c]);
        }
    }

    /// The number of particles.
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

impl<T: Real, const D: usize> Positions<T, D> for PositionColumns<T, D> {
    #[inline(always)]
    fn at(&self, k: usize) -> Vector<T, D> {
        Vector::from_fn(|c| self.columns[c][k])
    }

    #[inline(always)]
    fn block<const N: usize>(&self, base: usize) -> [[T; N]; D] {
        core::array::from_fn(|c| {
            let column: &[T; N] = self.columns[c][base..base + N].try_into().expect("a block of N");
            *column
        })
    }
}

/// Calls `sink(k, r, of_r2(|r|²))` for every k in `range` that `keep` keeps, component c of r
/// `separation(c, x_c)` of component c of `positions.at(k)`, in the order of k
/// ([`CellGrid::gather_pairs_squared`]). A block is handled component by component, so that
/// each line below is one vector operation over the block.
#[inline(always)]
fn scan<T: Real, const D: usize>(
    positions: &(impl Positions<T, D> + ?Sized),
    range: core::ops::Range<usize>,
    keep: impl Keep<T>,
    of_r2: impl Fn(T) -> T,
    separation: impl Fn(usize, T) -> T,
    sink: &mut impl FnMut(usize, Vector<T, D>, T),
) {
    // |r|² summed from zero in the order of the components, as `Vector::norm2` does.
    let norm2 = |d: &[[T; SCAN]; D], l: usize| {
        let mut s = T::zero();
        for dc in d {
            s += dc[l] * dc[l];
        }
        s
    };
    let mut emit = |base: usize, d: &[[T; SCAN]; D], r2: &[T; SCAN], mut bits: u32| {
        if bits == 0 {
            return;
        }
        let value = r2.map(&of_r2);
        while bits != 0 {
            let l = bits.trailing_zeros() as usize;
            bits &= bits - 1;
            sink(base + l, Vector::from_fn(|c| d[c][l]), value[l]);
        }
    };
    let full = range.end - range.len() % SCAN;
    let mut base = range.start;
    while base < full {
        let block = positions.block::<SCAN>(base);
        let d: [[T; SCAN]; D] = core::array::from_fn(|c| block[c].map(|x| separation(c, x)));
        let r2: [T; SCAN] = core::array::from_fn(|l| norm2(&d, l));
        let bits = keep.block(base, &r2);
        emit(base, &d, &r2, bits);
        base += SCAN;
    }
    let mut d = [[T::zero(); SCAN]; D];
    let mut r2 = [T::zero(); SCAN];
    let mut bits = 0u32;
    for (l, k) in (full..range.end).enumerate() {
        let x = positions.at(k);
        for c in 0..D {
            d[c][l] = separation(c, x[c]);
        }
        r2[l] = norm2(&d, l);
        bits |= u32::from(keep.keeps(k, r2[l])) << l;
    }
    emit(full, &d, &r2, bits);
}

/// How a cell's particles are separated from the query point: by the minimum image (the
/// search wraps the whole periodic box), or from the query point shifted by the period of the
/// cell visited (one subtraction per component).
#[derive(Clone, Copy)]
enum Image<T, const D: usize> {
    Minimum(Vector<T, D>),
    Shifted(Vector<T, D>),
}

/// A grid over a subset of the particles (those with the largest supports), rebuilt at every
/// use: `members[k]` is the index of its k-th particle in the caller's arrays.
#[derive(Clone, Debug)]
pub struct SubGrid<T, const D: usize> {
    grid: CellGrid<T, D>,
    members: Vec<u32>,
    positions: Vec<Vector<T, D>>,
}

impl<T: Real, const D: usize> SubGrid<T, D> {
    /// The grid of the particles `members` at `positions[members]`, with cells of `width`.
    pub fn new(domain: &Domain<T, D>, positions: &[Vector<T, D>], members: Vec<u32>, width: T) -> Self {
        let xs: Vec<Vector<T, D>> = members.iter().map(|&j| domain.wrap(positions[j as usize])).collect();
        let (grid, order) = CellGrid::build(domain, &xs, width);
        let members: Vec<u32> = order.iter().map(|&k| members[k as usize]).collect();
        let positions = order.iter().map(|&k| xs[k as usize]).collect();
        Self { grid, members, positions }
    }

    /// Whether the subset is empty.
    pub fn is_empty(&self) -> bool {
        self.members.is_empty()
    }

    /// Calls `f(j, r_ij)` for every member j within `radius` of `x_i` (minimum image), with j
    /// the caller's index.
    #[inline]
    pub fn for_each_within(&self, x_i: Vector<T, D>, radius: T, mut f: impl FnMut(usize, Vector<T, D>)) {
        if self.members.is_empty() {
            return;
        }
        let x_i = self.grid.domain.wrap(x_i);
        self.grid
            .for_each_within(self.positions.as_slice(), x_i, radius, T::zero(), |k, d| f(self.members[k] as usize, d));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn brute<const D: usize>(domain: &Domain<f64, D>, x: &[Vector<f64, D>], xi: Vector<f64, D>, r: f64) -> Vec<usize> {
        let mut v: Vec<usize> = (0..x.len()).filter(|&j| domain.minimum_image(xi - x[j]).norm() < r).collect();
        v.sort();
        v
    }

    fn points<const D: usize>(n: usize, seed: u64) -> Vec<Vector<f64, D>> {
        let mut s = seed;
        let mut next = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        (0..n).map(|_| Vector::from_fn(|_| next() - 0.5)).collect()
    }

    /// `spans`: whether a search 1.25 times as wide as `radius` wraps the whole box (then the
    /// separations are minimum images, not the shifted ones).
    fn check<const D: usize>(periodic: bool, n: usize, width: f64, radius: f64, drift: f64, spans: bool) {
        let domain = Domain { lo: Vector::splat(-0.5), size: Vector::splat(1.0), periodic: [periodic; D] };
        let x = points::<D>(n, 12345);
        let (grid, order) = CellGrid::build(&domain, &x, width);
        let mut sorted: Vec<Vector<f64, D>> = order.iter().map(|&i| x[i as usize]).collect();
        // Drift every particle by up to `drift` (without wrapping, as the driver does).
        let kicks = points::<D>(n, 999);
        for (p, k) in sorted.iter_mut().zip(&kicks) {
            *p += *k * (2.0 * drift / (D as f64).sqrt());
        }
        let mut columns = PositionColumns::default();
        columns.assign(&sorted);
        for i in 0..n {
            let mut visited = vec![(usize::MAX, Vector::zero(), -1.0)];
            grid.for_each_within(sorted.as_slice(), sorted[i], radius, drift, |j, d| visited.push((j, d, d.norm())));
            // The branch-free gather lists the same candidates, separations and norms, in the
            // same order, appended after what the buffer held.
            let mut gathered = vec![(usize::MAX, Vector::zero(), -1.0)];
            grid.gather_within(sorted.as_slice(), sorted[i], radius, drift, &mut gathered);
            assert_eq!(gathered, visited, "D={D} periodic={periodic} i={i}");
            // And the same from the positions as columns.
            let mut from_columns = vec![(usize::MAX, Vector::zero(), -1.0)];
            grid.gather_within(&columns, sorted[i], radius, drift, &mut from_columns);
            assert_eq!(from_columns, visited, "D={D} periodic={periodic} i={i} (columns)");
            if !spans {
                // Each separation is the domain's scanned one, and a wider gather cut to the
                // radius lists the same candidates in the same order: what the gradient pass
                // relies on when it reuses the density pass's list.
                for &(j, d, _) in &visited[1..] {
                    assert_eq!(d, domain.scanned_separation(sorted[i], sorted[j]), "D={D} i={i} j={j}");
                }
                let mut wider = Vec::new();
                grid.gather_within(&columns, sorted[i], 1.25 * radius, drift, &mut wider);
                wider.retain(|&(_, d, _)| d.norm2() < radius * radius);
                assert_eq!(wider, visited[1..], "D={D} periodic={periodic} i={i} (wider, cut)");
            }
            let mut found: Vec<usize> = visited[1..].iter().map(|&(j, _, _)| j).collect();
            found.sort();
            assert_eq!(found, brute(&domain, &sorted, sorted[i], radius), "D={D} periodic={periodic} i={i}");
        }
    }

    #[test]
    fn finds_exactly_the_brute_force_neighbours_after_drift() {
        for periodic in [true, false] {
            for drift in [0.0, 0.01] {
                check::<1>(periodic, 200, 0.05, 0.05, drift, false);
                check::<2>(periodic, 400, 0.1, 0.1, drift, false);
                check::<3>(periodic, 500, 0.2, 0.2, drift, false);
                // Fewer than three cells per direction, and radii other than the width.
                check::<2>(periodic, 100, 0.45, 0.3, drift, periodic);
                check::<2>(periodic, 300, 0.05, 0.13, drift, false);
                check::<2>(periodic, 300, 0.05, 0.02, drift, false);
            }
        }
    }

    #[test]
    fn a_subgrid_finds_its_members() {
        let domain = Domain { lo: Vector::splat(-0.5), size: Vector::splat(1.0), periodic: [true; 2] };
        let x = points::<2>(300, 7);
        let members: Vec<u32> = (0..300).filter(|k| k % 7 == 0).collect();
        let sub = SubGrid::new(&domain, &x, members.clone(), 0.2);
        for i in [0, 5, 77, 299] {
            let mut found = Vec::new();
            sub.for_each_within(x[i], 0.3, |j, _| found.push(j));
            found.sort();
            let mut expected: Vec<usize> = brute(&domain, &x, x[i], 0.3);
            expected.retain(|j| members.contains(&(*j as u32)));
            assert_eq!(found, expected);
        }
    }
}

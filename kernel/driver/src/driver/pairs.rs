//! Symmetric pair search with variable support radii: every pair (i, j) with
//! |r_ij| < max(H_i, H_j), found from either side, each side once.
//!
//! The cell grid is sized for the typical support w. A particle's own query covers
//! max(H_i, w); it accepts j within H_i, and j within H_j when H_j ≤ w (such a j is within
//! the query). The few particles with H_j > w ("large", e.g. in a rarefied blast bubble) are
//! searched from their own side once per build and their lists transposed, so that a small
//! particle also finds the large ones whose support covers it.

use super::cells::CellGrid;
use gdisph_kernel::{Real, Vector};
use rayon::prelude::*;

/// The pair structure for one configuration of positions and supports.
pub struct Pairs<'a, T, const D: usize> {
    grid: &'a CellGrid<T, D>,
    positions: &'a [Vector<T, D>],
    supports: &'a [T],
    /// `partners[start[k]..start[k + 1]]`: the large particles whose support covers k.
    start: Vec<u32>,
    partners: Vec<u32>,
}

impl<'a, T: Real, const D: usize> Pairs<'a, T, D> {
    /// The pair search over `positions` with support radii `supports`, on `grid`.
    pub fn new(grid: &'a CellGrid<T, D>, positions: &'a [Vector<T, D>], supports: &'a [T]) -> Self {
        let w = grid.reach();
        let large: Vec<usize> = (0..supports.len()).filter(|&j| supports[j] > w).collect();
        let lists: Vec<Vec<u32>> = large
            .par_iter()
            .map(|&j| {
                let mut v = Vec::new();
                grid.for_each_within(positions[j], supports[j], |k, _| {
                    if k != j {
                        v.push(k as u32);
                    }
                });
                v
            })
            .collect();
        let n = positions.len();
        let mut start = vec![0u32; n + 1];
        for v in &lists {
            for &k in v {
                start[k as usize + 1] += 1;
            }
        }
        for k in 0..n {
            start[k + 1] += start[k];
        }
        let mut fill = start.clone();
        let mut partners = vec![0u32; start[n] as usize];
        for (&j, v) in large.iter().zip(&lists) {
            for &k in v {
                partners[fill[k as usize] as usize] = j as u32;
                fill[k as usize] += 1;
            }
        }
        Self { grid, positions, supports, start, partners }
    }

    /// Calls `f(j, r_kj)` once for every j ≠ k with |r_kj| < max(H_k, H_j), r_kj = r_k − r_j.
    #[inline]
    pub fn for_each(&self, k: usize, mut f: impl FnMut(usize, Vector<T, D>)) {
        let w = self.grid.reach();
        let h_k = self.supports[k];
        let x_k = self.positions[k];
        let (h2, radius) = (h_k * h_k, h_k.max(w));
        self.grid.for_each_within(x_k, radius, |j, d| {
            if j == k {
                return;
            }
            let r2 = d.norm2();
            let h_j = self.supports[j];
            if r2 < h2 || (h_j <= w && r2 < h_j * h_j) {
                f(j, d);
            }
        });
        for &j in &self.partners[self.start[k] as usize..self.start[k + 1] as usize] {
            let j = j as usize;
            let d = self.grid.domain().minimum_image(x_k - self.positions[j]);
            if d.norm2() >= h2 {
                f(j, d);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::driver::Domain;

    #[test]
    fn finds_every_pair_once_from_both_sides() {
        for periodic in [true, false] {
            let domain = Domain { lo: Vector::splat(0.0), size: Vector::splat(1.0), periodic: [periodic; 2] };
            let n = 400;
            let x: Vec<Vector<f64, 2>> =
                (0..n).map(|k| Vector::new([(k as f64 * 0.618_034).fract(), (k as f64 * 0.414_214).fract()])).collect();
            // Mostly small supports, a few large ones.
            let s: Vec<f64> =
                (0..n).map(|k| if k % 37 == 0 { 0.3 } else { 0.04 + 0.02 * ((k * 7 % 5) as f64) }).collect();
            let grid = CellGrid::new(&domain, &x, 0.1);
            let pairs = Pairs::new(&grid, &x, &s);
            for k in 0..n {
                let mut found = Vec::new();
                pairs.for_each(k, |j, _| found.push(j));
                let mut sorted = found.clone();
                sorted.sort();
                sorted.dedup();
                assert_eq!(sorted.len(), found.len(), "duplicates for {k}");
                let expected: Vec<usize> =
                    (0..n).filter(|&j| j != k && domain.minimum_image(x[k] - x[j]).norm() < s[k].max(s[j])).collect();
                assert_eq!(sorted, expected, "k = {k} periodic = {periodic}");
            }
        }
    }
}

//! Cell-linked lists: particles binned into a regular grid by a counting sort, O(N). A query
//! of radius r visits the (2⌈r/w⌉ + 1)^D cells of width w around the point, so with w about
//! the typical support radius most queries visit 3^D cells.

use super::Domain;
use gdisph_kernel::{Real, Vector};

/// Particles sorted into a regular grid of cells.
#[derive(Clone, Debug)]
pub struct CellGrid<T, const D: usize> {
    domain: Domain<T, D>,
    lo: Vector<T, D>,
    inv_width: Vector<T, D>,
    cells: [usize; D],
    /// `start[c]..start[c + 1]` indexes `order` for cell c.
    start: Vec<u32>,
    /// Particle indices in cell order.
    order: Vec<u32>,
    /// Their positions in the same order, so that a query reads memory sequentially.
    sorted: Vec<Vector<T, D>>,
    /// The cell width the grid was built for.
    reach: T,
}

impl<T: Real, const D: usize> CellGrid<T, D> {
    /// Bins `positions` into cells of width at least `reach`, in a box whose periodic
    /// directions are `domain`'s and whose open ones span the particles.
    pub fn new(domain: &Domain<T, D>, positions: &[Vector<T, D>], reach: T) -> Self {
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
                extent[k] = (b - a).max(reach);
            }
        }
        let mut cells = [1usize; D];
        let mut inv_width = Vector::zero();
        for k in 0..D {
            let n = (extent[k] / reach).floor().as_f64();
            // Cap the grid so that a tiny reach cannot ask for billions of cells.
            cells[k] = (n as usize).clamp(1, 1 << 20);
            inv_width[k] = T::from_count(cells[k]) / extent[k];
        }
        let mut grid = Self {
            domain: *domain,
            lo,
            inv_width,
            cells,
            start: Vec::new(),
            order: Vec::new(),
            sorted: Vec::new(),
            reach,
        };
        let total: usize = cells.iter().product();
        let index: Vec<u32> = positions.iter().map(|x| grid.cell_of(*x) as u32).collect();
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
        grid.sorted = order.iter().map(|&i| positions[i as usize]).collect();
        grid.start = start;
        grid.order = order;
        grid
    }

    /// The width the cells were built for (the radius a 3^D-cell query covers).
    pub fn reach(&self) -> T {
        self.reach
    }

    /// The box.
    pub fn domain(&self) -> &Domain<T, D> {
        &self.domain
    }

    /// Particle indices in cell order (a locality-friendly permutation).
    pub fn order(&self) -> &[u32] {
        &self.order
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
    /// minimum-image separation from `x_i` is below `radius`. Any radius works: the search
    /// covers as many cells as it takes (every cell once when the radius spans the box).
    #[inline]
    pub fn for_each_within(&self, x_i: Vector<T, D>, radius: T, mut f: impl FnMut(usize, Vector<T, D>)) {
        let radius2 = radius * radius;
        // Per direction: the first cell and the count of cells to visit (each once), and
        // whether the search wraps around the whole periodic box.
        let mut first = [0i64; D];
        let mut span = [0usize; D];
        let mut spans_box = false;
        for k in 0..D {
            let n = self.cells[k] as i64;
            let c = self.coordinate(x_i, k) as i64;
            let m = (radius * self.inv_width[k]).ceil().as_f64().min(n as f64) as i64;
            let (lo, hi) = if self.domain.periodic[k] {
                if 2 * m + 1 >= n {
                    spans_box = true;
                    (0, n - 1)
                } else {
                    (c - m, c + m)
                }
            } else {
                ((c - m).max(0), (c + m).min(n - 1))
            };
            first[k] = lo;
            span[k] = (hi - lo + 1) as usize;
        }
        let mut idx = [0usize; D];
        loop {
            // The cell, and the period by which its particles are imaged towards x_i when the
            // visited index ran past the box: one subtraction per particle and component then
            // gives the minimum image (the search radius is below half the box here).
            let mut cell = 0;
            let mut x_shifted = x_i;
            for k in (0..D).rev() {
                let raw = first[k] + idx[k] as i64;
                let n = self.cells[k] as i64;
                let wrapped = raw.rem_euclid(n);
                cell = cell * self.cells[k] + wrapped as usize;
                if raw != wrapped {
                    x_shifted[k] -= T::from_count((raw - wrapped).unsigned_abs() as usize / self.cells[k])
                        * self.domain.size[k]
                        * if raw > wrapped { T::one() } else { -T::one() };
                }
            }
            let range = self.start[cell] as usize..self.start[cell + 1] as usize;
            let members = self.order[range.clone()].iter().zip(&self.sorted[range]);
            if spans_box {
                for (&j, &x_j) in members {
                    let d = self.domain.minimum_image(x_i - x_j);
                    if d.norm2() < radius2 {
                        f(j as usize, d);
                    }
                }
            } else {
                for (&j, &x_j) in members {
                    let d = x_shifted - x_j;
                    if d.norm2() < radius2 {
                        f(j as usize, d);
                    }
                }
            }
            let mut k = 0;
            loop {
                if k == D {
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

#[cfg(test)]
mod tests {
    use super::*;

    fn brute<const D: usize>(domain: &Domain<f64, D>, x: &[Vector<f64, D>], i: usize, r: f64) -> Vec<usize> {
        let mut v: Vec<usize> = (0..x.len()).filter(|&j| domain.minimum_image(x[i] - x[j]).norm() < r).collect();
        v.sort();
        v
    }

    fn check<const D: usize>(periodic: bool, n: usize, reach: f64) {
        let mut s = 12345u64;
        let mut next = || {
            s = s.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let domain = Domain { lo: Vector::splat(-0.5), size: Vector::splat(1.0), periodic: [periodic; D] };
        let x: Vec<Vector<f64, D>> = (0..n).map(|_| Vector::from_fn(|_| next() - 0.5)).collect();
        let grid = CellGrid::new(&domain, &x, reach);
        for i in 0..n {
            let mut found = Vec::new();
            grid.for_each_within(x[i], reach, |j, _| found.push(j));
            found.sort();
            assert_eq!(found, brute(&domain, &x, i, reach), "D={D} periodic={periodic} i={i}");
        }
    }

    #[test]
    fn finds_exactly_the_brute_force_neighbours() {
        for periodic in [true, false] {
            check::<1>(periodic, 200, 0.05);
            check::<2>(periodic, 400, 0.1);
            check::<3>(periodic, 500, 0.2);
            // Fewer than three cells per direction.
            check::<2>(periodic, 100, 0.45);
        }
    }

    #[test]
    fn any_radius_finds_exactly_the_brute_force_neighbours() {
        for periodic in [true, false] {
            let domain = Domain { lo: Vector::splat(0.0), size: Vector::splat(1.0), periodic: [periodic; 2] };
            let x: Vec<Vector<f64, 2>> = (0..300)
                .map(|k| Vector::new([(k as f64 * 0.618_034).fract(), (k as f64 * 0.414_214).fract()]))
                .collect();
            let grid = CellGrid::new(&domain, &x, 0.05);
            for (i, r) in [(0, 0.02), (7, 0.13), (100, 0.31), (299, 0.49)] {
                let mut found = Vec::new();
                grid.for_each_within(x[i], r, |j, _| found.push(j));
                found.sort();
                assert_eq!(found, brute(&domain, &x, i, r), "periodic={periodic} i={i} r={r}");
            }
        }
    }
}

//! The simulation box: its extent and which directions are periodic.

use gdisph_kernel::{Real, Vector};

/// An axis-aligned box [lo, lo + size) with periodic or open directions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Domain<T, const D: usize> {
    /// The lower corner.
    pub lo: Vector<T, D>,
    /// The edge lengths.
    pub size: Vector<T, D>,
    /// Whether each direction wraps around.
    pub periodic: [bool; D],
}

impl<T: Real, const D: usize> Domain<T, D> {
    /// A box periodic in every direction.
    pub fn periodic(lo: Vector<T, D>, size: Vector<T, D>) -> Self {
        Self { lo, size, periodic: [true; D] }
    }

    /// The minimum-image separation of `d = r_i − r_j` for positions inside the box: each
    /// periodic component is brought into [−L/2, L/2] by at most one period (comparisons, not
    /// a rounding function, in the hottest line of the driver).
    #[inline(always)]
    pub fn minimum_image(&self, d: Vector<T, D>) -> Vector<T, D> {
        Vector::from_fn(|k| self.minimum_image_component(k, d[k]))
    }

    /// Component `k` of [`minimum_image`](Self::minimum_image).
    #[inline(always)]
    pub fn minimum_image_component(&self, k: usize, d: T) -> T {
        if self.periodic[k] {
            let l = self.size[k];
            let half = l * T::lit(0.5);
            if d > half {
                return d - l;
            } else if d < -half {
                return d + l;
            }
        }
        d
    }

    /// x_i − x_j as the neighbour scan forms it when its search does not wrap the whole box:
    /// along a periodic direction where the two are more than half a box apart, x_i is first
    /// moved one box towards x_j's image and x_j then subtracted (one rounding, where
    /// [`minimum_image`](Self::minimum_image) of x_i − x_j takes two), so that a pass can redo
    /// a listed neighbour's separation bit for bit instead of scanning the cells again.
    #[inline(always)]
    pub fn scanned_separation(&self, x_i: Vector<T, D>, x_j: Vector<T, D>) -> Vector<T, D> {
        Vector::from_fn(|k| {
            let mut x = x_i[k];
            if self.periodic[k] {
                let (l, d) = (self.size[k], x_i[k] - x_j[k]);
                let half = l * T::lit(0.5);
                if d > half {
                    x -= l;
                } else if d < -half {
                    x += l;
                }
            }
            x - x_j[k]
        })
    }

    /// `x` wrapped into the box along the periodic directions.
    #[inline(always)]
    pub fn wrap(&self, mut x: Vector<T, D>) -> Vector<T, D> {
        for k in 0..D {
            if self.periodic[k] {
                let l = self.size[k];
                let mut y = x[k] - self.lo[k];
                y -= l * (y / l).floor();
                // floor can leave y = l for y a tiny negative number: fold it back.
                if y >= l {
                    y -= l;
                }
                x[k] = self.lo[k] + y;
            }
        }
        x
    }

    /// The smallest periodic edge (infinite when nothing is periodic): a support radius must
    /// stay below half of it for the minimum image to be the only image.
    pub fn smallest_periodic_size(&self) -> T {
        (0..D).filter(|&k| self.periodic[k]).map(|k| self.size[k]).fold(T::infinity(), T::min)
    }

    /// The volume (length, area) of the box.
    pub fn volume(&self) -> T {
        (0..D).map(|k| self.size[k]).fold(T::one(), |a, b| a * b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn minimum_image_and_wrap() {
        let d = Domain::periodic(Vector::new([-1.0_f64, 0.0]), Vector::new([2.0, 1.0]));
        assert_eq!(d.minimum_image(Vector::new([1.9, 0.2])).0, [1.9 - 2.0, 0.2]);
        assert_eq!(d.wrap(Vector::new([1.5, -0.25])).0, [-0.5, 0.75]);
        assert_eq!(d.wrap(Vector::new([-1.0, 1.0])).0, [-1.0, 0.0]);
        assert_eq!(d.smallest_periodic_size(), 1.0);
        assert_eq!(d.volume(), 2.0);
    }
}

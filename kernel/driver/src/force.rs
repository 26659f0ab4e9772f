//! The force pass for the active particles: the scheme's pair force summed over every
//! neighbour j with |r_ij| < max(H_i, H_j), with the neighbours' current (fresh or
//! predicted) states.

use crate::error::DriverError;
use crate::neighbours::Neighbours;
use crate::state::Particles;
use gdisph_kernel::Real;
use gdisph_kernel::kernels::Kernel;
use gdisph_kernel::schemes::{Force, Pair, Scheme, Side};
use rayon::prelude::*;

/// One active particle's force-pass result.
#[derive(Clone, Copy, Debug)]
pub struct ForceSum<T, const D: usize> {
    /// dv/dt, du/dt and the largest pair signal velocity.
    pub force: Force<T, D>,
    /// The finest and the coarsest bin among the neighbours (for the limiter).
    pub finest_neighbour: u8,
    /// See `finest_neighbour`.
    pub coarsest_neighbour: u8,
    /// Pairs evaluated.
    pub pairs: u64,
}

/// A view of particle k for the scheme.
#[inline(always)]
pub fn side<T: Real, const D: usize>(p: &Particles<T, D>, k: usize, gradients: bool) -> Side<'_, T, D> {
    Side {
        particle: &p.work[k],
        derived: &p.derived[k],
        gradients: if gradients { Some(&p.gradients[k]) } else { None },
    }
}

/// The summed pair forces on every particle of `active`, `supports` the current support radii.
pub fn force_pass<T: Real, const D: usize, K: Kernel<T, D>, S: Scheme<T, D>>(
    kernel: &K,
    scheme: &S,
    neighbours: &Neighbours<T, D>,
    p: &Particles<T, D>,
    supports: &[T],
    active: &[u32],
) -> Result<Vec<ForceSum<T, D>>, DriverError> {
    let gradients = scheme.needs_gradients();
    active
        .par_iter()
        .map(|&i| {
            let i = i as usize;
            let me = side(p, i, gradients);
            let mut sum = ForceSum {
                force: Force { v_sig: p.derived[i].sound_speed, ..Force::default() },
                finest_neighbour: 0,
                coarsest_neighbour: u8::MAX,
                pairs: 0,
            };
            let mut error = None;
            neighbours.for_each_pair(&p.positions, supports, i, |j, d| {
                if error.is_some() {
                    return;
                }
                match scheme.force(kernel, &me, &side(p, j, gradients), &Pair::new(d)) {
                    Ok(f) => sum.force.accumulate(&f),
                    Err(source) => error = Some(DriverError::Scheme { id: p.ids[i], source }),
                }
                let b = p.steps[j].bin;
                sum.finest_neighbour = sum.finest_neighbour.max(b);
                sum.coarsest_neighbour = sum.coarsest_neighbour.min(b);
                sum.pairs += 1;
            });
            match error {
                Some(e) => Err(e),
                None => Ok(sum),
            }
        })
        .collect()
}

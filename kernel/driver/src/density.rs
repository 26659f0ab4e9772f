//! The density pass for the active particles: the smoothing-length solve, the density sums
//! and the scheme's finish (docs/equations.md §4), then, for schemes that reconstruct, the
//! gradient pass.

use crate::error::DriverError;
use crate::neighbours::Neighbours;
use crate::smoothing::{SmoothingLength, Solved};
use crate::state::{ActiveSlots, Particles, take_exact};
use gdisph_kernel::kernels::Kernel;
use gdisph_kernel::schemes::{
    DensitySum, Derived, GradientSum, Gradients, NeighbourColumns, Pair, Particle, Scheme, Weight,
};
use gdisph_kernel::{Real, Vector};
use rayon::prelude::*;

/// The gather radius of the h solve, in units of the predicted support: a solve whose h
/// grows beyond it gathers again, 1.5 times wider.
const GATHER_FACTOR: f64 = 1.25;

/// The active particles one task solves in turn: their results share one allocation (one per
/// particle cost 2 % of a Sedov run), and pieces this small still balance the load.
const PIECE: usize = 32;

/// A worker's reused buffers: the candidate neighbours (index, r_ij, r) and their columns.
type Buffers<T, const D: usize> = (Vec<(usize, Vector<T, D>, T)>, Columns<T, D>);

/// A particle's candidate neighbours as columns ([`NeighbourColumns`]): the h solve's masses
/// and distances and the density sum's inputs, gathered once from the particle arrays so that
/// the sums over them vectorise.
#[derive(Debug)]
pub struct Columns<T, const D: usize> {
    r: Vec<T>,
    r_ij: [Vec<T>; D],
    mass: Vec<T>,
    x: Vec<T>,
    velocity: [Vec<T>; D],
}

impl<T: Real, const D: usize> Default for Columns<T, D> {
    fn default() -> Self {
        let none = || core::array::from_fn(|_| Vec::new());
        Self { r: Vec::new(), r_ij: none(), mass: Vec::new(), x: Vec::new(), velocity: none() }
    }
}

impl<T: Real, const D: usize> Columns<T, D> {
    /// The columns of `candidates`, each j's mass, weight and velocity read from `work`.
    pub fn fill(&mut self, candidates: &[(usize, Vector<T, D>, T)], work: &[Particle<T, D>], weight: Weight) {
        // One column at a time: each extend knows its length, so no push checks capacity.
        fn refill<T, C>(column: &mut Vec<T>, candidates: &[C], value: impl Fn(&C) -> T) {
            column.clear();
            column.extend(candidates.iter().map(value));
        }
        refill(&mut self.r, candidates, |c| c.2);
        refill(&mut self.mass, candidates, |c| work[c.0].mass);
        refill(&mut self.x, candidates, |c| weight.of(&work[c.0]));
        for k in 0..D {
            refill(&mut self.r_ij[k], candidates, |c| c.1[k]);
            refill(&mut self.velocity[k], candidates, |c| work[c.0].velocity[k]);
        }
    }

    /// The columns as the kernel crate's sums read them.
    pub fn view(&self) -> NeighbourColumns<'_, T, D> {
        NeighbourColumns {
            r: &self.r,
            r_ij: core::array::from_fn(|c| self.r_ij[c].as_slice()),
            mass: &self.mass,
            x: &self.x,
            velocity: core::array::from_fn(|c| self.velocity[c].as_slice()),
        }
    }
}

/// Each active particle's neighbours j ≠ i, in the order the neighbour scan lists them, one
/// list after another in the order of the active particles: within its solved support H_i
/// (what [`gradient_pass`] sums over, [`within_support`](Self::within_support)) and, when the
/// density pass gathered the halo, within max(H_i, w) (w the cells' width, the largest support
/// a scan tests on the partner's side): every small partner j of a force pair, |r_ij| <
/// max(H_i, H_j) ([`pair_candidates`](Self::pair_candidates)). The density pass's gather
/// already holds them, and the gradient and force passes' own scans of the cells were 8 % and
/// 11 % of a 3D Sedov run. Their sums are then those of the scans bit
/// for bit, except on a grid so coarse (about three cells across) that the density pass's
/// wider search wraps the whole box: its candidates then come in another order, and the sums
/// differ in the last bits.
#[derive(Clone, Debug, Default)]
pub struct NeighbourLists {
    /// Per piece of [`PIECE`] active particles, as the pass's tasks made them (not copied into
    /// one list on one thread): the lists one after another, and where each ends. An entry is
    /// j, with [`WITHIN_SUPPORT`] set when |r_ij| < H_i.
    pieces: Vec<(Vec<u32>, Vec<usize>)>,
    /// Whether the lists reach max(H_i, w), so that they hold every small pair partner.
    pairs: bool,
}

/// The bit of a [`NeighbourLists`] entry that marks a neighbour within the particle's own
/// support (indices stay below it: [`MAX_PARTICLES`](crate::problems::MAX_PARTICLES)).
const WITHIN_SUPPORT: u32 = 1 << 31;

impl NeighbourLists {
    /// The entries of the k-th active particle.
    fn of(&self, k: usize) -> &[u32] {
        let (indices, ends) = &self.pieces[k / PIECE];
        let l = k % PIECE;
        let start = if l == 0 { 0 } else { ends[l - 1] };
        &indices[start..ends[l]]
    }

    /// The k-th active particle's neighbours within its support, in the scan's order.
    pub fn within_support(&self, k: usize) -> impl Iterator<Item = usize> + '_ {
        self.of(k).iter().filter(|&&e| e & WITHIN_SUPPORT != 0).map(|&e| (e & !WITHIN_SUPPORT) as usize)
    }

    /// The k-th active particle's candidate small pair partners (a superset, in the scan's
    /// order, of those with |r_ij| < max(H_i, H_j) and H_j ≤ w), if the lists reach that far.
    pub fn pair_candidates(&self, k: usize) -> Option<impl Iterator<Item = usize> + '_> {
        self.pairs.then(|| self.of(k).iter().map(|&e| (e & !WITHIN_SUPPORT) as usize))
    }
}

/// What [`density_pass`] should collect besides h and the sums: the inactive pair partners of
/// the active particles, for [`refresh_pass`].
#[derive(Clone, Copy)]
pub struct HaloQuery<'a, T> {
    /// The current support radii H of every particle.
    pub supports: &'a [T],
    /// Which particles are active.
    pub active: &'a ActiveSlots,
}

/// Solves h and the density sums of every particle in `active` from the current positions,
/// velocities and energies, and writes h and the derived quantities. With `halo`, also
/// returns the inactive particles j that pair with an active i (|r_ij| < max(H_i, H_j), H_i
/// the solved support), sorted: the walk the h solve makes anyway serves the halo too (its
/// gather radius then covers the small-support threshold, and the few larger supports are
/// looked up in their own grid). With `lists` (for the gradient pass) or `halo` (for the force
/// pass, then reaching max(H_i, w)), also returns the active particles' [`NeighbourLists`].
#[allow(clippy::too_many_arguments)]
pub fn density_pass<T: Real, const D: usize, K: Kernel<T, D>, S: Scheme<T, D>>(
    kernel: &K,
    scheme: &S,
    smoothing: &SmoothingLength,
    neighbours: &Neighbours<T, D>,
    p: &mut Particles<T, D>,
    active: &[u32],
    halo: Option<HaloQuery<'_, T>>,
    lists: bool,
) -> Result<(Vec<u32>, Option<NeighbourLists>), DriverError> {
    let limit = T::lit(0.5 * 0.999_999) * neighbours.domain().smallest_periodic_size();
    let weight = scheme.weight();
    let listing = lists || halo.is_some();
    // Per piece of active particles: (h, derived) of each in order, their halo partners, and
    // their neighbour lists (one after another) with where each ends.
    type Piece<T> = (Vec<(T, Derived<T>)>, Vec<u32>, (Vec<u32>, Vec<usize>));
    let results: Vec<Result<Piece<T>, DriverError>> = {
        let (work, positions, ids) = (&p.work, &p.positions, &p.ids);
        let inactive = |q: &HaloQuery<'_, T>, j: usize| !q.active.is_active(j);
        active
            .par_chunks(PIECE)
            .map_init(
                || ((Vec::new(), Columns::default()), Vec::new()),
                |((candidates, columns), listed): &mut (Buffers<T, D>, Vec<u32>), piece| {
                    let mut out: Piece<T> = (Vec::with_capacity(piece.len()), Vec::new(), Default::default());
                    listed.clear();
                    for &i in piece {
                        let i = i as usize;
                        let pi = &work[i];
                        let mut reach = (kernel.support_radius(pi.h) * T::lit(GATHER_FACTOR)).min(limit);
                        if halo.is_some() {
                            // Also every small neighbour whose own support reaches i.
                            reach = reach.max(neighbours.small_reach()).min(limit);
                        }
                        let h = loop {
                            candidates.clear();
                            neighbours.gather_into(positions, i, reach, candidates);
                            columns.fill(candidates, work, weight);
                            match smoothing.solve(kernel, pi.mass, pi.h, (&columns.mass, &columns.r), reach) {
                                Solved::Converged { h, .. } => break h,
                                Solved::OutOfReach if reach < limit => reach = (reach * T::lit(1.5)).min(limit),
                                Solved::NotConverged { h } => {
                                    return Err(DriverError::SmoothingLength {
                                        id: ids[i],
                                        reason: format!(
                                            "no convergence in {} iterations (last h = {:e})",
                                            smoothing.max_iterations,
                                            h.as_f64()
                                        ),
                                    });
                                }
                                Solved::OutOfReach => {
                                    return Err(DriverError::SmoothingLength {
                                        id: ids[i],
                                        reason: "its support would exceed half the periodic box (too few neighbours)"
                                            .into(),
                                    });
                                }
                            }
                        };
                        let me = Particle { h, ..*pi };
                        let support = kernel.support_radius(h);
                        let partners = &mut out.1;
                        if let Some(q) = halo {
                            partners.extend(
                                candidates
                                    .iter()
                                    .filter(|&&(j, _, r)| inactive(&q, j) && (r < support || r < q.supports[j]))
                                    .map(|&(j, _, _)| j as u32),
                            );
                            // The large ones beyond the gather radius.
                            neighbours.for_each_large_reaching(positions, q.supports, i, reach, |j, _| {
                                if inactive(&q, j) {
                                    partners.push(j as u32);
                                }
                            });
                        }
                        let mut sum = DensitySum::default();
                        sum.add_columns(kernel, &me, &columns.view());
                        let d = scheme
                            .finish_density(&me, &sum)
                            .map_err(|source| DriverError::Scheme { id: ids[i], source })?;
                        out.0.push((h, d));
                        if listing {
                            let cut = if halo.is_some() { support.max(neighbours.small_reach()) } else { support };
                            if cut > reach {
                                // The solve converged a hair beyond the gathered radius
                                // (or that radius was capped below the cells' width).
                                candidates.clear();
                                neighbours.gather_into(positions, i, cut, candidates);
                            }
                            // As a scan within the radius keeps them (|r|² < H², r_ij as
                            // gathered), in the scan's order: cutting a wider gather keeps both.
                            let (cut2, support2) = (cut * cut, support * support);
                            listed.extend(candidates.iter().filter(|&&(j, _, _)| j != i).filter_map(|&(j, d, _)| {
                                let r2 = d.norm2();
                                (r2 < cut2).then(|| j as u32 | if r2 < support2 { WITHIN_SUPPORT } else { 0 })
                            }));
                            out.2.1.push(listed.len());
                        }
                    }
                    // Copied out at its length from the worker's buffer: grown from empty per
                    // piece, the lists held up to twice their size through the force pass.
                    out.2.0 = take_exact(listed);
                    // Neighbouring active particles share most partners: sets, not lists, go on.
                    out.1.sort_unstable();
                    out.1.dedup();
                    Ok(out)
                },
            )
            .collect()
    };
    let mut halo_set = Vec::new();
    let mut neighbour_lists =
        listing.then(|| NeighbourLists { pieces: Vec::with_capacity(results.len()), pairs: halo.is_some() });
    let mut solved = active.iter();
    for r in results {
        let (piece, partners, piece_lists) = r?;
        for ((h, d), &i) in piece.into_iter().zip(&mut solved) {
            p.work[i as usize].h = h;
            p.derived[i as usize] = d;
        }
        halo_set.extend(partners);
        if let Some(l) = &mut neighbour_lists {
            l.pieces.push(piece_lists);
        }
    }
    halo_set.par_sort_unstable();
    halo_set.dedup();
    Ok((halo_set, neighbour_lists))
}

/// The gradients ∇ρ, ∇P, ∇v of every particle in `active`, from its neighbours' current
/// (fresh or predicted) values (docs/equations.md §4.10), over the density pass's `lists`
/// (the separations redone as the scan formed them: [`Domain::scanned_separation`]).
///
/// [`Domain::scanned_separation`]: crate::domain::Domain::scanned_separation
pub fn gradient_pass<T: Real, const D: usize, K: Kernel<T, D>>(
    kernel: &K,
    neighbours: &Neighbours<T, D>,
    p: &mut Particles<T, D>,
    active: &[u32],
    lists: &NeighbourLists,
) {
    let domain = neighbours.domain();
    let gradients: Vec<Gradients<T, D>> = {
        let (work, derived, positions) = (&p.work, &p.derived, &p.positions);
        active
            .par_iter()
            .enumerate()
            .map(|(k, &i)| {
                let i = i as usize;
                let pi = &work[i];
                let mut g = GradientSum::default();
                for j in lists.within_support(k) {
                    let d = domain.scanned_separation(positions[i], positions[j]);
                    let pair = Pair { r_ij: d, r: d.norm2().sqrt() };
                    g.add_neighbour(kernel, (pi, &derived[i]), (&work[j], &derived[j]), &pair);
                }
                g.finish()
            })
            .collect()
    };
    for (&i, g) in active.iter().zip(gradients) {
        p.gradients[i as usize] = g;
    }
}

/// The density sums of the inactive particles in `set` at their predicted h: for schemes whose
/// smoothed quantity is not a property of the particle alone (DISPH-type q_i = Σ_j U_j W_ij is
/// set by the neighbours' energies, and changes by orders of magnitude when a hot neighbour
/// arrives), the active particles' forces read these instead of a prediction.
pub fn refresh_pass<T: Real, const D: usize, K: Kernel<T, D>, S: Scheme<T, D>>(
    kernel: &K,
    scheme: &S,
    neighbours: &Neighbours<T, D>,
    p: &mut Particles<T, D>,
    set: &[u32],
) -> Result<(), DriverError> {
    let weight = scheme.weight();
    let results: Vec<Result<Derived<T>, DriverError>> = {
        let (work, positions, ids) = (&p.work, &p.positions, &p.ids);
        set.par_iter()
            .map_init(
                || (Vec::new(), Columns::default()),
                |(candidates, columns): &mut Buffers<T, D>, &i| {
                    let i = i as usize;
                    let me = &work[i];
                    let mut sum = DensitySum::default();
                    // Gathered and summed as the h solve's are.
                    candidates.clear();
                    neighbours.gather_into(positions, i, kernel.support_radius(me.h), candidates);
                    columns.fill(candidates, work, weight);
                    sum.add_columns(kernel, me, &columns.view());
                    scheme.finish_density(me, &sum).map_err(|source| DriverError::Scheme { id: ids[i], source })
                },
            )
            .collect()
    };
    for (&i, r) in set.iter().zip(results) {
        p.derived[i as usize] = r?;
    }
    Ok(())
}

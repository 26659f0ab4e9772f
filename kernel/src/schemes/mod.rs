//! The SPH schemes as pure pair functions (docs/equations.md §4; Yuasa & Mori 2023 eqs. 1–40).
//!
//! Every scheme runs in the same two passes, so that a caller's loops (serial, rayon, SIMD,
//! MPI) never depend on the scheme:
//!
//! 1. **Density pass.** For each particle i, accumulate a [`DensitySum`] over its neighbours j
//!    (and itself) with [`DensitySum::add_self`] and [`DensitySum::add_neighbour`], then
//!    [`Scheme::finish_density`] gives the particle's [`Derived`] quantities: ρ_i, the smoothed
//!    quantity y_i (ρ_i or q_i), P_i, c_i, the grad-h factor f_i, ∇·v, |∇×v| and the Balsara
//!    factor F_i.
//! 2. **Force pass.** For each particle i, sum [`Scheme::force`] over its neighbours j: the
//!    pair's contributions to dv_i/dt and du_i/dt, and the pair's signal velocity for the time
//!    step, accumulated with [`Force::accumulate`].
//!
//! A scheme with [`Scheme::needs_gradients`] (second-order GSPH) also needs a gradient pass
//! between the two: see [`reconstruction`].
//!
//! # The volume-element family
//!
//! SSPH, DISPH and GDISPH share one pair force, written with a particle weight x_j and the
//! smoothed quantity y_i = Σ_j x_j W_ij(h_i) (Saitoh & Makino 2013; Hopkins 2013):
//! x_j = m_j gives y_i = ρ_i (standard SPH), x_j = U_j = m_j u_j gives y_i = q_i = P_i/(γ − 1)
//! (density independent). The force is
//!
//! m_i dv_i/dt = −Σ_j x_i x_j [ f_i P̃_i/y_i² ∇_i W_ij(h_i) + f_j P̃_j/y_j² ∇_i W_ij(h_j) ],
//! m_i du_i/dt = f_i Σ_j P̃_i x_i x_j/y_i² v_ij·∇_i W_ij(h_i),
//!
//! with P̃_i = P_i in SSPH and DISPH, P̃_i = p*_ij in GDISPH, and the switched mixtures of
//! Yuasa & Mori 2023 eqs. 17, 18 and 40 (see [`volume_element`]). With x = m this is exactly the SSPH of
//! docs/equations.md §4; with x = U it is DISPH (Yuasa & Mori 2023 eqs. 12–13) and GDISPH (Yuasa & Mori 2023 eqs. 15–16).
//!
//! # Sign and orientation conventions
//!
//! r_ij = r_i − r_j, v_ij = v_i − v_j, ∇_i W_ij(h) = (r_ij/|r_ij|) ∂W/∂r. The Riemann problem
//! of a pair is posed along e = (r_j − r_i)/|r_j − r_i| = −r_ij/|r_ij| with i on the left, so
//! that approaching particles (v_i·e > v_j·e) meet as a compression (docs/equations.md §4).

use crate::kernels::{Kernel, KernelVisitor, pairwise};
use crate::{IdealGas, Real, Vector};
use core::fmt;

pub mod any;
pub mod disph;
pub mod gdf;
pub mod gdisph;
pub mod gsph;
pub mod reconstruction;
pub mod ssph;
pub mod ssph_ac;
pub mod viscosity;
pub mod volume_element;

#[cfg(test)]
mod tests;

pub use any::{AnyScheme, SchemeKind, SchemeOptions};
pub use disph::Disph;
pub use gdf::Gdf;
pub use gdisph::{Gdisph, PressureSwitch};
pub use gsph::{Gsph, GsphEnergy};
pub use reconstruction::{GradientSum, Gradients, Reconstruction};
pub use ssph::Ssph;
pub use ssph_ac::SsphAc;
pub use viscosity::{Viscosity, balsara_factor};

/// What a particle carries into both passes.
///
/// `#[repr(C)]`, fields in declaration order: in 3D the layout is that of the C interface's
/// particle struct (`gdisph-capi`), which passes references to the caller's structs as they are.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[repr(C)]
pub struct Particle<T, const D: usize> {
    /// Position r_i.
    pub position: Vector<T, D>,
    /// Velocity v_i.
    pub velocity: Vector<T, D>,
    /// Mass m_i.
    pub mass: T,
    /// Specific internal energy u_i.
    pub u: T,
    /// Smoothing length h_i (support radius γ_K h_i, see [`crate::kernels`]).
    pub h: T,
}

/// The geometry of a pair, computed once by the caller (who knows about periodic images).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pair<T, const D: usize> {
    /// r_ij = r_i − r_j (the minimum image in a periodic box).
    pub r_ij: Vector<T, D>,
    /// |r_ij|.
    pub r: T,
}

impl<T: Real, const D: usize> Pair<T, D> {
    /// The pair with separation `r_ij = r_i − r_j`.
    #[inline(always)]
    pub fn new(r_ij: Vector<T, D>) -> Self {
        Self { r_ij, r: r_ij.norm() }
    }

    /// The pair seen from j: r_ji = −r_ij.
    #[inline(always)]
    pub fn reversed(&self) -> Self {
        Self { r_ij: -self.r_ij, r: self.r }
    }

    /// The unit vector e = (r_j − r_i)/|r_j − r_i| from i to j along which a pair's Riemann
    /// problem is posed (zero for coincident particles).
    #[inline(always)]
    pub fn axis(&self) -> Vector<T, D> {
        if self.r > T::zero() { self.r_ij * (-self.r.recip()) } else { Vector::zero() }
    }
}

/// Which particle weight x_j a scheme smooths: y_i = Σ_j x_j W_ij(h_i).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Weight {
    /// x_j = m_j: y_i = ρ_i (standard SPH, GSPH, GDF).
    Mass,
    /// x_j = U_j = m_j u_j: y_i = q_i, the energy density (DISPH, GDISPH; Yuasa & Mori 2023 eq. 11).
    InternalEnergy,
}

impl Weight {
    /// x_j for particle `p`.
    #[inline(always)]
    pub fn of<T: Real, const D: usize>(self, p: &Particle<T, D>) -> T {
        match self {
            Weight::Mass => p.mass,
            Weight::InternalEnergy => p.mass * p.u,
        }
    }
}

impl<T: Real> Derived<T> {
    /// The quantities predicted a time τ after the density pass that gave `self`, for a
    /// particle that is not active then (docs/equations.md §7.5; SWIFT's
    /// `hydro_predict_extra`): every density scales with g = exp(−τ ∇·v_i) (the continuity
    /// equation at fixed ∇·v), the weight and y with u for [`Weight::InternalEnergy`], and P
    /// and c follow from the equation of state at the predicted u. `u0` is the particle's u at
    /// the density pass, `u` the predicted one; the grad-h terms, ∇·v, |∇×v| and the Balsara
    /// factor are kept.
    #[inline(always)]
    pub fn predicted(&self, gas: &IdealGas<T>, weight: Weight, g: T, u0: T, u: T) -> Self {
        let mass_density = self.mass_density * g;
        let (rho, x, y, pressure) = match weight {
            Weight::Mass => {
                let rho = self.rho * g;
                (rho, self.x, rho, gas.pressure(rho, u))
            }
            Weight::InternalEnergy => {
                let ratio = if u0 > T::zero() { u / u0 } else { T::one() };
                let y = self.y * g * ratio;
                (self.rho * g, self.x * ratio, y, gas.g8 * y)
            }
        };
        let sound_speed = gas.sound_speed(rho, pressure);
        Self { rho, x, y, pressure, sound_speed, mass_density, ..*self }
    }
}

/// What the density pass accumulates for one particle.
///
/// `#[repr(C)]`, fields in declaration order: the layout of the C interface's density sum.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[repr(C)]
pub struct DensitySum<T> {
    /// ρ_i = Σ_j m_j W_ij(h_i): the mass density, which sets h in every scheme.
    pub rho: T,
    /// ∂ρ_i/∂h_i = Σ_j m_j ∂W_ij(h_i)/∂h_i.
    pub drho_dh: T,
    /// y_i = Σ_j x_j W_ij(h_i) (ρ_i or q_i).
    pub y: T,
    /// ∂y_i/∂h_i = Σ_j x_j ∂W_ij(h_i)/∂h_i.
    pub dy_dh: T,
    /// Σ_j x_j v_ij·∇_i W_ij(h_i) (−y_i ∇·v_i).
    pub div: T,
    /// Σ_j x_j v_ij × ∇_i W_ij(h_i) (−y_i ∇×v_i), as a 3-component pseudo-vector.
    pub curl: Vector<T, 3>,
    /// Number of neighbours inside the support, the particle itself included.
    pub neighbours: u32,
}

impl<T: Real> DensitySum<T> {
    /// Adds particle i's own contribution (r = 0), with weight `x_i`.
    #[inline(always)]
    pub fn add_self<K: Kernel<T, D>, const D: usize>(&mut self, kernel: &K, x_i: T, i: &Particle<T, D>) {
        let w0 = kernel.self_contribution(i.h);
        let dw0_dh = kernel.dw_dh_from(T::zero(), i.h, w0, T::zero());
        self.rho += i.mass * w0;
        self.drho_dh += i.mass * dw0_dh;
        self.y += x_i * w0;
        self.dy_dh += x_i * dw0_dh;
        self.neighbours += 1;
    }

    /// Adds neighbour j (weight `x_j`) of particle i; `pair` is the (i, j) geometry. Pairs
    /// outside the support of W(h_i) contribute nothing.
    #[inline(always)]
    pub fn add_neighbour<K: Kernel<T, D>, const D: usize>(
        &mut self,
        kernel: &K,
        x_j: T,
        i: &Particle<T, D>,
        j: &Particle<T, D>,
        pair: &Pair<T, D>,
    ) {
        if pair.r >= kernel.support_radius(i.h) {
            return;
        }
        let v = kernel.evaluate(pair.r, i.h);
        self.rho += j.mass * v.w;
        self.drho_dh += j.mass * v.dw_dh;
        self.y += x_j * v.w;
        self.dy_dh += x_j * v.dw_dh;
        if pair.r > T::zero() {
            let grad = pair.r_ij * (v.dw_dr / pair.r);
            let v_ij = i.velocity - j.velocity;
            self.div += x_j * v_ij.dot(grad);
            self.curl += v_ij.cross(grad) * x_j;
        }
        self.neighbours += 1;
    }

    /// Adds every neighbour of particle `i` listed in `columns` (i itself included at r = 0,
    /// as [`add_self`](Self::add_self) would add it): the sums of
    /// [`add_neighbour`](Self::add_neighbour), with W = σ_D f(q)/H^D,
    /// ∂W/∂h = −σ_D (D f + q f′)/(H^D h) and ∇_i W = r_ij σ_D f′(q)/(H^{D+1} r) (docs/equations.md
    /// §2) so that the per-neighbour work is products of the shape and the columns, with no
    /// division by H and no branch ([`Kernel::shape_unbranched`]). The neighbours are added in
    /// [`SUM_LANES`](crate::kernels::SUM_LANES) independent partial sums, a loop the compiler
    /// vectorises (twice as many f32 lanes as f64); the sums agree with
    /// [`add_neighbour`](Self::add_neighbour)'s to rounding.
    #[inline]
    pub fn add_columns<K: Kernel<T, D>, const D: usize>(
        &mut self,
        kernel: &K,
        i: &Particle<T, D>,
        columns: &NeighbourColumns<'_, T, D>,
    ) {
        struct Add<'a, 'b, T, const D: usize>(
            &'a mut DensitySum<T>,
            &'a Particle<T, D>,
            &'a NeighbourColumns<'b, T, D>,
        );
        impl<T: Real, const D: usize> KernelVisitor<T, D> for Add<'_, '_, T, D> {
            type Output = ();
            #[inline(always)]
            fn visit<K: Kernel<T, D>>(self, kernel: K) {
                self.0.add_columns_with(&kernel, self.1, self.2);
            }
        }
        kernel.concrete(Add(self, i, columns));
    }

    #[inline(always)]
    fn add_columns_with<K: Kernel<T, D>, const D: usize>(
        &mut self,
        kernel: &K,
        i: &Particle<T, D>,
        columns: &NeighbourColumns<'_, T, D>,
    ) {
        use crate::kernels::SUM_LANES as L;
        let n = columns.len();
        // All of length n, so that the indexing below needs no bounds check per lane.
        let (rs, masses, xs) = (&columns.r[..n], &columns.mass[..n], &columns.x[..n]);
        let r_ij: [&[T]; D] = core::array::from_fn(|c| &columns.r_ij[c][..n]);
        let velocity: [&[T]; D] = core::array::from_fn(|c| &columns.velocity[c][..n]);
        let h = i.h;
        let support = kernel.support_radius(h);
        let inv_support = support.recip();
        let mut acc = Lanes::<T, L>::default();
        let lane = Lane { kernel, support, inv_support, dim: T::from_count(D), v_i: i.velocity };
        let full = n - n % L;
        for base in (0..full).step_by(L) {
            for l in 0..L {
                let k = base + l;
                let r_ij = core::array::from_fn(|c| r_ij[c][k]);
                let v_j = core::array::from_fn(|c| velocity[c][k]);
                lane.add(&mut acc, l, (rs[k], r_ij, masses[k], xs[k], v_j));
            }
        }
        for (l, k) in (full..n).enumerate() {
            let r_ij = core::array::from_fn(|c| r_ij[c][k]);
            let v_j = core::array::from_fn(|c| velocity[c][k]);
            lane.add(&mut acc, l, (rs[k], r_ij, masses[k], xs[k], v_j));
        }
        let Lanes { mf, mg, xf, xg, div, curl, inside } = acc;
        let mut inv_h_d = inv_support;
        for _ in 1..D {
            inv_h_d *= inv_support;
        }
        let norm = kernel.sigma() * inv_h_d;
        let norm_h = -norm / h;
        let norm_r = norm * inv_support;
        self.rho += norm * pairwise(mf);
        self.drho_dh += norm_h * pairwise(mg);
        self.y += norm * pairwise(xf);
        self.dy_dh += norm_h * pairwise(xg);
        self.div += norm_r * pairwise(div);
        self.curl += Vector(curl.map(|c| norm_r * pairwise(c)));
        self.neighbours += inside.iter().sum::<u32>();
    }

    /// Adds another partial sum (for callers that split a neighbour loop).
    #[inline(always)]
    pub fn merge(&mut self, other: &Self) {
        self.rho += other.rho;
        self.drho_dh += other.drho_dh;
        self.y += other.y;
        self.dy_dh += other.dy_dh;
        self.div += other.div;
        self.curl += other.curl;
        self.neighbours += other.neighbours;
    }
}

/// The partial sums of [`DensitySum::add_columns`], one per lane: Σ m f, Σ m (D f + q f′),
/// Σ x f, Σ x (D f + q f′), Σ x f′/r v_ij·r_ij, Σ x f′/r v_ij × r_ij and the count inside.
struct Lanes<T, const L: usize> {
    mf: [T; L],
    mg: [T; L],
    xf: [T; L],
    xg: [T; L],
    div: [T; L],
    curl: [[T; L]; 3],
    inside: [u32; L],
}

impl<T: Real, const L: usize> Default for Lanes<T, L> {
    fn default() -> Self {
        let zero = [T::zero(); L];
        Self { mf: zero, mg: zero, xf: zero, xg: zero, div: zero, curl: [zero; 3], inside: [0; L] }
    }
}

/// What every lane of [`DensitySum::add_columns`] shares: the kernel at particle i's support.
struct Lane<'a, T, K, const D: usize> {
    kernel: &'a K,
    support: T,
    inv_support: T,
    dim: T,
    v_i: Vector<T, D>,
}

impl<T: Real, K: Kernel<T, D>, const D: usize> Lane<'_, T, K, D> {
    /// Adds neighbour (r, r_ij, m, x, v_j) to lane `l`.
    #[inline(always)]
    #[allow(clippy::type_complexity)]
    fn add<const L: usize>(&self, acc: &mut Lanes<T, L>, l: usize, (r, r_ij, m, x, v_j): (T, [T; D], T, T, [T; D])) {
        let within = r < self.support;
        let (q, f, df) = self.kernel.shape_within(r, self.support, self.inv_support);
        let g = self.dim * f + q * df;
        acc.mf[l] += m * f;
        acc.mg[l] += m * g;
        acc.xf[l] += x * f;
        acc.xg[l] += x * g;
        let s = x * df * if r > T::zero() { r.recip() } else { T::zero() };
        let mut a = [T::zero(); 3];
        let mut b = [T::zero(); 3];
        for c in 0..D {
            a[c] = self.v_i[c] - v_j[c];
            b[c] = r_ij[c];
        }
        acc.div[l] += s * (a[0] * b[0] + a[1] * b[1] + a[2] * b[2]);
        acc.curl[0][l] += s * (a[1] * b[2] - a[2] * b[1]);
        acc.curl[1][l] += s * (a[2] * b[0] - a[0] * b[2]);
        acc.curl[2][l] += s * (a[0] * b[1] - a[1] * b[0]);
        acc.inside[l] += u32::from(within);
    }
}

/// One particle's neighbours as columns (a structure of arrays, all of one length), for
/// [`DensitySum::add_columns`]: what a vectorised neighbour loop reads.
#[derive(Clone, Copy, Debug)]
pub struct NeighbourColumns<'a, T, const D: usize> {
    /// |r_ij|.
    pub r: &'a [T],
    /// The components of r_ij = r_i − r_j.
    pub r_ij: [&'a [T]; D],
    /// m_j.
    pub mass: &'a [T],
    /// The scheme's weight x_j ([`Weight::of`]).
    pub x: &'a [T],
    /// The components of v_j.
    pub velocity: [&'a [T]; D],
}

impl<T, const D: usize> NeighbourColumns<'_, T, D> {
    /// The number of neighbours (the shortest column's length).
    pub fn len(&self) -> usize {
        let mut n = self.r.len().min(self.mass.len()).min(self.x.len());
        for c in 0..D {
            n = n.min(self.r_ij[c].len()).min(self.velocity[c].len());
        }
        n
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}

/// A particle's quantities after the density pass, the same fields for every scheme.
///
/// `#[repr(C)]`, fields in declaration order: the layout of the C interface's derived struct.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
#[repr(C)]
pub struct Derived<T> {
    /// ρ_i as the scheme's equations and the Riemann states use it: y_i for [`Weight::Mass`],
    /// m_i q_i/U_i = q_i/u_i for [`Weight::InternalEnergy`] (docs/equations.md §4).
    pub rho: T,
    /// The smoothed quantity y_i = Σ_j x_j W_ij(h_i) (ρ_i or q_i).
    pub y: T,
    /// The particle's weight x_i (m_i or U_i).
    pub x: T,
    /// P_i = (γ − 1) ρ_i u_i (= (γ − 1) q_i for DISPH-type schemes).
    pub pressure: T,
    /// c_i = √(γ P_i/ρ_i).
    pub sound_speed: T,
    /// The grad-h factor F_i of the pair force's h_i term (docs/equations.md §4.9):
    /// f_i = (1 + h_i/(D ρ_i) ∂ρ_i/∂h_i)^{−1} for [`Weight::Mass`], whose h is set by ρ_i
    /// itself (Springel & Hernquist 2002); for [`Weight::InternalEnergy`] as [`GradH`] says
    /// (1 with Hopkins (2013)'s [`grad_h_correction`](Self::grad_h_correction), or the same
    /// form with q in place of ρ).
    pub f_grad: T,
    /// ∇·v_i = −(1/y_i) Σ_j x_j v_ij·∇_i W_ij(h_i).
    pub div_v: T,
    /// |∇×v_i|, from −(1/y_i) Σ_j x_j v_ij × ∇_i W_ij(h_i).
    pub curl_v: T,
    /// The Balsara factor F_i ∈ [0, 1] ([`balsara_factor`]).
    pub balsara: T,
    /// The kernel mass density Σ_j m_j W_ij(h_i), whatever the scheme smooths: what the
    /// smoothing length is solved from and what snapshots write as `Densities` (it equals
    /// [`rho`](Self::rho) for [`Weight::Mass`]).
    pub mass_density: T,
    /// Hopkins (2013)'s grad-h correction C_i = h_i ∂y_i/∂h_i / (D ρ_i Ω_i),
    /// Ω_i = 1 + h_i/(D ρ_i) ∂ρ_i/∂h_i, for a smoothed y_i = Σ_j x_j W_ij(h_i) whose h_i is set
    /// by the mass density ρ_i (docs/equations.md §4.9): the pair term of i with j carries
    /// x_j f_ij = x_j F_i − m_j C_i. Zero for [`Weight::Mass`] (there f_ij = f_i exactly) and
    /// for [`GradH::Smoothed`].
    pub grad_h_correction: T,
}

/// One pair's (or a whole neighbour loop's) contribution to a particle's equations of motion.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Force<T, const D: usize> {
    /// dv_i/dt.
    pub dv_dt: Vector<T, D>,
    /// du_i/dt (the specific internal energy; DISPH-type schemes' dU_i/dt is m_i times this).
    pub du_dt: T,
    /// The largest pair signal velocity v_sig,ij = c_i + c_j − 3 min(0, v_ij·r_ij/|r_ij|)
    /// (Monaghan 1997), for the Courant condition.
    pub v_sig: T,
    /// The pair's heating, the same for both of its particles (du_pair,ij = du_pair,ji), kept
    /// out of `du_dt` so that a driver with time bins can apply it to both particles over the
    /// same interval ([`Scheme::heats_by_pairs`]; docs/equations.md §7.8). Zero unless the
    /// scheme heats by pairs.
    pub du_pair: T,
}

impl<T: Real, const D: usize> Force<T, D> {
    /// Adds a pair's contribution (and keeps the larger signal velocity).
    #[inline(always)]
    pub fn accumulate(&mut self, pair: &Self) {
        self.dv_dt += pair.dv_dt;
        self.du_dt += pair.du_dt;
        self.du_pair += pair.du_pair;
        self.v_sig = self.v_sig.max(pair.v_sig);
    }
}

/// One particle as the force pass sees it.
#[derive(Clone, Copy, Debug)]
pub struct Side<'a, T, const D: usize> {
    /// Its carried data.
    pub particle: &'a Particle<T, D>,
    /// Its density-pass results.
    pub derived: &'a Derived<T>,
    /// Its gradients, for schemes with [`Scheme::needs_gradients`].
    pub gradients: Option<&'a Gradients<T, D>>,
}

/// Why a scheme could not give an answer for a particle or a pair.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SchemeError {
    /// The smoothed quantity y_i (ρ_i or q_i) is not positive and finite: the particle has no
    /// mass, or no internal energy in a density-independent scheme, within its support.
    NonPositiveDensity {
        /// The value found.
        value: f64,
    },
    /// The particle's weight x_i (m_i, or m_i u_i in a density-independent scheme) is not
    /// positive and finite.
    NonPositiveWeight {
        /// The value found.
        value: f64,
    },
    /// A carried quantity (mass, u, h, position or velocity) is negative or not finite.
    InvalidParticle,
    /// The pair's Riemann problem had no answer.
    Riemann(crate::riemann::RiemannError),
}

impl fmt::Display for SchemeError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            SchemeError::NonPositiveDensity { value } => {
                write!(f, "smoothed density {value:?} is not positive and finite")
            }
            SchemeError::NonPositiveWeight { value } => {
                write!(f, "particle weight (mass or mass × internal energy) {value:?} is not positive and finite")
            }
            SchemeError::InvalidParticle => {
                f.write_str("particle mass, internal energy, h, position or velocity invalid")
            }
            SchemeError::Riemann(e) => write!(f, "pair Riemann problem: {e}"),
        }
    }
}

impl core::error::Error for SchemeError {}

impl From<crate::riemann::RiemannError> for SchemeError {
    fn from(e: crate::riemann::RiemannError) -> Self {
        SchemeError::Riemann(e)
    }
}

/// The floor on Ω_i = 1 + h_i/(D y_i) ∂y_i/∂h_i, i.e. f_i ≤ 100. A particle that sees only
/// itself has Ω_i = 0 exactly (its self-contribution scales as h^{−D}); the floor keeps f_i
/// finite there. Energy and momentum conservation hold for any per-particle f_i, so the floor
/// does not break them.
pub const OMEGA_FLOOR: f64 = 0.01;

/// The grad-h term of the schemes that smooth y = q while h_i is solved from the mass density
/// (docs/equations.md §4.9). SSPH-type schemes (y = ρ) have one exact form, f_i = 1/Ω_i.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum GradH {
    /// Hopkins (2013) eq. 18's correction: the pair term of i with j carries
    /// x_j F_i − m_j C_i with F_i = 1 and C_i = h_i ∂q_i/∂h_i / (D ρ_i Ω_i). The energy
    /// equation is then exactly the work of the solved volume (`kernel/driver/tests/grad_h.rs`),
    /// but where u jumps by orders of magnitude C_i is of the hot side's u and the cold
    /// particles' terms x_j F_i − m_j C_i change sign: their u is driven to zero (3D Sedov at
    /// 32³: the cooling held at the kick's cap again and again; with the terms clamped at
    /// zero, 10 % energy error).
    Hopkins,
    /// f_i = (1 + h_i/(D q_i) ∂q_i/∂h_i)^{−1} from q itself (Saitoh & Makino 2013 eq. 14 with
    /// h from the neighbour count): not the exact derivative when h follows ρ, but
    /// f_i ∈ (0, 1/Ω_floor], so the pair terms keep their sign, and small for a cold particle
    /// beside hot ones. Total energy and momentum are still conserved to round-off (the pair
    /// terms stay antisymmetric). The default, by measurement (3D Sedov 32³: energy error
    /// 1e-12 with one step, 1e-3 with time bins).
    Smoothed,
}

impl GradH {
    /// The form [`finish_density`] uses.
    pub const DEFAULT: GradH = GradH::Smoothed;
}

/// An SPH scheme: its density weight and its pair force.
pub trait Scheme<T: Real, const D: usize>: Copy + Send + Sync + fmt::Debug {
    /// The scheme's CLI name (`"gdisph"`, …).
    const NAME: &'static str;

    /// The gas.
    fn gas(&self) -> &IdealGas<T>;

    /// The weight x_j the density pass smooths.
    fn weight(&self) -> Weight;

    /// Whether the force pass reads [`Side::gradients`] (a gradient pass must run first).
    fn needs_gradients(&self) -> bool {
        false
    }

    /// Whether the pair forces carry a [`Force::du_pair`]: a heating that a driver applies to
    /// both particles of a pair at once, over the time since the pair was last evaluated
    /// (docs/equations.md §7.8), instead of as a rate at each particle's own times.
    fn heats_by_pairs(&self) -> bool {
        false
    }

    /// The particle's derived quantities from its density sum (docs/equations.md §1 and §4).
    ///
    /// y_i must be positive: an error names the problem otherwise, so that a NaN never enters
    /// the force pass.
    fn finish_density(&self, p: &Particle<T, D>, sum: &DensitySum<T>) -> Result<Derived<T>, SchemeError> {
        finish_density(self.gas(), self.weight(), p, sum)
    }

    /// The pair (i, j)'s contribution to particle i's equations of motion.
    fn force<K: Kernel<T, D>>(
        &self,
        kernel: &K,
        i: &Side<'_, T, D>,
        j: &Side<'_, T, D>,
        pair: &Pair<T, D>,
    ) -> Result<Force<T, D>, SchemeError>;

    /// The pair's contributions to both particles: `(force(i, j, pair), force(j, i,
    /// pair.reversed()))`. A driver that updates both particles of a pair calls this once
    /// instead of the force twice; schemes whose two sides share their costly part (the pair's
    /// Riemann solve, its kernel gradients) override it to compute that part once, with bit
    /// for bit the two calls' answer (`schemes::tests` checks every scheme).
    #[inline(always)]
    fn force_pair<K: Kernel<T, D>>(
        &self,
        kernel: &K,
        i: &Side<'_, T, D>,
        j: &Side<'_, T, D>,
        pair: &Pair<T, D>,
    ) -> Result<(Force<T, D>, Force<T, D>), SchemeError> {
        Ok((self.force(kernel, i, j, pair)?, self.force(kernel, j, i, &pair.reversed())?))
    }

    /// Runs `visitor` with the concrete scheme behind `self`: `self` for a concrete scheme,
    /// the selected variant for [`AnyScheme`]. A driver's pair loop run through it is compiled
    /// for one scheme, so that its code holds one scheme's force and not the union of all.
    #[inline(always)]
    fn concrete<V: SchemeVisitor<T, D>>(&self, visitor: V) -> V::Output {
        visitor.visit(self)
    }
}

/// A computation generic over the scheme, run by [`Scheme::concrete`] with a concrete one.
pub trait SchemeVisitor<T: Real, const D: usize> {
    /// What the computation returns.
    type Output;
    /// Run the computation with `scheme`.
    fn visit<S: Scheme<T, D>>(self, scheme: &S) -> Self::Output;
}

/// The density-pass finish shared by every scheme (see [`Scheme::finish_density`]), with the
/// default grad-h form [`GradH::DEFAULT`].
pub fn finish_density<T: Real, const D: usize>(
    gas: &IdealGas<T>,
    weight: Weight,
    p: &Particle<T, D>,
    sum: &DensitySum<T>,
) -> Result<Derived<T>, SchemeError> {
    finish_density_with(gas, weight, GradH::DEFAULT, p, sum)
}

/// [`finish_density`] with the grad-h form of the y = q schemes chosen by the caller.
pub fn finish_density_with<T: Real, const D: usize>(
    gas: &IdealGas<T>,
    weight: Weight,
    grad_h: GradH,
    p: &Particle<T, D>,
    sum: &DensitySum<T>,
) -> Result<Derived<T>, SchemeError> {
    let valid = |x: T| x.is_finite() && x >= T::zero();
    if !(valid(p.mass) && valid(p.u) && p.h > T::zero() && p.h.is_finite()) {
        return Err(SchemeError::InvalidParticle);
    }
    let x = weight.of(p);
    if !(x > T::zero() && x.is_finite()) {
        return Err(SchemeError::NonPositiveWeight { value: x.as_f64() });
    }
    let y = sum.y;
    if !(y > T::zero() && y.is_finite()) {
        return Err(SchemeError::NonPositiveDensity { value: y.as_f64() });
    }
    // ρ and P written so that each scheme's primary quantity is used without a round trip:
    // SSPH-type P = (γ−1) ρ u, DISPH-type P = (γ−1) q (Yuasa & Mori 2023 eq. 11), ρ = q/u.
    let (rho, pressure) = match weight {
        Weight::Mass => (y, gas.pressure(y, p.u)),
        Weight::InternalEnergy => (y / p.u, gas.g8 * y),
    };
    let sound_speed = gas.sound_speed(rho, pressure);
    // h_i is solved from the mass density ρ_i h_i^D = m_i η^D in every scheme (the neighbour
    // count stays fixed where u jumps), so Ω_i is the mass density's; with y = q the grad-h
    // term is the caller's choice of [`GradH`].
    let mass_density = sum.rho;
    if !(mass_density > T::zero() && mass_density.is_finite()) {
        return Err(SchemeError::NonPositiveDensity { value: mass_density.as_f64() });
    }
    let h_over_d = p.h / T::from_count(D);
    let omega = (T::one() + h_over_d / mass_density * sum.drho_dh).max(T::lit(OMEGA_FLOOR));
    let (f_grad, grad_h_correction) = match weight {
        Weight::Mass => (omega.recip(), T::zero()),
        Weight::InternalEnergy => match grad_h {
            GradH::Smoothed => ((T::one() + h_over_d / y * sum.dy_dh).max(T::lit(OMEGA_FLOOR)).recip(), T::zero()),
            GradH::Hopkins => (T::one(), h_over_d * sum.dy_dh / (mass_density * omega)),
        },
    };
    let inv_y = y.recip();
    let div_v = -sum.div * inv_y;
    let curl_v = sum.curl.norm() * inv_y;
    let balsara = balsara_factor(div_v, curl_v, sound_speed, p.h);
    Ok(Derived { rho, y, x, pressure, sound_speed, f_grad, div_v, curl_v, balsara, mass_density, grad_h_correction })
}

/// The pair signal velocity v_sig,ij = c_i + c_j − 3 min(0, w_ij), w_ij = v_ij·r_ij/|r_ij|
/// (Monaghan 1997 with β = 3, as in Springel 2005 and Price 2012), used by every scheme for
/// the Courant condition.
#[inline(always)]
pub fn signal_velocity<T: Real>(c_i: T, c_j: T, w_ij: T) -> T {
    c_i + c_j - T::lit(3.0) * w_ij.min(T::zero())
}

/// w_ij = v_ij·r_ij/|r_ij| (negative when the pair approaches; zero at r = 0).
#[inline(always)]
pub fn approach_speed<T: Real, const D: usize>(i: &Particle<T, D>, j: &Particle<T, D>, pair: &Pair<T, D>) -> T {
    if pair.r > T::zero() { (i.velocity - j.velocity).dot(pair.r_ij) / pair.r } else { T::zero() }
}

/// ∇_i W_ij(h_i) and ∇_i W_ij(h_j), the two gradients every asymmetric pair force uses;
/// zero outside the respective supports.
#[inline(always)]
pub fn pair_gradients<T: Real, const D: usize, K: Kernel<T, D>>(
    kernel: &K,
    h_i: T,
    h_j: T,
    pair: &Pair<T, D>,
) -> (Vector<T, D>, Vector<T, D>) {
    (kernel.gradient(pair.r_ij, pair.r, h_i), kernel.gradient(pair.r_ij, pair.r, h_j))
}

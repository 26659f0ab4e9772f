//! The pair equations of SSPH, DISPH and GDISPH.
//!
//! A scheme is prepared once from its parameter struct (`gdisph_<scheme>_params_<T>`, with
//! defaults from `gdisph_<scheme>_params_default_<T>`) by `gdisph_<scheme>_new_<T>` into an
//! opaque object holding the gas constants, the kernel and (GDISPH) the Riemann solver, and
//! freed by `gdisph_<scheme>_free_<T>`. The two passes are then, for each particle i:
//!
//! 1. density: zero a `gdisph_density_sum_<T>`, call `gdisph_<scheme>_density_self_<D>d_<T>`
//!    once and `gdisph_<scheme>_density_neighbour_<D>d_<T>` for every neighbour j, then
//!    `gdisph_<scheme>_density_finish_<D>d_<T>` gives the particle's `gdisph_derived_<T>`;
//! 2. force: `gdisph_<scheme>_force_<D>d_<T>` for every neighbour j gives the pair's
//!    contribution to dv_i/dt and du_i/dt (sum them) and its signal velocity (keep the
//!    largest).
//!
//! The pair geometry is r_ij = r_i − r_j from the two positions' first D components: in a
//! periodic box pass j's nearest image. The pair functions are those of
//! [`gdisph_kernel::schemes`] with first-order (particle-value) Riemann states.

use crate::error::{
    GDISPH_ERR_INVALID_ARGUMENT, GDISPH_ERR_INVALID_DERIVED, GDISPH_ERR_INVALID_GAMMA, GDISPH_ERR_INVALID_PARTICLE,
    GDISPH_ERR_OVERFLOW, GDISPH_KERNEL_CUBIC_SPLINE, GDISPH_SOLVER_ANRS, GDISPH_SWITCH_BALSARA, GDISPH_SWITCH_MODIFIED,
    GDISPH_SWITCH_OFF, kernel_kind, scheme_code, solver_kind,
};
use crate::ffi::{address, check_all, check_mut, deref, guard, read, write};
use crate::ffi::{slice, slice_mut};
use crate::types::{
    CDensitySum, CDerived, CForce, CParticle, gdisph_density_sum_f32, gdisph_density_sum_f64, gdisph_derived_f32,
    gdisph_derived_f64, gdisph_force_f32, gdisph_force_f64, gdisph_pair, gdisph_particle_f32, gdisph_particle_f64,
};
use core::ffi::c_int;
use gdisph_kernel::kernels::{Kernel, KernelKind, KernelVisitor};
use gdisph_kernel::riemann::AnySolver;
use gdisph_kernel::schemes::{
    DensitySum, Derived, Disph, Force, Gdisph, Pair, Particle, PressureSwitch, Scheme, Side, Ssph, Viscosity,
};
use gdisph_kernel::{IdealGas, Real};

/// A scheme with its kernel: what an opaque `gdisph_<scheme>_<T>` object holds.
#[derive(Clone, Copy, Debug)]
pub struct Prepared<S> {
    scheme: S,
    kernel: KernelKind,
}

// The per-pair checks must cost a small fraction of a pair force. Written as float
// comparisons (x > 0 && x < ∞ for each value), LLVM turns them into a floating-point class test
// per value that x86 expands into a dozen integer instructions and a branch; the fast check
// below works on the bits instead, a few integer operations per value and one branch, and the
// precise float checks run only when it fails.

/// The float types' bit patterns, for the fast per-pair check.
pub(crate) trait Bits: Real {
    /// Whether every value of `positive` is in (0, ∞), every value of `non_negative` in
    /// [+0, ∞) and every component of the two vectors `finite` finite. Conservative: −0.0,
    /// which is ≥ 0, fails it (callers then check precisely).
    fn in_domain_fast<const P: usize, const N: usize, const D: usize>(
        positive: [Self; P],
        non_negative: [Self; N],
        finite: [[Self; D]; 2],
    ) -> bool;
}

macro_rules! bits {
    ($t:ty, $u:ty, $one_exponent:expr) => {
        impl Bits for $t {
            #[inline(always)]
            fn in_domain_fast<const P: usize, const N: usize, const D: usize>(
                positive: [Self; P],
                non_negative: [Self; N],
                finite: [[Self; D]; 2],
            ) -> bool {
                // The top bit of `acc` collects the failures. A positive finite x has bits b in
                // [1, +∞): u = b − 1 has its top bit clear, and so has u + one_exponent + 1
                // unless b ≥ +∞ (or b ≤ −0.0, when u's own top bit or the sum's is set). For a
                // non-negative x, b and b + one_exponent both have their top bit clear exactly
                // for b in [+0, +∞); for any x, |b| + one_exponent exactly for a finite x.
                let mut acc: $u = 0;
                for x in finite.into_iter().flatten() {
                    acc |= (x.to_bits() & (<$u>::MAX >> 1)).wrapping_add($one_exponent);
                }
                for x in positive {
                    let u = x.to_bits().wrapping_sub(1);
                    acc |= u | u.wrapping_add($one_exponent + 1);
                }
                for x in non_negative {
                    let b = x.to_bits();
                    acc |= b | b.wrapping_add($one_exponent);
                }
                acc >> (<$u>::BITS - 1) == 0
            }
        }
    };
}
bits!(f32, u32, 1 << 23);
bits!(f64, u64, 1 << 52);

/// Whether every value of `positive` is in (0, ∞) and every value of `non_negative` in [0, ∞).
#[inline(always)]
fn in_domain<T: Real, const P: usize, const N: usize>(positive: [T; P], non_negative: [T; N]) -> bool {
    let zero = T::zero();
    positive.iter().fold(true, |ok, &x| ok & (x > zero) & (x < T::infinity()))
        & non_negative.iter().fold(true, |ok, &x| ok & (x >= zero) & (x < T::infinity()))
}

/// Every value in (0, ∞).
#[inline(always)]
fn all_positive<T: Real, const N: usize>(values: [T; N]) -> bool {
    in_domain(values, [])
}

/// Every value in [0, ∞).
#[inline(always)]
fn all_non_negative<T: Real, const N: usize>(values: [T; N]) -> bool {
    in_domain([], values)
}

/// Every value finite.
#[inline(always)]
fn all_finite<T: Real, const N: usize>(values: [T; N]) -> bool {
    // x·0 is 0 for a finite x and NaN otherwise: one multiply-add per value, no branch.
    let zero = T::zero();
    values.iter().fold(zero, |finite, &x| finite + x * zero) == zero
}

/// Whether a particle is valid for the density pass: mass, u ≥ 0 and h > 0, all finite, and
/// a finite position and velocity (their first D components).
#[inline(always)]
fn valid_particle<T: Real, const D: usize>(p: &Particle<T, D>) -> bool {
    all_finite(p.position.0) & all_finite(p.velocity.0) & all_non_negative([p.mass, p.u]) & all_positive([p.h])
}

/// Whether a particle is valid for the force, which reads its position, velocity, mass and h
/// (not u): mass > 0 and h > 0 finite, position and velocity finite.
#[inline(always)]
fn valid_force_particle<T: Real, const D: usize>(p: &Particle<T, D>) -> bool {
    all_finite(p.position.0) & all_finite(p.velocity.0) & all_positive([p.mass, p.h])
}

/// Whether a derived-quantities struct is one that a density finish can give, in what the
/// force reads: ρ, y, x, f_grad > 0 and P, c ≥ 0, finite, and F ∈ [0, 1].
#[inline(always)]
fn valid_derived<T: Real>(d: &Derived<T>) -> bool {
    all_positive([d.rho, d.y, d.x, d.f_grad])
        & all_non_negative([d.pressure, d.sound_speed, d.balsara, T::one() - d.balsara])
}

impl<S: Copy> Prepared<S> {
    /// Adds particle i's own contribution to its density sum.
    #[inline(always)]
    fn density_self<T: Real, const D: usize>(&self, i: &Particle<T, D>, sum: &mut DensitySum<T>) -> Result<(), c_int>
    where
        S: Scheme<T, D>,
    {
        if !valid_particle(i) {
            return Err(GDISPH_ERR_INVALID_PARTICLE);
        }
        struct V<'a, T, const D: usize> {
            x: T,
            i: &'a Particle<T, D>,
            sum: &'a mut DensitySum<T>,
        }
        impl<T: Real, const D: usize> KernelVisitor<T, D> for V<'_, T, D> {
            type Output = ();
            #[inline(always)]
            fn visit<K: Kernel<T, D>>(self, k: K) {
                self.sum.add_self(&k, self.x, self.i)
            }
        }
        let x = self.scheme.weight().of(i);
        self.kernel.visit(V { x, i, sum });
        Ok(())
    }

    /// Adds neighbour j to particle i's density sum.
    #[inline(always)]
    fn density_neighbour<T: Real, const D: usize>(
        &self,
        i: &Particle<T, D>,
        j: &Particle<T, D>,
        sum: &mut DensitySum<T>,
    ) -> Result<(), c_int>
    where
        S: Scheme<T, D>,
    {
        let pair = Pair::new(i.position - j.position);
        if !(valid_particle(i) & valid_particle(j) & (pair.r < T::infinity())) {
            return Err(if valid_particle(i) & valid_particle(j) {
                GDISPH_ERR_OVERFLOW
            } else {
                GDISPH_ERR_INVALID_PARTICLE
            });
        }
        struct V<'a, T, const D: usize> {
            x: T,
            i: &'a Particle<T, D>,
            j: &'a Particle<T, D>,
            pair: Pair<T, D>,
            sum: &'a mut DensitySum<T>,
        }
        impl<T: Real, const D: usize> KernelVisitor<T, D> for V<'_, T, D> {
            type Output = ();
            #[inline(always)]
            fn visit<K: Kernel<T, D>>(self, k: K) {
                self.sum.add_neighbour(&k, self.x, self.i, self.j, &self.pair)
            }
        }
        let x = self.scheme.weight().of(j);
        self.kernel.visit(V { x, i, j, pair, sum });
        Ok(())
    }

    /// Particle i's derived quantities from its density sum.
    #[inline(always)]
    fn finish<T: Real, const D: usize>(&self, i: &Particle<T, D>, sum: &DensitySum<T>) -> Result<Derived<T>, c_int>
    where
        S: Scheme<T, D>,
    {
        if !valid_particle(i) {
            return Err(GDISPH_ERR_INVALID_PARTICLE);
        }
        let d = self.scheme.finish_density(i, sum).map_err(scheme_code)?;
        let finite = all_finite([d.rho, d.y, d.x, d.pressure, d.sound_speed, d.f_grad, d.div_v, d.curl_v, d.balsara]);
        if finite { Ok(d) } else { Err(GDISPH_ERR_OVERFLOW) }
    }

    /// The pair (i, j)'s contribution to particle i's equations of motion.
    #[inline(always)]
    fn force<T: Bits, const D: usize>(
        &self,
        i: &Particle<T, D>,
        di: &Derived<T>,
        j: &Particle<T, D>,
        dj: &Derived<T>,
    ) -> Result<Force<T, D>, c_int>
    where
        S: Scheme<T, D>,
    {
        let pair = Pair::new(i.position - j.position);
        // Everything the force reads, checked at once: the masses and smoothing lengths, the
        // derived quantities, the positions through |r_ij|, and the velocities.
        let ok = T::in_domain_fast(
            [i.mass, j.mass, i.h, j.h, di.rho, dj.rho, di.y, dj.y, di.x, dj.x, di.f_grad, dj.f_grad],
            [
                di.pressure,
                dj.pressure,
                di.sound_speed,
                dj.sound_speed,
                di.balsara,
                dj.balsara,
                T::one() - di.balsara,
                T::one() - dj.balsara,
                pair.r,
            ],
            [i.velocity.0, j.velocity.0],
        );
        // The fast check is conservative: when it fails, the precise one decides.
        if !ok
            && !(valid_force_particle(i)
                & valid_force_particle(j)
                & valid_derived(di)
                & valid_derived(dj)
                & (pair.r < T::infinity()))
        {
            return Err(if !(valid_force_particle(i) & valid_force_particle(j)) {
                GDISPH_ERR_INVALID_PARTICLE
            } else if !(valid_derived(di) & valid_derived(dj)) {
                GDISPH_ERR_INVALID_DERIVED
            } else {
                GDISPH_ERR_OVERFLOW // |r_ij| overflows
            });
        }
        struct V<'a, T, const D: usize, S> {
            scheme: &'a S,
            i: Side<'a, T, D>,
            j: Side<'a, T, D>,
            pair: Pair<T, D>,
        }
        impl<T: Real, const D: usize, S: Scheme<T, D>> KernelVisitor<T, D> for V<'_, T, D, S> {
            type Output = Result<Force<T, D>, c_int>;
            #[inline(always)]
            fn visit<K: Kernel<T, D>>(self, k: K) -> Self::Output {
                self.scheme.force(&k, &self.i, &self.j, &self.pair).map_err(scheme_code)
            }
        }
        let f = self.kernel.visit(V {
            scheme: &self.scheme,
            i: Side { particle: i, derived: di, gradients: None },
            j: Side { particle: j, derived: dj, gradients: None },
            pair,
        })?;
        if all_finite([f.du_dt, f.v_sig]) & all_finite(f.dv_dt.0) { Ok(f) } else { Err(GDISPH_ERR_OVERFLOW) }
    }
}

impl<S: Copy> Prepared<S> {
    /// The density pass over a pair list: for each pair (i, j), j's term (i's own for j = i) is
    /// added to `sums[i]`. Every particle and index is checked before anything is written.
    fn density_pass<T: Real, const D: usize, P: CParticle<T>, Q: CDensitySum<T>>(
        &self,
        particles: &[P],
        pairs: &[gdisph_pair],
        sums: &mut [Q],
    ) -> Result<(), c_int>
    where
        S: Scheme<T, D>,
    {
        check_indices(pairs, particles.len())?;
        if sums.len() != particles.len() {
            return Err(GDISPH_ERR_INVALID_ARGUMENT);
        }
        if !particles.iter().fold(true, |ok, p| ok & valid_particle(&p.particle::<D>())) {
            return Err(GDISPH_ERR_INVALID_PARTICLE);
        }
        struct V<'a, S, P, Q> {
            scheme: &'a S,
            particles: &'a [P],
            pairs: &'a [gdisph_pair],
            sums: &'a mut [Q],
        }
        impl<T: Real, const D: usize, S: Scheme<T, D>, P: CParticle<T>, Q: CDensitySum<T>> KernelVisitor<T, D>
            for V<'_, S, P, Q>
        {
            type Output = ();
            // One function per kernel, so that each pair loop is optimised on its own.
            #[inline(never)]
            fn visit<K: Kernel<T, D>>(self, k: K) {
                let weight = self.scheme.weight();
                for pair in self.pairs {
                    let (i, j) = (pair.i as usize, pair.j as usize);
                    let (mut ti, mut tj) = (Particle::default(), Particle::default());
                    let (pi, pj) = (self.particles[i].view::<D>(&mut ti), self.particles[j].view::<D>(&mut tj));
                    let sum = self.sums[i].view_mut();
                    if i == j {
                        sum.add_self(&k, weight.of(pi), pi);
                    } else {
                        sum.add_neighbour(&k, weight.of(pj), pi, pj, &Pair::new(pi.position - pj.position));
                    }
                }
            }
        }
        self.kernel.visit(V { scheme: &self.scheme, particles, pairs, sums });
        Ok(())
    }

    /// The density finish of every particle.
    fn finish_pass<T: Real, const D: usize, P: CParticle<T>, Q: CDensitySum<T>, R: CDerived<T>>(
        &self,
        particles: &[P],
        sums: &[Q],
        derived: &mut [R],
    ) -> Result<(), c_int>
    where
        S: Scheme<T, D>,
    {
        if sums.len() != particles.len() || derived.len() != particles.len() {
            return Err(GDISPH_ERR_INVALID_ARGUMENT);
        }
        for (k, p) in particles.iter().enumerate() {
            let sum = sums[k].view();
            if !all_finite([sum.rho, sum.drho_dh, sum.y, sum.dy_dh, sum.div]) | !sum.curl.is_finite() {
                return Err(GDISPH_ERR_INVALID_ARGUMENT);
            }
            let mut tmp = Particle::default();
            derived[k] = self.finish::<T, D>(p.view::<D>(&mut tmp), sum)?.into();
        }
        Ok(())
    }

    /// The force pass over a pair list: for each pair (i, j), the pair's force on i is added
    /// to `forces[i]`. The particles, their derived quantities and the indices are checked once
    /// before the loop, the sums after it.
    fn force_pass<T: Real, const D: usize, P: CParticle<T>, Q: CDerived<T>, F: CForce<T>>(
        &self,
        particles: &[P],
        derived: &[Q],
        pairs: &[gdisph_pair],
        forces: &mut [F],
    ) -> Result<(), c_int>
    where
        S: Scheme<T, D>,
    {
        check_indices(pairs, particles.len())?;
        if derived.len() != particles.len() || forces.len() != particles.len() {
            return Err(GDISPH_ERR_INVALID_ARGUMENT);
        }
        if !particles.iter().fold(true, |ok, p| ok & valid_force_particle(&p.particle::<D>())) {
            return Err(GDISPH_ERR_INVALID_PARTICLE);
        }
        if !derived.iter().fold(true, |ok, d| ok & valid_derived(d.view())) {
            return Err(GDISPH_ERR_INVALID_DERIVED);
        }
        struct V<'a, S, P, Q, F> {
            scheme: &'a S,
            particles: &'a [P],
            derived: &'a [Q],
            pairs: &'a [gdisph_pair],
            forces: &'a mut [F],
        }
        impl<T: Real, const D: usize, S: Scheme<T, D>, P: CParticle<T>, Q: CDerived<T>, F: CForce<T>>
            KernelVisitor<T, D> for V<'_, S, P, Q, F>
        {
            type Output = Result<(), c_int>;
            // One function per kernel (and solver), so that each pair loop is optimised on its own.
            #[inline(never)]
            fn visit<K: Kernel<T, D>>(self, k: K) -> Self::Output {
                for pair in self.pairs {
                    let (i, j) = (pair.i as usize, pair.j as usize);
                    let (mut ti, mut tj) = (Particle::default(), Particle::default());
                    let (pi, pj) = (self.particles[i].view::<D>(&mut ti), self.particles[j].view::<D>(&mut tj));
                    let side_i = Side { particle: pi, derived: self.derived[i].view(), gradients: None };
                    let side_j = Side { particle: pj, derived: self.derived[j].view(), gradients: None };
                    let pair = Pair::new(pi.position - pj.position);
                    let f = self.scheme.force(&k, &side_i, &side_j, &pair).map_err(scheme_code)?;
                    self.forces[i].accumulate(&f);
                }
                // A non-finite pair force stays non-finite in its sum (v_sig is a maximum, but
                // it is finite whenever the checked inputs are and |v_ij·r_ij| does not overflow,
                // which makes it infinite).
                if self.forces.iter().fold(true, |ok, f| ok & f.is_finite()) {
                    Ok(())
                } else {
                    Err(GDISPH_ERR_OVERFLOW)
                }
            }
        }
        self.kernel.visit(V { scheme: &self.scheme, particles, derived, pairs, forces })
    }
}

/// A computation to run with a prepared scheme of a concrete type (see [`Concrete`]).
trait SchemeVisitor<T: Real, const D: usize> {
    /// What it returns.
    type Output;
    /// Runs it with `scheme`.
    fn visit<S: Scheme<T, D>>(self, scheme: &Prepared<S>) -> Self::Output;
}

/// A prepared scheme whose run-time choices (the GDISPH solver) can be turned into a concrete
/// type once for a whole pass, so that the pair loop is monomorphised like a Rust caller's.
trait Concrete<T: Real, const D: usize> {
    /// Runs `visitor` with the scheme as a concrete type.
    fn concrete<V: SchemeVisitor<T, D>>(&self, visitor: V) -> V::Output;
}

impl<T: Real, const D: usize> Concrete<T, D> for Prepared<Ssph<T>> {
    #[inline(always)]
    fn concrete<V: SchemeVisitor<T, D>>(&self, visitor: V) -> V::Output {
        visitor.visit(self)
    }
}

impl<T: Real, const D: usize> Concrete<T, D> for Prepared<Disph<T>> {
    #[inline(always)]
    fn concrete<V: SchemeVisitor<T, D>>(&self, visitor: V) -> V::Output {
        visitor.visit(self)
    }
}

impl<T: Real, const D: usize> Concrete<T, D> for Prepared<Gdisph<T, AnySolver<T>>> {
    #[inline(always)]
    fn concrete<V: SchemeVisitor<T, D>>(&self, visitor: V) -> V::Output {
        let g = &self.scheme;
        macro_rules! with {
            ($solver:expr) => {
                visitor.visit(&Prepared {
                    scheme: Gdisph { gas: g.gas, solver: $solver, switch: g.switch, reconstruction: g.reconstruction },
                    kernel: self.kernel,
                })
            };
        }
        match g.solver {
            AnySolver::Exact(s) => with!(s),
            AnySolver::Hll(s) => with!(s),
            AnySolver::Hllc(s) => with!(s),
            AnySolver::Pvrs(s) => with!(s),
            AnySolver::Trrs(s) => with!(s),
            AnySolver::Tsrs(s) => with!(s),
            AnySolver::Anrs(s) => with!(s),
        }
    }
}

/// The force pass as a [`SchemeVisitor`].
struct ForcePass<'a, P, Q, F> {
    particles: &'a [P],
    derived: &'a [Q],
    pairs: &'a [gdisph_pair],
    forces: &'a mut [F],
}

impl<T: Real, const D: usize, P: CParticle<T>, Q: CDerived<T>, F: CForce<T>> SchemeVisitor<T, D>
    for ForcePass<'_, P, Q, F>
{
    type Output = Result<(), c_int>;
    #[inline(always)]
    fn visit<S: Scheme<T, D>>(self, scheme: &Prepared<S>) -> Self::Output {
        scheme.force_pass::<T, D, P, Q, F>(self.particles, self.derived, self.pairs, self.forces)
    }
}

/// An error unless every index of `pairs` is below `n`.
#[inline]
fn check_indices(pairs: &[gdisph_pair], n: usize) -> Result<(), c_int> {
    let largest = pairs.iter().fold(0_u32, |m, p| m.max(p.i).max(p.j));
    if pairs.is_empty() || (largest as usize) < n { Ok(()) } else { Err(GDISPH_ERR_INVALID_ARGUMENT) }
}

/// The gas of γ, or the γ error code.
#[inline]
fn gas<T: Real>(gamma: T) -> Result<IdealGas<T>, c_int> {
    IdealGas::new(gamma).map_err(|_| GDISPH_ERR_INVALID_GAMMA)
}

/// A Monaghan viscosity from its C parameters.
#[inline]
fn viscosity<T: Real>(alpha: T, beta: T, balsara: c_int) -> Result<Viscosity<T>, c_int> {
    let non_negative = |x: T| x >= T::zero() && x < T::infinity();
    if !(non_negative(alpha) && non_negative(beta) && (balsara == 0 || balsara == 1)) {
        return Err(GDISPH_ERR_INVALID_ARGUMENT);
    }
    Ok(Viscosity { alpha, beta, balsara: balsara == 1 })
}

/// A viscous scheme (SSPH, DISPH: a gas and a Monaghan viscosity) from its C parameters,
/// built by `make`.
#[inline]
fn prepare_viscous<T: Real, S>(
    gamma: T,
    kernel: c_int,
    alpha: T,
    beta: T,
    balsara: c_int,
    make: impl FnOnce(IdealGas<T>, Viscosity<T>) -> S,
) -> Result<Prepared<S>, c_int> {
    let scheme = make(gas(gamma)?, viscosity(alpha, beta, balsara)?);
    Ok(Prepared { scheme, kernel: kernel_kind(kernel)? })
}

/// GDISPH from its C parameters.
#[inline]
fn prepare_gdisph<T: Real>(
    gamma: T,
    kernel: c_int,
    solver: c_int,
    switch: c_int,
    beta: T,
) -> Result<Prepared<Gdisph<T, AnySolver<T>>>, c_int> {
    let switch = match switch {
        GDISPH_SWITCH_OFF => PressureSwitch::Off,
        GDISPH_SWITCH_BALSARA => PressureSwitch::Balsara,
        GDISPH_SWITCH_MODIFIED if beta >= T::zero() && beta <= T::one() => PressureSwitch::Modified(beta),
        _ => return Err(GDISPH_ERR_INVALID_ARGUMENT),
    };
    let solver: AnySolver<T> = solver_kind(solver)?.solver();
    let scheme = Gdisph::new(gas(gamma)?, solver).with_switch(switch);
    Ok(Prepared { scheme, kernel: kernel_kind(kernel)? })
}

/// The parameter structs and opaque objects of SSPH and DISPH in one float type.
macro_rules! viscous_scheme_types {
    ($s:ident, $S:ident, $title:literal, $t:ident, $ctype:literal) => {
        pastey::paste! {
            #[doc = " The parameters of " $title " (" $ctype "): the gas, the kernel and the Monaghan viscosity"]
            #[doc = " Π_ij = (−α c̄_ij μ_ij + β μ_ij²)/ρ̄_ij for approaching pairs, μ_ij = h̄ v_ij·r_ij/(r_ij² + 0.01 h̄²)."]
            #[repr(C)]
            #[derive(Clone, Copy, Debug, PartialEq)]
            pub struct [<gdisph_ $s _params_ $t>] {
                /// The adiabatic index γ > 1.
                pub gamma: $t,
                /// The kernel, a `GDISPH_KERNEL_*` value.
                pub kernel: c_int,
                /// α_AV ≥ 0, the linear viscosity coefficient (default 1).
                pub alpha_av: $t,
                /// β_AV ≥ 0, the quadratic viscosity coefficient (default 2).
                pub beta_av: $t,
                /// 1 to multiply Π_ij by the Balsara factor ½(F_i + F_j), 0 not to (default 0).
                pub balsara: c_int,
            }

            #[doc = " A prepared " $title " scheme (" $ctype "), opaque: made by gdisph_" $s "_new_" $t ", freed by"]
            #[doc = " gdisph_" $s "_free_" $t "."]
            pub struct [<gdisph_ $s _ $t>](Prepared<$S<$t>>);

            #[doc = " @brief The default parameters of " $title " (" $ctype "): γ = 5/3, the cubic spline,"]
            #[doc = " α_AV = 1, β_AV = 2, no Balsara switch."]
            #[doc = ""]
            #[doc = " @param params where to write the parameters."]
            #[doc = " @return GDISPH_OK, or GDISPH_ERR_NULL_POINTER."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " `params` must be NULL or point to a writable struct."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_ $s _params_default_ $t>](params: *mut [<gdisph_ $s _params_ $t>]) -> c_int {
                guard(|| {
                    let v = Viscosity::<$t>::default();
                    let p = [<gdisph_ $s _params_ $t>] {
                        gamma: 5.0 / 3.0,
                        kernel: GDISPH_KERNEL_CUBIC_SPLINE,
                        alpha_av: v.alpha,
                        beta_av: v.beta,
                        balsara: c_int::from(v.balsara),
                    };
                    // SAFETY: NULL or valid by the caller's contract; `write` checks for NULL.
                    unsafe { write(params, p) }
                })
            }

            #[doc = " @brief Prepares " $title " (" $ctype ") from its parameters."]
            #[doc = ""]
            #[doc = " @param params the parameters."]
            #[doc = " @param scheme where to write the new object's address (free it with gdisph_" $s "_free_" $t ")."]
            #[doc = " @return GDISPH_OK; GDISPH_ERR_INVALID_GAMMA; GDISPH_ERR_INVALID_ARGUMENT for an unknown kernel,"]
            #[doc = " a negative or non-finite α_AV or β_AV, or a balsara flag other than 0 or 1;"]
            #[doc = " GDISPH_ERR_NULL_POINTER. Nothing is allocated on error."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " `params` must be NULL or valid, `scheme` NULL or writable."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_ $s _new_ $t>](
                params: *const [<gdisph_ $s _params_ $t>],
                scheme: *mut *mut [<gdisph_ $s _ $t>],
            ) -> c_int {
                guard(|| {
                    // SAFETY: NULL or valid by the caller's contract; `read` checks for NULL.
                    let p = unsafe { read(params)? };
                    let scheme = check_mut(scheme)?;
                    let prepared = prepare_viscous(p.gamma, p.kernel, p.alpha_av, p.beta_av, p.balsara, |gas, viscosity| $S { gas, viscosity })?;
                    let object = Box::into_raw(Box::new([<gdisph_ $s _ $t>](prepared)));
                    // SAFETY: checked above.
                    unsafe { write(scheme, object) }
                })
            }
        }
    };
}

/// The parameter struct and opaque object of GDISPH in one float type.
macro_rules! gdisph_scheme_types {
    ($t:ident, $ctype:literal) => {
        pastey::paste! {
            #[doc = " The parameters of GDISPH (" $ctype "): the gas, the kernel, the pair Riemann solver and"]
            #[doc = " the pressure switch (first-order Riemann states)."]
            #[repr(C)]
            #[derive(Clone, Copy, Debug, PartialEq)]
            pub struct [<gdisph_gdisph_params_ $t>] {
                /// The adiabatic index γ > 1.
                pub gamma: $t,
                /// The kernel, a `GDISPH_KERNEL_*` value.
                pub kernel: c_int,
                /// The Riemann solver for p*_ij, a `GDISPH_SOLVER_*` value (default ANRS).
                pub solver: c_int,
                /// `GDISPH_SWITCH_OFF` (default), `GDISPH_SWITCH_BALSARA` or `GDISPH_SWITCH_MODIFIED`.
                pub pressure_switch: c_int,
                /// β ∈ [0, 1] of the modified switch F' = 1 + β(F − 1) (read for `GDISPH_SWITCH_MODIFIED` only).
                pub switch_beta: $t,
            }

            #[doc = " A prepared GDISPH scheme (" $ctype "), opaque: made by gdisph_gdisph_new_" $t ", freed by"]
            #[doc = " gdisph_gdisph_free_" $t "."]
            pub struct [<gdisph_gdisph_ $t>](Prepared<Gdisph<$t, AnySolver<$t>>>);

            #[doc = " @brief The default parameters of GDISPH (" $ctype "): γ = 5/3, the cubic spline, ANRS, no switch."]
            #[doc = ""]
            #[doc = " @param params where to write the parameters."]
            #[doc = " @return GDISPH_OK, or GDISPH_ERR_NULL_POINTER."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " `params` must be NULL or point to a writable struct."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_gdisph_params_default_ $t>](params: *mut [<gdisph_gdisph_params_ $t>]) -> c_int {
                guard(|| {
                    let p = [<gdisph_gdisph_params_ $t>] {
                        gamma: 5.0 / 3.0,
                        kernel: GDISPH_KERNEL_CUBIC_SPLINE,
                        solver: GDISPH_SOLVER_ANRS,
                        pressure_switch: GDISPH_SWITCH_OFF,
                        switch_beta: 1.0,
                    };
                    // SAFETY: NULL or valid by the caller's contract; `write` checks for NULL.
                    unsafe { write(params, p) }
                })
            }

            #[doc = " @brief Prepares GDISPH (" $ctype ") from its parameters."]
            #[doc = ""]
            #[doc = " @param params the parameters."]
            #[doc = " @param scheme where to write the new object's address (free it with gdisph_gdisph_free_" $t ")."]
            #[doc = " @return GDISPH_OK; GDISPH_ERR_INVALID_GAMMA; GDISPH_ERR_INVALID_ARGUMENT for an unknown kernel,"]
            #[doc = " solver or switch, or a switch β outside [0, 1]; GDISPH_ERR_NULL_POINTER. Nothing is"]
            #[doc = " allocated on error."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " `params` must be NULL or valid, `scheme` NULL or writable."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_gdisph_new_ $t>](
                params: *const [<gdisph_gdisph_params_ $t>],
                scheme: *mut *mut [<gdisph_gdisph_ $t>],
            ) -> c_int {
                guard(|| {
                    // SAFETY: NULL or valid by the caller's contract; `read` checks for NULL.
                    let p = unsafe { read(params)? };
                    let scheme = check_mut(scheme)?;
                    let prepared = prepare_gdisph(p.gamma, p.kernel, p.solver, p.pressure_switch, p.switch_beta)?;
                    let object = Box::into_raw(Box::new([<gdisph_gdisph_ $t>](prepared)));
                    // SAFETY: checked above.
                    unsafe { write(scheme, object) }
                })
            }
        }
    };
}

/// The free function of one scheme in one float type.
macro_rules! free_fn {
    ($s:ident, $title:literal, $t:ident, $ctype:literal) => {
        pastey::paste! {
            #[doc = " @brief Frees a " $title " object (" $ctype ") made by gdisph_" $s "_new_" $t "."]
            #[doc = ""]
            #[doc = " @param scheme the object; it must not be used afterwards."]
            #[doc = " @return GDISPH_OK, or GDISPH_ERR_NULL_POINTER (nothing is freed)."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " `scheme` must be NULL or an object from gdisph_" $s "_new_" $t " not yet freed."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_ $s _free_ $t>](scheme: *mut [<gdisph_ $s _ $t>]) -> c_int {
                guard(|| {
                    let scheme = check_mut(scheme)?;
                    // SAFETY: made by `Box::into_raw` in the `new` function, by the caller's contract.
                    drop(unsafe { Box::from_raw(scheme) });
                    Ok(())
                })
            }
        }
    };
}

/// The density and force entry points of one scheme in one float type and dimension.
macro_rules! pair_fns {
    (
        $s:ident, $title:literal, $t:ident, $ctype:literal, $d:literal,
        $weight:literal, $density:literal, [$($force:literal),*]
    ) => {
        pastey::paste! {
            #[doc = " @brief Adds particle i's own term to its density sum, " $title " in " $d "D (" $ctype ")."]
            #[doc = ""]
            #[doc = " With the weight " $weight ": ρ_i += m_i W(0, h_i), ∂ρ_i/∂h_i += m_i ∂W(0, h_i)/∂h_i,"]
            #[doc = " y_i += x_i W(0, h_i), ∂y_i/∂h_i += x_i ∂W(0, h_i)/∂h_i, neighbours += 1 (" $density ")."]
            #[doc = ""]
            #[doc = " @param scheme the prepared scheme (it gives the kernel and the weight)."]
            #[doc = " @param i the particle."]
            #[doc = " @param sum its density sum, updated in place (start from all zeros)."]
            #[doc = " @return GDISPH_OK; GDISPH_ERR_INVALID_PARTICLE; GDISPH_ERR_NULL_POINTER."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " Each pointer must be NULL or valid for its struct (`sum` writable); `scheme` from gdisph_" $s "_new_" $t "."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_ $s _density_self_ $d d_ $t>](
                scheme: *const [<gdisph_ $s _ $t>],
                i: *const [<gdisph_particle_ $t>],
                sum: *mut [<gdisph_density_sum_ $t>],
            ) -> c_int {
                guard(|| {
                    // SAFETY: NULL or valid by the caller's contract; checked for NULL.
                    let (scheme, i, mut s) = unsafe { (deref(scheme)?, read(i)?, read(sum.cast_const())?) };
                    let mut acc = s.to_rust();
                    scheme.0.density_self::<$t, $d>(&i.to_rust(), &mut acc)?;
                    s = acc.into();
                    // SAFETY: checked by `read` above.
                    unsafe { write(sum, s) }
                })
            }

            #[doc = " @brief Adds neighbour j's term to particle i's density sum, " $title " in " $d "D (" $ctype ")."]
            #[doc = ""]
            #[doc = " With r_ij = r_i − r_j, v_ij = v_i − v_j, ∇_i W_ij = (r_ij/|r_ij|) ∂W/∂r and the weight"]
            #[doc = " " $weight ": ρ_i += m_j W_ij(h_i), ∂ρ_i/∂h_i += m_j ∂W_ij(h_i)/∂h_i, y_i += x_j W_ij(h_i),"]
            #[doc = " ∂y_i/∂h_i += x_j ∂W_ij(h_i)/∂h_i, div += x_j v_ij·∇_i W_ij(h_i),"]
            #[doc = " curl += x_j v_ij × ∇_i W_ij(h_i), neighbours += 1 (" $density "). A pair with"]
            #[doc = " |r_ij| ≥ H(h_i) adds nothing."]
            #[doc = ""]
            #[doc = " @param scheme the prepared scheme."]
            #[doc = " @param i the particle whose sum this is."]
            #[doc = " @param j the neighbour (its nearest periodic image)."]
            #[doc = " @param sum i's density sum, updated in place."]
            #[doc = " @return GDISPH_OK; GDISPH_ERR_INVALID_PARTICLE; GDISPH_ERR_NULL_POINTER."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " Each pointer must be NULL or valid for its struct (`sum` writable); `scheme` from gdisph_" $s "_new_" $t "."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_ $s _density_neighbour_ $d d_ $t>](
                scheme: *const [<gdisph_ $s _ $t>],
                i: *const [<gdisph_particle_ $t>],
                j: *const [<gdisph_particle_ $t>],
                sum: *mut [<gdisph_density_sum_ $t>],
            ) -> c_int {
                guard(|| {
                    // SAFETY: NULL or valid by the caller's contract; checked for NULL.
                    let (scheme, i, j, s) = unsafe { (deref(scheme)?, read(i)?, read(j)?, read(sum.cast_const())?) };
                    let mut acc = s.to_rust();
                    scheme.0.density_neighbour::<$t, $d>(&i.to_rust(), &j.to_rust(), &mut acc)?;
                    // SAFETY: checked by `read` above.
                    unsafe { write(sum, acc.into()) }
                })
            }

            #[doc = " @brief Particle i's derived quantities from its density sum, " $title " in " $d "D (" $ctype ")."]
            #[doc = ""]
            #[doc = " ρ_i = y_i (SSPH) or q_i/u_i (DISPH, GDISPH), P_i = (γ − 1) ρ_i u_i, c_i = √(γ P_i/ρ_i),"]
            #[doc = " f_i = 1/max(0.01, 1 + h_i/(" $d " y_i) ∂y_i/∂h_i), ∇·v_i = −div/y_i, |∇×v_i| = |curl|/y_i,"]
            #[doc = " F_i = |∇·v_i|/(|∇·v_i| + |∇×v_i| + 10⁻⁴ c_i/h_i) (1 where all vanish)."]
            #[doc = ""]
            #[doc = " @param scheme the prepared scheme."]
            #[doc = " @param i the particle."]
            #[doc = " @param sum its complete density sum."]
            #[doc = " @param derived where to write the derived quantities."]
            #[doc = " @return GDISPH_OK; GDISPH_ERR_INVALID_PARTICLE; GDISPH_ERR_INVALID_ARGUMENT for a sum with a"]
            #[doc = " non-finite field; GDISPH_ERR_NON_POSITIVE_DENSITY (y_i ≤ 0); GDISPH_ERR_NON_POSITIVE_WEIGHT"]
            #[doc = " (x_i ≤ 0); GDISPH_ERR_OVERFLOW; GDISPH_ERR_NULL_POINTER."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " Each pointer must be NULL or valid for its struct (`derived` writable); `scheme` from gdisph_" $s "_new_" $t "."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_ $s _density_finish_ $d d_ $t>](
                scheme: *const [<gdisph_ $s _ $t>],
                i: *const [<gdisph_particle_ $t>],
                sum: *const [<gdisph_density_sum_ $t>],
                derived: *mut [<gdisph_derived_ $t>],
            ) -> c_int {
                guard(|| {
                    // SAFETY: NULL or valid by the caller's contract; checked for NULL.
                    let (scheme, i, s) = unsafe { (deref(scheme)?, read(i)?, read(sum)?) };
                    let derived = check_mut(derived)?;
                    if !s.is_finite() {
                        return Err(GDISPH_ERR_INVALID_ARGUMENT);
                    }
                    let d = scheme.0.finish::<$t, $d>(&i.to_rust(), &s.to_rust())?;
                    // SAFETY: checked above.
                    unsafe { write(derived, d.into()) }
                })
            }

            #[doc = " @brief The pair (i, j)'s contribution to particle i's equations of motion, " $title " in"]
            #[doc = " " $d "D (" $ctype ")."]
            #[doc = ""]
            #[doc = " With r_ij = r_i − r_j, v_ij = v_i − v_j, ∇_i W_ij(h) = (r_ij/|r_ij|) ∂W/∂r(|r_ij|, h):"]
            $(#[doc = " " $force])*
            #[doc = " v_sig = c_i + c_j − 3 min(0, v_ij·r_ij/|r_ij|). The (j, i) call gives m_j dv_j/dt = −m_i dv_i/dt"]
            #[doc = " of this pair (momentum is conserved pairwise)."]
            #[doc = ""]
            #[doc = " @param scheme the prepared scheme."]
            #[doc = " @param i the particle the force acts on."]
            #[doc = " @param di its derived quantities (from gdisph_" $s "_density_finish_" $d "d_" $t ")."]
            #[doc = " @param j the neighbour (its nearest periodic image)."]
            #[doc = " @param dj its derived quantities."]
            #[doc = " @param force where to write the pair's dv_i/dt, du_i/dt and v_sig (not accumulated)."]
            #[doc = " @return GDISPH_OK; GDISPH_ERR_INVALID_PARTICLE (also for a zero mass);"]
            #[doc = " GDISPH_ERR_INVALID_DERIVED; a Riemann code (GDISPH); GDISPH_ERR_OVERFLOW;"]
            #[doc = " GDISPH_ERR_NULL_POINTER."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " Each pointer must be NULL or valid for its struct (`force` writable); `scheme` from gdisph_" $s "_new_" $t "."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_ $s _force_ $d d_ $t>](
                scheme: *const [<gdisph_ $s _ $t>],
                i: *const [<gdisph_particle_ $t>],
                di: *const [<gdisph_derived_ $t>],
                j: *const [<gdisph_particle_ $t>],
                dj: *const [<gdisph_derived_ $t>],
                force: *mut [<gdisph_force_ $t>],
            ) -> c_int {
                guard(|| {
                    check_all([
                        address(scheme),
                        address(i),
                        address(di),
                        address(j),
                        address(dj),
                        address(force.cast_const()),
                    ])?;
                    // SAFETY: non-null and aligned (checked above), and valid by the caller's contract.
                    let (scheme, i, di, j, dj) = unsafe { (&*scheme, &*i, &*di, &*j, &*dj) };
                    let (mut ti, mut tj) = (Particle::default(), Particle::default());
                    let (i, j) = (i.view::<$d>(&mut ti), j.view::<$d>(&mut tj));
                    let f = scheme.0.force::<$t, $d>(i, di.view(), j, dj.view())?;
                    // SAFETY: non-null and aligned (checked above), and writable by the caller's contract.
                    unsafe { force.write(f.into()) };
                    Ok(())
                })
            }

            #[doc = " @brief The density pass over a pair list, " $title " in " $d "D (" $ctype ")."]
            #[doc = ""]
            #[doc = " For each pair (i, j) of `pairs`, adds j's term to `sums[i]` as gdisph_" $s "_density_neighbour_" $d "d_" $t]
            #[doc = " does (" $density "; with r_ij = r_i − r_j: ρ_i += m_j W_ij(h_i), y_i += x_j W_ij(h_i), their"]
            #[doc = " h-derivatives, div += x_j v_ij·∇_i W_ij(h_i), curl += x_j v_ij × ∇_i W_ij(h_i), neighbours += 1);"]
            #[doc = " the pair (i, i) adds i's own term, as gdisph_" $s "_density_self_" $d "d_" $t " does. A pair with"]
            #[doc = " |r_ij| ≥ H(h_i) adds nothing. The same numbers as the per-pair calls, bit for bit, with the"]
            #[doc = " particles checked once and the kernel chosen once for the whole list."]
            #[doc = ""]
            #[doc = " @param scheme the prepared scheme."]
            #[doc = " @param particles the n particles (the pair indices refer to this array)."]
            #[doc = " @param n the number of particles."]
            #[doc = " @param pairs the n_pairs pairs (i, j), in any order; j must be i's nearest periodic image."]
            #[doc = " @param n_pairs the number of pairs (0 is allowed: then pairs may be NULL)."]
            #[doc = " @param sums the n density sums, updated in place (start from all zeros)."]
            #[doc = " @return GDISPH_OK; GDISPH_ERR_INVALID_ARGUMENT for an index ≥ n; GDISPH_ERR_INVALID_PARTICLE"]
            #[doc = " if any of the n particles is invalid; GDISPH_ERR_NULL_POINTER. Nothing is written on error."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " `particles` and `sums` must hold n structs and `pairs` n_pairs (or be NULL); `sums` must not"]
            #[doc = " overlap the other arrays; `scheme` from gdisph_" $s "_new_" $t "."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_ $s _density_pass_ $d d_ $t>](
                scheme: *const [<gdisph_ $s _ $t>],
                particles: *const [<gdisph_particle_ $t>],
                n: usize,
                pairs: *const gdisph_pair,
                n_pairs: usize,
                sums: *mut [<gdisph_density_sum_ $t>],
            ) -> c_int {
                guard(|| {
                    // SAFETY: NULL or valid by the caller's contract; checked for NULL.
                    let (scheme, particles, pairs) = unsafe { (deref(scheme)?, slice(particles, n)?, slice(pairs, n_pairs)?) };
                    // SAFETY: as above, and not aliased by the caller's contract.
                    let sums = unsafe { slice_mut(sums, n)? };
                    scheme.0.density_pass::<$t, $d, _, _>(particles, pairs, sums)
                })
            }

            #[doc = " @brief The density finish of n particles, " $title " in " $d "D (" $ctype ")."]
            #[doc = ""]
            #[doc = " `derived[k]` = what gdisph_" $s "_density_finish_" $d "d_" $t " gives for `particles[k]` and `sums[k]`."]
            #[doc = ""]
            #[doc = " @param scheme the prepared scheme."]
            #[doc = " @param particles the n particles."]
            #[doc = " @param sums their n complete density sums."]
            #[doc = " @param n the number of particles."]
            #[doc = " @param derived where to write the n derived-quantities structs."]
            #[doc = " @return as gdisph_" $s "_density_finish_" $d "d_" $t " for the first particle that fails (the"]
            #[doc = " structs before it are written); GDISPH_ERR_NULL_POINTER."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " Each array must hold n structs (or be NULL); `derived` must not overlap the others;"]
            #[doc = " `scheme` from gdisph_" $s "_new_" $t "."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_ $s _density_finish_pass_ $d d_ $t>](
                scheme: *const [<gdisph_ $s _ $t>],
                particles: *const [<gdisph_particle_ $t>],
                sums: *const [<gdisph_density_sum_ $t>],
                n: usize,
                derived: *mut [<gdisph_derived_ $t>],
            ) -> c_int {
                guard(|| {
                    // SAFETY: NULL or valid by the caller's contract; checked for NULL.
                    let (scheme, particles, sums) = unsafe { (deref(scheme)?, slice(particles, n)?, slice(sums, n)?) };
                    // SAFETY: as above, and not aliased by the caller's contract.
                    let derived = unsafe { slice_mut(derived, n)? };
                    scheme.0.finish_pass::<$t, $d, _, _, _>(particles, sums, derived)
                })
            }

            #[doc = " @brief The force pass over a pair list, " $title " in " $d "D (" $ctype ")."]
            #[doc = ""]
            #[doc = " For each pair (i, j) of `pairs`, adds the pair's contribution to particle i's equations of"]
            #[doc = " motion, as gdisph_" $s "_force_" $d "d_" $t " gives it, to `forces[i]`: dv_dt and du_dt are summed,"]
            #[doc = " v_sig is the largest. The same numbers as the per-pair calls, bit for bit, with the inputs"]
            #[doc = " checked once per particle instead of once per pair and the kernel (and solver) chosen once:"]
            #[doc = " the form to use in a force loop."]
            #[doc = ""]
            #[doc = " @param scheme the prepared scheme."]
            #[doc = " @param particles the n particles (the pair indices refer to this array)."]
            #[doc = " @param derived their n derived-quantities structs."]
            #[doc = " @param n the number of particles."]
            #[doc = " @param pairs the n_pairs pairs (i, j), in any order; j must be i's nearest periodic image."]
            #[doc = " @param n_pairs the number of pairs (0 is allowed: then pairs may be NULL)."]
            #[doc = " @param forces the n sums, updated in place (start from all zeros for a new step)."]
            #[doc = " @return GDISPH_OK; GDISPH_ERR_INVALID_ARGUMENT for an index ≥ n; GDISPH_ERR_INVALID_PARTICLE or"]
            #[doc = " GDISPH_ERR_INVALID_DERIVED if any of the n particles is invalid (nothing is written then); a"]
            #[doc = " Riemann code (GDISPH) or GDISPH_ERR_OVERFLOW (a sum is not finite): then `forces` holds a"]
            #[doc = " partial sum; GDISPH_ERR_NULL_POINTER."]
            #[doc = ""]
            #[doc = " # Safety"]
            #[doc = ""]
            #[doc = " `particles`, `derived` and `forces` must hold n structs and `pairs` n_pairs (or be NULL);"]
            #[doc = " `forces` must not overlap the other arrays; `scheme` from gdisph_" $s "_new_" $t "."]
            #[unsafe(no_mangle)]
            pub unsafe extern "C" fn [<gdisph_ $s _force_pass_ $d d_ $t>](
                scheme: *const [<gdisph_ $s _ $t>],
                particles: *const [<gdisph_particle_ $t>],
                derived: *const [<gdisph_derived_ $t>],
                n: usize,
                pairs: *const gdisph_pair,
                n_pairs: usize,
                forces: *mut [<gdisph_force_ $t>],
            ) -> c_int {
                guard(|| {
                    // SAFETY: NULL or valid by the caller's contract; checked for NULL.
                    let (scheme, particles, derived, pairs) =
                        unsafe { (deref(scheme)?, slice(particles, n)?, slice(derived, n)?, slice(pairs, n_pairs)?) };
                    // SAFETY: as above, and not aliased by the caller's contract.
                    let forces = unsafe { slice_mut(forces, n)? };
                    Concrete::<$t, $d>::concrete(&scheme.0, ForcePass { particles, derived, pairs, forces })
                })
            }
        }
    };
}

/// Every entry point of one scheme.
macro_rules! scheme {
    ($s:ident, $title:literal, $weight:literal, $density:literal, [$($force:literal),* $(,)?]) => {
        free_fn!($s, $title, f32, "float");
        free_fn!($s, $title, f64, "double");
        pair_fns!($s, $title, f32, "float", 1, $weight, $density, [$($force),*]);
        pair_fns!($s, $title, f32, "float", 2, $weight, $density, [$($force),*]);
        pair_fns!($s, $title, f32, "float", 3, $weight, $density, [$($force),*]);
        pair_fns!($s, $title, f64, "double", 1, $weight, $density, [$($force),*]);
        pair_fns!($s, $title, f64, "double", 2, $weight, $density, [$($force),*]);
        pair_fns!($s, $title, f64, "double", 3, $weight, $density, [$($force),*]);
    };
}

viscous_scheme_types!(ssph, Ssph, "SSPH", f32, "float");
viscous_scheme_types!(ssph, Ssph, "SSPH", f64, "double");
viscous_scheme_types!(disph, Disph, "DISPH", f32, "float");
viscous_scheme_types!(disph, Disph, "DISPH", f64, "double");
gdisph_scheme_types!(f32, "float");
gdisph_scheme_types!(f64, "double");

scheme!(
    ssph,
    "SSPH",
    "x = m",
    "y_i = ρ_i = Σ_j m_j W_ij(h_i)",
    [
        "dv_i/dt = −m_j [f_i P_i/ρ_i² ∇_i W_ij(h_i) + f_j P_j/ρ_j² ∇_i W_ij(h_j)] − m_j Π_ij ∇̄W_ij,",
        "du_i/dt = f_i P_i/ρ_i² m_j v_ij·∇_i W_ij(h_i) + ½ m_j Π_ij v_ij·∇̄W_ij,",
        "with ∇̄W_ij = ½[∇_i W_ij(h_i) + ∇_i W_ij(h_j)] and the Monaghan viscosity Π_ij of the parameters",
        "(standard SPH with grad-h terms; docs/equations.md §4);",
    ]
);
scheme!(
    disph,
    "DISPH",
    "x = U = m u",
    "y_i = q_i = Σ_j U_j W_ij(h_i) = P_i/(γ − 1)",
    [
        "m_i dv_i/dt = −[f_i P_i U_i U_j/q_i² ∇_i W_ij(h_i) + f_j P_j U_i U_j/q_j² ∇_i W_ij(h_j)] − m_i m_j Π_ij ∇̄W_ij,",
        "m_i du_i/dt = f_i P_i U_i U_j/q_i² v_ij·∇_i W_ij(h_i) + ½ m_i m_j Π_ij v_ij·∇̄W_ij,",
        "with U = m u, ∇̄W_ij = ½[∇_i W_ij(h_i) + ∇_i W_ij(h_j)] and the Monaghan viscosity Π_ij of the",
        "parameters evaluated with ρ = q/u (Saitoh & Makino 2013; Yuasa & Mori 2023 eqs. 12–13);",
    ]
);
scheme!(
    gdisph,
    "GDISPH",
    "x = U = m u",
    "y_i = q_i = Σ_j U_j W_ij(h_i) = P_i/(γ − 1)",
    [
        "m_i dv_i/dt = −[f_i P̃_i U_i U_j/q_i² ∇_i W_ij(h_i) + f_j P̃_j U_i U_j/q_j² ∇_i W_ij(h_j)],",
        "m_i du_i/dt = f_i P̃_i U_i U_j/q_i² v_ij·∇_i W_ij(h_i),",
        "with U = m u and P̃_i = P̃_j = p*_ij, the star pressure of the Riemann problem with i's state",
        "(ρ_i, v_i·e, P_i) on the left and j's (ρ_j, v_j·e, P_j) on the right along e = (r_j − r_i)/|r_j − r_i|",
        "(Yuasa & Mori 2023 eqs. 15–16); with GDISPH_SWITCH_BALSARA P̃_k = P_k + F̄ (p*_ij − P_k), F̄ = ½(F_i + F_j)",
        "(Yuasa & Mori 2023 eqs. 17–18), with GDISPH_SWITCH_MODIFIED F̄ = ½(F'_i + F'_j), F' = 1 + β(F − 1) (Yuasa & Mori 2023 eq. 40).",
        "No artificial viscosity, and p*_ij = p*_ji (a pair at r = 0 contributes only v_sig);",
    ]
);

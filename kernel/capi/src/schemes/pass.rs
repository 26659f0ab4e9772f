//! The passes over arrays and a pair list: the density sums, the density finish and the forces,
//! with the inputs checked once and the kernel (and solver) chosen once, and their entry points.

use super::check::{all_finite, check_indices, valid_derived, valid_force_particle, valid_particle};
use super::concrete::SchemeVisitor;
use super::object::Prepared;
use crate::error::{
    GDISPH_ERR_INVALID_ARGUMENT, GDISPH_ERR_INVALID_DERIVED, GDISPH_ERR_INVALID_PARTICLE, GDISPH_ERR_OVERFLOW,
    scheme_code,
};
use crate::types::{CDensitySum, CDerived, CForce, CParticle, gdisph_pair};
use core::ffi::c_int;
use gdisph_kernel::Real;
use gdisph_kernel::kernels::{Kernel, KernelVisitor};
use gdisph_kernel::schemes::{Pair, Particle, Scheme, Side};

impl<S: Copy> Prepared<S> {
    /// The density pass over a pair list: for each pair (i, j), j's term (i's own for j = i) is
    /// added to `sums[i]`. Every particle and index is checked before anything is written.
    pub(super) fn density_pass<T: Real, const D: usize, P: CParticle<T>, Q: CDensitySum<T>>(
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
    pub(super) fn finish_pass<T: Real, const D: usize, P: CParticle<T>, Q: CDensitySum<T>, R: CDerived<T>>(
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

/// The force pass as a [`SchemeVisitor`].
pub(super) struct ForcePass<'a, P, Q, F> {
    pub(super) particles: &'a [P],
    pub(super) derived: &'a [Q],
    pub(super) pairs: &'a [gdisph_pair],
    pub(super) forces: &'a mut [F],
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

/// The pass entry points (density, density finish, force) of one scheme in one float type and
/// dimension.
macro_rules! pass_fns {
    ($s:ident, $title:literal, $t:ident, $ctype:literal, $d:literal, $density:literal) => {
        pastey::paste! {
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

pub(super) use pass_fns;

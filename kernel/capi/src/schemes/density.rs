//! The density pass, one call per term: particle i's own term, a neighbour's term and the
//! finish into the derived quantities, and their entry points.

use super::check::{all_finite, valid_particle};
use super::object::Prepared;
use crate::error::{GDISPH_ERR_INVALID_PARTICLE, GDISPH_ERR_OVERFLOW, scheme_code};
use core::ffi::c_int;
use gdisph_kernel::Real;
use gdisph_kernel::kernels::{Kernel, KernelVisitor};
use gdisph_kernel::schemes::{DensitySum, Derived, Pair, Particle, Scheme};

impl<S: Copy> Prepared<S> {
    /// Adds particle i's own contribution to its density sum.
    #[inline(always)]
    pub(super) fn density_self<T: Real, const D: usize>(
        &self,
        i: &Particle<T, D>,
        sum: &mut DensitySum<T>,
    ) -> Result<(), c_int>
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
    pub(super) fn density_neighbour<T: Real, const D: usize>(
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
    pub(super) fn finish<T: Real, const D: usize>(
        &self,
        i: &Particle<T, D>,
        sum: &DensitySum<T>,
    ) -> Result<Derived<T>, c_int>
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
}

/// The density entry points (own term, neighbour term, finish) of one scheme in one float type
/// and dimension.
macro_rules! density_fns {
    ($s:ident, $title:literal, $t:ident, $ctype:literal, $d:literal, $weight:literal, $density:literal) => {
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
        }
    };
}

pub(super) use density_fns;

//! The pair force, one call per pair: the checks of everything it reads, the force and its entry
//! point.

use super::check::{Bits, all_finite, valid_derived, valid_force_particle};
use super::object::Prepared;
use crate::error::{GDISPH_ERR_INVALID_DERIVED, GDISPH_ERR_INVALID_PARTICLE, GDISPH_ERR_OVERFLOW, scheme_code};
use core::ffi::c_int;
use gdisph_kernel::Real;
use gdisph_kernel::kernels::{Kernel, KernelVisitor};
use gdisph_kernel::schemes::{Derived, Force, Pair, Particle, Scheme, Side};

impl<S: Copy> Prepared<S> {
    /// The pair (i, j)'s contribution to particle i's equations of motion.
    #[inline(always)]
    pub(super) fn force<T: Bits, const D: usize>(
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

/// The pair force entry point of one scheme in one float type and dimension.
macro_rules! force_fn {
    ($s:ident, $title:literal, $t:ident, $ctype:literal, $d:literal, [$($force:literal),*]) => {
        pastey::paste! {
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
        }
    };
}

pub(super) use force_fn;

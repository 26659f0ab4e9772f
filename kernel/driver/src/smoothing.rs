//! Solving for the smoothing length at fixed resolution η: h_i = η (m_i/ρ_i)^{1/D}, with ρ_i the
//! SPH mass density at h_i itself (Springel & Hernquist 2002; Price 2012 §2.4; SWIFT, Phantom).

use gdisph_kernel::Real;
use gdisph_kernel::kernels::Kernel;

/// How h is found.
///
/// The condition is F(h) = ρ(h) h^D − m η^D = 0 with ρ(h) = Σ_j m_j W(r_ij, h): ρh^D grows
/// with h, so the root is unique. Newton's method on F, F′ = h^D ∂ρ/∂h + D ρ h^{D−1}, starts
/// from the previous h; a step leaving the bracket [h_lo, h_hi] known from the sign of F is
/// replaced by geometric bisection (or doubling/halving while one side is still unknown).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SmoothingLength {
    /// η, h in units of the mean interparticle spacing (m/ρ)^{1/D}. The default 1.2 gives
    /// about 58 neighbours in 3D, 18 in 2D and 5 in 1D with support 2h (Price 2012).
    pub eta: f64,
    /// Converged when a Newton step changes h by less than this fraction of h. Default 1e-6
    /// (SWIFT uses 10⁻⁴); the grad-h terms assume h is consistent with ρ.
    pub tolerance: f64,
    /// The iteration cap: beyond it the solve is an error, not a loop. Default 50.
    pub max_iterations: u32,
}

impl Default for SmoothingLength {
    fn default() -> Self {
        use crate::config::Defaults;
        Self { eta: Defaults::ETA, tolerance: Defaults::H_TOLERANCE, max_iterations: Defaults::H_MAX_ITERATIONS }
    }
}

/// The outcome of one particle's solve.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Solved<T> {
    /// h, with the number of iterations it took.
    Converged {
        /// The smoothing length.
        h: T,
        /// Newton/bisection iterations.
        iterations: u32,
    },
    /// The support γ_K h grew beyond the radius the candidates were gathered within: gather
    /// again with a larger radius.
    OutOfReach,
    /// The iteration cap was reached.
    NotConverged {
        /// The last iterate.
        h: T,
    },
}

impl SmoothingLength {
    /// Solves for h of a particle of mass `m` given its candidate neighbours, their masses
    /// m_j in `masses` and distances r_ij in `radii` (the particle itself included at r = 0),
    /// all within `reach`, starting from `h_guess`. The sums at each iterate are
    /// [`Kernel::mass_sums`], which vectorises: hence two arrays, not one of pairs.
    pub fn solve<T: Real, const D: usize, K: Kernel<T, D>>(
        &self,
        kernel: &K,
        m: T,
        h_guess: T,
        (masses, radii): (&[T], &[T]),
        reach: T,
    ) -> Solved<T> {
        let target = m * T::lit(self.eta).powi(D as i32);
        let tol = T::lit(self.tolerance).max(T::lit(4.0) * T::epsilon());
        let dim = T::from_count(D);
        let (mut lo, mut hi) = (T::zero(), T::infinity());
        let mut h = h_guess;
        let h_reach = reach / kernel.support_factor();
        for iteration in 1..=self.max_iterations {
            if h > h_reach {
                // An iterate beyond the gathered neighbours: try the edge of the reach instead.
                // If even there the particle needs a larger h, the root is out of reach.
                if lo >= h_reach {
                    return Solved::OutOfReach;
                }
                h = h_reach;
            }
            let (rho, drho) = kernel.mass_sums(h, masses, radii);
            let h_d1 = h.powi(D as i32 - 1);
            let f = rho * h_d1 * h - target;
            let df = drho * h_d1 * h + dim * rho * h_d1;
            if f < T::zero() {
                lo = h;
            } else {
                hi = h;
            }
            let newton = h - f / df;
            // A Newton step within the tolerance is the answer, whether or not it leaves the open
            // bracket: h is itself an end of the bracket, so a step that rounds to nothing (in
            // f32, near the root, often) lands on that end, and bisecting from there would
            // walk the whole bracket down again for nothing.
            if df > T::zero() && (newton - h).abs() <= tol * h {
                return Solved::Converged { h: newton, iterations: iteration };
            }
            let mut next = if df > T::zero() && newton > lo && newton < hi { newton } else { T::nan() };
            if !next.is_finite() {
                next = if hi.is_infinite() {
                    h * T::lit(2.0)
                } else if lo == T::zero() {
                    h * T::lit(0.5)
                } else {
                    (lo * hi).sqrt()
                };
            }
            if (next - h).abs() <= tol * h {
                return Solved::Converged { h: next, iterations: iteration };
            }
            h = next;
        }
        Solved::NotConverged { h }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gdisph_kernel::kernels::{CubicSpline, WendlandC2};

    #[test]
    fn uniform_lattice_gives_eta_times_spacing() {
        // A 1D lattice of spacing 0.1 and unit-density masses: h ≈ η·0.1 (the SPH density of a
        // lattice is the continuum density to within a fraction of a percent for η in [1, 1.2]).
        let dx = 0.1_f64;
        let candidates: Vec<(f64, f64)> = (-20..=20).map(|k| (dx, (k as f64 * dx).abs())).collect();
        let sl = SmoothingLength::default();
        let eta = sl.eta;
        let (masses, radii): (Vec<f64>, Vec<f64>) = candidates.iter().copied().unzip();
        match sl.solve::<f64, 1, _>(&CubicSpline, dx, 0.05, (&masses, &radii), 2.0) {
            Solved::Converged { h, iterations } => {
                assert!((h / (eta * dx) - 1.0).abs() < 2e-3, "h = {h}");
                assert!(iterations < 20);
                // The solution satisfies the condition it solves.
                let rho: f64 = candidates.iter().map(|&(m, r)| m * Kernel::<f64, 1>::w(&CubicSpline, r, h)).sum();
                assert!((rho * h - dx * eta).abs() < 1e-6 * dx);
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn a_solve_started_at_its_own_root_stops_at_once_in_both_precisions() {
        // A 3D lattice, perturbed so that the root is not a round number. Restarted from the
        // h it converged to, the solve must accept at once: the Newton step there rounds to
        // (almost) nothing, in f32 to exactly nothing, which once sent it bisecting.
        fn check<T: Real>() {
            let dx = 0.05;
            let mut candidates = Vec::new();
            for (a, b, c) in
                (-4i32..=4).flat_map(|a| (-4i32..=4).flat_map(move |b| (-4i32..=4).map(move |c| (a, b, c))))
            {
                let wobble = 1.0 + 0.01 * ((a * 7 + b * 3 + c) as f64).sin();
                let r = dx * wobble * ((a * a + b * b + c * c) as f64).sqrt();
                candidates.push((T::lit(dx * dx * dx), T::lit(r)));
            }
            let sl = SmoothingLength::default();
            let m = T::lit(dx * dx * dx);
            let reach = T::lit(4.0 * dx);
            let (masses, radii): (Vec<T>, Vec<T>) = candidates.iter().copied().unzip();
            let candidates = (masses.as_slice(), radii.as_slice());
            let Solved::Converged { h, .. } = sl.solve::<T, 3, _>(&CubicSpline, m, T::lit(0.8 * dx), candidates, reach)
            else {
                panic!("no convergence from 0.8 dx");
            };
            for guess in [h, h * (T::one() + T::epsilon()), h * (T::one() - T::epsilon())] {
                match sl.solve::<T, 3, _>(&CubicSpline, m, guess, candidates, reach) {
                    Solved::Converged { h: again, iterations } => {
                        assert!(iterations <= 2, "{iterations} iterations from {guess:?}");
                        assert!(((again - h) / h).abs().as_f64() <= 2.0 * sl.tolerance);
                    }
                    other => panic!("{other:?}"),
                }
            }
        }
        check::<f32>();
        check::<f64>();
    }

    #[test]
    fn isolated_particle_runs_out_of_reach_and_cap_is_an_outcome() {
        let sl = SmoothingLength::default();
        assert_eq!(sl.solve::<f64, 3, _>(&WendlandC2, 1.0, 0.1, (&[1.0], &[0.0]), 1.0), Solved::OutOfReach);
        let capped = SmoothingLength { max_iterations: 1, ..sl };
        let radii: Vec<f64> = (0..50).map(|k| k as f64 * 0.01).collect();
        assert!(matches!(
            capped.solve::<f64, 1, _>(&CubicSpline, 0.01, 1e-3, (&[0.01; 50], &radii), 10.0),
            Solved::NotConverged { .. }
        ));
    }
}

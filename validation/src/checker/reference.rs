//! The exact reference profiles the checker compares with, for each problem at time t.
//!
//! | problem | reference | coordinate | velocity |
//! |---|---|---|---|
//! | shock tube | the exact Riemann solver ([`gdisph_kernel::riemann::Exact`], Toro 2009 ch. 4) sampled at ξ = (x − x0)/t ([`gdisph_kernel::riemann::sample`]) | x | v_x (signed) |
//! | Sedov–Taylor | Kamm & Timmes 2007 ([`crate::exact::sedov`]) | r = \|x − c\| (periodic minimum image) | radial speed v ≥ 0 |
//! | pressure equilibrium | the static state ([`crate::exact::equilibrium`]) | (x, y) | 0 |
//!
//! Every profile gives ρ, v, p and u = p/((γ − 1) ρ) (u = 0 where the solution is a vacuum,
//! ρ = 0).

use super::CheckError;
use crate::exact::equilibrium::{self, PressureEquilibrium as ExactEquilibrium};
use crate::exact::sedov::{PlanarEnergy, Sedov as ExactSedov, SedovParams};
use gdisph_driver::problems::{PressureEquilibrium, Sedov, ShockTube};
use gdisph_kernel::IdealGas;
use gdisph_kernel::riemann::{Exact, RiemannSolver, Side, StarState, State, sample};

/// The exact state at a point in the four compared quantities.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExactState {
    /// Density ρ.
    pub rho: f64,
    /// Velocity: v_x for a shock tube, the radial velocity for Sedov, 0 for the equilibrium.
    pub v: f64,
    /// Pressure p.
    pub p: f64,
    /// Specific internal energy u = p/((γ − 1) ρ) (0 in a vacuum).
    pub u: f64,
}

/// A shock tube's exact solution: the Riemann problem (left | right) at x0, solved once.
#[derive(Clone, Copy, Debug)]
pub struct ShockTubeReference {
    tube: ShockTube,
    gas: IdealGas<f64>,
    left: State<f64>,
    right: State<f64>,
    star: StarState<f64>,
}

impl ShockTubeReference {
    /// Solves the tube's Riemann problem with the exact solver (default tolerance, p* to better
    /// than 1e-12 relative).
    pub fn new(tube: &ShockTube) -> Result<Self, CheckError> {
        let bad = |e: &dyn std::fmt::Display| CheckError::Parameters(e.to_string());
        if !tube.x0.is_finite() {
            return Err(CheckError::Parameters(format!("diaphragm position {} is not finite", tube.x0)));
        }
        let gas = IdealGas::new(tube.gamma).map_err(|e| bad(&e))?;
        let state = |side, s: [f64; 3]| State::new(&gas, side, s[0], s[1], s[2]).map_err(|e| bad(&e));
        let left = state(Side::Left, tube.left)?;
        let right = state(Side::Right, tube.right)?;
        let star = Exact::default().solve(&gas, &left, &right).map_err(|e| bad(&e))?;
        Ok(Self { tube: *tube, gas, left, right, star })
    }

    /// The tube.
    pub fn tube(&self) -> &ShockTube {
        &self.tube
    }

    /// The exact solver's star state (p*, u*, ρ*_L, ρ*_R, the waves).
    pub fn star(&self) -> &StarState<f64> {
        &self.star
    }

    /// The state at x and time t: the Riemann solution at ξ = (x − x0)/t, or the initial step
    /// (left for x < x0) at t ≤ 0. Valid in the tube's validation region
    /// ([`ShockTube::validation_region`]) while no wave has left it.
    pub fn state(&self, x: f64, t: f64) -> ExactState {
        let w = if t > 0.0 {
            sample(&self.gas, &self.left, &self.right, &self.star, (x - self.tube.x0) / t)
        } else if x < self.tube.x0 {
            self.left.primitive()
        } else {
            self.right.primitive()
        };
        let u = if w.rho > 0.0 { self.gas.internal_energy(w.rho, w.p) } else { 0.0 };
        ExactState { rho: w.rho, v: w.u, p: w.p, u }
    }
}

/// The Sedov–Taylor blast of a [`Sedov`] problem in D dimensions, centred at its `center`.
///
/// In 1D E is the energy of the whole slab (both sides, [`PlanarEnergy::TwoSided`]), which is
/// what the 1D problem deposits. Outside the shock the state is the ambient one, with the
/// problem's small ambient pressure.
#[derive(Clone, Copy, Debug)]
pub struct SedovReference {
    exact: ExactSedov,
    center: [f64; 3],
    dim: usize,
}

impl SedovReference {
    /// The blast of `problem` in `dim` dimensions (α computed once).
    pub fn new(problem: &Sedov, dim: usize) -> Result<Self, CheckError> {
        let exact = ExactSedov::new(SedovParams {
            gamma: problem.gamma,
            dim,
            energy: problem.energy,
            rho0: problem.rho0,
            ambient_pressure: problem.ambient_pressure,
            planar: PlanarEnergy::TwoSided,
        })?;
        Ok(Self { exact, center: problem.center, dim })
    }

    /// The exact solution (α, r_s, profiles).
    pub fn exact(&self) -> &ExactSedov {
        &self.exact
    }

    /// The distance of `x` from the centre over the first D components, by the minimum image
    /// in a periodic box of sides `box_size` (a side ≤ 0 is not periodic):
    /// d_k − L_k round(d_k / L_k).
    pub fn radius(&self, x: &[f64; 3], box_size: &[f64; 3]) -> f64 {
        (0..self.dim)
            .map(|k| {
                let mut d = x[k] - self.center[k];
                if box_size[k] > 0.0 {
                    d -= box_size[k] * (d / box_size[k]).round();
                }
                d * d
            })
            .sum::<f64>()
            .sqrt()
    }

    /// The state at distance r from the centre at time t > 0 (v is the radial velocity).
    pub fn state(&self, r: f64, t: f64) -> Result<ExactState, CheckError> {
        let s = self.exact.state(r, t)?;
        Ok(ExactState { rho: s.rho, v: s.v, p: s.p, u: s.u })
    }

    /// r_s(t) = (E t²/(α ρ0))^{1/(D+2)}.
    pub fn shock_radius(&self, t: f64) -> Result<f64, CheckError> {
        Ok(self.exact.shock_radius(t)?)
    }
}

/// The static pressure equilibrium of a [`PressureEquilibrium`] problem: ρ_in inside the square
/// 0.25 < x, y < 0.75 of the periodic unit box, ρ_out outside, p = P0, v = 0.
#[derive(Clone, Copy, Debug)]
pub struct EquilibriumReference {
    exact: ExactEquilibrium,
}

impl EquilibriumReference {
    /// The state of `problem` (the square's geometry is [`equilibrium::defaults`]).
    pub fn new(problem: &PressureEquilibrium) -> Result<Self, CheckError> {
        use equilibrium::defaults::{BOX_SIZE, LOWER, UPPER};
        let exact =
            ExactEquilibrium::new(problem.rho_in, problem.rho_out, problem.p0, problem.gamma, LOWER, UPPER, BOX_SIZE)
                .map_err(|e| CheckError::Parameters(e.to_string()))?;
        Ok(Self { exact })
    }

    /// The exact solution.
    pub fn exact(&self) -> &ExactEquilibrium {
        &self.exact
    }

    /// The state at (x, y), any time.
    pub fn state(&self, x: &[f64; 3]) -> ExactState {
        let s = self.exact.state([x[0], x[1]]);
        ExactState { rho: s.rho, v: 0.0, p: s.p, u: s.u }
    }

    /// The largest sound speed √(γ P0 / ρ_min), the velocity scale of the static state.
    pub fn max_sound_speed(&self) -> f64 {
        let (a, b) = self.exact.sound_speeds();
        a.max(b)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use gdisph_kernel::riemann::Wave;

    #[test]
    fn the_tube_reference_is_the_exact_solvers_star_state_between_the_waves() {
        let tube = ShockTube::sod();
        let r = ShockTubeReference::new(&tube).unwrap();
        let gas = IdealGas::new(1.4).unwrap();
        let l = State::new(&gas, Side::Left, 1.0, 0.0, 1.0).unwrap();
        let rr = State::new(&gas, Side::Right, 0.125, 0.0, 0.1).unwrap();
        let star = Exact::default().solve(&gas, &l, &rr).unwrap();
        assert_eq!(r.star().p, star.p);
        let t = 0.2;
        // Just left and right of the contact (ξ = u*), between the tail and the shock.
        let tail = star.left_speeds.tail;
        let shock = star.right_speeds.head;
        let xl = 0.5 * (tail + star.u) * t;
        let xr = 0.5 * (star.u + shock) * t;
        let sl = r.state(xl, t);
        let sr = r.state(xr, t);
        assert_eq!((sl.rho, sl.v, sl.p), (star.rho_left, star.u, star.p));
        assert_eq!((sr.rho, sr.v, sr.p), (star.rho_right, star.u, star.p));
        assert_eq!(sl.u, gas.internal_energy(star.rho_left, star.p));
        assert_eq!((star.left_wave, star.right_wave), (Wave::Rarefaction, Wave::Shock));
        // Outside the waves, the initial states; at t = 0 the step.
        assert_eq!(r.state(-0.45, t).rho, 1.0);
        assert_eq!(r.state(0.45, t).rho, 0.125);
        assert_eq!(r.state(-1e-9, 0.0).p, 1.0);
        assert_eq!(r.state(0.0, 0.0).p, 0.1);
        // A shifted diaphragm shifts the solution.
        let shifted = ShockTubeReference::new(&ShockTube { x0: 1.0, ..tube }).unwrap();
        let x = 1.0 + xl;
        assert_eq!(shifted.state(x, t), r.state(x - 1.0, t));
    }

    #[test]
    fn bad_tube_parameters_are_errors() {
        let bad = ShockTube { gamma: 1.0, ..ShockTube::sod() };
        assert!(matches!(ShockTubeReference::new(&bad), Err(CheckError::Parameters(_))));
        let bad = ShockTube { left: [-1.0, 0.0, 1.0], ..ShockTube::sod() };
        assert!(matches!(ShockTubeReference::new(&bad), Err(CheckError::Parameters(_))));
    }

    #[test]
    fn sedov_radius_uses_the_minimum_image() {
        let s = SedovReference::new(&Sedov { center: [0.4, 0.0, 0.0], ..Sedov::default() }, 3).unwrap();
        let r = s.radius(&[-0.45, 0.0, 0.0], &[1.0, 1.0, 1.0]);
        assert!((r - 0.15).abs() < 1e-15, "{r}");
        assert!((s.radius(&[-0.45, 0.0, 0.0], &[0.0; 3]) - 0.85).abs() < 1e-15);
        let rs = s.shock_radius(0.05).unwrap();
        assert!((0.3..0.4).contains(&rs), "{rs}");
        assert_eq!(s.state(2.0 * rs, 0.05).unwrap().rho, 1.0);
    }
}

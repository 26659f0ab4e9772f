//! Riemann solvers for the one-dimensional Euler equations of an ideal gas (docs/equations.md §3).
//!
//! A Riemann problem is two constant [`State`]s, left and right, meeting at x = 0 at t = 0.
//! Its solution is self-similar in ξ = x/t: a left wave, a contact at u*, a right wave, with
//! the star region between them at pressure p*. Every solver implements [`RiemannSolver`],
//! returning the [`StarState`]; [`sample`] turns any star state into the full solution at ξ.
//!
//! States are validated when they are built ([`State::new`]), so solvers never see a negative
//! or non-finite density or pressure and never return NaN as an answer; vacuum is an answer,
//! not an error.
//!
//! # The solvers
//!
//! | solver | `NAME` | source | p*, u* | iterations |
//! |---|---|---|---|---|
//! | [`Exact`] | `exact` | Toro 2009 ch. 4 | exact to a tolerance | safeguarded Newton |
//! | [`Hll`] | `hll` | Harten, Lax & van Leer 1983; Toro 2009 §10.3 | the HLL average state | none |
//! | [`Hllc`] | `hllc` | Toro, Spruce & Speares 1994; Toro 2009 §10.4 | S* and the HLLC pressure | none |
//! | [`Pvrs`] | `pvrs` | Toro 2009 §9.3, eq. 9.20 | linearised (primitive variables) | none |
//! | [`Trrs`] | `trrs` | Toro 2009 §9.4.1, eq. 9.36 | two rarefactions (exact for two rarefactions) | none |
//! | [`Tsrs`] | `tsrs` | Toro 2009 §9.4.2, eq. 9.42 | two shocks, linearised about the PVRS pressure | none |
//! | [`Anrs`] | `anrs` | Toro 2009 §9.5.1 | PVRS, TRRS or TSRS, chosen per problem | none |
//!
//! Every solver handles the same special cases the same way, exactly and in closed form:
//! a vacuum state, vacuum generation (u_R − u_L ≥ 2(c_L + c_R)/(γ − 1)) and two cold states
//! (p_L = p_R = 0) meeting (Toro 2009 §4.6). Every solver completes its (p*, u*) into a
//! [`StarState`] with the exact wave relations (Rankine–Hugoniot densities and shock speeds
//! behind a shock, isentropic densities and characteristic speeds across a rarefaction; Toro
//! 2009 §4.4), so that [`sample`] works for any of them. Every solver is written so that the
//! mirror image of a problem (swap the states, negate the velocities) gives bit for bit the
//! same p* and the negated u*: the SPH schemes rely on p*_ij = p*_ji.
//!
//! Every solver solves in the problem's own units ([`scale`]: densities, pressures and
//! velocities divided by powers of two taken from the problem, the answer multiplied back),
//! so that `f32` is as trustworthy as `f64`: a problem inside the float type's representable
//! domain (data spanning less than about 2e25 in `f32`, 1e204 in `f64`) is answered as
//! accurately as its conditioning allows, one outside it with
//! [`RiemannError::NotRepresentable`], never with a number that an underflow made wrong.
//!
//! For run-time selection use [`SolverKind`] (with [`SolverKind::visit`] for monomorphised
//! loops) or the enum wrapper [`AnySolver`].
//!
//! ```
//! use gdisph_kernel::IdealGas;
//! use gdisph_kernel::riemann::{Exact, RiemannSolver, Side, State, Wave, sample};
//!
//! // Sod's shock tube (Toro 2009, Test 1).
//! let gas = IdealGas::new(1.4_f64).unwrap();
//! let left = State::new(&gas, Side::Left, 1.0, 0.0, 1.0).unwrap();
//! let right = State::new(&gas, Side::Right, 0.125, 0.0, 0.1).unwrap();
//! let star = Exact::default().solve(&gas, &left, &right).unwrap();
//! assert!((star.p - 0.30313).abs() < 5e-6 && (star.u - 0.92745).abs() < 5e-6);
//! assert_eq!((star.left_wave, star.right_wave), (Wave::Rarefaction, Wave::Shock));
//! // The solution at x/t = 1.5 lies between the contact (u* = 0.927) and the right shock.
//! let w = sample(&gas, &left, &right, &star, 1.5);
//! assert_eq!((w.rho, w.p), (star.rho_right, star.p));
//! ```

use crate::{IdealGas, Real};
use core::fmt;

mod anrs;
pub mod ensemble;
mod exact;
mod flux;
mod hll;
mod hllc;
mod kind;
pub mod laws;
mod pvrs;
pub mod reference;
mod sample;
pub mod scale;
mod star;
mod trrs;
mod tsrs;

#[cfg(test)]
mod tests;

pub use anrs::Anrs;
pub use exact::Exact;
pub use flux::Conserved;
pub use hll::{Hll, SpeedEstimate};
pub use hllc::Hllc;
pub use kind::{AnySolver, SolverKind, SolverVisitor};
pub use pvrs::Pvrs;
pub use sample::sample;
pub use trrs::Trrs;
pub use tsrs::Tsrs;

/// Which side of the initial discontinuity a state is on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Side {
    /// x < 0.
    Left,
    /// x > 0.
    Right,
}

impl fmt::Display for Side {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Side::Left => "left",
            Side::Right => "right",
        })
    }
}

/// The primitive variables (ρ, u, p) of a 1D state.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Primitive<T> {
    /// Density ρ.
    pub rho: T,
    /// Velocity u.
    pub u: T,
    /// Pressure p.
    pub p: T,
}

/// A validated Riemann-problem state: ρ ≥ 0, p ≥ 0, all finite, with its sound speed cached.
///
/// ρ = 0 (which requires p = 0) is a vacuum state.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State<T> {
    rho: T,
    u: T,
    p: T,
    c: T,
}

/// The error a Riemann solve can give.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum RiemannError {
    /// γ is not finite or not greater than one.
    InvalidGamma(f64),
    /// A density that is negative or not finite.
    InvalidDensity {
        /// Which state.
        side: Side,
        /// The offending value.
        value: f64,
    },
    /// A pressure that is negative or not finite, or positive with zero density.
    InvalidPressure {
        /// Which state.
        side: Side,
        /// The offending value.
        value: f64,
    },
    /// A velocity that is not finite.
    InvalidVelocity {
        /// Which state.
        side: Side,
        /// The offending value.
        value: f64,
    },
    /// The iteration for p* did not converge within its cap.
    NoConvergence {
        /// Iterations performed.
        iterations: u32,
    },
    /// A value is not representable in the float type: the sound speed √(γp/ρ) of the state on
    /// `side` (`Some`), or the solution itself (`None`: p*, u*, a star density or a wave speed
    /// overflows, as for u_R − u_L ≈ 1e30 in `f32`).
    Overflow {
        /// The state whose sound speed overflows, or `None` for the solution.
        side: Option<Side>,
    },
    /// The problem is valid but cannot be solved in the float type: even in its own units
    /// (see the scaling of every solver, `riemann::scale`), its data or the intermediate
    /// quantities of the solution span more of the exponent range than the type has, so any
    /// answer would be a silently wrong number (a sound speed or a star density underflowed
    /// to 0, a pressure function overflowed). Solve it in a wider type (`f64`).
    NotRepresentable(Unrepresentable),
}

/// Why a Riemann problem is not representable in a float type
/// ([`RiemannError::NotRepresentable`]; the domain is derived in `riemann::scale`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Unrepresentable {
    /// ρ_max/ρ_min is beyond the range that the type can hold in one computation.
    DensityRatio,
    /// p_max/p_min is beyond that range.
    PressureRatio,
    /// A sound speed squared c_K² = γp_K/ρ_K, in the problem's units, is beyond that range
    /// (c_L/c_R or the ratios of density and pressure across the states are too large).
    SoundSpeed,
    /// A velocity is too large against the problem's velocity unit √(p/ρ).
    Velocity,
    /// The star region overflowed in the problem's own units (p*/p_K or the velocities of
    /// the solution are beyond the type's range).
    StarRegion,
}

impl Unrepresentable {
    /// What is out of range, for messages.
    pub fn what(self) -> &'static str {
        match self {
            Unrepresentable::DensityRatio => "the density ratio rho_max/rho_min",
            Unrepresentable::PressureRatio => "the pressure ratio p_max/p_min",
            Unrepresentable::SoundSpeed => "a sound speed squared gamma p/rho in the problem's units",
            Unrepresentable::Velocity => "a velocity in units of sqrt(p/rho)",
            Unrepresentable::StarRegion => "the star region in the problem's units",
        }
    }
}

impl fmt::Display for RiemannError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match *self {
            RiemannError::InvalidGamma(g) => write!(f, "gamma {g:?} must be a finite number greater than 1"),
            RiemannError::InvalidDensity { side, value } => {
                write!(f, "{side} density {value:?} must be finite and not negative")
            }
            RiemannError::InvalidPressure { side, value } => {
                write!(f, "{side} pressure {value:?} must be finite and not negative (and zero where the density is)")
            }
            RiemannError::InvalidVelocity { side, value } => write!(f, "{side} velocity {value:?} must be finite"),
            RiemannError::NoConvergence { iterations } => {
                write!(f, "the pressure iteration did not converge in {iterations} iterations")
            }
            RiemannError::Overflow { side: Some(side) } => {
                write!(f, "the {side} sound speed sqrt(gamma p / rho) overflows the float type")
            }
            RiemannError::Overflow { side: None } => f.write_str("the star-region solution overflows the float type"),
            RiemannError::NotRepresentable(why) => write!(
                f,
                "the problem is not representable in this float type: {} spans more of its exponent \
                 range than one solve can hold, even in the problem's own units (use f64)",
                why.what()
            ),
        }
    }
}

impl core::error::Error for RiemannError {}

impl From<crate::eos::InvalidGamma> for RiemannError {
    fn from(e: crate::eos::InvalidGamma) -> Self {
        RiemannError::InvalidGamma(e.0)
    }
}

impl<T: Real> State<T> {
    /// The state (ρ, u, p) of `gas` on `side`, validated, with c = √(γp/ρ) cached.
    ///
    /// Errors: [`RiemannError::InvalidDensity`], [`RiemannError::InvalidPressure`],
    /// [`RiemannError::InvalidVelocity`] as documented there, and [`RiemannError::Overflow`]
    /// when p/ρ is so large that c overflows the float type.
    ///
    /// ```
    /// use gdisph_kernel::IdealGas;
    /// use gdisph_kernel::riemann::{Side, State};
    ///
    /// let gas = IdealGas::new(1.4_f64).unwrap();
    /// assert!(State::new(&gas, Side::Left, 1.0, 0.0, 1.0).is_ok());
    /// assert!(State::new(&gas, Side::Left, -1.0, 0.0, 1.0).is_err());
    /// assert!(State::new(&gas, Side::Right, 0.0, 0.0, 0.0).unwrap().is_vacuum());
    /// ```
    pub fn new(gas: &IdealGas<T>, side: Side, rho: T, u: T, p: T) -> Result<Self, RiemannError> {
        if !(rho.is_finite() && rho >= T::zero()) {
            return Err(RiemannError::InvalidDensity { side, value: rho.as_f64() });
        }
        if !(p.is_finite() && p >= T::zero()) || (rho == T::zero() && p != T::zero()) {
            return Err(RiemannError::InvalidPressure { side, value: p.as_f64() });
        }
        if !u.is_finite() {
            return Err(RiemannError::InvalidVelocity { side, value: u.as_f64() });
        }
        let c = if rho > T::zero() { gas.sound_speed(rho, p) } else { T::zero() };
        if !c.is_finite() {
            return Err(RiemannError::Overflow { side: Some(side) });
        }
        Ok(Self { rho, u, p, c })
    }

    /// A state from values the caller has already validated (an SPH code's particle density,
    /// pressure and sound speed after its density pass). Debug builds check the invariants.
    #[inline(always)]
    pub fn from_validated(rho: T, u: T, p: T, c: T) -> Self {
        debug_assert!(rho >= T::zero() && p >= T::zero() && c >= T::zero() && u.is_finite());
        Self { rho, u, p, c }
    }

    /// The same state moving with velocity `u` (used to pose a pair's problem along its axis).
    #[inline(always)]
    pub fn with_velocity(self, u: T) -> Self {
        Self { u, ..self }
    }

    /// ρ.
    #[inline(always)]
    pub fn rho(&self) -> T {
        self.rho
    }
    /// u.
    #[inline(always)]
    pub fn u(&self) -> T {
        self.u
    }
    /// p.
    #[inline(always)]
    pub fn p(&self) -> T {
        self.p
    }
    /// The sound speed c.
    #[inline(always)]
    pub fn c(&self) -> T {
        self.c
    }
    /// (ρ, u, p).
    #[inline(always)]
    pub fn primitive(&self) -> Primitive<T> {
        Primitive { rho: self.rho, u: self.u, p: self.p }
    }
    /// Whether this is a vacuum state (ρ = 0).
    #[inline(always)]
    pub fn is_vacuum(&self) -> bool {
        self.rho == T::zero()
    }
}

/// The kind of an outer wave of the solution.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Wave {
    /// A shock (p* above the state's pressure).
    Shock,
    /// A rarefaction fan (p* at or below the state's pressure).
    Rarefaction,
    /// No wave: the state on this side is a vacuum (then the other side's wave is a
    /// rarefaction to vacuum, and both speeds of this side are that rarefaction's vacuum
    /// front). A vacuum *generated* between two non-vacuum states (u_R − u_L > 2(c_L + c_R)/
    /// (γ − 1)) is reported as two rarefactions to vacuum with p* = 0 and ρ*_L = ρ*_R = 0.
    Vacuum,
}

impl Wave {
    /// The name the CLI prints: `"shock"`, `"rarefaction"` or `"vacuum"`.
    pub fn name(self) -> &'static str {
        match self {
            Wave::Shock => "shock",
            Wave::Rarefaction => "rarefaction",
            Wave::Vacuum => "vacuum",
        }
    }
}

/// The speeds bounding an outer wave: equal for a shock, head and tail of a rarefaction.
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct WaveSpeeds<T> {
    /// The speed of the edge next to the outer (unperturbed) state.
    pub head: T,
    /// The speed of the edge next to the star region.
    pub tail: T,
}

/// The solution of the star region between the two outer waves.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct StarState<T> {
    /// p*, the star-region pressure.
    pub p: T,
    /// u*, the contact velocity.
    pub u: T,
    /// ρ*_L, the density between the left wave and the contact.
    pub rho_left: T,
    /// ρ*_R, the density between the contact and the right wave.
    pub rho_right: T,
    /// The left wave.
    pub left_wave: Wave,
    /// The right wave.
    pub right_wave: Wave,
    /// The left wave's speeds.
    pub left_speeds: WaveSpeeds<T>,
    /// The right wave's speeds.
    pub right_speeds: WaveSpeeds<T>,
    /// Iterations an iterative solver took (0 for closed-form solvers).
    pub iterations: u32,
}

impl<T: Copy> StarState<T> {
    /// Every number of the answer: p*, u*, ρ*_L, ρ*_R and the four wave speeds (left head and
    /// tail, right head and tail), for checks that hold for all of them (finiteness, range).
    pub fn numbers(&self) -> [T; 8] {
        [
            self.p,
            self.u,
            self.rho_left,
            self.rho_right,
            self.left_speeds.head,
            self.left_speeds.tail,
            self.right_speeds.head,
            self.right_speeds.tail,
        ]
    }
}

/// The Euler flux (ρu, ρu² + p, u(E + p)) with E = ρ(u²/2 + p/((γ − 1)ρ)).
#[derive(Clone, Copy, Debug, PartialEq, Default)]
pub struct Flux<T> {
    /// Mass flux ρu.
    pub mass: T,
    /// Momentum flux ρu² + p.
    pub momentum: T,
    /// Energy flux u(E + p).
    pub energy: T,
}

/// A Riemann solver: the star state of the problem (left, right) for `gas`.
pub trait RiemannSolver<T: Real>: Copy + Default + Send + Sync + fmt::Debug + 'static {
    /// The solver's CLI name (`"exact"`, `"hllc"`, …).
    const NAME: &'static str;

    /// The star state between `left` and `right`.
    fn solve(&self, gas: &IdealGas<T>, left: &State<T>, right: &State<T>) -> Result<StarState<T>, RiemannError>;

    /// The intercell Euler flux at x/t = 0 for finite-volume (Godunov-type) schemes.
    ///
    /// By default the solver's star state is sampled at ξ = 0 ([`sample`], Toro 2009 §4.5)
    /// and the flux of the sampled state is taken ([`Flux::euler`], Toro 2009 §3.1): this is
    /// Godunov's flux for [`Exact`] (Toro 2009 §6.2) and the corresponding
    /// approximate-state flux for the others (Toro 2009 §9.2). [`Hll`] and [`Hllc`] override it
    /// with their own intercell fluxes (Toro 2009 eqs. 10.21 and 10.39). A flux that
    /// overflows is [`RiemannError::Overflow`].
    fn flux(&self, gas: &IdealGas<T>, left: &State<T>, right: &State<T>) -> Result<Flux<T>, RiemannError> {
        let star = self.solve(gas, left, right)?;
        Flux::euler(gas, &sample(gas, left, right, &star, T::zero())).checked()
    }

    /// (p*, u*) alone: what a particle method's pair loop needs. Equal to `solve`'s p and u;
    /// the closed-form solvers and [`Exact`] override it to skip the star densities and wave
    /// speeds (the isentropic density costs a power per rarefaction side, a shock speed a
    /// square root).
    #[inline]
    fn pressure_velocity(&self, gas: &IdealGas<T>, left: &State<T>, right: &State<T>) -> Result<(T, T), RiemannError> {
        self.solve(gas, left, right).map(|s| (s.p, s.u))
    }
}

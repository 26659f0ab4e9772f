//! # gdisph-driver
//!
//! The reference SPH driver of gdisph: the test problems' initial conditions, the neighbour
//! search, the smoothing-length solve and the time integration, over any kernel and scheme of
//! `gdisph-kernel`, with output through `gdisph-snapshot`.
//!
//! May depend on: `gdisph-kernel`, `gdisph-snapshot`, rayon. Never on the validation crate or
//! the CLI: validation checks what this crate computes.
//!
//! One file per job:
//!
//! | module | job |
//! |---|---|
//! | [`simulation`] | the event loop: drift, prediction, passes, kicks, bins |
//! | [`density`], [`force`] | the density pass (h solve, sums, gradients) and the force pass over the active particles |
//! | [`kick`] | the kick–drift–kick kicks as total-energy updates |
//! | [`timestep`], [`timeline`] | the time-step criteria, bins, the limiter's rules; the integer time line |
//! | [`neighbours`], [`cells`], [`domain`] | the neighbour search over the periodic box |
//! | [`smoothing`] | h at fixed η |
//! | [`state`] | the particle arrays |
//! | [`config`] | the run parameters and their defaults |
//! | [`problems`], [`run`] | the test problems' initial conditions, and one run end to end with its outputs |

#![deny(missing_docs)]

pub mod cells;
pub mod config;
pub mod density;
pub mod domain;
pub mod error;
pub mod force;
pub mod kick;
pub mod neighbours;
pub mod pair_heat;
pub mod problems;
pub mod run;
pub mod simulation;
pub mod smoothing;
pub mod state;
pub mod timeline;
pub mod timestep;

pub use config::{Defaults, RunConfig};
pub use domain::Domain;
pub use error::DriverError;
pub use simulation::{Counters, Simulation, State, Totals};
pub use smoothing::{SmoothingLength, Solved};

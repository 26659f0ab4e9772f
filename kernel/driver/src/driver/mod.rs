//! The reference particle driver: neighbour search, smoothing lengths, hierarchical time
//! stepping, with any scheme and kernel of `gdisph-kernel`.

mod bins;
mod cells;
mod domain;
mod pairs;
mod simulation;
mod smoothing;

pub use cells::CellGrid;
pub use domain::Domain;
pub use pairs::Pairs;
pub use simulation::{Counters, RunConfig, Simulation, Totals, U_FLOOR};
pub use smoothing::{SmoothingLength, Solved};

use gdisph_kernel::schemes::SchemeError;

/// Why a run stopped.
#[derive(Debug, thiserror::Error)]
pub enum DriverError {
    /// The initial particle set is unusable.
    #[error("invalid initial conditions: {0}")]
    InvalidInitialConditions(String),
    /// A particle's smoothing length could not be found.
    #[error("smoothing length of particle {id}: {reason}")]
    SmoothingLength {
        /// The particle's id.
        id: u64,
        /// What went wrong.
        reason: String,
    },
    /// A scheme had no answer for a particle or a pair.
    #[error("particle {id}: {source}")]
    Scheme {
        /// The particle's id.
        id: u64,
        /// The scheme's error.
        source: SchemeError,
    },
    /// A particle asked for a step shorter than the finest bin allows.
    #[error("time step {dt:e} at t = {time} is below the finest bin (2^-39 of the output interval)")]
    TimeStepTooSmall {
        /// The step asked for.
        dt: f64,
        /// When.
        time: f64,
    },
    /// A kick produced a negative internal energy or a non-finite velocity.
    #[error("particle {id} became unphysical at t = {time} (u = {u:e}): the time step criteria failed to hold it")]
    Unphysical {
        /// The particle's id.
        id: u64,
        /// When.
        time: f64,
        /// Its internal energy after the kick.
        u: f64,
    },
}

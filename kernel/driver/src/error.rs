//! Why a simulation cannot start or stopped.

use gdisph_kernel::schemes::SchemeError;

/// Why a simulation cannot start or stopped.
#[derive(Debug, thiserror::Error)]
pub enum DriverError {
    /// The initial particle set is unusable (invalid input).
    #[error("invalid initial conditions: {0}")]
    InvalidInitialConditions(String),
    /// A particle's smoothing length could not be found (the run failed).
    #[error("smoothing length of particle {id}: {reason}")]
    SmoothingLength {
        /// The particle's id.
        id: u64,
        /// What went wrong.
        reason: String,
    },
    /// A scheme had no answer for a particle or a pair (the run failed).
    #[error("particle {id}: {source}")]
    Scheme {
        /// The particle's id.
        id: u64,
        /// The scheme's error.
        source: SchemeError,
    },
    /// A particle asked for a step shorter than the finest bin allows (the run failed).
    #[error("the time step collapsed: particle {id} asks for dt = {dt:e} at t = {time}, below the finest bin")]
    TimeStepTooSmall {
        /// The particle's id.
        id: u64,
        /// The step asked for.
        dt: f64,
        /// When.
        time: f64,
    },
    /// A kick produced a negative internal energy or a non-finite velocity (the run failed).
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

impl DriverError {
    /// Whether the error is about the input (the initial conditions) rather than a run that
    /// failed on its own.
    pub fn is_invalid_input(&self) -> bool {
        matches!(self, DriverError::InvalidInitialConditions(_))
    }
}

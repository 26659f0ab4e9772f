//! # gdisph-driver
//!
//! The reference SPH driver of gdisph: the test problems' initial conditions, the neighbour
//! search, the smoothing-length solve and the time integration, over any kernel and scheme of
//! `gdisph-kernel`, with output through `gdisph-snapshot`.
//!
//! May depend on: `gdisph-kernel`, `gdisph-snapshot`, rayon. Never on the validation crate or
//! the CLI: validation checks what this crate computes.

#![deny(missing_docs)]

pub mod driver;
pub mod problems;
pub mod run;

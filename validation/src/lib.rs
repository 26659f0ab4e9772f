//! # gdisph-validation
//!
//! What checks the physics: exact reference solutions (Riemann, Sedov–Taylor, pressure
//! equilibrium, Kelvin–Helmholtz mode), error norms and convergence fits, the snapshot checker,
//! the Riemann-solver fuzzer, the scheme and precision studies, and the deterministic shards
//! ([`shard`]) their work splits into, whose partial results merge exactly.
//!
//! May depend on: `gdisph-kernel`, `gdisph-snapshot`, `gdisph-driver` (the studies run it),
//! faer, rayon. Never on the CLI.

#![deny(missing_docs)]

pub use gdisph_kernel as kernel;

pub mod analysis;
pub mod checker;
pub mod exact;
pub mod fuzz;
pub mod shard;
pub mod study;

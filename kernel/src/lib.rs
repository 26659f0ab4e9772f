//! # gdisph-kernel
//!
//! The numerical core of gdisph: smoothing kernels, Riemann solvers and the pair equations of
//! the SPH schemes around the Godunov density-independent SPH method (GDISPH; Yuasa & Mori
//! 2023), written once and generic over
//!
//! - the float, `T: `[`Real`] (`f32` or `f64`): an `f32` call computes in `f32` throughout;
//! - the dimension, `const D: usize` (1, 2 or 3), with one vector type [`Vector<T, D>`].
//!
//! The crate is `#![no_std]` and never allocates, so it links into embedded firmware as well
//! as into MPI codes. Features:
//!
//! - `std` (default): float functions from the platform's libm through `std`.
//! - without `std` (`--no-default-features`): float functions from the pure-Rust `libm` crate,
//!   through `num-traits`.
//! - `alloc`: reserved; nothing allocates today.
//!
//! Start with [`kernels`] for W(r, h) and the smoothing-length convention.
//!
//! ```
//! use gdisph_kernel::{Vector, kernels::{Kernel, CubicSpline}};
//!
//! // Density of a particle from one neighbour and its own contribution, in 2D f32.
//! let k = CubicSpline;
//! let (m, h) = (1.0_f32, 0.5_f32);
//! let r_ij = Vector::new([0.3_f32, 0.4]);
//! let rho = m * Kernel::<f32, 2>::self_contribution(&k, h) + m * Kernel::<f32, 2>::w(&k, r_ij.norm(), h);
//! assert!(rho > 0.0);
//! ```

#![no_std]
#![deny(missing_docs)]
#![warn(clippy::all)]

#[cfg(feature = "std")]
extern crate std;

#[macro_use]
pub mod registry;
pub mod eos;
pub mod kernels;
mod real;
pub mod riemann;
pub mod schemes;
mod vector;

pub use eos::IdealGas;
pub use real::{Precision, Real};
pub use vector::Vector;

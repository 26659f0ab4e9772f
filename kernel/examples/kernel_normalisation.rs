//! Every kernel integrates to one over its support, in 1D, 2D and 3D, in f32 and f64.
//!
//! ∫ W(r, h) dV = 1 is the normalisation σ_D of docs/equations.md §2; this checks it by
//! quadrature over the radius (dV = 2 dr, 2πr dr, 4πr² dr, composite Simpson rule) and
//! prints W(0, h) h³, the self-contribution a 3D density sum starts from.
//!
//! ```sh
//! cargo run --release -p gdisph-kernel --example kernel_normalisation
//! ```

use gdisph_kernel::Real;
use gdisph_kernel::kernels::{CubicSpline, Gaussian, Kernel, QuinticSpline, WendlandC2, WendlandC4, WendlandC6};

/// ∫ W dV over [0, H] by Simpson's rule on `n` (even) intervals, summed in f64.
fn integral<T: Real, const D: usize, K: Kernel<T, D>>(kernel: &K, h: T, n: usize) -> f64 {
    let support = kernel.support_radius(h).as_f64();
    let shell = |r: f64| match D {
        1 => 2.0,
        2 => 2.0 * core::f64::consts::PI * r,
        _ => 4.0 * core::f64::consts::PI * r * r,
    };
    let f = |k: usize| {
        let r = support * k as f64 / n as f64;
        kernel.w(T::lit(r), h).as_f64() * shell(r)
    };
    let weight = |k: usize| {
        if k == 0 || k == n {
            1.0
        } else if k % 2 == 1 {
            4.0
        } else {
            2.0
        }
    };
    (0..=n).map(|k| weight(k) * f(k)).sum::<f64>() * support / (3.0 * n as f64)
}

fn row<T: Real, K: Kernel<T, 1> + Kernel<T, 2> + Kernel<T, 3>>(name: &str, precision: &str, kernel: K) {
    let h = T::lit(0.7);
    let n = 4000;
    let norms =
        [integral::<T, 1, K>(&kernel, h, n), integral::<T, 2, K>(&kernel, h, n), integral::<T, 3, K>(&kernel, h, n)];
    let w0 = Kernel::<T, 3>::self_contribution(&kernel, h).as_f64() * 0.7_f64.powi(3);
    println!(
        "{name:<15} {precision}  ∫W dV − 1: {:+.1e} (1D) {:+.1e} (2D) {:+.1e} (3D)   W(0) h³ = {w0:.5} (3D)",
        norms[0] - 1.0,
        norms[1] - 1.0,
        norms[2] - 1.0
    );
}

fn main() {
    macro_rules! both {
        ($name:literal, $k:expr) => {
            row::<f64, _>($name, "f64", $k);
            row::<f32, _>($name, "f32", $k);
        };
    }
    both!("cubic-spline", CubicSpline);
    both!("quintic-spline", QuinticSpline);
    both!("wendland-c2", WendlandC2);
    both!("wendland-c4", WendlandC4);
    both!("wendland-c6", WendlandC6);
    // The Gaussian is truncated (kernels::GAUSSIAN_TRUNCATION), renormalised within its support.
    both!("gaussian", Gaussian);
}

//! The Wendland C2, C4 and C6 kernels (Wendland 1995; Dehnen & Aly 2012, table 1).
//!
//! Support H = 2h. The one-dimensional forms are Wendland's ψ_{1,k} functions and differ from
//! the two- and three-dimensional ψ_{3,k} (docs/equations.md §2). The normalisations σ_D are exact
//! rationals times 1/π; the tests check them by quadrature.

use super::table::{Piece, Shape, table_kernel};
use core::f64::consts::PI;

/// Wendland C2: f(q) = (1−q)³(1+3q) in 1D, (1−q)⁴(1+4q) in 2D and 3D; H = 2h.
///
/// ```
/// use gdisph_kernel::kernels::{Kernel, WendlandC2};
/// use approx::assert_relative_eq;
/// // W(0) = σ_3 / H³ = 21/(2π) / (2h)³.
/// assert_relative_eq!(Kernel::<f64, 3>::self_contribution(&WendlandC2, 1.0),
///                     21.0 / (2.0 * std::f64::consts::PI) / 8.0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct WendlandC2;

/// Wendland C4: f(q) = (1−q)⁵(1+5q+8q²) in 1D, (1−q)⁶(1+6q+35q²/3) in 2D and 3D; H = 2h.
///
/// ```
/// use gdisph_kernel::kernels::{Kernel, WendlandC4};
/// assert_eq!(Kernel::<f32, 2>::w(&WendlandC4, 2.0, 1.0), 0.0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct WendlandC4;

/// Wendland C6: f(q) = (1−q)⁷(1+7q+19q²+21q³) in 1D, (1−q)⁸(1+8q+25q²+32q³) in 2D and 3D;
/// H = 2h.
///
/// ```
/// use gdisph_kernel::kernels::{Kernel, WendlandC6};
/// assert!(Kernel::<f64, 1>::dw_dr(&WendlandC6, 0.5, 1.0) < 0.0);
/// ```
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct WendlandC6;

const C2_1D: Shape = Shape {
    sigma: 5.0 / 4.0,
    pieces: &[Piece { end: 1.0, power: 3, coeffs: &[1.0, 3.0], d_power: 2, d_coeffs: &[0.0, -12.0] }],
};
const C2_2D: Shape = Shape {
    sigma: 7.0 / PI,
    pieces: &[Piece { end: 1.0, power: 4, coeffs: &[1.0, 4.0], d_power: 3, d_coeffs: &[0.0, -20.0] }],
};
const C2_3D: Shape = Shape { sigma: 21.0 / (2.0 * PI), pieces: C2_2D.pieces };

const C4_1D: Shape = Shape {
    sigma: 3.0 / 2.0,
    pieces: &[Piece { end: 1.0, power: 5, coeffs: &[1.0, 5.0, 8.0], d_power: 4, d_coeffs: &[0.0, -14.0, -56.0] }],
};
const C4_2D: Shape = Shape {
    sigma: 9.0 / PI,
    pieces: &[Piece {
        end: 1.0,
        power: 6,
        coeffs: &[1.0, 6.0, 35.0 / 3.0],
        d_power: 5,
        d_coeffs: &[0.0, -56.0 / 3.0, -280.0 / 3.0],
    }],
};
const C4_3D: Shape = Shape { sigma: 495.0 / (32.0 * PI), pieces: C4_2D.pieces };

const C6_1D: Shape = Shape {
    sigma: 55.0 / 32.0,
    pieces: &[Piece {
        end: 1.0,
        power: 7,
        coeffs: &[1.0, 7.0, 19.0, 21.0],
        d_power: 6,
        d_coeffs: &[0.0, -18.0, -108.0, -210.0],
    }],
};
const C6_2D: Shape = Shape {
    sigma: 78.0 / (7.0 * PI),
    pieces: &[Piece {
        end: 1.0,
        power: 8,
        coeffs: &[1.0, 8.0, 25.0, 32.0],
        d_power: 7,
        d_coeffs: &[0.0, -22.0, -154.0, -352.0],
    }],
};
const C6_3D: Shape = Shape { sigma: 1365.0 / (64.0 * PI), pieces: C6_2D.pieces };

table_kernel!(WendlandC2, "wendland-c2", 2.0, [C2_1D, C2_2D, C2_3D]);
table_kernel!(WendlandC4, "wendland-c4", 2.0, [C4_1D, C4_2D, C4_3D]);
table_kernel!(WendlandC6, "wendland-c6", 2.0, [C6_1D, C6_2D, C6_3D]);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivative_tables_are_consistent() {
        for shape in [C2_1D, C2_2D, C2_3D, C4_1D, C4_2D, C4_3D, C6_1D, C6_2D, C6_3D] {
            assert!(shape.pieces.iter().all(|p| p.derivative_is_consistent()), "{shape:?}");
        }
    }
}

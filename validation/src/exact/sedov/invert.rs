//! The inverse of the curve: the curve point at a given λ, by a bracketed Newton–bisection
//! iteration on ln λ.

use super::curve::{Coefficients, CurvePoint};
use super::types::SedovBranch;

impl Coefficients {
    /// ln s on the standard curve where ln λ = `ell` (≤ 0).
    pub(super) fn solve_standard(&self, ell: f64) -> f64 {
        if ell >= 0.0 {
            return self.ln_s2;
        }
        if ell == f64::NEG_INFINITY {
            return f64::NEG_INFINITY;
        }
        let hi = self.ln_s2;
        // As s → 0, ln λ → C0 − α2 ln s: start from that asymptote.
        let c0 = self.standard(f64::NEG_INFINITY);
        let guess = ((ell - c0.ln_lambda) / -self.a2).min(hi);
        let mut lo = guess - 1.0;
        let mut width = hi - lo;
        for _ in 0..1100 {
            if self.standard(lo).ln_lambda <= ell {
                break;
            }
            width *= 2.0;
            lo = hi - width;
        }
        newton_bisect(|u| self.standard(u), ell, lo, hi, guess)
    }

    /// V* − V2, the parameter range of the vacuum curve.
    pub(super) fn vacuum_width(&self) -> f64 {
        self.vstar - self.v2
    }

    /// The vacuum curve as a function of w = V* − V alone (for w not near V* − V2).
    pub(super) fn vacuum_w(&self, w: f64) -> CurvePoint {
        self.vacuum(self.vacuum_width() - w, w)
    }

    /// The vacuum curve as a function of dv = V − V2 alone (for dv not near V* − V2).
    pub(super) fn vacuum_dv(&self, dv: f64) -> CurvePoint {
        self.vacuum(dv, self.vacuum_width() - dv)
    }

    /// The point of the vacuum curve where ln λ = `ell`, or None inside the vacuum (λ < λ*).
    fn solve_vacuum(&self, ell: f64) -> Option<CurvePoint> {
        let width = self.vacuum_width();
        if ell >= 0.0 {
            return Some(self.vacuum(0.0, width));
        }
        let inner = self.vacuum(width, 0.0).ln_lambda;
        if ell < inner {
            return None;
        }
        // λ decreases with dv (from 1 at the shock to λ* at the vacuum edge): solve in x = −dv.
        let guess = -width * ell / inner;
        let neg = newton_bisect(
            |x| {
                let p = self.vacuum_dv(-x);
                CurvePoint { dln_lambda: -p.dln_lambda, ..p }
            },
            ell,
            -width,
            0.0,
            guess,
        );
        Some(self.vacuum_dv(-neg))
    }

    pub(super) fn point(&self, lambda: f64) -> Option<CurvePoint> {
        match self.branch() {
            SedovBranch::Standard => Some(self.standard(self.solve_standard(lambda.ln()))),
            SedovBranch::Homologous => Some(self.homologous(lambda)),
            SedovBranch::Vacuum => self.solve_vacuum(lambda.ln()),
        }
    }
}

/// Root of the increasing function ln λ(x) − ell on [lo, hi] by Newton steps kept inside a
/// shrinking bracket (bisection when a step would leave it).
fn newton_bisect(curve: impl Fn(f64) -> CurvePoint, ell: f64, mut lo: f64, mut hi: f64, start: f64) -> f64 {
    let mut x = start.clamp(lo, hi);
    for _ in 0..400 {
        let p = curve(x);
        let fx = p.ln_lambda - ell;
        if fx == 0.0 {
            return x;
        }
        if fx < 0.0 {
            lo = x;
        } else {
            hi = x;
        }
        let newton = x - fx / p.dln_lambda;
        let next = if p.dln_lambda > 0.0 && newton > lo && newton < hi { newton } else { 0.5 * (lo + hi) };
        let scale = x.abs().max(next.abs()).max(1e-300);
        if (next - x).abs() <= 4.0 * f64::EPSILON * scale || hi - lo <= 4.0 * f64::EPSILON * scale {
            return next;
        }
        x = next;
    }
    x
}

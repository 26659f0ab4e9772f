//! Shock tubes: any Riemann problem, the Sod and strong-shock defaults (Yuasa & Mori 2023 eqs. 20–21).

use super::layout::Layout;
use super::{LatticeKind, ProblemError, Region, fill};

/// A Riemann problem in a tube: left and right (ρ, u, p), γ, diaphragm at `x0`.
///
/// The tube is the periodic box x ∈ [x0 − 1, x0 + 1): the second interface at x0 ± 1 (a
/// mirrored problem) keeps the waves of the first clean for |x − x0| < 1/2 as long as no wave
/// travels further than 1/2 by `t_end` (the defaults respect this). Validate over
/// [x0 − ½, x0 + ½]. In 2D and 3D the tube is periodic across, 12 coarse spacings wide.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ShockTube {
    /// (ρ, u, p) for x < x0.
    pub left: [f64; 3],
    /// (ρ, u, p) for x > x0.
    pub right: [f64; 3],
    /// γ.
    pub gamma: f64,
    /// Diaphragm position.
    pub x0: f64,
    /// Default end time.
    pub t_end: f64,
}

impl ShockTube {
    /// Sod (1978): (1, 0, 1) | (0.125, 0, 0.1), γ = 1.4, t = 0.2 (Yuasa & Mori 2023 eq. 20).
    pub fn sod() -> Self {
        Self { left: [1.0, 0.0, 1.0], right: [0.125, 0.0, 0.1], gamma: 1.4, x0: 0.0, t_end: 0.2 }
    }

    /// Yuasa & Mori (2023)'s strong shock: (1, 0, 1000) | (1, 0, 0.1), pressure ratio 10⁴, γ = 1.4
    /// (Yuasa & Mori 2023 eq. 21). t = 0.012 keeps its shock (speed ≈ 23) within the validated half-tube.
    pub fn strong_shock() -> Self {
        Self { left: [1.0, 0.0, 1000.0], right: [1.0, 0.0, 0.1], gamma: 1.4, x0: 0.0, t_end: 0.012 }
    }

    /// The region in which the solution is that of the single Riemann problem at x0.
    pub fn validation_region(&self) -> (f64, f64) {
        (self.x0 - 0.5, self.x0 + 0.5)
    }

    pub(super) fn layout<const D: usize>(
        &self,
        unit_mass: f64,
        lattice: LatticeKind,
    ) -> Result<Layout<D>, ProblemError> {
        for (side, st) in [("left", self.left), ("right", self.right)] {
            if !(st[0] > 0.0 && st[2] > 0.0 && st.iter().all(|x| x.is_finite())) {
                return Err(ProblemError::Parameter(format!(
                    "{side} state {st:?}: density and pressure must be positive and finite"
                )));
            }
        }
        if !self.x0.is_finite() {
            return Err(ProblemError::Parameter(format!("diaphragm position {} is not finite", self.x0)));
        }
        // Across the tube: wide enough for the coarser side's support, periodic.
        let coarse = (unit_mass / self.left[0].min(self.right[0])).powf(1.0 / D as f64);
        let width = 12.0 * coarse;
        let region = |a: f64, b: f64| {
            let mut lo = [0.0; D];
            let mut hi = [width; D];
            lo[0] = a;
            hi[0] = b;
            Region { lo, hi }
        };
        let (left, right) = (region(self.x0 - 1.0, self.x0), region(self.x0, self.x0 + 1.0));
        let sites = match lattice {
            LatticeKind::EqualMass => {
                let mut v = fill(&left, self.left[0], unit_mass)?;
                v.extend(fill(&right, self.right[0], unit_mass)?);
                v
            }
            LatticeKind::EqualSpacing => {
                let mut l = fill(&left, 1.0, unit_mass)?;
                l.iter_mut().for_each(|s| s.m *= self.left[0]);
                let mut r = fill(&right, 1.0, unit_mass)?;
                r.iter_mut().for_each(|s| s.m *= self.right[0]);
                l.extend(r);
                l
            }
        };
        let mut lo = [0.0; D];
        let mut size = [width; D];
        lo[0] = self.x0 - 1.0;
        size[0] = 2.0;
        let tube = *self;
        Ok(Layout {
            lo,
            size,
            sites,
            state: Box::new(move |x: &[f64; D]| {
                let st = if x[0] < tube.x0 { tube.left } else { tube.right };
                let mut v = [0.0; D];
                v[0] = st[1];
                (v, st[2])
            }),
        })
    }
}

//! What a fuzz run counts: per solver and precision a [`Tally`] of cases, broken laws and the
//! error distributions, and the failures kept for the report. Everything merges
//! commutatively, so the totals do not depend on how the cases were split among threads.

use super::cases::{FAMILIES, Family};
use gdisph_kernel::riemann::laws::{Law, Violation};
use std::fmt::Write as _;

/// Decades of the error histogram: 10^−20 … 10^40.
const LOW_DECADE: f64 = -20.0;
/// Bins per decade (quantiles are resolved to 10^(1/20) ≈ 12 %).
const PER_DECADE: f64 = 20.0;
/// Number of bins.
const BINS: usize = 60 * PER_DECADE as usize;

/// A histogram of positive numbers on a logarithmic scale, with an exact maximum: quantiles
/// of millions of errors without storing them.
#[derive(Clone, Debug, PartialEq)]
pub struct Histogram {
    zeros: u64,
    bins: Vec<u64>,
    count: u64,
    max: f64,
}

impl Default for Histogram {
    fn default() -> Self {
        Self { zeros: 0, bins: vec![0; BINS], count: 0, max: 0.0 }
    }
}

impl Histogram {
    /// Adds `x` ≥ 0 (NaN is ignored).
    pub fn add(&mut self, x: f64) {
        if x.is_nan() {
            return;
        }
        self.count += 1;
        self.max = self.max.max(x);
        if x <= 0.0 {
            self.zeros += 1;
            return;
        }
        let b = ((x.log10() - LOW_DECADE) * PER_DECADE).floor();
        let b = if b.is_nan() { BINS - 1 } else { b.clamp(0.0, (BINS - 1) as f64) as usize };
        self.bins[b] += 1;
    }

    /// Adds every count of `other`.
    pub fn merge(&mut self, other: &Histogram) {
        self.zeros += other.zeros;
        self.count += other.count;
        self.max = self.max.max(other.max);
        for (a, b) in self.bins.iter_mut().zip(&other.bins) {
            *a += b;
        }
    }

    /// How many numbers were added.
    pub fn count(&self) -> u64 {
        self.count
    }

    /// The largest number added (0 when empty).
    pub fn max(&self) -> f64 {
        self.max
    }

    /// How many of the numbers added were ≤ 0.
    pub fn zeros(&self) -> u64 {
        self.zeros
    }

    /// The non-empty bins as (bin, count): with [`zeros`](Self::zeros) and
    /// [`max`](Self::max) the whole state, which a shard's report stores so that the merged
    /// histogram is exactly that of one run ([`Histogram::from_parts`]).
    pub fn occupied(&self) -> impl Iterator<Item = (usize, u64)> + '_ {
        self.bins.iter().enumerate().filter(|(_, n)| **n > 0).map(|(b, n)| (b, *n))
    }

    /// The histogram of [`zeros`](Self::zeros), [`occupied`](Self::occupied) bins and
    /// [`max`](Self::max); `None` for a bin beyond the last or a NaN maximum.
    pub fn from_parts(zeros: u64, occupied: &[(usize, u64)], max: f64) -> Option<Histogram> {
        let mut h = Histogram { zeros, count: zeros, max, ..Histogram::default() };
        if max.is_nan() {
            return None;
        }
        for &(b, n) in occupied {
            *h.bins.get_mut(b)? += n;
            h.count += n;
        }
        Some(h)
    }

    /// The q-quantile (0 < q ≤ 1) to the bin's resolution: the upper edge of the bin that
    /// holds it (never above the maximum); 0 when empty.
    pub fn quantile(&self, q: f64) -> f64 {
        if self.count == 0 {
            return 0.0;
        }
        let target = ((q * self.count as f64).ceil() as u64).clamp(1, self.count);
        let mut seen = self.zeros;
        if seen >= target {
            return 0.0;
        }
        for (b, &n) in self.bins.iter().enumerate() {
            seen += n;
            if seen >= target {
                let edge = 10f64.powf(LOW_DECADE + (b + 1) as f64 / PER_DECADE);
                return edge.min(self.max);
            }
        }
        self.max
    }
}

/// One Riemann problem as a command line can state it: γ and the states, in `f64` values
/// that round to the problem's values in the precision named.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Problem {
    /// γ.
    pub gamma: f64,
    /// The left state (ρ, u, p).
    pub left: [f64; 3],
    /// The right state (ρ, u, p).
    pub right: [f64; 3],
}

impl Problem {
    /// The `gdisph riemann` command line that solves this problem with `solver` in
    /// `precision` (`"f32"` or `"f64"`); numbers print round-trip exact.
    pub fn command(&self, solver: &str, precision: &str) -> String {
        let triple = |v: [f64; 3]| format!("{:?},{:?},{:?}", v[0], v[1], v[2]);
        let mut s = format!(
            "gdisph riemann --solver {solver} --gamma {:?} --left {} --right {}",
            self.gamma,
            triple(self.left),
            triple(self.right)
        );
        if precision != "f64" {
            let _ = write!(s, " --precision {precision}");
        }
        s
    }
}

/// A broken law found in one case.
#[derive(Clone, Debug, PartialEq)]
pub struct Failure {
    /// The case's index.
    pub case: u64,
    /// The case's distribution.
    pub family: Family,
    /// `"f32"` or `"f64"`.
    pub precision: &'static str,
    /// What broke.
    pub violation: Violation,
    /// The problem whose answer broke it (the case, or its quantised form for a Galilean
    /// check).
    pub problem: Problem,
    /// The problem it was compared with, for the laws that compare two answers (mirror,
    /// Galilean, scaling, consistency, f32 against f64).
    pub partner: Option<Problem>,
    /// The precision of the partner's answer, when it differs (`"f64"` for the f32-vs-f64 law).
    pub partner_precision: Option<&'static str>,
    /// The panic message or the error, when there is one.
    pub message: Option<String>,
    /// Whether the shrinker simplified the problem.
    pub shrunk: bool,
}

impl Failure {
    /// One line describing the failure (without the command lines).
    pub fn describe(&self, solver: &str) -> String {
        let mut s =
            format!("{solver} {} case {} ({}): {}", self.precision, self.case, self.family.name(), self.violation);
        if let Some(m) = &self.message {
            let _ = write!(s, ": {m}");
        }
        s
    }
}

/// How many failures of each law a tally keeps (the lowest case indices).
pub const KEEP_PER_LAW: usize = 3;

/// The counts of one solver in one precision.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tally {
    /// Cases solved (the problems representable in the precision).
    pub cases: u64,
    /// Cases in which at least one law broke.
    pub failures: u64,
    /// Cases with a non-finite number in the answer.
    pub non_finite: u64,
    /// Cases in which the solver returned a documented overflow (the answer, or the
    /// estimate of an approximate solver, leaves the float range): not a failure.
    pub overflow: u64,
    /// Cases not representable in the precision (a value or a sound speed over- or
    /// underflows when rounded): skipped.
    pub unrepresentable: u64,
    /// Cases (counted in `cases`) that the solver answered with
    /// `RiemannError::NotRepresentable`: valid in the precision, but outside the domain its
    /// arithmetic can solve even in the problem's own units. Not a failure.
    pub not_representable: u64,
    /// `not_representable` by the case's family ([`Family::index`]).
    pub not_representable_by_family: [u64; FAMILIES.len()],
    /// Cases whose f32-vs-f64 comparison was too ill-conditioned to say anything at 1 %.
    pub ill_conditioned: u64,
    /// Cases whose Galilean check was skipped because the shifted frame cannot resolve a
    /// sound speed (ε·V > c_K/16, V the velocity scale of the shifted problem).
    pub unresolved: u64,
    /// Broken laws by [`Law::index`].
    pub by_law: [u64; Law::ALL.len()],
    /// Relative error of p* against the exact solver (for the exact solver itself, the
    /// Newton estimate |f(p*)|/(p* f′(p*)) of its distance to the root).
    pub err_p: Histogram,
    /// Error of u* against the exact solver, relative to c_L + c_R + |u_R − u_L|.
    pub err_u: Histogram,
    /// The failures kept: at most [`KEEP_PER_LAW`] per law, those of the lowest case
    /// indices, in case order.
    pub kept: Vec<Failure>,
}

impl Tally {
    /// Adds `other`'s counts and keeps the failures with the lowest indices.
    pub fn merge(&mut self, other: Tally) {
        self.cases += other.cases;
        self.failures += other.failures;
        self.non_finite += other.non_finite;
        self.overflow += other.overflow;
        self.unrepresentable += other.unrepresentable;
        self.not_representable += other.not_representable;
        for (a, b) in self.not_representable_by_family.iter_mut().zip(other.not_representable_by_family) {
            *a += b;
        }
        self.ill_conditioned += other.ill_conditioned;
        self.unresolved += other.unresolved;
        for (a, b) in self.by_law.iter_mut().zip(other.by_law) {
            *a += b;
        }
        self.err_p.merge(&other.err_p);
        self.err_u.merge(&other.err_u);
        self.kept.extend(other.kept);
        self.prune();
    }

    /// Records a failure (keeping only the first few per law).
    pub fn keep(&mut self, f: Failure) {
        let law = f.violation.law;
        let n = self.kept.iter().filter(|k| k.violation.law == law).count();
        if n < KEEP_PER_LAW {
            self.kept.push(f);
        } else if let Some(worst) =
            self.kept.iter_mut().filter(|k| k.violation.law == law).max_by_key(|k| k.case).filter(|w| w.case > f.case)
        {
            *worst = f;
        }
    }

    /// Sorts the kept failures by case (then law) and drops those beyond [`KEEP_PER_LAW`]
    /// per law.
    fn prune(&mut self) {
        self.kept.sort_by_key(|f| (f.case, f.violation.law));
        let mut per_law = [0usize; Law::ALL.len()];
        self.kept.retain(|f| {
            let n = &mut per_law[f.violation.law.index()];
            *n += 1;
            *n <= KEEP_PER_LAW
        });
    }

    /// Sorts the kept failures (for a deterministic report).
    pub fn finish(&mut self) {
        self.prune();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn histogram_quantiles_are_within_a_bin() {
        let mut h = Histogram::default();
        for k in 1..=1000 {
            h.add(k as f64 * 1e-6);
        }
        h.add(0.0);
        assert_eq!(h.count(), 1001);
        assert_eq!(h.max(), 1e-3);
        let p50 = h.quantile(0.5);
        assert!((p50 / 5e-4 - 1.0).abs() < 0.13, "{p50}");
        assert_eq!(h.quantile(1.0), 1e-3);
        let mut g = Histogram::default();
        g.add(2.0);
        h.merge(&g);
        assert_eq!((h.count(), h.max()), (1002, 2.0));
        assert_eq!(Histogram::default().quantile(0.99), 0.0);
    }

    #[test]
    fn commands_print_round_trip_numbers() {
        let p = Problem { gamma: 1.4, left: [1.0, -0.0, 1e-10], right: [0.125, 0.1, 0.1] };
        assert_eq!(
            p.command("hllc", "f32"),
            "gdisph riemann --solver hllc --gamma 1.4 --left 1.0,-0.0,1e-10 --right 0.125,0.1,0.1 --precision f32"
        );
        assert!(!p.command("exact", "f64").contains("--precision"));
    }
}

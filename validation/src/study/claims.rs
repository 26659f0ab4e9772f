//! Yuasa & Mori (2023)'s observations (docs/equations.md §5, the last column) as checks on a study's
//! entries, so that a study says plainly where our runs agree with the paper and where they do not.
//!
//! Each claim is a comparison between schemes on one figure (lower is better), or a bound on
//! one scheme's figure; a claim whose schemes are not all in the study is reported untested.
//! The bounds are stated with the claim:
//!
//! - "matches the post-shock density": within [`DENSITY_MATCH`] of ρ*;
//! - "follows the Sedov–Taylor solution": the shock radius within [`SHOCK_RADIUS_MATCH`];
//! - "the rolls grow": max_t M(t)/M(0) above [`ROLL_GROWTH`].

use super::Entry;
use super::figures::Figure;
use crate::checker::Quantity;

/// |mean post-shock ρ − ρ*|/ρ* below which a scheme "matches the post-shock density": 5 %, a
/// plateau offset well below the strong shock's compression (≈ 6) yet above the scatter of a
/// resolved plateau.
pub const DENSITY_MATCH: f64 = 0.05;
/// |r_numerical − r_s|/r_s below which a blast "follows the Sedov–Taylor solution": 5 %, about
/// one smoothing length at the resolutions the studies use.
pub const SHOCK_RADIUS_MATCH: f64 = 0.05;
/// max_t M(t)/M(0) above which "the rolls grow": a factor 3 is far beyond noise in the projection
/// of a 1 % seed perturbation, and reached well before saturation.
pub const ROLL_GROWTH: f64 = 3.0;

/// A claim's outcome.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Our runs agree with Yuasa & Mori (2023).
    Holds,
    /// Our runs disagree with Yuasa & Mori (2023).
    Fails,
    /// A scheme the claim needs is not in the study, or a figure could not be measured.
    Untested,
}

impl Verdict {
    /// `holds`, `does not hold` or `untested`.
    pub fn name(self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::Fails => "does not hold",
            Verdict::Untested => "untested",
        }
    }
}

/// One of Yuasa & Mori (2023)'s observations, checked.
#[derive(Clone, Debug, PartialEq)]
pub struct Claim {
    /// The observation, as Yuasa & Mori (2023) make it.
    pub statement: &'static str,
    /// What it was checked as.
    pub test: String,
    /// The outcome.
    pub verdict: Verdict,
    /// The numbers it rests on.
    pub evidence: String,
}

/// A figure of an entry, lower is better.
type Metric = fn(&Entry) -> Option<f64>;

fn l1(q: Quantity) -> impl Fn(&Entry) -> Option<f64> {
    move |e| e.outcome.report.field(q).map(|f| f.norms.l1)
}

fn ringing(e: &Entry) -> Option<f64> {
    match e.figure {
        Figure::ShockTube(p) => p.map(|p| p.rms_velocity_deviation),
        _ => None,
    }
}

fn density_offset(e: &Entry) -> Option<f64> {
    match e.figure {
        Figure::ShockTube(p) => p.map(|p| p.density_error.abs()),
        _ => None,
    }
}

fn radius_error(e: &Entry) -> Option<f64> {
    match e.figure {
        Figure::Sedov(r) => r.map(f64::abs),
        _ => None,
    }
}

fn pressure_deviation(e: &Entry) -> Option<f64> {
    match e.figure {
        Figure::PressureEquilibrium(d) => Some(d),
        _ => None,
    }
}

fn noise(e: &Entry) -> Option<f64> {
    match e.figure {
        Figure::KelvinHelmholtz(m) => Some(m.velocity_noise),
        _ => None,
    }
}

fn growth(e: &Entry) -> Option<f64> {
    match e.figure {
        Figure::KelvinHelmholtz(m) => Some(m.growth_factor),
        _ => None,
    }
}

fn value(entries: &[Entry], label: &str, metric: &dyn Fn(&Entry) -> Option<f64>) -> Option<f64> {
    entries.iter().find(|e| e.label == label).and_then(metric)
}

/// "each of `better` has a lower `what` than `than`".
fn lower(
    entries: &[Entry],
    statement: &'static str,
    what: &str,
    metric: &dyn Fn(&Entry) -> Option<f64>,
    better: &[&str],
    than: &str,
) -> Claim {
    let test = format!("{what}: {} < {than}", better.join(", "));
    let reference = value(entries, than, metric);
    let values: Vec<(&str, Option<f64>)> = better.iter().map(|&b| (b, value(entries, b, metric))).collect();
    let mut evidence: Vec<String> = values.iter().map(|(b, v)| format!("{b} {}", show(*v))).collect();
    evidence.push(format!("{than} {}", show(reference)));
    let verdict =
        match reference {
            Some(r) if values.iter().all(|(_, v)| v.is_some()) => {
                if values.iter().all(|(_, v)| v.is_some_and(|v| v < r)) { Verdict::Holds } else { Verdict::Fails }
            }
            _ => Verdict::Untested,
        };
    Claim { statement, test, verdict, evidence: evidence.join(", ") }
}

/// "`who`'s `what` is below (or, with `above`, above) `bound`".
fn bounded(
    entries: &[Entry],
    statement: &'static str,
    what: &str,
    metric: Metric,
    who: &str,
    bound: f64,
    above: bool,
) -> Claim {
    let v = value(entries, who, &metric);
    let test = format!("{what} of {who} {} {bound}", if above { ">" } else { "<" });
    let verdict = match v {
        Some(v) if (above && v > bound) || (!above && v < bound) => Verdict::Holds,
        Some(_) => Verdict::Fails,
        None => Verdict::Untested,
    };
    Claim { statement, test, verdict, evidence: format!("{who} {}", show(v)) }
}

fn show(v: Option<f64>) -> String {
    v.map_or("-".into(), |v| format!("{v:.3e}"))
}

/// Yuasa & Mori (2023)'s claims about `problem` (a label: `sod`, `strong-shock`, `pressure-equilibrium`,
/// `sedov`, `kelvin-helmholtz`; others have none), checked on `entries`. Entry labels are the
/// scheme names of `gdisph study` (`ssph`, `disph`, `gsph`, `gdisph`, `gdisph-balsara`,
/// `gdisph-beta`, …).
pub fn claims(problem: &str, entries: &[Entry]) -> Vec<Claim> {
    let ring = "post-shock RMS |v − u*|/Δu";
    match problem {
        "sod" => vec![lower(
            entries,
            "GDISPH and GSPH: no post-shock velocity ringing without any parameter",
            ring,
            &ringing,
            &["gdisph", "gsph"],
            "ssph-noav",
        )],
        "strong-shock" => vec![
            lower(entries, "SSPH needs AV and still oscillates", ring, &ringing, &["gdisph"], "ssph"),
            bounded(
                entries,
                "GDISPH matches the post-shock density with no parameter",
                "|mean post-shock ρ − ρ*|/ρ*",
                density_offset,
                "gdisph",
                DENSITY_MATCH,
                false,
            ),
        ],
        "pressure-equilibrium" => vec![
            lower(
                entries,
                "DISPH and GDISPH keep P constant (SSPH develops a surface-tension gap)",
                "rms (p − P0)/P0",
                &pressure_deviation,
                &["disph", "gdisph"],
                "ssph",
            ),
            lower(
                entries,
                "DISPH and GDISPH keep the square intact",
                "L1 of ρ",
                &l1(Quantity::Rho),
                &["disph", "gdisph"],
                "ssph",
            ),
        ],
        "sedov" => vec![
            lower(
                entries,
                "Riemann-solver schemes suppress post-shock velocity oscillation",
                "L1 of |v|",
                &l1(Quantity::V),
                &["gsph", "gdisph"],
                "ssph",
            ),
            bounded(
                entries,
                "GDISPH follows the Sedov–Taylor solution",
                "|shock-radius error|",
                radius_error,
                "gdisph",
                SHOCK_RADIUS_MATCH,
                false,
            ),
        ],
        "kelvin-helmholtz" => vec![
            bounded(
                entries,
                "The rolls grow (GDISPH with the Balsara switch)",
                "max M(t)/M(0)",
                growth,
                "gdisph-balsara",
                ROLL_GROWTH,
                true,
            ),
            lower(
                entries,
                "With the Balsara switch GDISPH shows small-scale noise; the β switch tames it",
                "velocity noise",
                &noise,
                &["gdisph-beta"],
                "gdisph-balsara",
            ),
        ],
        _ => Vec::new(),
    }
}

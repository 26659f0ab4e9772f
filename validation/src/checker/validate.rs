//! `validate`: a snapshot against its problem's exact solution.

use super::reference::{EquilibriumReference, ExactState, SedovReference, ShockTubeReference};
use super::shock_radius::{ShockEstimate, estimate_shock_radius};
use super::thresholds::{Thresholds, default_fractions, problem_label};
use super::{CheckError, Quantity, SEDOV_U_MIN_LAMBDA};
use crate::analysis::kelvin_helmholtz::{ModeAmplitude, ParticleWeights};
use crate::analysis::norms::{ErrorNorms, equilibrium_norms, error_norms_from_pairs};
use gdisph_driver::problems::{
    KelvinHelmholtz, KelvinHelmholtzVariant, PressureEquilibrium, Problem, Sedov, ShockTube,
};
use gdisph_snapshot::{Field, Snapshot};

/// What to check beyond the problem itself.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Options {
    /// The compared range: x ∈ [a, b] for a shock tube (default the tube's validation region
    /// [x0 − ½, x0 + ½]), radius r ∈ [a, b] for Sedov (default every particle); ignored by the
    /// 2D problems, which compare every particle.
    pub region: Option<(f64, f64)>,
    /// Absolute L1 thresholds replacing the defaults field by field.
    pub max_l1: Thresholds,
}

/// The errors of one quantity.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FieldReport {
    /// The quantity.
    pub quantity: Quantity,
    /// L1, L∞ and their normalised forms (by max |f_exact| over the compared particles).
    pub norms: ErrorNorms,
    /// The absolute L1 threshold, if this quantity is checked.
    pub threshold: Option<f64>,
    /// L1 ≤ threshold (true when unchecked).
    pub pass: bool,
}

/// The problem-specific results.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Extras {
    /// A shock tube.
    ShockTube {
        /// The compared range of x.
        region: (f64, f64),
    },
    /// The Sedov–Taylor blast.
    Sedov {
        /// The compared range of r.
        region: (f64, f64),
        /// The exact r_s(t).
        shock_radius_exact: f64,
        /// The particles' shock radius ([`estimate_shock_radius`], the best-fitting similarity
        /// profile), if one was found.
        estimate: Option<ShockEstimate>,
        /// (r_numerical − r_s)/r_s.
        shock_radius_error: Option<f64>,
        /// The smallest radius at which u is compared, [`SEDOV_U_MIN_LAMBDA`] r_s.
        u_min_radius: f64,
    },
    /// The pressure equilibrium.
    PressureEquilibrium {
        /// max |p_i − P0|/P0.
        max_pressure_deviation: f64,
        /// (1/N) Σ |p_i − P0|/P0.
        l1_pressure_deviation: f64,
        /// [(1/N) Σ ((p_i − P0)/P0)²]^½.
        rms_pressure_deviation: f64,
        /// max |v_i|.
        max_speed: f64,
    },
    /// Kelvin–Helmholtz.
    KelvinHelmholtz {
        /// McNally et al. (2012)'s mode amplitude M of v_y (their eqs. 10–13) for the set-up's
        /// wavelength.
        mode_amplitude: f64,
        /// The wavelength λ it projects on.
        wavelength: f64,
        /// The initial perturbation amplitude A.
        initial_amplitude: f64,
        /// τ_KH of the set-up.
        growth_time: f64,
    },
}

/// The result of [`validate`].
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// The problem checked against.
    pub problem: Problem,
    /// Its label (`sod`, `strong-shock`, `riemann`, `sedov`, …; [`problem_label`]).
    pub label: &'static str,
    /// The snapshot's time.
    pub time: f64,
    /// Particles in the snapshot.
    pub n_particles: usize,
    /// Particles compared (in the region).
    pub n_compared: usize,
    /// What "v" is: `v_x` (shock tubes) or `|v|`.
    pub velocity: &'static str,
    /// The median kernel support radius H = γ_K h of the compared particles, the resolution
    /// scale the errors come from ([`support_radius`]); `None` without smoothing lengths.
    pub support_radius: Option<f64>,
    /// One entry per compared quantity, in the order ρ, v, p, u (empty for Kelvin–Helmholtz).
    pub fields: Vec<FieldReport>,
    /// Problem-specific results.
    pub extras: Extras,
    /// Every checked L1 is within its threshold.
    pub pass: bool,
}

impl Report {
    /// The entry of `q`, if it was compared.
    pub fn field(&self, q: Quantity) -> Option<&FieldReport> {
        self.fields.iter().find(|f| f.quantity == q)
    }
}

/// Compares `snapshot` with the exact solution of `problem` at the snapshot's time.
///
/// For each quantity f ∈ {ρ, v, p, u}: L1 = (1/N) Σ_i |f_i − f_exact(x_i)| over the N compared
/// particles, and L1 / max_i |f_exact(x_i)| ([`crate::analysis::norms`]). Which particles and
/// which v: see [`super`]. The pressure is the snapshot's `Pressures`, or (γ − 1) ρ u when the
/// file has none (SWIFT initial conditions). Every checked L1 is compared with its threshold:
/// `options.max_l1` where given, else the problem's default ([`super::thresholds`]).
///
/// Errors: a field the comparison needs is absent from the file; the snapshot's dimension does
/// not fit the problem (the 2D problems); a Sedov snapshot at t ≤ 0; no particle in the region;
/// invalid problem parameters; thresholds given for Kelvin–Helmholtz.
pub fn validate(snapshot: &Snapshot, problem: &Problem, options: &Options) -> Result<Report, CheckError> {
    snapshot.validate()?;
    if snapshot.is_empty() {
        return Err(CheckError::Mismatch("the snapshot has no particles".into()));
    }
    if let Some((a, b)) = options.region
        && !(a.is_finite() && b.is_finite() && a < b)
    {
        return Err(CheckError::Mismatch(format!("the region [{a}, {b}] is not a finite interval with min < max")));
    }
    let (fields, extras, n_compared, velocity) = match problem {
        Problem::ShockTube(t) => shock_tube(snapshot, t, options)?,
        Problem::Sedov(s) => sedov(snapshot, s, options)?,
        Problem::PressureEquilibrium(p) => pressure_equilibrium(snapshot, p, options)?,
        Problem::KelvinHelmholtz(k) => kelvin_helmholtz(snapshot, k, options)?,
    };
    let pass = fields.iter().all(|f| f.pass);
    let support_radius = support_radius(snapshot);
    Ok(Report {
        problem: *problem,
        label: problem_label(problem),
        time: snapshot.time,
        n_particles: snapshot.len(),
        n_compared,
        velocity,
        support_radius,
        fields,
        extras,
        pass,
    })
}

/// The median kernel support radius H = γ_K h over the snapshot's particles, in the file's own
/// convention: γ_K is the file's `HydroScheme/Kernel gamma` (SWIFT: 1.732 for its cubic
/// spline, whose h is the kernel's standard deviation times a constant; ours: 2 or 3), else 2
/// (Monaghan's and Phantom's convention, and ours for every kernel but the Gaussian). `None`
/// when the file has no smoothing lengths. Only the support, not h, is comparable between codes.
pub fn support_radius(snapshot: &Snapshot) -> Option<f64> {
    if snapshot.absent.contains(&Field::SmoothingLengths) {
        return None;
    }
    let mut h: Vec<f64> = snapshot.smoothing_lengths.iter().copied().filter(|h| *h > 0.0).collect();
    if h.is_empty() {
        return None;
    }
    let mid = h.len() / 2;
    let (_, median, _) = h.select_nth_unstable_by(mid, f64::total_cmp);
    Some(snapshot.kernel_gamma.unwrap_or(2.0) * *median)
}

type Parts = (Vec<FieldReport>, Extras, usize, &'static str);

/// An error unless `field` was in the file.
fn require(snapshot: &Snapshot, field: Field, needed_for: &'static str) -> Result<(), CheckError> {
    if snapshot.absent.contains(&field) {
        return Err(CheckError::MissingDataset { dataset: format!("PartType0/{}", field.hdf5_name()), needed_for });
    }
    Ok(())
}

/// The snapshot's pressures, or (γ − 1) ρ u.
fn pressures(snapshot: &Snapshot, gamma: f64) -> Vec<f64> {
    match &snapshot.pressures {
        Some(p) => p.clone(),
        None => {
            snapshot.densities.iter().zip(&snapshot.internal_energies).map(|(r, u)| (gamma - 1.0) * r * u).collect()
        }
    }
}

/// The lower corner of the box along axis k (0, 1, 2): our snapshots' metadata `box_lo_x/y/z`,
/// else 0 (SWIFT's and GADGET's boxes start at the origin).
pub fn box_lo(snapshot: &Snapshot, k: usize) -> f64 {
    snapshot.metadata.get(["box_lo_x", "box_lo_y", "box_lo_z"][k]).and_then(|v| v.as_f64()).unwrap_or(0.0)
}

/// x wrapped into the periodic box [lo, lo + L) along the first axis, lo = [`box_lo`] and L the
/// box size (unchanged when L is unknown, 0).
pub fn wrapped_x(snapshot: &Snapshot, x: f64) -> f64 {
    let (lo, l) = (box_lo(snapshot, 0), snapshot.box_size[0]);
    if l > 0.0 { lo + (x - lo).rem_euclid(l) } else { x }
}

/// The four field reports of the particles `idx` against `exact` (parallel to `idx`).
fn compare(
    idx: &[usize],
    exact: &[ExactState],
    value: impl Fn(Quantity, usize) -> f64,
    fractions: &Thresholds,
    scale_override: impl Fn(Quantity) -> Option<f64>,
    options: &Options,
) -> Result<Vec<FieldReport>, CheckError> {
    Quantity::ALL
        .iter()
        .map(|&q| {
            let pairs = idx.iter().zip(exact).map(|(&i, e)| (value(q, i), q.of(e)));
            let norms = error_norms_from_pairs(pairs)?;
            Ok(field_report(q, norms, fractions, scale_override(q), options))
        })
        .collect()
}

fn field_report(
    q: Quantity,
    norms: ErrorNorms,
    fractions: &Thresholds,
    scale: Option<f64>,
    options: &Options,
) -> FieldReport {
    let scale = scale.unwrap_or(norms.max_exact);
    let threshold = options.max_l1.get(q).or(fractions.get(q).map(|f| f * scale));
    let pass = threshold.is_none_or(|t| norms.l1 <= t);
    FieldReport { quantity: q, norms, threshold, pass }
}

fn shock_tube(snapshot: &Snapshot, tube: &ShockTube, options: &Options) -> Result<Parts, CheckError> {
    for f in [Field::Velocities, Field::Densities, Field::InternalEnergies] {
        require(snapshot, f, "the shock-tube comparison")?;
    }
    let reference = ShockTubeReference::new(tube)?;
    let (a, b) = options.region.unwrap_or(tube.validation_region());
    let xs: Vec<f64> = snapshot.positions.iter().map(|r| wrapped_x(snapshot, r[0])).collect();
    let idx: Vec<usize> = (0..snapshot.len()).filter(|&i| (a..=b).contains(&xs[i])).collect();
    if idx.is_empty() {
        return Err(CheckError::Mismatch(format!("no particle in the region {a} <= x <= {b}")));
    }
    let t = snapshot.time;
    let exact: Vec<ExactState> = idx.iter().map(|&i| reference.state(xs[i], t)).collect();
    let p = pressures(snapshot, tube.gamma);
    let value = |q: Quantity, i: usize| match q {
        Quantity::Rho => snapshot.densities[i],
        Quantity::V => snapshot.velocities[i][0],
        Quantity::P => p[i],
        Quantity::U => snapshot.internal_energies[i],
    };
    let fractions = default_fractions(&Problem::ShockTube(*tube));
    let fields = compare(&idx, &exact, value, &fractions, |_| None, options)?;
    Ok((fields, Extras::ShockTube { region: (a, b) }, idx.len(), "v_x"))
}

fn sedov(snapshot: &Snapshot, problem: &Sedov, options: &Options) -> Result<Parts, CheckError> {
    for f in [Field::Velocities, Field::Densities, Field::InternalEnergies] {
        require(snapshot, f, "the Sedov comparison")?;
    }
    let t = snapshot.time;
    if !(t > 0.0) {
        return Err(CheckError::Mismatch(format!("Header/Time = {t}: the Sedov-Taylor solution needs t > 0")));
    }
    let dim = snapshot.dimension;
    let reference = SedovReference::new(problem, dim)?;
    let rs = reference.shock_radius(t)?;
    let radii: Vec<f64> = snapshot.positions.iter().map(|x| reference.radius(x, &snapshot.box_size)).collect();
    let (a, b) = options.region.unwrap_or((0.0, f64::INFINITY));
    let idx: Vec<usize> = (0..snapshot.len()).filter(|&i| (a..=b).contains(&radii[i])).collect();
    let u_min_radius = SEDOV_U_MIN_LAMBDA * rs;
    let u_idx: Vec<usize> = idx.iter().copied().filter(|&i| radii[i] >= u_min_radius).collect();
    if idx.is_empty() || u_idx.is_empty() {
        return Err(CheckError::Mismatch(format!(
            "no particle in the region {a} <= r <= {b}{}",
            if idx.is_empty() { String::new() } else { format!(" beyond r = {u_min_radius} (where u is compared)") }
        )));
    }
    let exact: Vec<ExactState> = idx.iter().map(|&i| reference.state(radii[i], t)).collect::<Result<_, _>>()?;
    let p = pressures(snapshot, problem.gamma);
    let value = |q: Quantity, i: usize| speed_value(snapshot, &p, q, i);
    let fractions = default_fractions(&Problem::Sedov(*problem));
    let mut fields = compare(&idx, &exact, value, &fractions, |_| None, options)?;
    // u only outside the core, where the exact u → ∞.
    let u_exact: Vec<f64> =
        u_idx.iter().map(|&i| reference.state(radii[i], t).map(|s| s.u)).collect::<Result<_, _>>()?;
    let u_norms =
        error_norms_from_pairs(u_idx.iter().zip(&u_exact).map(|(&i, &e)| (snapshot.internal_energies[i], e)))?;
    fields[3] = field_report(Quantity::U, u_norms, &fractions, None, options);

    let density = similarity_density(&reference, t)?;
    let estimate = estimate_shock_radius(&radii, &snapshot.densities, rs, |r, big_r| {
        if r > big_r { problem.rho0 } else { density(r / big_r) }
    });
    let shock_radius_error = estimate.map(|e| (e.radius - rs) / rs);
    let extras = Extras::Sedov { region: (a, b), shock_radius_exact: rs, estimate, shock_radius_error, u_min_radius };
    Ok((fields, extras, idx.len(), "|v|"))
}

/// ρ2 g(λ) on λ ∈ [0, 1], tabulated on 2048 intervals from the exact solution and linearly
/// interpolated (for the shock-radius fit, which evaluates it N × a few hundred times).
fn similarity_density(reference: &SedovReference, t: f64) -> Result<impl Fn(f64) -> f64, CheckError> {
    const INTERVALS: usize = 2048;
    let rho2 = reference.exact().post_shock(t)?.rho;
    let table: Vec<f64> = (0..=INTERVALS)
        .map(|k| reference.exact().similarity(k as f64 / INTERVALS as f64).map(|s| rho2 * s.g))
        .collect::<Result<_, _>>()?;
    Ok(move |lambda: f64| {
        let x = lambda.clamp(0.0, 1.0) * INTERVALS as f64;
        let k = (x.floor() as usize).min(INTERVALS - 1);
        let f = x - k as f64;
        table[k] + f * (table[k + 1] - table[k])
    })
}

fn pressure_equilibrium(
    snapshot: &Snapshot,
    problem: &PressureEquilibrium,
    options: &Options,
) -> Result<Parts, CheckError> {
    if snapshot.dimension != 2 {
        return Err(CheckError::Mismatch(format!(
            "Header/Dimension = {}: the pressure equilibrium is a 2D problem",
            snapshot.dimension
        )));
    }
    for f in [Field::Velocities, Field::Densities, Field::InternalEnergies] {
        require(snapshot, f, "the pressure-equilibrium comparison")?;
    }
    let reference = EquilibriumReference::new(problem)?;
    let idx: Vec<usize> = (0..snapshot.len()).collect();
    let exact: Vec<ExactState> = snapshot.positions.iter().map(|x| reference.state(x)).collect();
    let p = pressures(snapshot, problem.gamma);
    let value = |q: Quantity, i: usize| speed_value(snapshot, &p, q, i);
    let fractions = default_fractions(&Problem::PressureEquilibrium(*problem));
    let c_max = reference.max_sound_speed();
    let fields = compare(&idx, &exact, value, &fractions, |q| (q == Quantity::V).then_some(c_max), options)?;
    let v2: Vec<[f64; 2]> = snapshot.velocities.iter().map(|v| [v[0], v[1]]).collect();
    let eq = equilibrium_norms(&v2, &p, problem.p0)?;
    let extras = Extras::PressureEquilibrium {
        max_pressure_deviation: eq.max_pressure_deviation,
        l1_pressure_deviation: eq.l1_pressure_deviation,
        rms_pressure_deviation: eq.rms_pressure_deviation,
        max_speed: eq.max_speed,
    };
    Ok((fields, extras, idx.len(), "|v|"))
}

fn kelvin_helmholtz(snapshot: &Snapshot, problem: &KelvinHelmholtz, options: &Options) -> Result<Parts, CheckError> {
    if !options.max_l1.is_empty() {
        return Err(CheckError::Threshold(
            "Kelvin-Helmholtz has no exact solution to take L1 errors against: no thresholds apply".into(),
        ));
    }
    if snapshot.dimension != 2 {
        return Err(CheckError::Mismatch(format!(
            "Header/Dimension = {}: Kelvin-Helmholtz is a 2D problem",
            snapshot.dimension
        )));
    }
    for f in [Field::Velocities, Field::Densities, Field::Masses] {
        require(snapshot, f, "the Kelvin-Helmholtz mode amplitude (v_y and volumes m/rho)")?;
    }
    let mode = match problem.variant {
        KelvinHelmholtzVariant::Seed => ModeAmplitude::seed(),
        KelvinHelmholtzVariant::McNally => ModeAmplitude::mcnally(),
    };
    let positions: Vec<[f64; 2]> = snapshot.positions.iter().map(|x| [x[0], x[1]]).collect();
    let vy: Vec<f64> = snapshot.velocities.iter().map(|v| v[1]).collect();
    let m = mode.project(
        &positions,
        &vy,
        ParticleWeights::MassesDensities { masses: &snapshot.masses, densities: &snapshot.densities },
    )?;
    let extras = Extras::KelvinHelmholtz {
        mode_amplitude: m.amplitude,
        wavelength: mode.wavelength(),
        initial_amplitude: problem.amplitude,
        growth_time: problem.growth_time(),
    };
    Ok((Vec::new(), extras, snapshot.len(), "|v|"))
}

/// Particle i's value of q, with the speed |v| as v (Sedov, the pressure equilibrium) and the
/// pressures `p`.
fn speed_value(snapshot: &Snapshot, p: &[f64], q: Quantity, i: usize) -> f64 {
    match q {
        Quantity::Rho => snapshot.densities[i],
        Quantity::V => snapshot.velocities[i].iter().map(|c| c * c).sum::<f64>().sqrt(),
        Quantity::P => p[i],
        Quantity::U => snapshot.internal_energies[i],
    }
}

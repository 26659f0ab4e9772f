//! The figure of merit of a run beside its L1 errors: what Yuasa & Mori (2023)'s comparisons look at
//! (docs/equations.md §5).
//!
//! | problem | figure |
//! |---|---|
//! | shock tube | post-shock velocity ringing: max and RMS of \|v_x − u*\|/\|u* − u_K\| between the contact and each shock, and the mean post-shock density against ρ*_K |
//! | Sedov | the shock-radius error (r_numerical − r_s)/r_s of the checker |
//! | pressure equilibrium | max \|p − P0\|/P0 of the checker |
//! | Kelvin–Helmholtz | the mode amplitude's growth max_t M(t)/M(0), the fitted growth rate σ τ_KH over t ≤ τ_KH, and the particle noise of the velocity field |

use super::{Outcome, StudyError};
use crate::analysis::kelvin_helmholtz::growth_rate;
use crate::checker::{Extras, ShockTubeReference, wrapped_x};
use gdisph_driver::Domain;
use gdisph_driver::cells::CellGrid;
use gdisph_driver::problems::{KelvinHelmholtz, Problem, ShockTube};
use gdisph_kernel::Vector;
use gdisph_kernel::kernels::{AnyKernel, Kernel, KernelKind};
use gdisph_kernel::riemann::Wave;
use gdisph_snapshot::Snapshot;

/// The velocity ringing behind the shocks of a shock tube.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PostShock {
    /// max_i |v_i − u*| / |u* − u_K| over the post-shock particles (u_K the velocity ahead of
    /// the shock): the ringing amplitude as a fraction of the velocity jump.
    pub max_velocity_deviation: f64,
    /// The same as a root mean square.
    pub rms_velocity_deviation: f64,
    /// (mean ρ_i − ρ*_K)/ρ*_K over the post-shock particles: whether the scheme gets the
    /// shocked density (the worse side when both waves are shocks).
    pub density_error: f64,
    /// Post-shock particles measured.
    pub particles: usize,
}

/// The Kelvin–Helmholtz figures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ModeGrowth {
    /// max_t M(t)/M(0): how far the mode grew before saturating (by t_end = 8 τ_KH the rolls
    /// have saturated and M may fall again).
    pub growth_factor: f64,
    /// σ τ_KH, the fitted exponential rate of M over 0 < t ≤ τ_KH in units of 1/τ_KH (linear
    /// theory for a sharp interface gives 2π); `None` with fewer than two outputs in the window.
    pub growth_rate: Option<f64>,
    /// The particle noise of the velocity field: the mass-weighted RMS of |v_i − ⟨v⟩_i|, with
    /// ⟨v⟩_i the normalised kernel average of the neighbours' velocities (i excluded), over
    /// the shear |v_h − v_l|. Smooth flow, even rolled up, gives little; particle-scale
    /// disorder (Yuasa & Mori (2023)'s "small-scale noise") gives much.
    pub velocity_noise: f64,
}

/// A run's figure of merit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Figure {
    /// A shock tube (`None` when neither wave is a shock, or no particle lies behind one).
    ShockTube(Option<PostShock>),
    /// Sedov: (r_numerical − r_s)/r_s, if the blast's radius was found.
    Sedov(Option<f64>),
    /// Pressure equilibrium: the rms of (p − P0)/P0 (a whole-field figure: the max is one
    /// particle at a corner of the square).
    PressureEquilibrium(f64),
    /// Kelvin–Helmholtz.
    KelvinHelmholtz(ModeGrowth),
}

impl Figure {
    /// The figure's name in tables.
    pub fn name(&self) -> &'static str {
        match self {
            Figure::ShockTube(_) => "post-shock max |v-u*|/Δu",
            Figure::Sedov(_) => "shock-radius error",
            Figure::PressureEquilibrium(_) => "rms (p-P0)/P0",
            Figure::KelvinHelmholtz(_) => "max M(t)/M(0)",
        }
    }

    /// The figure's main number (`None` where it could not be measured).
    pub fn value(&self) -> Option<f64> {
        match *self {
            Figure::ShockTube(p) => p.map(|p| p.max_velocity_deviation),
            Figure::Sedov(e) => e,
            Figure::PressureEquilibrium(d) => Some(d),
            Figure::KelvinHelmholtz(m) => Some(m.growth_factor),
        }
    }
}

/// The figure of merit of `outcome`.
pub fn figure(outcome: &Outcome) -> Result<Figure, StudyError> {
    Ok(match (&outcome.spec.problem, outcome.report.extras) {
        (Problem::ShockTube(tube), _) => Figure::ShockTube(post_shock(&outcome.snapshot, tube)?),
        (Problem::Sedov(_), Extras::Sedov { shock_radius_error, .. }) => Figure::Sedov(shock_radius_error),
        (Problem::PressureEquilibrium(_), Extras::PressureEquilibrium { rms_pressure_deviation, .. }) => {
            Figure::PressureEquilibrium(rms_pressure_deviation)
        }
        (Problem::KelvinHelmholtz(kh), _) => Figure::KelvinHelmholtz(mode_growth(outcome, kh)?),
        (p, e) => return Err(StudyError::Mismatch(format!("the checker's report of {p:?} has extras {e:?}"))),
    })
}

/// The post-shock velocity ringing of a shock tube at the snapshot's time.
///
/// Behind a shock of side K the exact velocity is u* all the way to the contact, so every
/// deviation there is numerical: ringing from the shock (SSPH without enough viscosity), or
/// the contact's pressure blip. The region between the contact x0 + u* t and the shock
/// x0 + S_K t is trimmed at both ends by the median kernel support H = γ_K h of the particles
/// in it (the post-shock particles' own resolution, which on the low-density side of a tube
/// is several times the dense side's), so that the smeared shock and contact themselves are
/// not counted.
pub fn post_shock(snapshot: &Snapshot, tube: &ShockTube) -> Result<Option<PostShock>, StudyError> {
    let reference = ShockTubeReference::new(tube)?;
    let star = *reference.star();
    let t = snapshot.time;
    if !(t > 0.0) {
        return Ok(None);
    }
    let contact = tube.x0 + star.u * t;
    let (mut max, mut sum2, mut count, mut density_error) = (0.0_f64, 0.0, 0usize, 0.0_f64);
    for (wave, speeds, ahead, rho_star) in [
        (star.left_wave, star.left_speeds, tube.left[1], star.rho_left),
        (star.right_wave, star.right_speeds, tube.right[1], star.rho_right),
    ] {
        if wave != Wave::Shock {
            continue;
        }
        let shock = tube.x0 + speeds.head * t;
        let (a, b) = if shock < contact { (shock, contact) } else { (contact, shock) };
        let gamma_k = snapshot.kernel_gamma.unwrap_or(1.0);
        let mut supports: Vec<f64> = (0..snapshot.len())
            .filter(|&i| (a..b).contains(&wrapped_x(snapshot, snapshot.positions[i][0])))
            .map(|i| gamma_k * snapshot.smoothing_lengths[i])
            .collect();
        supports.sort_by(f64::total_cmp);
        let trim = supports.get(supports.len() / 2).copied().unwrap_or(0.0);
        let (a, b) = (a + trim, b - trim);
        let jump = (star.u - ahead).abs();
        let (mut rho_sum, mut n) = (0.0, 0usize);
        for (i, r) in snapshot.positions.iter().enumerate() {
            let x = wrapped_x(snapshot, r[0]);
            if x > a && x < b {
                let d = (snapshot.velocities[i][0] - star.u).abs() / jump;
                max = max.max(d);
                sum2 += d * d;
                rho_sum += snapshot.densities[i];
                n += 1;
            }
        }
        if n > 0 {
            let e = (rho_sum / n as f64 - rho_star) / rho_star;
            if e.abs() >= density_error.abs() {
                density_error = e;
            }
            count += n;
        }
    }
    Ok((count > 0).then(|| PostShock {
        max_velocity_deviation: max,
        rms_velocity_deviation: (sum2 / count as f64).sqrt(),
        density_error,
        particles: count,
    }))
}

fn mode_growth(outcome: &Outcome, kh: &KelvinHelmholtz) -> Result<ModeGrowth, StudyError> {
    let (times, amplitudes): (Vec<f64>, Vec<f64>) =
        outcome.series.iter().filter_map(|s| s.mode_amplitude.map(|m| (s.time, m))).unzip();
    let first = match amplitudes.first() {
        Some(&a) if a > 0.0 => a,
        _ => return Err(StudyError::Mismatch("Kelvin-Helmholtz: no positive initial mode amplitude".into())),
    };
    let peak = amplitudes.iter().fold(first, |m, &a| m.max(a));
    let tau = kh.growth_time();
    let growth_rate = growth_rate(&times, &amplitudes, (0.0, tau * (1.0 + 1e-9))).ok().map(|f| f.rate * tau);
    let shear = (kh.velocity(0.0, 0.5).0 - kh.velocity(0.0, 0.0).0).abs();
    let kernel = outcome.spec.kernel;
    Ok(ModeGrowth {
        growth_factor: peak / first,
        growth_rate,
        velocity_noise: velocity_noise(&outcome.snapshot, kernel) / shear,
    })
}

/// The mass-weighted RMS of |v_i − ⟨v⟩_i| of a 2D snapshot in its periodic box, with
/// ⟨v⟩_i = Σ_{j≠i} V_j v_j W(r_ij, h_i) / Σ_{j≠i} V_j W(r_ij, h_i), V_j = m_j/ρ_j (the Shepard-
/// normalised SPH average; leaving i out makes it a prediction of v_i from its neighbours).
pub fn velocity_noise(snapshot: &Snapshot, kernel: KernelKind) -> f64 {
    let kernel = AnyKernel::from(kernel);
    let pos: Vec<Vector<f64, 2>> = snapshot.positions.iter().map(|x| Vector::new([x[0], x[1]])).collect();
    let lo = Vector::new([crate::checker::box_lo(snapshot, 0), crate::checker::box_lo(snapshot, 1)]);
    let domain = Domain::periodic(lo, Vector::new([snapshot.box_size[0], snapshot.box_size[1]]));
    let support = |h: f64| Kernel::<f64, 2>::support_radius(&kernel, h);
    let reach = snapshot.smoothing_lengths.iter().fold(0.0_f64, |a, &h| a.max(support(h)));
    let (grid, order) = CellGrid::build(&domain, &pos, reach);
    let sorted: Vec<Vector<f64, 2>> = order.iter().map(|&k| pos[k as usize]).collect();
    let (mut num, mut mass) = (0.0, 0.0);
    for (i, &x_i) in pos.iter().enumerate() {
        let h = snapshot.smoothing_lengths[i];
        let (mut w_sum, mut v_sum) = (0.0, [0.0; 2]);
        grid.for_each_within(sorted.as_slice(), x_i, support(h), 0.0, |k, r| {
            let j = order[k] as usize;
            if j != i {
                let w = snapshot.masses[j] / snapshot.densities[j] * Kernel::<f64, 2>::w(&kernel, r.norm(), h);
                w_sum += w;
                v_sum[0] += w * snapshot.velocities[j][0];
                v_sum[1] += w * snapshot.velocities[j][1];
            }
        });
        if w_sum > 0.0 {
            let dx = snapshot.velocities[i][0] - v_sum[0] / w_sum;
            let dy = snapshot.velocities[i][1] - v_sum[1] / w_sum;
            num += snapshot.masses[i] * (dx * dx + dy * dy);
            mass += snapshot.masses[i];
        }
    }
    if mass > 0.0 { (num / mass).sqrt() } else { 0.0 }
}

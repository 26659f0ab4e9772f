//! The reference driver end to end: every scheme runs a short Sod problem and conserves
//! momentum and energy to round-off in both time-stepping modes; results do not depend on the
//! thread count; the pressure-equilibrium square stays at rest with DISPH and GDISPH; f32 runs
//! compute in f32; the defaults (η 1.05 with GDISPH's shared dissipation) keep the strong
//! shock's post-shock shell free of the odd–even mode, and its time bins cost it less than 10 %
//! of the one-step L1.

use gdisph_driver::problems::{PressureEquilibrium, Problem, Sedov, ShockTube};
use gdisph_driver::run::{Frame, Precision, RunSpec, Summary, run};
use gdisph_kernel::kernels::KernelKind;
use gdisph_kernel::schemes::{SchemeKind, SchemeOptions};

fn spec(problem: Problem, scheme: SchemeKind, dim: usize, n: usize, t_end: f64) -> RunSpec {
    RunSpec { t_end, ..RunSpec::new(problem, scheme, dim, n) }
}

fn run_to_end(spec: &RunSpec) -> (Summary, Frame) {
    let mut last = None;
    let summary = run(
        spec,
        |f| {
            last = Some(f);
            Ok(())
        },
        |_| {},
    )
    .unwrap_or_else(|e| panic!("{} with {}: {e}", spec.problem.name(), spec.scheme));
    (summary, last.expect("a final frame"))
}

/// Energy: with one step for all, the kick is a total-energy update, exact to round-off in the
/// sums of a few thousand kicks (1e-12 relative); momentum: each pair's impulses are equal and opposite to round-off
/// (1e-12 of Σ m|v|).
#[test]
fn every_scheme_conserves_energy_and_momentum_in_both_modes() {
    for scheme in SchemeKind::ALL {
        for global in [false, true] {
            let mut s = spec(Problem::ShockTube(ShockTube::sod()), scheme, 1, 100, 0.05);
            s.config.global_dt = global;
            let (summary, frame) = run_to_end(&s);
            // Hierarchical steps: an active particle's pair terms with an inactive neighbour are
            // not applied to the neighbour at that time (it kicks with its own forces later), an
            // error second order in the step (energy ≈ 5e-5 here, momentum ≈ 5e-12).
            let bound = if global { 1e-12 } else { 1e-3 };
            assert!(summary.energy_error.abs() < bound, "{scheme} global={global}: energy {:e}", summary.energy_error);
            assert!(summary.momentum_error < bound, "{scheme} global={global}: momentum {:e}", summary.momentum_error);
            assert!(frame.snapshot.densities.iter().all(|r| r.is_finite() && *r > 0.0));
            assert_eq!(summary.counters.energy_corrections_skipped, 0);
        }
    }
}

/// GDISPH's shared dissipation (docs/equations.md §4.6, §7.8): the pair heating is delivered
/// with the kick's weights, so it conserves what the per-side form does, to the same bounds as
/// `every_scheme_conserves_energy_and_momentum_in_both_modes` (one global step: 1e-15 measured).
#[test]
fn the_shared_dissipation_conserves_energy_and_momentum_in_both_modes() {
    for scheme in [SchemeKind::Gdisph, SchemeKind::GdisphBalsara] {
        for global in [false, true] {
            let mut s = spec(Problem::ShockTube(ShockTube::sod()), scheme, 1, 100, 0.05);
            s.config.global_dt = global;
            s.options.share = 0.8;
            let (summary, frame) = run_to_end(&s);
            let bound = if global { 1e-12 } else { 1e-3 };
            assert!(summary.energy_error.abs() < bound, "{scheme} global={global}: energy {:e}", summary.energy_error);
            assert!(summary.momentum_error < bound, "{scheme} global={global}: momentum {:e}", summary.momentum_error);
            assert!(frame.snapshot.densities.iter().all(|r| r.is_finite() && *r > 0.0));
            // The snapshot says which form ran.
            assert_eq!(frame.snapshot.metadata.get("share").and_then(|v| v.as_f64()), Some(0.8));
        }
    }
}

#[test]
fn the_hierarchical_steps_save_work_and_agree_with_the_global_step() {
    let mut s = spec(Problem::ShockTube(ShockTube::sod()), SchemeKind::Gdisph, 1, 200, 0.1);
    let (hier, a) = run_to_end(&s);
    s.config.global_dt = true;
    let (global, b) = run_to_end(&s);
    assert!(
        hier.counters.pair_evaluations < global.counters.pair_evaluations,
        "{} vs {}",
        hier.counters.pair_evaluations,
        global.counters.pair_evaluations
    );
    // The two integrations differ by the time-step error only: mean |Δρ| well below the
    // L1 error of either against the exact solution (≈ 1e-2 at this resolution).
    let diff: f64 = a.snapshot.densities.iter().zip(&b.snapshot.densities).map(|(x, y)| (x - y).abs()).sum::<f64>()
        / a.snapshot.densities.len() as f64;
    assert!(diff < 2e-3, "mean |Δρ| between time-stepping modes = {diff}");
}

/// Sedov 12³ is there for the events whose pair heatings are delivered by two threads (more
/// than twice `PARALLEL_PAIRS` of them: 1728 particles with about 50 pairs each at the start).
#[test]
fn results_are_bit_identical_for_one_and_two_threads() {
    for (problem, dim, n, t_end) in [
        (Problem::ShockTube(ShockTube::sod()), 1, 100, 0.02),
        (Problem::PressureEquilibrium(PressureEquilibrium::default()), 2, 16, 0.02),
        (Problem::Sedov(Sedov::default()), 3, 12, 0.01),
    ] {
        let mut s = spec(problem, SchemeKind::Gdisph, dim, n, t_end);
        s.threads = Some(1);
        let (_, one) = run_to_end(&s);
        s.threads = Some(2);
        let (_, two) = run_to_end(&s);
        assert_eq!(one, two, "{}", problem.name());
    }
}

/// Intermediate outputs are drifted predictions (docs/equations.md §7.6): they do not touch
/// the particles' steps, so the final state is the same bit for bit whatever their number.
#[test]
fn the_final_state_does_not_depend_on_the_number_of_snapshots() {
    for scheme in [SchemeKind::Ssph, SchemeKind::Gdisph] {
        let mut s = spec(Problem::ShockTube(ShockTube::sod()), scheme, 1, 200, 0.1);
        let (_, one) = run_to_end(&s);
        s.snapshots = 5;
        let (_, five) = run_to_end(&s);
        assert_eq!(one, five, "{scheme}");
    }
}

/// `Densities` is the kernel mass density for every scheme; the scheme's own density (y for
/// SSPH, m q/U for DISPH-type schemes) is carried separately: identical for SSPH, and for
/// GDISPH within the smoothing difference of the two in Sod's smooth regions (a few percent).
#[test]
fn frames_carry_the_mass_density_and_the_schemes_own_density() {
    let (_, ssph) = run_to_end(&spec(Problem::ShockTube(ShockTube::sod()), SchemeKind::Ssph, 1, 100, 0.02));
    assert_eq!(Some(&ssph.snapshot.densities), ssph.snapshot.scheme_densities.as_ref());
    let (_, g) = run_to_end(&spec(Problem::ShockTube(ShockTube::sod()), SchemeKind::Gdisph, 1, 100, 0.02));
    let g = g.snapshot;
    let scheme = g.scheme_densities.as_ref().expect("the scheme's densities");
    assert_ne!(&g.densities, scheme);
    let median = {
        let mut r: Vec<f64> = g.densities.iter().zip(scheme).map(|(a, b)| (a / b - 1.0).abs()).collect();
        r.sort_by(f64::total_cmp);
        r[r.len() / 2]
    };
    assert!(median < 0.02, "median |ρ / ρ_scheme − 1| = {median}");
}

#[test]
fn the_pressure_equilibrium_square_stays_at_rest_with_density_independent_schemes() {
    let problem = Problem::PressureEquilibrium(PressureEquilibrium::default());
    // Mean |v| and mean |p/p0 − 1| over the particles after a few sound-crossing times of a
    // kernel: the corners of the square are a discretisation feature of every scheme, the
    // contact's surface tension is SSPH's alone.
    let measure = |scheme| {
        let (_, f) = run_to_end(&spec(problem, scheme, 2, 24, 0.1));
        let n = f.snapshot.velocities.len() as f64;
        let mean_v = f.snapshot.velocities.iter().map(|v| (v[0] * v[0] + v[1] * v[1]).sqrt()).sum::<f64>() / n;
        let mean_dp = f.snapshot.pressures.iter().flatten().map(|p| (p / 2.5 - 1.0).abs()).sum::<f64>() / n;
        (mean_v, mean_dp)
    };
    let (v_ssph, dp_ssph) = measure(SchemeKind::Ssph);
    for scheme in [SchemeKind::Disph, SchemeKind::Gdisph] {
        let (v, dp) = measure(scheme);
        assert!(v < 0.5 * v_ssph, "{scheme}: mean |v| = {v} vs SSPH {v_ssph}");
        assert!(dp < 0.5 * dp_ssph, "{scheme}: mean |p/p0 − 1| = {dp} vs SSPH {dp_ssph}");
    }
}

#[test]
fn single_precision_runs_compute_in_single_precision() {
    let mut s = spec(Problem::ShockTube(ShockTube::sod()), SchemeKind::Gdisph, 1, 100, 0.05);
    s.config.global_dt = true;
    let (_, f64_frame) = run_to_end(&s);
    s.precision = Precision::F32;
    let (summary, f32_frame) = run_to_end(&s);
    let diff = f32_frame
        .snapshot
        .densities
        .iter()
        .zip(&f64_frame.snapshot.densities)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max);
    // Different (f32 really rounds to 24 bits) but close (well-conditioned 1D flow).
    assert!(diff > 0.0 && diff < 1e-3, "max |ρ_f32 − ρ_f64| = {diff}");
    assert!(f32_frame.snapshot.densities.iter().all(|&r| r == (r as f32) as f64), "f32 densities are f32 values");
    assert!(summary.energy_error.abs() < 1e-5, "f32 energy error {:e}", summary.energy_error);
}

#[test]
fn every_problem_runs_in_every_dimension_it_has() {
    use gdisph_driver::problems::{KelvinHelmholtz, Sedov};
    let cases = [
        (Problem::ShockTube(ShockTube::strong_shock()), 1, 50, 0.002),
        (Problem::ShockTube(ShockTube::sod()), 2, 12, 0.01),
        (Problem::ShockTube(ShockTube::sod()), 3, 8, 0.01),
        (Problem::Sedov(Sedov::default()), 2, 16, 0.002),
        (Problem::Sedov(Sedov::default()), 3, 8, 0.002),
        (Problem::KelvinHelmholtz(KelvinHelmholtz::seed()), 2, 16, 0.01),
        (Problem::KelvinHelmholtz(KelvinHelmholtz::mcnally()), 2, 16, 0.01),
    ];
    for (problem, dim, n, t) in cases {
        for scheme in [SchemeKind::Ssph, SchemeKind::Gdisph] {
            let mut s = spec(problem, scheme, dim, n, t);
            s.kernel = KernelKind::WendlandC2;
            s.config.global_dt = true;
            let (summary, _) = run_to_end(&s);
            // Exact unless a kick had to keep its plain update or hold u at its floor somewhere
            // (a cold particle meeting a strong shock: the pressure ratio 10⁴, the blast in a gas
            // at P0 = 1e-5; see gdisph_driver::kick): then those kicks' second-order residual,
            // below 1e-3 of the total.
            let c = &summary.counters;
            let bound = if c.energy_corrections_skipped + c.cooling_floor_hits == 0 { 1e-10 } else { 1e-3 };
            assert!(
                summary.energy_error.abs() < bound,
                "{} {dim}D {scheme}: {:e} ({:?})",
                problem.name(),
                summary.energy_error,
                summary.counters
            );
        }
    }
}

/// GSPH Case 3-2's energy equation cools the first cold particle beyond the diaphragm faster
/// than its own energy allows (docs/equations.md §7.3); with a cooling time-step criterion its
/// step collapsed to 1e-19 within ten steps. The kick's factor-2 cap holds it instead: the run
/// finishes, the held kicks are counted, and the energy they add stays small (2e-4 of the
/// total here; the strong shock at n = 800 to t = 0.012 ends at 4e-4).
#[test]
fn gsph_case_3_2_runs_the_strong_shock_with_its_cooling_held() {
    let s = spec(Problem::ShockTube(ShockTube::strong_shock()), SchemeKind::GsphCase32, 1, 200, 0.004);
    let (summary, frame) = run_to_end(&s);
    assert!(summary.counters.cooling_floor_hits > 0, "Case 3-2 needs the cap: {:?}", summary.counters);
    assert!(summary.energy_error.abs() < 2e-3, "energy error {:e}", summary.energy_error);
    assert!(frame.snapshot.densities.iter().all(|r| r.is_finite() && *r > 0.0));
}

/// The shell between the strong shock's contact and its shock has a uniform u in the exact
/// solution. Riemann-solver SPH keeps an odd–even mode there when the kernel couples little
/// more than nearest neighbours (docs/results.md, "Defaults", the η row): every other particle
/// is heated to about three times the other's, at uniform pressure, so nothing restores it.
/// `alternation` is the rms of u_k − (u_{k−1} + u_{k+1})/2 over the middle 60 % of the shell,
/// relative to the shell's mean u: the exact profile gives 0, a clean run about 1 %.
struct Shell {
    alternation: f64,
    /// L1(ρ) against the exact solution over |x − x0| < 0.4, as `gdisph validate` takes it.
    l1_rho: f64,
}

fn post_shock_shell(eta: f64, share: f64, global_dt: bool) -> Shell {
    use gdisph_kernel::IdealGas;
    use gdisph_kernel::riemann::{Exact, RiemannSolver, Side, State, Wave, sample};
    let tube = ShockTube::strong_shock();
    let mut s = spec(Problem::ShockTube(tube), SchemeKind::Gdisph, 1, 400, tube.t_end);
    s.config.smoothing.eta = eta;
    s.config.global_dt = global_dt;
    s.options.share = share;
    let (_, frame) = run_to_end(&s);
    let gas = IdealGas::new(tube.gamma).unwrap();
    let [rho_l, v_l, p_l] = tube.left;
    let [rho_r, v_r, p_r] = tube.right;
    let left = State::new(&gas, Side::Left, rho_l, v_l, p_l).unwrap();
    let right = State::new(&gas, Side::Right, rho_r, v_r, p_r).unwrap();
    let star = Exact::default().solve(&gas, &left, &right).unwrap();
    assert_eq!(star.right_wave, Wave::Shock);
    let (contact, shock) = (tube.x0 + star.u * tube.t_end, tube.x0 + star.right_speeds.head * tube.t_end);
    let (lo, hi) = (contact + 0.2 * (shock - contact), shock - 0.2 * (shock - contact));
    let snap = &frame.snapshot;
    let mut shell: Vec<(f64, f64)> = (0..snap.positions.len())
        .filter(|&k| snap.positions[k][0] > lo && snap.positions[k][0] < hi)
        .map(|k| (snap.positions[k][0], snap.internal_energies[k]))
        .collect();
    shell.sort_by(|a, b| a.0.total_cmp(&b.0));
    let u: Vec<f64> = shell.iter().map(|&(_, u)| u).collect();
    assert!(u.len() > 20, "only {} particles in the shell", u.len());
    let mean = u.iter().sum::<f64>() / u.len() as f64;
    let second: Vec<f64> = u.windows(3).map(|w| w[1] - 0.5 * (w[0] + w[2])).collect();
    let alternation = (second.iter().map(|d| d * d).sum::<f64>() / second.len() as f64).sqrt() / mean;
    let inside: Vec<(f64, f64)> = (0..snap.positions.len())
        .filter(|&k| (snap.positions[k][0] - tube.x0).abs() < 0.4)
        .map(|k| (snap.positions[k][0], snap.densities[k]))
        .collect();
    let exact = |x: f64| sample(&gas, &left, &right, &star, (x - tube.x0) / tube.t_end).rho;
    let l1_rho = inside.iter().map(|&(x, r)| (r - exact(x)).abs()).sum::<f64>() / inside.len() as f64;
    Shell { alternation, l1_rho }
}

/// The defaults (η = 1.05, λ = 0.8) keep GDISPH's post-shock shell free of the odd–even mode
/// (0.3 % at n = 400, with time bins), and the measure does see the mode where it lives: the
/// per-side form (λ = 0) at the same η alternates by half of u itself (51 %).
#[test]
fn the_default_shared_dissipation_keeps_the_strong_shock_free_of_the_odd_even_mode() {
    let eta = gdisph_driver::config::Defaults::ETA;
    let default = post_shock_shell(eta, SchemeOptions::DEFAULT.share, false).alternation;
    assert!(default < 0.1, "alternation {default:.3} with the defaults");
    let per_side = post_shock_shell(eta, 0.0, false).alternation;
    assert!(per_side > 0.3, "alternation {per_side:.3} at λ = 0: the measure misses the mode");
}

/// With the pair-heat wake-up (`Defaults::PAIR_HEAT_SYNC`) the time bins cost the defaults'
/// strong shock less than item 1's 10 % of the one-step L1 (0.0340 against 0.0322; 0.047
/// without the wake-up: heated before it is compressed, the shocked gas lags).
#[test]
fn time_bins_keep_the_strong_shock_s_one_step_accuracy_under_the_shared_dissipation() {
    let (eta, share) = (gdisph_driver::config::Defaults::ETA, SchemeOptions::DEFAULT.share);
    assert!(share > 0.0, "the default pairs heat");
    let bins = post_shock_shell(eta, share, false);
    let global = post_shock_shell(eta, share, true);
    assert!(
        bins.l1_rho < 1.1 * global.l1_rho,
        "L1(ρ) {:.4} with time bins against {:.4} with one step",
        bins.l1_rho,
        global.l1_rho
    );
}

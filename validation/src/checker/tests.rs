//! The checker against snapshots made from the exact solutions.

use super::*;
use gdisph_driver::problems::{KelvinHelmholtz, PressureEquilibrium, Problem, Sedov, ShockTube};
use gdisph_snapshot::{Field, MetaValue, Snapshot};

/// A 1D snapshot of the tube's exact solution at t on n particles of its box [x0 − 1, x0 + 1).
fn tube_snapshot(tube: &ShockTube, t: f64, n: usize) -> Snapshot {
    let reference = ShockTubeReference::new(tube).unwrap();
    let mut s = Snapshot::new(1, t, [2.0, 1.0, 1.0]);
    s.metadata.insert("box_lo_x".into(), MetaValue::F64(tube.x0 - 1.0));
    for i in 0..n {
        let x = tube.x0 - 1.0 + 2.0 * (i as f64 + 0.5) / n as f64;
        // Outside the validation region: the mirrored problem, here just the initial state.
        let e = if (x - tube.x0).abs() <= 0.5 { reference.state(x, t) } else { reference.state(x, 0.0) };
        push(&mut s, [x, 0.0, 0.0], [e.v, 0.0, 0.0], &e, i);
    }
    s
}

fn push(s: &mut Snapshot, x: [f64; 3], v: [f64; 3], e: &ExactState, i: usize) {
    s.positions.push(x);
    s.velocities.push(v);
    s.masses.push(1e-3);
    s.densities.push(e.rho);
    s.internal_energies.push(e.u);
    s.pressures.get_or_insert_with(Vec::new).push(e.p);
    s.smoothing_lengths.push(0.01);
    s.ids.push(i as u64 + 1);
}

#[test]
fn the_exact_tube_solution_has_zero_error_and_a_known_perturbation_its_l1() {
    for tube in
        [ShockTube::sod(), ShockTube { x0: 1.0, gamma: 5.0 / 3.0, ..ShockTube::sod() }, ShockTube::strong_shock()]
    {
        let t = tube.t_end;
        let snap = tube_snapshot(&tube, t, 1000);
        let report = validate(&snap, &Problem::ShockTube(tube), &Options::default()).unwrap();
        assert_eq!(report.n_compared, 500);
        assert_eq!(report.velocity, "v_x");
        assert!(report.pass);
        for f in &report.fields {
            assert_eq!(f.norms.l1, 0.0, "{:?}", f.quantity);
            assert!(f.threshold.unwrap() > 0.0);
        }
        // +δ on every second density in the region: L1 = δ/2 exactly.
        let mut perturbed = snap.clone();
        let delta = 0.01;
        let mut k = 0;
        for (x, rho) in perturbed.positions.iter().zip(perturbed.densities.iter_mut()) {
            if (x[0] - tube.x0).abs() <= 0.5 {
                if k % 2 == 0 {
                    *rho += delta;
                }
                k += 1;
            }
        }
        let r = validate(&perturbed, &Problem::ShockTube(tube), &Options::default()).unwrap();
        let rho = r.field(Quantity::Rho).unwrap();
        assert!((rho.norms.l1 - delta / 2.0).abs() < 1e-15, "{}", rho.norms.l1);
        assert_eq!(r.field(Quantity::P).unwrap().norms.l1, 0.0);
        // A threshold below it fails, above it passes.
        let strict = Options { max_l1: Thresholds { rho: Some(0.004), ..Thresholds::NONE }, ..Options::default() };
        assert!(!validate(&perturbed, &Problem::ShockTube(tube), &strict).unwrap().pass);
        let loose = Options { max_l1: Thresholds { rho: Some(0.006), ..Thresholds::NONE }, ..Options::default() };
        let r = validate(&perturbed, &Problem::ShockTube(tube), &loose).unwrap();
        assert_eq!(r.field(Quantity::Rho).unwrap().threshold, Some(0.006));
    }
}

#[test]
fn a_region_restricts_and_a_wrong_problem_fails() {
    let tube = ShockTube::sod();
    let snap = tube_snapshot(&tube, 0.2, 1000);
    let options = Options { region: Some((-0.25, 0.25)), ..Options::default() };
    let r = validate(&snap, &Problem::ShockTube(tube), &options).unwrap();
    assert_eq!(r.n_compared, 250);
    assert_eq!(r.extras, Extras::ShockTube { region: (-0.25, 0.25) });
    // The same data checked against γ = 5/3: the waves are elsewhere, the check fails.
    let wrong = ShockTube { gamma: 5.0 / 3.0, ..tube };
    assert!(!validate(&snap, &Problem::ShockTube(wrong), &Options::default()).unwrap().pass);
    // An empty region or a bad one is an error.
    let outside = Options { region: Some((5.0, 6.0)), ..Options::default() };
    assert!(matches!(validate(&snap, &Problem::ShockTube(tube), &outside), Err(CheckError::Mismatch(_))));
    let reversed = Options { region: Some((0.5, -0.5)), ..Options::default() };
    assert!(matches!(validate(&snap, &Problem::ShockTube(tube), &reversed), Err(CheckError::Mismatch(_))));
}

#[test]
fn missing_datasets_are_named_and_pressures_default_to_the_equation_of_state() {
    let tube = ShockTube::sod();
    let mut snap = tube_snapshot(&tube, 0.2, 200);
    snap.pressures = None;
    let r = validate(&snap, &Problem::ShockTube(tube), &Options::default()).unwrap();
    assert!(r.field(Quantity::P).unwrap().norms.l1 < 1e-15);
    snap.absent.insert(Field::Densities);
    let e = validate(&snap, &Problem::ShockTube(tube), &Options::default()).unwrap_err();
    assert!(e.to_string().contains("PartType0/Densities"), "{e}");
    let mut nan = tube_snapshot(&tube, 0.2, 200);
    nan.internal_energies[3] = f64::NAN;
    let e = validate(&nan, &Problem::ShockTube(tube), &Options::default()).unwrap_err();
    assert!(e.to_string().contains("PartType0/InternalEnergies"), "{e}");
}

/// A 3D lattice snapshot of the Sedov solution at t, n³ particles in [−½, ½)³.
fn sedov_snapshot(problem: &Sedov, t: f64, n: usize) -> Snapshot {
    let reference = SedovReference::new(problem, 3).unwrap();
    let mut s = Snapshot::new(3, t, [1.0; 3]);
    let c = |i: usize| -0.5 + (i as f64 + 0.5) / n as f64;
    let mut k = 0;
    for i in 0..n {
        for j in 0..n {
            for l in 0..n {
                let x = [c(i), c(j), c(l)];
                let r = reference.radius(&x, &[1.0; 3]);
                let e = reference.state(r, t).unwrap();
                let v = core::array::from_fn(|a| e.v * (x[a] - problem.center[a]) / r);
                push(&mut s, x, v, &e, k);
                s.smoothing_lengths[k] = 1.2 / n as f64;
                k += 1;
            }
        }
    }
    s
}

#[test]
fn the_exact_sedov_solution_has_zero_error_and_its_shock_is_found() {
    let problem = Sedov::default();
    let t = problem.t_end;
    let snap = sedov_snapshot(&problem, t, 40);
    let report = validate(&snap, &Problem::Sedov(problem), &Options::default()).unwrap();
    assert!(report.pass);
    for f in &report.fields {
        assert!(f.norms.l1 < 1e-15 * f.norms.max_exact, "{:?} {}", f.quantity, f.norms.l1);
    }
    let Extras::Sedov { shock_radius_exact, shock_radius_error, estimate, u_min_radius, .. } = report.extras else {
        panic!("{:?}", report.extras)
    };
    assert!((u_min_radius - SEDOV_U_MIN_LAMBDA * shock_radius_exact).abs() < 1e-15);
    // The fit finds the exact radius to a fraction of the particle spacing.
    let e = estimate.unwrap();
    assert!(shock_radius_error.unwrap().abs() < 2e-3, "{e:?}");
    // The same particles read at a later time: the shock is behind, the check fails.
    let mut late = snap.clone();
    late.time = 1.3 * t;
    let r = validate(&late, &Problem::Sedov(problem), &Options::default()).unwrap();
    assert!(!r.pass);
    let Extras::Sedov { shock_radius_error, .. } = r.extras else { panic!() };
    assert!(shock_radius_error.unwrap() < -0.05);
    // t = 0 has no Sedov solution.
    late.time = 0.0;
    assert!(matches!(validate(&late, &Problem::Sedov(problem), &Options::default()), Err(CheckError::Mismatch(_))));
}

#[test]
fn the_pressure_equilibrium_and_kelvin_helmholtz() {
    let problem = PressureEquilibrium::default();
    let reference = EquilibriumReference::new(&problem).unwrap();
    let n = 32;
    let mut s = Snapshot::new(2, 1.0, [1.0, 1.0, 1.0]);
    for i in 0..n * n {
        let x = [((i % n) as f64 + 0.5) / n as f64, ((i / n) as f64 + 0.5) / n as f64, 0.0];
        push(&mut s, x, [0.0; 3], &reference.state(&x), i);
    }
    let r = validate(&s, &Problem::PressureEquilibrium(problem), &Options::default()).unwrap();
    assert!(r.pass && r.fields.iter().all(|f| f.norms.l1 == 0.0));
    // 1 % pressure noise on every fourth particle and a speed of 0.01 on every other.
    let mut noisy = s.clone();
    for i in 0..n * n {
        if i % 4 == 0 {
            noisy.pressures.as_mut().unwrap()[i] *= 1.01;
        }
        if i % 2 == 0 {
            noisy.velocities[i] = [0.006, 0.008, 0.0];
        }
    }
    let r = validate(&noisy, &Problem::PressureEquilibrium(problem), &Options::default()).unwrap();
    let Extras::PressureEquilibrium { max_pressure_deviation, rms_pressure_deviation, max_speed, .. } = r.extras else {
        panic!()
    };
    assert!((max_pressure_deviation - 0.01).abs() < 1e-14 && (max_speed - 0.01).abs() < 1e-15);
    // One particle in four off by 1 %: an rms of 0.01/√4, against a mean of 0.01/4.
    assert!((rms_pressure_deviation - 0.005).abs() < 1e-14, "{rms_pressure_deviation}");
    assert!((r.field(Quantity::V).unwrap().norms.l1 - 0.005).abs() < 1e-15);
    assert!((r.field(Quantity::P).unwrap().norms.l1 - 0.01 * 2.5 / 4.0).abs() < 1e-14);
    // The velocity threshold is a fraction of the largest sound speed (the exact v is 0).
    let c = reference.max_sound_speed();
    let fraction = thresholds::PRESSURE_EQUILIBRIUM.fractions.v.unwrap();
    assert!((r.field(Quantity::V).unwrap().threshold.unwrap() - fraction * c).abs() < 1e-15);
    // 1D data for a 2D problem.
    let one_d = tube_snapshot(&ShockTube::sod(), 0.2, 10);
    assert!(matches!(
        validate(&one_d, &Problem::PressureEquilibrium(problem), &Options::default()),
        Err(CheckError::Mismatch(_))
    ));

    // Kelvin–Helmholtz: v_y = A sin(4πx) projects on the McNally mode with amplitude A.
    let kh = KelvinHelmholtz::mcnally();
    let mut s = s.clone();
    for (x, v) in s.positions.iter().zip(s.velocities.iter_mut()) {
        *v = [0.0, 0.02 * (4.0 * std::f64::consts::PI * x[0]).sin(), 0.0];
    }
    let r = validate(&s, &Problem::KelvinHelmholtz(kh), &Options::default()).unwrap();
    assert!(r.fields.is_empty() && r.pass);
    let Extras::KelvinHelmholtz { mode_amplitude, .. } = r.extras else { panic!() };
    assert!((mode_amplitude - 0.02).abs() < 1e-12, "{mode_amplitude}");
    let with_thresholds = Options { max_l1: Thresholds::all(1.0, 1.0, 1.0, 1.0), ..Options::default() };
    assert!(matches!(validate(&s, &Problem::KelvinHelmholtz(kh), &with_thresholds), Err(CheckError::Threshold(_))));
}

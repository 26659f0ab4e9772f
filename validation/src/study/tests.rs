//! The study figures on snapshots whose answer is known, and the claims' verdicts on entries
//! whose figures are set by hand.

use super::claims::{Verdict, claims};
use super::figures::{Figure, PostShock, post_shock, velocity_noise};
use super::precision::run_difference;
use super::{Entry, run_validated};
use crate::checker::{Options, ShockTubeReference};
use approx::assert_abs_diff_eq;
use gdisph_driver::RunConfig;
use gdisph_driver::problems::{LatticeKind, Problem, ShockTube};
use gdisph_driver::run::{Precision, RunSpec};
use gdisph_kernel::kernels::KernelKind;
use gdisph_kernel::schemes::{SchemeKind, SchemeOptions};
use gdisph_snapshot::{MetaValue, Snapshot};

/// Sod at t = 0.2 sampled exactly at 2000 evenly spaced x in the doubled tube [−1, 1), h = 2 dx.
fn exact_sod() -> Snapshot {
    let tube = ShockTube::sod();
    let reference = ShockTubeReference::new(&tube).unwrap();
    let t = 0.2;
    let mut s = Snapshot::new(1, t, [2.0, 1.0, 1.0]);
    s.kernel_gamma = Some(2.0);
    s.metadata.insert("box_lo_x".into(), MetaValue::F64(-1.0));
    let n = 2000;
    let dx = 2.0 / n as f64;
    let mut pressures = Vec::new();
    for i in 0..n {
        let x = -1.0 + (i as f64 + 0.5) * dx;
        // Only the validated half-tube matters here.
        let e = reference.state(x.clamp(-0.5, 0.5), t);
        s.positions.push([x, 0.0, 0.0]);
        s.velocities.push([e.v, 0.0, 0.0]);
        s.densities.push(e.rho);
        s.internal_energies.push(e.u);
        s.masses.push(e.rho * dx);
        s.smoothing_lengths.push(2.0 * dx);
        s.ids.push(i as u64);
        pressures.push(e.p);
    }
    s.pressures = Some(pressures);
    s
}

#[test]
fn the_exact_solution_has_no_post_shock_ringing_and_a_wiggle_is_measured() {
    let tube = ShockTube::sod();
    let mut s = exact_sod();
    let clean = post_shock(&s, &tube).unwrap().expect("Sod has a right shock");
    // Exact samples: u* and ρ*_R to the last bit of the exact solver.
    assert!(clean.max_velocity_deviation < 1e-12, "{clean:?}");
    assert!(clean.density_error.abs() < 1e-12, "{clean:?}");
    // Contact at 0.185, shock at 0.350 (dx = 0.001), H = 4 dx trimmed at each end: 157.
    assert!((155..=159).contains(&clean.particles), "{clean:?}");
    // A 1 % wiggle of the velocity jump everywhere is found as 1 % (max) and 1/√2 % (RMS).
    let star = *ShockTubeReference::new(&tube).unwrap().star();
    for (i, v) in s.velocities.iter_mut().enumerate() {
        v[0] += 0.01 * star.u * (i as f64 * 0.7).sin();
    }
    let wiggly = post_shock(&s, &tube).unwrap().unwrap();
    assert_abs_diff_eq!(wiggly.max_velocity_deviation, 0.01, epsilon = 2e-4);
    assert_abs_diff_eq!(wiggly.rms_velocity_deviation, 0.01 / 2f64.sqrt(), epsilon = 1e-3);
}

#[test]
fn a_uniform_flow_has_no_velocity_noise_and_a_random_one_has() {
    let n = 24;
    let mut s = Snapshot::new(2, 0.0, [1.0, 1.0, 1.0]);
    let mut state = 12345u64;
    for i in 0..n * n {
        let (x, y) = ((i % n) as f64 + 0.5, (i / n) as f64 + 0.5);
        s.positions.push([x / n as f64, y / n as f64, 0.0]);
        s.velocities.push([0.5, -0.25, 0.0]);
        s.masses.push(1.0 / (n * n) as f64);
        s.densities.push(1.0);
        s.smoothing_lengths.push(1.2 / n as f64);
        s.ids.push(i as u64);
        s.internal_energies.push(1.0);
    }
    assert!(velocity_noise(&s, KernelKind::CubicSpline) < 1e-14);
    for v in &mut s.velocities {
        state = state.wrapping_mul(6364136223846793005).wrapping_add(1442695040888963407);
        v[1] += 0.1 * ((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5);
    }
    // Uniform noise of width 0.1 has RMS 0.1/√12 ≈ 0.029; the neighbour average removes a
    // little of it and adds its own variance: between 0.02 and 0.04.
    let noise = velocity_noise(&s, KernelKind::CubicSpline);
    assert!((0.02..0.04).contains(&noise), "{noise}");
}

fn sod_spec(precision: Precision) -> RunSpec {
    RunSpec {
        problem: Problem::ShockTube(ShockTube::sod()),
        scheme: SchemeKind::Gdisph,
        options: SchemeOptions::default(),
        kernel: KernelKind::CubicSpline,
        dim: 1,
        n: 100,
        t_end: 0.05,
        precision,
        snapshots: 1,
        lattice: LatticeKind::EqualMass,
        config: RunConfig::default(),
        threads: Some(1),
    }
}

#[test]
fn claims_compare_the_named_schemes_and_say_untested_when_one_is_missing() {
    let outcome = run_validated(&sod_spec(Precision::F64), &Options::default(), |_| {}).unwrap();
    let entry = |label: &str, rms: f64| Entry {
        label: label.into(),
        outcome: outcome.clone(),
        figure: Figure::ShockTube(Some(PostShock {
            max_velocity_deviation: 2.0 * rms,
            rms_velocity_deviation: rms,
            density_error: 0.0,
            particles: 10,
        })),
    };
    let verdict = |entries: &[Entry]| claims("sod", entries)[0].verdict;
    assert_eq!(verdict(&[entry("ssph-noav", 0.1), entry("gsph", 0.02), entry("gdisph", 0.01)]), Verdict::Holds);
    assert_eq!(verdict(&[entry("ssph-noav", 0.1), entry("gsph", 0.2), entry("gdisph", 0.01)]), Verdict::Fails);
    assert_eq!(verdict(&[entry("ssph-noav", 0.1), entry("gdisph", 0.01)]), Verdict::Untested);
    assert!(claims("riemann", &[entry("gdisph", 0.0)]).is_empty());
}

#[test]
fn a_run_differs_from_itself_by_nothing_and_from_its_f32_twin_by_round_off() {
    let a = run_validated(&sod_spec(Precision::F64), &Options::default(), |_| {}).unwrap();
    let b = run_validated(&sod_spec(Precision::F32), &Options::default(), |_| {}).unwrap();
    for d in run_difference(&a.snapshot, &a.snapshot).unwrap() {
        assert_eq!((d.l1, d.max), (0.0, 0.0));
    }
    for d in run_difference(&b.snapshot, &a.snapshot).unwrap() {
        // ε_f32 ≈ 1.2e-7 per operation over a few hundred steps: between 1e-8 and 1e-3.
        assert!(d.l1 > 1e-9 && d.l1 < 1e-3, "{d:?}");
    }
    let mut other = a.snapshot.clone();
    other.ids[0] = 999_999;
    assert!(run_difference(&b.snapshot, &other).is_err());
}

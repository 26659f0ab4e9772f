//! The exact solver: the physics its star state must satisfy, its accuracy against an
//! independent bisection, its special cases and its errors.

use super::*;

const G: f64 = 1.4;

/// Problems with every wave combination, moderate to strong.
fn problems() -> Vec<(Primitive<f64>, Primitive<f64>)> {
    let w = |rho, u, p| Primitive { rho, u, p };
    let mut v = vec![
        (w(1.0, 0.0, 1.0), w(0.125, 0.0, 0.1)),
        (w(1.0, -2.0, 0.4), w(1.0, 2.0, 0.4)),
        (w(1.0, 0.0, 1000.0), w(1.0, 0.0, 0.01)),
        (w(1.0, 0.0, 0.01), w(1.0, 0.0, 100.0)),
        (w(5.99924, 19.5975, 460.894), w(5.99242, -6.19633, 46.095)),
        (w(1.0, 3.0, 1.0), w(2.0, -3.0, 0.5)),
        (w(1e-3, 0.0, 1e3), w(1e3, 0.0, 1e-3)),
        (w(1.0, 0.1, 1.0), w(1.0, 0.1, 1.0 + 1e-9)),
    ];
    v.extend(ensemble::Ensemble::new(gas::<f64>(G), 99).take(2000).map(|(l, r)| (l.primitive(), r.primitive())));
    v
}

#[test]
fn rankine_hugoniot_across_shocks_and_riemann_invariants_across_rarefactions() {
    let gas = gas::<f64>(G);
    let mut shocks = 0;
    let mut fans = 0;
    for (lp, rp) in problems() {
        let (l, r) = pair(&gas, lp, rp);
        let s = Exact::default().solve(&gas, &l, &r).unwrap();
        for (outer, rho_star, wave, speeds, sign) in
            [(lp, s.rho_left, s.left_wave, s.left_speeds, -1.0), (rp, s.rho_right, s.right_wave, s.right_speeds, 1.0)]
        {
            // The laws with a budget of 1e-10 relative round-off and no uncertainty in u*
            // beyond it (the residual is ~1e-12 relative, checked below).
            let checked = match wave {
                Wave::Shock => {
                    shocks += 1;
                    assert_eq!(speeds.head, speeds.tail);
                    laws::rankine_hugoniot(G, &outer, rho_star, s.u, s.p, speeds.head, 1e-10, 0.0)
                }
                Wave::Rarefaction => {
                    fans += 1;
                    laws::isentropic(G, &outer, rho_star, s.u, s.p, speeds.head, speeds.tail, sign, 1e-10, 0.0)
                }
                Wave::Vacuum => panic!("no vacuum in these problems"),
            };
            checked.unwrap_or_else(|v| panic!("{v} for {lp:?} {rp:?}"));
        }
    }
    assert!(shocks > 500 && fans > 500, "{shocks} shocks, {fans} rarefactions");
}

#[test]
fn pressure_function_vanishes_at_p_star_and_p_star_matches_bisection() {
    // The default tolerance gives p* to 1e-12 relative in f64 (documented on `Exact`).
    let gas = gas::<f64>(G);
    let mut worst: f64 = 0.0;
    for (lp, rp) in problems() {
        let (l, r) = pair(&gas, lp, rp);
        let s = Exact::default().solve(&gas, &l, &r).unwrap();
        let (f, scale) = residual(G, lp, rp, s.p);
        assert!(f.abs() <= 1e-12 * scale, "residual {f:e} (scale {scale:e}) for {lp:?} {rp:?}");
        let reference = reference_p_star(G, lp, rp);
        worst = worst.max(((s.p - reference) / reference).abs());
        // u* from Toro 2009 eq. 4.9 at the reference p*.
        let u_ref = 0.5 * (lp.u + rp.u)
            + 0.5 * (pressure_function(G, rp.rho, rp.p, reference) - pressure_function(G, lp.rho, lp.p, reference));
        assert_close("u*", s.u, u_ref, 1e-11, lp.u.abs() + rp.u.abs() + l.c() + r.c());
    }
    assert!(worst < 1e-12, "worst relative error of p* {worst:e}");
}

#[test]
fn f32_default_tolerance_reaches_about_1e_6() {
    let g32 = gas::<f32>(G);
    let mut worst: f64 = 0.0;
    for (lp, rp) in problems() {
        let (l, r) = pair(&g32, lp, rp);
        let s = Exact::default().solve(&g32, &l, &r).unwrap();
        // The reference for the f32-rounded data.
        let (l64, r64) = (
            Primitive { rho: l.rho().as_f64(), u: l.u().as_f64(), p: l.p().as_f64() },
            Primitive { rho: r.rho().as_f64(), u: r.u().as_f64(), p: r.p().as_f64() },
        );
        let reference = reference_p_star(G, l64, r64);
        worst = worst.max(((s.p.as_f64() - reference) / reference).abs());
    }
    assert!(worst < 5e-6, "worst relative error of p* in f32 {worst:e}");
}

#[test]
fn tighter_tolerance_and_pressure_space_gamma_also_converge() {
    // γ = 1.3 has a non-integer G3 (iteration in p), γ = 1.1 a large one (G3 = 22, also in p);
    // γ = 5/3, 2 and 3 iterate in z = p^(1/G3).
    for g in [1.3, 1.1, 5.0 / 3.0, 2.0, 3.0, 1.0001] {
        let gas = gas::<f64>(g);
        for (lp, rp) in problems().into_iter().take(400) {
            let (l, r) = pair(&gas, lp, rp);
            if r.u() - l.u() >= gas.g4 * (l.c() + r.c()) {
                continue;
            }
            for solver in [Exact::default(), Exact::new(1e-14, 64)] {
                let s = solver.solve(&gas, &l, &r).unwrap_or_else(|e| panic!("γ {g}: {e} for {lp:?} {rp:?}"));
                let reference = reference_p_star(g, lp, rp);
                assert_close("p*", s.p, reference, 1e-11, reference);
            }
        }
    }
}

#[test]
fn iteration_cap_is_an_error_not_a_loop() {
    let gas = gas::<f64>(G);
    let (l, r) = (st(&gas, Side::Left, 1.0, 0.0, 1.0), st(&gas, Side::Right, 0.125, 0.0, 0.1));
    for cap in [0, 1] {
        let e = Exact { tolerance: 1e-300, max_iterations: cap }.solve(&gas, &l, &r);
        assert_eq!(e, Err(RiemannError::NoConvergence { iterations: cap }));
    }
    // A tolerance of zero still terminates, on the bracket's round-off test.
    let s = Exact { tolerance: 0.0, max_iterations: 64 }.solve(&gas, &l, &r).unwrap();
    assert_close("p*", s.p, reference_p_star(G, l.primitive(), r.primitive()), 1e-14, s.p);
}

#[test]
fn default_tolerance_depends_on_epsilon() {
    assert_eq!(Exact::<f64>::default_tolerance(), f64::EPSILON.powf(0.25));
    assert_eq!(Exact::<f32>::default_tolerance(), f32::EPSILON.powf(0.25));
    assert!((1e-4..2e-4).contains(&Exact::<f64>::default().tolerance));
    assert!((1e-2..3e-2).contains(&Exact::<f32>::default().tolerance));
    assert_eq!(Exact::<f64>::default().max_iterations, Exact::<f64>::DEFAULT_MAX_ITERATIONS);
}

#[test]
fn vacuum_states_and_vacuum_generation() {
    let gas = gas::<f64>(G);
    let g4 = gas.g4;
    let warm = st(&gas, Side::Right, 1.0, 0.5, 1.0);
    let vac_l = st(&gas, Side::Left, 0.0, 3.0, 0.0);
    // Left vacuum: the right state expands to the left, front at u_R − 2c_R/(γ − 1).
    for (k, s) in solve_all(&gas, &vac_l, &warm) {
        let s = s.unwrap();
        let front = warm.u() - g4 * warm.c();
        assert_eq!((s.p, s.rho_left, s.rho_right, s.u), (0.0, 0.0, 0.0, front), "{k}");
        assert_eq!((s.left_wave, s.right_wave), (Wave::Vacuum, Wave::Rarefaction), "{k}");
        assert_eq!(s.left_speeds, WaveSpeeds { head: front, tail: front });
        assert_eq!(s.right_speeds, WaveSpeeds { head: warm.u() + warm.c(), tail: front });
    }
    // Right vacuum, mirrored.
    let warm_l = st(&gas, Side::Left, 1.0, -0.5, 1.0);
    let vac_r = st(&gas, Side::Right, 0.0, -3.0, 0.0);
    for (k, s) in solve_all(&gas, &warm_l, &vac_r) {
        let s = s.unwrap();
        assert_eq!((s.p, s.u), (0.0, warm_l.u() + g4 * warm_l.c()), "{k}");
        assert_eq!((s.left_wave, s.right_wave), (Wave::Rarefaction, Wave::Vacuum), "{k}");
    }
    // Both vacuum.
    let s = Exact::default().solve(&gas, &vac_l, &vac_r).unwrap();
    assert_eq!((s.p, s.u, s.left_wave, s.right_wave), (0.0, 0.0, Wave::Vacuum, Wave::Vacuum));
    // Vacuum generation: u_R − u_L > 2(c_L + c_R)/(γ − 1).
    let l = st(&gas, Side::Left, 1.0, -4.0, 0.4);
    let r = st(&gas, Side::Right, 1.0, 4.0, 0.4);
    assert!(r.u() - l.u() > g4 * (l.c() + r.c()));
    for (k, s) in solve_all(&gas, &l, &r) {
        let s = s.unwrap();
        assert_eq!((s.p, s.rho_left, s.rho_right, s.u), (0.0, 0.0, 0.0, 0.0), "{k}");
        assert_eq!((s.left_wave, s.right_wave), (Wave::Rarefaction, Wave::Rarefaction), "{k}");
        assert_eq!(s.left_speeds.tail, l.u() + g4 * l.c());
        assert_eq!(s.right_speeds.tail, r.u() - g4 * r.c());
        assert_eq!(s.iterations, 0);
    }
    // The critical case: f(0) = 0, p* = 0 and the two tails meet.
    let c = l.c();
    let (l, r) = (st(&gas, Side::Left, 1.0, -g4 * c, 0.4), st(&gas, Side::Right, 1.0, g4 * c, 0.4));
    let s = Exact::default().solve(&gas, &l, &r).unwrap();
    assert_eq!(s.p, 0.0);
    assert!(s.u.abs() < 1e-15 && s.rho_left == 0.0 && s.rho_right == 0.0);
}

#[test]
fn cold_states_shock_branch_with_zero_pressure() {
    let gas = gas::<f64>(G);
    // Two cold gases colliding: two shocks, p* = (Δu/(√A_L + √A_R))² exactly.
    let l = st(&gas, Side::Left, 1.0, 1.0, 0.0);
    let r = st(&gas, Side::Right, 2.0, -1.0, 0.0);
    let a = |rho: f64| (2.0 / ((G + 1.0) * rho)).sqrt();
    let p = (2.0 / (a(1.0) + a(2.0))).powi(2);
    for (k, s) in solve_all(&gas, &l, &r) {
        let s = s.unwrap();
        assert_close("cold p*", s.p, p, 1e-14, p);
        assert_eq!((s.left_wave, s.right_wave), (Wave::Shock, Wave::Shock), "{k}");
        // Strong-shock density ratio (γ + 1)/(γ − 1).
        assert_close("rho*_L", s.rho_left, 6.0, 1e-14, 6.0);
        assert_close("rho*_R", s.rho_right, 12.0, 1e-14, 12.0);
    }
    // Cold and at rest against each other, and cold with diverging flows.
    let s = Exact::default()
        .solve(&gas, &st(&gas, Side::Left, 1.0, 0.5, 0.0), &st(&gas, Side::Right, 3.0, 0.5, 0.0))
        .unwrap();
    assert_eq!((s.p, s.u, s.rho_left, s.rho_right), (0.0, 0.5, 1.0, 3.0));
    let s = Exact::default()
        .solve(&gas, &st(&gas, Side::Left, 1.0, -1.0, 0.0), &st(&gas, Side::Right, 3.0, 1.0, 0.0))
        .unwrap();
    assert_eq!((s.p, s.rho_left, s.rho_right), (0.0, 0.0, 0.0));
    // A cold state hit by a warm one: the cold side is shocked (its branch has p_K = 0).
    let l = st(&gas, Side::Left, 1.0, 0.0, 1.0);
    let r = st(&gas, Side::Right, 0.5, -0.5, 0.0);
    let s = Exact::default().solve(&gas, &l, &r).unwrap();
    assert_eq!(s.right_wave, Wave::Shock);
    let reference = {
        let f = |p: f64| pressure_function(G, 1.0, 1.0, p) + (a(0.5).powi(2) * p).sqrt() - 0.5;
        let (mut lo, mut hi) = (0.0, 10.0);
        for _ in 0..200 {
            let m = 0.5 * (lo + hi);
            if f(m) < 0.0 { lo = m } else { hi = m }
        }
        lo
    };
    assert_close("warm on cold p*", s.p, reference, 1e-12, reference);
    assert_close("rho*_R", s.rho_right, 0.5 * 6.0, 1e-12, 3.0);
}

#[test]
fn extreme_ratios_and_tiny_densities_stay_finite() {
    let gas = gas::<f64>(G);
    let values = [1e-300, 1e-30, 1e-10, 1.0, 1e10, 1e30, 1e300];
    for &rho_l in &values {
        for &rho_r in &values {
            for &p_l in &[0.0, 1e-30, 1.0, 1e30] {
                for &p_r in &[0.0, 1e-30, 1.0, 1e30] {
                    for &(u_l, u_r) in &[(0.0, 0.0), (1.0, -1.0), (-1.0, 1.0), (1e3, -1e3)] {
                        let (Ok(l), Ok(r)) = (
                            State::new(&gas, Side::Left, rho_l, u_l, p_l),
                            State::new(&gas, Side::Right, rho_r, u_r, p_r),
                        ) else {
                            continue; // the sound speed overflows: rejected by State::new
                        };
                        for (k, s) in solve_all(&gas, &l, &r) {
                            match s {
                                Ok(s) => {
                                    let all =
                                        [s.p, s.u, s.rho_left, s.rho_right, s.left_speeds.head, s.right_speeds.tail];
                                    assert!(all.iter().all(|x| x.is_finite()) && s.p >= 0.0, "{k}: {s:?}");
                                }
                                Err(RiemannError::Overflow { side: None }) if k != SolverKind::Exact => {}
                                // Ratios beyond 2^(2K) (riemann::scale: 2^680 ≈ 1e204 in f64):
                                // outside the representable domain, a typed error.
                                Err(RiemannError::NotRepresentable(_)) => {
                                    // Some ratio spans more than 100 decades: of the densities,
                                    // the pressures, the squared sound speeds, or a velocity
                                    // squared against p/ρ (decades as log10, no underflow).
                                    let lg = |x: f64| if x > 0.0 { x.log10() } else { f64::NAN };
                                    let span =
                                        |a: f64, b: f64| if a.is_nan() || b.is_nan() { 0.0 } else { (a - b).abs() };
                                    let c2 = |rho: f64, p: f64| lg(p) - lg(rho);
                                    let mach2 = |u: f64, rho: f64, p: f64| {
                                        let m = 2.0 * lg(u.abs()) - c2(rho, p);
                                        if m.is_nan() { 0.0 } else { m }
                                    };
                                    let decades = [
                                        span(lg(rho_l), lg(rho_r)),
                                        span(lg(p_l), lg(p_r)),
                                        span(c2(rho_l, p_l), c2(rho_r, p_r)),
                                        mach2(u_l, rho_l, p_l.max(p_r)),
                                        mach2(u_r, rho_r, p_l.max(p_r)),
                                    ];
                                    assert!(decades.iter().any(|&d| d > 100.0), "{k}: {l:?} {r:?}");
                                }
                                Err(e) => panic!("{k}: {e} for {l:?} {r:?}"),
                            }
                        }
                    }
                }
            }
        }
    }
}

//! The approximate solvers' documented guarantees, and the fluxes of every solver.

use super::*;
use proptest::prelude::*;

const G: f64 = 1.4;

proptest! {
    /// TRRS is exact when both waves of the exact solution are rarefactions (Toro 2009
    /// §9.4.1): the two agree to round-off. The problems are built with a chosen
    /// p* < min(p_L, p_R): u_R − u_L = −(f_L(p*) + f_R(p*)) makes both waves rarefactions.
    #[test]
    fn trrs_is_exact_for_two_rarefactions(
        rho_l in -3.0..3.0f64, rho_r in -3.0..3.0f64, p_l in -3.0..3.0f64, p_r in -3.0..3.0f64,
        ratio in -6.0..-0.001f64, u_mid in -5.0..5.0f64, g in prop_oneof![Just(1.4), Just(5.0 / 3.0), 1.1..3.0f64],
    ) {
        let gas = gas::<f64>(g);
        let (rho_l, rho_r, p_l, p_r) = (10f64.powf(rho_l), 10f64.powf(rho_r), 10f64.powf(p_l), 10f64.powf(p_r));
        let p_star = 10f64.powf(ratio) * p_l.min(p_r);
        let du = -(pressure_function(g, rho_l, p_l, p_star) + pressure_function(g, rho_r, p_r, p_star));
        let l = st(&gas, Side::Left, rho_l, u_mid - 0.5 * du, p_l);
        let r = st(&gas, Side::Right, rho_r, u_mid + 0.5 * du, p_r);
        // The exact solver to round-off (its default tolerance gives ~1e-12).
        let e = Exact::new(1e-14, 64).solve(&gas, &l, &r).unwrap();
        prop_assert_eq!((e.left_wave, e.right_wave), (Wave::Rarefaction, Wave::Rarefaction));
        let t = Trrs.solve(&gas, &l, &r).unwrap();
        // Agreement to round-off of the problem: its condition number (scale of f's terms)
        // /(p f′(p*)) (large near vacuum, where p f′ = Σ c_K (p*/p_K)^{G1}/γ is small), times
        // G3 = 2γ/(γ − 1), by which TRRS's p* = (p^{G1})^{G3} amplifies the rounding of p^{G1}.
        // The terms of a rarefaction's f_K = 2c_K/(γ − 1)((p/p_K)^{G1} − 1) are each as large
        // as 2c_K/(γ − 1) and round at that scale, however small f_K is (p* = 0.998 p_L with
        // c_L = 628 put |f_L| at 2e-4 of it, and the solvers 12ε apart).
        let (_, scale) = residual(g, l.primitive(), r.primitive(), p_star);
        let scale = scale.max(2.0 * (l.c() + r.c()) / (g - 1.0));
        let slope = (l.c() * (p_star / l.p()).powf(gas.g1) + r.c() * (p_star / r.p()).powf(gas.g1)) / g;
        let tol = 64.0 * f64::EPSILON * (scale / slope) * (1.0 + gas.g3);
        prop_assert!((t.p - e.p).abs() <= tol * e.p, "p {} vs {}", t.p, e.p);
        prop_assert!((t.u - e.u).abs() <= tol * (l.u().abs() + r.u().abs() + l.c() + r.c()));
        prop_assert!((t.rho_left - e.rho_left).abs() <= tol * e.rho_left);
        prop_assert!((t.rho_right - e.rho_right).abs() <= tol * e.rho_right);
        prop_assert_eq!((t.left_wave, t.right_wave), (e.left_wave, e.right_wave));
    }
}

proptest! {
    /// TRRS's one-power form (p_lo^{G1} divided out, one power of the pressure ratio) is
    /// Toro 2009 eq. 9.36 as written: p* agrees to G3 times the rounding of p*^{G1} (a few
    /// operations of relative error ε each: the power, two divisions, a sum of positive
    /// terms), u* to that at the scale of the sound speeds, with a cold side (p_K = 0) among
    /// the cases. No special case applies: the states approach or recede slowly.
    #[test]
    fn trrs_one_power_form_is_eq_9_36(
        rho_l in -3.0..3.0f64, rho_r in -3.0..3.0f64, p_l in -6.0..6.0f64, p_r in -6.0..6.0f64,
        du in -3.0..0.5f64, cold in 0..4u8, g in prop_oneof![Just(1.4), Just(5.0 / 3.0), 1.1..3.0f64],
    ) {
        let gas = gas::<f64>(g);
        let p_l = if cold == 0 { 0.0 } else { 10f64.powf(p_l) };
        let p_r = 10f64.powf(p_r);
        let l = st(&gas, Side::Left, 10f64.powf(rho_l), 0.0, p_l);
        let r0 = st(&gas, Side::Right, 10f64.powf(rho_r), 0.0, p_r);
        let r = st(&gas, Side::Right, r0.rho(), du * (l.c() + r0.c()), p_r);
        let num = (l.c() + r.c()) - gas.g7 * (r.u() - l.u());
        prop_assume!(num > 0.0);
        let (a, b) = (crate::riemann::trrs::two_rarefactions(&gas, &l, &r), crate::riemann::trrs::by_weights(&gas, &l, &r, num));
        let tol = 16.0 * f64::EPSILON * gas.g3;
        prop_assert!((a.p - b.p).abs() <= tol * b.p, "p {} vs {}", a.p, b.p);
        prop_assert!((a.u - b.u).abs() <= tol * gas.g4 * (l.c() + r.c() + (r.u() - l.u()).abs()), "u {} vs {}", a.u, b.u);
        prop_assert_eq!((a.y_l.is_some(), a.y_r.is_some()), (b.y_l.is_some(), b.y_r.is_some()));
    }
}

#[test]
fn pvrs_matches_its_formula_and_clamps() {
    let gas = gas::<f64>(G);
    let (l, r) = (st(&gas, Side::Left, 1.0, 0.3, 1.2), st(&gas, Side::Right, 0.8, -0.1, 0.9));
    let s = Pvrs.solve(&gas, &l, &r).unwrap();
    let (rho_bar, c_bar) = (0.5 * (l.rho() + r.rho()), 0.5 * (l.c() + r.c()));
    assert_close("p", s.p, 0.5 * (1.2 + 0.9) - 0.5 * (-0.1 - 0.3) * rho_bar * c_bar, 1e-15, 1.0);
    assert_close("u", s.u, 0.5 * (0.3 - 0.1) - 0.5 * (0.9 - 1.2) / (rho_bar * c_bar), 1e-15, 1.0);
    // Strong expansion: the linearised pressure is negative and clamped to 0.
    let (l, r) = (st(&gas, Side::Left, 1.0, -2.0, 0.4), st(&gas, Side::Right, 1.0, 2.0, 0.4));
    let s = Pvrs.solve(&gas, &l, &r).unwrap();
    assert_eq!((s.p, s.rho_left, s.rho_right), (0.0, 0.0, 0.0));
}

#[test]
fn tsrs_and_anrs_follow_their_recipes() {
    let gas = gas::<f64>(G);
    let (l, r) = (st(&gas, Side::Left, 1.0, 1.0, 1.0), st(&gas, Side::Right, 0.5, -1.0, 0.5));
    let (p_pv, _) = pvrs::estimate(&l, &r);
    let g = |s: &State<f64>| (2.0 / ((G + 1.0) * s.rho()) / (p_pv + (G - 1.0) / (G + 1.0) * s.p())).sqrt();
    let p = (g(&l) * 1.0 + g(&r) * 0.5 + 2.0) / (g(&l) + g(&r));
    let t = Tsrs.solve(&gas, &l, &r).unwrap();
    assert_close("tsrs p", t.p, p, 1e-14, p);
    assert_close("tsrs u", t.u, 0.5 * (1.0 - 1.0) + 0.5 * ((p - 0.5) * g(&r) - (p - 1.0) * g(&l)), 1e-14, 1.0);
    // p_PVRS > p_max: ANRS is TSRS.
    assert_eq!(Anrs.solve(&gas, &l, &r), Ok(t));
    // p_PVRS < p_min: ANRS is TRRS.
    let (l, r) = (st(&gas, Side::Left, 1.0, -1.0, 1.0), st(&gas, Side::Right, 0.5, 1.0, 0.3));
    assert_eq!(Anrs.solve(&gas, &l, &r), Trrs.solve(&gas, &l, &r));
    // Weak jump: ANRS is PVRS.
    let (l, r) = (st(&gas, Side::Left, 1.0, 0.01, 1.0), st(&gas, Side::Right, 0.9, 0.0, 0.95));
    assert_eq!(Anrs.solve(&gas, &l, &r), Pvrs.solve(&gas, &l, &r));
}

#[test]
fn hllc_keeps_contacts_and_hll_smears_them() {
    let gas = gas::<f64>(G);
    for u in [0.0, 0.7, -3.0] {
        let (l, r) = (st(&gas, Side::Left, 1.0, u, 2.0), st(&gas, Side::Right, 0.05, u, 2.0));
        for speeds in [SpeedEstimate::Davis, SpeedEstimate::Einfeldt, SpeedEstimate::PressureBased] {
            let s = Hllc { speeds }.solve(&gas, &l, &r).unwrap();
            assert_close("hllc contact p", s.p, 2.0, 1e-14, 2.0);
            assert_close("hllc contact u", s.u, u, 1e-14, 1.0 + u.abs());
            // The HLLC flux of a moving contact is the exact one: ρu, ρu² + p, u(E + p) upwind.
            let f = Hllc { speeds }.flux(&gas, &l, &r).unwrap();
            let e = Exact::default().flux(&gas, &l, &r).unwrap();
            for (a, b) in [(f.mass, e.mass), (f.momentum, e.momentum), (f.energy, e.energy)] {
                assert_close("hllc contact flux", a, b, 1e-13, 1.0 + b.abs());
            }
        }
        let s = Hll::default().solve(&gas, &l, &r).unwrap();
        assert_close("hll contact p", s.p, 2.0, 1e-13, 2.0); // p and u of a contact are kept,
        assert_close("hll contact u", s.u, u, 1e-13, 1.0 + u.abs());
        let f = Hll::default().flux(&gas, &l, &r).unwrap();
        if u == 0.0 {
            assert!(f.mass.abs() > 1e-3, "HLL diffuses mass across a stationary contact"); // but the flux is diffusive
        }
    }
}

#[test]
fn wave_speed_estimates_are_ordered_and_pressure_based_ones_mostly_tight() {
    let gas = gas::<f64>(G);
    let mut errors = Vec::new();
    for (l, r) in ensemble::Ensemble::new(gas, 11).take(2000) {
        let e = Exact::default().solve(&gas, &l, &r).unwrap();
        for est in [SpeedEstimate::Davis, SpeedEstimate::Einfeldt, SpeedEstimate::PressureBased] {
            let (sl, sr) = hll::wave_speeds(&gas, &l, &r, est);
            assert!(sl < sr && sl.is_finite() && sr.is_finite(), "{est:?}");
            if est != SpeedEstimate::PressureBased {
                // Davis and Einfeldt speeds include the sound speeds of both states.
                assert!(sl <= l.u() - l.c() && sr >= r.u() + r.c());
            } else {
                let (a, b) = (e.left_speeds.head, e.right_speeds.head);
                errors.push(((sl - a).abs() + (sr - b).abs()) / (b - a));
            }
        }
    }
    // Toro's estimates are close to the exact fastest signals for most problems; they
    // overestimate them where PVRS is poor (density ratios ~1e6 in this ensemble).
    errors.sort_by(f64::total_cmp);
    assert!(errors[errors.len() / 2] < 0.1, "median error {}", errors[errors.len() / 2]);
}

#[test]
fn hll_type_solvers_keep_positive_states() {
    let gas = gas::<f64>(G);
    for (l, r) in ensemble::Ensemble::new(gas, 12).take(5000) {
        for solver in [
            AnySolver::Hll(Hll { speeds: SpeedEstimate::Einfeldt }),
            AnySolver::Hll(Hll::default()),
            AnySolver::Hllc(Hllc::default()),
        ] {
            let s = solver.solve(&gas, &l, &r).unwrap();
            assert!(s.p >= 0.0 && s.rho_left >= 0.0 && s.rho_right >= 0.0);
            assert!(s.u.is_finite() && s.u >= (l.u() - l.c()).min(r.u() - r.c()) * 2.0 - 10.0 * (l.c() + r.c()));
        }
    }
}

#[test]
fn every_flux_is_consistent_and_upwind_when_supersonic() {
    let gas = gas::<f64>(G);
    let w = st(&gas, Side::Left, 1.3, 0.4, 0.7);
    let phys = Flux::euler(&gas, &w.primitive());
    for k in SolverKind::ALL {
        for solver in [k.solver::<f64>()] {
            let f = solver.flux(&gas, &w, &w.with_velocity(w.u())).unwrap();
            for (a, b) in [(f.mass, phys.mass), (f.momentum, phys.momentum), (f.energy, phys.energy)] {
                assert_close("F(U, U) = F(U)", a, b, 1e-14, b.abs() + 1.0);
            }
            // Everything moves right faster than sound: the flux is the left state's.
            let (l, r) = (st(&gas, Side::Left, 1.0, 5.0, 1.0), st(&gas, Side::Right, 0.5, 4.0, 0.4));
            assert_eq!(solver.flux(&gas, &l, &r).unwrap(), Flux::euler(&gas, &l.primitive()), "{k}");
            let (l, r) = (st(&gas, Side::Left, 1.0, -5.0, 1.0), st(&gas, Side::Right, 0.5, -4.0, 0.4));
            assert_eq!(solver.flux(&gas, &l, &r).unwrap(), Flux::euler(&gas, &r.primitive()), "{k}");
        }
    }
}

#[test]
fn exact_flux_is_godunovs_and_fluxes_are_close_to_it() {
    let gas = gas::<f64>(G);
    let (l, r) = (st(&gas, Side::Left, 1.0, 0.0, 1.0), st(&gas, Side::Right, 0.125, 0.0, 0.1));
    let s = Exact::default().solve(&gas, &l, &r).unwrap();
    // ξ = 0 lies in the left star region of Sod's problem.
    let godunov = Flux::euler(&gas, &Primitive { rho: s.rho_left, u: s.u, p: s.p });
    assert_eq!(Exact::default().flux(&gas, &l, &r).unwrap(), godunov);
    // Every approximate flux is of the right sign and within 50 % (HLL, the most diffusive,
    // is 31 % off in the mass flux on this problem).
    for (k, f) in SolverKind::ALL.iter().map(|k| (k, k.solver::<f64>().flux(&gas, &l, &r).unwrap())) {
        assert!((f.mass - godunov.mass).abs() < 0.5 * godunov.mass, "{k}: {f:?} vs {godunov:?}");
        assert!((f.momentum - godunov.momentum).abs() < 0.5 * godunov.momentum, "{k}: {f:?} vs {godunov:?}");
        assert!((f.energy - godunov.energy).abs() < 0.5 * godunov.energy, "{k}: {f:?} vs {godunov:?}");
    }
    // Vacuum: zero flux into the vacuum side from a state at rest expanding into it is the
    // fan's flux at ξ = 0 for every solver.
    let (v, w) = (st(&gas, Side::Left, 0.0, 0.0, 0.0), st(&gas, Side::Right, 1.0, 0.0, 1.0));
    let e = Exact::default().flux(&gas, &v, &w).unwrap();
    for k in SolverKind::ALL {
        assert_eq!(k.solver::<f64>().flux(&gas, &v, &w).unwrap(), e, "{k}");
    }
    assert!(e.mass < 0.0 && e.momentum > 0.0);
}

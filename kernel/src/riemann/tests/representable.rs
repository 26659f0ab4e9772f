//! Solving in the problem's own units (`riemann::scale`): the `f32` problems of issue 16 that
//! every solver used to get wrong, each now answered correctly or with
//! `RiemannError::NotRepresentable`, and the scaled solve equal to the unscaled one.

use super::*;
use crate::riemann::scale::Units;
use proptest::prelude::*;
use std::format;
use std::string::ToString;

/// Every solver in precision `T`.
fn solvers<T: Real>() -> impl Iterator<Item = (SolverKind, AnySolver<T>)> {
    SolverKind::ALL.into_iter().map(|k| (k, k.solver::<T>()))
}

/// Identical states far from 1 (c² = γp/ρ ≈ 6e-47 underflows in `f32`) give that state: every
/// solver used to answer p* = 0. In the problem's units the states are (≈1, 0, ≈1), so p* is
/// p to round-off: exactly for the solvers that claim it, 16ε(1 + G3) relative for the others
/// (TRRS's (p^{G1})^{G3} amplifies the power's rounding by G3 = 4; the fuzzer's bound).
#[test]
fn identical_states_far_from_one_give_that_state_in_f32() {
    let gas = super::gas::<f32>(2.0);
    let s = st(&gas, Side::Left, 7e25, 0.0, 2e-21);
    let t = st(&gas, Side::Right, 7e25, 0.0, 2e-21);
    let tol = 16.0 * f32::EPSILON as f64 * 5.0;
    for (k, solver) in solvers::<f32>() {
        let star = solver.solve(&gas, &s, &t).unwrap();
        assert_close(&format!("{k} p*"), star.p as f64, s.p() as f64, tol, s.p() as f64);
        assert_eq!(star.u, 0.0, "{k}");
        assert_close(&format!("{k} rho*_L"), star.rho_left as f64, 7e25, tol, 7e25);
    }
}

/// A rarefaction to a near vacuum, p* = 2.9e-45 (the smallest `f32` subnormals): ρ*_R ≈ 4.6e-31
/// is representable and must not be 0 (it was: (p*/p_K)^{1/γ} underflowed). How close it can
/// be is set by the conditioning, not by the range: p*^{G1} ∝ c_L + c_R − G7 Δu, a difference
/// 3e-8 times its terms, below `f32`'s ε, so the `f32` star densities are only good to a factor
/// (they come from the same p*^{G1}): within 3× of `f64`'s, and positive.
#[test]
fn near_vacuum_star_densities_are_positive_in_f32() {
    let (l, r) = ((0.008973005, -57.02269, 1.82797524), (2.244237, 31.19503, 31.29649));
    let gas = super::gas::<f32>(1.5);
    let (a, b) = (st(&gas, Side::Left, l.0, l.1, l.2), st(&gas, Side::Right, r.0, r.1, r.2));
    let g64 = super::gas::<f64>(1.5);
    let (a64, b64) = (
        st(&g64, Side::Left, a.rho() as f64, a.u() as f64, a.p() as f64),
        st(&g64, Side::Right, b.rho() as f64, b.u() as f64, b.p() as f64),
    );
    let e = Exact::default().solve(&g64, &a64, &b64).unwrap();
    assert!(e.rho_right > 1e-31 && e.p < 1e-44, "{e:?}");
    for (k, solver) in solvers::<f32>() {
        let s = solver.solve(&gas, &a, &b).unwrap();
        assert_eq!(laws::positivity(&gas, &a, &b, &s), Ok(()), "{k}: {s:?}");
    }
    let s = Exact::default().solve(&gas, &a, &b).unwrap();
    for (got, want) in [(s.rho_left, e.rho_left), (s.rho_right, e.rho_right)] {
        let ratio = got as f64 / want;
        assert!(ratio > 1.0 / 3.0 && ratio < 3.0, "{s:?} against {e:?}");
    }
}

/// A light gas hitting a dense one at 1.4e19 times its sound speed: p* = 6e21 is representable
/// in `f32`, but ρ_L u_R² (4e38) is not in the caller's units, so the exact solver reported an
/// overflow. In the problem's units it is solved (p* to 4ε(1 + G3) relative, u* = −6.3e10 to the
/// rounding ε·|Δu| = 2.4e12 of the velocities it is a difference of); every other solver
/// answers or says NotRepresentable, never Overflow.
#[test]
fn a_fast_collision_is_solved_not_a_false_overflow_in_f32() {
    let gas = super::gas::<f32>(2.0);
    let (a, b) = (st(&gas, Side::Left, 1.0, 0.0, 1.0), st(&gas, Side::Right, 1e-17, -2e19, 1.0));
    let g64 = super::gas::<f64>(2.0);
    let (a64, b64) = (st(&g64, Side::Left, 1.0, 0.0, 1.0), st(&g64, Side::Right, b.rho() as f64, b.u() as f64, 1.0));
    let e = Exact::default().solve(&g64, &a64, &b64).unwrap();
    let s = Exact::default().solve(&gas, &a, &b).unwrap();
    let eps = f32::EPSILON as f64;
    assert_close("p*", s.p as f64, e.p, 4.0 * eps * 5.0, e.p);
    assert_close("u*", s.u as f64, e.u, 4.0 * eps, 2e19);
    for (k, solver) in solvers::<f32>() {
        match solver.solve(&gas, &a, &b) {
            Ok(s) => assert_eq!(laws::finite(&s), Ok(()), "{k}"),
            Err(e @ RiemannError::NotRepresentable(_)) => {
                // (p*, u*) alone says the same as the full solve.
                assert_eq!(solver.pressure_velocity(&gas, &a, &b).unwrap_err(), e, "{k}");
            }
            Err(e) => panic!("{k}: {e}"),
        }
    }
}

/// A shock from p = 2.6e-8 into p = 2e-28 (densities 9e-28, 1e-25) at Δu = 2e10: A_K ≈ 1e25
/// and 1e27 against B_K ≈ 3e-29 and p* ≈ 8e-11 put the terms of the pressure function near the
/// ends of `f32`'s range, and the exact answer broke the residual and the Rankine–Hugoniot
/// conditions. Now p* is `f64`'s to 8ε(1 + G3) relative (G3 = 8.7 for
/// γ = 1.3) and the residual of Toro's pressure function (in `f64`) is at the fuzzer's bound
/// scale, 32ε times its terms.
#[test]
fn a_shock_between_tiny_pressures_is_a_root_in_f32() {
    let gas = super::gas::<f32>(1.3);
    let (a, b) = (st(&gas, Side::Left, 1e-25, 0.0, 2e-28), st(&gas, Side::Right, 9e-28, 2e10, 2.6e-8));
    let (lp, rp) = (laws::widen(&a), laws::widen(&b));
    let g = gas.gamma() as f64;
    let g64 = super::gas::<f64>(g);
    let (a64, b64) = (st(&g64, Side::Left, lp.rho, lp.u, lp.p), st(&g64, Side::Right, rp.rho, rp.u, rp.p));
    let e = Exact::default().solve(&g64, &a64, &b64).unwrap();
    let s = Exact::default().solve(&gas, &a, &b).unwrap();
    let eps = f32::EPSILON as f64;
    assert_close("p*", s.p as f64, e.p, 8.0 * eps * (1.0 + 2.0 * g / (g - 1.0)), e.p);
    let res = laws::residual(g, &lp, &rp, s.p as f64);
    assert!(res.f.abs() <= 32.0 * eps * (res.scale(g) + res.p_df), "{res:?}");
    for (k, solver) in solvers::<f32>() {
        let s = solver.solve(&gas, &a, &b).unwrap();
        assert_eq!(laws::positivity(&gas, &a, &b, &s), Ok(()), "{k}");
    }
}

/// Behind a rarefaction ρ*_K = ρ_K (p*/p_K)^{1/γ}. In the problem's units the lighter side of a
/// large density jump has a tiny ρ'_K, and a p* far below p_K a tiny ratio: their product
/// underflowed to ρ*_K = 0 where the caller's ρ_K times the ratio is a normal number. The two
/// cargo-fuzz findings: `f64`, densities 1e185 apart and p* = 4.5e-260 (ρ*_R ≈ 4e-257, to the
/// rounding of the power, 8ε relative at γ ≈ 1); `f64` again, where p* is 10⁸⁸⁵ below p_K;
/// `f32`, densities 5e20 apart with a subnormal p* (ρ*_L ≈ 1.5e-37) or a tiny
/// ratio on the dense side (ρ*_R ≈ 2.8e-30), where every solver must keep ρ*_K > 0.
#[test]
fn rarefaction_densities_survive_a_density_jump_beyond_the_unit() {
    let gas = super::gas::<f64>(1.0000000000000226);
    let (a, b) = (
        st(&gas, Side::Left, 1.903598566247456e185, 9.030258772691816e-303, 1.4),
        st(&gas, Side::Right, 95.98784, 19.5975, 0.10416668698750436),
    );
    let s = Exact::default().solve(&gas, &a, &b).unwrap();
    assert_eq!(laws::positivity(&gas, &a, &b, &s), Ok(()), "{s:?}");
    let want = b.rho() * (s.p / b.p()).powf(1.0 / gas.gamma());
    assert_close("rho*_R", s.rho_right, want, 8.0 * f64::EPSILON, want);
    // All near 1e16 (the caller's units are used as they are), γ − 1 = 2.2e-14, Δu = 8.7e6 ≈
    // 1e7 c: p* ≈ 2.6e-869 (high-precision root), so p* and ρ*_K are 0 in f64. The iteration
    // in p used to stall at p = 2.7e-308 with ρ*_R = 0, an answer inconsistent with itself;
    // the two-rarefaction closed form, exact here, gives p* = 0.
    let gas = super::gas::<f64>(1.0000000000000222);
    let (a, b) = (
        st(&gas, Side::Left, 1.0844263282377216e16, 1.0843961446969346e16, 1.0696049118447238e16),
        st(&gas, Side::Right, 4.3375845822793736e16, 1.0843961455707782e16, 1.0843388773566408e16),
    );
    let s = Exact::default().solve(&gas, &a, &b).unwrap();
    assert_eq!(laws::positivity(&gas, &a, &b, &s), Ok(()), "{s:?}");
    assert!(s.p < f64::MIN_POSITIVE && s.rho_right < f64::MIN_POSITIVE, "{s:?}");
    let gas = super::gas::<f32>(1.002708984375);
    let near_vacuum = [
        (
            (1.4000421538897285, 1.0000000006111804, 3.051757812500001e-05),
            (7.477082677615861e20, 1.3750004768410387, 0.0),
        ),
        (
            (1.3868583478272853, 1.0000000006111804, 3.051757812500001e-05),
            (7.477082677615861e20, 1.3906254768410387, 281474976882688.0),
        ),
    ];
    for (l, r) in near_vacuum {
        let (a, b) = (st(&gas, Side::Left, l.0, l.1, l.2), st(&gas, Side::Right, r.0, r.1, r.2));
        for (k, solver) in solvers::<f32>() {
            if let Ok(s) = solver.solve(&gas, &a, &b) {
                assert_eq!(laws::positivity(&gas, &a, &b, &s), Ok(()), "{k}: {s:?}");
            }
        }
    }
}

/// Densities 1e60 apart cannot be held by one `f32` computation (K = 42 binades either side of
/// the problem's unit): every solver says so, with the reason; `f64` solves the same problem.
#[test]
fn ratios_beyond_the_domain_are_not_representable_in_f32_but_solved_in_f64() {
    let gas = super::gas::<f32>(1.4);
    let (a, b) = (st(&gas, Side::Left, 1e30, 0.0, 1.0), st(&gas, Side::Right, 1e-30, 0.0, 1.0));
    for (k, solver) in solvers::<f32>() {
        let e = solver.solve(&gas, &a, &b).unwrap_err();
        assert_eq!(e, RiemannError::NotRepresentable(Unrepresentable::DensityRatio), "{k}");
        assert_eq!(solver.pressure_velocity(&gas, &a, &b).unwrap_err(), e, "{k}");
        assert!(e.to_string().contains("not representable in this float type"), "{e}");
    }
    let g64 = super::gas::<f64>(1.4);
    let (a, b) = (st(&g64, Side::Left, 1e30, 0.0, 1.0), st(&g64, Side::Right, 1e-30, 0.0, 1.0));
    for (k, solver) in solvers::<f64>() {
        assert!(solver.solve(&g64, &a, &b).is_ok(), "{k}");
    }
}

/// The units are symmetric in the states, powers of two with an even b − a, and the same for
/// a problem scaled by ρ × 4^i, p × 4^j (shifted by 2i, 2j).
#[test]
fn units_are_symmetric_and_follow_exact_scalings() {
    let gas = super::gas::<f32>(1.4);
    let (a, b) = (st(&gas, Side::Left, 3e20, 1.0, 5e-9), st(&gas, Side::Right, 7e10, -2.0, 0.0));
    let u = Units::of(&a, &b).unwrap();
    assert_eq!((u.pressure - u.density) % 2, 0);
    let (ma, mb) = laws::mirrored(&a, &b);
    assert_eq!(Units::of(&ma, &mb), Some(u));
    let (sa, sb) = laws::scaled(&gas, &a, &b, 4f32.powi(3), 4f32.powi(-5)).unwrap();
    let v = Units::of(&sa, &sb).unwrap();
    assert_eq!((v.density, v.pressure), (u.density + 6, u.pressure - 10));
    let vac = State::new(&gas, Side::Right, 0.0, 0.0, 0.0).unwrap();
    assert_eq!(Units::of(&vac, &vac), None);
}

/// The scaled solve of a problem in the fast path's range, multiplied back, against the
/// direct solve: the scaling is exact (powers of two), but the states' derived quantities
/// (c = √(γp/ρ), the powers of TRRS and of the exact solver) round differently in the two
/// units, and each solver carries that rounding into p* with its own conditioning:
/// - the exact solver and TRRS form p* as a power of a positive base (f(p) = −Δu by Newton,
///   ((c_L + c_R − G7 Δu)/(…))^{G3}): within 64ε(1 + G3) of p* itself, times the conditioning
///   of that base where it is a difference, (c_L + c_R + G7|Δu|)/(c_L + c_R − G7 Δu) (near
///   vacuum generation p* has no relative accuracy: `f32`, γ = 2.52, Δu at 0.996 of the
///   vacuum threshold, p* = 4.655e-7 came 6e-5 apart relative, with a conditioning of 500);
/// - the acoustic solvers (PVRS, TSRS, HLL, HLLC, and ANRS which picks among them) form p*
///   as a weighted sum p_L w_R + p_R w_L − Z Δu, whose terms can cancel to a p* many decades
///   below them (a two-rarefaction problem gave p* = 2.1e-4 from terms of order 1, and
///   scaled and direct solves 2.3e-13 apart relative to p*, 0.2ε of the terms): within
///   64ε(1 + G3) of the largest term, max(p_L, p_R, Z̄|Δu|), Z̄ = (ρ_L c_L + ρ_R c_R)/2.
///
/// u* is within the same factor of the velocity scale |u_L| + |u_R| + c_L + c_R, in both
/// precisions.
fn scaled_equals_unscaled<T: Real>(g: f64, l: (f64, f64, f64), r: (f64, f64, f64)) -> Result<(), TestCaseError> {
    let gas = super::gas::<T>(g);
    let (a, b) = (st(&gas, Side::Left, l.0, l.1, l.2), st(&gas, Side::Right, r.0, r.1, r.2));
    let units = Units::of(&a, &b).unwrap();
    let (sa, sb) = (units.state(&gas, &a).unwrap(), units.state(&gas, &b).unwrap());
    let eps = T::epsilon().as_f64();
    let k = 64.0 * eps * (1.0 + 2.0 * g / (g - 1.0));
    let f = |x: T| x.as_f64();
    let vel = f(a.u()).abs() + f(b.u()).abs() + f(a.c()) + f(b.c());
    let z = 0.5 * (f(a.rho()) * f(a.c()) + f(b.rho()) * f(b.c()));
    let du = f(b.u()) - f(a.u());
    let terms = f(a.p()).max(f(b.p())).max(z * du.abs());
    let (sum, g7) = (f(a.c()) + f(b.c()), 0.5 * (g - 1.0));
    let conditioning = (sum + g7 * du.abs()) / (sum - g7 * du).max(eps * (sum + g7 * du.abs()));
    for (kind, solver) in solvers::<T>() {
        let (Ok(x), Ok(y)) = (solver.solve(&gas, &a, &b), solver.solve(&gas, &sa, &sb)) else {
            continue; // an approximate estimate that overflows does so in both
        };
        let y = units.star(y);
        let (xp, yp) = (x.p.as_f64(), y.p.as_f64());
        let scale = match kind {
            SolverKind::Exact | SolverKind::Trrs => xp.max(yp) * conditioning,
            _ => xp.max(yp).max(terms),
        };
        prop_assert!((xp - yp).abs() <= k * scale + 1e-300, "{kind} p* {xp} {yp}");
        prop_assert!((x.u.as_f64() - y.u.as_f64()).abs() <= k * vel, "{kind} u* {} {}", x.u, y.u);
    }
    Ok(())
}

/// The case CI's random seed found, where TSRS's p* is 5000 times below its terms.
#[test]
fn scaled_solve_of_a_cancelling_tsrs_estimate() {
    let (l, r) = (
        (13.464811442397995, -0.03641083798845286, 0.006549232402791462),
        (1.8357360583622733, 1.6613404302863848, 1.0),
    );
    scaled_equals_unscaled::<f64>(1.4, l, r).unwrap();
    scaled_equals_unscaled::<f32>(1.4, l, r).unwrap();
}

fn state_strategy() -> impl Strategy<Value = (f64, f64, f64)> {
    (-3.0..3.0f64, -3.0..3.0f64, -2.0..2.0f64).prop_map(|(r, p, m)| {
        let (rho, p) = (10f64.powf(r), 10f64.powf(p));
        (rho, m * (1.4 * p / rho).sqrt(), p)
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 512, ..ProptestConfig::default() })]

    #[test]
    fn scaled_solve_equals_unscaled_solve(
        g in prop_oneof![Just(1.4), Just(5.0 / 3.0), 1.05..3.0f64],
        l in state_strategy(),
        r in state_strategy(),
    ) {
        scaled_equals_unscaled::<f64>(g, l, r)?;
        scaled_equals_unscaled::<f32>(g, l, r)?;
    }
}

/// TRRS takes p* = (p*^{G1})^n by multiplications only where G3 is the integer n to the
/// rounding of its formula: γ = 2.99999 (G3 = 3.000005, 42ε from 3 in `f32`) keeps the power, so
/// identical states still give their p* to round-off (it gave 999.989 for p = 1000, the
/// consistency bound 16ε(1 + G3)·p being 7.6e-3).
#[test]
fn trrs_uses_integer_powers_only_for_integer_g3() {
    assert_eq!(IdealGas::new(5.0_f32 / 3.0).unwrap().integer_g3(), Some(5));
    assert_eq!(IdealGas::new(1.4_f32).unwrap().integer_g3(), Some(7));
    assert_eq!(IdealGas::new(2.99999_f32).unwrap().integer_g3(), None);
    let gas = super::gas::<f32>(2.99999);
    let s = st(&gas, Side::Left, 1.0, 0.0, 1000.0);
    let t = st(&gas, Side::Right, 1.0, 0.0, 1000.0);
    let star = Trrs.solve(&gas, &s, &t).unwrap();
    let g3 = 2.0 * 2.99999 / 1.99999;
    assert_close("p*", star.p as f64, 1000.0, 16.0 * f32::EPSILON as f64 * (1.0 + g3), 1000.0);
}

/// Both HLLC speeds round to the flow speeds (f32 velocities of 1e16 against sound speeds of
/// 1e8, below their ulp): m_L = m_R = 0 and S* = 0/0. The cargo-fuzz finding: S* became S_L
/// through `max`, and −S_R in the mirror. Every solver's answer mirrors bit for bit, and HLLC
/// answers (p* = (…)/(m_L − m_R) is 0·∞ there too: without its guard it reported an overflow).
#[test]
fn solvers_mirror_when_the_sound_speeds_are_below_the_velocities_ulp() {
    let gas = super::gas::<f32>(1.0027089843669377);
    let (l, r) = (
        (1.3868583478272853, 1.0843959226400768e16, 1.0843961455707782e16),
        (1.0843961455707782e16, 1.0843961455707782e16, 1.0843961455707782e16),
    );
    let (a, b) = (st(&gas, Side::Left, l.0, l.1, l.2), st(&gas, Side::Right, r.0, r.1, r.2));
    let (ma, mb) = laws::mirrored(&a, &b);
    for (k, solver) in solvers::<f32>() {
        match (solver.solve(&gas, &a, &b), solver.solve(&gas, &ma, &mb)) {
            (Ok(s), Ok(m)) => assert_eq!(laws::mirror_symmetry(&s, &m), Ok(()), "{k}: {s:?} {m:?}"),
            // HLLC answers: S* is the midpoint of S_L = u_L and S_R = u_R, p* the mean pressure.
            (s, m) => assert!(k != SolverKind::Hllc && s.is_err() == m.is_err(), "{k}: {s:?} {m:?}"),
        }
    }
}

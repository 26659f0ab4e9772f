//! Tests of the Sedov solution: published α values and profiles, the Euler equations, the energy
//! in physical space, the special γ, the origin and vacuum edge, and invalid input.

use super::curve::Coefficients;
use super::reference::{KAMM_TIMMES_GAMMA_1_4, XI0_SPHERICAL_GAMMA_5_3};
use super::*;
use crate::exact::quadrature::{Tolerance, integrate};
use std::f64::consts::PI;

fn sedov(gamma: f64, dim: usize) -> Sedov {
    Sedov::new(SedovParams { gamma, dim, ..SedovParams::default() }).unwrap()
}

/// (γ, D) pairs covering every branch: the classic cases, γ near 1, γ = 2 (the ω3 singularity
/// of the plain formulas), large γ, 3D γ = 7 (homologous) and γ > 7 (vacuum).
const CASES: [(f64, usize); 14] = [
    (1.4, 1),
    (1.4, 2),
    (1.4, 3),
    (5.0 / 3.0, 1),
    (5.0 / 3.0, 2),
    (5.0 / 3.0, 3),
    (1.05, 3),
    (2.0, 1),
    (2.0, 3),
    (3.0, 2),
    (12.0, 1),
    (7.0, 3),
    (7.5, 3),
    (20.0, 3),
];

#[test]
fn alpha_matches_kamm_timmes_table_4() {
    // Kamm & Timmes 2007, Table 4 (γ = 1.4; planar one-sided). Their quadrature of the pressure
    // integral is the least accurate part of that table (ExactPack reproduces their planar eval2
    // only to 1e-3), and our integrals are checked independently below (Euler residuals, energy
    // in physical space), so the tolerance is 5e-4 relative; we differ from the table by
    // 3.6e-4 (D = 1), 3.4e-5 (D = 2) and 1.4e-5 (D = 3).
    for (dim, published) in KAMM_TIMMES_GAMMA_1_4 {
        let ours = alpha_with(1.4, dim, PlanarEnergy::OneSided).unwrap();
        assert!(((ours - published) / published).abs() < 5e-4, "D = {dim}: {ours} vs {published}");
    }
    // ExactPack's spherical default E0 = 0.851072 makes r_s = 1 at t = 1 (ρ0 = 1): α = 0.851072.
    assert!((alpha(1.4, 3).unwrap() - 0.851072).abs() < 1e-6);
}

#[test]
fn planar_conventions_differ_by_exactly_two() {
    for gamma in [1.4, 5.0 / 3.0, 3.0] {
        let one = alpha_with(gamma, 1, PlanarEnergy::OneSided).unwrap();
        let two = alpha_with(gamma, 1, PlanarEnergy::TwoSided).unwrap();
        assert_eq!(two, 2.0 * one);
        assert_eq!(alpha(gamma, 1).unwrap(), two);
    }
    // Convention is irrelevant in 2D and 3D.
    assert_eq!(alpha_with(1.4, 3, PlanarEnergy::OneSided).unwrap(), alpha(1.4, 3).unwrap());
    // Two-sided planar γ = 1.4 is ≈ 1.0775 (docs/equations.md §5.3).
    assert!((alpha(1.4, 1).unwrap() - 1.0775).abs() < 1e-4);
}

#[test]
fn alpha_spherical_gamma_five_thirds_matches_xi0() {
    // ξ0 = α^{−1/5} = 1.15167 (six figures, so ±5e-6 in ξ0).
    let xi0 = alpha(5.0 / 3.0, 3).unwrap().powf(-0.2);
    assert!((xi0 - XI0_SPHERICAL_GAMMA_5_3).abs() < 5e-6, "ξ0 = {xi0}");
    assert!((alpha(5.0 / 3.0, 3).unwrap() - 0.4936).abs() < 5e-5);
}

#[test]
fn alpha_is_continuous_across_the_special_gammas() {
    // γ = 2 (regularised exponents) and, in 3D, γ = 7 (standard → homologous → vacuum): α is
    // smooth in γ, so a step of 1e-6 moves it by O(1e-6) relatively, not by O(1).
    for (gamma, dim) in [(2.0, 1), (2.0, 2), (2.0, 3), (7.0, 3)] {
        let below = alpha(gamma - 1e-6, dim).unwrap();
        let at = alpha(gamma, dim).unwrap();
        let above = alpha(gamma + 1e-6, dim).unwrap();
        assert!(((below - at) / at).abs() < 1e-5 && ((above - at) / at).abs() < 1e-5, "{below} {at} {above}");
        // And the central difference agrees with the one-sided ones (smooth, no kink).
        let left = (at - below) / 1e-6;
        let right = (above - at) / 1e-6;
        assert!((left - right).abs() < 1e-3 * left.abs().max(1e-12), "γ = {gamma}, D = {dim}: {left} vs {right}");
    }
    // The homologous solution's α is 4π/450 = 0.0279253.
    assert!((alpha(7.0, 3).unwrap() - 4.0 * PI / 450.0).abs() < 1e-15);
    assert_eq!(sedov(7.0, 3).branch(), SedovBranch::Homologous);
    assert_eq!(sedov(7.5, 3).branch(), SedovBranch::Vacuum);
    assert_eq!(sedov(7.5, 2).branch(), SedovBranch::Standard);
}

/// Kamm & Timmes 2007, Tables 1–3 (γ = 1.4; Kamm 2000 gives the same): rows (λ, V, f, g, h) to
/// four decimals.
const KT_TABLE_PLANAR: [[f64; 5]; 6] = [
    [0.9797, 0.5500, 0.9699, 0.8620, 0.9159],
    [0.8565, 0.5200, 0.8017, 0.3981, 0.6119],
    [0.7029, 0.4950, 0.6263, 0.1823, 0.4661],
    [0.4912, 0.4800, 0.4244, 0.0641, 0.4037],
    [0.2810, 0.4765, 0.2410, 0.0153, 0.3911],
    [0.1040, 0.4762, 0.0891, 0.0013, 0.3900],
];
const KT_TABLE_CYLINDRICAL: [[f64; 5]; 6] = [
    [0.9802, 0.4100, 0.9645, 0.7651, 0.8658],
    [0.9096, 0.3900, 0.8514, 0.3450, 0.5982],
    [0.8094, 0.3720, 0.7226, 0.1415, 0.4545],
    [0.6390, 0.3600, 0.5521, 0.0362, 0.3867],
    [0.4222, 0.3573, 0.3620, 0.0044, 0.3737],
    [0.1000, 0.3571, 0.0857, 0.0000, 0.3729],
];
const KT_TABLE_SPHERICAL: [[f64; 5]; 6] = [
    [0.9913, 0.3300, 0.9814, 0.8388, 0.9116],
    [0.9342, 0.3120, 0.8745, 0.3248, 0.5929],
    [0.8359, 0.2950, 0.7398, 0.0968, 0.4273],
    [0.6788, 0.2870, 0.5844, 0.0174, 0.3732],
    [0.4560, 0.2857, 0.3909, 0.0009, 0.3656],
    [0.1040, 0.2857, 0.0891, 0.0000, 0.3655],
];

#[test]
fn profiles_match_kamm_timmes_tables() {
    // Four printed decimals: the table is within 5e-5 of the truth, plus the same again for
    // their own rounding of λ; 1e-4 absolute.
    for (dim, table) in [(1, KT_TABLE_PLANAR), (2, KT_TABLE_CYLINDRICAL), (3, KT_TABLE_SPHERICAL)] {
        let s = sedov(1.4, dim);
        for [lambda, v, f, g, h] in table {
            let p = s.similarity(lambda).unwrap();
            for (name, ours, theirs) in [("V", p.v_sedov, v), ("f", p.f, f), ("g", p.g, g), ("h", p.h, h)] {
                assert!((ours - theirs).abs() <= 1e-4, "D = {dim}, λ = {lambda}: {name} = {ours} vs {theirs}");
            }
        }
    }
}

#[test]
fn profile_satisfies_the_euler_equations() {
    // Independent of Kamm & Timmes: central differences of the returned ρ, v, p in r and t must
    // satisfy mass, momentum and entropy conservation,
    //   ρ_t + (ρv)_r + (D−1) ρv/r = 0,  v_t + v v_r + p_r/ρ = 0,  (∂_t + v ∂_r)(ln p − γ ln ρ) = 0.
    // Steps of 1e-5 r_s give truncation ~1e-10 and rounding ~1e-11 relative to the largest term;
    // the bound 1e-6 leaves room, while a wrong exponent gives O(1e-2) or more. Points where
    // g < 1e-3 are skipped: there p_r/ρ is a difference of nearly equal pressures over a tiny
    // density.
    for (gamma, dim) in CASES {
        let s = sedov(gamma, dim);
        let t = 0.7;
        let rs = s.shock_radius(t).unwrap();
        let (hr, ht) = (1e-5 * rs, 1e-5 * t);
        let at = |r: f64, t: f64| s.state(r, t).unwrap();
        let mut checked = 0;
        for i in 1..40 {
            let r = rs * (1.0 - 0.99 * (i as f64 / 40.0).powi(2));
            if s.similarity(r / rs).unwrap().g < 1e-3 || s.similarity((r - hr) / rs).unwrap().g < 1e-3 {
                continue;
            }
            let c = at(r, t);
            let (rp, rm, tp, tm) = (at(r + hr, t), at(r - hr, t), at(r, t + ht), at(r, t - ht));
            let d_r = |f: fn(&SedovState) -> f64| (f(&rp) - f(&rm)) / (2.0 * hr);
            let d_t = |f: fn(&SedovState) -> f64| (f(&tp) - f(&tm)) / (2.0 * ht);
            let sg = |st: &SedovState, g: f64| st.p.ln() - g * st.rho.ln();
            let ent_t = (sg(&tp, gamma) - sg(&tm, gamma)) / (2.0 * ht);
            let ent_r = (sg(&rp, gamma) - sg(&rm, gamma)) / (2.0 * hr);
            let equations = [
                [d_t(|s| s.rho), d_r(|s| s.rho * s.v), (dim as f64 - 1.0) * c.rho * c.v / r],
                [d_t(|s| s.v), c.v * d_r(|s| s.v), d_r(|s| s.p) / c.rho],
                [ent_t, c.v * ent_r, 0.0],
            ];
            for (k, terms) in equations.iter().enumerate() {
                let scale: f64 = terms.iter().map(|x| x.abs()).sum();
                let residual = terms.iter().sum::<f64>().abs() / scale;
                assert!(
                    residual < 1e-6,
                    "γ = {gamma}, D = {dim}, r/r_s = {}: equation {k} residual {residual}",
                    r / rs
                );
            }
            checked += 1;
        }
        assert!(checked >= 5, "γ = {gamma}, D = {dim}: only {checked} points checked");
    }
}

#[test]
fn energy_in_physical_space_equals_e() {
    // ∫ (½ρv² + p/(γ−1)) dV over the profile at time t, with dV = σ r^(D−1) dr, integrated in r
    // through `state` (root finding at every node) rather than along the curve: equal to E to
    // 1e-6 (the quadrature is asked for 1e-10).
    let tol = Tolerance { abs: 0.0, rel: 1e-10, max_intervals: 4000 };
    for (gamma, dim) in CASES {
        for (energy, rho0, t) in [(1.0, 1.0, 1.0), (3.5, 0.2, 0.05)] {
            let s = Sedov::new(SedovParams { gamma, dim, energy, rho0, ..SedovParams::default() }).unwrap();
            let rs = s.shock_radius(t).unwrap();
            let sigma = [2.0, 2.0 * PI, 4.0 * PI][dim - 1];
            let density = |r: f64| {
                let st = s.state(r, t).unwrap();
                sigma * r.powi(dim as i32 - 1) * (0.5 * st.rho * st.v * st.v + st.p / (gamma - 1.0))
            };
            let total = integrate(density, 0.0, rs, tol).unwrap().value;
            assert!((total / energy - 1.0).abs() < 1e-6, "γ = {gamma}, D = {dim}: {total} vs {energy}");
        }
    }
}

#[test]
fn one_sided_planar_energy_is_half_the_slab() {
    // OneSided: the energy in x > 0 alone equals E.
    let s = Sedov::new(SedovParams { gamma: 1.4, dim: 1, planar: PlanarEnergy::OneSided, ..SedovParams::default() })
        .unwrap();
    let rs = s.shock_radius(1.0).unwrap();
    let density = |x: f64| {
        let st = s.state(x, 1.0).unwrap();
        0.5 * st.rho * st.v * st.v + st.p / 0.4
    };
    let e = integrate(density, 0.0, rs, Tolerance { rel: 1e-10, ..Tolerance::default() }).unwrap().value;
    assert!((e - 1.0).abs() < 1e-6, "{e}");
}

#[test]
fn post_shock_state_satisfies_the_jump_conditions() {
    for (gamma, dim) in CASES {
        let s = Sedov::new(SedovParams { gamma, dim, energy: 2.0, rho0: 0.5, ..SedovParams::default() }).unwrap();
        let t = 0.3;
        let rs = s.shock_radius(t).unwrap();
        // ṙ_s by a central difference of r_s(t), not from the formula.
        let speed =
            (s.shock_radius(t * (1.0 + 1e-6)).unwrap() - s.shock_radius(t * (1.0 - 1e-6)).unwrap()) / (2e-6 * t);
        let post = s.post_shock(t).unwrap();
        let rho0 = 0.5;
        let close = |a: f64, b: f64, tol: f64| (a - b).abs() <= tol * b.abs();
        assert!(close(post.rho, rho0 * (gamma + 1.0) / (gamma - 1.0), 1e-14));
        assert!(close(post.v, 2.0 * speed / (gamma + 1.0), 1e-8));
        assert!(close(post.p, 2.0 * rho0 * speed * speed / (gamma + 1.0), 1e-8));
        // Rankine–Hugoniot across the shock (frame moving at ṙ_s, cold ambient gas):
        // mass, momentum and energy fluxes are continuous.
        let w = speed - post.v;
        assert!(close(post.rho * w, rho0 * speed, 1e-8));
        assert!(close(post.p + post.rho * w * w, rho0 * speed * speed, 1e-8));
        let h2 = gamma / (gamma - 1.0) * post.p / post.rho + 0.5 * w * w;
        assert!(close(h2, 0.5 * speed * speed, 1e-8));
        // The profile just inside the shock tends to that state (profile slopes are O(10–100)
        // in λ, so 1e-9 inside gives ≤ 1e-6).
        let inside = s.state(rs * (1.0 - 1e-9), t).unwrap();
        for (a, b) in [(inside.rho, post.rho), (inside.v, post.v), (inside.p, post.p), (inside.u, post.u)] {
            assert!(close(a, b, 1e-6), "γ = {gamma}, D = {dim}: {a} vs {b}");
        }
        // At r = r_s exactly (λ = 1, every x_i = 1): the post-shock state up to rounding.
        let at = s.state(rs, t).unwrap();
        for (a, b) in [(at.rho, post.rho), (at.v, post.v), (at.p, post.p), (at.u, post.u)] {
            assert!(close(a, b, 1e-14), "{a} vs {b}");
        }
        // Just outside: ambient.
        let outside = s.state(rs * (1.0 + 1e-12), t).unwrap();
        assert_eq!(outside, SedovState { rho: rho0, v: 0.0, p: 0.0, u: 0.0 });
    }
}

#[test]
fn behaviour_at_the_origin() {
    for (gamma, dim) in CASES {
        let s = sedov(gamma, dim);
        let centre = s.similarity(0.0).unwrap();
        let near = s.similarity(1e-3).unwrap();
        match s.branch() {
            SedovBranch::Standard => {
                // ρ → 0 (g ∝ x2^α3 with α3 > 0), p finite and positive, u → +∞, v ∝ r with
                // V → V0 = 2/((D+2)γ).
                assert_eq!(centre.g, 0.0);
                assert!(centre.h.is_finite() && centre.h > 0.0);
                assert_eq!(centre.h_over_g, f64::INFINITY);
                assert!((near.h / centre.h - 1.0).abs() < 1e-3, "p is flat at the centre");
                let v0 = 2.0 / ((dim as f64 + 2.0) * gamma);
                assert!((centre.v_sedov - v0).abs() < 1e-15 && (near.v_sedov - v0).abs() < 1e-6);
                // f = x1 λ with x1 → aV0 = (γ+1)/(2γ).
                assert!((near.f / 1e-3 - (gamma + 1.0) / (2.0 * gamma)).abs() < 1e-5);
                // ρ ∝ r^(D/(γ−1)) near the centre (g ∝ x2^α3 and λ ∝ x2^−α2).
                let nearer = s.similarity(1e-4).unwrap();
                let slope = (near.g / nearer.g).ln() / 10f64.ln();
                let expected = dim as f64 / (gamma - 1.0);
                assert!((slope / expected - 1.0).abs() < 1e-4, "γ = {gamma}, D = {dim}: {slope} vs {expected}");
            }
            SedovBranch::Homologous => {
                assert_eq!((centre.f, centre.g, centre.h), (0.0, 0.0, 0.0));
                assert!((near.g - 1e-3).abs() < 1e-15 && (near.h - 1e-9).abs() < 1e-20);
            }
            SedovBranch::Vacuum => {
                let edge = s.vacuum_radius_fraction();
                assert!(edge > 0.01 && edge < 0.5, "λ* = {edge}");
                assert_eq!((centre.g, centre.h), (0.0, 0.0));
                // g and h vanish continuously at the vacuum edge: g ∝ x4^α5 ∝ (λ − λ*)^α5 with
                // α5 = 2/(γ−2), h ∝ (λ − λ*)^(1+α5).
                let a = s.similarity(edge + 1e-7).unwrap();
                let b = s.similarity(edge + 1e-8).unwrap();
                let slope_g = (a.g / b.g).ln() / 10f64.ln();
                let slope_h = (a.h / b.h).ln() / 10f64.ln();
                let a5 = 2.0 / (gamma - 2.0);
                assert!((slope_g - a5).abs() < 1e-3 && (slope_h - 1.0 - a5).abs() < 1e-3, "{slope_g} {slope_h}");
                // The edge is a particle path: it moves at λ* ṙ_s, so f(λ*) = λ* (γ+1)/2.
                let at_edge = s.similarity(edge).unwrap();
                assert!((at_edge.f / (edge * (gamma + 1.0) / 2.0) - 1.0).abs() < 1e-10, "{at_edge:?}");
                let st = s.state(0.5 * edge * s.shock_radius(1.0).unwrap(), 1.0).unwrap();
                assert_eq!(st, SedovState { rho: 0.0, v: 0.0, p: 0.0, u: 0.0 });
            }
        }
    }
}

#[test]
fn profile_is_finite_and_continuous() {
    // Never NaN on [0, 1]; and, away from the end points where g is only Hölder continuous
    // (g ∝ λ^(D/(γ−1)) at the centre, ∝ (λ − λ*)^α5 at a vacuum edge: tested in
    // `behaviour_at_the_origin`), the largest change between neighbouring samples halves when
    // the spacing halves (a jump would not shrink).
    for (gamma, dim) in CASES {
        let s = sedov(gamma, dim);
        let lo = s.vacuum_radius_fraction() + 0.02;
        let max_step = |n: usize| {
            let mut worst = [0.0f64; 3];
            let mut previous: Option<SimilarityPoint> = None;
            for i in 0..=n {
                let p = s.similarity(i as f64 / n as f64).unwrap();
                if p.lambda < lo {
                    continue;
                }
                for x in [p.v_sedov, p.f, p.g, p.h] {
                    assert!(x.is_finite(), "γ = {gamma}, D = {dim}, λ = {}: {p:?}", p.lambda);
                }
                assert!(!p.h_over_g.is_nan());
                if let Some(q) = previous {
                    for (k, (a, b)) in [(p.f, q.f), (p.g, q.g), (p.h, q.h)].into_iter().enumerate() {
                        worst[k] = worst[k].max((a - b).abs());
                    }
                }
                previous = Some(p);
            }
            worst
        };
        let (coarse, fine) = (max_step(2000), max_step(4000));
        for k in 0..3 {
            let ratio = fine[k] / coarse[k];
            assert!(ratio > 0.35 && ratio < 0.65, "γ = {gamma}, D = {dim}, field {k}: {coarse:?} → {fine:?}");
        }
    }
}

#[test]
fn lambda_is_monotone_along_the_standard_curve() {
    // d ln λ / d ln s > 0 from the origin to the shock, so the λ → s inversion is unique.
    for gamma in [1.001, 1.1, 1.4, 5.0 / 3.0, 1.99, 2.0, 2.5, 4.0, 6.99, 50.0] {
        for dim in 1..=3 {
            let c = Coefficients::new(gamma, dim).unwrap();
            if c.branch() != SedovBranch::Standard {
                continue;
            }
            for i in 0..=1000 {
                let u = c.ln_s2 - 60.0 * (i as f64 / 1000.0).powi(2);
                let p = c.standard(u);
                assert!(p.dln_lambda > 0.0, "γ = {gamma}, D = {dim}, ln s = {u}");
            }
            // Round trip λ → ln s → λ: exact up to the rounding of ln s, amplified by the slope.
            for lambda in [1e-12, 1e-3, 0.2, 0.77, 0.999_999] {
                let u = c.solve_standard(f64::ln(lambda));
                let p = c.standard(u);
                let bound = 4.0 * f64::EPSILON * (1.0 + p.dln_lambda * u.abs());
                assert!((p.ln_lambda - lambda.ln()).abs() <= bound, "γ = {gamma}, D = {dim}, λ = {lambda}");
            }
        }
    }
}

#[test]
fn scaling_with_energy_density_and_time() {
    let s = Sedov::new(SedovParams { gamma: 1.4, dim: 2, energy: 5.0, rho0: 2.0, ..SedovParams::default() }).unwrap();
    let rs = s.shock_radius(0.4).unwrap();
    assert!((rs - (5.0 * 0.16 / (s.alpha() * 2.0)).powf(0.25)).abs() < 1e-14);
    assert!((s.shock_speed(0.4).unwrap() - 0.5 * rs / 0.4).abs() < 1e-14);
    // Self-similarity: ρ(λ r_s(t), t) is the same at every t.
    let a = s.state(0.6 * s.shock_radius(0.1).unwrap(), 0.1).unwrap();
    let b = s.state(0.6 * s.shock_radius(2.0).unwrap(), 2.0).unwrap();
    assert!((a.rho - b.rho).abs() < 1e-12 * a.rho);
}

#[test]
fn ambient_pressure_is_used_outside_only() {
    let s = Sedov::new(SedovParams { ambient_pressure: 1e-5, ..SedovParams::default() }).unwrap();
    let out = s.state(10.0, 1.0).unwrap();
    assert_eq!((out.rho, out.v, out.p), (1.0, 0.0, 1e-5));
    assert!((out.u - 1e-5 / (2.0 / 3.0)).abs() < 1e-20);
    assert_eq!(s.alpha(), sedov(5.0 / 3.0, 3).alpha());
}

#[test]
fn invalid_input_is_a_typed_error() {
    let ok = SedovParams::default();
    let new = |p: SedovParams| Sedov::new(p).unwrap_err();
    for g in [1.0, 0.5, -2.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(new(SedovParams { gamma: g, ..ok }), SedovError::InvalidGamma(_)));
        assert!(matches!(alpha(g, 3), Err(SedovError::InvalidGamma(_))));
    }
    for d in [0, 4, 7] {
        assert_eq!(new(SedovParams { dim: d, ..ok }), SedovError::InvalidDimension(d));
    }
    for e in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(new(SedovParams { energy: e, ..ok }), SedovError::InvalidEnergy(_)));
    }
    for r in [0.0, -1.0, f64::NAN] {
        assert!(matches!(new(SedovParams { rho0: r, ..ok }), SedovError::InvalidDensity(_)));
    }
    assert!(matches!(new(SedovParams { ambient_pressure: -1.0, ..ok }), SedovError::InvalidAmbientPressure(_)));
    let s = Sedov::new(ok).unwrap();
    for t in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        assert!(matches!(s.state(0.1, t), Err(SedovError::InvalidTime(_))));
        assert!(matches!(s.shock_radius(t), Err(SedovError::InvalidTime(_))));
        assert!(matches!(s.post_shock(t), Err(SedovError::InvalidTime(_))));
    }
    for r in [-1e-9, f64::NAN, f64::INFINITY] {
        assert!(matches!(s.state(r, 1.0), Err(SedovError::InvalidRadius(_))));
    }
    for l in [-0.1, 1.1, f64::NAN] {
        assert!(matches!(s.similarity(l), Err(SedovError::InvalidLambda(_))));
    }
}

#[test]
fn never_nan_over_a_sweep_of_gamma_and_lambda() {
    // γ from 1 + 1e-6 to 1e6 (log-spaced), every D, λ from the smallest subnormal to 1: every
    // field finite (u may be +∞ only where ρ underflows to 0), g, h ≥ 0, g ≤ 1.
    let lambdas = [0.0, 5e-324, 1e-300, 1e-100, 1e-20, 1e-8, 1e-3, 0.1, 0.5, 0.9, 1.0 - 1e-12, 1.0 - 1e-16, 1.0];
    for i in 0..=36 {
        let gamma = 1.0 + 10f64.powf(-6.0 + i as f64 / 3.0);
        for dim in 1..=3 {
            let s = sedov(gamma, dim);
            for &lambda in &lambdas {
                let p = s.similarity(lambda).unwrap();
                assert!(
                    p.v_sedov.is_finite() && p.f.is_finite() && p.g.is_finite() && p.h.is_finite(),
                    "γ = {gamma}, D = {dim}, {p:?}"
                );
                assert!(p.f >= 0.0 && p.g >= 0.0 && p.h >= 0.0 && p.h_over_g >= 0.0, "γ = {gamma}, D = {dim}, {p:?}");
                assert!(p.h_over_g.is_finite() || p.g == 0.0, "γ = {gamma}, D = {dim}, {p:?}");
                // ρ peaks at the shock. (f can exceed 1 in the vacuum branch: the shell's inner
                // edge moves at λ* ṙ_s, faster than v2 = 2ṙ_s/(γ+1) for large γ.)
                assert!(p.g <= 1.0 + 1e-12, "γ = {gamma}, D = {dim}, {p:?}");
                if s.branch() == SedovBranch::Standard {
                    assert!(p.f <= 1.0 + 1e-12, "γ = {gamma}, D = {dim}, {p:?}");
                }
            }
            let st = s.state(0.0, 1.0).unwrap();
            assert!(st.rho.is_finite() && st.p.is_finite() && st.v.is_finite() && !st.u.is_nan());
        }
    }
}

#[test]
fn extreme_scales_are_errors_not_nans() {
    let huge = Sedov::new(SedovParams { energy: 1e300, rho0: 1e-300, ..SedovParams::default() }).unwrap();
    assert!(matches!(huge.state(0.5, 1e300), Err(SedovError::Unrepresentable { .. })));
    let tiny = Sedov::new(SedovParams { energy: 1e-300, rho0: 1e300, ..SedovParams::default() }).unwrap();
    assert!(matches!(tiny.state(0.0, 1e-300), Err(SedovError::Unrepresentable { .. })));
    // Large but representable: fine.
    let big = Sedov::new(SedovParams { energy: 1e40, ..SedovParams::default() }).unwrap();
    let st = big.state(0.0, 1.0).unwrap();
    assert!(st.p.is_finite() && st.p > 0.0);
}

#[test]
fn state_at_a_position_projects_the_velocity() {
    let s = sedov(5.0 / 3.0, 3);
    let rs = s.shock_radius(1.0).unwrap();
    let centre = [0.5, 0.5, 0.5];
    let x = [0.5 + 0.6 * rs * 0.6, 0.5 + 0.6 * rs * 0.8, 0.5];
    let (st, v) = s.state_at(x, centre, 1.0).unwrap();
    let radial = s.state(0.6 * rs, 1.0).unwrap();
    assert!((st.rho - radial.rho).abs() < 1e-12 * radial.rho);
    assert!((v[0] - 0.6 * radial.v).abs() < 1e-12 && (v[1] - 0.8 * radial.v).abs() < 1e-12 && v[2] == 0.0);
    let (_, v0) = s.state_at(centre, centre, 1.0).unwrap();
    assert_eq!(v0, [0.0; 3]);
    // Planar: only the x coordinate.
    let p = sedov(1.4, 1);
    let (st, v) = p.state_at([-0.1], [0.0], 1.0).unwrap();
    assert!(v[0] < 0.0 && (v[0] + st.v).abs() < 1e-15, "the flow moves away from the plane on both sides");
}

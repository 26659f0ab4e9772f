//! Run-time selection, the reference tables' helpers and the ensemble.

use super::*;

struct Check<'a> {
    gas: &'a IdealGas<f64>,
    l: State<f64>,
    r: State<f64>,
    kind: SolverKind,
}

impl SolverVisitor<f64> for Check<'_> {
    type Output = ();
    fn visit<S: RiemannSolver<f64>>(self, s: S) {
        assert_eq!(S::NAME, self.kind.name());
        let any = self.kind.solver::<f64>();
        assert_eq!(any.kind(), self.kind);
        assert_eq!(s.solve(self.gas, &self.l, &self.r), any.solve(self.gas, &self.l, &self.r));
        assert_eq!(s.flux(self.gas, &self.l, &self.r), any.flux(self.gas, &self.l, &self.r));
        // The pair-loop fast path gives solve's (p*, u*) bit for bit.
        let full = s.solve(self.gas, &self.l, &self.r).map(|x| (x.p, x.u));
        assert_eq!(s.pressure_velocity(self.gas, &self.l, &self.r), full, "{}", S::NAME);
        assert_eq!(any.pressure_velocity(self.gas, &self.l, &self.r), full);
    }
}

#[test]
fn names_parse_and_any_solver_matches_the_concrete_one() {
    let gas = gas::<f64>(1.4);
    // The ensemble, plus the special cases (vacuum generation, a vacuum side, cold states).
    let special = [
        (st(&gas, Side::Left, 1.0, -10.0, 1.0), st(&gas, Side::Right, 1.0, 10.0, 1.0)),
        (st(&gas, Side::Left, 0.0, 0.0, 0.0), st(&gas, Side::Right, 1.0, 0.0, 1.0)),
        (st(&gas, Side::Left, 1.0, 1.0, 0.0), st(&gas, Side::Right, 1.0, -1.0, 0.0)),
    ];
    for (l, r) in ensemble::Ensemble::new(gas, 3).take(500).chain(special) {
        for kind in SolverKind::ALL {
            assert_eq!(kind.name().parse::<SolverKind>(), Ok(kind));
            assert_eq!(std::format!("{kind}"), kind.name());
            assert_eq!(AnySolver::<f64>::from(kind), kind.solver());
            kind.visit(Check { gas: &gas, l, r, kind });
        }
    }
    assert_eq!("roe".parse::<SolverKind>().unwrap_err().expected, SolverKind::NAMES);
    assert_eq!(<AnySolver<f64> as RiemannSolver<f64>>::NAME, "any");
    assert_eq!(AnySolver::<f32>::default().kind(), SolverKind::Exact);
    let names: std::collections::BTreeSet<_> = SolverKind::ALL.iter().map(|k| k.name()).collect();
    assert_eq!(names.len(), 7);
}

#[test]
fn ensemble_is_seeded_valid_without_vacuum_and_mixed() {
    let gas = gas::<f64>(1.4);
    let a: Vec<_> = ensemble::Ensemble::new(gas, 42).take(20000).collect();
    let b: Vec<_> = ensemble::Ensemble::new(gas, 42).take(20000).collect();
    assert_eq!(a, b);
    assert_ne!(a[..10], ensemble::Ensemble::new(gas, 43).take(10).collect::<Vec<_>>()[..]);
    let mut counts = std::collections::BTreeMap::new();
    for (l, r) in &a {
        assert!(l.rho() >= 1e-3 && l.rho() <= 1e3 && r.p() >= 1e-3 && r.p() <= 1e3);
        assert!(r.u() - l.u() < gas.g4 * (l.c() + r.c()), "vacuum generated");
        let s = Exact::default().solve(&gas, l, r).unwrap();
        *counts.entry((s.left_wave.name(), s.right_wave.name())).or_insert(0usize) += 1;
    }
    // Two rarefactions ~16 %, one of each ~55 %, two shocks ~29 % (documented).
    let frac = |w| counts.get(&w).copied().unwrap_or(0) as f64 / a.len() as f64;
    let rr = frac(("rarefaction", "rarefaction"));
    let ss = frac(("shock", "shock"));
    assert!((0.12..0.20).contains(&rr) && (0.25..0.33).contains(&ss), "{counts:?}");
    // The same problems in f32 (rounded once).
    let g32 = super::gas::<f32>(1.4);
    for ((l, _), (l32, _)) in a.iter().zip(ensemble::Ensemble::new(g32, 42)).take(100) {
        assert_eq!(l32.rho(), l.rho() as f32);
        assert_eq!(l32.p(), l.p() as f32);
    }
    // γ > 1.5 lowers the Mach range so that no vacuum forms.
    let g3 = super::gas::<f64>(3.0);
    for (l, r) in ensemble::Ensemble::new(g3, 1).take(10000) {
        assert!(r.u() - l.u() < g3.g4 * (l.c() + r.c()));
    }
}

#[test]
fn tabulated_helpers() {
    use reference::Tabulated;
    let t = Tabulated { value: 0.30313, decimals: 5 };
    assert_eq!(t.unit(), 1e-5);
    assert!(t.agrees(0.303134) && t.agrees(0.303125) && !t.agrees(0.303136));
}

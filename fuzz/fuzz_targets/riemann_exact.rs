//! The exact Riemann solver on arbitrary (γ, ρ, u, p) pairs, in f64 and f32: invalid input
//! gives a typed error from the constructors, valid input a finite answer that obeys the
//! laws checked bit for bit (mirror symmetry, p* ≥ 0, ρ* ≥ 0) or an error, never a panic.
#![no_main]

use gdisph_kernel::riemann::laws;
use gdisph_kernel::riemann::{Exact, RiemannSolver, Side, State};
use gdisph_kernel::{IdealGas, Real};
use libfuzzer_sys::fuzz_target;

include!("common.rs");

fn check<T: Real>(v: &[f64]) {
    let Ok(gas) = IdealGas::new(T::lit(v[0])) else { return };
    let Ok(l) = State::new(&gas, Side::Left, T::lit(v[1]), T::lit(v[2]), T::lit(v[3])) else { return };
    let Ok(r) = State::new(&gas, Side::Right, T::lit(v[4]), T::lit(v[5]), T::lit(v[6])) else { return };
    let solver = Exact::<T>::default();
    let Ok(s) = solver.solve(&gas, &l, &r) else { return };
    assert_eq!(laws::finite(&s), Ok(()), "{s:?}");
    assert!(s.p >= T::zero() && s.rho_left >= T::zero() && s.rho_right >= T::zero(), "{s:?}");
    // ρ* > 0 behind a wave into gas at p* > 0 (unless it is below the smallest normal number):
    // in f32 too, where it used to underflow next to a vacuum.
    assert_eq!(laws::positivity(&gas, &l, &r, &s), Ok(()), "{s:?}");
    let (ml, mr) = laws::mirrored(&l, &r);
    // (Solved, or not representable, exactly when the problem is: the units are symmetric.)
    let m = solver.solve(&gas, &ml, &mr).expect("the mirrored problem is solved when the problem is");
    assert_eq!(laws::mirror_symmetry(&s, &m), Ok(()));
}

fuzz_target!(|data: &[u8]| {
    let Some((selector, v)) = decode(data, 7) else { return };
    if selector & 1 == 0 { check::<f64>(&v) } else { check::<f32>(&v) }
});

//! The case generator: a documented, seeded mix of distributions of Riemann problems (see the
//! module documentation of [`super`] for the table).

use gdisph_kernel::riemann::ensemble::SplitMix64;

/// Which distribution a case was drawn from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Family {
    /// ρ, p log-uniform in 10^[−3, 3], |u| ≤ 2c (the benchmark ensemble's range).
    Moderate,
    /// ρ, p log-uniform in 10^[−10, 10], |u| ≤ 4c.
    Wide,
    /// ρ, p log-uniform in 10^[−30, 30], |u| ≤ 4c (mostly not representable in `f32`).
    Extreme,
    /// Pressure ratios 10^[3, 12] at nearly rest: a strong shock into the low-pressure side.
    StrongShock,
    /// Two streams colliding at 1 to 300 times c_L + c_R: two strong shocks.
    Collision,
    /// u_R − u_L = t·2(c_L + c_R)/(γ − 1), t ∈ [0.3, 0.99]: two strong rarefactions.
    StrongRarefaction,
    /// t = 1 − 10^[−12, −1.5]: rarefactions to nearly vacuum, p* ≪ p_L, p_R.
    NearVacuum,
    /// t = 1 + 10^[−12, 0.5]: a vacuum is generated between the two states.
    VacuumGeneration,
    /// A vacuum state (ρ = p = 0) on one side or both.
    VacuumState,
    /// A cold state (p = 0, ρ > 0) on one side or both.
    Cold,
    /// Identical states.
    Equal,
    /// States that differ by 10^[−15, −3] relative in each variable.
    TinyDifference,
    /// An isolated contact: p_L = p_R, u_L = u_R, densities 10^[−6, 6].
    Contact,
}

impl Family {
    /// The family's index in [`FAMILIES`] (the order of the declaration).
    pub fn index(self) -> usize {
        self as usize
    }

    /// The family's name in reports.
    pub fn name(self) -> &'static str {
        match self {
            Family::Moderate => "moderate",
            Family::Wide => "wide",
            Family::Extreme => "extreme",
            Family::StrongShock => "strong-shock",
            Family::Collision => "collision",
            Family::StrongRarefaction => "strong-rarefaction",
            Family::NearVacuum => "near-vacuum",
            Family::VacuumGeneration => "vacuum-generation",
            Family::VacuumState => "vacuum-state",
            Family::Cold => "cold",
            Family::Equal => "equal",
            Family::TinyDifference => "tiny-difference",
            Family::Contact => "contact",
        }
    }
}

/// The families with their weights in thousandths (they add up to 1000).
pub const FAMILIES: [(Family, u32); 13] = [
    (Family::Moderate, 150),
    (Family::Wide, 200),
    (Family::Extreme, 50),
    (Family::StrongShock, 80),
    (Family::Collision, 80),
    (Family::StrongRarefaction, 80),
    (Family::NearVacuum, 60),
    (Family::VacuumGeneration, 40),
    (Family::VacuumState, 30),
    (Family::Cold, 40),
    (Family::Equal, 50),
    (Family::TinyDifference, 100),
    (Family::Contact, 40),
];

/// The adiabatic indices drawn from the set (half of the cases; the other half draw γ − 1
/// log-uniformly from [1e-3, 4]).
pub const GAMMAS: [f64; 9] = [1.4, 5.0 / 3.0, 4.0 / 3.0, 1.3, 1.2, 1.1, 1.5, 2.0, 3.0];

/// One fuzz case: a Riemann problem in `f64` (rounded to the precision under test by the
/// checks) and the parameters of its Galilean and scaling checks.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Case {
    /// The case's index (its counter in the stream of the seed).
    pub index: u64,
    /// The distribution it was drawn from.
    pub family: Family,
    /// γ.
    pub gamma: f64,
    /// The left state (ρ, u, p).
    pub left: [f64; 3],
    /// The right state (ρ, u, p).
    pub right: [f64; 3],
    /// The Galilean shift w in units of c_L + c_R (of 1 + |u_L| + |u_R| for two cold or
    /// vacuum states), in [−10, 10].
    pub shift: f64,
    /// The scaling exponents (i, j): ρ → 4^i ρ, p → 4^j p, u → 2^(j−i) u, each in [−5, 5].
    pub scale: (i32, i32),
}

/// The SplitMix64 output function (Steele, Lea & Flood 2014): a bijective 64-bit mixer.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

/// The generator of case `k` of `seed`: SplitMix64 started from mix(mix(seed) ⊕ k), so that
/// every case is a function of (seed, k) alone, whatever the thread that draws it.
fn stream(seed: u64, k: u64) -> SplitMix64 {
    SplitMix64::new(mix(mix(seed.wrapping_add(0x9e37_79b9_7f4a_7c15)) ^ k))
}

/// 10^x for x uniform in [a, b).
fn decades(rng: &mut SplitMix64, a: f64, b: f64) -> f64 {
    10f64.powf(rng.uniform(a, b))
}

/// c = √(γp/ρ) (0 for a vacuum).
fn sound(g: f64, rho: f64, p: f64) -> f64 {
    if rho > 0.0 { (g * p / rho).sqrt() } else { 0.0 }
}

/// A state with ρ, p log-uniform over ±`d` decades and u = a·c, a uniform in [−m, m].
fn state(rng: &mut SplitMix64, g: f64, d: f64, m: f64) -> [f64; 3] {
    let rho = decades(rng, -d, d);
    let p = decades(rng, -d, d);
    [rho, rng.uniform(-m, m) * sound(g, rho, p), p]
}

/// A random sign.
fn sign(rng: &mut SplitMix64) -> f64 {
    if rng.next_u64() & 1 == 0 { -1.0 } else { 1.0 }
}

/// Two moderate states whose velocities are set so that u_R − u_L = t·2(c_L + c_R)/(γ − 1),
/// around a common velocity of up to c_L + c_R.
fn expansion(rng: &mut SplitMix64, g: f64, t: f64) -> ([f64; 3], [f64; 3]) {
    let (mut l, mut r) = (state(rng, g, 3.0, 0.0), state(rng, g, 3.0, 0.0));
    let c = sound(g, l[0], l[2]) + sound(g, r[0], r[2]);
    let du = t * 2.0 / (g - 1.0) * c;
    let mid = rng.uniform(-1.0, 1.0) * c;
    (l[1], r[1]) = (mid - 0.5 * du, mid + 0.5 * du);
    (l, r)
}

/// Case `k` of `seed` (see the module documentation of [`super`] for the distributions).
pub fn case(seed: u64, k: u64) -> Case {
    let mut rng = stream(seed, k);
    let gamma = if rng.next_u64() & 1 == 0 {
        GAMMAS[(rng.next_u64() % GAMMAS.len() as u64) as usize]
    } else {
        1.0 + decades(&mut rng, -3.0, 4f64.log10())
    };
    let g = gamma;
    let mut pick = (rng.next_u64() % 1000) as u32;
    let mut family = Family::Moderate;
    for (f, w) in FAMILIES {
        if pick < w {
            family = f;
            break;
        }
        pick -= w;
    }
    let (left, right) = match family {
        Family::Moderate => (state(&mut rng, g, 3.0, 2.0), state(&mut rng, g, 3.0, 2.0)),
        Family::Wide => (state(&mut rng, g, 10.0, 4.0), state(&mut rng, g, 10.0, 4.0)),
        Family::Extreme => (state(&mut rng, g, 30.0, 4.0), state(&mut rng, g, 30.0, 4.0)),
        Family::StrongShock => {
            let p_lo = decades(&mut rng, -6.0, 3.0);
            let p_hi = p_lo * decades(&mut rng, 3.0, 12.0);
            let (rho_a, rho_b) = (decades(&mut rng, -2.0, 2.0), decades(&mut rng, -2.0, 2.0));
            let mut hi = [rho_a, 0.0, p_hi];
            let mut lo = [rho_b, 0.0, p_lo];
            hi[1] = rng.uniform(-0.5, 0.5) * sound(g, hi[0], hi[2]);
            lo[1] = rng.uniform(-0.5, 0.5) * sound(g, lo[0], lo[2]);
            if sign(&mut rng) > 0.0 { (hi, lo) } else { (lo, hi) }
        }
        Family::Collision => {
            let (mut l, mut r) = (state(&mut rng, g, 3.0, 0.0), state(&mut rng, g, 3.0, 0.0));
            let c = sound(g, l[0], l[2]) + sound(g, r[0], r[2]);
            let du = decades(&mut rng, 0.0, 2.5) * c;
            let mid = rng.uniform(-1.0, 1.0) * c;
            (l[1], r[1]) = (mid + 0.5 * du, mid - 0.5 * du);
            (l, r)
        }
        Family::StrongRarefaction => {
            let t = rng.uniform(0.3, 0.99);
            expansion(&mut rng, g, t)
        }
        Family::NearVacuum => {
            let t = 1.0 - decades(&mut rng, -12.0, -1.5);
            expansion(&mut rng, g, t)
        }
        Family::VacuumGeneration => {
            let t = 1.0 + decades(&mut rng, -12.0, 0.5);
            expansion(&mut rng, g, t)
        }
        Family::VacuumState => {
            let warm = state(&mut rng, g, 3.0, 2.0);
            let c = sound(g, warm[0], warm[2]);
            let vacuum = [0.0, rng.uniform(-3.0, 3.0) * c, 0.0];
            match rng.next_u64() % 5 {
                0 => ([0.0, rng.uniform(-3.0, 3.0), 0.0], vacuum),
                1 | 2 => (vacuum, warm),
                _ => (warm, vacuum),
            }
        }
        Family::Cold => {
            let (mut l, mut r) = (state(&mut rng, g, 3.0, 2.0), state(&mut rng, g, 3.0, 2.0));
            let scale = 1.0 + sound(g, l[0], l[2]) + sound(g, r[0], r[2]);
            match rng.next_u64() % 10 {
                0..=2 => {
                    (l[2], r[2]) = (0.0, 0.0);
                    (l[1], r[1]) = (rng.uniform(-3.0, 3.0) * scale, rng.uniform(-3.0, 3.0) * scale);
                }
                3..=6 => {
                    l[2] = 0.0;
                    l[1] = rng.uniform(-3.0, 3.0) * scale;
                }
                _ => {
                    r[2] = 0.0;
                    r[1] = rng.uniform(-3.0, 3.0) * scale;
                }
            }
            (l, r)
        }
        Family::Equal => {
            let s = state(&mut rng, g, 10.0, 4.0);
            (s, s)
        }
        Family::TinyDifference => {
            let l = state(&mut rng, g, 6.0, 3.0);
            let c = sound(g, l[0], l[2]);
            let mut delta =
                || if rng.next_u64().is_multiple_of(4) { 0.0 } else { sign(&mut rng) * decades(&mut rng, -15.0, -3.0) };
            let r = [l[0] * (1.0 + delta()), l[1] + delta() * c, l[2] * (1.0 + delta())];
            if rng.next_u64() & 1 == 0 { (l, r) } else { (r, l) }
        }
        Family::Contact => {
            let p = decades(&mut rng, -3.0, 3.0);
            let (rho_l, rho_r) = (decades(&mut rng, -6.0, 6.0), decades(&mut rng, -6.0, 6.0));
            let u = rng.uniform(-2.0, 2.0) * sound(g, rho_l, p);
            ([rho_l, u, p], [rho_r, u, p])
        }
    };
    let shift = rng.uniform(-10.0, 10.0);
    let mut exponent = || (rng.next_u64() % 11) as i32 - 5;
    let scale = (exponent(), exponent());
    Case { index: k, family, gamma, left, right, shift, scale }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn cases_depend_on_seed_and_index_only() {
        assert_eq!(case(7, 12345), case(7, 12345));
        assert_ne!(case(7, 1).left, case(7, 2).left);
        assert_ne!(case(7, 1).left, case(8, 1).left);
        assert_eq!(FAMILIES.iter().map(|f| f.1).sum::<u32>(), 1000);
        assert!(FAMILIES.iter().enumerate().all(|(i, f)| f.0.index() == i));
    }

    #[test]
    fn every_family_is_drawn_with_roughly_its_weight() {
        let n = 200_000;
        let mut counts = std::collections::HashMap::new();
        for k in 0..n {
            let c = case(1, k);
            assert!(c.gamma > 1.0 && c.gamma <= 5.0 + 1e-12, "{c:?}");
            assert!(c.left.iter().chain(&c.right).all(|x| x.is_finite()), "{c:?}");
            assert!(c.left[0] >= 0.0 && c.left[2] >= 0.0 && c.right[0] >= 0.0 && c.right[2] >= 0.0);
            *counts.entry(c.family).or_insert(0u64) += 1;
        }
        for (f, w) in FAMILIES {
            let frac = counts[&f] as f64 / n as f64;
            let expected = w as f64 / 1000.0;
            assert!((frac - expected).abs() < 0.1 * expected + 0.002, "{}: {frac} vs {expected}", f.name());
        }
    }
}

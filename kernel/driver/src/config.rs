//! The driver's parameters, with every default in one place ([`Defaults`]): the command line
//! reads them (`default_value_t = Defaults::COURANT`), [`RunConfig::default`] is built from
//! them, and the benchmarks use them.

use crate::smoothing::SmoothingLength;

/// The defaults of every run parameter, chosen by measurement (docs/results.md, "Defaults"):
/// the Sod L1 errors on SWIFT's and PySPH's set-ups and the Sedov blast's wall time.
#[derive(Clone, Copy, Debug)]
pub struct Defaults;

impl Defaults {
    /// C_CFL in dt ≤ C_CFL h/v_sig (h = H/γ_K, H the support radius): 0.4 is SWIFT's
    /// default C = 0.1 in its Δt = 2 C H/v_sig for the cubic spline (γ_K = 2 here). Sod's L1 is
    /// the same at 0.1 (docs/results.md, "Defaults").
    pub const COURANT: f64 = 0.4;
    /// C_a in dt ≤ C_a √(h/|a|).
    pub const FORCE_FACTOR: f64 = 0.3;
    /// η in h = η (m/ρ)^{1/D}: 1.05 with GDISPH's shared dissipation (λ = 0.8, the
    /// [`SchemeOptions`](gdisph_kernel::schemes::SchemeOptions) default): SWIFT's Sod 0.00224
    /// against 0.00247 at 1.1 and 0.00239 at 1.08, the strong shock 0.034 against 0.038 at 1.1,
    /// Sedov 32³'s shell peak 2.00 against 1.85. Below 1.1 the strong shock's post-shock gas
    /// keeps an odd–even mode in u under GDISPH without the shared dissipation and under GSPH
    /// (docs/results.md, "Defaults").
    pub const ETA: f64 = 1.05;
    /// The relative tolerance of the smoothing-length solve.
    pub const H_TOLERANCE: f64 = 1e-4;
    /// The smoothing-length solve's iteration cap.
    pub const H_MAX_ITERATIONS: u32 = 50;
    /// The neighbour limiter: no particle steps more than 2^MAX_BIN_GAP times longer than a
    /// neighbour (Saitoh & Makino 2009).
    pub const MAX_BIN_GAP: u8 = 2;
    /// For a scheme that heats by pairs (docs/equations.md §7.8): an inactive particle whose
    /// pair heating at one event exceeds this fraction of its u is woken to within
    /// [`PAIR_HEAT_GAP`](Self::PAIR_HEAT_GAP) bins of the active partner that heated it, so that
    /// a cold particle entering a shock is compressed when it is heated (SWIFT synchronises the
    /// particles that feedback heats the same way, `timestep_sync`). The strong shock's L1 with
    /// time bins (n = 400, η 1.05, λ 0.8) is 0.047 without it and 0.034 with it, against 0.032
    /// with one global step (docs/results.md, "Defaults").
    pub const PAIR_HEAT_SYNC: f64 = 1e-3;
    /// See [`PAIR_HEAT_SYNC`](Self::PAIR_HEAT_SYNC): within one bin of the heater gives the
    /// strong shock the L1 of the heater's own bin at fewer updates (Sedov 32³: 16 % more than
    /// without the wake-up instead of 29 %); two bins, the limiter's gap, is no wake-up.
    pub const PAIR_HEAT_GAP: u8 = 1;
}

/// Time-stepping and neighbour-search parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunConfig {
    /// The smoothing-length solve.
    pub smoothing: SmoothingLength,
    /// C_CFL in dt ≤ C_CFL h / v_sig ([`Defaults::COURANT`]).
    pub courant: f64,
    /// C_a in dt ≤ C_a √(h/|a|) ([`Defaults::FORCE_FACTOR`]).
    pub force_factor: f64,
    /// One bin for all particles (the finest any of them needs). Default off.
    pub global_dt: bool,
    /// The limiter's largest bin gap between neighbours ([`Defaults::MAX_BIN_GAP`]).
    pub max_bin_gap: u8,
}

impl Default for RunConfig {
    fn default() -> Self {
        Self {
            smoothing: SmoothingLength::default(),
            courant: Defaults::COURANT,
            force_factor: Defaults::FORCE_FACTOR,
            global_dt: false,
            max_bin_gap: Defaults::MAX_BIN_GAP,
        }
    }
}

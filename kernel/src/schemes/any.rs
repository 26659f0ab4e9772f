//! Run-time choice of scheme: [`SchemeKind`] (names and options) and [`AnyScheme`] (one type
//! implementing [`Scheme`] by dispatch), for drivers, command lines and the C interface.

use super::{
    DensitySum, Derived, Disph, Force, Gdf, Gdisph, Gsph, GsphEnergy, Pair, Particle, PressureSwitch, Reconstruction,
    Scheme, SchemeError, Side, Ssph, SsphAc, Viscosity, Weight,
};
use crate::kernels::Kernel;
use crate::riemann::{AnySolver, SolverKind};
use crate::{IdealGas, Real};
use core::fmt;
use core::str::FromStr;

/// The schemes by CLI name.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SchemeKind {
    /// `ssph`: [`Ssph`].
    Ssph,
    /// `ssph-ac`: [`SsphAc`].
    SsphAc,
    /// `gdf`: [`Gdf`].
    Gdf,
    /// `disph`: [`Disph`].
    Disph,
    /// `gsph`: [`Gsph`], Case 3.
    Gsph,
    /// `gsph-case3-2`: [`Gsph`], Case 3-2.
    GsphCase32,
    /// `gdisph`: [`Gdisph`] without switch.
    Gdisph,
    /// `gdisph-balsara`: [`Gdisph`] with the Balsara switch (or the β switch when
    /// [`SchemeOptions::beta`] is set).
    GdisphBalsara,
}

impl SchemeKind {
    /// Every scheme, in the order the CLI lists them.
    pub const ALL: [SchemeKind; 8] = [
        SchemeKind::Ssph,
        SchemeKind::SsphAc,
        SchemeKind::Gdf,
        SchemeKind::Disph,
        SchemeKind::Gsph,
        SchemeKind::GsphCase32,
        SchemeKind::Gdisph,
        SchemeKind::GdisphBalsara,
    ];

    /// The CLI name.
    pub fn name(self) -> &'static str {
        match self {
            SchemeKind::Ssph => "ssph",
            SchemeKind::SsphAc => "ssph-ac",
            SchemeKind::Gdf => "gdf",
            SchemeKind::Disph => "disph",
            SchemeKind::Gsph => "gsph",
            SchemeKind::GsphCase32 => "gsph-case3-2",
            SchemeKind::Gdisph => "gdisph",
            SchemeKind::GdisphBalsara => "gdisph-balsara",
        }
    }

    /// Whether the scheme solves a Riemann problem per pair.
    pub fn uses_riemann_solver(self) -> bool {
        matches!(self, SchemeKind::Gsph | SchemeKind::GsphCase32 | SchemeKind::Gdisph | SchemeKind::GdisphBalsara)
    }

    /// Whether the scheme has an artificial viscosity.
    pub fn uses_viscosity(self) -> bool {
        matches!(self, SchemeKind::Ssph | SchemeKind::SsphAc | SchemeKind::Gdf | SchemeKind::Disph)
    }

    /// The scheme with `options` for `gas`.
    pub fn build<T: Real>(self, gas: IdealGas<T>, options: &SchemeOptions) -> AnyScheme<T> {
        let viscosity = Viscosity {
            alpha: T::lit(options.alpha_av),
            beta: T::lit(options.beta_av),
            balsara: options.balsara_viscosity,
        };
        let solver: AnySolver<T> = options.solver.solver();
        let reconstruction =
            if options.second_order { Reconstruction::SecondOrder } else { Reconstruction::FirstOrder };
        match self {
            SchemeKind::Ssph => AnyScheme::Ssph(Ssph { gas, viscosity }),
            SchemeKind::SsphAc => AnyScheme::SsphAc(SsphAc { gas, viscosity, alpha_u: T::lit(options.alpha_u) }),
            SchemeKind::Gdf => AnyScheme::Gdf(Gdf { gas, viscosity }),
            SchemeKind::Disph => AnyScheme::Disph(Disph { gas, viscosity }),
            SchemeKind::Gsph | SchemeKind::GsphCase32 => AnyScheme::Gsph(Gsph {
                gas,
                solver,
                energy: if self == SchemeKind::Gsph { GsphEnergy::Case3 } else { GsphEnergy::Case3_2 },
                reconstruction,
            }),
            SchemeKind::Gdisph | SchemeKind::GdisphBalsara => {
                let switch = match (self, options.beta) {
                    (SchemeKind::Gdisph, _) => PressureSwitch::Off,
                    (_, Some(beta)) => PressureSwitch::Modified(T::lit(beta)),
                    (_, None) => PressureSwitch::Balsara,
                };
                AnyScheme::Gdisph(Gdisph { gas, solver, switch, reconstruction })
            }
        }
    }
}

impl fmt::Display for SchemeKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

/// A scheme name that is not one of [`SchemeKind::ALL`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct UnknownScheme;

impl fmt::Display for UnknownScheme {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str("unknown scheme (expected ssph, ssph-ac, gdf, disph, gsph, gsph-case3-2, gdisph or gdisph-balsara)")
    }
}

impl core::error::Error for UnknownScheme {}

impl FromStr for SchemeKind {
    type Err = UnknownScheme;
    fn from_str(s: &str) -> Result<Self, Self::Err> {
        SchemeKind::ALL.into_iter().find(|k| k.name() == s).ok_or(UnknownScheme)
    }
}

/// The options of every scheme in one place, with the defaults the CLI documents.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SchemeOptions {
    /// α_AV (SSPH, SSPH+AC, GDF, DISPH). Default 1.
    pub alpha_av: f64,
    /// β_AV. Default 2.
    pub beta_av: f64,
    /// The Balsara switch on the viscosity. Default off.
    pub balsara_viscosity: bool,
    /// α_u of the conductivity (SSPH+AC). Default 1.
    pub alpha_u: f64,
    /// The pair Riemann solver (GSPH, GDISPH). Default [`SolverKind::Anrs`] (see [`Gdisph`]).
    pub solver: SolverKind,
    /// Second-order (reconstructed) Riemann states. Default off.
    pub second_order: bool,
    /// β of the modified switch (Yuasa & Mori 2023 eq. 40) for `gdisph-balsara`; `None` is the plain
    /// Balsara switch (β = 1).
    pub beta: Option<f64>,
}

impl Default for SchemeOptions {
    fn default() -> Self {
        Self {
            alpha_av: 1.0,
            beta_av: 2.0,
            balsara_viscosity: false,
            alpha_u: 1.0,
            solver: SolverKind::Anrs,
            second_order: false,
            beta: None,
        }
    }
}

/// Any scheme as one type (see [`SchemeKind::build`]). Every method dispatches with a `match`
/// on a value that does not change within a loop, so the branch is perfectly predicted.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum AnyScheme<T: Real> {
    /// Standard SPH.
    Ssph(Ssph<T>),
    /// SSPH with artificial conductivity.
    SsphAc(SsphAc<T>),
    /// Geometric density-average force.
    Gdf(Gdf<T>),
    /// Density-independent SPH.
    Disph(Disph<T>),
    /// Godunov SPH.
    Gsph(Gsph<T, AnySolver<T>>),
    /// Godunov DISPH.
    Gdisph(Gdisph<T, AnySolver<T>>),
}

macro_rules! dispatch {
    ($self:expr, |$s:ident| $body:expr) => {
        match $self {
            AnyScheme::Ssph($s) => $body,
            AnyScheme::SsphAc($s) => $body,
            AnyScheme::Gdf($s) => $body,
            AnyScheme::Disph($s) => $body,
            AnyScheme::Gsph($s) => $body,
            AnyScheme::Gdisph($s) => $body,
        }
    };
}

impl<T: Real> AnyScheme<T> {
    /// The name of the scheme held (`"gdisph"`, `"gsph"`, …).
    pub fn name(&self) -> &'static str {
        match self {
            AnyScheme::Ssph(_) => "ssph",
            AnyScheme::SsphAc(_) => "ssph-ac",
            AnyScheme::Gdf(_) => "gdf",
            AnyScheme::Disph(_) => "disph",
            AnyScheme::Gsph(g) => match g.energy {
                GsphEnergy::Case3 => "gsph",
                GsphEnergy::Case3_2 => "gsph-case3-2",
            },
            AnyScheme::Gdisph(g) => match g.switch {
                PressureSwitch::Off => "gdisph",
                _ => "gdisph-balsara",
            },
        }
    }
}

impl<T: Real, const D: usize> Scheme<T, D> for AnyScheme<T> {
    const NAME: &'static str = "any";

    fn gas(&self) -> &IdealGas<T> {
        dispatch!(self, |s| Scheme::<T, D>::gas(s))
    }

    fn weight(&self) -> Weight {
        dispatch!(self, |s| Scheme::<T, D>::weight(s))
    }

    fn needs_gradients(&self) -> bool {
        dispatch!(self, |s| Scheme::<T, D>::needs_gradients(s))
    }

    fn finish_density(&self, p: &Particle<T, D>, sum: &DensitySum<T>) -> Result<Derived<T>, SchemeError> {
        dispatch!(self, |s| Scheme::<T, D>::finish_density(s, p, sum))
    }

    #[inline(always)]
    fn force<K: Kernel<T, D>>(
        &self,
        kernel: &K,
        i: &Side<'_, T, D>,
        j: &Side<'_, T, D>,
        pair: &Pair<T, D>,
    ) -> Result<Force<T, D>, SchemeError> {
        dispatch!(self, |s| s.force(kernel, i, j, pair))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names_round_trip_and_options_reach_the_scheme() {
        let gas = IdealGas::new(1.4_f64).unwrap();
        for kind in SchemeKind::ALL {
            assert_eq!(kind.name().parse::<SchemeKind>(), Ok(kind));
            assert_eq!(kind.build(gas, &SchemeOptions::default()).name(), kind.name());
        }
        assert_eq!("sph".parse::<SchemeKind>(), Err(UnknownScheme));
        let options = SchemeOptions { beta: Some(0.5), alpha_av: 0.5, ..SchemeOptions::default() };
        match SchemeKind::GdisphBalsara.build(gas, &options) {
            AnyScheme::Gdisph(g) => assert_eq!(g.switch, PressureSwitch::Modified(0.5)),
            other => panic!("{other:?}"),
        }
        match SchemeKind::Disph.build(gas, &options) {
            AnyScheme::Disph(d) => assert_eq!(d.viscosity.alpha, 0.5),
            other => panic!("{other:?}"),
        }
    }
}

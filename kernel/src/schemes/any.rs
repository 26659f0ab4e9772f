//! Run-time choice of scheme: [`SchemeKind`] (names and options) and [`AnyScheme`] (one type
//! implementing [`Scheme`] by dispatch), for drivers, command lines and the C interface.

use super::{
    DensitySum, Derived, Disph, Force, Gdf, Gdisph, Gsph, GsphEnergy, Pair, Particle, PressureSwitch, Reconstruction,
    Scheme, SchemeError, Side, Ssph, SsphAc, Viscosity, Weight,
};
use crate::kernels::Kernel;
use crate::riemann::{AnySolver, SolverKind};
use crate::{IdealGas, Real};

crate::registry! {
    /// The schemes by name, for run-time selection (command lines, snapshots, drivers, the C
    /// interface). [`SchemeKind::build`] makes the scheme from its options.
    pub enum SchemeKind: "scheme" {
        /// [`Ssph`].
        Ssph = "ssph" => Ssph<T>,
        /// [`SsphAc`].
        SsphAc = "ssph-ac" => SsphAc<T>,
        /// [`Gdf`].
        Gdf = "gdf" => Gdf<T>,
        /// [`Disph`].
        Disph = "disph" => Disph<T>,
        /// [`Gsph`], Case 3 (Cha & Whitworth 2003).
        Gsph = "gsph" => Gsph<T, AnySolver<T>>,
        /// [`Gsph`], Case 3-2 (Yuasa & Mori 2023 eqs. 35–36).
        GsphCase32 = "gsph-case3-2" => Gsph<T, AnySolver<T>>,
        /// [`Gdisph`] without switch.
        Gdisph = "gdisph" => Gdisph<T, AnySolver<T>>,
        /// [`Gdisph`] with the Balsara switch, or the β switch when [`SchemeOptions::beta`] is set.
        GdisphBalsara = "gdisph-balsara" => Gdisph<T, AnySolver<T>>,
    }
    /// Any scheme as one type (see [`SchemeKind::build`]). Every method dispatches with a
    /// `match` on a value that does not change within a loop, so the branch is perfectly
    /// predicted.
    any AnyScheme<T: Real> dispatch dispatch_scheme with $;
}

impl SchemeKind {
    /// Whether the scheme solves a Riemann problem per pair.
    pub fn uses_riemann_solver(self) -> bool {
        matches!(self, SchemeKind::Gsph | SchemeKind::GsphCase32 | SchemeKind::Gdisph | SchemeKind::GdisphBalsara)
    }

    /// The scheme with `options` for `gas`.
    pub fn build<T: Real>(self, gas: IdealGas<T>, options: &SchemeOptions) -> AnyScheme<T> {
        let viscosity = Viscosity {
            alpha: T::lit(options.alpha_av),
            beta: T::lit(options.beta_av),
            balsara: options.balsara_viscosity,
        };
        let solver: AnySolver<T> = options.solver.solver();
        let reconstruction = options.reconstruction;
        match self {
            SchemeKind::Ssph => AnyScheme::Ssph(Ssph { gas, viscosity }),
            SchemeKind::SsphAc => AnyScheme::SsphAc(SsphAc { gas, viscosity, alpha_u: T::lit(options.alpha_u) }),
            SchemeKind::Gdf => AnyScheme::Gdf(Gdf { gas, viscosity }),
            SchemeKind::Disph => AnyScheme::Disph(Disph { gas, viscosity }),
            SchemeKind::Gsph => AnyScheme::Gsph(Gsph { gas, solver, energy: GsphEnergy::Case3, reconstruction }),
            SchemeKind::GsphCase32 => {
                AnyScheme::GsphCase32(Gsph { gas, solver, energy: GsphEnergy::Case3_2, reconstruction })
            }
            SchemeKind::Gdisph | SchemeKind::GdisphBalsara => {
                let switch = match (self, options.beta) {
                    (SchemeKind::Gdisph, _) => PressureSwitch::Off,
                    (_, Some(beta)) => PressureSwitch::Modified(T::lit(beta)),
                    (_, None) => PressureSwitch::Balsara,
                };
                let gdisph = Gdisph { gas, solver, switch, reconstruction, share: T::lit(options.share) };
                if self == SchemeKind::Gdisph { AnyScheme::Gdisph(gdisph) } else { AnyScheme::GdisphBalsara(gdisph) }
            }
        }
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
    /// The pair Riemann solver (GSPH, GDISPH). Default [`SolverKind::Pvrs`] (see [`Gdisph`]).
    pub solver: SolverKind,
    /// The Riemann states of GSPH and GDISPH. Default [`Reconstruction::SECOND_ORDER`]: limited
    /// second-order states with [`Reconstruction::DEFAULT_REACH`].
    pub reconstruction: Reconstruction,
    /// β of the modified switch (Yuasa & Mori 2023 eq. 40) for `gdisph-balsara`; `None` is the plain
    /// Balsara switch (β = 1).
    pub beta: Option<f64>,
    /// λ of GDISPH's shared dissipation ([`Gdisph::share`]). Default 0.8 (0 is Yuasa & Mori 2023
    /// eq. 15): with η = 1.05 it removes the strong shock's odd–even mode in u from λ = 0.7 on
    /// and gives the smallest L1 of the shock tubes (docs/results.md, "Defaults"). Its pair
    /// heating needs a driver that applies [`Force::du_pair`](super::Force::du_pair) to both
    /// sides ([`Scheme::heats_by_pairs`]); the C ABI builds λ = 0.
    pub share: f64,
}

impl SchemeOptions {
    /// The defaults, in one place (the command line reads them).
    pub const DEFAULT: SchemeOptions = SchemeOptions {
        alpha_av: 1.0,
        beta_av: 2.0,
        balsara_viscosity: false,
        alpha_u: 1.0,
        solver: SolverKind::Pvrs,
        reconstruction: Reconstruction::SECOND_ORDER,
        beta: None,
        share: 0.8,
    };
}

impl Default for SchemeOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

impl<T: Real, const D: usize> Scheme<T, D> for AnyScheme<T> {
    const NAME: &'static str = "any";

    fn gas(&self) -> &IdealGas<T> {
        dispatch_scheme!(self, |s| Scheme::<T, D>::gas(s))
    }

    fn weight(&self) -> Weight {
        dispatch_scheme!(self, |s| Scheme::<T, D>::weight(s))
    }

    fn needs_gradients(&self) -> bool {
        dispatch_scheme!(self, |s| Scheme::<T, D>::needs_gradients(s))
    }

    fn heats_by_pairs(&self) -> bool {
        dispatch_scheme!(self, |s| Scheme::<T, D>::heats_by_pairs(s))
    }

    fn finish_density(&self, p: &Particle<T, D>, sum: &DensitySum<T>) -> Result<Derived<T>, SchemeError> {
        dispatch_scheme!(self, |s| Scheme::<T, D>::finish_density(s, p, sum))
    }

    #[inline(always)]
    fn force<K: Kernel<T, D>>(
        &self,
        kernel: &K,
        i: &Side<'_, T, D>,
        j: &Side<'_, T, D>,
        pair: &Pair<T, D>,
    ) -> Result<Force<T, D>, SchemeError> {
        dispatch_scheme!(self, |s| s.force(kernel, i, j, pair))
    }

    #[inline(always)]
    fn force_pair<K: Kernel<T, D>>(
        &self,
        kernel: &K,
        i: &Side<'_, T, D>,
        j: &Side<'_, T, D>,
        pair: &Pair<T, D>,
    ) -> Result<(Force<T, D>, Force<T, D>), SchemeError> {
        dispatch_scheme!(self, |s| s.force_pair(kernel, i, j, pair))
    }

    #[inline(always)]
    fn concrete<V: super::SchemeVisitor<T, D>>(&self, visitor: V) -> V::Output {
        dispatch_scheme!(self, |s| visitor.visit(s))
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
        let e = "sph".parse::<SchemeKind>().unwrap_err();
        assert_eq!((e.what, e.expected, e.given()), ("scheme", SchemeKind::NAMES, "sph"));
        let options = SchemeOptions { beta: Some(0.5), alpha_av: 0.5, ..SchemeOptions::default() };
        match SchemeKind::GdisphBalsara.build(gas, &options) {
            AnyScheme::GdisphBalsara(g) => assert_eq!(g.switch, PressureSwitch::Modified(0.5)),
            other => panic!("{other:?}"),
        }
        match SchemeKind::Disph.build(gas, &options) {
            AnyScheme::Disph(d) => assert_eq!(d.viscosity.alpha, 0.5),
            other => panic!("{other:?}"),
        }
    }

    /// A visitor that reports the concrete scheme type it is run with, and its weight.
    struct Concrete;

    impl super::super::SchemeVisitor<f64, 3> for Concrete {
        type Output = (&'static str, Weight);
        fn visit<S: Scheme<f64, 3>>(self, scheme: &S) -> Self::Output {
            (S::NAME, scheme.weight())
        }
    }

    #[test]
    fn concrete_runs_the_visitor_with_the_selected_scheme_type() {
        let gas = IdealGas::new(1.4_f64).unwrap();
        for kind in SchemeKind::ALL {
            let any = kind.build(gas, &SchemeOptions::default());
            let (name, weight) = Scheme::<f64, 3>::concrete(&any, Concrete);
            // The variants of one type (GSPH's cases, GDISPH's switches) share its name.
            assert!(kind.name().starts_with(name), "{} ran as {name}", kind.name());
            assert_eq!(weight, Scheme::<f64, 3>::weight(&any));
        }
        // A concrete scheme runs the visitor with itself.
        let ssph = Ssph { gas, viscosity: Viscosity { alpha: 1.0, beta: 2.0, balsara: false } };
        assert_eq!(Scheme::<f64, 3>::concrete(&ssph, Concrete).0, "ssph");
    }
}

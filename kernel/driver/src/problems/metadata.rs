//! A problem's parameters as snapshot metadata and back, so that `validate` can check our
//! snapshots against the problem they were run with.

use super::{KelvinHelmholtz, KelvinHelmholtzVariant, PressureEquilibrium, Problem, Sedov, ShockTube};
use gdisph_snapshot::{MetaValue, Metadata};

impl Problem {
    /// The parameters as metadata: `problem` (its name) and one f64 entry per parameter
    /// (`left_rho`, `left_u`, `left_p`, `right_…`, `x0`; `energy`, `rho0`, `center_x…`,
    /// `ambient_pressure`; `p0`, `rho_in`, `rho_out`; `amplitude`), plus `gamma` and `t_end`.
    pub fn to_metadata(&self) -> Metadata {
        let mut m = Metadata::new();
        let mut put = |k: &str, v: f64| {
            m.insert(k.to_string(), MetaValue::F64(v));
        };
        put("gamma", self.gamma());
        put("t_end", self.t_end());
        match self {
            Problem::ShockTube(t) => {
                for (side, s) in [("left", t.left), ("right", t.right)] {
                    put(&format!("{side}_rho"), s[0]);
                    put(&format!("{side}_u"), s[1]);
                    put(&format!("{side}_p"), s[2]);
                }
                put("x0", t.x0);
            }
            Problem::Sedov(s) => {
                put("energy", s.energy);
                put("rho0", s.rho0);
                put("ambient_pressure", s.ambient_pressure);
                for (k, c) in ["center_x", "center_y", "center_z"].iter().zip(s.center) {
                    put(k, c);
                }
                m.insert("deposit".into(), MetaValue::Str(s.deposit.name().into()));
            }
            Problem::PressureEquilibrium(p) => {
                put("p0", p.p0);
                put("rho_in", p.rho_in);
                put("rho_out", p.rho_out);
            }
            Problem::KelvinHelmholtz(k) => {
                put("p0", k.p0);
                put("amplitude", k.amplitude);
            }
        }
        m.insert("problem".into(), MetaValue::Str(self.name().into()));
        m
    }

    /// The problem recorded in `metadata` by [`to_metadata`](Self::to_metadata), if there is
    /// one (snapshots from other codes have none).
    pub fn from_metadata(metadata: &Metadata) -> Option<Problem> {
        let name = metadata.get("problem")?.as_str()?;
        let get = |k: &str| metadata.get(k).and_then(MetaValue::as_f64);
        let problem = match name {
            "shock-tube" => {
                let state = |side: &str| -> Option<[f64; 3]> {
                    Some([get(&format!("{side}_rho"))?, get(&format!("{side}_u"))?, get(&format!("{side}_p"))?])
                };
                Problem::ShockTube(ShockTube {
                    left: state("left")?,
                    right: state("right")?,
                    gamma: get("gamma")?,
                    x0: get("x0")?,
                    t_end: get("t_end")?,
                })
            }
            "sedov" => Problem::Sedov(Sedov {
                gamma: get("gamma")?,
                energy: get("energy")?,
                rho0: get("rho0")?,
                center: [get("center_x")?, get("center_y")?, get("center_z")?],
                ambient_pressure: get("ambient_pressure")?,
                t_end: get("t_end")?,
                deposit: metadata
                    .get("deposit")
                    .and_then(MetaValue::as_str)
                    .and_then(|d| d.parse().ok())
                    .unwrap_or_default(),
            }),
            "pressure-equilibrium" => Problem::PressureEquilibrium(PressureEquilibrium {
                p0: get("p0")?,
                rho_in: get("rho_in")?,
                rho_out: get("rho_out")?,
                gamma: get("gamma")?,
                t_end: get("t_end")?,
            }),
            "kelvin-helmholtz" | "kelvin-helmholtz-mcnally" => Problem::KelvinHelmholtz(KelvinHelmholtz {
                variant: if name == "kelvin-helmholtz" {
                    KelvinHelmholtzVariant::Seed
                } else {
                    KelvinHelmholtzVariant::McNally
                },
                p0: get("p0")?,
                gamma: get("gamma")?,
                amplitude: get("amplitude")?,
                t_end: get("t_end")?,
            }),
            _ => return None,
        };
        Some(problem)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_problem_round_trips_through_metadata() {
        let problems = [
            Problem::ShockTube(ShockTube::sod()),
            Problem::ShockTube(ShockTube { x0: 0.3, ..ShockTube::strong_shock() }),
            Problem::Sedov(Sedov { center: [0.1, -0.2, 0.0], ..Sedov::default() }),
            Problem::PressureEquilibrium(PressureEquilibrium::default()),
            Problem::KelvinHelmholtz(KelvinHelmholtz::seed()),
            Problem::KelvinHelmholtz(KelvinHelmholtz::mcnally()),
        ];
        for p in problems {
            assert_eq!(Problem::from_metadata(&p.to_metadata()), Some(p));
        }
        assert_eq!(Problem::from_metadata(&Metadata::new()), None);
    }
}

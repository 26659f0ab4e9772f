//! Snapshots of one problem at one time against its exact solution: profiles of ρ, v, p and u
//! for the shock tubes and Sedov, density maps for the 2D problems.

use super::{COLOURS, FONT, Panel, Series, draw_err, draw_panel, map_grid, render_png, viridis};
use crate::CliError;
use crate::problem::RegionArgs;
use gdisph_driver::problems::Problem;
use gdisph_snapshot::Snapshot;
use gdisph_validation::checker::{
    EquilibriumReference, SEDOV_U_MIN_LAMBDA, SedovReference, ShockTubeReference, box_lo, wrapped_x,
};
use plotters::prelude::*;
use std::path::Path;

/// Where and how large a figure is drawn, and the x (or r) range shown.
pub(crate) struct Canvas<'a> {
    /// The range of x (or r) shown (default: the problem's region).
    pub region: RegionArgs,
    /// Width in pixels.
    pub width: usize,
    /// Height in pixels.
    pub height: usize,
    /// The PNG file.
    pub out: &'a Path,
}

/// Draws labelled snapshots of one problem at one time against its exact solution: the
/// figure of `gdisph plot`, also drawn by `gdisph study`.
pub(crate) fn draw(
    a: &Canvas<'_>,
    snapshots: &[(&Snapshot, String)],
    problem: &Problem,
    name: &str,
) -> Result<(), CliError> {
    let first = snapshots[0].0;
    let t = first.time;
    match problem {
        Problem::ShockTube(tube) => {
            let reference = ShockTubeReference::new(tube).map_err(CliError::input)?;
            let (lo, hi) = a.region.region(problem)?.unwrap_or(tube.validation_region());
            let fields: Vec<[Series; 4]> = snapshots
                .iter()
                .enumerate()
                .map(|(k, (s, l))| {
                    let x: Vec<f64> = s.positions.iter().map(|r| wrapped_x(s, r[0])).collect();
                    let p = pressures(s, tube.gamma);
                    let pick = |f: &dyn Fn(usize) -> f64| Series {
                        label: l.clone(),
                        colour: COLOURS[k % COLOURS.len()],
                        points: (0..s.len()).filter(|&i| x[i] >= lo && x[i] <= hi).map(|i| (x[i], f(i))).collect(),
                    };
                    [
                        pick(&|i| s.densities[i]),
                        pick(&|i| s.velocities[i][0]),
                        pick(&|i| p[i]),
                        pick(&|i| s.internal_energies[i]),
                    ]
                })
                .collect();
            let samples: Vec<f64> = (0..=2000).map(|i| lo + (hi - lo) * i as f64 / 2000.0).collect();
            let exact: Vec<_> = samples.iter().map(|&x| (x, reference.state(x, t))).collect();
            let titles = [("density", "ρ"), ("velocity", "v_x"), ("pressure", "p"), ("internal energy", "u")];
            render_png(a.out, a.width, a.height, |root| {
                let areas = root.split_evenly((2, 2));
                for (k, area) in areas.iter().enumerate() {
                    let series: Vec<Series> = fields
                        .iter()
                        .map(|f| Series { label: f[k].label.clone(), colour: f[k].colour, points: f[k].points.clone() })
                        .collect();
                    let q = |e: &gdisph_validation::checker::ExactState| [e.rho, e.v, e.p, e.u][k];
                    draw_panel(
                        area,
                        &Panel {
                            title: format!("{name}: {} {}, t = {t}", titles[k].0, titles[k].1),
                            x_label: "x",
                            y_label: titles[k].1,
                            series: &series,
                            exact: exact.iter().map(|(x, e)| (*x, q(e))).collect(),
                            x_range: (lo, hi),
                            legend: k == 0,
                        },
                    )?;
                }
                Ok(())
            })
        }
        Problem::Sedov(sedov) => {
            if !(t > 0.0) {
                return Err(CliError::input(format!("the Sedov solution needs t > 0 (snapshot time {t})")));
            }
            let reference = SedovReference::new(sedov, first.dimension).map_err(CliError::input)?;
            let rs = reference.shock_radius(t).map_err(CliError::input)?;
            let fields: Vec<[Series; 4]> = snapshots
                .iter()
                .enumerate()
                .map(|(k, (s, l))| {
                    let r: Vec<f64> = s.positions.iter().map(|x| reference.radius(x, &s.box_size)).collect();
                    let p = pressures(s, sedov.gamma);
                    let pick = |f: &dyn Fn(usize) -> f64| Series {
                        label: l.clone(),
                        colour: COLOURS[k % COLOURS.len()],
                        points: (0..s.len()).map(|i| (r[i], f(i))).collect(),
                    };
                    [
                        pick(&|i| s.densities[i]),
                        pick(&|i| s.velocities[i].iter().map(|c| c * c).sum::<f64>().sqrt()),
                        pick(&|i| p[i]),
                        pick(&|i| s.internal_energies[i]),
                    ]
                })
                .collect();
            let r_max = fields.iter().flat_map(|f| f[0].points.iter().map(|q| q.0)).fold(0.0, f64::max);
            let (lo, hi) = a.region.region(problem)?.unwrap_or((0.0, r_max.min(0.5_f64.max(1.25 * rs))));
            let hi = if hi.is_finite() { hi } else { r_max };
            let samples: Vec<f64> = (1..=2000).map(|i| lo + (hi - lo) * i as f64 / 2000.0).collect();
            let exact: Vec<(f64, gdisph_validation::checker::ExactState)> = samples
                .iter()
                .map(|&r| reference.state(r, t).map(|e| (r, e)))
                .collect::<Result<_, _>>()
                .map_err(CliError::input)?;
            let titles = [("density", "ρ"), ("speed", "|v|"), ("pressure", "p"), ("internal energy", "u")];
            render_png(a.out, a.width, a.height, |root| {
                let areas = root.split_evenly((2, 2));
                for (k, area) in areas.iter().enumerate() {
                    let series: Vec<Series> = fields
                        .iter()
                        .map(|f| Series {
                            label: f[k].label.clone(),
                            colour: f[k].colour,
                            points: f[k].points.iter().copied().filter(|q| q.0 >= lo && q.0 <= hi).collect(),
                        })
                        .collect();
                    let q = |e: &gdisph_validation::checker::ExactState| [e.rho, e.v, e.p, e.u][k];
                    // The exact u diverges at the centre: draw it where it is compared.
                    let from = if k == 3 { SEDOV_U_MIN_LAMBDA * rs } else { 0.0 };
                    draw_panel(
                        area,
                        &Panel {
                            title: format!("sedov {}D: {} {}, t = {t}", first.dimension, titles[k].0, titles[k].1),
                            x_label: "r",
                            y_label: titles[k].1,
                            series: &series,
                            exact: exact.iter().filter(|(r, _)| *r >= from).map(|(r, e)| (*r, q(e))).collect(),
                            x_range: (lo, hi),
                            legend: k == 0,
                        },
                    )?;
                }
                Ok(())
            })
        }
        Problem::PressureEquilibrium(_) | Problem::KelvinHelmholtz(_) => {
            for (s, l) in snapshots {
                if s.dimension != 2 {
                    return Err(CliError::input(format!("{l}: a density map needs a 2D snapshot")));
                }
            }
            if let Problem::PressureEquilibrium(pe) = problem {
                EquilibriumReference::new(pe).map_err(CliError::input)?;
            }
            density_maps(a, snapshots, name, t)
        }
    }
}

/// The pressures of a snapshot: its own, or (γ − 1) ρ u.
fn pressures(s: &Snapshot, gamma: f64) -> Vec<f64> {
    s.pressures
        .clone()
        .unwrap_or_else(|| s.densities.iter().zip(&s.internal_energies).map(|(r, u)| (gamma - 1.0) * r * u).collect())
}

fn density_maps(a: &Canvas<'_>, snapshots: &[(&Snapshot, String)], name: &str, t: f64) -> Result<(), CliError> {
    let (rho_lo, rho_hi) = snapshots
        .iter()
        .flat_map(|(s, _)| s.densities.iter().copied())
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    let (rho_lo, rho_hi) = if rho_hi > rho_lo { (rho_lo, rho_hi) } else { (rho_lo - 0.5, rho_lo + 0.5) };
    render_png(a.out, a.width, a.height, |root| {
        let (maps, bar) = root.split_horizontally(a.width.saturating_sub(130) as u32);
        let panels = maps.split_evenly(map_grid(snapshots.len()));
        for (area, (s, label)) in panels.iter().zip(snapshots) {
            let lo = [box_lo(s, 0), box_lo(s, 1)];
            let size = [s.box_size[0], s.box_size[1]];
            let size = [if size[0] > 0.0 { size[0] } else { 1.0 }, if size[1] > 0.0 { size[1] } else { 1.0 }];
            let mut chart = ChartBuilder::on(area)
                .caption(format!("{name}: {label}, t = {t}"), (FONT, 22))
                .margin(14)
                .x_label_area_size(46)
                .y_label_area_size(60)
                .build_cartesian_2d(lo[0]..lo[0] + size[0], lo[1]..lo[1] + size[1])
                .map_err(draw_err)?;
            chart
                .configure_mesh()
                .disable_mesh()
                .x_desc("x")
                .y_desc("y")
                .label_style((FONT, 16))
                .axis_desc_style((FONT, 18))
                .draw()
                .map_err(draw_err)?;
            let (w, h) = area.dim_in_pixel();
            let pixels = (w.min(h) as f64) / (s.len().max(1) as f64).sqrt();
            let radius = (0.6 * pixels).clamp(1.0, 8.0).round() as i32;
            chart
                .draw_series(s.positions.iter().zip(&s.densities).map(|(x, rho)| {
                    let c = viridis((rho - rho_lo) / (rho_hi - rho_lo));
                    Circle::new((x[0], x[1]), radius, c.filled())
                }))
                .map_err(draw_err)?;
        }
        // The colour bar.
        let mut chart = ChartBuilder::on(&bar)
            .caption("ρ", (FONT, 22))
            .margin_top(60)
            .margin_bottom(60)
            .margin_right(10)
            .y_label_area_size(70)
            .build_cartesian_2d(0.0..1.0, rho_lo..rho_hi)
            .map_err(draw_err)?;
        chart.configure_mesh().disable_mesh().disable_x_axis().label_style((FONT, 16)).draw().map_err(draw_err)?;
        let steps = 200;
        chart
            .draw_series((0..steps).map(|i| {
                let (y0, y1) = (i as f64 / steps as f64, (i + 1) as f64 / steps as f64);
                let c = viridis(0.5 * (y0 + y1));
                let (r0, r1) = (rho_lo + y0 * (rho_hi - rho_lo), rho_lo + y1 * (rho_hi - rho_lo));
                Rectangle::new([(0.0, r0), (1.0, r1)], c.filled())
            }))
            .map_err(draw_err)?;
        Ok(())
    })
}

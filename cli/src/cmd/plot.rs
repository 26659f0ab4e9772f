//! `gdisph plot`: snapshots against the exact solution as a PNG.
//!
//! Shock tubes: ρ, v_x, p and u against x with the exact solution as a line; Sedov: the same
//! four against r (|v| against the radial velocity) as scatter plots with the exact curve; the
//! 2D problems: a density map per snapshot (particles coloured by ρ, with a colour bar). Several
//! snapshots are overlaid (profiles) or set side by side (maps), labelled by the scheme their
//! metadata records, else by the file name.
//!
//! Pure Rust: plotters' bitmap backend, text in Noto Sans Regular compiled into the binary
//! (Apache-2.0, from the `ttf-noto-sans` crate; no system fonts are looked up), PNG from the
//! `png` crate, written atomically.

use crate::CliError;
use crate::cmd::validate::{read_snapshot, resolve_problem};
use crate::problem::{ProblemArgs, ProblemName, RegionArgs};
use clap::Args;
use gdisph_driver::problems::Problem;
use gdisph_snapshot::{MetaValue, Snapshot};
use gdisph_validation::checker::{
    EquilibriumReference, SEDOV_U_MIN_LAMBDA, SedovReference, ShockTubeReference, box_lo, wrapped_x,
};
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::io::Write;
use std::path::{Path, PathBuf};

/// The font family name the bundled font is registered under.
pub(crate) const FONT: &str = "sans-serif";

/// Arguments of `gdisph plot`.
#[derive(Debug, Args)]
#[command(allow_negative_numbers = true)]
pub struct PlotArgs {
    /// The snapshots (overlaid, or side by side for the 2D problems).
    #[arg(required = true)]
    pub snapshots: Vec<PathBuf>,
    /// The problem (default: the one the snapshots record).
    #[arg(long, value_enum)]
    pub problem: Option<ProblemName>,
    /// Problem parameters.
    #[command(flatten)]
    pub params: ProblemArgs,
    /// The region compared (`--xmin`, `--xmax`).
    #[command(flatten)]
    pub region: RegionArgs,
    /// The figure's width in pixels.
    #[arg(long, value_parser = crate::cmd::riemann::count, default_value_t = 1400)]
    pub width: usize,
    /// The figure's height in pixels.
    #[arg(long, value_parser = crate::cmd::riemann::count, default_value_t = 1000)]
    pub height: usize,
    /// The PNG file.
    #[arg(long)]
    pub out: PathBuf,
}

/// A drawing error (plotters') as a CLI error.
pub(crate) fn draw_err(e: impl std::fmt::Display) -> CliError {
    CliError::input(format!("drawing the figure: {e}"))
}

/// Registers the bundled font with plotters (once per process).
pub(crate) fn register_font() -> Result<(), CliError> {
    static REGISTERED: std::sync::OnceLock<bool> = std::sync::OnceLock::new();
    let ok = *REGISTERED
        .get_or_init(|| plotters::style::register_font(FONT, FontStyle::Normal, ttf_noto_sans::REGULAR).is_ok());
    if ok { Ok(()) } else { Err(CliError::input("the bundled font could not be loaded")) }
}

/// The series colours: Okabe & Ito's colour-blind-safe palette (without its black, which is the
/// exact solution's), then four darker tones so that a study of ten schemes repeats none.
pub(crate) const COLOURS: [RGBColor; 11] = [
    RGBColor(0, 114, 178),
    RGBColor(213, 94, 0),
    RGBColor(0, 158, 115),
    RGBColor(204, 121, 167),
    RGBColor(230, 159, 0),
    RGBColor(86, 180, 233),
    RGBColor(240, 228, 66),
    RGBColor(117, 112, 179),
    RGBColor(102, 102, 102),
    RGBColor(140, 81, 10),
    RGBColor(1, 102, 94),
];

/// Draws into a `width` × `height` RGB image with `draw` and writes it to `path` as a PNG,
/// atomically.
pub(crate) fn render_png(
    path: &Path,
    width: usize,
    height: usize,
    draw: impl FnOnce(&DrawingArea<BitMapBackend<'_>, Shift>) -> Result<(), CliError>,
) -> Result<(), CliError> {
    if !(64..=16384).contains(&width) || !(64..=16384).contains(&height) {
        return Err(CliError::input(format!("a figure of {width} x {height} pixels: each side must be 64 to 16384")));
    }
    if let Some(dir) = path.parent()
        && !dir.as_os_str().is_empty()
        && !dir.is_dir()
    {
        return Err(CliError::input(format!("--out {}: the folder {} does not exist", path.display(), dir.display())));
    }
    register_font()?;
    let (w, h) = (width as u32, height as u32);
    let mut buf = vec![0u8; width * height * 3];
    {
        let root = BitMapBackend::with_buffer(&mut buf, (w, h)).into_drawing_area();
        root.fill(&WHITE).map_err(draw_err)?;
        draw(&root)?;
        root.present().map_err(draw_err)?;
    }
    let mut bytes = Vec::new();
    {
        let mut encoder = png::Encoder::new(&mut bytes, w, h);
        encoder.set_color(png::ColorType::Rgb);
        encoder.set_depth(png::BitDepth::Eight);
        let mut writer = encoder.write_header().map_err(|e| CliError::input(format!("encoding the PNG: {e}")))?;
        writer.write_image_data(&buf).map_err(|e| CliError::input(format!("encoding the PNG: {e}")))?;
        writer.finish().map_err(|e| CliError::input(format!("encoding the PNG: {e}")))?;
    }
    crate::cmd::riemann::write_atomically(path, |out| Ok(out.write_all(&bytes)?))
}

/// One series of points.
pub(crate) struct Series {
    /// The legend label.
    pub label: String,
    /// The colour.
    pub colour: RGBColor,
    /// The points.
    pub points: Vec<(f64, f64)>,
}

/// One panel of profiles: particles as dots, the exact solution as a line.
pub(crate) struct Panel<'a> {
    pub title: String,
    pub x_label: &'a str,
    pub y_label: &'a str,
    pub series: &'a [Series],
    pub exact: Vec<(f64, f64)>,
    pub x_range: (f64, f64),
    pub legend: bool,
}

/// A tick label with as many decimals as the axis span needs, and no "-0".
pub(crate) fn tick(v: f64, span: f64) -> String {
    let decimals = if span > 0.0 { (1.0 - span.log10().floor()).clamp(0.0, 8.0) as usize } else { 2 };
    let v = if v.abs() < 1e-9 * span.abs() { 0.0 } else { v };
    if v != 0.0 && (v.abs() >= 1e5 || v.abs() < 1e-4) {
        return format!("{v:.1e}");
    }
    format!("{v:.decimals$}")
}

/// [lo, hi] padded by 5 % (a degenerate range by ±1 or ±5 %).
pub(crate) fn padded(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (lo, hi) =
        values.filter(|v| v.is_finite()).fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), v| (a.min(v), b.max(v)));
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = hi - lo;
    if span <= 1e-12 * lo.abs().max(hi.abs()) {
        let d = if lo == 0.0 { 1.0 } else { 0.05 * lo.abs() };
        return (lo - d, hi + d);
    }
    (lo - 0.05 * span, hi + 0.05 * span)
}

fn draw_panel(area: &DrawingArea<BitMapBackend<'_>, Shift>, p: &Panel<'_>) -> Result<(), CliError> {
    let y_range = padded(p.series.iter().flat_map(|s| s.points.iter().map(|q| q.1)).chain(p.exact.iter().map(|q| q.1)));
    let mut chart = ChartBuilder::on(area)
        .caption(&p.title, (FONT, 22))
        .margin(14)
        .x_label_area_size(46)
        .y_label_area_size(78)
        .build_cartesian_2d(p.x_range.0..p.x_range.1, y_range.0..y_range.1)
        .map_err(draw_err)?;
    chart
        .configure_mesh()
        .x_desc(p.x_label)
        .y_desc(p.y_label)
        .label_style((FONT, 16))
        .axis_desc_style((FONT, 18))
        .x_labels(8)
        .y_labels(8)
        .x_label_formatter(&|v| tick(*v, p.x_range.1 - p.x_range.0))
        .y_label_formatter(&|v| tick(*v, y_range.1 - y_range.0))
        .draw()
        .map_err(draw_err)?;
    let total: usize = p.series.iter().map(|s| s.points.len()).sum();
    let radius = if total > 20_000 {
        1
    } else if total > 3000 {
        2
    } else {
        3
    };
    for s in p.series {
        let c = s.colour;
        chart
            .draw_series(
                s.points
                    .iter()
                    .filter(|q| q.0 >= p.x_range.0 && q.0 <= p.x_range.1)
                    .map(|&q| Circle::new(q, radius, c.mix(0.75).filled())),
            )
            .map_err(draw_err)?
            .label(s.label.as_str())
            .legend(move |(x, y)| Circle::new((x + 10, y), 5, c.filled()));
    }
    if !p.exact.is_empty() {
        chart
            .draw_series(LineSeries::new(p.exact.iter().copied(), BLACK.stroke_width(2)))
            .map_err(draw_err)?
            .label("exact")
            .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], BLACK.stroke_width(2)));
    }
    if p.legend {
        chart
            .configure_series_labels()
            .background_style(WHITE.mix(0.85))
            .border_style(BLACK)
            .label_font((FONT, 16))
            .position(SeriesLabelPosition::UpperRight)
            .draw()
            .map_err(draw_err)?;
    }
    Ok(())
}

/// The label of a snapshot: its recorded scheme, else its file name.
fn label(snapshot: &Snapshot, path: &Path) -> String {
    let file = path.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
    match snapshot.metadata.get("scheme").and_then(MetaValue::as_str) {
        Some(s) => s.to_string(),
        None => file,
    }
}

/// The pressures of a snapshot: its own, or (γ − 1) ρ u.
fn pressures(s: &Snapshot, gamma: f64) -> Vec<f64> {
    s.pressures
        .clone()
        .unwrap_or_else(|| s.densities.iter().zip(&s.internal_energies).map(|(r, u)| (gamma - 1.0) * r * u).collect())
}

/// Runs `gdisph plot`.
pub fn run(a: &PlotArgs, _out: &mut dyn Write) -> Result<(), CliError> {
    let mut loaded = Vec::new();
    for path in &a.snapshots {
        let s = read_snapshot(path)?;
        let (problem, name) = resolve_problem(a.problem, &a.params, &s, path)?;
        loaded.push((path.clone(), s, problem, name));
    }
    let (first_path, first, problem, name) = &loaded[0];
    for (path, s, p, _) in &loaded[1..] {
        if p != problem {
            return Err(CliError::input(format!(
                "{}: a different problem than {} ({p:?} vs {problem:?})",
                path.display(),
                first_path.display()
            )));
        }
        if (s.time - first.time).abs() > 1e-9 * first.time.abs().max(1e-300) {
            return Err(CliError::input(format!(
                "{}: time {} differs from {}'s {}: one exact solution per figure",
                path.display(),
                s.time,
                first_path.display(),
                first.time
            )));
        }
    }
    // Unique labels: the scheme, with the file name when two snapshots share it.
    let mut labels: Vec<String> = loaded.iter().map(|(p, s, _, _)| label(s, p)).collect();
    for i in 0..labels.len() {
        if labels.iter().filter(|l| **l == labels[i]).count() > 1 {
            let file = loaded[i].0.file_name().map(|f| f.to_string_lossy().into_owned()).unwrap_or_default();
            if labels[i] != file {
                labels[i] = format!("{} ({file})", labels[i]);
            }
        }
    }
    let snapshots: Vec<(&Snapshot, String)> = loaded.iter().zip(labels).map(|((_, s, _, _), l)| (s, l)).collect();
    let canvas = Canvas { region: a.region, width: a.width, height: a.height, out: &a.out };
    draw(&canvas, &snapshots, problem, name)
}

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

/// A colour for v ∈ [0, 1] from a five-stop approximation of the viridis map.
pub(crate) fn viridis(v: f64) -> RGBColor {
    const STOPS: [(f64, f64, f64); 5] =
        [(68.0, 1.0, 84.0), (59.0, 82.0, 139.0), (33.0, 145.0, 140.0), (94.0, 201.0, 98.0), (253.0, 231.0, 37.0)];
    let v = if v.is_finite() { v.clamp(0.0, 1.0) } else { 0.0 };
    let x = v * 4.0;
    let k = (x.floor() as usize).min(3);
    let f = x - k as f64;
    let (a, b) = (STOPS[k], STOPS[k + 1]);
    let mix = |p: f64, q: f64| (p + f * (q - p)).round() as u8;
    RGBColor(mix(a.0, b.0), mix(a.1, b.1), mix(a.2, b.2))
}

/// Rows and columns of a grid of `n` density maps: one row up to three, else about square.
pub(crate) fn map_grid(n: usize) -> (usize, usize) {
    let cols = if n <= 3 { n.max(1) } else { (n as f64).sqrt().ceil() as usize };
    (n.div_ceil(cols), cols)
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

//! The figures' rendering library, shared by `gdisph plot`, `converge --plot`, `study` and
//! `precision`: a PNG canvas, panels of labelled series against an exact curve, colours and
//! the colour map, and ticks. [`snapshots`] draws snapshots of a problem against its exact
//! solution (the figure of `gdisph plot`).
//!
//! Pure Rust: plotters' bitmap backend, text in Noto Sans Regular compiled into the binary
//! (Apache-2.0, from the `ttf-noto-sans` crate; no system fonts are looked up), PNG from the
//! `png` crate, written atomically.

pub(crate) mod snapshots;

use crate::CliError;
use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::FontStyle;
use std::path::Path;

/// The font family name the bundled font is registered under.
pub(crate) const FONT: &str = "sans-serif";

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

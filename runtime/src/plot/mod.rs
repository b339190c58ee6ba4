//! Figures of a run, as PNG and SVG, from its [`Recording`]: the §5 figures of the paper
//! (Fig. 4–14) for the arm ([`arm`]), one line per joint for a robot ([`chain`]);
//! [`run_plots`] draws the set of the run's plant. The box plots of a study use the same
//! machinery (`crate::study::plot`).
//!
//! Text uses the embedded DejaVu Sans (`assets/DejaVuSans.ttf`, registered once as
//! `sans-serif`), so rendering does not depend on system fonts. Long series are decimated before
//! drawing by keeping, per bucket of about one pixel column, the first, minimum, maximum and last
//! point: the envelope of a chattering signal is kept exactly. Every file is written atomically
//! (temporary sibling, then rename; see [`crate::atomic`]); the SVG is rendered into memory, and
//! the same rows give the same SVG bytes.

use std::ops::Range;
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use plotters::coord::Shift;
use plotters::prelude::*;
use plotters::style::text_anchor::{HPos, Pos, VPos};

pub mod arm;
pub mod chain;

pub use arm::{overlay_error, scenario_plots};

use crate::atomic::{self, OutputError};
use crate::recording::Recording;
use crate::run::RunResult;

/// Why a figure could not be made; names the file.
#[derive(Debug, thiserror::Error)]
pub enum PlotError {
    /// Drawing failed, or there was nothing to draw.
    #[error("cannot plot {path}: {message}")]
    Draw { path: PathBuf, message: String },
    /// The finished figure could not be written.
    #[error(transparent)]
    Output(#[from] OutputError),
}

/// Writes the figures of `result` into `dir` (created if missing), each as `.png` and `.svg`:
/// the arm's five ([`scenario_plots`]) for a planar end point, else a robot's four
/// ([`chain::robot_plots`]). Returns the files written, PNG before SVG.
pub fn run_plots(dir: &Path, result: &RunResult) -> Result<Vec<PathBuf>, PlotError> {
    if result.record.columns().point_dim() == 2 {
        scenario_plots(dir, &result.name, &result.record)
    } else {
        chain::robot_plots(dir, result)
    }
}

/// `dir`, created if missing.
pub(crate) fn create_dir(dir: &Path) -> Result<(), OutputError> {
    std::fs::create_dir_all(dir).map_err(|source| OutputError {
        path: dir.to_path_buf(),
        source,
    })
}

/// One line per joint of `f(row, i)` against t, labelled `label(i)`, in the colours `colors`
/// (cycled).
pub(crate) fn per_joint(
    rec: &Recording,
    colors: &[RGBColor],
    label: impl Fn(usize) -> String,
    f: impl Fn(&crate::recording::Tick<'_>, usize) -> f64,
) -> Vec<Line> {
    (0..rec.dof())
        .map(|i| Line {
            label: label(i),
            color: colors[i % colors.len()],
            width: 1,
            dashed: false,
            points: decimate(&rec.iter().map(|r| (r.t(), f(&r, i))).collect::<Vec<_>>()),
        })
        .collect()
}

/// Size of a single-panel time figure, px.
pub const SIZE_SINGLE: (u32, u32) = (1000, 560);
/// Size of a two-panel time figure, px.
pub const SIZE_DOUBLE: (u32, u32) = (1000, 820);
/// Size of the end-point path figure, px.
pub const SIZE_PATH: (u32, u32) = (820, 820);

/// Points kept per drawn time series at most: 4 per bucket (see the module docs).
pub(crate) const BUCKETS: usize = 1000;
/// Points kept of the end-point path at most.
pub(crate) const PATH_POINTS: usize = 4000;

pub(crate) const C1: RGBColor = RGBColor(31, 119, 180); // channel 1, run 1: blue
pub(crate) const C2: RGBColor = RGBColor(214, 39, 40); // channel 2, run 2: red
/// Lines of one figure in order (runs, or a robot's joints): matplotlib's `tab10` colours.
pub(crate) const PALETTE: [RGBColor; 10] = [
    C1,
    C2,
    RGBColor(44, 160, 44),
    RGBColor(255, 127, 14),
    RGBColor(148, 103, 189),
    RGBColor(23, 190, 207),
    RGBColor(140, 86, 75),
    RGBColor(227, 119, 194),
    RGBColor(127, 127, 127),
    RGBColor(188, 189, 34),
];
pub(crate) const REF_COLOR: RGBColor = RGBColor(40, 40, 40);
const GRID_BOLD: RGBColor = RGBColor(205, 205, 205);
const GRID_LIGHT: RGBColor = RGBColor(236, 236, 236);

pub(crate) const FONT: &str = "sans-serif";
pub(crate) const TITLE_PX: u32 = 24;
pub(crate) const CAPTION_PX: u32 = 18;
const AXIS_PX: u32 = 17;
pub(crate) const TICK_PX: u32 = 14;
const LEGEND_PX: u32 = 15;

pub(crate) const MARGIN: u32 = 14;
pub(crate) const X_LABEL_AREA: u32 = 52;
pub(crate) const Y_LABEL_AREA: u32 = 80;
/// Tick labels per axis at most.
const X_TICKS: usize = 11;
pub(crate) const Y_TICKS: usize = 9;
/// Legend column of a time panel: row height, swatch length, px.
const LEGEND_ROW: i32 = 24;
const LEGEND_SWATCH: i32 = 24;

/// Registers the embedded font once; plotters' ab_glyph text needs it.
pub(crate) fn ensure_font() -> Result<(), String> {
    static REGISTERED: OnceLock<Result<(), String>> = OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            plotters::style::register_font(
                FONT,
                FontStyle::Normal,
                include_bytes!("../../../assets/DejaVuSans.ttf"),
            )
            .map_err(|_| "the embedded font assets/DejaVuSans.ttf is not a valid font".to_string())
        })
        .clone()
}

/// One drawn line.
pub(crate) struct Line {
    pub(crate) label: String,
    pub(crate) color: RGBColor,
    pub(crate) width: u32,
    pub(crate) dashed: bool,
    pub(crate) points: Vec<(f64, f64)>,
}

/// A point marker with a legend entry.
pub(crate) struct Marker {
    label: String,
    color: RGBColor,
    filled: bool,
    at: (f64, f64),
}

/// One panel of a time figure.
pub(crate) struct Panel {
    pub(crate) caption: Option<String>,
    pub(crate) y_label: String,
    pub(crate) lines: Vec<Line>,
    pub(crate) log_y: bool,
}

pub(crate) enum Figure {
    /// Panels stacked vertically, sharing the time axis.
    Time {
        title: String,
        t: Range<f64>,
        panels: Vec<Panel>,
    },
    /// An X–Y plot with equal scales on both axes.
    Path {
        title: String,
        lines: Vec<Line>,
        markers: Vec<Marker>,
    },
}

/// Draws each `(name, figure, size)` to `dir/name.{png,svg}` ([`render`]). The figures are
/// independent: drawn on scoped threads, collected in order (so the files listed, and the first
/// error reported, do not depend on scheduling).
pub(crate) fn render_all(
    dir: &Path,
    empty: bool,
    figures: &[(&str, Figure, (u32, u32))],
) -> Result<Vec<PathBuf>, PlotError> {
    let results: Vec<Result<[PathBuf; 2], PlotError>> = std::thread::scope(|scope| {
        let handles: Vec<_> = figures
            .iter()
            .map(|(name, fig, size)| {
                let stem = dir.join(name);
                scope.spawn(move || render(&stem, empty, fig, *size))
            })
            .collect();
        handles
            .into_iter()
            .map(|h| {
                h.join()
                    .unwrap_or_else(|panic| std::panic::resume_unwind(panic))
            })
            .collect()
    });
    let mut written = Vec::with_capacity(2 * figures.len());
    for r in results {
        written.extend(r?);
    }
    Ok(written)
}

/// A figure that draws itself on any plotters backend (a line figure here, a box plot in
/// `crate::study::plot`), so that [`render`] writes both formats of every kind.
pub(crate) trait Drawable {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB>;
}

impl Drawable for Figure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        draw(root, self)
    }
}

/// Draws `fig` to `stem.png` and `stem.svg`, atomically (`empty`: refused, nothing to plot).
pub(crate) fn render<F: Drawable>(
    stem: &Path,
    empty: bool,
    fig: &F,
    size: (u32, u32),
) -> Result<[PathBuf; 2], PlotError> {
    let png = with_ext(stem, "png");
    let svg = with_ext(stem, "svg");
    let fail = |path: &Path, message: String| PlotError::Draw {
        path: path.to_path_buf(),
        message,
    };
    if empty {
        return Err(fail(&png, "no samples to plot".into()));
    }
    ensure_font().map_err(|m| fail(&png, m))?;

    let mut rgb = vec![0u8; 3 * size.0 as usize * size.1 as usize];
    {
        let root = BitMapBackend::with_buffer(&mut rgb, size).into_drawing_area();
        fig.draw(&root)
            .and_then(|()| root.present())
            .map_err(|e| fail(&png, e.to_string()))?;
    }
    let encoded = encode_png(&rgb, size).map_err(|e| fail(&png, e.to_string()))?;
    atomic::write_atomic(&png, &encoded)?;

    let mut text = String::new();
    {
        let root = SVGBackend::with_string(&mut text, size).into_drawing_area();
        fig.draw(&root)
            .and_then(|()| root.present())
            .map_err(|e| fail(&svg, e.to_string()))?;
    }
    atomic::write_atomic(&svg, text.as_bytes())?;
    Ok([png, svg])
}

/// An 8-bit RGB image as PNG bytes (the `png` crate; plotters' own encoder would pull in `image`
/// and its JPEG decoder for this one call).
fn encode_png(rgb: &[u8], (width, height): (u32, u32)) -> Result<Vec<u8>, png::EncodingError> {
    let mut bytes = Vec::new();
    let mut encoder = png::Encoder::new(&mut bytes, width, height);
    encoder.set_color(png::ColorType::Rgb);
    encoder.set_depth(png::BitDepth::Eight);
    encoder.write_header()?.write_image_data(rgb)?;
    Ok(bytes)
}

/// `stem` + `.ext`, keeping any dots already in the stem (`s5-pp-dsmc-eta1.5` stays whole).
pub(crate) fn with_ext(stem: &Path, ext: &str) -> PathBuf {
    let mut s = stem.as_os_str().to_os_string();
    s.push(".");
    s.push(ext);
    PathBuf::from(s)
}

pub(crate) type DrawResult<DB> =
    Result<(), DrawingAreaErrorKind<<DB as DrawingBackend>::ErrorType>>;

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, fig: &Figure) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    match fig {
        Figure::Time { title, t, panels } => {
            let body = root.titled(title, (FONT, TITLE_PX).into_font().color(&BLACK))?;
            // One legend column width for all panels, so that their time axes line up.
            let legend_font: TextStyle = (FONT, LEGEND_PX).into_font().into();
            let mut label_w = 0;
            for l in panels.iter().flat_map(|p| &p.lines) {
                label_w = label_w.max(body.estimate_text_size(&l.label, &legend_font)?.0);
            }
            let w = body.dim_in_pixel().0;
            let legend_w = (label_w + LEGEND_SWATCH as u32 + 44).clamp(100, w / 3);
            let areas = body.split_evenly((panels.len(), 1));
            for (i, (area, panel)) in areas.iter().zip(panels).enumerate() {
                // Only the bottom panel names the shared time axis.
                let x_label = if i + 1 == panels.len() { "t (s)" } else { "" };
                draw_panel(area, t.clone(), x_label, legend_w, panel)?;
            }
        }
        Figure::Path {
            title,
            lines,
            markers,
        } => {
            let body = root.titled(title, (FONT, TITLE_PX).into_font().color(&BLACK))?;
            draw_path(&body, lines, markers)?;
        }
    }
    Ok(())
}

fn draw_panel<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    t: Range<f64>,
    x_label: &str,
    legend_w: u32,
    panel: &Panel,
) -> DrawResult<DB> {
    // The legend gets its own column right of the plot, so it never hides data.
    let (w, _) = area.dim_in_pixel();
    let (plot_area, legend_area) = area.split_horizontally(w.saturating_sub(legend_w));

    let mut builder = ChartBuilder::on(&plot_area);
    builder
        .margin(MARGIN)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA);
    if let Some(c) = &panel.caption {
        builder.caption(c, (FONT, CAPTION_PX).into_font().color(&BLACK));
    }
    let all = panel
        .lines
        .iter()
        .flat_map(|l| l.points.iter().map(|p| p.1));
    let x_fmt = tick_formatter(t.start, t.end, X_TICKS);
    let top = if panel.log_y {
        let (lo, hi) = log_range(all);
        let mut chart = builder.build_cartesian_2d(t, (lo..hi).log_scale())?;
        style_mesh(&mut chart.configure_mesh(), x_label, &panel.y_label)
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&|v| fmt_num(*v))
            .draw()?;
        let clamped: Vec<Line> = panel
            .lines
            .iter()
            .map(|l| Line {
                label: l.label.clone(),
                color: l.color,
                width: l.width,
                dashed: l.dashed,
                points: l.points.iter().map(|&(x, y)| (x, y.max(lo))).collect(),
            })
            .collect();
        draw_lines(&mut chart, &clamped, &[], false)?;
        chart.plotting_area().get_pixel_range().1.start
    } else {
        let y = padded_range(all);
        let y_fmt = tick_formatter(y.start, y.end, Y_TICKS);
        let mut chart = builder.build_cartesian_2d(t, y)?;
        style_mesh(&mut chart.configure_mesh(), x_label, &panel.y_label)
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .draw()?;
        draw_lines(&mut chart, &panel.lines, &[], false)?;
        chart.plotting_area().get_pixel_range().1.start
    };
    draw_legend_column(&legend_area, top, &panel.lines)
}

/// The common look of every mesh: axis names, fonts, a light grid.
pub(crate) fn style_mesh<'m, 'a, 'b, DB, X, Y>(
    mesh: &'m mut plotters::chart::MeshStyle<'a, 'b, X, Y, DB>,
    x_label: &str,
    y_label: &str,
) -> &'m mut plotters::chart::MeshStyle<'a, 'b, X, Y, DB>
where
    DB: DrawingBackend,
    X: Ranged<ValueType = f64> + plotters::coord::ranged1d::ValueFormatter<f64>,
    Y: Ranged<ValueType = f64> + plotters::coord::ranged1d::ValueFormatter<f64>,
{
    mesh.x_desc(x_label)
        .y_desc(y_label)
        .axis_desc_style((FONT, AXIS_PX).into_font().color(&BLACK))
        .label_style((FONT, TICK_PX).into_font().color(&BLACK))
        .x_labels(X_TICKS)
        .y_labels(Y_TICKS)
        .bold_line_style(GRID_BOLD)
        .light_line_style(GRID_LIGHT)
        .max_light_lines(4)
}

/// A legend drawn in its own column, rows starting level with the plot's top edge `top_px`
/// (absolute pixel row).
fn draw_legend_column<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    top_px: i32,
    lines: &[Line],
) -> DrawResult<DB> {
    let y0 = top_px - area.get_base_pixel().1 + LEGEND_ROW / 2;
    let font = (FONT, LEGEND_PX)
        .into_font()
        .color(&BLACK)
        .pos(Pos::new(HPos::Left, VPos::Center));
    for (i, l) in lines.iter().enumerate() {
        let y = y0 + i as i32 * LEGEND_ROW;
        let (x0, x1) = (8, 8 + LEGEND_SWATCH);
        let style = l.color.stroke_width(l.width.max(2));
        if l.dashed {
            area.draw(&PathElement::new(vec![(x0, y), (x0 + 9, y)], style))?;
            area.draw(&PathElement::new(vec![(x1 - 9, y), (x1, y)], style))?;
        } else {
            area.draw(&PathElement::new(vec![(x0, y), (x1, y)], style))?;
        }
        area.draw(&Text::new(l.label.clone(), (x1 + 8, y), font.clone()))?;
    }
    Ok(())
}

fn draw_path<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    lines: &[Line],
    markers: &[Marker],
) -> DrawResult<DB> {
    // Equal aspect: the plotting area is the area less the margins and label areas; give both
    // axes the same metres per pixel.
    let (w, h) = area.dim_in_pixel();
    let pw = w.saturating_sub(3 * MARGIN + Y_LABEL_AREA).max(1) as f64;
    let ph = h.saturating_sub(2 * MARGIN + X_LABEL_AREA).max(1) as f64;
    let xs = padded_bounds(
        lines.iter().flat_map(|l| l.points.iter().map(|p| p.0)),
        0.06,
    );
    let ys = padded_bounds(
        lines.iter().flat_map(|l| l.points.iter().map(|p| p.1)),
        0.06,
    );
    let scale = ((xs.1 - xs.0) / pw).max((ys.1 - ys.0) / ph);
    let cx = 0.5 * (xs.0 + xs.1);
    let cy = 0.5 * (ys.0 + ys.1);
    let (x_lo, x_hi) = (cx - 0.5 * scale * pw, cx + 0.5 * scale * pw);
    let (y_lo, y_hi) = (cy - 0.5 * scale * ph, cy + 0.5 * scale * ph);

    let mut chart = ChartBuilder::on(area)
        .margin(MARGIN)
        .margin_right(2 * MARGIN)
        .x_label_area_size(X_LABEL_AREA)
        .y_label_area_size(Y_LABEL_AREA)
        .build_cartesian_2d(x_lo..x_hi, y_lo..y_hi)?;
    let x_fmt = tick_formatter(x_lo, x_hi, X_TICKS);
    let y_fmt = tick_formatter(y_lo, y_hi, X_TICKS);
    // Same tick count on both axes: the grid is square like the scales.
    style_mesh(&mut chart.configure_mesh(), "X (m)", "Y (m)")
        .y_labels(X_TICKS)
        .x_label_formatter(&x_fmt)
        .y_label_formatter(&y_fmt)
        .draw()?;
    draw_lines(&mut chart, lines, markers, true)
}

/// Draws the lines and markers, and with `legend` their legend inside the plot (upper right, on a
/// translucent box).
fn draw_lines<'a, DB: DrawingBackend + 'a, CT: CoordTranslate<From = (f64, f64)>>(
    chart: &mut ChartContext<'a, DB, CT>,
    lines: &[Line],
    markers: &[Marker],
    legend: bool,
) -> DrawResult<DB> {
    for l in lines {
        let style = l.color.stroke_width(l.width);
        let anno = if l.dashed {
            chart.draw_series(DashedLineSeries::new(l.points.iter().copied(), 6, 4, style))?
        } else {
            chart.draw_series(LineSeries::new(l.points.iter().copied(), style))?
        };
        let legend_style = l.color.stroke_width(l.width.max(2));
        if l.dashed {
            anno.label(l.label.as_str()).legend(move |(x, y)| {
                EmptyElement::at((x, y))
                    + PathElement::new(vec![(0, 0), (7, 0)], legend_style)
                    + PathElement::new(vec![(12, 0), (20, 0)], legend_style)
            });
        } else {
            anno.label(l.label.as_str())
                .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], legend_style));
        }
    }
    for m in markers {
        let style = if m.filled {
            m.color.filled()
        } else {
            m.color.stroke_width(2)
        };
        chart
            .draw_series(std::iter::once(Circle::new(m.at, 6, style)))?
            .label(m.label.as_str())
            .legend(move |(x, y)| Circle::new((x + 10, y), 5, style));
    }
    if !legend {
        return Ok(());
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .margin(8)
        .legend_area_size(28)
        .label_font((FONT, LEGEND_PX).into_font().color(&BLACK))
        .background_style(WHITE.mix(0.85))
        .border_style(RGBColor(150, 150, 150))
        .draw()?;
    Ok(())
}

/// [t_first, t_last] over the finite times, or [0, 1] if there are none.
pub(crate) fn time_span(times: impl Iterator<Item = f64>) -> Range<f64> {
    let (lo, hi) = bounds(times).unwrap_or((0.0, 1.0));
    if hi > lo {
        lo..hi
    } else {
        lo..lo + 1.0
    }
}

/// (min, max) of the finite values, if any.
fn bounds(values: impl Iterator<Item = f64>) -> Option<(f64, f64)> {
    values
        .filter(|v| v.is_finite())
        .fold(None, |acc, v| match acc {
            None => Some((v, v)),
            Some((lo, hi)) => Some((lo.min(v), hi.max(v))),
        })
}

/// Bounds padded by `frac` of the span on each side; a flat or empty series gets a unit-size
/// (or 10 %-of-value) range around its value.
fn padded_bounds(values: impl Iterator<Item = f64>, frac: f64) -> (f64, f64) {
    let (lo, hi) = bounds(values).unwrap_or((0.0, 0.0));
    let span = hi - lo;
    if span <= 1e-12 * hi.abs().max(lo.abs()).max(1e-300) {
        let half = if lo == 0.0 { 1.0 } else { 0.1 * lo.abs() };
        return (lo - half, hi + half);
    }
    (lo - frac * span, hi + frac * span)
}

pub(crate) fn padded_range(values: impl Iterator<Item = f64>) -> Range<f64> {
    let (lo, hi) = padded_bounds(values, 0.05);
    lo..hi
}

/// A log-axis range covering the positive finite values, at most 6 decades deep.
pub(crate) fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let Some((lo, hi)) = bounds(values.filter(|v| *v > 0.0)) else {
        return (1e-3, 1.0);
    };
    let lo = lo.max(hi * 1e-6);
    let lo = 10f64.powf(lo.log10().floor());
    let hi = 10f64.powf(hi.log10().ceil());
    if hi > lo {
        (lo, hi)
    } else {
        (lo, lo * 10.0)
    }
}

/// Keeps, per bucket, the first, minimum, maximum and last point (in order), so that a series of
/// any length draws as at most `4 * BUCKETS` points with its envelope intact. Drops non-finite
/// points.
pub(crate) fn decimate(points: &[(f64, f64)]) -> Vec<(f64, f64)> {
    let points: Vec<(f64, f64)> = points
        .iter()
        .copied()
        .filter(|p| p.0.is_finite() && p.1.is_finite())
        .collect();
    let n = points.len();
    if n <= 4 * BUCKETS {
        return points;
    }
    let mut out = Vec::with_capacity(4 * BUCKETS);
    for b in 0..BUCKETS {
        let (lo, hi) = (b * n / BUCKETS, (b + 1) * n / BUCKETS);
        let chunk = &points[lo..hi];
        let (mut imin, mut imax) = (0, 0);
        for (i, p) in chunk.iter().enumerate() {
            if p.1 < chunk[imin].1 {
                imin = i;
            }
            if p.1 > chunk[imax].1 {
                imax = i;
            }
        }
        let mut idx = [0, imin.min(imax), imin.max(imax), chunk.len() - 1];
        idx.sort_unstable();
        let mut prev = usize::MAX;
        for i in idx {
            if i != prev {
                out.push(chunk[i]);
                prev = i;
            }
        }
    }
    out
}

/// Formats the ticks of an axis over [lo, hi] with at most `max_ticks` labels: a fixed number of
/// decimals, enough for the tick step plotters will choose (1, 2 or 5 × 10^k), and no "-0".
pub(crate) fn tick_formatter(lo: f64, hi: f64, max_ticks: usize) -> impl Fn(&f64) -> String {
    let span = hi - lo;
    let mag = lo.abs().max(hi.abs());
    let step = tick_step(span, max_ticks);
    let scientific = span.is_nan() || span <= 0.0 || mag >= 1e6 || step < 1e-5;
    let decimals = (-(step.log10() + 1e-9).floor()).max(0.0) as usize;
    move |v: &f64| {
        let v = if v.abs() < 1e-6 * step { 0.0 } else { *v };
        if scientific && v != 0.0 {
            format!("{v:.2e}")
        } else {
            format!("{v:.decimals$}")
        }
    }
}

/// The smallest step of the form {1, 2, 5} × 10^k giving at most `max_ticks` ticks over `span`.
fn tick_step(span: f64, max_ticks: usize) -> f64 {
    if !(span > 0.0 && span.is_finite()) {
        return 1.0;
    }
    let e0 = span.log10().floor() as i32;
    for e in (e0 - 3)..=(e0 + 1) {
        for m in [1.0, 2.0, 5.0] {
            let step = m * 10f64.powi(e);
            if ((span / step).floor() as usize) < max_ticks.max(2) {
                return step;
            }
        }
    }
    10f64.powi(e0 + 1)
}

/// Short number for labels: up to 4 significant digits, no trailing zeros.
pub(crate) fn fmt_num(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let a = v.abs();
    if !(1e-3..1e5).contains(&a) {
        return format!("{v:e}");
    }
    let digits = (3 - a.log10().floor() as i32).max(0) as usize;
    let s = format!("{v:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn decimation_keeps_envelope_and_order() {
        let pts: Vec<(f64, f64)> = (0..20_000)
            .map(|k| (k as f64, if k % 2 == 0 { 1.0 } else { -1.0 }))
            .collect();
        let d = decimate(&pts);
        assert!(d.len() <= 4 * BUCKETS);
        assert!(d.windows(2).all(|w| w[0].0 < w[1].0), "time order kept");
        assert_eq!(d.first(), pts.first());
        assert_eq!(d.last(), pts.last());
        assert!(d.iter().any(|p| p.1 == 1.0) && d.iter().any(|p| p.1 == -1.0));
        // Short series are kept whole; non-finite points dropped.
        let short = vec![(0.0, 1.0), (1.0, f64::NAN), (2.0, 3.0)];
        assert_eq!(decimate(&short), vec![(0.0, 1.0), (2.0, 3.0)]);
    }

    #[test]
    fn ranges() {
        assert_eq!(padded_bounds([0.0, 0.0].into_iter(), 0.05), (-1.0, 1.0));
        assert_eq!(padded_bounds([2.0].into_iter(), 0.05), (1.8, 2.2));
        let (lo, hi) = padded_bounds([0.0, 10.0, f64::NAN].into_iter(), 0.05);
        assert_eq!((lo, hi), (-0.5, 10.5));
        assert_eq!(log_range([0.02, 3.0, 0.0].into_iter()), (0.01, 10.0));
        assert_eq!(log_range([1e-12, 1.0].into_iter()), (1e-6, 1.0));
        assert_eq!(time_span([].into_iter()), 0.0..1.0);
    }

    #[test]
    fn extension_keeps_dots_in_stem() {
        assert_eq!(
            with_ext(Path::new("out/s5-pp-dsmc-eta1.5/overlay"), "svg"),
            PathBuf::from("out/s5-pp-dsmc-eta1.5/overlay.svg")
        );
        assert_eq!(
            with_ext(Path::new("a/eta1.5"), "png"),
            PathBuf::from("a/eta1.5.png")
        );
    }

    #[test]
    fn tick_labels() {
        let f = tick_formatter(-0.27, 0.03, 9);
        assert_eq!(f(&-1e-17), "0.00");
        assert_eq!(f(&-0.25), "-0.25");
        let f = tick_formatter(-90.0, 125.0, 9);
        assert_eq!(f(&120.0), "120");
        let f = tick_formatter(0.0, 10.0, 11);
        assert_eq!(f(&3.0), "3");
        let f = tick_formatter(0.21, 0.39, 11);
        assert_eq!(f(&0.24), "0.24");
        assert_eq!(tick_step(10.0, 11), 1.0);
        assert_eq!(tick_step(0.3, 9), 0.05);
        assert_eq!(tick_step(215.0, 9), 50.0);
    }

    #[test]
    fn number_labels() {
        assert_eq!(fmt_num(0.0), "0");
        assert_eq!(fmt_num(0.01), "0.01");
        assert_eq!(fmt_num(100.0), "100");
        assert_eq!(fmt_num(2.5), "2.5");
        assert_eq!(fmt_num(1e-4), "1e-4");
    }
}

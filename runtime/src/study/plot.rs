//! Box plots of a study (issue 14, "box plots (PNG + SVG) of error and chattering per law"):
//! one metric, one box per law, laws on the x axis in the order given.
//!
//! - **Box**: the lower and upper quartiles Q(0.25), Q(0.75) and the median (a thick line),
//!   type-7 quantiles ([`super::stats::quantile`]) over the runs that did not diverge.
//! - **Whiskers**: Tukey's, to the furthest run within 1.5 IQR of the box (IQR = Q3 − Q1);
//!   runs beyond are **outliers**, drawn as open circles. So every run is visible: inside the
//!   whiskers or as a point.
//! - **Log scale** (`log_y`, meant for the error and chattering metrics, which span decades
//!   across laws): the statistics are taken of log10 of the values, so the box and the 1.5 IQR
//!   rule are those of the drawn axis; values ≤ 0 cannot be drawn there and are left out (their
//!   number is in the subtitle). The axis covers at most 6 decades below the largest value
//!   (values further down sit on the bottom edge), as the other log figures of
//!   [`crate::plot`].
//! - Diverged runs (absent values) are left out of the box; a law's label says how many there
//!   were, `name (k diverged)`.
//!
//! The figure reuses the look of [`crate::plot`]: the embedded font, the mesh style, the
//! palette and its atomic PNG + SVG writing (temporary sibling, then rename); the same values
//! give the same SVG bytes.

use std::path::{Path, PathBuf};

use plotters::coord::Shift;
use plotters::prelude::*;

use super::stats::quantile;
use crate::atomic::OutputError;
use crate::plot::{
    fmt_num, log_range, padded_range, style_mesh, tick_formatter, with_ext, DrawResult, Drawable,
    PlotError, CAPTION_PX, FONT, MARGIN, PALETTE, SIZE_SINGLE, TICK_PX, TITLE_PX, X_LABEL_AREA,
    Y_LABEL_AREA, Y_TICKS,
};

/// Up to this many laws their names are written level under the boxes; more (a study of both
/// sensings) are written upright, in a taller label area.
const LEVEL_LABELS: usize = 7;
/// The label area for upright names, px.
const UPRIGHT_LABEL_AREA: u32 = 180;

/// Half the width of a box, in x units (laws are 1 apart).
const HALF_BOX: f64 = 0.3;
/// Half the width of a whisker's cap, in x units.
const HALF_CAP: f64 = 0.15;
/// Radius of an outlier's circle, px.
const OUTLIER_PX: u32 = 3;

/// The five numbers and the outliers of one box, in the unit of the values it was computed from.
#[derive(Clone, Debug, PartialEq)]
pub struct BoxStats {
    /// Q(0.25), Q(0.5), Q(0.75).
    pub q1: f64,
    pub median: f64,
    pub q3: f64,
    /// The smallest and the largest value within [Q1 − 1.5 IQR, Q3 + 1.5 IQR].
    pub whisker_lo: f64,
    pub whisker_hi: f64,
    /// The values outside the whiskers, ascending.
    pub outliers: Vec<f64>,
}

/// The [`BoxStats`] of the finite `values` (any order); `None` if there are none.
pub fn box_stats(values: &[f64]) -> Option<BoxStats> {
    let mut v: Vec<f64> = values.iter().copied().filter(|x| x.is_finite()).collect();
    v.sort_by(f64::total_cmp);
    let (q1, median, q3) = (quantile(&v, 0.25)?, quantile(&v, 0.5)?, quantile(&v, 0.75)?);
    let iqr = q3 - q1;
    let (lo_fence, hi_fence) = (q1 - 1.5 * iqr, q3 + 1.5 * iqr);
    let inside = |x: &&f64| (lo_fence..=hi_fence).contains(*x);
    // Q1 and Q3 lie within the fences, and between order statistics: some value is inside.
    let whisker_lo = *v.iter().find(inside).unwrap_or(&q1);
    let whisker_hi = *v.iter().rev().find(inside).unwrap_or(&q3);
    let outliers = v.iter().copied().filter(|x| !inside(&x)).collect();
    Some(BoxStats {
        q1,
        median,
        q3,
        whisker_lo,
        whisker_hi,
        outliers,
    })
}

/// The x axis: laws at 0, 1, …, n − 1 over [−0.5, n − 0.5], one tick per law.
struct LawAxis {
    n: usize,
    inner: plotters::coord::types::RangedCoordf64,
}

impl Ranged for LawAxis {
    type FormatOption = plotters::coord::ranged1d::DefaultFormatting;
    type ValueType = f64;

    fn map(&self, value: &f64, limit: (i32, i32)) -> i32 {
        self.inner.map(value, limit)
    }

    fn key_points<Hint: plotters::coord::ranged1d::KeyPointHint>(&self, _: Hint) -> Vec<f64> {
        (0..self.n).map(|i| i as f64).collect()
    }

    fn range(&self) -> std::ops::Range<f64> {
        self.inner.range()
    }
}

/// One law's box, ready to draw (in drawn units: log10 values on a log axis are converted back).
struct DrawnBox {
    label: String,
    stats: Option<BoxStats>,
}

struct BoxFigure {
    title: String,
    subtitle: String,
    y_label: String,
    log_y: bool,
    boxes: Vec<DrawnBox>,
}

/// Writes `stem.png` and `stem.svg`: a box plot of one metric per law (module docs). `groups` are
/// (law name, the metric of each run, `None` for a diverged run), drawn left to right in that
/// order; `metric` names the metric ("RMS error") and `unit` its unit ("mm"), which head the
/// figure and its y axis. The parent directory is created if missing. Returns the two files,
/// PNG first. Refuses (nothing written) an empty `groups` or one without any value to draw.
pub fn box_plot(
    stem: &Path,
    metric: &str,
    unit: &str,
    groups: &[(&str, &[Option<f64>])],
    log_y: bool,
) -> Result<[PathBuf; 2], PlotError> {
    let png = with_ext(stem, "png");
    let fail = |message: String| PlotError::Draw {
        path: png.clone(),
        message,
    };
    if groups.is_empty() {
        return Err(fail("no laws to plot".into()));
    }
    let mut left_out = 0;
    let mut runs = 0;
    let boxes: Vec<DrawnBox> = groups
        .iter()
        .map(|(name, values)| {
            runs = runs.max(values.len());
            let present: Vec<f64> = values
                .iter()
                .flatten()
                .copied()
                .filter(|v| v.is_finite())
                .collect();
            let diverged = values.len() - present.len();
            let stats = if log_y {
                left_out += present.iter().filter(|v| **v <= 0.0).count();
                let logs: Vec<f64> = present
                    .iter()
                    .filter(|v| **v > 0.0)
                    .map(|v| v.log10())
                    .collect();
                box_stats(&logs).map(|b| {
                    let e = |x: f64| 10f64.powf(x);
                    BoxStats {
                        q1: e(b.q1),
                        median: e(b.median),
                        q3: e(b.q3),
                        whisker_lo: e(b.whisker_lo),
                        whisker_hi: e(b.whisker_hi),
                        outliers: b.outliers.into_iter().map(e).collect(),
                    }
                })
            } else {
                box_stats(&present)
            };
            let label = if diverged > 0 {
                format!("{name} ({diverged} diverged)")
            } else {
                name.to_string()
            };
            DrawnBox { label, stats }
        })
        .collect();
    if boxes.iter().all(|b| b.stats.is_none()) {
        let what = if log_y {
            "no converged run with a positive value to plot on a log scale"
        } else {
            "no converged run to plot"
        };
        return Err(fail(what.into()));
    }
    let mut subtitle = format!(
        "{runs} runs; box: quartiles, line: median; whiskers: furthest run within 1.5 IQR{}",
        if log_y { " (of log10)" } else { "" }
    );
    if left_out > 0 {
        subtitle.push_str(&format!("; {left_out} values ≤ 0 not shown"));
    }
    let fig = BoxFigure {
        title: format!("{metric} ({unit}) per law"),
        subtitle,
        y_label: format!("{metric} ({unit})"),
        log_y,
        boxes,
    };
    render(stem, &fig)
}

/// Draws `fig` to `stem.png` and `stem.svg` with [`crate::plot`]'s writer, creating `stem`'s
/// directory first.
fn render(stem: &Path, fig: &BoxFigure) -> Result<[PathBuf; 2], PlotError> {
    if let Some(parent) = stem.parent().filter(|p| !p.as_os_str().is_empty()) {
        std::fs::create_dir_all(parent).map_err(|source| OutputError {
            path: parent.to_path_buf(),
            source,
        })?;
    }
    crate::plot::render(stem, false, fig, SIZE_SINGLE)
}

impl Drawable for BoxFigure {
    fn draw<DB: DrawingBackend>(&self, root: &DrawingArea<DB, Shift>) -> DrawResult<DB> {
        draw(root, self)
    }
}

fn draw<DB: DrawingBackend>(root: &DrawingArea<DB, Shift>, fig: &BoxFigure) -> DrawResult<DB> {
    root.fill(&WHITE)?;
    let body = root.titled(&fig.title, (FONT, TITLE_PX).into_font().color(&BLACK))?;
    let n = fig.boxes.len();
    let x = LawAxis {
        n,
        inner: (-0.5..n as f64 - 0.5).into(),
    };
    let all = || {
        fig.boxes
            .iter()
            .filter_map(|b| b.stats.as_ref())
            .flat_map(|s| {
                [s.whisker_lo, s.q1, s.median, s.q3, s.whisker_hi]
                    .into_iter()
                    .chain(s.outliers.iter().copied())
            })
    };
    let labels: Vec<String> = fig.boxes.iter().map(|b| b.label.clone()).collect();
    let upright = n > LEVEL_LABELS;
    let axis_labels = labels.clone();
    let x_fmt = move |v: &f64| {
        let i = v.round();
        if upright {
            String::new() // written by `upright_names`
        } else if (v - i).abs() < 1e-9 && i >= 0.0 {
            axis_labels.get(i as usize).cloned().unwrap_or_default()
        } else {
            String::new()
        }
    };
    let mut builder = ChartBuilder::on(&body);
    builder
        .margin(MARGIN)
        .margin_right(2 * MARGIN)
        .x_label_area_size(if upright {
            UPRIGHT_LABEL_AREA
        } else {
            X_LABEL_AREA
        })
        .y_label_area_size(Y_LABEL_AREA)
        .caption(&fig.subtitle, (FONT, CAPTION_PX).into_font().color(&BLACK));
    if fig.log_y {
        let (lo, hi) = log_range(all());
        let mut chart = builder.build_cartesian_2d(x, (lo..hi).log_scale())?;
        style_mesh(&mut chart.configure_mesh(), "law", &fig.y_label)
            .disable_x_mesh()
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&|v| fmt_num(*v))
            .draw()?;
        if upright {
            upright_names(&body, &labels, |i| chart.backend_coord(&(i as f64, lo)))?;
        }
        draw_boxes(&mut chart, &fig.boxes, |y| y.max(lo))
    } else {
        let y = padded_range(all());
        let y_fmt = tick_formatter(y.start, y.end, Y_TICKS);
        let bottom = y.start;
        let mut chart = builder.build_cartesian_2d(x, y)?;
        style_mesh(&mut chart.configure_mesh(), "law", &fig.y_label)
            .disable_x_mesh()
            .x_label_formatter(&x_fmt)
            .y_label_formatter(&y_fmt)
            .draw()?;
        if upright {
            upright_names(&body, &labels, |i| chart.backend_coord(&(i as f64, bottom)))?;
        }
        draw_boxes(&mut chart, &fig.boxes, |y| y)
    }
}

/// The law names written upright (reading upwards) below the plot, each ending just under its
/// box: `at(i)` is the pixel of box i's x on the plot's bottom edge.
fn upright_names<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    labels: &[String],
    at: impl Fn(usize) -> (i32, i32),
) -> DrawResult<DB> {
    let style = (FONT, TICK_PX)
        .into_font()
        .transform(FontTransform::Rotate270)
        .color(&BLACK);
    let (ox, oy) = area.get_base_pixel();
    for (i, label) in labels.iter().enumerate() {
        let (w, _) = area.estimate_text_size(label, &style)?;
        let (x, y) = at(i);
        let pos = (x - ox - TICK_PX as i32 / 2, y - oy + 8 + w as i32);
        area.draw(&Text::new(label.as_str(), pos, style.clone()))?;
    }
    Ok(())
}

/// Draws each box at x = its index; `clamp` keeps values drawable (the bottom of a log axis).
fn draw_boxes<'a, DB: DrawingBackend + 'a, CT: CoordTranslate<From = (f64, f64)>>(
    chart: &mut ChartContext<'a, DB, CT>,
    boxes: &[DrawnBox],
    clamp: impl Fn(f64) -> f64,
) -> DrawResult<DB> {
    for (i, b) in boxes.iter().enumerate() {
        let Some(s) = &b.stats else { continue };
        let c = PALETTE[i % PALETTE.len()];
        let x = i as f64;
        let line = c.stroke_width(2);
        let (q1, med, q3) = (clamp(s.q1), clamp(s.median), clamp(s.q3));
        let (wlo, whi) = (clamp(s.whisker_lo), clamp(s.whisker_hi));
        let (l, r) = (x - HALF_BOX, x + HALF_BOX);
        chart.draw_series(std::iter::once(Rectangle::new(
            [(l, q1), (r, q3)],
            c.mix(0.25).filled(),
        )))?;
        chart.draw_series(std::iter::once(Rectangle::new([(l, q1), (r, q3)], line)))?;
        chart.draw_series(std::iter::once(PathElement::new(
            vec![(l, med), (r, med)],
            c.stroke_width(4),
        )))?;
        for (from, to) in [(q1, wlo), (q3, whi)] {
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(x, from), (x, to)],
                line,
            )))?;
            chart.draw_series(std::iter::once(PathElement::new(
                vec![(x - HALF_CAP, to), (x + HALF_CAP, to)],
                line,
            )))?;
        }
        chart.draw_series(
            s.outliers
                .iter()
                .map(|&v| Circle::new((x, clamp(v)), OUTLIER_PX, c.stroke_width(1))),
        )?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn tukey_box_by_hand() {
        // 1..=10 and 100: Q1 = 3.5, median = 6, Q3 = 8.5 (type 7, h = 2.5, 5, 7.5), IQR = 5,
        // fences −4 and 16: whiskers 1 and 10, 100 an outlier.
        let mut v: Vec<f64> = (1..=10).map(f64::from).collect();
        v.push(100.0);
        v.push(f64::NAN);
        v.reverse();
        let b = box_stats(&v).unwrap();
        assert_eq!((b.q1, b.median, b.q3), (3.5, 6.0, 8.5));
        assert_eq!((b.whisker_lo, b.whisker_hi), (1.0, 10.0));
        assert_eq!(b.outliers, vec![100.0]);
        let one = box_stats(&[2.0]).unwrap();
        assert_eq!(
            (one.whisker_lo, one.whisker_hi, one.outliers.len()),
            (2.0, 2.0, 0)
        );
        assert_eq!(box_stats(&[]), None);
    }

    fn dir(name: &str) -> PathBuf {
        let d =
            std::env::temp_dir().join(format!("tvsmc-study-plot-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        d
    }

    #[test]
    fn writes_png_and_svg() {
        let d = dir("write");
        let a: Vec<Option<f64>> = (1..=40).map(|k| Some(0.01 * k as f64)).collect();
        let mut b: Vec<Option<f64>> = (1..=40).map(|k| Some(2.0 + (k % 7) as f64)).collect();
        b[3] = None;
        b[5] = Some(300.0);
        let c = vec![None; 40];
        let groups: [(&str, &[Option<f64>]); 3] = [("pp-dsmc", &a), ("pid", &b), ("ct", &c)];
        for log in [true, false] {
            let stem = d.join(if log { "log" } else { "linear" });
            let files = box_plot(&stem, "RMS error", "mm", &groups, log).unwrap();
            assert_eq!(files[0], d.join(if log { "log.png" } else { "linear.png" }));
            for f in &files {
                assert!(
                    std::fs::metadata(f).unwrap().len() > 1000,
                    "{}",
                    f.display()
                );
            }
            let svg = std::fs::read_to_string(&files[1]).unwrap();
            assert!(svg.contains("RMS error (mm) per law"));
            assert!(svg.contains("pid (1 diverged)") && svg.contains("ct (40 diverged)"));
            // Same values, same SVG bytes.
            let again = box_plot(&stem, "RMS error", "mm", &groups, log).unwrap();
            assert_eq!(std::fs::read_to_string(&again[1]).unwrap(), svg);
        }
        std::fs::remove_dir_all(&d).unwrap();
    }

    #[test]
    fn refuses_nothing_to_plot() {
        let d = dir("empty");
        let stem = d.join("x");
        let e = box_plot(&stem, "RMS error", "mm", &[], false).unwrap_err();
        assert!(e.to_string().contains("no laws to plot"), "{e}");
        let diverged = [None, None];
        let e = box_plot(&stem, "RMS error", "mm", &[("a", &diverged)], false).unwrap_err();
        assert!(e.to_string().contains("no converged run"), "{e}");
        let zeros = [Some(0.0), Some(0.0)];
        let e = box_plot(&stem, "chattering", "N·m/s", &[("a", &zeros)], true).unwrap_err();
        assert!(e.to_string().contains("log scale"), "{e}");
        assert!(!d.exists(), "nothing written");
    }
}

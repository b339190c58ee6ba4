//! The paper's figures of an arm run (§5, Fig. 4–14), from its [`Recording`].
//!
//! Per scenario ([`scenario_plots`]):
//! - `path`: end point (X, Y) against the desired circle (60)–(61), m, equal aspect;
//! - `torque`: applied torque τ1, τ2 (top) and the feedback part Δu1, Δu2 (bottom), N·m;
//! - `sigma`: σ1 (top) and σ2 (bottom), each on its own scale;
//! - `joint_error`: θ1 − θ1*, θ2 − θ2*, mrad;
//! - `disturbance`: the input disturbance d1, d2, N·m.
//!
//! Across scenarios ([`overlay_error`]): the end-point error ‖(X, Y) − (X*, Y*)‖ in mm against
//! time, linear (top) and logarithmic (bottom), one line per run (scenario 3 against 4 in the
//! paper run).

use std::path::{Path, PathBuf};

use super::{
    create_dir, decimate, fmt_num, per_joint, render, render_all, time_span, Figure, Line, Marker,
    Panel, PlotError, C1, C2, PALETTE, PATH_POINTS, REF_COLOR, SIZE_DOUBLE, SIZE_PATH, SIZE_SINGLE,
};
use crate::recording::{Recording, Tick};

/// Writes the five figures of one run into `dir` (created if missing): `path`, `torque`, `sigma`,
/// `joint_error`, `disturbance`, each as `.png` and `.svg`. `title` heads every figure (e.g. the
/// scenario name). Returns the files written, PNG before SVG, in that order.
pub fn scenario_plots(
    dir: &Path,
    title: &str,
    samples: &Recording,
) -> Result<Vec<PathBuf>, PlotError> {
    create_dir(dir)?;
    let figures = [
        ("path", path_figure(title, samples), SIZE_PATH),
        ("torque", torque_figure(title, samples), SIZE_DOUBLE),
        ("sigma", sigma_figure(title, samples), SIZE_DOUBLE),
        (
            "joint_error",
            joint_error_figure(title, samples),
            SIZE_SINGLE,
        ),
        (
            "disturbance",
            disturbance_figure(title, samples),
            SIZE_SINGLE,
        ),
    ];
    render_all(dir, samples.is_empty(), &figures)
}

/// Writes `path_stem.png` and `path_stem.svg`: the end-point error (mm) of each named run
/// against time, linear scale on top, log scale below. The parent directory is created if
/// missing. Returns the two files written.
pub fn overlay_error(
    path_stem: &Path,
    runs: &[(&str, &Recording)],
) -> Result<Vec<PathBuf>, PlotError> {
    if let Some(parent) = path_stem.parent().filter(|p| !p.as_os_str().is_empty()) {
        create_dir(parent)?;
    }
    let lines = |log: bool| -> Vec<Line> {
        runs.iter()
            .enumerate()
            .map(|(i, (name, samples))| Line {
                label: name.to_string(),
                color: PALETTE[i % PALETTE.len()],
                width: if log { 1 } else { 2 },
                dashed: false,
                points: decimate(
                    &samples
                        .iter()
                        .map(|s| (s.t(), s.point_err_mm()))
                        .collect::<Vec<_>>(),
                ),
            })
            .collect()
    };
    let names: Vec<&str> = runs.iter().map(|(n, _)| *n).collect();
    let fig = Figure::Time {
        title: format!("End-point tracking error: {}", names.join(" vs ")),
        t: time_span(runs.iter().flat_map(|(_, s)| s.iter().map(|s| s.t()))),
        panels: vec![
            Panel {
                caption: Some("linear scale".into()),
                y_label: "‖e‖ (mm)".into(),
                lines: lines(false),
                log_y: false,
            },
            Panel {
                caption: Some("logarithmic scale".into()),
                y_label: "‖e‖ (mm)".into(),
                lines: lines(true),
                log_y: true,
            },
        ],
    };
    let empty = runs.iter().all(|(_, s)| s.is_empty());
    Ok(render(path_stem, empty, &fig, SIZE_DOUBLE)?.to_vec())
}

fn path_figure(title: &str, samples: &Recording) -> Figure {
    // Every stride-th sample and the last one.
    let n = samples.len();
    let stride = n.div_ceil(PATH_POINTS).max(1);
    let mut idx: Vec<usize> = (0..n).step_by(stride).collect();
    if n > 0 && idx.last() != Some(&(n - 1)) {
        idx.push(n - 1);
    }
    let take = |f: fn(&Tick<'_>) -> [f64; 2]| -> Vec<(f64, f64)> {
        idx.iter()
            .map(|&i| f(&samples.get(i)))
            .filter(|p| p[0].is_finite() && p[1].is_finite())
            .map(|p| (p[0], p[1]))
            .collect()
    };
    let mut markers = Vec::new();
    if let Some(first) = samples.iter().next() {
        let (p, r) = (first.point(), first.point_ref());
        markers.push(Marker {
            label: format!("start, t = {} s", fmt_num(first.t())),
            color: C1,
            filled: true,
            at: (p[0], p[1]),
        });
        markers.push(Marker {
            label: format!("desired start, t = {} s", fmt_num(first.t())),
            color: REF_COLOR,
            filled: false,
            at: (r[0], r[1]),
        });
    }
    Figure::Path {
        title: format!("{title}: end-point path"),
        lines: vec![
            Line {
                label: "desired (X*, Y*)".into(),
                color: REF_COLOR,
                width: 1,
                dashed: true,
                points: take(|s| [s.point_ref()[0], s.point_ref()[1]]),
            },
            Line {
                label: "end point (X, Y)".into(),
                color: C1,
                width: 2,
                dashed: false,
                points: take(|s| [s.point()[0], s.point()[1]]),
            },
        ],
        markers,
    }
}

/// Two lines (channels 1, 2) of `f(row, i)` against t.
fn channels(
    samples: &Recording,
    names: [&str; 2],
    f: impl Fn(&Tick<'_>, usize) -> f64,
) -> Vec<Line> {
    per_joint(samples, &[C1, C2], |i| names[i].to_string(), f)
}

fn torque_figure(title: &str, samples: &Recording) -> Figure {
    Figure::Time {
        title: format!("{title}: control input"),
        t: time_span(samples.iter().map(|s| s.t())),
        panels: vec![
            Panel {
                caption: Some("applied torque τ = u* + Δu".into()),
                y_label: "τ (N·m)".into(),
                lines: channels(samples, ["τ₁ (joint 1)", "τ₂ (joint 2)"], |s, i| {
                    s.tau()[i]
                }),
                log_y: false,
            },
            Panel {
                caption: Some("feedback part Δu (pole placement + sliding mode)".into()),
                y_label: "Δu (N·m)".into(),
                lines: channels(samples, ["Δu₁ (joint 1)", "Δu₂ (joint 2)"], |s, i| {
                    s.du()[i]
                }),
                log_y: false,
            },
        ],
    }
}

fn sigma_figure(title: &str, samples: &Recording) -> Figure {
    let lines = channels(samples, ["σ₁", "σ₂"], |s, i| s.sigma()[i]);
    let panels = if samples.iter().all(|s| s.sigma().iter().all(|&v| v == 0.0)) {
        vec![Panel {
            caption: Some("σ ≡ 0: this law has no sliding surface".into()),
            y_label: "σ (N·m·s)".into(),
            lines,
            log_y: false,
        }]
    } else {
        lines
            .into_iter()
            .map(|line| Panel {
                caption: Some(format!("sliding variable {}", line.label)),
                y_label: format!("{} (N·m·s)", line.label),
                lines: vec![line],
                log_y: false,
            })
            .collect()
    };
    Figure::Time {
        title: format!("{title}: sliding variables"),
        t: time_span(samples.iter().map(|s| s.t())),
        panels,
    }
}

fn joint_error_figure(title: &str, samples: &Recording) -> Figure {
    Figure::Time {
        title: format!("{title}: joint tracking error"),
        t: time_span(samples.iter().map(|s| s.t())),
        panels: vec![Panel {
            caption: None,
            y_label: "θ − θ* (mrad)".into(),
            lines: channels(samples, ["θ₁ − θ₁*", "θ₂ − θ₂*"], |s, i| {
                (s.q()[i] - s.q_ref()[i]) * 1e3
            }),
            log_y: false,
        }],
    }
}

fn disturbance_figure(title: &str, samples: &Recording) -> Figure {
    let none = samples.iter().all(|s| s.dist().iter().all(|&v| v == 0.0));
    Figure::Time {
        title: format!("{title}: input disturbance"),
        t: time_span(samples.iter().map(|s| s.t())),
        panels: vec![Panel {
            caption: none.then(|| "no disturbance in this run".to_string()),
            y_label: "d (N·m)".into(),
            lines: channels(samples, ["d₁ (joint 1)", "d₂ (joint 2)"], |s, i| {
                s.dist()[i]
            }),
            log_y: false,
        }],
    }
}

//! Figures of a robot run, as PNG and SVG (the machinery of [`super`]: the embedded font,
//! decimation that keeps the envelope, atomic writes, same rows → same SVG bytes), one line per
//! joint in the colours of matplotlib's `tab10`:
//!
//! - `joint_error`: q_i − q*_i, mrad (mm for a prismatic joint);
//! - `torque`: applied input τ_i (top) and the feedback part Δu_i (bottom), N·m;
//! - `sigma`: the sliding variables σ_i, one panel (a note when the law has none);
//! - `tip_error`: the tip error ‖tip − tip*‖ in mm, linear (top) and logarithmic (bottom).

use std::path::{Path, PathBuf};

use super::{
    create_dir, decimate, per_joint, render_all, time_span, Figure, Line, Panel, PlotError,
    PALETTE, SIZE_DOUBLE, SIZE_SINGLE,
};
use crate::plant::JointKind;
use crate::run::RunResult;

fn panel(caption: Option<&str>, y_label: &str, lines: Vec<Line>, log_y: bool) -> Panel {
    Panel {
        caption: caption.map(String::from),
        y_label: y_label.into(),
        lines,
        log_y,
    }
}

/// Writes the four figures of `result` into `dir` (created if missing), each as `.png` and
/// `.svg`. Returns the files written, PNG before SVG, in the order of the module docs.
pub fn robot_plots(dir: &Path, result: &RunResult) -> Result<Vec<PathBuf>, PlotError> {
    create_dir(dir)?;
    let (rec, title) = (&result.record, result.name.as_str());
    let t = time_span(rec.iter().map(|r| r.t()));
    let time = |title: String, panels: Vec<Panel>| Figure::Time {
        title,
        t: t.clone(),
        panels,
    };
    let joint = |i: usize| {
        result
            .joints
            .get(i)
            .map_or(format!("joint {}", i + 1), |name| {
                format!("{} ({name})", i + 1)
            })
    };
    let prismatic = result.kinds.contains(&JointKind::Prismatic);
    let error_unit = if prismatic { "mrad or mm" } else { "mrad" };
    let sigma = per_joint(
        rec,
        &PALETTE,
        |i| format!("σ{}", i + 1),
        |r, i| r.sigma()[i],
    );
    let no_sigma = rec.iter().all(|r| r.sigma().iter().all(|&s| s == 0.0));
    let tip = |log: bool| {
        vec![Line {
            label: "‖tip − tip*‖".into(),
            color: PALETTE[0],
            width: if log { 1 } else { 2 },
            dashed: false,
            points: decimate(
                &rec.iter()
                    .map(|r| (r.t(), r.point_err_mm()))
                    .collect::<Vec<_>>(),
            ),
        }]
    };
    let figures = [
        (
            "joint_error",
            time(
                format!("{title}: joint tracking error"),
                vec![panel(
                    None,
                    &format!("q − q* ({error_unit})"),
                    per_joint(rec, &PALETTE, joint, |r, i| (r.q()[i] - r.q_ref()[i]) * 1e3),
                    false,
                )],
            ),
            SIZE_SINGLE,
        ),
        (
            "torque",
            time(
                format!("{title}: control input"),
                vec![
                    panel(
                        Some("applied input τ = u* + Δu"),
                        "τ (N·m)",
                        per_joint(rec, &PALETTE, |i| format!("τ{}", i + 1), |r, i| r.tau()[i]),
                        false,
                    ),
                    panel(
                        Some("feedback part Δu (pole placement + sliding mode)"),
                        "Δu (N·m)",
                        per_joint(rec, &PALETTE, |i| format!("Δu{}", i + 1), |r, i| r.du()[i]),
                        false,
                    ),
                ],
            ),
            SIZE_DOUBLE,
        ),
        (
            "sigma",
            time(
                format!("{title}: sliding variables"),
                vec![panel(
                    no_sigma.then_some("σ ≡ 0: this law has no sliding surface"),
                    "σ (N·m·s)",
                    sigma,
                    false,
                )],
            ),
            SIZE_SINGLE,
        ),
        (
            "tip_error",
            time(
                format!("{title}: tip tracking error"),
                vec![
                    panel(Some("linear scale"), "‖e‖ (mm)", tip(false), false),
                    panel(Some("logarithmic scale"), "‖e‖ (mm)", tip(true), true),
                ],
            ),
            SIZE_DOUBLE,
        ),
    ];
    render_all(dir, rec.is_empty(), &figures)
}

//! Figures of a robot run, as PNG and SVG, drawn with the arm's machinery ([`crate::plot`]: the
//! embedded font, decimation that keeps the envelope, atomic writes, same rows → same SVG
//! bytes), one line per joint in the colours of matplotlib's `tab10`:
//!
//! - `joint_error`: q_i − q*_i, mrad (mm for a prismatic joint);
//! - `torque`: applied input τ_i (top) and the feedback part Δu_i (bottom), N·m;
//! - `sigma`: the sliding variables σ_i, one panel (a note when the law has none);
//! - `tip_error`: the tip error ‖tip − tip*‖ in mm, linear (top) and logarithmic (bottom).

use std::path::{Path, PathBuf};

use super::metrics::tip_err_mm;
use super::record::{Recording, Tick};
use super::run::RobotResult;
use crate::output::OutputError;
use crate::plot::{
    decimate, render_all, time_span, Figure, Line, Panel, PlotError, PALETTE, SIZE_DOUBLE,
    SIZE_SINGLE,
};
use tvsmc_core::chain::JointKind;

/// One line per joint of `f(row)[i]` against t, labelled `label(i)` (i from 0).
fn per_joint(
    rec: &Recording,
    label: impl Fn(usize) -> String,
    f: impl Fn(&Tick<'_>, usize) -> f64,
) -> Vec<Line> {
    (0..rec.dof())
        .map(|i| Line {
            label: label(i),
            color: PALETTE[i % PALETTE.len()],
            width: 1,
            dashed: false,
            points: decimate(&rec.iter().map(|r| (r.t(), f(&r, i))).collect::<Vec<_>>()),
        })
        .collect()
}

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
pub fn robot_plots(dir: &Path, result: &RobotResult) -> Result<Vec<PathBuf>, PlotError> {
    std::fs::create_dir_all(dir).map_err(|source| OutputError {
        path: dir.to_path_buf(),
        source,
    })?;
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
    let sigma = per_joint(rec, |i| format!("σ{}", i + 1), |r, i| r.sigma()[i]);
    let no_sigma = rec.iter().all(|r| r.sigma().iter().all(|&s| s == 0.0));
    let tip = |log: bool| {
        vec![Line {
            label: "‖tip − tip*‖".into(),
            color: PALETTE[0],
            width: if log { 1 } else { 2 },
            dashed: false,
            points: decimate(
                &rec.iter()
                    .map(|r| (r.t(), tip_err_mm(&r)))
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
                    per_joint(rec, joint, |r, i| (r.q()[i] - r.q_ref()[i]) * 1e3),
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
                        per_joint(rec, |i| format!("τ{}", i + 1), |r, i| r.tau()[i]),
                        false,
                    ),
                    panel(
                        Some("feedback part Δu (pole placement + sliding mode)"),
                        "Δu (N·m)",
                        per_joint(rec, |i| format!("Δu{}", i + 1), |r, i| r.du()[i]),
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

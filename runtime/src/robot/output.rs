//! The outputs of a robot run ([`write_outputs`]): `trajectory.csv` ([`super::record`]), the
//! figures ([`super::plot`]), and its summary (metrics of [`super::metrics`] over t ≥ 2 s,
//! [`TRANSIENT_S`]):
//!
//! - `summary.csv`: a header and one row, values in Rust's shortest round-trip form (`NaN` when
//!   undefined): `scenario, rms_joint_err_rad, max_joint_err_rad, final_joint_err_rad,
//!   rms_tip_err_mm, max_tip_err_mm, final_tip_err_mm, rms_sigma, rms_tau, rms_du, peak_tau,
//!   chatter_Nm_per_s, transient_s, window_s, samples`, then per joint i = 1 … n
//!   `rms_err_q{i}_rad, max_err_q{i}_rad, peak_tau{i}, clipped{i}` (clipped: control ticks at
//!   which the torque limit cut τ_i). For a prismatic joint, rad reads m and N·m reads N.
//! - `summary.md`: the same as two Markdown tables (the run, then one row per joint), four
//!   significant digits, with the law, the gain path and the windows.
//!
//! Every file is written atomically (temporary sibling, then rename; [`crate::output`]); the same
//! result gives the same bytes (the PNGs aside, which are not compared).

use std::fmt::Write as _;
use std::path::Path;

use super::metrics::{self, RobotMetrics};
use super::plot::robot_plots;
use super::run::RobotResult;
use crate::metrics::TRANSIENT_S;
use crate::output::{write_atomic, OutputError};
use crate::plot::PlotError;
use crate::summary::{csv_field, fmt_sig};

/// The columns of the run, in CSV order: (CSV name, Markdown name, value).
fn run_columns(m: &RobotMetrics) -> [(&'static str, &'static str, f64); 12] {
    [
        ("rms_joint_err_rad", "RMS ‖q − q*‖ (rad)", m.rms_joint_err),
        ("max_joint_err_rad", "max ‖q − q*‖ (rad)", m.max_joint_err),
        (
            "final_joint_err_rad",
            "final ‖q − q*‖ (rad)",
            m.final_joint_err,
        ),
        ("rms_tip_err_mm", "RMS tip error (mm)", m.rms_tip_err_mm),
        ("max_tip_err_mm", "max tip error (mm)", m.max_tip_err_mm),
        (
            "final_tip_err_mm",
            "final tip error (mm)",
            m.final_tip_err_mm,
        ),
        ("rms_sigma", "RMS ‖σ‖ (N·m·s)", m.rms_sigma),
        ("rms_tau", "RMS ‖τ‖ (N·m)", m.rms_tau),
        ("rms_du", "RMS ‖Δu‖ (N·m)", m.rms_du),
        ("peak_tau", "peak |τ_i| (N·m)", m.peak_tau),
        ("chatter_Nm_per_s", "chattering (N·m/s)", m.chatter),
        ("transient_s", "transient (s)", m.transient_s),
    ]
}

/// `summary.csv` of one run (see the module docs).
pub fn summary_csv(result: &RobotResult, m: &RobotMetrics) -> String {
    let cols = run_columns(m);
    let mut head = String::from("scenario");
    let mut row = csv_field(&result.name);
    for (name, _, v) in cols {
        let _ = write!(head, ",{name}");
        let _ = write!(row, ",{v}");
    }
    let _ = write!(head, ",window_s,samples");
    let _ = write!(row, ",{},{}", m.window_s, m.samples);
    for (i, (j, clipped)) in m.joints.iter().zip(&result.saturations).enumerate() {
        let i = i + 1;
        let _ = write!(
            head,
            ",rms_err_q{i}_rad,max_err_q{i}_rad,peak_tau{i},clipped{i}"
        );
        let _ = write!(row, ",{},{},{},{clipped}", j.rms_err, j.max_err, j.peak_tau);
    }
    format!("{head}\n{row}\n")
}

/// `summary.md` of one run (see the module docs).
pub fn summary_md(result: &RobotResult, m: &RobotMetrics) -> String {
    let mut out = format!("# tvsmc robot run: {}\n\n", result.name);
    let _ = writeln!(
        out,
        "{} joints, law: {}, gains: {} path.\n",
        result.joints.len(),
        result.law,
        result.gains
    );
    out.push_str("| metric | value |\n|---|---:|\n");
    for (_, human, v) in run_columns(m) {
        let _ = writeln!(out, "| {} | {} |", human.replace('|', "\\|"), fmt_sig(v));
    }
    out.push_str("\n| joint | name | RMS error (rad) | max error (rad) | peak \\|τ\\| (N·m) | clipped ticks |\n");
    out.push_str("|---:|---|---:|---:|---:|---:|\n");
    for (i, j) in m.joints.iter().enumerate() {
        let name = result.joints.get(i).map_or("", String::as_str);
        let _ = writeln!(
            out,
            "| {} | {} | {} | {} | {} | {} |",
            i + 1,
            name.replace('|', "\\|"),
            fmt_sig(j.rms_err),
            fmt_sig(j.max_err),
            fmt_sig(j.peak_tau),
            result.saturations.get(i).copied().unwrap_or(0)
        );
    }
    let _ = writeln!(
        out,
        "\nRMS, max, chatter over t ≥ {} s ({} rows, {} s); final = max over the last second; \
         peaks over the whole run. Chattering is the total variation of Δu per second, summed \
         over the joints. A prismatic joint's errors are in m and its input in N.",
        m.transient_s, m.samples, m.window_s
    );
    out
}

/// A few lines for the terminal: the law, the tip and joint errors, σ, τ, chattering, and the
/// control ticks clipped per joint when any were.
pub fn summary_text(result: &RobotResult, m: &RobotMetrics) -> String {
    let f = fmt_sig;
    let mut out = format!(
        "{}: {}, {} path, {} joints\n\
         tip error (mm):         RMS {}, max {}, final {}\n\
         joint error ‖q − q*‖:   RMS {}, max {}, final {} (rad)\n\
         RMS ‖σ‖ {} N·m·s, RMS ‖τ‖ {} N·m, peak |τ_i| {} N·m, chattering {} N·m/s\n\
         (RMS, max, chattering over t ≥ {} s; final = max over the last second)\n",
        result.name,
        result.law,
        result.gains,
        result.joints.len(),
        f(m.rms_tip_err_mm),
        f(m.max_tip_err_mm),
        f(m.final_tip_err_mm),
        f(m.rms_joint_err),
        f(m.max_joint_err),
        f(m.final_joint_err),
        f(m.rms_sigma),
        f(m.rms_tau),
        f(m.peak_tau),
        f(m.chatter),
        m.transient_s,
    );
    if result.saturations.iter().any(|&k| k > 0) {
        let _ = writeln!(
            out,
            "torque limit reached on {:?} control ticks (joints 1 … {})",
            result.saturations,
            result.saturations.len()
        );
    }
    out
}

/// Writes `dir/trajectory.csv`, `dir/summary.csv`, `dir/summary.md` and the figures of
/// `result` (the directory is created if missing; each file atomically); returns the metrics
/// (over t ≥ [`TRANSIENT_S`]). A file that cannot be written is a [`PlotError::Output`].
pub fn write_outputs(dir: &Path, result: &RobotResult) -> Result<RobotMetrics, PlotError> {
    std::fs::create_dir_all(dir).map_err(|source| OutputError {
        path: dir.to_path_buf(),
        source,
    })?;
    let m = metrics::compute(&result.record, TRANSIENT_S);
    write_atomic(&dir.join("trajectory.csv"), result.record.csv().as_bytes())?;
    write_atomic(&dir.join("summary.csv"), summary_csv(result, &m).as_bytes())?;
    write_atomic(&dir.join("summary.md"), summary_md(result, &m).as_bytes())?;
    robot_plots(dir, result)?;
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::super::record::{Recording, Row};
    use super::*;
    use tvsmc_core::chain::JointKind;

    fn result() -> RobotResult {
        let mut record = Recording::with_capacity(2, 3001);
        for k in 0..=3000 {
            let t = k as f64 * 1e-3;
            record.push(&Row {
                t,
                q: &[1e-3, -2e-3],
                qd: &[0.0; 2],
                q_ref: &[0.0; 2],
                qd_ref: &[0.0; 2],
                tip: [0.003, 0.0, 0.004],
                tip_ref: [0.0; 3],
                tau: &[2.0, -1.0],
                du: &[0.5, 0.25],
                sigma: &[0.0; 2],
                dist: &[0.0; 2],
            });
        }
        RobotResult {
            name: "two, joints".into(),
            joints: vec!["j1".into(), "j2".into()],
            kinds: vec![JointKind::Revolute; 2],
            record,
            saturations: vec![0, 3],
            law: "discrete sliding mode",
            gains: "numeric",
        }
    }

    #[test]
    fn summaries_state_the_metrics() {
        let r = result();
        let m = metrics::compute(&r.record, TRANSIENT_S);
        let csv = summary_csv(&r, &m);
        let lines: Vec<&str> = csv.lines().collect();
        assert_eq!(lines.len(), 2);
        assert!(lines[0].starts_with(
            "scenario,rms_joint_err_rad,max_joint_err_rad,final_joint_err_rad,rms_tip_err_mm,"
        ));
        assert!(lines[0].ends_with(
            ",window_s,samples,rms_err_q1_rad,max_err_q1_rad,peak_tau1,clipped1,\
             rms_err_q2_rad,max_err_q2_rad,peak_tau2,clipped2"
        ));
        let row: Vec<&str> = lines[1].split(',').collect();
        assert_eq!(row[0], "\"two");
        let values: Vec<f64> = lines[1]
            .trim_start_matches("\"two, joints\",")
            .split(',')
            .map(|v| v.parse().unwrap())
            .collect();
        assert_eq!(values.len(), lines[0].split(',').count() - 1);
        // tip error 5 mm throughout, τ peak 2, window 1 s of 1001 rows, joint 2 clipped 3 ticks.
        assert_eq!(values[3], 5.0);
        assert_eq!(values[9], 2.0);
        assert_eq!(&values[11..14], &[2.0, 1.0, 1001.0]);
        assert_eq!(*values.last().unwrap(), 3.0);
        let md = summary_md(&r, &m);
        assert!(md.contains("| final tip error (mm) | 5.000 |"), "{md}");
        assert!(
            md.contains("| 2 | j2 | 0.002000 | 0.002000 | 1.000 | 3 |"),
            "{md}"
        );
        let text = summary_text(&r, &m);
        assert!(text.contains("RMS 5.000, max 5.000, final 5.000"), "{text}");
        assert!(
            text.contains("torque limit reached on [0, 3] control ticks"),
            "{text}"
        );
    }

    /// The files a run writes, in a fixed order (PNG bytes are not compared).
    const FILES: [&str; 7] = [
        "trajectory.csv",
        "summary.csv",
        "summary.md",
        "joint_error.svg",
        "torque.svg",
        "sigma.svg",
        "tip_error.svg",
    ];

    #[test]
    fn writes_every_file_and_the_same_bytes_twice() {
        let r = result();
        let dir = std::env::temp_dir().join(format!("tvsmc-robot-out-{}", std::process::id()));
        let read = |name: &str| std::fs::read(dir.join(name)).unwrap();
        let m = write_outputs(&dir, &r).unwrap();
        assert_eq!(m.final_tip_err_mm, 5.0);
        let first: Vec<Vec<u8>> = FILES.iter().map(|f| read(f)).collect();
        for f in ["joint_error", "torque", "sigma", "tip_error"] {
            assert!(!read(&format!("{f}.png")).is_empty(), "{f}.png");
        }
        assert_eq!(first[0], r.record.csv().into_bytes());
        write_outputs(&dir, &r).unwrap();
        let second: Vec<Vec<u8>> = FILES.iter().map(|f| read(f)).collect();
        assert!(first == second, "the same result wrote different bytes");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

//! The one output writer of a run ([`write_run`]): `trajectory.csv` ([`crate::recording`]) and
//! the figures of the run's plant ([`crate::plot::run_plots`]); for a robot run also its
//! summaries ([`write_robot_run`]: `summary.csv`, `summary.md`, [`crate::summary`]) with the
//! metrics over t ≥ 2 s ([`TRANSIENT_S`]). The paper's set of runs adds its own summary of
//! every scenario (`tvsmc paper`).
//!
//! Every file is written atomically (temporary sibling, then rename; [`crate::atomic`]); the same
//! result gives the same bytes (the PNGs aside, which are not compared).

use std::path::Path;

use crate::atomic::write_atomic;
use crate::metrics::{self, Metrics, TRANSIENT_S};
use crate::plot::{create_dir, run_plots, PlotError};
use crate::run::RunResult;
use crate::summary::{run_csv, run_md};

/// Writes `dir/trajectory.csv` and the figures of `result` (the directory is created if
/// missing; each file atomically). A file that cannot be written is a [`PlotError::Output`].
pub fn write_run(dir: &Path, result: &RunResult) -> Result<(), PlotError> {
    create_dir(dir)?;
    write_atomic(&dir.join("trajectory.csv"), result.record.csv().as_bytes())?;
    run_plots(dir, result)?;
    Ok(())
}

/// [`write_run`], then `dir/summary.csv` and `dir/summary.md` of one robot run; returns the
/// metrics (over t ≥ [`TRANSIENT_S`]).
pub fn write_robot_run(dir: &Path, result: &RunResult) -> Result<Metrics, PlotError> {
    write_run(dir, result)?;
    let m = metrics::compute(&result.record, TRANSIENT_S);
    write_atomic(&dir.join("summary.csv"), run_csv(result, &m).as_bytes())?;
    write_atomic(&dir.join("summary.md"), run_md(result, &m).as_bytes())?;
    Ok(m)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::plant::JointKind;
    use crate::recording::{Columns, Recording, Row};
    use crate::summary::run_text;

    fn result() -> RunResult {
        let mut record = Recording::with_capacity(2, Columns::CHAIN, 3001);
        for k in 0..=3000 {
            let t = k as f64 * 1e-3;
            record.push(&Row {
                t,
                q: &[1e-3, -2e-3],
                qd: &[0.0; 2],
                q_ref: &[0.0; 2],
                qd_ref: &[0.0; 2],
                point: &[0.003, 0.0, 0.004],
                point_ref: &[0.0; 3],
                tau: &[2.0, -1.0],
                du: &[0.5, 0.25],
                sigma: &[0.0; 2],
                dist: &[0.0; 2],
            });
        }
        RunResult {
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
        let csv = run_csv(&r, &m);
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
        let md = run_md(&r, &m);
        assert!(md.contains("| final tip error (mm) | 5.000 |"), "{md}");
        assert!(
            md.contains("| 2 | j2 | 0.002000 | 0.002000 | 1.000 | 3 |"),
            "{md}"
        );
        let text = run_text(&r, &m);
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
        let m = write_robot_run(&dir, &r).unwrap();
        assert_eq!(m.final_err_mm, 5.0);
        let first: Vec<Vec<u8>> = FILES.iter().map(|f| read(f)).collect();
        for f in ["joint_error", "torque", "sigma", "tip_error"] {
            assert!(!read(&format!("{f}.png")).is_empty(), "{f}.png");
        }
        assert_eq!(first[0], r.record.csv().into_bytes());
        write_robot_run(&dir, &r).unwrap();
        let second: Vec<Vec<u8>> = FILES.iter().map(|f| read(f)).collect();
        assert!(first == second, "the same result wrote different bytes");
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

//! Scalar metrics of one robot run, from its [`Recording`]: the arm's metrics
//! ([`crate::metrics`]) for n joints, with the tip in space in place of the planar end point.
//!
//! Windows as for the arm: the metrics except the peaks and the final errors are taken over the
//! *evaluation window*, the rows with t ≥ `transient_s` (reported: [`TRANSIENT_S`] = 2 s); the
//! *final* errors are the max over the last second of the run (t ≥ t_end − 1 s); the peaks are
//! over the whole run. A metric of an empty window (or of a single row, for the chattering index)
//! is `NaN`; a NaN recorded value propagates into the metrics it enters.
//!
//! - **Joint error** e_q = q − q*, rad (m for a prismatic joint). Per joint i: RMS
//!   sqrt(mean e_i²) and max |e_i|; for the whole arm, of the norm ‖e_q‖ = sqrt(Σ_i e_i²): RMS
//!   sqrt(mean ‖e_q‖²), max and final.
//! - **Tip error** e = ‖tip − tip*‖ (root frame), mm: RMS, max, final.
//! - **RMS ‖σ‖** = sqrt(mean Σ_i σ_i²), in the units of σ (N·m·s for λ = 1).
//! - **RMS ‖τ‖** = sqrt(mean Σ_i τ_i²) of the applied input (before the disturbance), and
//!   **RMS ‖Δu‖** the same of the feedback part.
//! - **Peak |τ_i|** = max over the run of |τ_i| per joint; `peak_tau` is the largest of them.
//! - **Chattering index** = total variation of Δu per second,
//!   Σ_k Σ_i |Δu_i(k+1) − Δu_i(k)| / (t_last − t_first) over consecutive rows of the window.
//!
//! [`TRANSIENT_S`]: crate::metrics::TRANSIENT_S

use super::record::{Recording, Tick};

/// Per-joint figures.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointMetrics {
    /// RMS of q_i − q*_i over the window, rad (m).
    pub rms_err: f64,
    /// Max |q_i − q*_i| over the window, rad (m).
    pub max_err: f64,
    /// Max |τ_i| over the run, N·m (N).
    pub peak_tau: f64,
}

/// Metrics of one robot run; see the [module documentation](self) for the definitions.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotMetrics {
    /// RMS ‖q − q*‖ over the window, rad.
    pub rms_joint_err: f64,
    /// Max ‖q − q*‖ over the window, rad.
    pub max_joint_err: f64,
    /// Max ‖q − q*‖ over the last second, rad.
    pub final_joint_err: f64,
    /// RMS tip error over the window, mm.
    pub rms_tip_err_mm: f64,
    /// Max tip error over the window, mm.
    pub max_tip_err_mm: f64,
    /// Max tip error over the last second, mm.
    pub final_tip_err_mm: f64,
    /// sqrt(mean Σ σ_i²) over the window.
    pub rms_sigma: f64,
    /// sqrt(mean Σ τ_i²) over the window, N·m.
    pub rms_tau: f64,
    /// sqrt(mean Σ Δu_i²) over the window, N·m.
    pub rms_du: f64,
    /// max_i peak |τ_i|, N·m.
    pub peak_tau: f64,
    /// Total variation of Δu per second over the window, N·m/s.
    pub chatter: f64,
    /// One per joint, chain order.
    pub joints: Vec<JointMetrics>,
    /// The transient excluded from the window, s.
    pub transient_s: f64,
    /// Length of the window, t_last − t_first, s.
    pub window_s: f64,
    /// Rows in the window.
    pub samples: usize,
}

/// Tip error ‖tip − tip*‖ of one row, mm.
pub fn tip_err_mm(r: &Tick<'_>) -> f64 {
    let (a, b) = (r.tip(), r.tip_ref());
    let d = [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
    (d[0] * d[0] + d[1] * d[1] + d[2] * d[2]).sqrt() * 1e3
}

/// ‖q − q*‖ of one row.
pub fn joint_err(r: &Tick<'_>) -> f64 {
    sum_sq(r.q().iter().zip(r.q_ref()).map(|(a, b)| a - b)).sqrt()
}

fn sum_sq(v: impl Iterator<Item = f64>) -> f64 {
    v.map(|x| x * x).sum()
}

/// NaN-propagating max; NaN for an empty iterator.
fn max_of(it: impl Iterator<Item = f64>) -> f64 {
    let mut m = f64::NAN;
    for (k, v) in it.enumerate() {
        if v.is_nan() {
            return f64::NAN;
        }
        if k == 0 || v > m {
            m = v;
        }
    }
    m
}

/// Computes the [`RobotMetrics`] of a run, excluding t < `transient_s`.
pub fn compute(record: &Recording, transient_s: f64) -> RobotMetrics {
    let window: Vec<Tick<'_>> = record.iter().filter(|r| r.t() >= transient_s).collect();
    let count = window.len();
    let mean = |f: &dyn Fn(&Tick<'_>) -> f64| -> f64 {
        if count == 0 {
            f64::NAN
        } else {
            window.iter().map(f).sum::<f64>() / count as f64
        }
    };
    let t_end = record.iter().next_back().map_or(f64::NAN, |r| r.t());
    let last_second = || record.iter().filter(move |r| r.t() >= t_end - 1.0);
    let joints = (0..record.dof())
        .map(|i| {
            let e = |r: &Tick<'_>| r.q()[i] - r.q_ref()[i];
            JointMetrics {
                rms_err: mean(&|r| e(r).powi(2)).sqrt(),
                max_err: max_of(window.iter().map(|r| e(r).abs())),
                peak_tau: max_of(record.iter().map(|r| r.tau()[i].abs())),
            }
        })
        .collect::<Vec<_>>();
    let window_s = match (window.first(), window.last()) {
        (Some(a), Some(b)) => b.t() - a.t(),
        _ => f64::NAN,
    };
    let variation: f64 = window
        .windows(2)
        .map(|w| {
            w[1].du()
                .iter()
                .zip(w[0].du())
                .map(|(a, b)| (a - b).abs())
                .sum::<f64>()
        })
        .sum();
    RobotMetrics {
        rms_joint_err: mean(&|r| joint_err(r).powi(2)).sqrt(),
        max_joint_err: max_of(window.iter().map(joint_err)),
        final_joint_err: max_of(last_second().map(|r| joint_err(&r))),
        rms_tip_err_mm: mean(&|r| tip_err_mm(r).powi(2)).sqrt(),
        max_tip_err_mm: max_of(window.iter().map(tip_err_mm)),
        final_tip_err_mm: max_of(last_second().map(|r| tip_err_mm(&r))),
        rms_sigma: mean(&|r| sum_sq(r.sigma().iter().copied())).sqrt(),
        rms_tau: mean(&|r| sum_sq(r.tau().iter().copied())).sqrt(),
        rms_du: mean(&|r| sum_sq(r.du().iter().copied())).sqrt(),
        peak_tau: max_of(joints.iter().map(|j| j.peak_tau)),
        chatter: if count >= 2 && window_s > 0.0 {
            variation / window_s
        } else {
            f64::NAN
        },
        joints,
        transient_s,
        window_s,
        samples: count,
    }
}

#[cfg(test)]
mod tests {
    use super::super::record::Row;
    use super::*;

    /// 1 ms rows over [0, t_end] of a 2-joint run; `f(t)` gives (q − q*, tip offset (m), τ, Δu,
    /// σ), with q* = 0 and tip* = 0.
    #[allow(clippy::type_complexity)]
    fn record(
        t_end: f64,
        f: impl Fn(f64) -> ([f64; 2], [f64; 3], [f64; 2], [f64; 2], [f64; 2]),
    ) -> Recording {
        let rows = (t_end / 1e-3).round() as usize;
        let mut r = Recording::with_capacity(2, rows + 1);
        for k in 0..=rows {
            let t = k as f64 * 1e-3;
            let (e, tip, tau, du, sigma) = f(t);
            r.push(&Row {
                t,
                q: &e,
                qd: &[0.0; 2],
                q_ref: &[0.0; 2],
                qd_ref: &[0.0; 2],
                tip,
                tip_ref: [0.0; 3],
                tau: &tau,
                du: &du,
                sigma: &sigma,
                dist: &[0.0; 2],
            });
        }
        r
    }

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() <= 1e-9 * (1.0 + b.abs())
    }

    #[test]
    fn constant_errors_transient_excluded() {
        // After 1 s: e_q = (3e-3, -4e-3) rad → ‖e_q‖ = 5e-3; tip off by (2, 3, 6) mm → 7 mm;
        // τ = (3, -4) → 5; σ = (0.6, 0.8) → 1. Before: much larger.
        let r = record(3.0, |t| {
            let big = if t < 1.0 { 10.0 } else { 1.0 };
            (
                [3e-3 * big, -4e-3 * big],
                [2e-3 * big, 3e-3, 6e-3],
                [3.0 * big, -4.0],
                [0.0, 0.0],
                [0.6, 0.8],
            )
        });
        let m = compute(&r, 1.0);
        assert!(
            close(m.rms_joint_err, 5e-3) && close(m.max_joint_err, 5e-3),
            "{m:?}"
        );
        assert!(close(m.final_joint_err, 5e-3));
        assert!(close(m.rms_tip_err_mm, 7.0) && close(m.max_tip_err_mm, 7.0));
        assert!(close(m.final_tip_err_mm, 7.0));
        assert!(close(m.rms_tau, 5.0) && close(m.rms_sigma, 1.0));
        assert!(close(m.joints[0].rms_err, 3e-3) && close(m.joints[1].max_err, 4e-3));
        assert_eq!(m.joints[0].peak_tau, 30.0, "peaks include the transient");
        assert_eq!((m.joints[1].peak_tau, m.peak_tau), (4.0, 30.0));
        assert_eq!(m.chatter, 0.0);
        assert_eq!(m.samples, 2001);
        assert!(close(m.window_s, 2.0));
    }

    #[test]
    fn chattering_sums_over_joints() {
        // Δu_1 = ±q and Δu_2 = ∓q every tick: 2 · 2q per tick.
        let q = 0.5;
        let r = record(2.0, |t| {
            let s = if (t / 1e-3).round() as i64 % 2 == 0 {
                q
            } else {
                -q
            };
            ([0.0; 2], [0.0; 3], [0.0; 2], [s, -s], [0.0; 2])
        });
        assert!(close(compute(&r, 0.0).chatter, 4.0 * q / 1e-3));
    }

    #[test]
    fn empty_window_is_nan_and_nan_propagates() {
        let r = record(1.0, |_| ([0.0; 2], [0.0; 3], [0.0; 2], [0.0; 2], [0.0; 2]));
        let m = compute(&r, 5.0);
        assert!(m.rms_tip_err_mm.is_nan() && m.max_joint_err.is_nan() && m.chatter.is_nan());
        assert_eq!(m.samples, 0);
        let r = record(1.0, |t| {
            let v = if (t - 0.5).abs() < 1e-9 {
                f64::NAN
            } else {
                0.0
            };
            ([v, 0.0], [0.0; 3], [0.0; 2], [0.0; 2], [0.0; 2])
        });
        let m = compute(&r, 0.0);
        assert!(m.rms_joint_err.is_nan() && m.joints[0].max_err.is_nan());
        assert!(!m.rms_tip_err_mm.is_nan());
    }
}

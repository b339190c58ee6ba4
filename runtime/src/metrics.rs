//! Scalar metrics of one run, computed from its [`Recording`] (the arm and a robot alike), and
//! the measures behind the paper's claims about the approach of σ to the surface (§3.3, (48)),
//! which [`crate::claims`] checks.
//!
//! # Definitions
//!
//! The metrics except the peaks and the final errors are taken over the *evaluation window*: the
//! rows with t ≥ `transient_s` (reported: [`TRANSIENT_S`] = 2 s), in recorded order (one per
//! control tick); the *final* errors are the max over the last second of the run
//! (t ≥ t_end − 1 s, whatever the transient): the convergence bound a run reaches; the peaks are
//! over the whole run. A metric whose window is empty (or has a single row, for the chattering
//! index) is `NaN`; a NaN or infinite recorded value propagates into the metrics it enters.
//!
//! - **Task-space error** e(t) = ‖point − point*‖ in mm (the arm's end point (X, Y) against the
//!   circle, by `hypot`; a robot's tip in space): `rms_err_mm` = sqrt(mean e²), `max_err_mm` and
//!   `final_err_mm`.
//! - **Joint error** e_q = q − q*, rad (m for a prismatic joint). Per joint i: RMS
//!   sqrt(mean e_i²) and max |e_i|; of the norm ‖e_q‖ = sqrt(Σ_i e_i²): RMS, max and final.
//! - **RMS ‖σ‖** `rms_sigma` = sqrt(mean Σ_i σ_i²), in the units of σ (N·m·s for λ = 1:
//!   σ = s0 ỹ + dỹ/dt with ỹ = λ M(q*) Δq). 0 for the pole-placement-only law.
//! - **RMS ‖τ‖** `rms_tau` = sqrt(mean Σ_i τ_i²) of the applied input (before the disturbance),
//!   N·m; `rms_du` the same of the feedback part Δu.
//! - **Peak torque** `peak_tau` = max over the run of max_i |τ_i|, N·m (per joint in
//!   [`JointMetrics::peak_tau`]): what the motors must deliver.
//! - **Chattering index** `chatter` = total variation of Δu per second,
//!   Σ_k Σ_i |Δu_i(k+1) − Δu_i(k)| / (t_last − t_first), over consecutive rows of the window,
//!   N·m/s. A smooth Δu gives a small index; a law switching ±q every control tick of length h
//!   gives about 2q/h per channel.
//!
//! # Sign alternation and monotone approach
//!
//! σ is recorded every control tick (e.g. 1 ms) while the discrete law samples every Ts
//! (e.g. 10 ms). [`sigma_at_instants`] picks σ at the sample instants t_k = k·Ts (the first recorded
//! tick at or after each instant); [`alternation_fraction`] and [`monotone_until_band`] work on
//! those values.
//!
//! - The *sign-alternation fraction* of a sequence σ_0, σ_1, … is the fraction of consecutive pairs
//!   with σ_k σ_(k+1) < 0 (a zero never alternates). (48) with 1 < η < 2 gives σ(k+1) =
//!   (1 − η)σ(k): fraction 1 while σ is above the noise of the model mismatch.
//! - *Monotone approach*: |σ_(k+1)| ≤ |σ_k| for every k until |σ_k| is within `band`; what
//!   happens inside the band is not checked. (48) with 0 < η ≤ 1.

use crate::recording::{Recording, Tick};

/// The transient the reported metrics leave out, s: the convergence from the initial offset.
pub const TRANSIENT_S: f64 = 2.0;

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

/// Metrics of one run; see the [module documentation](self) for the definitions.
#[derive(Clone, Debug, PartialEq)]
pub struct Metrics {
    /// RMS task-space error over the window, mm.
    pub rms_err_mm: f64,
    /// Max task-space error over the window, mm.
    pub max_err_mm: f64,
    /// Max task-space error over the last second, mm.
    pub final_err_mm: f64,
    /// RMS ‖q − q*‖ over the window, rad.
    pub rms_joint_err: f64,
    /// Max ‖q − q*‖ over the window, rad.
    pub max_joint_err: f64,
    /// Max ‖q − q*‖ over the last second, rad.
    pub final_joint_err: f64,
    /// sqrt(mean Σ σ_i²) over the window (units of σ).
    pub rms_sigma: f64,
    /// sqrt(mean Σ τ_i²) over the window, N·m.
    pub rms_tau: f64,
    /// sqrt(mean Σ Δu_i²) over the window, N·m.
    pub rms_du: f64,
    /// max_i peak |τ_i| over the whole run, N·m.
    pub peak_tau: f64,
    /// Total variation of Δu per second over the window, N·m/s.
    pub chatter: f64,
    /// One per joint, chain order.
    pub joints: Vec<JointMetrics>,
    /// The transient excluded from the window, s.
    pub transient_s: f64,
    /// Length of the evaluation window, t_last − t_first, s.
    pub window_s: f64,
    /// Number of rows in the evaluation window.
    pub samples: usize,
}

fn sum_sq(v: &[f64]) -> f64 {
    v.iter().map(|x| x * x).sum()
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

/// Computes the [`Metrics`] of a run, excluding t < `transient_s` (see the module docs).
pub fn compute(record: &Recording, transient_s: f64) -> Metrics {
    let window: Vec<Tick<'_>> = record.from_time(transient_s).collect();
    let count = window.len();
    let mean = |f: &dyn Fn(&Tick<'_>) -> f64| -> f64 {
        if count == 0 {
            f64::NAN
        } else {
            window.iter().map(f).sum::<f64>() / count as f64
        }
    };
    let t_end = record.iter().next_back().map_or(f64::NAN, |r| r.t());
    let last_second = || record.from_time(t_end - 1.0);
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
    Metrics {
        rms_err_mm: mean(&|r| r.point_err_mm().powi(2)).sqrt(),
        max_err_mm: max_of(window.iter().map(Tick::point_err_mm)),
        final_err_mm: max_of(last_second().map(|r| r.point_err_mm())),
        rms_joint_err: mean(&|r| r.joint_err().powi(2)).sqrt(),
        max_joint_err: max_of(window.iter().map(Tick::joint_err)),
        final_joint_err: max_of(last_second().map(|r| r.joint_err())),
        rms_sigma: mean(&|r| sum_sq(r.sigma())).sqrt(),
        rms_tau: mean(&|r| sum_sq(r.tau())).sqrt(),
        rms_du: mean(&|r| sum_sq(r.du())).sqrt(),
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

/// Fraction of consecutive pairs of `values` with opposite signs (σ_k σ_(k+1) < 0); `NaN` when
/// there are fewer than two values.
pub fn alternation_fraction(values: &[f64]) -> f64 {
    if values.len() < 2 {
        return f64::NAN;
    }
    let changes = values.windows(2).filter(|w| w[0] * w[1] < 0.0).count();
    changes as f64 / (values.len() - 1) as f64
}

/// Whether |v_(k+1)| ≤ |v_k| for every k until |v_k| ≤ `band` (the rest is not checked).
pub fn monotone_until_band(values: &[f64], band: f64) -> bool {
    for w in values.windows(2) {
        if w[0].abs() <= band {
            return true;
        }
        if w[0].is_nan() || w[1].is_nan() || w[1].abs() > w[0].abs() {
            return false;
        }
    }
    true
}

/// (t_k, σ_`channel`) at the sample instants t_k = k·`sample_period` ≥ `from_t`: for each instant,
/// the first recorded sample with t ≥ t_k (within 10⁻⁹ relative tolerance). Instants with no
/// recorded tick before the next instant are skipped.
///
/// # Panics
/// If `channel` is not a joint of the recording or `sample_period` is not positive.
pub fn sigma_at_instants(
    record: &Recording,
    channel: usize,
    from_t: f64,
    sample_period: f64,
) -> Vec<(f64, f64)> {
    assert!(
        sample_period > 0.0,
        "sample period must be positive, got {sample_period}"
    );
    let eps = 1e-9 * sample_period;
    let mut next_k = (from_t / sample_period - 1e-9).ceil().max(0.0);
    let mut out = Vec::new();
    for s in record.iter() {
        let t = s.t();
        if t < from_t - eps {
            continue;
        }
        if t >= next_k * sample_period - eps {
            out.push((t, s.sigma()[channel]));
            next_k = ((t + eps) / sample_period).floor() + 1.0;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::recording::{Columns, Row};

    /// A tick of a 2-joint arm run, as the tests fill it.
    #[derive(Clone, Copy, Debug, Default)]
    struct Sample {
        t: f64,
        xy: [f64; 2],
        xy_ref: [f64; 2],
        tau: [f64; 2],
        du: [f64; 2],
        sigma: [f64; 2],
    }

    /// The recording of `samples` (angles and rates 0).
    fn rec(samples: &[Sample]) -> Recording {
        let mut r = Recording::with_capacity(2, Columns::ARM, samples.len());
        for s in samples {
            r.push(&Row {
                t: s.t,
                q: &[0.0; 2],
                qd: &[0.0; 2],
                q_ref: &[0.0; 2],
                qd_ref: &[0.0; 2],
                point: &s.xy,
                point_ref: &s.xy_ref,
                tau: &s.tau,
                du: &s.du,
                sigma: &s.sigma,
                dist: &[0.0; 2],
            });
        }
        r
    }

    /// 1 ms ticks over [0, t_end]; the closure fills each sample.
    fn run(t_end: f64, f: impl Fn(f64, &mut Sample)) -> Vec<Sample> {
        let n = (t_end / 1e-3).round() as usize;
        (0..=n)
            .map(|k| {
                let mut s = Sample {
                    t: k as f64 * 1e-3,
                    ..Sample::default()
                };
                f(s.t, &mut s);
                s
            })
            .collect()
    }

    fn close(a: f64, b: f64, tol: f64) -> bool {
        (a - b).abs() <= tol * (1.0 + b.abs())
    }

    #[test]
    fn constant_error_and_torque() {
        // 3 mm, 4 mm offset → 5 mm error; τ = (3, 4) → |τ| = 5; σ = (0.6, 0.8) → 1.
        let s = run(2.0, |_, s| {
            s.xy = [0.303, 0.054];
            s.xy_ref = [0.3, 0.05];
            s.tau = [3.0, -4.0];
            s.sigma = [0.6, 0.8];
        });
        let m = compute(&rec(&s), 0.5);
        assert!(close(m.rms_err_mm, 5.0, 1e-9), "{m:?}");
        assert!(close(m.max_err_mm, 5.0, 1e-9));
        assert!(close(m.final_err_mm, 5.0, 1e-9));
        assert!(close(m.rms_tau, 5.0, 1e-12));
        assert!(close(m.rms_sigma, 1.0, 1e-12));
        assert_eq!(m.peak_tau, 4.0);
        assert_eq!(m.chatter, 0.0);
        assert_eq!(m.samples, 1501);
        assert!(close(m.window_s, 1.5, 1e-12));
    }

    #[test]
    fn transient_is_excluded() {
        // A large error before t = 1 s, 1 mm after.
        let s = run(3.0, |t, s| {
            s.xy_ref = [0.3, 0.05];
            s.xy = [0.3 + if t < 1.0 { 0.05 } else { 0.001 }, 0.05];
            s.tau = [if t < 1.0 { 30.0 } else { 1.0 }, 0.0];
        });
        let m = compute(&rec(&s), 1.0);
        assert!(close(m.max_err_mm, 1.0, 1e-9), "{m:?}");
        assert!(close(m.rms_err_mm, 1.0, 1e-9));
        assert!(close(m.rms_tau, 1.0, 1e-12));
        assert_eq!(m.peak_tau, 30.0, "peak torque includes the transient");
        let all = compute(&rec(&s), 0.0);
        assert!(close(all.max_err_mm, 50.0, 1e-9));
        assert!(all.rms_err_mm > 20.0);
    }

    #[test]
    fn rms_of_a_sine_error() {
        // e(t) = 2 |sin(2πt)| mm over whole periods: RMS = 2/√2.
        let s = run(4.0, |t, s| {
            s.xy_ref = [0.3, 0.05];
            s.xy = [0.3, 0.05 + 2e-3 * (2.0 * std::f64::consts::PI * t).sin()];
        });
        let m = compute(&rec(&s), 0.0);
        assert!(close(m.rms_err_mm, 2.0 / 2f64.sqrt(), 1e-3), "{m:?}");
        assert!(close(m.max_err_mm, 2.0, 1e-6));
    }

    #[test]
    fn chattering_index_of_a_switching_input() {
        // Δu1 = ±q every 1 ms tick: variation 2q per tick, 2q/1e-3 per second.
        let q = 0.5;
        let s = run(2.0, |t, s| {
            let k = (t / 1e-3).round() as i64;
            s.du = [if k % 2 == 0 { q } else { -q }, 0.0];
        });
        let m = compute(&rec(&s), 0.0);
        assert!(close(m.chatter, 2.0 * q / 1e-3, 1e-9), "{m:?}");
        // A smooth Δu2 = sin t: total variation over [0, π/2] is 1.
        let s = run(std::f64::consts::FRAC_PI_2, |t, s| s.du = [0.0, t.sin()]);
        let m = compute(&rec(&s), 0.0);
        assert!(close(m.chatter, 1.0 / s.last().unwrap().t, 1e-6), "{m:?}");
    }

    #[test]
    fn empty_window_is_nan() {
        let s = run(1.0, |_, _| {});
        let m = compute(&rec(&s), 5.0);
        assert!(m.rms_err_mm.is_nan() && m.max_err_mm.is_nan() && m.chatter.is_nan());
        assert_eq!(m.samples, 0);
        let m = compute(&rec(&[]), 0.0);
        assert!(m.rms_tau.is_nan() && m.peak_tau.is_nan() && m.final_err_mm.is_nan());
    }

    #[test]
    fn nan_propagates() {
        let mut s = run(1.0, |_, s| s.xy = [0.1, 0.1]);
        s[500].xy[0] = f64::NAN;
        let m = compute(&rec(&s), 0.0);
        assert!(m.rms_err_mm.is_nan() && m.max_err_mm.is_nan());
    }

    /// σ held between samples of period ts, σ(k+1) = (1 − η) σ(k), starting at t0.
    fn discrete_sigma(eta: f64, ts: f64, t_end: f64) -> Vec<Sample> {
        run(t_end, |t, s| {
            let k = ((t + 1e-12) / ts).floor() as i32;
            s.sigma = [(1.0 - eta).powi(k), -2.0 * (1.0 - eta).powi(k)];
        })
    }

    /// σ_`channel` at the instants of period `ts` from `from_t` on.
    fn sampled(s: &[Sample], channel: usize, from_t: f64, ts: f64) -> Vec<f64> {
        sigma_at_instants(&rec(s), channel, from_t, ts)
            .into_iter()
            .map(|(_, v)| v)
            .collect()
    }

    #[test]
    fn eta_above_one_alternates() {
        let s = discrete_sigma(1.5, 0.01, 0.2);
        assert_eq!(alternation_fraction(&sampled(&s, 0, 0.0, 0.01)), 1.0);
        assert_eq!(alternation_fraction(&sampled(&s, 1, 0.05, 0.01)), 1.0);
        // Magnitudes halve: monotone in |σ| although the sign alternates.
        assert!(monotone_until_band(&sampled(&s, 0, 0.0, 0.01), 1e-6));
    }

    #[test]
    fn eta_below_one_is_monotone_and_does_not_alternate() {
        let s = discrete_sigma(0.5, 0.01, 0.3);
        assert_eq!(alternation_fraction(&sampled(&s, 0, 0.0, 0.01)), 0.0);
        assert!(monotone_until_band(&sampled(&s, 0, 0.0, 0.01), 1e-6));
        assert!(monotone_until_band(&sampled(&s, 1, 0.0, 0.01), 1e-6));
    }

    #[test]
    fn growth_outside_the_band_is_not_monotone() {
        let s = discrete_sigma(-0.2, 0.01, 0.2); // |σ| grows by 1.2 per step
        assert!(!monotone_until_band(&sampled(&s, 0, 0.0, 0.01), 1e-3));
        // Inside the band, growth is tolerated.
        assert!(monotone_until_band(&[1.0, 0.5, 0.01, 0.02, 0.015], 0.05));
        assert!(!monotone_until_band(&[1.0, 0.5, 0.6, 0.01], 0.05));
    }

    #[test]
    fn instants_see_a_continuously_recomputed_sigma() {
        // σ recomputed every tick (no held runs) but alternating at the 10 ms instants only:
        // σ(t) = (−0.5)^k (1 + 0.01 (t − kTs)) inside sample k. Tick to tick it mostly keeps its
        // sign; at the instants it alternates.
        let ts = 0.01;
        let s = run(0.2, |t, s| {
            let k = ((t + 1e-12) / ts).floor() as i32;
            let v = (-0.5f64).powi(k) * (1.0 + 0.01 * (t - k as f64 * ts));
            s.sigma = [v, v];
        });
        let every_tick: Vec<f64> = s.iter().map(|s| s.sigma[0]).collect();
        assert!(alternation_fraction(&every_tick) < 0.2);
        assert_eq!(alternation_fraction(&sampled(&s, 0, 0.0, ts)), 1.0);
        let inst = sigma_at_instants(&rec(&s), 0, 0.0, ts);
        assert_eq!(inst.len(), 21);
        for (k, (t, _)) in inst.iter().enumerate() {
            assert!((t - k as f64 * ts).abs() < 1e-9, "instant {k} at {t}");
        }
        // Starting mid-period picks the next instant.
        let inst = sigma_at_instants(&rec(&s), 0, 0.055, ts);
        assert!((inst[0].0 - 0.06).abs() < 1e-9);
    }

    #[test]
    fn zero_never_alternates() {
        assert_eq!(alternation_fraction(&[0.0, 0.0, 0.0]), 0.0);
        assert_eq!(alternation_fraction(&[1.0, -1.0, 0.0, 1.0]), 1.0 / 3.0);
        assert!(alternation_fraction(&[1.0]).is_nan());
    }
}

#[cfg(test)]
mod joint_tests {
    use super::*;
    use crate::recording::{Columns, Row};

    /// 1 ms rows over [0, t_end] of a 2-joint run; `f(t)` gives (q − q*, tip offset (m), τ, Δu,
    /// σ), with q* = 0 and tip* = 0.
    #[allow(clippy::type_complexity)]
    fn record(
        t_end: f64,
        f: impl Fn(f64) -> ([f64; 2], [f64; 3], [f64; 2], [f64; 2], [f64; 2]),
    ) -> Recording {
        let rows = (t_end / 1e-3).round() as usize;
        let mut r = Recording::with_capacity(2, Columns::CHAIN, rows + 1);
        for k in 0..=rows {
            let t = k as f64 * 1e-3;
            let (e, tip, tau, du, sigma) = f(t);
            r.push(&Row {
                t,
                q: &e,
                qd: &[0.0; 2],
                q_ref: &[0.0; 2],
                qd_ref: &[0.0; 2],
                point: &tip,
                point_ref: &[0.0; 3],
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
        assert!(close(m.rms_err_mm, 7.0) && close(m.max_err_mm, 7.0));
        assert!(close(m.final_err_mm, 7.0));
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
        assert!(m.rms_err_mm.is_nan() && m.max_joint_err.is_nan() && m.chatter.is_nan());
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
        assert!(!m.rms_err_mm.is_nan());
    }
}

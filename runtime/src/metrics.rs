//! Scalar metrics of one run, computed from the recorded [`Sample`]s, and the measures behind the
//! paper's claims about the approach of σ to the surface (§3.3, (48)), which
//! [`crate::claims`] checks.
//!
//! # Definitions
//!
//! All metrics except `peak_tau` and `final_err_mm` are taken over the *evaluation window*: the
//! samples with t ≥ `transient_s`, in recorded order (one per control tick). A metric whose window
//! is empty (or has a single sample, for the chattering index) is `NaN`; a NaN or infinite
//! recorded value propagates into the metrics it enters.
//!
//! - **End-point error** e(t) = ‖(X, Y) − (X*, Y*)‖, in mm (`xy`, `xy_ref` are in m).
//!   `rms_err_mm` = sqrt(mean e²) and `max_err_mm` = max e over the window.
//! - **Final error** `final_err_mm` = max e over the last second of the run
//!   (t ≥ t_end − 1 s, whatever the transient): the convergence bound a run reaches.
//! - **RMS |σ|** `rms_sigma` = sqrt(mean(σ1² + σ2²)) over the window, in the units of σ
//!   (N·m·s for λ = 1: σ = s0 ỹ + dỹ/dt with ỹ = λ M(θ*) Δθ). 0 for the pole-placement-only law.
//! - **RMS τ** `rms_tau` = sqrt(mean(τ1² + τ2²)) over the window, N·m (applied torque, before
//!   the disturbance). `rms_du` is the same for the feedback part Δu.
//! - **Peak torque** `peak_tau` = max over the whole run (transient included) of max(|τ1|, |τ2|),
//!   N·m: what the motors must deliver.
//! - **Chattering index** `chatter` = total variation of Δu per second,
//!   Σ_k (|Δu1(k+1) − Δu1(k)| + |Δu2(k+1) − Δu2(k)|) / (t_last − t_first), over consecutive
//!   samples of the window, N·m/s. A smooth Δu gives a small index; a law switching ±q every
//!   control tick of length h gives about 2q/h per channel.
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

use crate::record::Sample;

/// The transient the reported metrics leave out, s: the convergence from the initial offset.
pub const TRANSIENT_S: f64 = 2.0;

/// Metrics of one run; see the [module documentation](self) for the definitions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Metrics {
    /// RMS end-point error over t ≥ transient, mm.
    pub rms_err_mm: f64,
    /// Max end-point error over t ≥ transient, mm.
    pub max_err_mm: f64,
    /// Max end-point error over the last second of the run, mm.
    pub final_err_mm: f64,
    /// sqrt(mean(σ1² + σ2²)) over t ≥ transient (units of σ).
    pub rms_sigma: f64,
    /// sqrt(mean(τ1² + τ2²)) over t ≥ transient, N·m.
    pub rms_tau: f64,
    /// sqrt(mean(Δu1² + Δu2²)) over t ≥ transient, N·m.
    pub rms_du: f64,
    /// max |τ_i| over the whole run, N·m.
    pub peak_tau: f64,
    /// Total variation of Δu per second over t ≥ transient, N·m/s.
    pub chatter: f64,
    /// The transient excluded from the window, s.
    pub transient_s: f64,
    /// Length of the evaluation window, t_last − t_first, s.
    pub window_s: f64,
    /// Number of samples in the evaluation window.
    pub samples: usize,
}

/// Computes the [`Metrics`] of a run, excluding t < `transient_s` (see the module docs).
pub fn compute(samples: &[Sample], transient_s: f64) -> Metrics {
    let window: Vec<&Sample> = samples.iter().filter(|s| s.t >= transient_s).collect();
    let n = window.len();
    let mean = |f: &dyn Fn(&Sample) -> f64| -> f64 {
        if n == 0 {
            f64::NAN
        } else {
            window.iter().map(|s| f(s)).sum::<f64>() / n as f64
        }
    };
    let max_of = |it: &mut dyn Iterator<Item = f64>| -> f64 {
        // NaN-propagating max; NaN for an empty iterator.
        let mut m = f64::NAN;
        let mut first = true;
        for v in it {
            if v.is_nan() {
                return f64::NAN;
            }
            if first || v > m {
                m = v;
                first = false;
            }
        }
        m
    };

    let rms_err_mm = mean(&|s| err_mm(s).powi(2)).sqrt();
    let max_err_mm = max_of(&mut window.iter().map(|s| err_mm(s)));
    let rms_sigma = mean(&|s| s.sigma[0].powi(2) + s.sigma[1].powi(2)).sqrt();
    let rms_tau = mean(&|s| s.tau[0].powi(2) + s.tau[1].powi(2)).sqrt();
    let rms_du = mean(&|s| s.du[0].powi(2) + s.du[1].powi(2)).sqrt();

    let t_end = samples
        .iter()
        .map(|s| s.t)
        .fold(f64::NEG_INFINITY, f64::max);
    let final_err_mm = max_of(&mut samples.iter().filter(|s| s.t >= t_end - 1.0).map(err_mm));
    let peak_tau = max_of(
        &mut samples
            .iter()
            .flat_map(|s| [s.tau[0].abs(), s.tau[1].abs()].into_iter()),
    );

    let window_s = if n == 0 {
        f64::NAN
    } else {
        window[n - 1].t - window[0].t
    };
    let variation: f64 = window
        .windows(2)
        .map(|w| (w[1].du[0] - w[0].du[0]).abs() + (w[1].du[1] - w[0].du[1]).abs())
        .sum();
    let chatter = if n >= 2 && window_s > 0.0 {
        variation / window_s
    } else {
        f64::NAN
    };

    Metrics {
        rms_err_mm,
        max_err_mm,
        final_err_mm,
        rms_sigma,
        rms_tau,
        rms_du,
        peak_tau,
        chatter,
        transient_s,
        window_s,
        samples: n,
    }
}

/// End-point error ‖(X, Y) − (X*, Y*)‖ of one sample, mm.
pub fn err_mm(s: &Sample) -> f64 {
    ((s.xy[0] - s.xy_ref[0]).hypot(s.xy[1] - s.xy_ref[1])) * 1e3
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
/// If `channel` > 1 or `sample_period` is not positive.
pub fn sigma_at_instants(
    samples: &[Sample],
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
    for s in samples {
        if s.t < from_t - eps {
            continue;
        }
        if s.t >= next_k * sample_period - eps {
            out.push((s.t, s.sigma[channel]));
            next_k = ((s.t + eps) / sample_period).floor() + 1.0;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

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
        let m = compute(&s, 0.5);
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
        let m = compute(&s, 1.0);
        assert!(close(m.max_err_mm, 1.0, 1e-9), "{m:?}");
        assert!(close(m.rms_err_mm, 1.0, 1e-9));
        assert!(close(m.rms_tau, 1.0, 1e-12));
        assert_eq!(m.peak_tau, 30.0, "peak torque includes the transient");
        let all = compute(&s, 0.0);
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
        let m = compute(&s, 0.0);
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
        let m = compute(&s, 0.0);
        assert!(close(m.chatter, 2.0 * q / 1e-3, 1e-9), "{m:?}");
        // A smooth Δu2 = sin t: total variation over [0, π/2] is 1.
        let s = run(std::f64::consts::FRAC_PI_2, |t, s| s.du = [0.0, t.sin()]);
        let m = compute(&s, 0.0);
        assert!(close(m.chatter, 1.0 / s.last().unwrap().t, 1e-6), "{m:?}");
    }

    #[test]
    fn empty_window_is_nan() {
        let s = run(1.0, |_, _| {});
        let m = compute(&s, 5.0);
        assert!(m.rms_err_mm.is_nan() && m.max_err_mm.is_nan() && m.chatter.is_nan());
        assert_eq!(m.samples, 0);
        let m = compute(&[], 0.0);
        assert!(m.rms_tau.is_nan() && m.peak_tau.is_nan() && m.final_err_mm.is_nan());
    }

    #[test]
    fn nan_propagates() {
        let mut s = run(1.0, |_, s| s.xy = [0.1, 0.1]);
        s[500].xy[0] = f64::NAN;
        let m = compute(&s, 0.0);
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
        sigma_at_instants(s, channel, from_t, ts)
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
        let inst = sigma_at_instants(&s, 0, 0.0, ts);
        assert_eq!(inst.len(), 21);
        for (k, (t, _)) in inst.iter().enumerate() {
            assert!((t - k as f64 * ts).abs() < 1e-9, "instant {k} at {t}");
        }
        // Starting mid-period picks the next instant.
        let inst = sigma_at_instants(&s, 0, 0.055, ts);
        assert!((inst[0].0 - 0.06).abs() < 1e-9);
    }

    #[test]
    fn zero_never_alternates() {
        assert_eq!(alternation_fraction(&[0.0, 0.0, 0.0]), 0.0);
        assert_eq!(alternation_fraction(&[1.0, -1.0, 0.0, 1.0]), 1.0 / 3.0);
        assert!(alternation_fraction(&[1.0]).is_nan());
    }
}

//! A joint reference against the robot's joint limits (URDF `<limit lower upper velocity>`) over
//! a horizon: the first violation, with its joint, time and amount.
//!
//! q*(t) and q̇*(t) come from the reference's jets, sampled every [`SAMPLE_STEP`] s (more finely
//! for a short horizon, at most [`MAX_SAMPLES`] samples); the first crossing is then located by
//! bisection between the last sample inside and the first outside, and the amount is the largest
//! excess over the whole horizon. A crossing that begins and ends between two samples exceeds the
//! limit by at most max|q̈*|·Δt²/8 (about 10⁻⁶ rad for |q̈*| = 10 rad/s² and Δt = 1 ms).

use crate::jet::Jet;
use crate::reference::JointReference;

/// Default spacing of the samples, s.
pub const SAMPLE_STEP: f64 = 1e-3;
/// Most samples taken over one horizon.
pub const MAX_SAMPLES: usize = 1_000_000;
/// Fewest samples taken over one horizon.
pub const MIN_SAMPLES: usize = 1000;

/// The limits of one joint (rad or m; rad/s or m/s). `None`: no limit.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct JointLimits {
    pub lower: Option<f64>,
    pub upper: Option<f64>,
    pub velocity: Option<f64>,
}

/// Which limit was crossed.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Bound {
    Lower(f64),
    Upper(f64),
    /// |q̇| ≤ the value.
    Velocity(f64),
}

/// The first time a reference leaves its limits.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Violation {
    /// Zero-based joint index.
    pub joint: usize,
    /// The first time the limit is crossed, s.
    pub time: f64,
    pub bound: Bound,
    /// The largest excess past that bound over the horizon (rad, m, rad/s or m/s).
    pub amount: f64,
}

impl std::fmt::Display for Violation {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let (what, bound) = match self.bound {
            Bound::Lower(b) => ("position goes below the lower limit", b),
            Bound::Upper(b) => ("position goes above the upper limit", b),
            Bound::Velocity(b) => ("speed exceeds the velocity limit", b),
        };
        write!(
            f,
            "joint {} at t = {:.6} s: the reference {what} {bound} by up to {:.6}",
            self.joint + 1,
            self.time,
            self.amount
        )
    }
}

/// The excess of each limit of joint i at one time (≤ 0: inside), in the order of [`Bound`].
fn excess(l: &JointLimits, q: f64, qd: f64) -> [(f64, Option<Bound>); 3] {
    [
        l.lower.map_or((f64::NEG_INFINITY, None), |b| {
            (b - q, Some(Bound::Lower(b)))
        }),
        l.upper.map_or((f64::NEG_INFINITY, None), |b| {
            (q - b, Some(Bound::Upper(b)))
        }),
        l.velocity.map_or((f64::NEG_INFINITY, None), |b| {
            (qd.abs() - b, Some(Bound::Velocity(b)))
        }),
    ]
}

/// (q*, q̇*) of every joint at t.
fn state<R: JointReference<f64>>(r: &R, t: f64) -> Vec<(f64, f64)> {
    r.joints(Jet::<f64, 2>::variable(t))
        .iter()
        .map(|j| (j.re(), j.derivative(1)))
        .collect()
}

/// The first violation of `limits` (one per joint) by `r` on [0, horizon], if any. A NaN
/// position or velocity counts as a violation of every limit it is checked against.
///
/// # Panics
/// When `limits` does not have one entry per joint of `r`.
pub fn first_violation<R: JointReference<f64>>(
    r: &R,
    limits: &[JointLimits],
    horizon: f64,
) -> Option<Violation> {
    assert_eq!(limits.len(), r.dof(), "one JointLimits per joint");
    let samples = ((horizon / SAMPLE_STEP).ceil() as usize).clamp(MIN_SAMPLES, MAX_SAMPLES);
    let time = |k: usize| horizon * k as f64 / samples as f64;
    let outside = |e: f64| e > 0.0 || e.is_nan();
    // Largest excess per (joint, bound) over the horizon, and the first sample outside.
    let mut worst = vec![[f64::NEG_INFINITY; 3]; limits.len()];
    let mut first: Option<(usize, usize, usize)> = None; // (sample, joint, bound)
    for k in 0..=samples {
        for (i, &(q, qd)) in state(r, time(k)).iter().enumerate() {
            for (b, (e, bound)) in excess(&limits[i], q, qd).into_iter().enumerate() {
                if bound.is_none() {
                    continue;
                }
                let e = if e.is_nan() { f64::INFINITY } else { e };
                worst[i][b] = worst[i][b].max(e);
                if outside(e) && first.is_none() {
                    first = Some((k, i, b));
                }
            }
        }
    }
    let (k, i, b) = first?;
    let bound = excess(&limits[i], 0.0, 0.0)[b].1.expect("a checked bound");
    let at = |t: f64| {
        let (q, qd) = state(r, t)[i];
        excess(&limits[i], q, qd)[b].0
    };
    // Bisect between the last sample inside and the first outside.
    let (mut lo, mut hi) = if k == 0 {
        (0.0, 0.0)
    } else {
        (time(k - 1), time(k))
    };
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if outside(at(mid)) {
            hi = mid;
        } else {
            lo = mid;
        }
    }
    Some(Violation {
        joint: i,
        time: hi,
        bound,
        amount: worst[i][b],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::JointSine;

    fn sine(center: f64, amplitude: f64, period: f64) -> JointSine<f64> {
        JointSine {
            center: vec![0.0, center],
            amplitude: vec![0.1, amplitude],
            period: vec![5.0, period],
            phase: vec![0.0, 0.0],
        }
    }

    const FREE: JointLimits = JointLimits {
        lower: None,
        upper: None,
        velocity: None,
    };

    #[test]
    fn inside_the_limits_is_no_violation() {
        let l = JointLimits {
            lower: Some(-1.0),
            upper: Some(1.0),
            velocity: Some(1.0),
        };
        assert_eq!(first_violation(&sine(0.2, 0.5, 10.0), &[l, l], 20.0), None);
    }

    #[test]
    fn upper_limit_first_crossing_and_amount_are_exact() {
        // q = 0.5 + 0.6 sin(2πt/4) crosses 1.0 where sin = 5/6, first at t = 4 asin(5/6)/(2π).
        let l = JointLimits {
            upper: Some(1.0),
            ..FREE
        };
        let v = first_violation(&sine(0.5, 0.6, 4.0), &[FREE, l], 20.0).unwrap();
        assert_eq!((v.joint, v.bound), (1, Bound::Upper(1.0)));
        let t = 4.0 * (5.0f64 / 6.0).asin() / (2.0 * std::f64::consts::PI);
        assert!((v.time - t).abs() < 1e-12, "{} vs {t}", v.time);
        assert!((v.amount - 0.1).abs() < 1e-6, "{}", v.amount);
        assert!(v.to_string().contains("joint 2 at t = "), "{v}");
    }

    #[test]
    fn velocity_limit_and_a_start_outside() {
        // q̇ = 0.6·2π/4 cos(2πt/4) = 0.942 cos(…) at most: above 0.9 from t = 0.
        let l = JointLimits {
            velocity: Some(0.9),
            ..FREE
        };
        let v = first_violation(&sine(0.0, 0.6, 4.0), &[FREE, l], 10.0).unwrap();
        assert_eq!((v.time, v.bound), (0.0, Bound::Velocity(0.9)));
        assert!((v.amount - (0.6 * 2.0 * std::f64::consts::PI / 4.0 - 0.9)).abs() < 1e-6);
        // The lower limit: q = −0.5 + 0.6 sin reaches −1.1 at t = 3 (first below −1 after 2 s).
        let l = JointLimits {
            lower: Some(-1.0),
            ..FREE
        };
        let v = first_violation(&sine(-0.5, 0.6, 4.0), &[FREE, l], 10.0).unwrap();
        assert!(v.time > 2.0 && v.time < 3.0, "{v}");
        assert_eq!(v.bound, Bound::Lower(-1.0));
    }

    #[test]
    fn nan_is_a_violation() {
        let l = JointLimits {
            upper: Some(1.0),
            ..FREE
        };
        let v = first_violation(&sine(f64::NAN, 0.1, 4.0), &[FREE, l], 1.0).unwrap();
        assert_eq!(v.time, 0.0);
        assert!(v.amount.is_infinite());
    }
}

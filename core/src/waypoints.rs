//! Joint positions at given times, through quintic segments: a C² reference whose jets are
//! exact (every derivative is that of the segment's polynomial).
//!
//! The rule (the one docs/robots.md's config reference points to):
//! - Between waypoints k and k + 1 (times t_k < t_{k+1}) each joint follows the quintic with the
//!   given positions, velocities v_k, v_{k+1} and zero accelerations at both ends.
//! - v at the first and last waypoint is 0 (rest to rest). At an interior waypoint the velocity is
//!   the mean of the slopes of the two segments that meet there when they have the same sign, and
//!   0 when they differ or one is 0 (the waypoint is then a turning point: no overshoot past it),
//!   the classic rule for interpolating via points (Craig, *Introduction to Robotics*, §7.3).
//! - Before the first time the reference holds the first position, after the last it holds the
//!   last; with zero velocity and acceleration at the ends this is still C².
//!
//! Choosing the segment compares t with the waypoint times, so [`Waypoints`] is a reference for
//! the numeric path (f64 jets) only; it is never traced (the generated code takes joint jets, so
//! the trajectory stays outside it).

use crate::jet::Jet;
use crate::reference::JointReference;

/// A waypoint trajectory: `times` strictly increasing (s), `positions[k][i]` joint i at time k.
#[derive(Clone, Debug, PartialEq)]
pub struct Waypoints {
    times: Vec<f64>,
    positions: Vec<Vec<f64>>,
    velocities: Vec<Vec<f64>>,
}

/// Why waypoints cannot make a trajectory.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum WaypointError {
    #[error("need at least 2 waypoints, got {0}")]
    TooFew(usize),
    #[error("times[{index}] = {time} s is not after times[{}] = {previous} s (times must increase strictly)", index - 1)]
    NotIncreasing {
        index: usize,
        time: f64,
        previous: f64,
    },
    #[error("positions[{index}] has {got} values, expected {expected} (one per joint)")]
    Length {
        index: usize,
        got: usize,
        expected: usize,
    },
    #[error("{what} is not a finite number")]
    NotFinite { what: String },
    #[error("{times} times but {positions} rows of positions")]
    Count { times: usize, positions: usize },
}

impl Waypoints {
    /// The trajectory through `positions[k]` at `times[k]`, velocities by the rule of the module
    /// doc.
    pub fn new(times: Vec<f64>, positions: Vec<Vec<f64>>) -> Result<Self, WaypointError> {
        if times.len() != positions.len() {
            return Err(WaypointError::Count {
                times: times.len(),
                positions: positions.len(),
            });
        }
        if times.len() < 2 {
            return Err(WaypointError::TooFew(times.len()));
        }
        let n = positions[0].len();
        for (k, &t) in times.iter().enumerate() {
            if !t.is_finite() {
                return Err(WaypointError::NotFinite {
                    what: format!("times[{k}]"),
                });
            }
            if k > 0 && t <= times[k - 1] {
                return Err(WaypointError::NotIncreasing {
                    index: k,
                    time: t,
                    previous: times[k - 1],
                });
            }
        }
        for (k, p) in positions.iter().enumerate() {
            if p.len() != n {
                return Err(WaypointError::Length {
                    index: k,
                    got: p.len(),
                    expected: n,
                });
            }
            if let Some(i) = p.iter().position(|x| !x.is_finite()) {
                return Err(WaypointError::NotFinite {
                    what: format!("positions[{k}][{i}]"),
                });
            }
        }
        let last = times.len() - 1;
        let slope = |k: usize, i: usize| {
            (positions[k + 1][i] - positions[k][i]) / (times[k + 1] - times[k])
        };
        let velocities = (0..=last)
            .map(|k| {
                (0..n)
                    .map(|i| {
                        if k == 0 || k == last {
                            return 0.0;
                        }
                        let (a, b) = (slope(k - 1, i), slope(k, i));
                        if a * b > 0.0 {
                            0.5 * (a + b)
                        } else {
                            0.0
                        }
                    })
                    .collect()
            })
            .collect();
        Ok(Self {
            times,
            positions,
            velocities,
        })
    }

    /// The waypoint times, s.
    pub fn times(&self) -> &[f64] {
        &self.times
    }

    /// The joint positions at the waypoints, one row per time.
    pub fn positions(&self) -> &[Vec<f64>] {
        &self.positions
    }

    /// The joint velocities at the waypoints chosen by the rule of the module doc.
    pub fn velocities(&self) -> &[Vec<f64>] {
        &self.velocities
    }

    /// The index k of the segment [t_k, t_{k+1}] holding t, or `None` before the first or after
    /// the last time.
    fn segment(&self, t: f64) -> Option<usize> {
        let last = self.times.len() - 1;
        if !(t > self.times[0] && t < self.times[last]) {
            return None;
        }
        // The last k with t_k ≤ t.
        Some(self.times.partition_point(|&tk| tk <= t) - 1)
    }
}

/// The quintic on [0, h] with p(0) = p0, p'(0) = v0, p(h) = p1, p'(h) = v1 and zero second
/// derivatives at both ends, at s = t − t_k (a jet), by Horner's rule.
fn quintic<const N: usize>(
    s: Jet<f64, N>,
    h: f64,
    p0: f64,
    v0: f64,
    p1: f64,
    v1: f64,
) -> Jet<f64, N> {
    // p(s) = p0 + v0 s + c3 s³ + c4 s⁴ + c5 s⁵ with
    // c3 = (20 Δ − (12 v0 + 8 v1) h) / (2 h³), c4 = (−30 Δ + (16 v0 + 14 v1) h) / (2 h⁴),
    // c5 = (12 Δ − 6 (v0 + v1) h) / (2 h⁵), Δ = p1 − p0.
    let d = p1 - p0;
    let c3 = (20.0 * d - (12.0 * v0 + 8.0 * v1) * h) / (2.0 * h.powi(3));
    let c4 = (-30.0 * d + (16.0 * v0 + 14.0 * v1) * h) / (2.0 * h.powi(4));
    let c5 = (12.0 * d - 6.0 * (v0 + v1) * h) / (2.0 * h.powi(5));
    let c = |x: f64| Jet::constant(x);
    c(p0) + s * (c(v0) + s * s * (c(c3) + s * (c(c4) + s * c(c5))))
}

impl JointReference<f64> for Waypoints {
    fn dof(&self) -> usize {
        self.positions[0].len()
    }
    fn joints<const N: usize>(&self, t: Jet<f64, N>) -> Vec<Jet<f64, N>> {
        let t0 = t.re();
        match self.segment(t0) {
            None => {
                let k = if t0 <= self.times[0] {
                    0
                } else {
                    self.times.len() - 1
                };
                self.positions[k]
                    .iter()
                    .map(|&p| Jet::constant(p))
                    .collect()
            }
            Some(k) => {
                let h = self.times[k + 1] - self.times[k];
                let s = t - Jet::constant(self.times[k]);
                (0..self.dof())
                    .map(|i| {
                        quintic(
                            s,
                            h,
                            self.positions[k][i],
                            self.velocities[k][i],
                            self.positions[k + 1][i],
                            self.velocities[k + 1][i],
                        )
                    })
                    .collect()
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn wp() -> Waypoints {
        Waypoints::new(
            vec![0.0, 1.0, 2.5, 4.0],
            vec![
                vec![0.0, 1.0],
                vec![0.5, 0.2],
                vec![1.5, -0.3],
                vec![1.0, 0.4],
            ],
        )
        .unwrap()
    }

    /// (q, q̇, q̈, q⃛) of every joint at t.
    fn at(w: &Waypoints, t: f64) -> Vec<[f64; 4]> {
        w.joints(Jet::<f64, 4>::variable(t))
            .iter()
            .map(|j| {
                [
                    j.derivative(0),
                    j.derivative(1),
                    j.derivative(2),
                    j.derivative(3),
                ]
            })
            .collect()
    }

    #[test]
    fn passes_the_waypoints_with_the_chosen_velocities_and_zero_acceleration() {
        let w = wp();
        for (k, &tk) in w.times().iter().enumerate() {
            for (i, d) in at(&w, tk).iter().enumerate() {
                let want = [w.positions[k][i], w.velocities[k][i], 0.0];
                for (got, want) in d[..3].iter().zip(want) {
                    assert!((got - want).abs() < 1e-12, "t {tk} joint {i}: {d:?}");
                }
            }
        }
        // Joint 0 rises, rises, falls: mean slope at t = 1, a turning point at t = 2.5.
        assert!((w.velocities[1][0] - 0.5 * (0.5 + 1.0 / 1.5)).abs() < 1e-15);
        assert_eq!(w.velocities[2][0], 0.0);
        assert_eq!(w.velocities[0], vec![0.0, 0.0]);
        assert_eq!(w.velocities[3], vec![0.0, 0.0]);
    }

    #[test]
    fn is_c2_across_the_waypoints_and_holds_outside() {
        let w = wp();
        for &tk in &w.times()[1..3] {
            let (a, b) = (at(&w, tk - 1e-9), at(&w, tk + 1e-9));
            for (x, y) in a.iter().zip(&b) {
                for d in 0..3 {
                    assert!(
                        (x[d] - y[d]).abs() < 1e-6,
                        "t {tk} derivative {d}: {x:?} {y:?}"
                    );
                }
            }
        }
        assert_eq!(at(&w, -1.0)[0], [0.0; 4]);
        assert_eq!(at(&w, 9.0)[1], [0.4, 0.0, 0.0, 0.0]);
    }

    #[test]
    fn jets_are_the_derivatives_of_the_segment() {
        // Within a segment the velocity of the jet integrates to its position (trapezoid rule
        // over a fine grid, error O(h²)).
        let w = wp();
        let (t0, t1, steps) = (1.1, 2.4, 2000);
        let h = (t1 - t0) / steps as f64;
        let mut q = at(&w, t0)[1][0];
        for k in 0..steps {
            let (a, b) = (at(&w, t0 + k as f64 * h), at(&w, t0 + (k + 1) as f64 * h));
            q += 0.5 * h * (a[1][1] + b[1][1]);
        }
        assert!((q - at(&w, t1)[1][0]).abs() < 1e-6);
    }

    #[test]
    fn bad_waypoints_are_refused_with_the_index() {
        let e = Waypoints::new(vec![0.0, 1.0, 1.0], vec![vec![0.0]; 3]).unwrap_err();
        assert!(e.to_string().contains("times[2]"), "{e}");
        let e = Waypoints::new(vec![0.0, 1.0], vec![vec![0.0], vec![0.0, 1.0]]).unwrap_err();
        assert!(e.to_string().contains("positions[1]"), "{e}");
        let e = Waypoints::new(vec![0.0], vec![vec![0.0]]).unwrap_err();
        assert_eq!(e, WaypointError::TooFew(1));
        let e = Waypoints::new(vec![0.0, f64::NAN], vec![vec![0.0]; 2]).unwrap_err();
        assert!(e.to_string().contains("times[1]"), "{e}");
        let e = Waypoints::new(vec![0.0, 1.0], vec![vec![0.0]; 3]).unwrap_err();
        assert!(matches!(e, WaypointError::Count { .. }));
    }
}

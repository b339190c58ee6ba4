//! The joint references of a robot config, evaluated on the target: q*_i(t), q̇*_i(t) and
//! q̈*_i(t) per joint, the jets a generated `gains_from_jets` takes (`q[3i + k]`). In f64
//! whatever the law's precision (the time of a long-running controller keeps its resolution);
//! the caller rounds the result.
//!
//! - [`JointSine`]: q*_i(t) = c_i + a_i sin(2πt/P_i + φ_i) (`[trajectory] kind = "joint_sine"`);
//! - [`Waypoints`]: positions at given times joined by quintics with zero second derivatives at
//!   the ends, the rates at interior waypoints those of the runtime's `Waypoints` (given, not
//!   computed here), held before the first and after the last time (`kind = "waypoints"`).
//!
//! Both are the same functions as tvsmc-core's `JointSine` and `Waypoints` evaluated on jets,
//! written out for a value and two derivatives (tested against them in tvsmc-runtime).

/// `[trajectory] kind = "joint_sine"` for M joints (rad or m, s, rad).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointSine<const M: usize> {
    /// c_i.
    pub center: [f64; M],
    /// a_i.
    pub amplitude: [f64; M],
    /// P_i, s.
    pub period: [f64; M],
    /// φ_i, rad.
    pub phase: [f64; M],
}

impl<const M: usize> JointSine<M> {
    /// (q*_i, q̇*_i, q̈*_i) at t (s).
    pub fn jets(&self, t: f64) -> [[f64; 3]; M] {
        core::array::from_fn(|i| {
            let w = 2.0 * core::f64::consts::PI / self.period[i];
            let (s, c) = libm::sincos(w * t + self.phase[i]);
            let a = self.amplitude[i];
            [self.center[i] + a * s, a * (c * w), -(a * (s * w)) * w]
        })
    }
}

/// `[trajectory] kind = "waypoints"` for M joints: K times (strictly increasing, s), the
/// positions at them and the rates the quintics pass them with (rad or m, rad/s or m/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Waypoints<'a, const M: usize> {
    /// t_k.
    pub times: &'a [f64],
    /// q_k, one row per time.
    pub positions: &'a [[f64; M]],
    /// q̇_k, one row per time.
    pub velocities: &'a [[f64; M]],
}

impl<const M: usize> Waypoints<'_, M> {
    /// (q*_i, q̇*_i, q̈*_i) at t (s): the first position before the first time, the last after
    /// the last one (at rest), the segment's quintic in between.
    ///
    /// # Panics
    /// When `times` is empty or the three slices differ in length.
    pub fn jets(&self, t: f64) -> [[f64; 3]; M] {
        let last = self.times.len() - 1;
        assert!(
            self.positions.len() == last + 1 && self.velocities.len() == last + 1,
            "a position and a rate per time"
        );
        if !(t > self.times[0] && t < self.times[last]) {
            let k = if t <= self.times[0] { 0 } else { last };
            return core::array::from_fn(|i| [self.positions[k][i], 0.0, 0.0]);
        }
        // The last k with t_k ≤ t.
        let k = self.times.partition_point(|&tk| tk <= t) - 1;
        let h = self.times[k + 1] - self.times[k];
        let s = t - self.times[k];
        core::array::from_fn(|i| {
            let (p0, v0) = (self.positions[k][i], self.velocities[k][i]);
            let (p1, v1) = (self.positions[k + 1][i], self.velocities[k + 1][i]);
            // p(s) = p0 + v0 s + c3 s³ + c4 s⁴ + c5 s⁵ (tvsmc-core's quintic).
            let d = p1 - p0;
            let c3 = (20.0 * d - (12.0 * v0 + 8.0 * v1) * h) / (2.0 * (h * h * h));
            let c4 = (-30.0 * d + (16.0 * v0 + 14.0 * v1) * h) / (2.0 * (h * h * h * h));
            let c5 = (12.0 * d - 6.0 * (v0 + v1) * h) / (2.0 * (h * h * h * h * h));
            let p = p0 + s * (v0 + s * s * (c3 + s * (c4 + s * c5)));
            let v = v0 + s * s * (3.0 * c3 + s * (4.0 * c4 + s * 5.0 * c5));
            let a = s * (6.0 * c3 + s * (12.0 * c4 + s * 20.0 * c5));
            [p, v, a]
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sine_and_its_derivatives() {
        let r = JointSine {
            center: [0.1],
            amplitude: [0.5],
            period: [2.0],
            phase: [0.3],
        };
        let t = 0.7;
        let arg = core::f64::consts::PI * t + 0.3;
        let [[p, v, a]] = r.jets(t);
        assert!((p - (0.1 + 0.5 * libm::sin(arg))).abs() < 1e-15);
        assert!((v - 0.5 * core::f64::consts::PI * libm::cos(arg)).abs() < 1e-14);
        let w2 = core::f64::consts::PI * core::f64::consts::PI;
        assert!((a + 0.5 * w2 * libm::sin(arg)).abs() < 1e-13);
    }

    #[test]
    fn waypoints_pass_their_points_and_hold_outside() {
        let times = [0.0, 1.0, 3.0];
        let positions = [[0.0, 1.0], [0.5, 0.2], [1.5, -0.3]];
        let velocities = [[0.0, 0.0], [0.4, -0.3], [0.0, 0.0]];
        let w = Waypoints {
            times: &times,
            positions: &positions,
            velocities: &velocities,
        };
        assert_eq!(w.jets(-1.0), [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0]]);
        assert_eq!(w.jets(5.0), [[1.5, 0.0, 0.0], [-0.3, 0.0, 0.0]]);
        for (k, &tk) in times.iter().enumerate().skip(1).take(1) {
            // Just before and after an interior waypoint: its position and rate, no jump.
            for t in [tk - 1e-9, tk + 1e-9] {
                let j = w.jets(t);
                for i in 0..2 {
                    assert!((j[i][0] - positions[k][i]).abs() < 1e-8, "{j:?}");
                    assert!((j[i][1] - velocities[k][i]).abs() < 1e-7, "{j:?}");
                    // Zero second derivative at the ends of each segment.
                    assert!(j[i][2].abs() < 1e-6, "{j:?}");
                }
            }
        }
    }
}

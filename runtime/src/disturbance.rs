//! Input disturbance d(t), N·m (N) per joint, added to the applied torque at the plant input
//! (M q̈ + h + D(q̇) = τ + d, cf. (56)): a sum of steps, pulses and sines ([`JointDisturbance`]),
//! each zero outside [start, end): a step or pulse is its amplitude, a sine amplitude ·
//! sin(2π f (t − start) + φ). The arm's `[[disturbance]]` and a robot's alike.

use crate::config::{DisturbanceComponent, DisturbanceKind};

/// One input-disturbance component, n amplitudes (N·m or N per joint).
#[derive(Clone, Debug, PartialEq)]
pub struct JointDisturbance {
    pub kind: DisturbanceKind,
    pub amplitude: Vec<f64>,
    /// s.
    pub start: f64,
    /// s (`inf`: never ends).
    pub end: f64,
    /// Hz (sines).
    pub frequency: f64,
    /// rad (sines).
    pub phase: f64,
}

impl From<&DisturbanceComponent> for JointDisturbance {
    fn from(c: &DisturbanceComponent) -> Self {
        JointDisturbance {
            kind: c.kind,
            amplitude: c.amplitude.to_vec(),
            start: c.start,
            end: c.end,
            frequency: c.frequency,
            phase: c.phase,
        }
    }
}

/// d(t): the sum of the components at t, written into `out` (n values).
pub fn disturbance_into(components: &[JointDisturbance], t: f64, out: &mut [f64]) {
    out.fill(0.0);
    for c in components.iter().filter(|c| c.start <= t && t < c.end) {
        let s = shape(c.kind, c.frequency, c.phase, t - c.start);
        for (o, a) in out.iter_mut().zip(&c.amplitude) {
            *o += a * s;
        }
    }
}

/// The shape of a component `since` seconds after its start, the amplitude's factor: 1 for a
/// step or a pulse, sin(2π f · since + φ) for a sine (the arm's and the robot's components).
pub fn shape(kind: DisturbanceKind, frequency: f64, phase: f64, since: f64) -> f64 {
    match kind {
        DisturbanceKind::Step | DisturbanceKind::Pulse => 1.0,
        DisturbanceKind::Sine => (2.0 * core::f64::consts::PI * frequency * since + phase).sin(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(kind: DisturbanceKind, start: f64, end: f64) -> JointDisturbance {
        JointDisturbance::from(&DisturbanceComponent {
            kind,
            amplitude: [2.0, -1.0],
            start,
            end,
            frequency: 0.5,
            phase: 0.0,
        })
    }

    fn at(c: &[JointDisturbance], t: f64) -> [f64; 2] {
        let mut d = [0.0; 2];
        disturbance_into(c, t, &mut d);
        d
    }

    #[test]
    fn shapes_and_sum() {
        let step = c(DisturbanceKind::Step, 1.0, f64::INFINITY);
        let pulse = c(DisturbanceKind::Pulse, 2.0, 3.0);
        let sine = c(DisturbanceKind::Sine, 0.0, f64::INFINITY);
        assert_eq!(at(std::slice::from_ref(&step), 0.5), [0.0, 0.0]);
        assert_eq!(at(std::slice::from_ref(&step), 100.0), [2.0, -1.0]);
        assert_eq!(at(std::slice::from_ref(&pulse), 2.5), [2.0, -1.0]);
        assert_eq!(at(std::slice::from_ref(&pulse), 3.0), [0.0, 0.0]);
        let s = at(std::slice::from_ref(&sine), 0.5);
        assert!((s[0] - 2.0).abs() < 1e-15 && (s[1] + 1.0).abs() < 1e-15);
        let all = [step, pulse, sine];
        let d = at(&all, 2.5);
        let sv = (2.0 * core::f64::consts::PI * 0.5 * 2.5_f64).sin();
        assert!((d[0] - (4.0 + 2.0 * sv)).abs() < 1e-12);
    }

    #[test]
    fn disturbance_shapes_sum_per_joint() {
        let c = |kind, start, end| JointDisturbance {
            kind,
            amplitude: vec![2.0, -1.0, 0.5],
            start,
            end,
            frequency: 0.5,
            phase: 0.0,
        };
        let all = [
            c(DisturbanceKind::Step, 1.0, f64::INFINITY),
            c(DisturbanceKind::Pulse, 2.0, 3.0),
            c(DisturbanceKind::Sine, 0.0, f64::INFINITY),
        ];
        let mut d = [0.0; 3];
        disturbance_into(&all[..1], 0.5, &mut d);
        assert_eq!(d, [0.0; 3]);
        disturbance_into(&all[1..2], 3.0, &mut d);
        assert_eq!(d, [0.0; 3], "a pulse ends before `end`");
        disturbance_into(&all, 2.5, &mut d);
        let s = (2.0 * std::f64::consts::PI * 0.5 * 2.5f64).sin();
        for (i, a) in [2.0, -1.0, 0.5].into_iter().enumerate() {
            assert!((d[i] - a * (2.0 + s)).abs() < 1e-12, "{d:?}");
        }
    }
}

//! Input disturbance d(t), N·m per joint, added to the applied torque at the plant input
//! (M θ̈ + C θ̇ + D(θ̇) = τ + d, cf. (56)): a sum of steps, pulses and sines.

use crate::config::{DisturbanceComponent, DisturbanceKind};

/// The shape of a component `since` seconds after its start, the amplitude's factor: 1 for a
/// step or a pulse, sin(2π f · since + φ) for a sine (the arm's and the robot's components).
pub fn shape(kind: DisturbanceKind, frequency: f64, phase: f64, since: f64) -> f64 {
    match kind {
        DisturbanceKind::Step | DisturbanceKind::Pulse => 1.0,
        DisturbanceKind::Sine => (2.0 * core::f64::consts::PI * frequency * since + phase).sin(),
    }
}

/// The value of one component at t.
pub fn component(c: &DisturbanceComponent, t: f64) -> [f64; 2] {
    if t < c.start || t >= c.end {
        return [0.0; 2];
    }
    let s = shape(c.kind, c.frequency, c.phase, t - c.start);
    [c.amplitude[0] * s, c.amplitude[1] * s]
}

/// The sum of all components at t.
pub fn total(components: &[DisturbanceComponent], t: f64) -> [f64; 2] {
    components.iter().fold([0.0; 2], |acc, c| {
        let d = component(c, t);
        [acc[0] + d[0], acc[1] + d[1]]
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn c(kind: DisturbanceKind, start: f64, end: f64) -> DisturbanceComponent {
        DisturbanceComponent {
            kind,
            amplitude: [2.0, -1.0],
            start,
            end,
            frequency: 0.5,
            phase: 0.0,
        }
    }

    #[test]
    fn shapes_and_sum() {
        let step = c(DisturbanceKind::Step, 1.0, f64::INFINITY);
        let pulse = c(DisturbanceKind::Pulse, 2.0, 3.0);
        let sine = c(DisturbanceKind::Sine, 0.0, f64::INFINITY);
        assert_eq!(component(&step, 0.5), [0.0, 0.0]);
        assert_eq!(component(&step, 100.0), [2.0, -1.0]);
        assert_eq!(component(&pulse, 2.5), [2.0, -1.0]);
        assert_eq!(component(&pulse, 3.0), [0.0, 0.0]);
        let s = component(&sine, 0.5);
        assert!((s[0] - 2.0).abs() < 1e-15 && (s[1] + 1.0).abs() < 1e-15);
        let all = [step, pulse, sine];
        let d = total(&all, 2.5);
        let sv = (2.0 * core::f64::consts::PI * 0.5 * 2.5_f64).sin();
        assert!((d[0] - (4.0 + 2.0 * sv)).abs() < 1e-12);
    }
}

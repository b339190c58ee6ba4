//! `[estimator]`: how the controller estimates Δx from what it measures, for the arm and a robot
//! alike (the run's [`Estimation`], `crate::measurement`).
//!
//! - `kind = "none"` (the default; the paper's runs): the law sees the measured angles and, under
//!   a study's encoder, their filtered backward difference.
//! - `kind = "eso"`: the extended-state observer of `tvsmc_controller::estimator` from the
//!   measured angles only; `bandwidth` ω₀ per joint, rad/s (default [`DEFAULT_BANDWIDTH_FACTOR`]
//!   × the fastest pole of the joint's pole placement α^i(p) = p² + α1 p + α0, at most
//!   0.25 / control_period), each finite, > 0 and below 0.5 / control_period; `compensate`
//!   (default true): τ = u* + Δu − d̂ for the tvsmc laws (a baseline gets the observer's state,
//!   not d̂).

use super::validate::invalid;
use super::ConfigError;
use crate::measurement::Estimation;
use serde::{Deserialize, Serialize};

/// The default observer bandwidth, × the fastest pole-placement pole of the joint.
pub const DEFAULT_BANDWIDTH_FACTOR: f64 = 5.0;

/// `[estimator]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct EstimatorSection {
    /// `None`: the kind of the config's type (the arm's `"none"`, a robot's `"eso"`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub kind: Option<EstimatorKind>,
    /// Observer bandwidth ω₀ per joint, rad/s (`eso`; default from the pole placement).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub bandwidth: Option<Vec<f64>>,
    /// Subtract the estimated disturbance d̂ from the applied input (`eso`; default true).
    #[serde(default = "yes")]
    pub compensate: bool,
}

fn yes() -> bool {
    true
}

impl Default for EstimatorSection {
    fn default() -> Self {
        EstimatorSection {
            kind: None,
            bandwidth: None,
            compensate: true,
        }
    }
}

/// `[estimator] kind`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum EstimatorKind {
    /// The measured state as it comes.
    #[default]
    None,
    /// The extended-state observer.
    Eso,
}

/// The magnitude of the fastest root of p² + α1 p + α0, 1/s.
fn fastest_pole([a0, a1]: [f64; 2]) -> f64 {
    let disc = a1 * a1 - 4.0 * a0;
    if disc >= 0.0 {
        (a1 + disc.sqrt()) / 2.0
    } else {
        a0.sqrt()
    }
}

impl EstimatorSection {
    /// The section with `kind` set.
    pub fn of_kind(kind: EstimatorKind) -> Self {
        EstimatorSection {
            kind: Some(kind),
            ..EstimatorSection::default()
        }
    }

    /// The kind, `default` when the config does not say.
    pub fn kind_or(&self, default: EstimatorKind) -> EstimatorKind {
        self.kind.unwrap_or(default)
    }

    /// The run's estimation for the joints' pole placement `alpha` (one per joint) and the
    /// control period (s), with `default` the kind when the config does not say; the error
    /// names the key.
    pub fn resolve(
        &self,
        default: EstimatorKind,
        alpha: &[[f64; 2]],
        period: f64,
    ) -> Result<Estimation, ConfigError> {
        if self.kind_or(default) == EstimatorKind::None {
            return Ok(Estimation::Direct);
        }
        let n = alpha.len();
        let bandwidth = match &self.bandwidth {
            Some(b) if b.len() != n => {
                return Err(invalid(
                    "estimator.bandwidth",
                    format!("{} values for {n} joints", b.len()),
                ))
            }
            Some(b) => b.clone(),
            None => alpha
                .iter()
                .map(|&a| (DEFAULT_BANDWIDTH_FACTOR * fastest_pole(a)).min(0.25 / period))
                .collect(),
        };
        for (i, &b) in bandwidth.iter().enumerate() {
            if !(b.is_finite() && b > 0.0 && b * period < 0.5) {
                return Err(invalid(
                    format!("estimator.bandwidth[{i}]"),
                    format!(
                        "{b} rad/s must be finite, > 0 and below 0.5 / control_period = {} rad/s \
                         (the observer is discretized explicitly at the control period)",
                        0.5 / period
                    ),
                ));
            }
        }
        Ok(Estimation::Observer {
            bandwidth,
            compensate: self.compensate,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_from_the_pole_placement_and_errors_name_the_key() {
        let eso = EstimatorSection {
            kind: Some(EstimatorKind::Eso),
            bandwidth: None,
            compensate: true,
        };
        // A double pole at −10 1/s (α = 100, 20); poles at −2, −50 (α = 100, 52).
        assert_eq!(
            eso.resolve(EstimatorKind::None, &[[100.0, 20.0], [100.0, 52.0]], 1e-3)
                .unwrap(),
            Estimation::Observer {
                bandwidth: vec![50.0, 250.0],
                compensate: true
            }
        );
        // Capped at 0.25 / control_period.
        let Estimation::Observer { bandwidth, .. } = eso
            .resolve(EstimatorKind::None, &[[1e4, 200.0]], 1e-2)
            .unwrap()
        else {
            panic!()
        };
        assert_eq!(bandwidth, vec![25.0]);
        let bad = |b: Vec<f64>| {
            EstimatorSection {
                bandwidth: Some(b),
                ..eso.clone()
            }
            .resolve(EstimatorKind::None, &[[100.0, 20.0]; 2], 1e-3)
            .unwrap_err()
            .to_string()
        };
        assert!(bad(vec![50.0]).contains("estimator.bandwidth: 1 values for 2 joints"));
        assert!(bad(vec![50.0, 0.0]).contains("estimator.bandwidth[1]: 0 rad/s must be"));
        assert!(bad(vec![f64::NAN, 1.0]).contains("estimator.bandwidth[0]"));
        assert!(bad(vec![50.0, 500.0]).contains("below 0.5 / control_period = 500 rad/s"));
        assert_eq!(
            EstimatorSection::default()
                .resolve(EstimatorKind::None, &[[1.0, 1.0]], 1e-3)
                .unwrap(),
            Estimation::Direct
        );
        let e = toml::from_str::<EstimatorSection>("kind = \"esoo\"").unwrap_err();
        assert!(e.to_string().contains("expected `none` or `eso`"), "{e}");
    }
}

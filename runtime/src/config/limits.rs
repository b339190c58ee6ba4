//! `[limits]`: the bounds of the controller's supervisor (`tvsmc_controller::supervisor`), read
//! by every interface: `serve` (faults on bad lines), the simulator (a run stops when the true
//! state leaves them), generated crates (`DEFAULT_PARAMS`).
//!
//! - `max_angle_error` (rad or m, default 1) and `max_rate` (rad/s or m/s, default 50): the
//!   plausibility bounds |q_i − q*_i(t)| and |q̇_i|. The keys of the same name in `[simulation]`
//!   (where they were before) are still read; `[limits]` wins when both are given.
//! - `max_gap` (control periods, default 5, ≥ 1): the most time between two accepted ticks.
//! - `max_torque_rate` (N·m/s or N/s per joint, default none): τ_i moves by at most this rate
//!   times the time since the last tick.
//! - `on_fault` (`"reject"`, the default, `"zero"` or `"hold"`): what a fault answers
//!   (`tvsmc_controller::OnFault`).

use super::validate::{invalid, positive};
use super::ConfigError;
use serde::{Deserialize, Serialize};
use tvsmc_controller::OnFault;

/// `max_gap` when the config does not say, control periods.
pub const DEFAULT_MAX_GAP: u32 = 5;

/// `[limits]` as written (every key optional).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LimitsSection {
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_angle_error: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_rate: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_gap: Option<u32>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub max_torque_rate: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub on_fault: Option<OnFaultKind>,
}

/// `[limits] on_fault`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum OnFaultKind {
    /// No torque, an error line.
    #[default]
    Reject,
    /// τ = 0, flagged.
    Zero,
    /// The last good τ for at most `max_gap` ticks, then 0, flagged.
    Hold,
}

impl From<OnFaultKind> for OnFault {
    fn from(k: OnFaultKind) -> OnFault {
        match k {
            OnFaultKind::Reject => OnFault::Reject,
            OnFaultKind::Zero => OnFault::Zero,
            OnFaultKind::Hold => OnFault::Hold,
        }
    }
}

/// `[limits]` resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct Limits {
    pub max_angle_error: f64,
    pub max_rate: f64,
    pub max_gap: u32,
    pub max_torque_rate: Option<Vec<f64>>,
    pub on_fault: OnFault,
}

impl LimitsSection {
    /// Whether no key is given.
    pub fn is_empty(&self) -> bool {
        *self == LimitsSection::default()
    }

    /// The limits for n joints, with `[simulation]`'s `max_angle_error` and `max_rate` (its
    /// values, default or given) where `[limits]` does not set them; the error names the key.
    pub fn resolve(&self, simulation: (f64, f64), n: usize) -> Result<Limits, ConfigError> {
        let positive = |key: &str, v: f64| positive(key, v).map(|()| v);
        let max_angle_error = match self.max_angle_error {
            Some(v) => positive("limits.max_angle_error", v)?,
            None => simulation.0,
        };
        let max_rate = match self.max_rate {
            Some(v) => positive("limits.max_rate", v)?,
            None => simulation.1,
        };
        let max_gap = self.max_gap.unwrap_or(DEFAULT_MAX_GAP);
        if max_gap == 0 {
            return Err(invalid(
                "limits.max_gap",
                "0 must be ≥ 1 (control periods between accepted ticks)",
            ));
        }
        if let Some(r) = &self.max_torque_rate {
            if r.len() != n {
                return Err(invalid(
                    "limits.max_torque_rate",
                    format!("{} values, one per joint ({n})", r.len()),
                ));
            }
            for (i, &v) in r.iter().enumerate() {
                positive(&format!("limits.max_torque_rate[{i}]"), v)?;
            }
        }
        Ok(Limits {
            max_angle_error,
            max_rate,
            max_gap,
            max_torque_rate: self.max_torque_rate.clone(),
            on_fault: self.on_fault.unwrap_or_default().into(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> LimitsSection {
        toml::from_str(text).unwrap()
    }

    #[test]
    fn defaults_and_the_old_keys() {
        let l = LimitsSection::default().resolve((1.0, 50.0), 2).unwrap();
        assert_eq!(
            l,
            Limits {
                max_angle_error: 1.0,
                max_rate: 50.0,
                max_gap: 5,
                max_torque_rate: None,
                on_fault: OnFault::Reject,
            }
        );
        let l = parse("max_angle_error = 0.5\non_fault = \"hold\"\nmax_gap = 3")
            .resolve((2.0, 10.0), 2)
            .unwrap();
        assert_eq!((l.max_angle_error, l.max_rate, l.max_gap), (0.5, 10.0, 3));
        assert_eq!(l.on_fault, OnFault::Hold);
    }

    #[test]
    fn bad_values_name_the_key() {
        for (text, key) in [
            ("max_angle_error = -1.0", "limits.max_angle_error"),
            ("max_rate = inf", "limits.max_rate"),
            ("max_gap = 0", "limits.max_gap"),
            ("max_torque_rate = [1.0]", "limits.max_torque_rate"),
            ("max_torque_rate = [1.0, 0.0]", "limits.max_torque_rate[1]"),
        ] {
            let e = parse(text).resolve((1.0, 50.0), 2).unwrap_err();
            assert_eq!(e.field(), Some(key), "{text}: {e}");
        }
        assert!(toml::from_str::<LimitsSection>("on_fault = \"ignore\"").is_err());
    }
}

//! The `[study]` table of a config: the [`Ranges`] the study's perturbations are drawn from
//! (`tvsmc study` only), with their defaults and the TOML table that overrides them. What one
//! run draws from them is `crate::study::draw::Draw`.
//!
//! # Defaults ([`Ranges::default`]) and why
//!
//! | key | default | unit | why |
//! |---|---|---|---|
//! | `mass_scale` | U(0.7, 1.3) per link, independently | 1 | the issue's ±30 % model error of mass and inertia |
//! | `payload_fraction` | U(0, 0.2) | fraction of the arm's total link mass | the 0–20 % tip payload |
//! | `coulomb_scale` | U(0, 2) | × nominal Coulomb level | the 0–2× nominal friction |
//! | `viscous` | U(0, 0.5) | N·m·s/rad, every joint | see below |
//! | `disturbance_scale` | U(0, 2) | × the scenario's input disturbance | the 0–2× |
//! | `encoder_counts` | one of {4096, 16384, 65536}, equally likely | counts per revolution | 12-, 14- and 16-bit encoders, the common industrial resolutions |
//! | `delay_probability` | 0.5 | probability | see below |
//! | `initial_offset` | U(−0.1, 0.1) per joint | rad | covers the paper's offset (−0.05, +0.1) rad |
//! | `velocity_filter` | 0.002 | s (time constant, fixed) | see below |
//!
//! - **Viscous friction**, c_max = 0.5 N·m·s/rad: the pole placement's damping on the paper's arm
//!   is α1·M_ii(θ*) ≈ 6.8 N·m·s/rad at joint 1 and ≈ 0.9 N·m·s/rad at joint 2 (α1 = 20 1/s), so
//!   0.5 N·m·s/rad is a 7 % to 55 % unmodelled damping: large enough to matter at joint 2, not
//!   so large that it hides everything else. The design model has no viscous term, so all of it
//!   is model error.
//! - **Delay**, p = 0.5: a study where every run is delayed cannot tell whether the delay is
//!   what hurts a law; with half the runs delayed (the `delay` column of `runs.csv`) the two
//!   halves can be compared, and the paired comparison still sees both. The delay is one control
//!   tick: the torque computed from the measurement at tick k is applied from tick k + 1.
//! - **Velocity filter**, τ_f = 2 ms: a backward difference of a 4096-count encoder at a 1 ms
//!   control period has a resolution of 2π/4096/1 ms ≈ 1.5 rad/s, far above the speeds of the
//!   paper's slow circle; the first-order filter divides a single-count step by
//!   (τ_f + h)/h = 3 and its cut-off, 1/τ_f = 500 rad/s (80 Hz), is 50× the closed loop's double
//!   pole at 10 rad/s (α = (100, 20)), so its lag costs about 1° of phase there. Set 0 for the
//!   plain backward difference.
//!
//! An `encoder_counts` entry of 0 means an ideal encoder (no quantization), so a study can mix
//! quantized and exact measurements.

use super::ConfigError;
use serde::{Deserialize, Serialize};
use std::f64::consts::PI;

/// A closed interval [lo, hi] a quantity is drawn uniformly from; `[lo, hi]` in TOML.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
#[serde(try_from = "Vec<f64>", into = "[f64; 2]")]
pub struct Interval {
    pub lo: f64,
    pub hi: f64,
}

impl Interval {
    /// [lo, hi].
    pub const fn new(lo: f64, hi: f64) -> Self {
        Interval { lo, hi }
    }
}

impl TryFrom<Vec<f64>> for Interval {
    type Error = String;
    fn try_from(v: Vec<f64>) -> Result<Self, String> {
        match v[..] {
            [lo, hi] => Ok(Interval { lo, hi }),
            _ => Err(format!(
                "expected an array [lo, hi] of 2 numbers, found {} numbers",
                v.len()
            )),
        }
    }
}

impl From<Interval> for [f64; 2] {
    fn from(i: Interval) -> Self {
        [i.lo, i.hi]
    }
}

/// The ranges of a study's perturbations: the `[study]` table of a config, every key optional
/// with the default of the [module table](self).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Ranges {
    /// Scale of each link's mass and inertia (both by the same factor), drawn per link, 1.
    pub mass_scale: Interval,
    /// Tip payload as a fraction of the arm's total link mass (nominal masses), 1.
    pub payload_fraction: Interval,
    /// Scale of the plant's Coulomb friction levels (all joints by one factor), × nominal.
    pub coulomb_scale: Interval,
    /// Viscous friction coefficient added at every joint of the plant, N·m·s/rad.
    pub viscous: Interval,
    /// Scale of the scenario's input disturbance (all components by one factor), × nominal.
    pub disturbance_scale: Interval,
    /// Encoder resolutions drawn from, equally likely, counts per revolution (0: ideal encoder).
    pub encoder_counts: Vec<u64>,
    /// Probability that a run has one control tick of delay between measurement and torque.
    pub delay_probability: f64,
    /// δ of the initial offset U(−δ, δ) drawn per joint, rad.
    pub initial_offset: f64,
    /// Time constant of the first-order filter of the velocity estimate, s (0: none); the same
    /// in every run (see [`crate::measurement::VelocityEstimator`]).
    pub velocity_filter: f64,
}

impl Default for Ranges {
    fn default() -> Self {
        Ranges {
            mass_scale: Interval::new(0.7, 1.3),
            payload_fraction: Interval::new(0.0, 0.2),
            coulomb_scale: Interval::new(0.0, 2.0),
            viscous: Interval::new(0.0, 0.5),
            disturbance_scale: Interval::new(0.0, 2.0),
            encoder_counts: vec![4096, 16384, 65536],
            delay_probability: 0.5,
            initial_offset: 0.1,
            velocity_filter: 0.002,
        }
    }
}

/// The `[study]` table of a whole config document; every other table belongs to the run's
/// config and is ignored here.
#[derive(Deserialize)]
struct Document {
    #[serde(default)]
    study: Ranges,
}

/// The error of `[study] field`.
fn invalid(field: &str, message: String) -> ConfigError {
    super::validate::invalid(format!("study.{field}"), message)
}

/// `i` finite, lo ≤ hi, and lo ≥ `min` (`strict`: lo > `min`).
fn check_interval(
    field: &str,
    i: Interval,
    min: f64,
    strict: bool,
    why: &str,
) -> Result<(), ConfigError> {
    for (k, v) in [(0, i.lo), (1, i.hi)] {
        if !v.is_finite() {
            return Err(invalid(
                &format!("{field}[{k}]"),
                format!("{v} is not a finite number"),
            ));
        }
    }
    if i.lo > i.hi {
        return Err(invalid(
            field,
            format!("lo {} > hi {}: an interval is [lo, hi]", i.lo, i.hi),
        ));
    }
    let bad = if strict { i.lo <= min } else { i.lo < min };
    if bad {
        let op = if strict { ">" } else { "≥" };
        return Err(invalid(
            &format!("{field}[0]"),
            format!("{} must be {op} {min}: {why}", i.lo),
        ));
    }
    Ok(())
}

/// `v` finite and in [lo, hi].
fn check_scalar(field: &str, v: f64, lo: f64, hi: f64, why: &str) -> Result<(), ConfigError> {
    if !v.is_finite() {
        return Err(invalid(field, format!("{v} is not a finite number")));
    }
    if v < lo || v > hi {
        return Err(invalid(
            field,
            format!("{v} must be in [{lo}, {hi}]: {why}"),
        ));
    }
    Ok(())
}

impl Ranges {
    /// The `[study]` table of the config document `text` (other tables ignored), validated.
    /// A missing table gives the defaults. Errors name the key (`study.viscous[1]`) as
    /// [`ConfigError`] does for the rest of a config.
    pub fn from_toml_str(text: &str) -> Result<Ranges, ConfigError> {
        let doc: Document = crate::config::parse_toml(text)?;
        doc.study.validate()?;
        Ok(doc.study)
    }

    /// Checks every range: all numbers finite; every interval lo ≤ hi; `mass_scale` lo > 0 (a
    /// link keeps a positive mass); `payload_fraction`, `coulomb_scale`, `viscous`,
    /// `disturbance_scale` lo ≥ 0; `encoder_counts` not empty; `delay_probability` in [0, 1];
    /// `initial_offset` in [0, π] rad; `velocity_filter` in [0, 1] s.
    pub fn validate(&self) -> Result<(), ConfigError> {
        check_interval(
            "mass_scale",
            self.mass_scale,
            0.0,
            true,
            "a link keeps a positive mass",
        )?;
        check_interval(
            "payload_fraction",
            self.payload_fraction,
            0.0,
            false,
            "a payload has no negative mass",
        )?;
        check_interval(
            "coulomb_scale",
            self.coulomb_scale,
            0.0,
            false,
            "friction opposes motion",
        )?;
        check_interval(
            "viscous",
            self.viscous,
            0.0,
            false,
            "viscous friction dissipates energy",
        )?;
        check_interval(
            "disturbance_scale",
            self.disturbance_scale,
            0.0,
            false,
            "a scale of the scenario's disturbance (use its config to change its sign)",
        )?;
        if self.encoder_counts.is_empty() {
            return Err(invalid(
                "encoder_counts",
                "must list at least one resolution (0 for an ideal encoder)".into(),
            ));
        }
        check_scalar(
            "delay_probability",
            self.delay_probability,
            0.0,
            1.0,
            "a probability",
        )?;
        check_scalar(
            "initial_offset",
            self.initial_offset,
            0.0,
            PI,
            "δ of U(−δ, δ) in rad, at most half a turn",
        )?;
        check_scalar(
            "velocity_filter",
            self.velocity_filter,
            0.0,
            1.0,
            "a filter time constant in s (0: none)",
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn study_table_parses_with_defaults() {
        assert_eq!(Ranges::from_toml_str("").unwrap(), Ranges::default());
        let r = Ranges::from_toml_str(
            "[plant]\nm = [1.0, 2.0]\n\n[study]\nviscous = [0.0, 1.0]\nencoder_counts = [1024]\n",
        )
        .unwrap();
        assert_eq!(r.viscous, Interval::new(0.0, 1.0));
        assert_eq!(r.encoder_counts, vec![1024]);
        assert_eq!(r.mass_scale, Ranges::default().mass_scale);
        // Round trip through TOML.
        let text = format!("[study]\n{}", toml::to_string(&r).unwrap());
        assert_eq!(Ranges::from_toml_str(&text).unwrap(), r);
    }

    #[test]
    fn study_table_errors_name_the_key() {
        let field = |text: &str| {
            let e = Ranges::from_toml_str(text).unwrap_err();
            (e.field().map(str::to_string), e.to_string())
        };
        let (f, m) = field("[study]\nviscos = [0.0, 1.0]\n");
        assert_eq!(f.as_deref(), Some("study.viscos"));
        assert!(m.contains("did you mean `viscous`?"), "{m}");
        let (f, m) = field("[study]\nmass_scale = [0.7, 1.0, 1.3]\n");
        assert_eq!(f.as_deref(), Some("study.mass_scale"));
        assert!(m.contains("found 3 numbers"), "{m}");
        let (f, m) = field("[study]\nmass_scale = [1.3, 0.7]\n");
        assert_eq!(f.as_deref(), Some("study.mass_scale"));
        assert!(m.contains("lo 1.3 > hi 0.7"), "{m}");
        let (f, m) = field("[study]\nmass_scale = [0.0, 0.7]\n");
        assert_eq!(f.as_deref(), Some("study.mass_scale[0]"));
        assert!(m.contains("must be > 0"), "{m}");
        let (f, _) = field("[study]\nviscous = [-0.1, 0.7]\n");
        assert_eq!(f.as_deref(), Some("study.viscous[0]"));
        let (f, _) = field("[study]\nviscous = [0.0, inf]\n");
        assert_eq!(f.as_deref(), Some("study.viscous[1]"));
        let (f, _) = field("[study]\ndelay_probability = 1.5\n");
        assert_eq!(f.as_deref(), Some("study.delay_probability"));
        let (f, _) = field("[study]\nencoder_counts = []\n");
        assert_eq!(f.as_deref(), Some("study.encoder_counts"));
        let (f, _) = field("[study]\ninitial_offset = -0.1\n");
        assert_eq!(f.as_deref(), Some("study.initial_offset"));
        let (f, _) = field("[study]\nvelocity_filter = nan\n");
        assert_eq!(f.as_deref(), Some("study.velocity_filter"));
    }
}

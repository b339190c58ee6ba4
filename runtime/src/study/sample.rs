//! What goes wrong in one run of the study (issue 14, "Monte Carlo over what goes wrong in
//! practice"): the [`Ranges`] the perturbations are drawn from, with their defaults and the
//! `[study]` TOML table that overrides them, the [`Sample`] of one run, and the encoder model
//! ([`quantize`], [`VelocityEstimator`]) the controller sees the plant through.
//!
//! # Reproducibility
//!
//! [`Sample::draw`] is a pure function of `(seed, run, n_links, ranges)`: every field is drawn from
//! its own [`SplitMix64`] stream keyed by the seed, the run index and the field, so a run's sample
//! does not depend on which runs were drawn before it, on the thread that draws it, or (for the
//! scalar fields) on the number of links. A parallel study therefore gives the same samples for
//! any thread count and any order.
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

use serde::{Deserialize, Serialize};
use std::f64::consts::{PI, TAU};

use crate::config::ConfigError;

/// SplitMix64 (Steele, Lea & Flood 2014, the seeder of the xoshiro generators): a 64-bit state
/// advanced by the golden-ratio increment and finalized by two xor-shift-multiplies. Every
/// state, 0 included, gives a full-period stream, which is why it is used to key a stream by
/// (seed, run, field) instead of [`tvsmc_core::sample::Rng`] (xorshift, stuck at 0).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SplitMix64(pub u64);

/// The golden-ratio increment of SplitMix64, 2⁶⁴/φ.
const GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;

/// The SplitMix64 finalizer: a bijection of u64 that mixes every input bit into every output bit.
fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

impl SplitMix64 {
    /// The stream of field `stream` of run `run` of the study seeded by `seed`: the state is
    /// mix(mix(mix(seed) ⊕ run) ⊕ stream), so neighbouring seeds, runs and streams start far
    /// apart.
    pub fn for_run(seed: u64, run: usize, stream: u64) -> Self {
        SplitMix64(mix(mix(mix(seed) ^ run as u64) ^ stream))
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(GAMMA);
        mix(self.0)
    }

    /// Uniform in [0, 1): the top 53 bits as a fraction.
    pub fn next_f64(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// Uniform in [lo, hi) (exactly `lo` when lo = hi).
    pub fn uniform(&mut self, i: Interval) -> f64 {
        i.lo + (i.hi - i.lo) * self.next_f64()
    }

    /// Uniform over 0..n (n ≥ 1), by Lemire's multiply-shift (bias below 2⁻⁶⁴·n, negligible).
    pub fn below(&mut self, n: usize) -> usize {
        ((self.next_u64() as u128 * n as u128) >> 64) as usize
    }
}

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
    /// in every run (see [`VelocityEstimator`]).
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

fn invalid(field: &str, message: String) -> ConfigError {
    ConfigError::Invalid {
        field: format!("study.{field}"),
        message,
    }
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

/// The stream of each field of a [`Sample`] ([`SplitMix64::for_run`]'s `stream`).
#[repr(u64)]
enum Stream {
    Mass = 1,
    Payload,
    Coulomb,
    Viscous,
    Disturbance,
    Encoder,
    Delay,
    Offset,
}

/// What goes wrong in one run; every law of the study runs on the same sample.
#[derive(Clone, Debug, PartialEq)]
pub struct Sample {
    /// The run index it was drawn for.
    pub run: usize,
    /// Mass and inertia scale per link, 1.
    pub mass_scale: Vec<f64>,
    /// Tip payload, fraction of the arm's total nominal link mass, 1.
    pub payload_fraction: f64,
    /// Coulomb friction scale, × nominal.
    pub coulomb_scale: f64,
    /// Viscous friction coefficient at every joint, N·m·s/rad.
    pub viscous: f64,
    /// Input disturbance scale, × nominal.
    pub disturbance_scale: f64,
    /// Encoder resolution, counts per revolution (0: ideal).
    pub encoder_counts: u64,
    /// One control tick of delay between measurement and torque.
    pub delay: bool,
    /// Initial offset of each joint angle from the reference, rad.
    pub initial_offset: Vec<f64>,
}

impl Sample {
    /// The sample of run `run` of the study seeded by `seed`, for an arm of `n_links` links (one
    /// joint per link), drawn from `ranges` (assumed [validated](Ranges::validate)). Pure: the
    /// same arguments give the same sample, whatever was drawn before (module docs).
    pub fn draw(seed: u64, run: usize, n_links: usize, ranges: &Ranges) -> Sample {
        let rng = |s: Stream| SplitMix64::for_run(seed, run, s as u64);
        let mut mass = rng(Stream::Mass);
        let mut offset = rng(Stream::Offset);
        let d = ranges.initial_offset;
        let counts = &ranges.encoder_counts;
        Sample {
            run,
            mass_scale: (0..n_links)
                .map(|_| mass.uniform(ranges.mass_scale))
                .collect(),
            payload_fraction: rng(Stream::Payload).uniform(ranges.payload_fraction),
            coulomb_scale: rng(Stream::Coulomb).uniform(ranges.coulomb_scale),
            viscous: rng(Stream::Viscous).uniform(ranges.viscous),
            disturbance_scale: rng(Stream::Disturbance).uniform(ranges.disturbance_scale),
            encoder_counts: if counts.is_empty() {
                0
            } else {
                counts[rng(Stream::Encoder).below(counts.len())]
            },
            delay: rng(Stream::Delay).next_f64() < ranges.delay_probability,
            initial_offset: (0..n_links)
                .map(|_| offset.uniform(Interval::new(-d, d)))
                .collect(),
        }
    }
}

/// An angle as an encoder of `counts` counts per revolution reports it: the nearest multiple of
/// 2π/counts (halves rounded away from zero), rad. `counts` = 0 is an ideal encoder (the angle
/// itself). Angles of several turns keep their turns (an absolute multi-turn encoder).
pub fn quantize(angle: f64, counts: u64) -> f64 {
    if counts == 0 {
        return angle;
    }
    let step = TAU / counts as f64;
    (angle / step).round() * step
}

/// The backward-difference velocity (q − q_prev)/h over one control period `period` = h > 0,
/// rad/s, from angles in rad.
pub fn backward_difference(q: f64, q_prev: f64, period: f64) -> f64 {
    (q - q_prev) / period
}

/// One step of the first-order low-pass τ_f v̇ + v = raw, discretized by backward Euler over
/// `period` = h: v_k = v_(k−1) + h/(τ_f + h) (raw − v_(k−1)). `tau` = τ_f = 0 passes `raw`
/// through; the DC gain is 1 for any τ_f. Units of `prev` and `raw` (here rad/s), `period` and
/// `tau` in s.
pub fn low_pass(prev: f64, raw: f64, period: f64, tau: f64) -> f64 {
    prev + period / (tau + period) * (raw - prev)
}

/// The velocity a controller estimates from quantized angles of one joint: the backward
/// difference over the control period ([`backward_difference`]), filtered by [`low_pass`] with
/// time constant `tau` (0: unfiltered). Call [`update`](Self::update) once per control tick.
#[derive(Clone, Debug, PartialEq)]
pub struct VelocityEstimator {
    /// Control period h, s.
    pub period: f64,
    /// Filter time constant τ_f, s.
    pub tau: f64,
    last: f64,
    estimate: f64,
}

impl VelocityEstimator {
    /// An estimator whose previous measured angle is `q0` (rad) and whose estimate starts at
    /// `v0` (rad/s, e.g. the reference velocity the run starts at).
    pub fn new(period: f64, tau: f64, q0: f64, v0: f64) -> Self {
        VelocityEstimator {
            period,
            tau,
            last: q0,
            estimate: v0,
        }
    }

    /// Takes the angle measured at this tick (rad, already quantized) and returns the new
    /// velocity estimate, rad/s.
    pub fn update(&mut self, q: f64) -> f64 {
        let raw = backward_difference(q, self.last, self.period);
        self.last = q;
        self.estimate = low_pass(self.estimate, raw, self.period, self.tau);
        self.estimate
    }

    /// The current estimate, rad/s.
    pub fn estimate(&self) -> f64 {
        self.estimate
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn splitmix_reference_values() {
        // The first outputs of SplitMix64 seeded with 1234567 (Vigna's splitmix64.c).
        let mut r = SplitMix64(1234567);
        assert_eq!(r.next_u64(), 6457827717110365317);
        assert_eq!(r.next_u64(), 3203168211198807973);
        let mut r = SplitMix64(0);
        assert!((0..1000)
            .map(|_| r.next_f64())
            .all(|u| (0.0..1.0).contains(&u)));
        assert!((0..1000).all(|_| r.below(3) < 3));
    }

    #[test]
    fn draws_are_pure_and_independent_of_order() {
        let r = Ranges::default();
        let forward: Vec<Sample> = (0..50).map(|k| Sample::draw(7, k, 2, &r)).collect();
        let backward: Vec<Sample> = (0..50).rev().map(|k| Sample::draw(7, k, 2, &r)).collect();
        assert!(forward.iter().eq(backward.iter().rev()));
        assert_ne!(forward[0], forward[1]);
        assert_ne!(Sample::draw(8, 0, 2, &r), forward[0]);
        // The scalar fields do not depend on the number of links.
        let seven = Sample::draw(7, 3, 7, &r);
        assert_eq!(seven.coulomb_scale, forward[3].coulomb_scale);
        assert_eq!(seven.encoder_counts, forward[3].encoder_counts);
        assert_eq!(seven.mass_scale[..2], forward[3].mass_scale[..]);
        assert_eq!((seven.mass_scale.len(), seven.initial_offset.len()), (7, 7));
    }

    #[test]
    fn draws_stay_in_their_ranges_and_cover_them() {
        let r = Ranges::default();
        let n = 4000;
        let s: Vec<Sample> = (0..n).map(|k| Sample::draw(42, k, 2, &r)).collect();
        let inside = |v: f64, i: Interval| i.lo <= v && v <= i.hi;
        for x in &s {
            assert!(x.mass_scale.iter().all(|&m| inside(m, r.mass_scale)));
            assert!(inside(x.payload_fraction, r.payload_fraction));
            assert!(inside(x.coulomb_scale, r.coulomb_scale));
            assert!(inside(x.viscous, r.viscous));
            assert!(inside(x.disturbance_scale, r.disturbance_scale));
            assert!(r.encoder_counts.contains(&x.encoder_counts));
            assert!(x.initial_offset.iter().all(|o| o.abs() <= 0.1));
        }
        let mean = |f: &dyn Fn(&Sample) -> f64| s.iter().map(f).sum::<f64>() / n as f64;
        assert!((mean(&|x| x.mass_scale[1]) - 1.0).abs() < 0.01);
        assert!((mean(&|x| x.coulomb_scale) - 1.0).abs() < 0.04);
        assert!((mean(&|x| x.delay as u8 as f64) - 0.5).abs() < 0.03);
        assert!((mean(&|x| x.initial_offset[0])).abs() < 0.004);
        for c in &r.encoder_counts {
            let share = mean(&|x| (x.encoder_counts == *c) as u8 as f64);
            assert!((share - 1.0 / 3.0).abs() < 0.03, "{c}: {share}");
        }
        // A degenerate interval gives its value exactly; p = 0 and 1 are never / always.
        let fixed = Ranges {
            coulomb_scale: Interval::new(1.0, 1.0),
            delay_probability: 1.0,
            ..Ranges::default()
        };
        let x = Sample::draw(1, 1, 2, &fixed);
        assert_eq!((x.coulomb_scale, x.delay), (1.0, true));
        let never = Ranges {
            delay_probability: 0.0,
            ..Ranges::default()
        };
        assert!((0..200).all(|k| !Sample::draw(1, k, 2, &never).delay));
    }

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

    #[test]
    fn quantization_rounds_to_the_nearest_count() {
        let step = TAU / 4096.0;
        assert_eq!(quantize(0.0, 4096), 0.0);
        assert_eq!(quantize(0.4 * step, 4096), 0.0);
        assert_eq!(quantize(0.6 * step, 4096), step);
        assert_eq!(quantize(-0.6 * step, 4096), -step);
        assert_eq!(quantize(10.0 * step + 1e-9, 4096), 10.0 * step);
        assert_eq!(quantize(0.123, 0), 0.123);
        // The error is at most half a count, also past one turn.
        for k in 0..1000 {
            let a = -10.0 + 0.0213 * k as f64;
            assert!((quantize(a, 16384) - a).abs() <= 0.5 * TAU / 16384.0 + 1e-15);
        }
    }

    #[test]
    fn velocity_estimator() {
        assert!((backward_difference(0.3, 0.1, 0.1) - 2.0).abs() < 1e-12);
        assert_eq!(low_pass(1.0, 3.0, 0.001, 0.0), 3.0);
        assert_eq!(low_pass(0.0, 3.0, 0.001, 0.002), 1.0);
        // Unfiltered: the backward difference itself.
        let mut e = VelocityEstimator::new(0.001, 0.0, 0.0, 0.0);
        assert!((e.update(0.002) - 2.0).abs() < 1e-12);
        assert!((e.update(0.002)).abs() < 1e-12);
        // Filtered, a ramp of 1 rad/s: converges to 1 rad/s geometrically (ratio 2/3 per tick).
        let mut e = VelocityEstimator::new(0.001, 0.002, 0.0, 0.0);
        let v: Vec<f64> = (1..=40).map(|k| e.update(0.001 * k as f64)).collect();
        assert!((v[0] - 1.0 / 3.0).abs() < 1e-12);
        assert!((v[1] - 5.0 / 9.0).abs() < 1e-12);
        assert!((v[39] - 1.0).abs() < 1e-6);
        assert_eq!(e.estimate(), v[39]);
        // A quantized ramp slower than one count per tick averages to its true rate.
        let counts = 4096;
        let mut e = VelocityEstimator::new(0.001, 0.002, 0.0, 0.0);
        let n = 20_000;
        let sum: f64 = (1..=n)
            .map(|k| e.update(quantize(0.2 * 0.001 * k as f64, counts)))
            .sum();
        assert!((sum / n as f64 - 0.2).abs() < 0.01, "{}", sum / n as f64);
    }
}

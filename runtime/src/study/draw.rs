//! What goes wrong in one run of the study (issue 14, "Monte Carlo over what goes wrong in
//! practice"): the [`Draw`] of one run, drawn from the config's [`Ranges`] (the `[study]`
//! table, [`crate::config::study`], which gives the defaults and why); the encoder model the
//! controller sees the plant through is [`crate::measurement`].
//!
//!
//! # Reproducibility
//!
//! [`Draw::for_run`] is a pure function of `(seed, run, n_links, ranges)`: every field is drawn from
//! its own [`SplitMix64`] stream keyed by the seed, the run index and the field, so a run's draw
//! does not depend on which runs were drawn before it, on the thread that draws it, or (for the
//! scalar fields) on the number of links. A parallel study therefore gives the same draws for
//! any thread count and any order.
//!

use crate::config::study::{Interval, Ranges};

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

/// The stream of each field of a [`Draw`] ([`SplitMix64::for_run`]'s `stream`).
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

/// What goes wrong in one run; every law of the study runs on the same draw.
#[derive(Clone, Debug, PartialEq)]
pub struct Draw {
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

impl Draw {
    /// The draw of run `run` of the study seeded by `seed`, for an arm of `n_links` links (one
    /// joint per link), drawn from `ranges` (assumed [validated](Ranges::validate)). Pure: the
    /// same arguments give the same draw, whatever was drawn before (module docs).
    pub fn for_run(seed: u64, run: usize, n_links: usize, ranges: &Ranges) -> Draw {
        let rng = |s: Stream| SplitMix64::for_run(seed, run, s as u64);
        let mut mass = rng(Stream::Mass);
        let mut offset = rng(Stream::Offset);
        let d = ranges.initial_offset;
        let counts = &ranges.encoder_counts;
        Draw {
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
        let forward: Vec<Draw> = (0..50).map(|k| Draw::for_run(7, k, 2, &r)).collect();
        let backward: Vec<Draw> = (0..50).rev().map(|k| Draw::for_run(7, k, 2, &r)).collect();
        assert!(forward.iter().eq(backward.iter().rev()));
        assert_ne!(forward[0], forward[1]);
        assert_ne!(Draw::for_run(8, 0, 2, &r), forward[0]);
        // The scalar fields do not depend on the number of links.
        let seven = Draw::for_run(7, 3, 7, &r);
        assert_eq!(seven.coulomb_scale, forward[3].coulomb_scale);
        assert_eq!(seven.encoder_counts, forward[3].encoder_counts);
        assert_eq!(seven.mass_scale[..2], forward[3].mass_scale[..]);
        assert_eq!((seven.mass_scale.len(), seven.initial_offset.len()), (7, 7));
    }

    #[test]
    fn draws_stay_in_their_ranges_and_cover_them() {
        let r = Ranges::default();
        let n = 4000;
        let s: Vec<Draw> = (0..n).map(|k| Draw::for_run(42, k, 2, &r)).collect();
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
        let mean = |f: &dyn Fn(&Draw) -> f64| s.iter().map(f).sum::<f64>() / n as f64;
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
        let x = Draw::for_run(1, 1, 2, &fixed);
        assert_eq!((x.coulomb_scale, x.delay), (1.0, true));
        let never = Ranges {
            delay_probability: 0.0,
            ..Ranges::default()
        };
        assert!((0..200).all(|k| !Draw::for_run(1, k, 2, &never).delay));
    }
}

//! The one runner of a study: a [`Draw`] applied to a base config's plant and measurement (the
//! paper's arm or a URDF robot, [`Base`]), one law simulated by the one run loop
//! (`crate::run`), the run reduced to its [`RunMetrics`].
//!
//! What a draw changes (the design model, the reference and every law's parameters stay the
//! base config's):
//! - each link's mass and inertia by its `mass_scale` factor (the arm: m_i and J_i; a robot: the
//!   mass and the inertia about the centre of mass, which stays);
//! - a point payload of `payload_fraction` × the links' total (scaled) mass at the tip: the arm's
//!   link 2 gets m2 ← m2 + m_p, r2 ← (m2 r2 + m_p l2)/(m2 + m_p), J2 ← J2 + m2 (r2 − r2')² +
//!   m_p (l2 − r2')² (parallel axes, about the new centre of gravity); a robot's last link by
//!   `ChainParams::add_tip_payload`;
//! - the plant's Coulomb levels by `coulomb_scale`, viscous friction `viscous` on every joint
//!   (added to a robot's own);
//! - every disturbance amplitude by `disturbance_scale`;
//! - the law sees the angles through an encoder of `encoder_counts` and the rates estimated from
//!   them, one tick late when `delay` ([`Measurement`]);
//! - x(0) = x*(0) + (offsets, 0).
//!
//! Every law of [`LAWS`] runs on the same perturbed plant (a paired comparison), on the same
//! sensing ([`Sensing`]): the measured angles and their filtered backward difference; and, when
//! the base config has an observer (`[estimator] kind = "eso"`), every law once more through it
//! (named `<law>+eso` in the reports), so the study reports both sensings ([`entries`]).

use super::draw::Draw;
use super::report::{RunMetrics, StudyRun};
use crate::config::estimator::{EstimatorKind, EstimatorSection};
use crate::config::study::Ranges;
use crate::config::{Config, LawKind, RobotConfig};
use crate::gains::GainSource;
use crate::measurement::{Estimation, Measurement};
use crate::metrics::{compute, TRANSIENT_S};
use crate::run::arm::{simulate_realistic, Realism};
use crate::run::robot::{simulate_measured, RobotRun};
use crate::run::{RunError, RunResult};
use rayon::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};

/// The laws a study compares, with their names in the reports: the tvsmc laws on the pole
/// placement, then the baselines (`crate::baseline`).
pub const LAWS: [(LawKind, &str); 7] = [
    (LawKind::None, "pole_placement"),
    (LawKind::Continuous, "pp_continuous_smc"),
    (LawKind::Discrete, "pp_discrete_smc"),
    (LawKind::SuperTwisting, "pp_super_twisting"),
    (LawKind::ComputedTorque, "computed_torque"),
    (LawKind::SlotineLi, "slotine_li"),
    (LawKind::Pid, "pid"),
];

/// How a study's law sees the plant.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sensing {
    /// The measured angles and their filtered backward difference (`[estimator] kind = "none"`).
    Measured,
    /// The base config's observer on the measured angles (tvsmc laws subtract its d̂ when the
    /// config compensates; the baselines get its state only).
    Observer,
}

/// What a study runs per draw, in report order, with the names of the reports: every law of
/// [`LAWS`] as measured, then, when the base config has an observer, every law through it
/// (`pid+eso`, …).
pub fn entries(base: Base<'_>) -> Vec<(LawKind, Sensing, String)> {
    let measured = LAWS
        .iter()
        .map(|&(law, name)| (law, Sensing::Measured, name.to_string()));
    let observer = LAWS
        .iter()
        .filter(|_| base.observes())
        .map(|&(law, name)| (law, Sensing::Observer, format!("{name}+eso")));
    measured.chain(observer).collect()
}

/// The names of [`entries`], in report order: the study's laws.
pub fn law_names(base: Base<'_>) -> Vec<String> {
    entries(base).into_iter().map(|(_, _, name)| name).collect()
}

/// Run `run` of a study seeded by `seed` on `base`: its [`Draw`] and every law of [`entries`]
/// simulated on it with the gains `gains` ([`Base::run`]). A pure function of its arguments, so
/// a study's runs can be computed in any order, on any thread or process (`tvsmc study`'s rayon
/// loop, the Python package's executors) and give the same bytes.
///
/// # Errors
/// A config or law that cannot be built (a diverged run is not an error: its metrics say so).
pub fn study_run(
    base: Base<'_>,
    gains: &dyn GainSource,
    seed: u64,
    run: usize,
) -> Result<StudyRun, RunError> {
    let draw = Draw::for_run(seed, run, base.links(), base.ranges());
    let metrics = entries(base)
        .iter()
        .map(|&(law, sensing, _)| base.run(&draw, (law, sensing), gains))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(StudyRun { draw, metrics })
}

/// Runs 0 … runs − 1 of the study over the cores (rayon), in run order; fewer when `stop` is set
/// (the runs not started are left out). `progress` is called once per finished run. What
/// `tvsmc study` and the Python package's local study run.
///
/// # Errors
/// The first failing run's [`study_run`] error.
pub fn study_runs(
    base: Base<'_>,
    gains: &(dyn GainSource + Sync),
    runs: usize,
    seed: u64,
    stop: &AtomicBool,
    progress: &(dyn Fn() + Sync),
) -> Result<Vec<StudyRun>, RunError> {
    let results: Vec<Option<StudyRun>> = (0..runs)
        .into_par_iter()
        .map(|i| {
            if stop.load(Ordering::Relaxed) {
                return Ok(None);
            }
            let run = study_run(base, gains, seed, i)?;
            progress();
            Ok(Some(run))
        })
        .collect::<Result<_, RunError>>()?;
    Ok(results.into_iter().flatten().collect())
}

/// What a study runs on: the paper's arm or a URDF robot, from its config.
#[derive(Clone, Copy, Debug)]
pub enum Base<'a> {
    Arm(&'a Config),
    Robot(&'a RobotConfig),
}

impl<'a> Base<'a> {
    /// Links (joints) drawn per run.
    pub fn links(self) -> usize {
        match self {
            Base::Arm(_) => 2,
            Base::Robot(c) => c.run.spec.joints.len(),
        }
    }

    /// The config's `[study]` ranges.
    pub fn ranges(self) -> &'a Ranges {
        match self {
            Base::Arm(c) => &c.study,
            Base::Robot(c) => &c.study,
        }
    }

    /// Whether the config has an observer (`[estimator] kind = "eso"`).
    pub fn observes(self) -> bool {
        match self {
            Base::Arm(c) => c.estimator.kind_or(EstimatorKind::None) != EstimatorKind::None,
            Base::Robot(c) => c.run.spec.estimator != Estimation::Direct,
        }
    }

    /// The run's name, for errors.
    pub fn name(self) -> &'a str {
        match self {
            Base::Arm(c) => &c.scenario.name,
            Base::Robot(c) => &c.run.spec.name,
        }
    }

    /// `law` on the plant of `draw` with the gains of `gains` (the base config's design); a
    /// run that diverges or turns non-finite gives [`RunMetrics::diverged`]. Metrics over
    /// t ≥ 2 s ([`TRANSIENT_S`]): RMS and max task-space error (mm: the arm's end point, a
    /// robot's tip), chattering (N·m/s), RMS ‖τ‖ and peak |τ_i| (N·m), and the clipped
    /// joint-ticks (summed over the joints).
    ///
    /// # Errors
    /// A config or law that cannot be built (not a property of the draw's run).
    pub fn run(
        self,
        draw: &Draw,
        (law, sensing): (LawKind, Sensing),
        gains: &dyn GainSource,
    ) -> Result<RunMetrics, RunError> {
        let result = match self {
            Base::Arm(base) => {
                let (mut c, realism) = perturbed(base, draw);
                c.sliding.law = law;
                if sensing == Sensing::Measured {
                    c.estimator = EstimatorSection::default();
                }
                let mut l = c.law()?;
                simulate_realistic(&c, gains, l.as_mut(), &realism)
            }
            Base::Robot(base) => {
                let (mut run, measurement) = perturbed_robot(base, draw);
                if sensing == Sensing::Measured {
                    run.spec.estimator = Estimation::Direct;
                }
                let mut config = base.clone();
                config.sliding.law = law;
                let mut l = config.law()?;
                simulate_measured(&run, gains, l.as_mut(), Some(&measurement))
            }
        };
        match result {
            Ok(r) => Ok(metrics(&r)),
            // A run that failed while it was simulated (a divergence, a non-finite value or
            // gains: an error with a time); other errors stay errors.
            Err(e) if e.time().is_some() => Ok(RunMetrics::diverged()),
            Err(e) => Err(e),
        }
    }
}

/// The study's figures of a finished run.
fn metrics(r: &RunResult) -> RunMetrics {
    let m = compute(&r.record, TRANSIENT_S);
    RunMetrics {
        rms_error: m.rms_err_mm,
        max_error: m.max_err_mm,
        chattering: m.chatter,
        rms_torque: m.rms_tau,
        peak_torque: m.peak_tau,
        clipped_ticks: r.saturations.iter().sum(),
        diverged: false,
    }
}

/// How the laws of `draw`'s run see the plant.
fn measurement(draw: &Draw, ranges: &Ranges) -> Measurement {
    Measurement {
        encoder_counts: draw.encoder_counts,
        velocity_filter: ranges.velocity_filter,
        delay: draw.delay,
    }
}

/// The arm config with the plant, disturbance and initial offset of `draw`, and the
/// measurement of the run.
pub fn perturbed(base: &Config, draw: &Draw) -> (Config, Realism) {
    let mut c = base.clone();
    let p = &mut c.plant;
    for i in 0..2 {
        p.m[i] *= draw.mass_scale[i];
        p.j[i] *= draw.mass_scale[i];
    }
    let mp = draw.payload_fraction * (p.m[0] + p.m[1]);
    if mp > 0.0 {
        let (m2, r2, l2) = (p.m[1], p.r[1], p.l[1]);
        let r = (m2 * r2 + mp * l2) / (m2 + mp);
        p.j[1] += m2 * (r2 - r) * (r2 - r) + mp * (l2 - r) * (l2 - r);
        p.m[1] = m2 + mp;
        p.r[1] = r;
    }
    for f in &mut p.friction {
        *f *= draw.coulomb_scale;
    }
    for d in &mut c.disturbance {
        for a in &mut d.amplitude {
            *a *= draw.disturbance_scale;
        }
    }
    c.simulation.initial_state = None;
    c.simulation.initial_offset = [draw.initial_offset[0], draw.initial_offset[1], 0.0, 0.0];
    let realism = Realism {
        viscous: [draw.viscous; 2],
        measurement: measurement(draw, &base.study),
    };
    (c, realism)
}

/// A URDF robot's run with the plant, disturbance and initial offset of `draw` (n joints:
/// `draw` drawn for n links), and the measurement (module docs).
pub fn perturbed_robot(base: &RobotConfig, draw: &Draw) -> (RobotRun, Measurement) {
    let mut run = base.run.clone();
    let chain = &mut run.plant.chain;
    let total: f64 = chain.links.iter().map(|l| l.mass).sum();
    for (link, s) in chain.links.iter_mut().zip(&draw.mass_scale) {
        link.mass *= s;
        link.inertia = link.inertia.map(|row| row.map(|v| v * s));
    }
    chain.add_tip_payload(draw.payload_fraction * total);
    for c in &mut run.plant.coulomb {
        *c *= draw.coulomb_scale;
    }
    for b in &mut run.plant.viscous {
        *b += draw.viscous;
    }
    let spec = &mut run.spec;
    for d in &mut spec.disturbance {
        for a in &mut d.amplitude {
            *a *= draw.disturbance_scale;
        }
    }
    let n = spec.joints.len();
    spec.initial_offset = (0..2 * n)
        .map(|i| if i < n { draw.initial_offset[i] } else { 0.0 })
        .collect();
    (run, measurement(draw, &base.study))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_robot_sample_scales_its_links_and_adds_the_payload_at_the_tip() {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../configs/panda-study.toml");
        let config = match crate::config::RunConfig::load(std::path::Path::new(path)).unwrap() {
            crate::config::RunConfig::Robot(c) => *c,
            _ => panic!("a robot config"),
        };
        let n = config.run.spec.joints.len();
        let mut s = Draw::for_run(3, 0, n, &Ranges::default());
        s.payload_fraction = 0.0;
        let (run, m) = perturbed_robot(&config, &s);
        let (l0, l) = (&config.run.plant.chain.links, &run.plant.chain.links);
        for i in 0..n {
            assert!((l[i].mass - l0[i].mass * s.mass_scale[i]).abs() < 1e-12);
            assert_eq!(l[i].com, l0[i].com);
            assert!(
                (run.plant.viscous[i] - (config.run.plant.viscous[i] + s.viscous)).abs() < 1e-15
            );
            assert_eq!(run.spec.initial_offset[i], s.initial_offset[i]);
            assert_eq!(run.spec.initial_offset[n + i], 0.0);
        }
        assert_eq!(
            run.design, config.run.design,
            "the design model stays nominal"
        );
        assert_eq!((m.encoder_counts, m.delay), (s.encoder_counts, s.delay));
        // A payload adds its mass to the last link only.
        s.payload_fraction = 0.1;
        let (with, _) = perturbed_robot(&config, &s);
        let total: f64 = l0.iter().map(|l| l.mass).sum();
        let lw = &with.plant.chain.links;
        assert!((lw[n - 1].mass - (l[n - 1].mass + 0.1 * total)).abs() < 1e-9);
        assert_eq!(lw[0].mass, l[0].mass);
    }

    #[test]
    fn a_payload_keeps_the_link_mass_moment_and_adds_its_inertia() {
        let base = Config::default();
        let mut s = Draw::for_run(1, 0, 2, &Ranges::default());
        s.mass_scale = vec![1.0, 1.0];
        s.payload_fraction = 0.1;
        let (c, _) = perturbed(&base, &s);
        let (p0, p) = (&base.plant, &c.plant);
        let mp = 0.1 * (p0.m[0] + p0.m[1]);
        assert!((p.m[1] - (p0.m[1] + mp)).abs() < 1e-12);
        // First moment about joint 2 and inertia about joint 2 are those of link + point mass.
        assert!((p.m[1] * p.r[1] - (p0.m[1] * p0.r[1] + mp * p0.l[1])).abs() < 1e-12);
        let about_joint = |m: f64, r: f64, j: f64| j + m * r * r;
        let want = about_joint(p0.m[1], p0.r[1], p0.j[1]) + mp * p0.l[1] * p0.l[1];
        assert!((about_joint(p.m[1], p.r[1], p.j[1]) - want).abs() < 1e-12);
        assert_eq!(p.m[0], p0.m[0]);
    }
}

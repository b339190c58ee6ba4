//! One run of a study on the paper's arm (or a URDF robot, below): a [`Sample`] applied to a base config's plant and
//! measurement, one law simulated, the run reduced to its [`RunMetrics`].
//!
//! What a sample changes (the design model, the reference and every law's parameters stay the
//! base config's):
//! - each link's mass m_i and inertia J_i by its `mass_scale` factor;
//! - a point payload of `payload_fraction` × (m1 + m2) (the scaled masses) at the tip of link 2:
//!   m2 ← m2 + m_p, r2 ← (m2 r2 + m_p l2)/(m2 + m_p), J2 ← J2 + m2 (r2 − r2')² + m_p (l2 − r2')²
//!   (parallel axes, about the new centre of gravity);
//! - the plant's Coulomb levels by `coulomb_scale`, viscous friction `viscous` on both joints;
//! - every disturbance amplitude by `disturbance_scale`;
//! - the law sees the angles through an encoder of `encoder_counts` and the rates estimated from
//!   them, one tick late when `delay` ([`Realism`]);
//! - x(0) = x*(0) + (offset_1, offset_2, 0, 0).
//!
//! Every law of [`LAWS`] runs on the same perturbed arm (a paired comparison). A URDF
//! robot's run is perturbed alike ([`perturbed_robot`], [`run_robot`]).

use super::report::RunMetrics;
use super::sample::Sample;
use crate::config::study::Ranges;
use crate::config::{Config, LawKind, RobotConfig};
use crate::gains::GainSource;
use crate::metrics::{compute, TRANSIENT_S};
use crate::robot::metrics::compute as robot_metrics;
use crate::robot::run::simulate_measured;
use crate::robot::RobotRun;
use crate::scenario::{simulate_realistic, Measurement, Realism, RunError};

/// The laws a study compares, with their names in the reports: the tvsmc laws on the pole
/// placement, then the baselines (`crate::baseline`).
pub const LAWS: [(LawKind, &str); 6] = [
    (LawKind::None, "pole_placement"),
    (LawKind::Continuous, "pp_continuous_smc"),
    (LawKind::Discrete, "pp_discrete_smc"),
    (LawKind::ComputedTorque, "computed_torque"),
    (LawKind::SlotineLi, "slotine_li"),
    (LawKind::Pid, "pid"),
];

/// How the laws of `sample`'s run see the plant.
fn measurement(sample: &Sample, ranges: &Ranges) -> Measurement {
    Measurement {
        encoder_counts: sample.encoder_counts,
        velocity_filter: ranges.velocity_filter,
        delay: sample.delay,
    }
}

/// The base config with the plant, disturbance and initial offset of `sample`, and the
/// measurement of the run.
pub fn perturbed(base: &Config, sample: &Sample) -> (Config, Realism) {
    let mut c = base.clone();
    let p = &mut c.plant;
    for i in 0..2 {
        p.m[i] *= sample.mass_scale[i];
        p.j[i] *= sample.mass_scale[i];
    }
    let mp = sample.payload_fraction * (p.m[0] + p.m[1]);
    if mp > 0.0 {
        let (m2, r2, l2) = (p.m[1], p.r[1], p.l[1]);
        let r = (m2 * r2 + mp * l2) / (m2 + mp);
        p.j[1] += m2 * (r2 - r) * (r2 - r) + mp * (l2 - r) * (l2 - r);
        p.m[1] = m2 + mp;
        p.r[1] = r;
    }
    for f in &mut p.friction {
        *f *= sample.coulomb_scale;
    }
    for d in &mut c.disturbance {
        for a in &mut d.amplitude {
            *a *= sample.disturbance_scale;
        }
    }
    c.simulation.initial_state = None;
    c.simulation.initial_offset = [sample.initial_offset[0], sample.initial_offset[1], 0.0, 0.0];
    let realism = Realism {
        viscous: [sample.viscous; 2],
        measurement: measurement(sample, &base.study),
    };
    (c, realism)
}

/// `law` on the arm of `sample` with the gains of `gains` (the base config's design); a run
/// that diverges or turns non-finite gives [`RunMetrics::diverged`]. Metrics over t ≥ 2 s
/// ([`TRANSIENT_S`]): RMS and max end-point error (mm), chattering (N·m/s), RMS ‖τ‖ and peak
/// |τ_i| (N·m), and the clipped joint-ticks (summed over the joints).
///
/// # Errors
/// A config or law that cannot be built (not a property of the sample's run).
pub fn run_arm(
    base: &Config,
    sample: &Sample,
    law: LawKind,
    gains: &dyn GainSource,
) -> Result<RunMetrics, RunError> {
    let (mut c, realism) = perturbed(base, sample);
    c.sliding.law = law;
    let mut l = c.law()?;
    or_diverged(
        simulate_realistic(&c, gains, l.as_mut(), &realism).map(|run| {
            let m = compute(&run.samples, TRANSIENT_S);
            RunMetrics {
                rms_error: m.rms_err_mm,
                max_error: m.max_err_mm,
                chattering: m.chatter,
                rms_torque: m.rms_tau,
                peak_torque: m.peak_tau,
                clipped_ticks: run.saturations.iter().sum(),
                diverged: false,
            }
        }),
    )
}

/// [`RunMetrics::diverged`] for a run that failed while it was simulated (a divergence, a
/// non-finite value or gains: an error with a [`RunError::time`]); other errors stay errors.
fn or_diverged(r: Result<RunMetrics, RunError>) -> Result<RunMetrics, RunError> {
    match r {
        Err(e) if e.time().is_some() => Ok(RunMetrics::diverged()),
        r => r,
    }
}

/// A URDF robot's run with the plant, disturbance and initial offset of `sample` (n joints:
/// `sample` drawn for n links), and the measurement: each link's mass and inertia about its
/// centre of mass × its `mass_scale` (the centre of mass stays), a point payload of
/// `payload_fraction` × the links' total mass at the tip (`ChainParams::add_tip_payload`), the
/// plant's Coulomb levels × `coulomb_scale`, `viscous` added to every joint's viscous friction,
/// every disturbance amplitude × `disturbance_scale`, x(0) = x*(0) + (offsets, 0).
pub fn perturbed_robot(base: &RobotConfig, sample: &Sample) -> (RobotRun, Measurement) {
    let mut run = base.run.clone();
    let chain = &mut run.plant.chain;
    let total: f64 = chain.links.iter().map(|l| l.mass).sum();
    for (link, s) in chain.links.iter_mut().zip(&sample.mass_scale) {
        link.mass *= s;
        link.inertia = link.inertia.map(|row| row.map(|v| v * s));
    }
    chain.add_tip_payload(sample.payload_fraction * total);
    for c in &mut run.plant.coulomb {
        *c *= sample.coulomb_scale;
    }
    for b in &mut run.plant.viscous {
        *b += sample.viscous;
    }
    for d in &mut run.disturbance {
        for a in &mut d.amplitude {
            *a *= sample.disturbance_scale;
        }
    }
    let n = run.joints.len();
    run.initial_offset = (0..2 * n)
        .map(|i| if i < n { sample.initial_offset[i] } else { 0.0 })
        .collect();
    (run, measurement(sample, &base.study))
}

/// `law` on the robot of `sample` with the gains of `gains` (the base config's design), as
/// [`run_arm`]; the error is the tip's (mm).
///
/// # Errors
/// A law that cannot be built.
pub fn run_robot(
    base: &RobotConfig,
    sample: &Sample,
    law: LawKind,
    gains: &dyn GainSource,
) -> Result<RunMetrics, RunError> {
    let (run, measurement) = perturbed_robot(base, sample);
    let mut config = base.clone();
    config.sliding.law = law;
    let mut l = config.law()?;
    let result = simulate_measured(&run, gains, l.as_mut(), Some(&measurement));
    or_diverged(result.map(|result| {
        let m = robot_metrics(&result.record, TRANSIENT_S);
        RunMetrics {
            rms_error: m.rms_tip_err_mm,
            max_error: m.max_tip_err_mm,
            chattering: m.chatter,
            rms_torque: m.rms_tau,
            peak_torque: m.peak_tau,
            clipped_ticks: result.saturations.iter().sum(),
            diverged: false,
        }
    }))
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
        let n = config.run.joints.len();
        let mut s = Sample::draw(3, 0, n, &Ranges::default());
        s.payload_fraction = 0.0;
        let (run, m) = perturbed_robot(&config, &s);
        let (l0, l) = (&config.run.plant.chain.links, &run.plant.chain.links);
        for i in 0..n {
            assert!((l[i].mass - l0[i].mass * s.mass_scale[i]).abs() < 1e-12);
            assert_eq!(l[i].com, l0[i].com);
            assert!(
                (run.plant.viscous[i] - (config.run.plant.viscous[i] + s.viscous)).abs() < 1e-15
            );
            assert_eq!(run.initial_offset[i], s.initial_offset[i]);
            assert_eq!(run.initial_offset[n + i], 0.0);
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
        let mut s = Sample::draw(1, 0, 2, &Ranges::default());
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

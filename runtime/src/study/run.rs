//! One run of a study on the paper's arm: a [`Sample`] applied to a base config's plant and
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
//! Every law of [`ARM_LAWS`] runs on the same perturbed arm (a paired comparison).

use super::report::RunMetrics;
use super::sample::Sample;
use crate::config::{Config, LawKind};
use crate::gains::GainSource;
use crate::metrics::{compute, TRANSIENT_S};
use crate::scenario::{simulate_realistic, Realism, RunError};

/// The laws a study compares, with their names in the reports: the tvsmc laws on the pole
/// placement, then the baselines (`crate::baseline`).
pub const ARM_LAWS: [(LawKind, &str); 6] = [
    (LawKind::None, "pole_placement"),
    (LawKind::Continuous, "pp_continuous_smc"),
    (LawKind::Discrete, "pp_discrete_smc"),
    (LawKind::ComputedTorque, "computed_torque"),
    (LawKind::SlotineLi, "slotine_li"),
    (LawKind::Pid, "pid"),
];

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
        encoder_counts: sample.encoder_counts,
        velocity_filter: base.study.velocity_filter,
        delay: sample.delay,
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
    match simulate_realistic(&c, gains, l.as_mut(), &realism) {
        Ok(run) => {
            let m = compute(&run.samples, TRANSIENT_S);
            Ok(RunMetrics {
                rms_error: m.rms_err_mm,
                max_error: m.max_err_mm,
                chattering: m.chatter,
                rms_torque: m.rms_tau,
                peak_torque: m.peak_tau,
                clipped_ticks: run.saturations.iter().sum(),
                diverged: false,
            })
        }
        Err(RunError::Diverged { .. } | RunError::NonFinite { .. } | RunError::Gains { .. }) => {
            Ok(RunMetrics::diverged())
        }
        Err(e) => Err(e),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::study::sample::Ranges;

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

//! The resolution of a robot config ([`RobotFile::resolve`]): the URDF loaded, every array's
//! length checked against the robot's joints, every range with the arm's rules, the trajectory
//! against the URDF limits, the simulated plant built.

use super::*;

impl RobotFile {
    /// The resolution and validation of the module doc.
    pub fn resolve(self, dir: &Path) -> Result<RobotConfig, ConfigError> {
        for (i, &g) in self.robot.gravity.iter().enumerate() {
            finite(&format!("robot.gravity[{i}]"), g)?;
        }
        let urdf = dir.join(&self.robot.urdf);
        let robot = tvsmc_urdf::parse_file(&urdf, &self.robot.tip, &self.options())
            .map_err(|e| urdf_error("robot.urdf", "robot.tip", e))?;
        self.resolve_robot(robot, urdf, dir)
    }

    /// The options of the URDF parse.
    fn options(&self) -> Options {
        Options {
            gravity: self.robot.gravity,
            armature: None,
            inertia: self.robot.inertia.into(),
        }
    }

    /// [`resolve`](Self::resolve) with the `[robot]` URDF parsed into `robot` (from the file
    /// `urdf`).
    pub(super) fn resolve_robot(
        self,
        robot: Robot,
        urdf: PathBuf,
        dir: &Path,
    ) -> Result<RobotConfig, ConfigError> {
        let options = self.options();
        let RobotFile {
            robot: r,
            scenario,
            trajectory,
            pole_placement,
            sliding,
            plant,
            feedforward,
            estimator,
            simulation: sim,
            limits,
            disturbance,
            study,
        } = self;
        study.validate()?;
        if let Some(name) = &scenario.name {
            scenario_name(name)?;
        }
        let n = robot.joints.len();
        let armature = per_joint("robot.armature", r.armature, n, || vec![0.0; n])?;
        let coulomb = per_joint("robot.coulomb", r.coulomb, n, || {
            robot.joints.iter().map(|j| j.friction).collect()
        })?;
        for (key, v) in [("armature", &armature), ("coulomb", &coulomb)] {
            for (i, &x) in v.iter().enumerate() {
                non_negative(&format!("robot.{key}[{i}]"), x)?;
            }
        }
        let mut design = robot.chain.clone();
        for (link, &a) in design.links.iter_mut().zip(&armature) {
            link.armature = a;
        }
        let joints = &robot.joints;

        let sine = trajectory.kind == JointTrajectoryKind::JointSine;
        let default_center = sine && trajectory.center.is_none();
        let default_amplitude = sine && trajectory.amplitude.is_none();
        let reference = resolve_trajectory(trajectory, joints)?;

        let pp = PolePlacementSection::default();
        let lambda = per_joint("pole_placement.lambda", pole_placement.lambda, n, || {
            vec![pp.lambda[0]; n]
        })?;
        let alpha: Vec<[f64; 2]> = match pole_placement.alpha {
            None => vec![pp.alpha[0]; n],
            Some(a) if a.len() == n => a.into_iter().map(|p| p.0).collect(),
            Some(a) => {
                return Err(invalid(
                    "pole_placement.alpha",
                    format!(
                        "{} {}, the robot has {n} joints (one [α0, α1] per joint)",
                        a.len(),
                        if a.len() == 1 { "pair" } else { "pairs" }
                    ),
                ))
            }
        };
        lambda_alpha(&lambda, &alpha)?;

        let s = sliding;
        let d = SlidingSection::default();
        let q = per_joint("sliding.q", s.q, n, || default_q(joints))?;
        let sliding = JointSliding {
            law: s.law,
            s0: per_joint("sliding.s0", s.s0, n, || vec![d.s0[0]; n])?,
            lipschitz: per_joint("sliding.lipschitz", s.lipschitz, n, || {
                q.iter().map(|q| default_lipschitz(*q)).collect()
            })?,
            k1: s
                .k1
                .map(|k| per_joint("sliding.k1", Some(k), n, Vec::new))
                .transpose()?,
            k2: s
                .k2
                .map(|k| per_joint("sliding.k2", Some(k), n, Vec::new))
                .transpose()?,
            discretization: s.discretization,
            residual_gain: s.residual_gain,
            reaching: s.reaching,
            saturation_aware: s.saturation_aware,
            q,
            k: per_joint("sliding.k", s.k, n, || vec![d.k[0]; n])?,
            boundary_layer: per_joint("sliding.boundary_layer", s.boundary_layer, n, || {
                vec![0.0; n]
            })?,
            eta: per_joint("sliding.eta", s.eta, n, || vec![d.eta[0]; n])?,
            xi0: per_joint("sliding.xi0", s.xi0, n, || vec![d.xi0[0]; n])?,
            sample_period: s.sample_period,
        };
        sliding_gains(&sliding.gains(), &alpha)?;
        let estimator = estimator.resolve(ROBOT_ESTIMATOR, &alpha, sim.control_period)?;

        let plant = resolve_plant(plant, dir, &r.tip, &options, &robot, &armature)?;
        let step = resolve_step(sim.step, &plant, &reference, joints, sim.duration)?;
        timing(
            sim.duration,
            step,
            sim.control_period,
            sliding.sample_period,
        )?;
        let initial_offset = match sim.initial_offset {
            None => default_initial_offset(n),
            Some(v) if v.len() == 2 * n => v,
            Some(v) => {
                return Err(invalid(
                    "simulation.initial_offset",
                    format!(
                        "{}, expected {} (x(0) − x*(0): {n} positions, then {n} rates)",
                        values(v.len()),
                        2 * n
                    ),
                ))
            }
        };
        for (k, &x) in initial_offset.iter().enumerate() {
            finite(&format!("simulation.initial_offset[{k}]"), x)?;
        }
        let torque_limit = match sim.torque_limit {
            None => default_torque_limit(joints),
            Some(v) => {
                length("simulation.torque_limit", v.len(), n)?;
                for (i, &l) in v.iter().enumerate() {
                    if l.is_nan() || l <= 0.0 {
                        return Err(invalid(
                            format!("simulation.torque_limit[{i}]"),
                            format!("{l} must be > 0 (inf: no limit)"),
                        ));
                    }
                }
                v.iter().any(|l| l.is_finite()).then_some(v)
            }
        };
        positive("simulation.max_angle_error", sim.max_angle_error)?;
        positive("simulation.max_rate", sim.max_rate)?;
        let limits = limits.resolve((sim.max_angle_error, sim.max_rate), n)?;
        for (i, j) in joints.iter().enumerate() {
            let x = initial_offset[i];
            if x.abs() > limits.max_angle_error {
                let unit = units(j.kind)[0];
                return Err(invalid(
                    format!("simulation.initial_offset[{i}]"),
                    format!(
                        "|{x}| {unit} exceeds max_angle_error = {} {unit}: the run would stop at \
                         t = 0",
                        limits.max_angle_error
                    ),
                ));
            }
        }

        let disturbance = disturbance
            .into_iter()
            .enumerate()
            .map(|(k, d)| {
                length(&format!("disturbance[{k}].amplitude"), d.amplitude.len(), n)?;
                disturbance_component(
                    k,
                    d.kind,
                    &d.amplitude,
                    [d.start, d.end, d.frequency, d.phase],
                )?;
                Ok(JointDisturbance {
                    kind: d.kind,
                    amplitude: d.amplitude,
                    start: d.start,
                    end: d.end,
                    frequency: d.frequency,
                    phase: d.phase,
                })
            })
            .collect::<Result<Vec<_>, _>>()?;

        // The default centre moves and the default amplitudes shrink when their reference needs
        // more than the torque limits allow (after the duration's own check in `timing`).
        let mut fitted = Fitted::default();
        let reference = match (reference, &torque_limit) {
            (JointTrajectory::Sine(mut sine), Some(limit)) => {
                if default_center {
                    if let Some((center, ratio)) = fit_center(&design, joints, &sine, limit) {
                        sine.center = center;
                        fitted.hold_ratio = Some(ratio);
                    }
                }
                if default_amplitude {
                    if let Some((scale, a)) = fit_amplitude(&design, &sine, sim.duration, limit) {
                        sine.amplitude = a;
                        fitted.amplitude_scale = Some(scale);
                    }
                }
                JointTrajectory::Sine(sine)
            }
            (reference, _) => reference,
        };
        check_limits(&reference, joints, sim.duration)?;

        let name = scenario.name.unwrap_or_else(|| {
            if scenario_name(&robot.name).is_ok() {
                robot.name.clone()
            } else {
                "robot".into()
            }
        });
        Ok(RobotConfig {
            urdf,
            robot_name: robot.name,
            root: robot.root,
            tip: robot.tip,
            run: RobotRun {
                design,
                plant,
                reference,
                spec: RunSpec {
                    name,
                    joints: joints.iter().map(|j| j.name.clone()).collect(),
                    actuation: Actuation {
                        feedforward: feedforward.friction.then_some(coulomb),
                        torque_limit,
                        saturation_aware: sliding.saturation_aware,
                        max_torque_rate: limits.max_torque_rate,
                    },
                    duration: sim.duration,
                    step,
                    control_period: sim.control_period,
                    initial_state: None,
                    initial_offset,
                    max_angle_error: limits.max_angle_error,
                    max_rate: limits.max_rate,
                    max_gap: limits.max_gap,
                    on_fault: limits.on_fault,
                    disturbance,
                    estimator,
                },
            },
            joints: robot.joints,
            lambda,
            alpha,
            sliding,
            path: scenario.path.unwrap_or(GainPath::Numeric),
            study,
            inertia: options.inertia,
            repaired: robot.repaired,
            fitted,
        })
    }
}

/// `[simulation] step`: as given, refused when RK4 is unstable for the plant's fastest viscous
/// decay along the reference ([`viscous_rate`]: step × rate > [`RK4_REAL_LIMIT`], a run that
/// would blow up within a few steps), or by default [`default_step`] of that rate.
fn resolve_step(
    step: Option<f64>,
    plant: &ChainSpec,
    reference: &JointTrajectory,
    joints: &[JointInfo],
    horizon: f64,
) -> Result<f64, ConfigError> {
    if let Some(h) = step {
        positive("simulation.step", h)?;
    }
    let horizon = if horizon.is_finite() && horizon > 0.0 {
        horizon
    } else {
        0.0
    };
    let v = viscous_rate(plant, reference, horizon);
    let Some(h) = step else {
        return Ok(default_step(v.rate));
    };
    if h * v.rate > RK4_REAL_LIMIT {
        let j = &joints[v.joint];
        let [pos, _, eff] = units(j.kind);
        return Err(invalid(
            "simulation.step",
            format!(
                "{h} s is too long for this plant: its viscous friction decays at {:.3e} 1/s \
                 (the largest eigenvalue of M(q*)^-1 diag(plant.viscous), at t = {} s, mostly \
                 joint {} `{}`: plant.viscous[{}] = {} {eff}·s/{pos}), and RK4 is unstable beyond \
                 step × rate = {RK4_REAL_LIMIT} (step × rate = {:.3}); use step <= {:.2e} s \
                 (the default, without the key, is {:e} s), or lower plant.viscous or add \
                 armature (reflected rotor inertia) to that joint",
                v.rate,
                v.time,
                v.joint + 1,
                j.name,
                v.joint,
                plant.viscous[v.joint],
                h * v.rate,
                RK4_REAL_LIMIT / v.rate,
                default_step(v.rate),
            ),
        ));
    }
    Ok(h)
}

/// `[trajectory]` as the joint reference.
fn resolve_trajectory(
    t: JointTrajectorySection,
    joints: &[JointInfo],
) -> Result<JointTrajectory, ConfigError> {
    let n = joints.len();
    // The keys of the other kind must not be given.
    let (kind, others) = match t.kind {
        JointTrajectoryKind::JointSine => (
            "joint_sine",
            vec![
                ("times", t.times.is_some()),
                ("positions", t.positions.is_some()),
            ],
        ),
        JointTrajectoryKind::Waypoints => (
            "waypoints",
            vec![
                ("center", t.center.is_some()),
                ("amplitude", t.amplitude.is_some()),
                ("period", t.period.is_some()),
                ("phase", t.phase.is_some()),
            ],
        ),
    };
    if let Some((key, _)) = others.iter().find(|(_, given)| *given) {
        return Err(invalid(
            format!("trajectory.{key}"),
            format!("is not a key of kind = \"{kind}\""),
        ));
    }
    match t.kind {
        JointTrajectoryKind::JointSine => {
            let d = default_sine(joints);
            let center = per_joint("trajectory.center", t.center, n, || d.center.clone())?;
            let period = per_joint("trajectory.period", t.period, n, || d.period.clone())?;
            for (i, &p) in period.iter().enumerate() {
                positive(&format!("trajectory.period[{i}]"), p)?;
            }
            let amplitude = per_joint("trajectory.amplitude", t.amplitude, n, || {
                default_amplitude(joints, &period)
            })?;
            let phase = per_joint("trajectory.phase", t.phase, n, || d.phase.clone())?;
            Ok(JointTrajectory::Sine(JointSine {
                center,
                amplitude,
                period,
                phase,
            }))
        }
        JointTrajectoryKind::Waypoints => {
            let missing = |key: &str| {
                invalid(
                    format!("trajectory.{key}"),
                    "is required by kind = \"waypoints\"",
                )
            };
            let times = t.times.ok_or_else(|| missing("times"))?;
            let positions = t.positions.ok_or_else(|| missing("positions"))?;
            if positions.len() != times.len() {
                return Err(invalid(
                    "trajectory.positions",
                    format!(
                        "{} rows for {} (one row per time)",
                        positions.len(),
                        values(times.len())
                    ),
                ));
            }
            for (k, row) in positions.iter().enumerate() {
                length(&format!("trajectory.positions[{k}]"), row.len(), n)?;
            }
            Waypoints::new(times, positions)
                .map(JointTrajectory::Waypoints)
                .map_err(|e| {
                    let field = match &e {
                        WaypointError::TooFew(_) | WaypointError::Count { .. } => {
                            "trajectory.times".to_string()
                        }
                        WaypointError::NotIncreasing { index, .. } => {
                            format!("trajectory.times[{index}]")
                        }
                        WaypointError::Length { index, .. } => {
                            format!("trajectory.positions[{index}]")
                        }
                        WaypointError::NotFinite { what } => format!("trajectory.{what}"),
                    };
                    invalid(field, e.to_string())
                })
        }
    }
}

/// The reference against the URDF position and velocity limits over [0, `horizon`].
fn check_limits(
    reference: &JointTrajectory,
    joints: &[JointInfo],
    horizon: f64,
) -> Result<(), ConfigError> {
    let limits: Vec<JointLimits> = joints
        .iter()
        .map(|j| JointLimits {
            lower: j.lower,
            upper: j.upper,
            velocity: j.velocity,
        })
        .collect();
    let Some(v) = first_violation(reference, &limits, horizon) else {
        return Ok(());
    };
    let j = &joints[v.joint];
    let [pos, vel, _] = units(j.kind);
    let (what, bound, unit) = match v.bound {
        Bound::Lower(b) => ("position goes below the lower limit", b, pos),
        Bound::Upper(b) => ("position goes above the upper limit", b, pos),
        Bound::Velocity(b) => ("speed exceeds the velocity limit", b, vel),
    };
    Err(invalid(
        "trajectory",
        format!(
            "joint {} `{}` at t = {:.6} s: the reference {what} {bound} {unit} by up to {:.6} \
             {unit} (URDF <limit>, checked over the duration {horizon} s)",
            v.joint + 1,
            j.name,
            v.time,
            v.amount
        ),
    ))
}

/// `[plant]` as the simulated robot.
fn resolve_plant(
    p: RobotPlantSection,
    dir: &Path,
    tip: &str,
    options: &Options,
    robot: &Robot,
    armature: &[f64],
) -> Result<ChainSpec, ConfigError> {
    let n = robot.joints.len();
    let own;
    let urdf = match &p.urdf {
        None => robot,
        Some(path) => {
            own = tvsmc_urdf::parse_file(dir.join(path), tip, options)
                .map_err(|e| urdf_error("plant.urdf", "plant.urdf", e))?;
            if own.joints.len() != n {
                return Err(invalid(
                    "plant.urdf",
                    format!(
                        "its chain to `{tip}` has {} movable joints, the robot ([robot] urdf) {n}",
                        own.joints.len()
                    ),
                ));
            }
            &own
        }
    };
    non_negative("plant.payload", p.payload)?;
    positive("plant.mass_scale", p.mass_scale)?;
    let joint_values = |f: fn(&JointInfo) -> f64| urdf.joints.iter().map(f).collect::<Vec<_>>();
    let coulomb = per_joint("plant.coulomb", p.coulomb, n, || {
        joint_values(|j| j.friction)
    })?;
    let viscous = per_joint("plant.viscous", p.viscous, n, || {
        joint_values(|j| j.damping)
    })?;
    let plant_armature = per_joint("plant.armature", p.armature, n, || armature.to_vec())?;
    for (key, v) in [
        ("coulomb", &coulomb),
        ("viscous", &viscous),
        ("armature", &plant_armature),
    ] {
        for (i, &x) in v.iter().enumerate() {
            non_negative(&format!("plant.{key}[{i}]"), x)?;
        }
    }
    positive("plant.stick_velocity", p.stick_velocity)?;
    let mut chain = urdf.chain.clone();
    for (link, &a) in chain.links.iter_mut().zip(&plant_armature) {
        link.mass *= p.mass_scale;
        link.inertia = link.inertia.map(|row| row.map(|x| x * p.mass_scale));
        link.armature = a;
    }
    chain.add_tip_payload(p.payload);
    Ok(ChainSpec {
        chain,
        coulomb,
        viscous,
        stick_velocity: p.stick_velocity,
    })
}

// ---------------------------------------------------------------------------------------------
// Defaults sized by the URDF.

#[cfg(test)]
#[allow(clippy::approx_constant)] // 4-decimal values the configs hold, not approximations of π
mod tests {
    use super::*;
    use crate::config::robot::testing::*;

    #[test]
    fn plant_mismatch_knobs() {
        let c = resolve(&format!(
            "{PANDA}armature = [0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1]\n\
             [plant]\npayload = 2.0\nmass_scale = 1.5\ncoulomb = [1.0, 1.0, 1.0, 1.0, 0.1, 0.1, 0.1]\n\
             armature = [0.2, 0.2, 0.2, 0.2, 0.2, 0.2, 0.2]\n[feedforward]\nfriction = true\n"
        ))
        .unwrap();
        let (design, plant) = (&c.run.design.links, &c.run.plant.chain.links);
        assert_eq!(design[6].armature, 0.1);
        assert_eq!(plant[6].armature, 0.2);
        assert_eq!(plant[0].mass, 1.5 * design[0].mass);
        assert_eq!(plant[0].inertia[0][0], 1.5 * design[0].inertia[0][0]);
        let m7 = 1.5 * design[6].mass;
        assert!((plant[6].mass - (m7 + 2.0)).abs() < 1e-12);
        // The centre of mass moves toward the tip frame by the payload's share.
        let p = c.run.design.tip.translation;
        for (k, pk) in p.iter().enumerate() {
            let com = (m7 * design[6].com[k] + 2.0 * pk) / (m7 + 2.0);
            assert!((plant[6].com[k] - com).abs() < 1e-12);
        }
        assert_eq!(c.run.plant.coulomb[4], 0.1);
        // The feed-forward uses the design model's friction (the URDF's: 0 for Panda).
        assert_eq!(c.run.spec.actuation.feedforward, Some(vec![0.0; 7]));
        // The point mass adds m |d|² − m d dᵀ about the new centre: the tensor stays symmetric
        // and its trace grows.
        let tr = |i: &[[f64; 3]; 3]| i[0][0] + i[1][1] + i[2][2];
        assert!(tr(&plant[6].inertia) > 1.5 * tr(&design[6].inertia));
        assert_eq!(plant[6].inertia[0][1], plant[6].inertia[1][0]);
    }

    #[test]
    fn lengths_are_checked_against_the_robot() {
        for (extra, field, why) in [
            (
                "[sliding]\neta = [1.0, 1.0, 1.0]",
                "sliding.eta",
                "3 values, the robot has 7 joints",
            ),
            ("armature = [0.1]", "robot.armature", "1 value, the robot has 7"),
            (
                "[pole_placement]\nalpha = [[100.0, 20.0]]",
                "pole_placement.alpha",
                "1 pair, the robot has 7 joints",
            ),
            (
                "[trajectory]\ncenter = [0.0, 0.0]",
                "trajectory.center",
                "2 values",
            ),
            (
                "[simulation]\ninitial_offset = [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]",
                "simulation.initial_offset",
                "7 values, expected 14",
            ),
            (
                "[simulation]\ntorque_limit = [1.0]",
                "simulation.torque_limit",
                "1 value",
            ),
            ("[plant]\ncoulomb = [1.0]", "plant.coulomb", "1 value"),
            (
                "[[disturbance]]\nkind = \"step\"\namplitude = [1.0, 0.0]",
                "disturbance[0].amplitude",
                "2 values, the robot has 7 joints",
            ),
            (
                "[trajectory]\nkind = \"waypoints\"\ntimes = [0.0, 1.0]\npositions = [[0.0], [0.0]]",
                "trajectory.positions[0]",
                "1 value, the robot has 7 joints",
            ),
        ] {
            let (f, msg) = refused(extra);
            assert_eq!(f, field, "{extra}: {msg}");
            assert!(msg.starts_with(&format!("{field}: ")) && msg.contains(why), "{msg}");
        }
    }

    #[test]
    fn ranges_are_the_arms_rules() {
        let seven = |x: &str| format!("[{}]", [x; 7].join(", "));
        for (extra, field, why) in [
            (
                format!("[sliding]\neta = {}", seven("2.0")),
                "sliding.eta[0]",
                "not in (0, 2)",
            ),
            (
                format!("[sliding]\nxi0 = {}", seven("1.0")),
                "sliding.xi0[0]",
                "unit circle",
            ),
            (
                format!("[sliding]\ns0 = {}", seven("0.0")),
                "sliding.s0[0]",
                "Hurwitz",
            ),
            (
                format!("[sliding]\nq = {}", seven("-1.0")),
                "sliding.q[0]",
                "≥ 0",
            ),
            (
                format!("[pole_placement]\nlambda = {}", seven("0.0")),
                "pole_placement.lambda[0]",
                "nonzero",
            ),
            (
                format!("[pole_placement]\nalpha = {}", seven("[100.0, -20.0]")),
                "pole_placement.alpha[0][1]",
                "Hurwitz",
            ),
            (
                "[sliding]\nsample_period = 0.0105".into(),
                "sliding.sample_period",
                "whole multiple",
            ),
            (
                "[simulation]\nduration = 0.0".into(),
                "simulation.duration",
                "> 0",
            ),
            (
                format!("[simulation]\ntorque_limit = {}", seven("0.0")),
                "simulation.torque_limit[0]",
                "> 0",
            ),
            (
                "[simulation]\nmax_angle_error = 0.01".into(),
                "simulation.initial_offset[0]",
                "max_angle_error",
            ),
            ("[plant]\npayload = -1.0".into(), "plant.payload", "≥ 0"),
            ("[plant]\nmass_scale = 0.0".into(), "plant.mass_scale", "> 0"),
            (
                format!("[plant]\nviscous = {}", seven("-0.1")),
                "plant.viscous[0]",
                "≥ 0",
            ),
            (
                format!("[trajectory]\nperiod = {}", seven("0.0")),
                "trajectory.period[0]",
                "> 0",
            ),
            (
                format!("[trajectory]\nphase = {}", seven("nan")),
                "trajectory.phase[0]",
                "not a finite number",
            ),
            ("gravity = [0.0, 0.0, inf]".into(), "robot.gravity[2]", "finite"),
            ("[scenario]\nname = \"a/b\"".into(), "scenario.name", "must not contain"),
            (
                "[trajectory]\ntimes = [0.0, 1.0]".into(),
                "trajectory.times",
                "not a key of kind = \"joint_sine\"",
            ),
            (
                "[trajectory]\nkind = \"waypoints\"".into(),
                "trajectory.times",
                "required",
            ),
            (
                format!(
                    "[trajectory]\nkind = \"waypoints\"\ntimes = [0.0, 0.0]\npositions = [{0}, {0}]",
                    seven("0.0")
                ),
                "trajectory.times[1]",
                "increase strictly",
            ),
            (
                "[[disturbance]]\nkind = \"pulse\"\namplitude = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]"
                    .into(),
                "disturbance[0].end",
                "finite end",
            ),
        ] {
            let (f, msg) = refused(&extra);
            assert_eq!(f, field, "{extra}: {msg}");
            assert!(msg.contains(why), "{extra}: `{msg}` lacks `{why}`");
        }
    }

    #[test]
    fn parse_errors_name_the_key_as_for_the_arm() {
        for (extra, key, hint) in [
            (
                "[sliding]\netta = [1.0]",
                "sliding.etta",
                "did you mean `eta`?",
            ),
            ("[model]\nm = [1.0, 1.0]", "model", "unknown key `model`"),
            (
                "[trajectory]\nkind = \"circle\"",
                "trajectory.kind",
                "unknown value `circle` (expected `joint_sine` or `waypoints`)",
            ),
            (
                "[pole_placement]\nalpha = [[100.0, 20.0], [100.0, 20.0, 1.0]]",
                "pole_placement.alpha[1]",
                "invalid length 3, expected an array of length 2",
            ),
            (
                "[plant]\npayload = \"heavy\"",
                "plant.payload",
                "invalid type",
            ),
        ] {
            let e = resolve(&format!("{PANDA}{extra}")).unwrap_err();
            assert!(matches!(e, ConfigError::Parse { .. }), "{e:?}");
            assert_eq!(e.field(), Some(key), "{extra}: {e}");
            assert!(e.to_string().contains(hint), "{extra}: {e}");
        }
        let e = resolve("[robot]\nurdf = \"panda.urdf\"\n").unwrap_err();
        assert!(e.to_string().contains("missing field `tip`"), "{e}");
    }

    #[test]
    fn urdf_errors_name_robot_urdf_or_robot_tip() {
        let e = resolve("[robot]\nurdf = \"panda.urdf\"\ntip = \"hand\"").unwrap_err();
        assert_eq!(e.field(), Some("robot.tip"), "{e}");
        assert!(
            e.to_string().contains("tip link \"hand\" is not defined"),
            "{e}"
        );
        let e = resolve("[robot]\nurdf = \"nonexistent.urdf\"\ntip = \"a\"").unwrap_err();
        assert_eq!(e.field(), Some("robot.urdf"), "{e}");
        assert!(e.to_string().contains("cannot read"), "{e}");
        let (f, msg) = refused("[plant]\nurdf = \"ur5.urdf\"");
        assert_eq!(f, "plant.urdf", "{msg}");
    }

    #[test]
    fn trajectory_past_a_limit_names_joint_time_and_amount() {
        // Joint 4's upper limit is −0.0698 rad; a sine about −0.2 rad of amplitude 0.3 crosses it
        // where sin(2π t / 6) = 0.434, first at t = 6 asin(0.434)/(2π) = 0.4287 s, by up to
        // 0.1698 rad.
        let (f, msg) = refused("[trajectory]\ncenter = [0.0, 0.0, 0.0, -0.2, 0.0, 1.8675, 0.0]");
        assert_eq!(f, "trajectory");
        let t = 6.0 * ((0.2f64 - 0.0698) / 0.3002).asin() / (2.0 * std::f64::consts::PI);
        assert!(
            msg.contains("joint 4 `panda_joint4`")
                && msg.contains(&format!("at t = {t:.6} s"))
                && msg.contains("above the upper limit -0.0698 rad by up to 0.1700")
                && msg.contains("over the duration 20 s"),
            "{msg} (t = {t})"
        );
        // Velocity: 1.0 rad · 2π / 2 s = 3.14 rad/s against joint 1's 2.175.
        let (f, msg) = refused(
            "[trajectory]\namplitude = [1.0, 0.3, 0.3, 0.3, 0.3, 0.3, 0.3]\n\
             period = [2.0, 7.3, 6.7, 6.0, 5.3, 4.7, 4.0]",
        );
        assert_eq!(f, "trajectory");
        assert!(
            msg.contains("joint 1 `panda_joint1` at t = 0.000000 s")
                && msg.contains("speed exceeds the velocity limit 2.175 rad/s by up to 0.966593"),
            "{msg}"
        );
        // A shorter run does not reach the crossing.
        resolve(&format!(
            "{PANDA}[trajectory]\ncenter = [0.0, 0.0, 0.0, -0.2, 0.0, 1.8675, 0.0]\n\
             [simulation]\nduration = 0.4"
        ))
        .unwrap();
    }
}

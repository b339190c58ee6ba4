//! The config of a run on a serial robot described by a URDF (issue 11): a TOML file with a
//! `[robot]` table ([`RobotConfig`]); [`RunConfig`] loads either kind of config.
//!
//! Sections (every key optional except `[robot] urdf` and `tip`; unknown keys are refused with
//! the nearest valid one, as for the arm). "Per joint" means an array of n values in chain order
//! root → tip, n the number of movable joints of the URDF chain; units are those of each joint
//! (rad, rad/s, N·m for a revolute joint; m, m/s, N for a prismatic one).
//! - `[robot]`: `urdf` (the file, relative to the config file's directory), `tip` (the link the
//!   chain ends at), `gravity` (root frame, m/s², default (0, 0, −9.81)), `armature` (per joint,
//!   default 0): the design model the gains come from; `coulomb` (per joint, default the URDF
//!   `<dynamics friction>`): its Coulomb friction, for the feed-forward only.
//! - `[scenario]`: `name` (default: the URDF's robot name), `path` (`"numeric"`, the default;
//!   `"generated"`: the controller the binary has compiled in for a robot with the same
//!   kinematics; the binary refuses it for any other robot).
//! - `[trajectory]`: `kind = "joint_sine"` with `center`, `amplitude`, `period`, `phase` (per
//!   joint), or `kind = "waypoints"` with `times` (k values, s) and `positions` (k rows of n).
//!   The joint sine's defaults ([`default_sine`]) stay inside the URDF limits: center mid-range,
//!   amplitude 20 % of the half-range capped so that the peak speed is at most half the velocity
//!   limit, periods from 8 s at the base to 4 s at the tip, phase 0.
//! - `[pole_placement]`: `lambda` (per joint, default 1), `alpha` (per joint a pair [α0, α1],
//!   default [100, 20]: a double pole at −10 1/s).
//! - `[sliding]`: `law` (default `"discrete"`), `s0`, `q`, `k`, `boundary_layer`, `eta`, `xi0`
//!   (per joint) and `sample_period`. Defaults are the arm's (s0 = 10, k = 10, no boundary
//!   layer, η = 1, ξ0 = −0.9, Ts = 0.01 s) except q, sized from the URDF effort limits
//!   ([`default_q`]): q_i = 5 % of effort_i, as the paper's q = 1 N·m against 20 N·m motors
//!   (1 where the URDF gives no effort limit).
//! - `[plant]`, the simulated robot: `urdf` (another URDF of the robot, same tip and number of
//!   joints; default `[robot] urdf`), `payload` (a point mass at the tip frame's origin, kg,
//!   default 0), `mass_scale` (on every link's mass and inertia, default 1), `coulomb` and
//!   `viscous` (per joint; default the URDF `<dynamics friction damping>`), `armature` (per
//!   joint, default `[robot] armature`), `stick_velocity` (Karnopp band, default 0.001).
//! - `[feedforward] friction`: add the design model's Coulomb friction F̂ sgn q̇* (F̂ =
//!   `[robot] coulomb`) to τ.
//! - `[simulation]`: `duration` (20 s), `step` (0.1 ms), `control_period` (1 ms),
//!   `initial_offset` (2n values x(0) − x*(0); default −0.05, +0.1, −0.05, … on the positions, 0
//!   on the rates), `torque_limit` (per joint; default the URDF effort limits, `inf` for a joint
//!   without one), `max_angle_error` (1), `max_rate` (50).
//! - `[[disturbance]]`: as the arm's, with one amplitude per joint.
//!
//! Resolution ([`RobotConfig::from_toml_str`]) loads the URDF (an error there is
//! `robot.urdf: <the URDF error>`, or `robot.tip` for an unknown tip), checks every array's
//! length against n (`sliding.eta: 3 values, the robot has 7 joints`), every range with the
//! arm's rules ([`super::validate`]), and the trajectory against the URDF position and velocity
//! limits over the simulated duration (the first violation, with joint, time and amount).

use super::law::SlidingGains;
use super::validate::{
    disturbance_component, finite, invalid, lambda_alpha, non_negative, positive, scenario_name,
    sliding_gains, timing,
};
use super::{exact, parse_toml, Config, ConfigError, DisturbanceKind, FeedforwardSection};
use super::{GainPath, LawKind, PolePlacementSection, SimulationSection, SlidingSection};
use crate::baseline::Baseline;
use crate::gains::{GainError, GainSource};
use crate::law::{Law, LawError, Precision};
use crate::numeric_source::NumericSource;
use crate::robot::{JointDisturbance, JointTrajectory, PlantSpec, RobotRun};
use serde::Deserialize;
use std::path::{Path, PathBuf};
use tvsmc_core::chain::{JointKind, Link, SerialChain};
use tvsmc_core::limits::{first_violation, Bound, JointLimits};
use tvsmc_core::placement::Design;
use tvsmc_core::reference::JointSine;
use tvsmc_core::waypoints::{WaypointError, Waypoints};
use tvsmc_urdf::{JointInfo, Options, Robot, UrdfError};

/// A config of either kind: the paper's arm or a URDF robot (a `[robot]` table).
#[derive(Clone, Debug, PartialEq)]
pub enum RunConfig {
    Arm(Box<Config>),
    Robot(Box<RobotConfig>),
}

/// Why [`RunConfig::load`] failed.
#[derive(Debug, thiserror::Error)]
pub enum LoadError {
    /// The file cannot be read.
    #[error("cannot read the file: {0}")]
    Read(#[from] std::io::Error),
    /// It does not parse, resolve or validate.
    #[error(transparent)]
    Config(#[from] ConfigError),
}

impl RunConfig {
    /// Parses and validates `text`: a robot config when it has a `[robot]` table (relative paths
    /// from `dir`), else the arm's config, parsed exactly as [`Config::parse_and_validate`].
    pub fn parse(text: &str, dir: &Path) -> Result<RunConfig, ConfigError> {
        let is_robot = toml::from_str::<toml::Table>(text).is_ok_and(|t| t.contains_key("robot"));
        Ok(if is_robot {
            RunConfig::Robot(Box::new(RobotConfig::from_toml_str(text, dir)?))
        } else {
            RunConfig::Arm(Box::new(Config::parse_and_validate(text)?))
        })
    }

    /// Reads, parses and validates the config file `path`.
    pub fn load(path: &Path) -> Result<RunConfig, LoadError> {
        let text = std::fs::read_to_string(path)?;
        let dir = path.parent().unwrap_or(Path::new(""));
        Ok(Self::parse(&text, dir)?)
    }
}

// ---------------------------------------------------------------------------------------------
// The schema, as written.

/// A robot config file, as written (every per-joint array optional: its default depends on the
/// URDF).
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotFile {
    pub robot: RobotSection,
    #[serde(default)]
    pub scenario: RobotScenarioSection,
    #[serde(default)]
    pub trajectory: JointTrajectorySection,
    #[serde(default)]
    pub pole_placement: JointPolePlacementSection,
    #[serde(default)]
    pub sliding: JointSlidingSection,
    #[serde(default)]
    pub plant: RobotPlantSection,
    #[serde(default)]
    pub feedforward: FeedforwardSection,
    #[serde(default)]
    pub simulation: RobotSimulationSection,
    #[serde(default)]
    pub disturbance: Vec<JointDisturbanceComponent>,
    /// `[study]`: the perturbation ranges of `tvsmc study`.
    #[serde(default)]
    pub study: super::study::Ranges,
}

/// `[robot]`: the design model.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct RobotSection {
    /// The URDF file, relative to the config file's directory.
    pub urdf: PathBuf,
    /// The link the chain ends at.
    pub tip: String,
    /// m/s², root frame.
    #[serde(default = "default_gravity", deserialize_with = "exact::array")]
    pub gravity: [f64; 3],
    /// Per joint, kg·m² (kg for prismatic); default 0.
    #[serde(default)]
    pub armature: Option<Vec<f64>>,
    /// The design model's Coulomb friction per joint, N·m (N), used by `[feedforward] friction`
    /// only; default the URDF `<dynamics friction>`.
    #[serde(default)]
    pub coulomb: Option<Vec<f64>>,
}

fn default_gravity() -> [f64; 3] {
    Options::default().gravity
}

/// `[scenario]` of a robot run.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobotScenarioSection {
    /// Default: the URDF's robot name (`"robot"` if that is not a plain file name).
    pub name: Option<String>,
    /// `"numeric"` (the default; `"generated"` is refused: not compiled in for URDF robots yet).
    pub path: Option<GainPath>,
}

/// Which joint trajectory.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum JointTrajectoryKind {
    #[default]
    JointSine,
    Waypoints,
}

/// `[trajectory]` of a robot run: the keys of both kinds (those of the other kind are refused).
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct JointTrajectorySection {
    pub kind: JointTrajectoryKind,
    pub center: Option<Vec<f64>>,
    pub amplitude: Option<Vec<f64>>,
    pub period: Option<Vec<f64>>,
    pub phase: Option<Vec<f64>>,
    pub times: Option<Vec<f64>>,
    pub positions: Option<Vec<Vec<f64>>>,
}

/// A pair [α0, α1], exactly two numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pair(pub [f64; 2]);

impl<'de> Deserialize<'de> for Pair {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        exact::array(d).map(Pair)
    }
}

/// `[pole_placement]`, per joint.
#[derive(Clone, Debug, Default, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct JointPolePlacementSection {
    pub lambda: Option<Vec<f64>>,
    pub alpha: Option<Vec<Pair>>,
}

/// `[sliding]`, per joint.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct JointSlidingSection {
    pub law: LawKind,
    pub s0: Option<Vec<f64>>,
    pub q: Option<Vec<f64>>,
    pub k: Option<Vec<f64>>,
    pub boundary_layer: Option<Vec<f64>>,
    pub eta: Option<Vec<f64>>,
    pub xi0: Option<Vec<f64>>,
    pub sample_period: f64,
}

impl Default for JointSlidingSection {
    fn default() -> Self {
        Self {
            law: LawKind::Discrete,
            s0: None,
            q: None,
            k: None,
            boundary_layer: None,
            eta: None,
            xi0: None,
            sample_period: SlidingSection::default().sample_period,
        }
    }
}

/// `[plant]`: the simulated robot.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobotPlantSection {
    /// Another URDF (relative to the config file); default `[robot] urdf`.
    pub urdf: Option<PathBuf>,
    /// kg at the tip frame's origin.
    pub payload: f64,
    /// On every link's mass and inertia.
    pub mass_scale: f64,
    pub coulomb: Option<Vec<f64>>,
    pub viscous: Option<Vec<f64>>,
    pub armature: Option<Vec<f64>>,
    /// rad/s or m/s.
    pub stick_velocity: f64,
}

impl Default for RobotPlantSection {
    fn default() -> Self {
        Self {
            urdf: None,
            payload: 0.0,
            mass_scale: 1.0,
            coulomb: None,
            viscous: None,
            armature: None,
            stick_velocity: SimulationSection::default().stick_velocity,
        }
    }
}

/// `[simulation]` of a robot run.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct RobotSimulationSection {
    pub duration: f64,
    pub step: f64,
    pub control_period: f64,
    /// 2n values.
    pub initial_offset: Option<Vec<f64>>,
    pub torque_limit: Option<Vec<f64>>,
    pub max_angle_error: f64,
    pub max_rate: f64,
}

impl Default for RobotSimulationSection {
    fn default() -> Self {
        let a = SimulationSection::default();
        Self {
            duration: a.duration,
            step: a.step,
            control_period: a.control_period,
            initial_offset: None,
            torque_limit: None,
            max_angle_error: a.max_angle_error,
            max_rate: a.max_rate,
        }
    }
}

/// One `[[disturbance]]` component with one amplitude per joint.
#[derive(Clone, Debug, PartialEq, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointDisturbanceComponent {
    pub kind: DisturbanceKind,
    pub amplitude: Vec<f64>,
    #[serde(default)]
    pub start: f64,
    #[serde(default = "super::infinity")]
    pub end: f64,
    #[serde(default)]
    pub frequency: f64,
    #[serde(default)]
    pub phase: f64,
}

// ---------------------------------------------------------------------------------------------
// The resolved config.

/// A robot config, resolved against its URDF and validated.
#[derive(Clone, Debug, PartialEq)]
pub struct RobotConfig {
    /// The `[robot]` URDF file, as resolved from the config's directory.
    pub urdf: PathBuf,
    /// `<robot name>`, the root link and the tip link.
    pub robot_name: String,
    pub root: String,
    pub tip: String,
    /// The `[robot]` URDF's joints (limits, dynamics), chain order.
    pub joints: Vec<JointInfo>,
    /// What the simulator needs.
    pub run: RobotRun,
    /// λ_i, per joint.
    pub lambda: Vec<f64>,
    /// [α0, α1] per joint.
    pub alpha: Vec<[f64; 2]>,
    pub sliding: JointSliding,
    /// `[scenario] path`: which path computes the gains (default numeric; the generated path
    /// is the controller compiled into the binary for a robot of the same kinematics).
    pub path: GainPath,
    /// `[study]`: the perturbation ranges of `tvsmc study`.
    pub study: super::study::Ranges,
}

/// `[sliding]` resolved: one value per joint.
#[derive(Clone, Debug, PartialEq)]
pub struct JointSliding {
    pub law: LawKind,
    pub s0: Vec<f64>,
    pub q: Vec<f64>,
    pub k: Vec<f64>,
    pub boundary_layer: Vec<f64>,
    pub eta: Vec<f64>,
    pub xi0: Vec<f64>,
    pub sample_period: f64,
}

impl JointSliding {
    fn gains(&self) -> SlidingGains<'_> {
        SlidingGains {
            law: self.law,
            s0: &self.s0,
            q: &self.q,
            k: &self.k,
            boundary_layer: &self.boundary_layer,
            eta: &self.eta,
            xi0: &self.xi0,
            sample_period: self.sample_period,
        }
    }
}

/// The numeric gain source of a robot run.
pub type RobotSource = NumericSource<SerialChain<f64>, JointTrajectory>;

impl RobotConfig {
    /// Parses `text`, loads the URDF(s) (paths relative to `dir`), fills the defaults and
    /// validates everything (module doc).
    pub fn from_toml_str(text: &str, dir: &Path) -> Result<RobotConfig, ConfigError> {
        parse_toml::<RobotFile>(text)?.resolve(dir)
    }

    /// Number of joints n.
    pub fn dof(&self) -> usize {
        self.joints.len()
    }

    /// The pole-placement design (12).
    pub fn design(&self) -> Design<f64> {
        Design {
            lambda: self.lambda.clone(),
            alpha: self.alpha.iter().map(|a| a.to_vec()).collect(),
        }
    }

    /// The law `[sliding] law` asks for, one channel per joint.
    pub fn law(&self) -> Result<Box<dyn Law>, LawError> {
        self.sliding
            .gains()
            .law_in(&self.alpha, Precision::F64, |kind| {
                Box::new(Baseline::new(
                    kind,
                    self.model(),
                    self.reference().clone(),
                    &self.alpha,
                ))
            })
    }

    /// The design model's dynamics.
    pub fn model(&self) -> SerialChain<f64> {
        self.run.design.model::<f64>()
    }

    /// The joint reference q*(t).
    pub fn reference(&self) -> &JointTrajectory {
        &self.run.reference
    }

    /// The horizon the trajectory was checked over: the simulated duration, s.
    pub fn horizon(&self) -> f64 {
        self.run.duration
    }

    /// The numeric gain source (STEP 1 at t = 0, which must give μ = (2, …, 2)).
    pub fn gain_source(&self) -> Result<RobotSource, GainError> {
        NumericSource::mechanical(self.model(), self.reference().clone(), &self.design(), 0.0)
    }

    /// [`RobotConfig::gain_source`] behind the trait object the run loops take (made here, so
    /// that the trait's methods are compiled once, in this crate).
    pub fn boxed_gain_source(&self) -> Result<Box<dyn GainSource + Sync>, GainError> {
        Ok(Box::new(self.gain_source()?))
    }
}

/// `k value(s)`.
fn values(k: usize) -> String {
    if k == 1 {
        "1 value".into()
    } else {
        format!("{k} values")
    }
}

/// `got` values given for `field`, which needs one per joint.
fn length(field: &str, got: usize, n: usize) -> Result<(), ConfigError> {
    if got == n {
        Ok(())
    } else {
        Err(invalid(
            field,
            format!("{}, the robot has {n} joints", values(got)),
        ))
    }
}

/// `v` if given with n entries, else `default`; each entry finite.
fn per_joint(
    field: &str,
    v: Option<Vec<f64>>,
    n: usize,
    default: impl FnOnce() -> Vec<f64>,
) -> Result<Vec<f64>, ConfigError> {
    let Some(v) = v else {
        return Ok(default());
    };
    length(field, v.len(), n)?;
    for (i, &x) in v.iter().enumerate() {
        finite(&format!("{field}[{i}]"), x)?;
    }
    Ok(v)
}

/// A URDF error as the error of `[robot] urdf` (`field`), or of `[robot] tip` for an unknown tip.
fn urdf_error(field: &str, tip_field: &str, e: UrdfError) -> ConfigError {
    let inner = match &e {
        UrdfError::File { error, .. } => error.as_ref(),
        e => e,
    };
    let field = if matches!(inner, UrdfError::TipNotFound { .. }) {
        tip_field
    } else {
        field
    };
    invalid(field, e.to_string())
}

/// Units of a joint's position, velocity and effort.
fn units(kind: JointKind) -> [&'static str; 3] {
    match kind {
        JointKind::Revolute => ["rad", "rad/s", "N·m"],
        JointKind::Prismatic => ["m", "m/s", "N"],
    }
}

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
        }
    }

    /// [`resolve`](Self::resolve) with the `[robot]` URDF parsed into `robot` (from the file
    /// `urdf`).
    fn resolve_robot(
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
            simulation: sim,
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
        let sliding = JointSliding {
            law: s.law,
            s0: per_joint("sliding.s0", s.s0, n, || vec![d.s0[0]; n])?,
            q: per_joint("sliding.q", s.q, n, || default_q(joints))?,
            k: per_joint("sliding.k", s.k, n, || vec![d.k[0]; n])?,
            boundary_layer: per_joint("sliding.boundary_layer", s.boundary_layer, n, || {
                vec![0.0; n]
            })?,
            eta: per_joint("sliding.eta", s.eta, n, || vec![d.eta[0]; n])?,
            xi0: per_joint("sliding.xi0", s.xi0, n, || vec![d.xi0[0]; n])?,
            sample_period: s.sample_period,
        };
        sliding_gains(&sliding.gains(), &alpha)?;

        timing(
            sim.duration,
            sim.step,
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
        for (i, j) in joints.iter().enumerate() {
            let x = initial_offset[i];
            if x.abs() > sim.max_angle_error {
                let unit = units(j.kind)[0];
                return Err(invalid(
                    format!("simulation.initial_offset[{i}]"),
                    format!(
                        "|{x}| {unit} exceeds simulation.max_angle_error = {} {unit}: the run \
                         would stop at t = 0",
                        sim.max_angle_error
                    ),
                ));
            }
        }

        let plant = resolve_plant(plant, dir, &r.tip, &options, &robot, &armature)?;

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
                name,
                joints: joints.iter().map(|j| j.name.clone()).collect(),
                design,
                plant,
                reference,
                friction_feedforward: feedforward.friction.then_some(coulomb),
                torque_limit,
                duration: sim.duration,
                step: sim.step,
                control_period: sim.control_period,
                initial_offset,
                max_angle_error: sim.max_angle_error,
                max_rate: sim.max_rate,
                disturbance,
            },
            joints: robot.joints,
            lambda,
            alpha,
            sliding,
            path: scenario.path.unwrap_or(GainPath::Numeric),
            study,
        })
    }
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
) -> Result<PlantSpec, ConfigError> {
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
    Ok(PlantSpec {
        chain,
        coulomb,
        viscous,
        stick_velocity: p.stick_velocity,
    })
}

// ---------------------------------------------------------------------------------------------
// Defaults sized by the URDF.

/// The position range assumed for a joint without both limits, as a half-range: π rad (a turn)
/// for a revolute joint, 0.5 m for a prismatic one.
fn free_half_range(kind: JointKind) -> f64 {
    match kind {
        JointKind::Revolute => std::f64::consts::PI,
        JointKind::Prismatic => 0.5,
    }
}

/// `x` rounded to 4 decimals.
fn round4(x: f64) -> f64 {
    (x * 1e4).round() / 1e4
}

/// (center, half-range) of a joint's position limits; a joint without both limits is centred
/// inside the one it has (or at 0) with [`free_half_range`].
fn range(j: &JointInfo) -> (f64, f64) {
    let free = free_half_range(j.kind);
    match (j.lower, j.upper) {
        (Some(lo), Some(hi)) => {
            let (c, h) = (0.5 * (lo + hi), 0.5 * (hi - lo));
            let r = round4(c);
            // Round the centre only where that keeps the sine well inside.
            let c = if (r - c).abs() <= 0.1 * h { r } else { c };
            (c, h)
        }
        (Some(lo), None) => (lo + free, free),
        (None, Some(hi)) => (hi - free, free),
        (None, None) => (0.0, free),
    }
}

/// The default joint sine: center mid-range, periods 8 s (base) to 4 s (tip) in steps rounded
/// to 0.1 s, phase 0, amplitude by [`default_amplitude`].
pub fn default_sine(joints: &[JointInfo]) -> JointSine<f64> {
    let n = joints.len();
    let period: Vec<f64> = (0..n)
        .map(|i| {
            if n == 1 {
                6.0
            } else {
                (80.0 - 40.0 * i as f64 / (n - 1) as f64).round() / 10.0
            }
        })
        .collect();
    JointSine {
        center: joints.iter().map(|j| range(j).0).collect(),
        amplitude: default_amplitude(joints, &period),
        period,
        phase: vec![0.0; n],
    }
}

/// 20 % of each joint's half-range, capped so that the peak speed 2π a / period is at most half
/// the velocity limit; rounded down to 4 decimals.
pub fn default_amplitude(joints: &[JointInfo], period: &[f64]) -> Vec<f64> {
    joints
        .iter()
        .zip(period)
        .map(|(j, &p)| {
            let mut a = 0.2 * range(j).1;
            if let Some(v) = j.velocity {
                a = a.min(0.5 * v * p / (2.0 * std::f64::consts::PI));
            }
            (a * 1e4).floor() / 1e4
        })
        .collect()
}

/// The rule for the switching gain q of (35): 5 % of each joint's effort limit (the paper's
/// q = 1 N·m against 20 N·m motors), 1 where the URDF gives no effort limit (or 0).
pub fn default_q(joints: &[JointInfo]) -> Vec<f64> {
    joints
        .iter()
        .map(|j| match j.effort {
            Some(e) if e > 0.0 => round4(0.05 * e),
            _ => 1.0,
        })
        .collect()
}

/// The URDF effort limits as torque limits, `inf` for a joint without one (or with 0, which
/// URDF files write for "unspecified"); `None` when no joint has one.
pub fn default_torque_limit(joints: &[JointInfo]) -> Option<Vec<f64>> {
    let l: Vec<f64> = joints
        .iter()
        .map(|j| j.effort.filter(|&e| e > 0.0).unwrap_or(f64::INFINITY))
        .collect();
    l.iter().any(|x| x.is_finite()).then_some(l)
}

/// x(0) − x*(0): the arm's (−0.05, +0.1) repeated over the positions, rates 0.
pub fn default_initial_offset(n: usize) -> Vec<f64> {
    (0..2 * n)
        .map(|k| match k {
            k if k >= n => 0.0,
            k if k % 2 == 0 => -0.05,
            _ => 0.1,
        })
        .collect()
}

// ---------------------------------------------------------------------------------------------
// The default config of a robot, as commented TOML.

/// `[a, b, …]` with each number in shortest round-trip form (`inf` for infinity).
fn list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|x| format!("{x:?}")).collect();
    format!("[{}]", items.join(", "))
}

/// A TOML basic string.
fn quoted(s: &str) -> String {
    let mut q = String::from("\"");
    for c in s.chars() {
        match c {
            '"' => q.push_str("\\\""),
            '\\' => q.push_str("\\\\"),
            c if c.is_control() => q.push_str(&format!("\\u{:04X}", c as u32)),
            c => q.push(c),
        }
    }
    q.push('"');
    q
}

/// The full default config of a run on `robot` (parsed from the file `urdf`, as the config is to
/// name it), commented with units and the rule behind every default: what `tvsmc config --robot`
/// prints. It resolves to the same run as a config holding only `[robot] urdf` and `tip`
/// (tested); an error is a default that does not validate for this robot.
pub fn robot_config_text(urdf: &str, robot: &Robot) -> Result<String, ConfigError> {
    let minimal = format!(
        "[robot]\nurdf = {}\ntip = {}\n",
        quoted(urdf),
        quoted(&robot.tip)
    );
    let c = parse_toml::<RobotFile>(&minimal)?.resolve_robot(
        robot.clone(),
        urdf.into(),
        Path::new(""),
    )?;
    let (run, joints, n) = (&c.run, &c.joints, c.dof());
    let JointTrajectory::Sine(sine) = &run.reference else {
        unreachable!("the default trajectory is a joint sine")
    };
    let per_link =
        |f: fn(&Link) -> f64| list(&run.plant.chain.links.iter().map(f).collect::<Vec<_>>());
    let design_armature: Vec<f64> = run.design.links.iter().map(|l| l.armature).collect();
    let friction: Vec<f64> = joints.iter().map(|j| j.friction).collect();
    let alpha: Vec<String> = c.alpha.iter().map(|a| list(a)).collect();
    let limit = run
        .torque_limit
        .clone()
        .unwrap_or_else(|| vec![f64::INFINITY; n]);
    let sl = &c.sliding;
    let mut o = format!(
        "# tvsmc configuration for the robot {} ({urdf}): the chain {} -> {}, {n} joints.\n\
         # Every key except [robot] urdf and tip is optional; a missing key takes the value shown\n\
         # here, derived from the URDF by the rule in its comment. Unknown keys are errors.\n\
         # Per-joint values are arrays in chain order (root -> tip); units are those of each joint:\n\
         # rad, rad/s, N m for a revolute joint, m, m/s, N for a prismatic one. The joints:\n",
        quoted(&c.robot_name),
        c.root,
        c.tip
    );
    for (i, j) in joints.iter().enumerate() {
        let [pos, vel, eff] = units(j.kind).map(|u| u.replace('·', " "));
        let opt = |x: Option<f64>| x.map_or("none".into(), |x| format!("{x}"));
        let kind = match j.kind {
            JointKind::Revolute => "revolute",
            JointKind::Prismatic => "prismatic",
        };
        o.push_str(&format!(
            "#   {:>2} {:<24} {kind:<9} position [{}, {}] {pos}, velocity {} {vel}, effort {} {eff}\n",
            i + 1,
            j.name,
            opt(j.lower),
            opt(j.upper),
            opt(j.velocity),
            opt(j.effort),
        ));
    }
    let sections: [(&str, Vec<(String, String)>); 8] = [
        (
            "[robot]                          # the design model the gains come from",
            vec![
                (format!("urdf = {}", quoted(urdf)), "the URDF, relative to this file's directory (as given to tvsmc config --robot)".into()),
                (format!("tip = {}", quoted(&c.tip)), "the chain runs from the root link to this link".into()),
                (format!("gravity = {}", list(&run.design.gravity)), "m/s^2, in the root frame".into()),
                (
                    format!("armature = {}", list(&design_armature)),
                    "reflected rotor inertia added to M's diagonal, kg m^2 (kg if prismatic)".into(),
                ),
                (
                    format!("coulomb = {}", list(&friction)),
                    "the model's Coulomb friction, N m, for [feedforward] only: the URDF <dynamics friction>".into(),
                ),
            ],
        ),
        (
            "[scenario]",
            vec![
                (format!("name = {}", quoted(&run.name)), "scenario name (output directory name)".into()),
                (
                    "path = \"numeric\"".into(),
                    "gains by dual numbers at run time; \"generated\": the controller compiled into tvsmc for this robot (Panda and UR5 ship)".into(),
                ),
            ],
        ),
        (
            "[trajectory]                     # q*_i(t) = center_i + amplitude_i sin(2 pi t / period_i + phase_i)",
            vec![
                ("kind = \"joint_sine\"".into(), "or \"waypoints\" (times, positions: below)".into()),
                (
                    format!("center = {}", list(&sine.center)),
                    "mid-range of each joint's <limit lower upper> (0 without limits)".into(),
                ),
                (
                    format!("amplitude = {}", list(&sine.amplitude)),
                    "20 % of the half-range (a turn if unlimited), at most so that the peak speed is half the velocity limit".into(),
                ),
                (format!("period = {}", list(&sine.period)), "s, from 8 s at the base to 4 s at the tip".into()),
                (format!("phase = {}", list(&sine.phase)), "rad".into()),
            ],
        ),
        (
            "[pole_placement]                 # (9), (12): alpha^i(p) = p^2 + alpha1 p + alpha0",
            vec![
                (format!("lambda = {}", list(&c.lambda)), "lambda_i, nonzero".into()),
                (
                    format!("alpha = [{}]", alpha.join(", ")),
                    "[alpha0 (1/s^2), alpha1 (1/s)] per joint: a double pole at -10 1/s".into(),
                ),
            ],
        ),
        (
            "[sliding]",
            vec![
                (
                    "law = \"discrete\"".into(),
                    "\"none\" (pole placement only), \"continuous\" (33)-(41), \"discrete\" (42)-(52)".into(),
                ),
                (format!("s0 = {}", list(&sl.s0)), "continuous surface s(p) = p + s0, 1/s".into()),
                (
                    format!("q = {}", list(&sl.q)),
                    "continuous switching gain of (35): 5 % of each effort limit (the paper: 1 N m for 20 N m), 1 without".into(),
                ),
                (format!("k = {}", list(&sl.k)), "continuous proportional reaching gain of (35), 1/s".into()),
                (
                    format!("boundary_layer = {}", list(&sl.boundary_layer)),
                    "width phi of sat(sigma/phi) replacing sgn(sigma); 0 = off".into(),
                ),
                (format!("eta = {}", list(&sl.eta)), "discrete reaching gain of (46), in (0, 2)".into()),
                (format!("xi0 = {}", list(&sl.xi0)), "discrete surface xi(z) = z + xi0, |xi0| < 1".into()),
                (
                    format!("sample_period = {:?}", sl.sample_period),
                    "Ts of the discrete law, s; a multiple of control_period".into(),
                ),
            ],
        ),
        (
            "[plant]                          # the simulated robot: the same URDF, with these mismatches\n\
             # urdf = \"other.urdf\"            # another URDF of the robot (same tip, same number of joints)",
            vec![
                ("payload = 0.0".into(), "kg, a point mass at the tip frame's origin".into()),
                ("mass_scale = 1.0".into(), "scale on every link's mass and inertia".into()),
                (
                    format!("coulomb = {}", list(&run.plant.coulomb)),
                    "Coulomb friction, N m (Karnopp stick-slip): the URDF <dynamics friction>".into(),
                ),
                (
                    format!("viscous = {}", list(&run.plant.viscous)),
                    "viscous friction, N m s/rad: the URDF <dynamics damping>".into(),
                ),
                (format!("armature = {}", per_link(|l| l.armature)), "kg m^2: [robot] armature".into()),
                (
                    format!("stick_velocity = {:?}", run.plant.stick_velocity),
                    "Karnopp zero-velocity band, rad/s".into(),
                ),
            ],
        ),
        (
            "[feedforward]",
            vec![(
                "friction = false".into(),
                "add the model's Coulomb friction F sgn(qd*) ([robot] coulomb) to tau".into(),
            )],
        ),
        (
            "[simulation]",
            vec![
                (
                    format!("duration = {:?}", run.duration),
                    "simulated time, s; the trajectory is checked against the limits over it".into(),
                ),
                (format!("step = {:?}", run.step), "RK4 integration step, s".into()),
                (
                    format!("control_period = {:?}", run.control_period),
                    "s (torque held between ticks); a multiple of step".into(),
                ),
                (
                    format!("initial_offset = {}", list(&run.initial_offset)),
                    "x(0) - x*(0): n positions, then n rates".into(),
                ),
                (
                    format!("torque_limit = {}", list(&limit)),
                    "|tau_i| limit, applied and counted: the URDF effort limits (inf: none)".into(),
                ),
                (
                    format!("max_angle_error = {:?}", run.max_angle_error),
                    "stop the run when |q_i - q*_i| exceeds this".into(),
                ),
                (format!("max_rate = {:?}", run.max_rate), "stop the run when |qd_i| exceeds this".into()),
            ],
        ),
    ];
    for (header, keys) in sections {
        o.push_str(&format!("\n{header}\n"));
        for (key_value, comment) in keys {
            // The comment at column 34, on the line before when the value is long.
            if key_value.chars().count() > 32 {
                o.push_str(&format!("# {comment}\n{key_value}\n"));
            } else {
                o.push_str(&format!("{key_value:<32} # {comment}\n"));
            }
        }
        if header.starts_with("[trajectory]") {
            let up: Vec<f64> = sine
                .center
                .iter()
                .zip(&sine.amplitude)
                .map(|(c, a)| round4(c + a))
                .collect();
            o.push_str(&format!(
                "# Waypoints instead: quintic segments through the positions (C2), at rest at the first\n\
                 # and last one, velocities at the others by the via-point rule (core::waypoints).\n\
                 # kind = \"waypoints\"\n\
                 # times = [0.0, 5.0, 10.0]       # s, strictly increasing\n\
                 # positions = [{0}, {1}, {0}]   # one row of {n} joint positions per time\n",
                list(&sine.center),
                list(&up),
            ));
        }
    }
    let mut amp = vec![0.0; n];
    amp[0] = 1.0;
    o.push_str(&format!(
        "\n# Input disturbance added to tau at the plant: the sum of any number of components, one\n\
         # amplitude per joint (kinds \"step\", \"pulse\", \"sine\", as for the 2-link arm).\n\
         # [[disturbance]]\n\
         # kind = \"step\"                  # amplitude for start <= t < end\n\
         # amplitude = {0}\n\
         # start = 5.0                    # s\n\
         # end = inf                      # s (inf = never ends)\n\
         #\n\
         # [[disturbance]]\n\
         # kind = \"sine\"                  # amplitude sin(2 pi frequency (t - start) + phase) on [start, end)\n\
         # amplitude = {0}\n\
         # frequency = 0.5                # Hz\n",
        list(&amp)
    ));
    Ok(o)
}

#[cfg(test)]
#[allow(clippy::approx_constant)] // 4-decimal values the configs hold, not approximations of π
mod tests {
    use super::*;

    /// The repository's `robots/` directory.
    fn robots() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots")
    }

    fn resolve(text: &str) -> Result<RobotConfig, ConfigError> {
        RobotConfig::from_toml_str(text, &robots())
    }

    const PANDA: &str = "[robot]\nurdf = \"panda.urdf\"\ntip = \"panda_link8\"\n";

    /// The error of `PANDA` + `extra` (which must be refused): field and message.
    fn refused(extra: &str) -> (String, String) {
        match resolve(&format!("{PANDA}{extra}")) {
            Ok(_) => panic!("accepted:\n{extra}"),
            Err(e) => (e.field().unwrap_or_default().to_string(), e.to_string()),
        }
    }

    #[test]
    fn the_printed_default_config_is_the_default_for_every_shipped_robot() {
        for (file, tip, n) in [
            ("panda.urdf", "panda_link8", 7),
            ("ur5.urdf", "tool0", 6),
            ("paper-arm.urdf", "end", 2),
        ] {
            let robot =
                tvsmc_urdf::parse_file(robots().join(file), tip, &Options::default()).unwrap();
            let text = robot_config_text(file, &robot).unwrap();
            let printed = resolve(&text).unwrap_or_else(|e| panic!("{file}: {e}\n{text}"));
            let minimal =
                resolve(&format!("[robot]\nurdf = \"{file}\"\ntip = \"{tip}\"\n")).unwrap();
            assert_eq!(printed, minimal, "{file}");
            assert_eq!(printed.dof(), n);
            assert_eq!(printed.law().unwrap().channels(), n);
            let d = printed.design();
            assert_eq!((d.lambda.len(), d.alpha.len()), (n, n));
            // The commented-out waypoints are a valid trajectory too.
            let waypoints: String = text
                .lines()
                .map(|l| match l.strip_prefix("# ") {
                    Some(l)
                        if ["kind = \"waypoints", "times =", "positions ="]
                            .iter()
                            .any(|k| l.starts_with(k)) =>
                    {
                        format!("{l}\n")
                    }
                    _ if l.starts_with("kind = \"joint_sine\"")
                        || ["center", "amplitude", "period", "phase"]
                            .iter()
                            .any(|k| l.starts_with(&format!("{k} = "))) =>
                    {
                        String::new()
                    }
                    _ => format!("{l}\n"),
                })
                .collect();
            let w = resolve(&waypoints).unwrap_or_else(|e| panic!("{file}: {e}\n{waypoints}"));
            assert!(matches!(w.run.reference, JointTrajectory::Waypoints(_)));
        }
    }

    #[test]
    fn defaults_follow_the_documented_rules() {
        let c = resolve(PANDA).unwrap();
        let JointTrajectory::Sine(s) = &c.run.reference else {
            panic!()
        };
        // Joint 4: [-3.0718, -0.0698] → centre −1.5708, amplitude 20 % of 1.501 rad.
        assert_eq!(s.center[3], -1.5708);
        assert_eq!(s.amplitude[3], 0.3002);
        assert_eq!(s.period, [8.0, 7.3, 6.7, 6.0, 5.3, 4.7, 4.0]);
        assert_eq!(c.sliding.q, [4.35, 4.35, 4.35, 4.35, 0.6, 0.6, 0.6]);
        assert_eq!(
            c.run.torque_limit.as_deref(),
            Some(&[87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0][..])
        );
        assert_eq!(c.run.plant.viscous, [0.003; 7]);
        assert_eq!(c.run.plant.chain, c.run.design);
        assert_eq!(c.run.name, "panda");
        assert_eq!(c.run.joints[0], "panda_joint1");
        assert_eq!(c.run.friction_feedforward, None);
        // The velocity cap: a continuous joint (no position limits, half-range π) with a slow
        // velocity limit, 0.5 · 0.5 rad/s · 8 s / 2π = 0.3183 < 0.2 π.
        let j = |velocity| JointInfo {
            name: "j".into(),
            kind: JointKind::Revolute,
            lower: None,
            upper: None,
            velocity,
            effort: None,
            damping: 0.0,
            friction: 0.0,
        };
        assert_eq!(default_amplitude(&[j(Some(0.5))], &[8.0]), [0.3183]);
        assert_eq!(default_amplitude(&[j(None)], &[8.0]), [0.6283]);
        assert_eq!(default_q(&[j(None)]), [1.0]);
        assert_eq!(default_torque_limit(&[j(None)]), None);
        assert_eq!(
            default_initial_offset(3),
            [-0.05, 0.1, -0.05, 0.0, 0.0, 0.0]
        );
    }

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
        assert_eq!(c.run.friction_feedforward, Some(vec![0.0; 7]));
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

    #[test]
    fn run_config_decides_by_the_robot_table() {
        let arm = RunConfig::parse("[sliding]\nlaw = \"continuous\"", Path::new("")).unwrap();
        assert!(matches!(arm, RunConfig::Arm(c) if c.sliding.law == LawKind::Continuous));
        let robot = RunConfig::parse(PANDA, &robots()).unwrap();
        assert!(matches!(robot, RunConfig::Robot(c) if c.dof() == 7));
        // An arm config's errors are the arm's, unchanged.
        let e = RunConfig::parse("[sliding]\netta = 1", Path::new("")).unwrap_err();
        assert_eq!(
            e,
            Config::parse_and_validate("[sliding]\netta = 1").unwrap_err()
        );
        let e = RunConfig::parse("not toml = = =", Path::new("")).unwrap_err();
        assert_eq!(e, Config::from_toml_str("not toml = = =").unwrap_err());
    }

    #[test]
    fn the_gain_source_serves_the_robot() {
        let c = resolve(
            "[robot]\nurdf = \"paper-arm.urdf\"\ntip = \"end\"\n[sliding]\nlaw = \"continuous\"",
        )
        .unwrap();
        let s = c.gain_source().unwrap();
        assert_eq!(s.dims(), (4, 2));
        assert_eq!(s.structure().mu, [2, 2]);
        assert!(s.detail(1.0).unwrap().residual(&c.design().alpha) < 1e-9);
    }
}

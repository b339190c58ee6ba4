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
//! - `[sliding]`: `law` (default `"super_twisting"`, the study's recommendation), `s0`, `q`, `k`, `boundary_layer`, `eta`, `xi0`
//!   (per joint) and `sample_period`. Defaults are the arm's (s0 = 10, k = 10, no boundary
//!   layer, η = 1, ξ0 = −0.9, Ts = 0.01 s) except q, sized from the URDF effort limits
//!   ([`default_q`]): q_i = 5 % of effort_i, as the paper's q = 1 N·m against 20 N·m motors
//!   (1 where the URDF gives no effort limit). The super-twisting law's `lipschitz` (per joint,
//!   default 10 q_i N·m/s), `k1`, `k2` (per joint, default Levant's from L), `discretization`
//!   (`"implicit"`), `residual_gain` (0.25), `reaching` (`"integral"`: no reaching phase, or `"direct"`); `saturation_aware` (default true: the arm's
//!   configs default to false, so the paper's scenarios are unchanged).
//! - `[estimator]`: `kind` (`"eso"`, default for a robot, or `"none"`), `bandwidth` (per joint, rad/s,
//!   default 5 × the fastest pole-placement pole), `compensate` (default true).
//! - `[plant]`, the simulated robot: `urdf` (another URDF of the robot, same tip and number of
//!   joints; default `[robot] urdf`), `payload` (a point mass at the tip frame's origin, kg,
//!   default 0), `mass_scale` (on every link's mass and inertia, default 1), `coulomb` and
//!   `viscous` (per joint; default the URDF `<dynamics friction damping>`), `armature` (per
//!   joint, default `[robot] armature`), `stick_velocity` (Karnopp band, default 0.001).
//! - `[feedforward] friction`: add the design model's Coulomb friction F̂ sgn q̇* (F̂ =
//!   `[robot] coulomb`) to τ.
//! - `[simulation]`: `duration` (20 s), `step` (0.1 ms, shorter for a stiff plant: the largest
//!   1, 2 or 5 × 10^k s with step × r ≤ 1, r the fastest viscous decay max eig M(q*)⁻¹ diag(b)
//!   along the reference, [`viscous_rate`]; a given step with step × r beyond RK4's stability
//!   bound 2.785 is refused), `control_period` (1 ms),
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
use super::{
    default_lipschitz, DiscretizationKind, GainPath, LawKind, PolePlacementSection, ReachingKind,
    SimulationSection, SlidingSection,
};
use super::{exact, parse_toml, Config, ConfigError, DisturbanceKind, FeedforwardSection};
use crate::baseline::Baseline;
use crate::control::Actuation;
use crate::disturbance::JointDisturbance;
use crate::gains::{GainError, GainSource};
use crate::law::{Law, LawError, Precision};
use crate::numeric_source::NumericSource;
use crate::plant::chain::ChainSpec;
use crate::run::robot::{JointTrajectory, RobotRun};
use crate::run::RunSpec;
use serde::Deserialize;
use std::path::{Path, PathBuf};
use tvsmc_controller::{AnyLaw, Float, Tracker, TrackerError};
use tvsmc_core::chain::{JointKind, Link, SerialChain};
use tvsmc_core::limits::{first_violation, Bound, JointLimits};
use tvsmc_core::placement::Design;
use tvsmc_core::reference::JointSine;
use tvsmc_core::waypoints::{WaypointError, Waypoints};
use tvsmc_urdf::{JointInfo, Options, Robot, UrdfError};

mod defaults;
mod resolve;

pub use defaults::{
    default_amplitude, default_initial_offset, default_q, default_sine, default_step,
    default_torque_limit, fit_amplitude, fit_center, reference_torque_excess, repair_line,
    robot_config_text, torque_excess_line, viscous_rate, TorqueExcess, ViscousRate, DEFAULT_STEP,
    HOLD_FIT, RK4_REAL_LIMIT, STEP_RATE, TORQUE_FIT,
};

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

    /// `[scenario] path`: the gain path the commands use without `--path` (the arm's default
    /// is generated, a robot's numeric).
    pub fn path(&self) -> GainPath {
        match self {
            RunConfig::Arm(c) => c.scenario.path,
            RunConfig::Robot(c) => c.path,
        }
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
    pub estimator: super::estimator::EstimatorSection,
    #[serde(default)]
    pub simulation: RobotSimulationSection,
    /// `[limits]`: the supervisor's bounds ([`super::limits`]).
    #[serde(default)]
    pub limits: super::limits::LimitsSection,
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
    /// `"strict"` (the default: a moving body whose merged inertia is not physical is refused)
    /// or `"balance"` (repaired, with a warning: `tvsmc_urdf::InertiaRule`).
    #[serde(default)]
    pub inertia: InertiaKind,
}

/// `[robot] inertia`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum InertiaKind {
    /// Refuse.
    #[default]
    Strict,
    /// Repair, with a warning.
    Balance,
}

impl From<InertiaKind> for tvsmc_urdf::InertiaRule {
    fn from(k: InertiaKind) -> Self {
        match k {
            InertiaKind::Strict => tvsmc_urdf::InertiaRule::Strict,
            InertiaKind::Balance => tvsmc_urdf::InertiaRule::Balance,
        }
    }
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

/// A robot config's `[estimator] kind` when it does not say: the extended-state observer, with
/// which the study measured the recommended law best (docs/robustness.md).
pub const ROBOT_ESTIMATOR: super::estimator::EstimatorKind = super::estimator::EstimatorKind::Eso;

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
    pub lipschitz: Option<Vec<f64>>,
    pub k1: Option<Vec<f64>>,
    pub k2: Option<Vec<f64>>,
    pub discretization: DiscretizationKind,
    pub residual_gain: f64,
    pub reaching: ReachingKind,
    pub saturation_aware: bool,
}

impl Default for JointSlidingSection {
    fn default() -> Self {
        Self {
            law: LawKind::SuperTwisting,
            s0: None,
            q: None,
            k: None,
            boundary_layer: None,
            eta: None,
            xi0: None,
            sample_period: SlidingSection::default().sample_period,
            lipschitz: None,
            k1: None,
            k2: None,
            discretization: DiscretizationKind::Implicit,
            residual_gain: SlidingSection::default().residual_gain,
            reaching: ReachingKind::Integral,
            saturation_aware: true,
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
    /// `None`: [`default_step`] of the plant's [`viscous_rate`].
    pub step: Option<f64>,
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
            step: None,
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
    /// `[robot] inertia`, as the URDF was read with.
    pub inertia: tvsmc_urdf::InertiaRule,
    /// The moving bodies `[robot] inertia = "balance"` repaired in the design model (the
    /// commands warn of each on stderr).
    pub repaired: Vec<tvsmc_urdf::Repair>,
    /// What the default trajectory was fitted to the torque limits with.
    pub fitted: Fitted,
}

/// How the default joint sine was fitted to the torque limits (`None`: not needed, or the
/// key was given).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Fitted {
    /// The largest ratio |g_i(q)| / limit_i of the static torque at the centre [`fit_center`]
    /// moved it to.
    pub hold_ratio: Option<f64>,
    /// The scale [`fit_amplitude`] applied to the default amplitudes.
    pub amplitude_scale: Option<f64>,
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
    pub lipschitz: Vec<f64>,
    pub k1: Option<Vec<f64>>,
    pub k2: Option<Vec<f64>>,
    pub discretization: DiscretizationKind,
    pub residual_gain: f64,
    pub reaching: ReachingKind,
    pub saturation_aware: bool,
}

impl JointSliding {
    /// The super-twisting gains (k1, k2) per joint: as given, or Levant's from `lipschitz`.
    pub fn twisting_gains(&self) -> (Vec<f64>, Vec<f64>) {
        self.gains().twisting_gains()
    }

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
            lipschitz: &self.lipschitz,
            k1: self.k1.as_deref(),
            k2: self.k2.as_deref(),
            discretization: self.discretization,
            residual_gain: self.residual_gain,
            reaching: self.reaching,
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
    pub fn law(&self) -> Result<Box<dyn Law + Send>, LawError> {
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

    /// The whole controller of this config as the controller crate's [`Tracker`] of M joints
    /// in precision R (law, observer, feed-forward, torque limits): what a generated crate or a
    /// firmware runs on its generated gains, the same steps as the simulator's tick.
    /// `Ok(None)` for a baseline law or when the robot does not have M joints.
    ///
    /// # Errors
    /// What the law's or the observer's constructor refuses.
    pub fn tracker<R: Float, const M: usize>(
        &self,
    ) -> Result<Option<Tracker<R, AnyLaw<R, M>, M>>, TrackerError> {
        let (Some(law), true) = (self.sliding.gains().law_params::<M>(), self.dof() == M) else {
            return Ok(None);
        };
        let alpha: [[f64; 2]; M] = core::array::from_fn(|i| self.alpha[i]);
        let spec = &self.run.spec;
        let observer = spec.estimator.observer_params::<M>(spec.control_period);
        let tracker = Tracker::new(
            AnyLaw::new(&law, &alpha)?,
            observer,
            spec.actuation.for_tracker(),
        )?;
        Ok(Some(tracker))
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
        self.run.spec.duration
    }

    /// The numeric gain source (STEP 1 at t = 0, which must give μ = (2, …, 2)).
    pub fn gain_source(&self) -> Result<RobotSource, GainError> {
        NumericSource::mechanical(self.model(), self.reference().clone(), &self.design(), 0.0)
    }

    /// [`RobotConfig::gain_source`] behind the trait object the run loop takes (made here, so
    /// that the trait's methods are compiled once, in this crate).
    pub fn boxed_gain_source(&self) -> Result<Box<dyn GainSource + Sync>, GainError> {
        Ok(Box::new(self.gain_source()?))
    }
}

/// `tvsmc config --robot URDF --tip LINK [--inertia …]`: the default config of that robot as
/// commented TOML (the URDF path written as given); `warn` is told of each moving body `inertia`
/// repaired, before the text is made (the CLI warns on stderr, [`repair_line`]). The error is the command's message, naming the flag:
/// `--tip LINK: …` for an unknown tip, `--robot: …` for any other URDF error (with a hint at
/// `--inertia balance` when that would repair it).
pub fn robot_config_for(
    urdf: &Path,
    tip: &str,
    inertia: tvsmc_urdf::InertiaRule,
    mut warn: impl FnMut(&tvsmc_urdf::Repair),
) -> Result<String, String> {
    let options = Options {
        inertia,
        ..Default::default()
    };
    let robot = tvsmc_urdf::parse_file(urdf, tip, &options).map_err(|e| {
        let flag = match &e {
            UrdfError::File { error, .. } if matches!(**error, UrdfError::TipNotFound { .. }) => {
                format!("--tip {tip}")
            }
            _ => "--robot".to_string(),
        };
        let hint = match &e {
            UrdfError::File { error, .. }
                if matches!(
                    **error,
                    UrdfError::Inertia {
                        repairable: true,
                        ..
                    }
                ) =>
            {
                " (here: `tvsmc config --robot … --inertia balance`)"
            }
            _ => "",
        };
        format!("{flag}: {e}{hint}")
    })?;
    robot.repaired.iter().for_each(&mut warn);
    robot_config_text(&urdf.to_string_lossy(), &robot).map_err(|e| {
        format!(
            "--robot {}: the default config of this robot does not validate: {e}",
            urdf.display()
        )
    })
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

#[cfg(test)]
mod testing {
    //! What the tests of this module and its children share.
    use super::*;

    /// The repository's `robots/` directory.
    pub(super) fn robots() -> PathBuf {
        Path::new(env!("CARGO_MANIFEST_DIR")).join("../robots")
    }

    pub(super) fn resolve(text: &str) -> Result<RobotConfig, ConfigError> {
        RobotConfig::from_toml_str(text, &robots())
    }

    pub(super) const PANDA: &str = "[robot]\nurdf = \"panda.urdf\"\ntip = \"panda_link8\"\n";

    /// The error of `PANDA` + `extra` (which must be refused): field and message.
    pub(super) fn refused(extra: &str) -> (String, String) {
        match resolve(&format!("{PANDA}{extra}")) {
            Ok(_) => panic!("accepted:\n{extra}"),
            Err(e) => (e.field().unwrap_or_default().to_string(), e.to_string()),
        }
    }
}

#[cfg(test)]
#[allow(clippy::approx_constant)] // 4-decimal values the configs hold, not approximations of π
mod tests {
    use super::*;
    use crate::config::robot::testing::*;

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

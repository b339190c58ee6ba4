//! The TOML configuration of one run: plant, design model, trajectory (60)–(61), pole placement
//! (12), sliding laws (33)–(52), friction feed-forward, simulation and input disturbance. This
//! module is the schema and its defaults; [`validate`] holds the range rules and `error` the
//! mapping of a parse error to [`ConfigError`].
//!
//! Every key has a default, the paper's setup (Table 1, (57), (60)–(61), docs/conventions.md §1), so an
//! empty file is a valid config. A refused parse ([`ConfigError::Parse`]) names the exact key path
//! of the offending value (`trajectory.radius`, `plant.m[1]`, `disturbance[1].amplitude`, also
//! inside an inline table or a multi-line array) with toml's line and column; an unknown key or
//! value also gets the nearest valid one ("did you mean `radius`?"). [`Config::validate`] checks
//! every range, and the trajectory over the horizon, before anything runs and names the offending
//! field (`sliding.eta[1]`): the rules are listed in [`validate`].
//! [`default_config_text`] is the full default config as commented TOML (what `tvsmc config`
//! prints); it parses to [`Config::default`].
//!
//! Per-channel values are arrays `[channel 1, channel 2]`; SI units throughout (kg, m, kg·m², s,
//! rad, rad/s, N·m).

mod error;
pub mod estimator;
mod law;
pub mod limits;
pub mod robot;
pub mod study;
pub mod validate;

pub use error::ConfigError;
pub use robot::{LoadError, RobotConfig, RunConfig};
/// Trajectory bound on |cos θ2| (see [`validate`]).
pub use validate::COS_THETA2_BOUND;

use serde::{Deserialize, Serialize};
use tvsmc_core::arm::ArmParams;
use tvsmc_core::placement::Design;
use tvsmc_core::reference::Circle;

/// A whole run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Config {
    pub scenario: ScenarioSection,
    /// The true arm the simulator integrates.
    pub plant: ArmSection,
    /// The controller's design model (friction only used by the feed-forward).
    pub model: ArmSection,
    pub trajectory: TrajectorySection,
    pub pole_placement: PolePlacementSection,
    pub sliding: SlidingSection,
    pub feedforward: FeedforwardSection,
    /// How the law sees the state (`[estimator]`; default: as measured).
    pub estimator: estimator::EstimatorSection,
    pub simulation: SimulationSection,
    /// `[limits]`: the supervisor's bounds and what a fault answers ([`limits`]).
    #[serde(skip_serializing_if = "limits::LimitsSection::is_empty")]
    pub limits: limits::LimitsSection,
    /// Input disturbance: the sum of these components, added to τ at the plant.
    pub disturbance: Vec<DisturbanceComponent>,
    /// `[study]`: the perturbation ranges of `tvsmc study` (ignored by every other command).
    pub study: study::Ranges,
}

/// `[scenario]`: naming and which gain path to use.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ScenarioSection {
    /// Scenario name (output directory name).
    pub name: String,
    /// Gain path: generated (straight-line code) or numeric (dual numbers at run time).
    pub path: GainPath,
}

/// Which implementation of the gains to use.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum GainPath {
    Generated,
    Numeric,
}

/// `[plant]` / `[model]`: the arm of (56)–(57).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct ArmSection {
    /// Link masses, kg.
    #[serde(deserialize_with = "exact::array")]
    pub m: [f64; 2],
    /// Link lengths, m.
    #[serde(deserialize_with = "exact::array")]
    pub l: [f64; 2],
    /// Joint to centre of gravity, m.
    #[serde(deserialize_with = "exact::array")]
    pub r: [f64; 2],
    /// Inertia about the centre of gravity (Table 1), kg·m².
    #[serde(deserialize_with = "exact::array")]
    pub j: [f64; 2],
    /// Coulomb friction levels of D(θ̇), N·m.
    #[serde(deserialize_with = "exact::array")]
    pub friction: [f64; 2],
    /// Add m2 l1² to M11 (the rigid-body arm the paper's (57) leaves out).
    pub rigid_body: bool,
}

/// `[trajectory]`: the end-point circle (60)–(61).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TrajectorySection {
    /// Centre (X, Y), m.
    #[serde(deserialize_with = "exact::array")]
    pub center: [f64; 2],
    /// Radius, m.
    pub radius: f64,
    /// Period of one lap, s.
    pub period: f64,
}

/// `[pole_placement]`: λ_i of (9) and α^i(p) = p² + α1 p + α0 of (12).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PolePlacementSection {
    #[serde(deserialize_with = "exact::array")]
    pub lambda: [f64; 2],
    /// `[[α0, α1], [α0, α1]]` per channel.
    #[serde(deserialize_with = "exact::matrix")]
    pub alpha: [[f64; 2]; 2],
}

/// Which law runs on top of the pole placement.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum LawKind {
    /// Pole placement only, v = 0 (18).
    None,
    /// Continuous sliding mode (33)–(41).
    Continuous,
    /// Discrete sliding mode (42)–(52).
    Discrete,
    /// Super-twisting sliding mode on the discrete law's sampled surface
    /// ([`crate::law::SuperTwisting`]).
    SuperTwisting,
    /// Baseline: computed torque with PD, K_p = α0, K_d = α1 ([`crate::baseline`]).
    ComputedTorque,
    /// Baseline: Slotine–Li's passivity-based sliding controller ([`crate::baseline`]).
    SlotineLi,
    /// Baseline: PID with gravity compensation, independent joints ([`crate::baseline`]).
    Pid,
}

impl LawKind {
    /// The name a config writes (`[sliding] law`): `none`, `continuous`, `discrete`,
    /// `super_twisting`, `computed_torque`, `slotine_li`, `pid`.
    pub fn name(self) -> &'static str {
        match self {
            LawKind::None => "none",
            LawKind::Continuous => "continuous",
            LawKind::Discrete => "discrete",
            LawKind::SuperTwisting => "super_twisting",
            LawKind::ComputedTorque => "computed_torque",
            LawKind::SlotineLi => "slotine_li",
            LawKind::Pid => "pid",
        }
    }

    /// The baseline this is, if it is one (not a tvsmc law on the pole placement).
    pub fn baseline(self) -> Option<crate::baseline::BaselineKind> {
        use crate::baseline::BaselineKind;
        match self {
            LawKind::None | LawKind::Continuous | LawKind::Discrete | LawKind::SuperTwisting => {
                None
            }
            LawKind::ComputedTorque => Some(BaselineKind::ComputedTorque),
            LawKind::SlotineLi => Some(BaselineKind::SlotineLi),
            LawKind::Pid => Some(BaselineKind::Pid),
        }
    }
}

/// `[sliding]`: the sliding-mode parameters (both laws' keys; the unused ones are ignored).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SlidingSection {
    pub law: LawKind,
    /// Continuous surface s^i(p) = p + s0 (33), 1/s.
    #[serde(deserialize_with = "exact::array")]
    pub s0: [f64; 2],
    /// Switching gain q_i of (35).
    #[serde(deserialize_with = "exact::array")]
    pub q: [f64; 2],
    /// Proportional reaching gain k_i of (35), f(σ) = σ, 1/s.
    #[serde(deserialize_with = "exact::array")]
    pub k: [f64; 2],
    /// Boundary-layer width φ_i: sat(σ/φ) replaces sgn σ; 0 = off.
    #[serde(deserialize_with = "exact::array")]
    pub boundary_layer: [f64; 2],
    /// Discrete reaching gain η_i of (46), in (0, 2).
    #[serde(deserialize_with = "exact::array")]
    pub eta: [f64; 2],
    /// Discrete surface ξ^i(z) = z + ξ0 (44), |ξ0| < 1.
    #[serde(deserialize_with = "exact::array")]
    pub xi0: [f64; 2],
    /// Sampling period Ts of the discrete law, s.
    pub sample_period: f64,
    /// Super-twisting: the bound L_i on the disturbance's rate as σ_i sees it, N·m/s.
    #[serde(deserialize_with = "exact::array")]
    pub lipschitz: [f64; 2],
    /// Super-twisting gain k1_i (default Levant's 1.5 √L_i).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "exact::option", default)]
    pub k1: Option<[f64; 2]>,
    /// Super-twisting gain k2_i, N·m/s (default Levant's 1.1 L_i).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "exact::option", default)]
    pub k2: Option<[f64; 2]>,
    /// How the super-twisting recursion is discretized.
    pub discretization: DiscretizationKind,
    /// Super-twisting: β ∈ (0, 1] of the filtered prediction residual it cancels.
    pub residual_gain: f64,
    /// Super-twisting: where its recursion's σ starts.
    pub reaching: ReachingKind,
    /// The discrete and super-twisting laws shorten their reaching step to the torque limits.
    pub saturation_aware: bool,
}

/// `[sliding] discretization` of the super-twisting law
/// ([`tvsmc_controller::Discretization`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum DiscretizationKind {
    /// Backward Euler with the set-valued sgn (Acary–Brogliato).
    #[default]
    Implicit,
    /// Forward Euler (for comparison: it chatters).
    Explicit,
}

impl DiscretizationKind {
    /// The controller's discretization.
    pub fn law(self) -> crate::law::Discretization {
        match self {
            DiscretizationKind::Implicit => crate::law::Discretization::Implicit,
            DiscretizationKind::Explicit => crate::law::Discretization::Explicit,
        }
    }
}

/// `[sliding] reaching` of the super-twisting law ([`tvsmc_controller::Reaching`]).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum ReachingKind {
    /// Integral sliding mode: the recursion runs on σ less the nominal pole-placed channel's σ
    /// from the initial state; no reaching phase.
    #[default]
    Integral,
    /// The recursion runs on σ: σ(0) is reached at the pace of k1, k2.
    Direct,
}

impl ReachingKind {
    /// The controller's reaching.
    pub fn law(self) -> crate::law::Reaching {
        match self {
            ReachingKind::Integral => crate::law::Reaching::Integral,
            ReachingKind::Direct => crate::law::Reaching::Direct,
        }
    }
}

pub use tvsmc_controller::levant_gains;

/// The default L_i of the super-twisting law from the continuous law's switching gain q_i
/// (N·m): a disturbance of that size changing at 10 rad/s, L = 10 q (N·m/s).
pub fn default_lipschitz(q: f64) -> f64 {
    10.0 * q
}

/// `[feedforward]`.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct FeedforwardSection {
    /// Add the model's Coulomb friction D̂(θ̇*) to the applied torque.
    pub friction: bool,
}

/// `[simulation]`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SimulationSection {
    /// Simulated time, s.
    pub duration: f64,
    /// RK4 integration step, s.
    pub step: f64,
    /// Control period (torque held between ticks), s.
    pub control_period: f64,
    /// x(0) − x*(0) = (Δθ1, Δθ2, Δθ̇1, Δθ̇2), rad, rad/s.
    #[serde(deserialize_with = "exact::array")]
    pub initial_offset: [f64; 4],
    /// Absolute x(0) (overrides `initial_offset`), rad, rad/s.
    #[serde(skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "exact::option", default)]
    pub initial_state: Option<[f64; 4]>,
    /// Symmetric torque limit per joint, N·m (applied and counted).
    #[serde(skip_serializing_if = "Option::is_none")]
    #[serde(deserialize_with = "exact::option", default)]
    pub torque_limit: Option<[f64; 2]>,
    /// Karnopp zero-velocity band, rad/s.
    pub stick_velocity: f64,
    /// Stop when |θ_i − θ*_i| exceeds this, rad.
    pub max_angle_error: f64,
    /// Stop when |θ̇_i| exceeds this, rad/s.
    pub max_rate: f64,
}

/// Shape of a disturbance component.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum DisturbanceKind {
    /// `amplitude` for t ≥ start (until `end`).
    Step,
    /// `amplitude` on [start, end).
    Pulse,
    /// `amplitude · sin(2π frequency (t − start) + phase)` on [start, end).
    Sine,
}

/// One `[[disturbance]]` component, N·m per channel.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DisturbanceComponent {
    pub kind: DisturbanceKind,
    /// Per-channel amplitude, N·m.
    #[serde(deserialize_with = "exact::array")]
    pub amplitude: [f64; 2],
    /// Start time, s.
    #[serde(default)]
    pub start: f64,
    /// End time, s (`inf` = never).
    #[serde(default = "infinity")]
    pub end: f64,
    /// Frequency of a sine, Hz.
    #[serde(default)]
    pub frequency: f64,
    /// Phase of a sine, rad.
    #[serde(default)]
    pub phase: f64,
}

/// serde's default for an `end` that never comes.
pub(super) fn infinity() -> f64 {
    f64::INFINITY
}

/// Deserializes `text`, tracking the key path of the value being read for the error.
pub(crate) fn parse_toml<T: serde::de::DeserializeOwned>(text: &str) -> Result<T, ConfigError> {
    let de =
        toml::de::Deserializer::parse(text).map_err(|e| ConfigError::from_toml(text, None, &e))?;
    serde_path_to_error::deserialize(de)
        .map_err(|e| ConfigError::from_toml(text, Some(e.path()), e.inner()))
}

/// Fixed-length arrays that refuse extra elements (toml fills `[f64; 2]` from the first two
/// elements of a longer array and ignores the rest; serde only reports arrays that are too short).
mod exact {
    use serde::de::{Deserialize, Deserializer, Error};

    fn exact<E: Error, T, const N: usize>(v: Vec<T>) -> Result<[T; N], E> {
        let n = v.len();
        v.try_into()
            .map_err(|_| E::invalid_length(n, &format!("an array of length {N}").as_str()))
    }

    pub fn array<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<[f64; N], D::Error> {
        exact(Vec::<f64>::deserialize(d)?)
    }

    pub fn option<'de, D: Deserializer<'de>, const N: usize>(
        d: D,
    ) -> Result<Option<[f64; N]>, D::Error> {
        Option::<Vec<f64>>::deserialize(d)?.map(exact).transpose()
    }

    pub fn matrix<'de, D: Deserializer<'de>, const R: usize, const C: usize>(
        d: D,
    ) -> Result<[[f64; C]; R], D::Error> {
        let rows = Vec::<Vec<f64>>::deserialize(d)?
            .into_iter()
            .map(exact)
            .collect::<Result<Vec<[f64; C]>, _>>()?;
        exact(rows)
    }
}

impl Default for Config {
    fn default() -> Self {
        let p = ArmParams::paper();
        Self {
            scenario: ScenarioSection::default(),
            plant: ArmSection::from_params(&p),
            model: ArmSection::from_params(&p),
            trajectory: TrajectorySection::default(),
            pole_placement: PolePlacementSection::default(),
            sliding: SlidingSection::default(),
            feedforward: FeedforwardSection::default(),
            estimator: estimator::EstimatorSection::of_kind(estimator::EstimatorKind::None),
            simulation: SimulationSection::default(),
            limits: limits::LimitsSection::default(),
            disturbance: Vec::new(),
            study: Default::default(),
        }
    }
}

impl Default for ScenarioSection {
    fn default() -> Self {
        Self {
            name: "default".into(),
            path: GainPath::Generated,
        }
    }
}

impl Default for ArmSection {
    fn default() -> Self {
        Self::from_params(&ArmParams::paper())
    }
}

impl ArmSection {
    fn from_params(p: &ArmParams) -> Self {
        Self {
            m: p.m,
            l: p.l,
            r: p.r,
            j: p.j,
            friction: p.friction,
            rigid_body: p.rigid_body,
        }
    }

    /// As the core's parameter set.
    pub fn params(&self) -> ArmParams {
        ArmParams {
            m: self.m,
            l: self.l,
            r: self.r,
            j: self.j,
            friction: self.friction,
            rigid_body: self.rigid_body,
        }
    }
}

impl Default for TrajectorySection {
    fn default() -> Self {
        let c = Circle::paper();
        Self {
            center: c.center,
            radius: c.radius,
            period: c.period,
        }
    }
}

impl Default for PolePlacementSection {
    fn default() -> Self {
        Self {
            lambda: [1.0, 1.0],
            alpha: [[100.0, 20.0], [100.0, 20.0]],
        }
    }
}

impl Default for SlidingSection {
    fn default() -> Self {
        Self {
            law: LawKind::Discrete,
            s0: [10.0, 10.0],
            q: [1.0, 1.0],
            k: [10.0, 10.0],
            boundary_layer: [0.0, 0.0],
            eta: [1.0, 1.0],
            xi0: [-0.9, -0.9],
            sample_period: 0.01,
            lipschitz: [default_lipschitz(1.0); 2],
            k1: None,
            k2: None,
            discretization: DiscretizationKind::Implicit,
            residual_gain: DEFAULT_RESIDUAL_GAIN,
            reaching: ReachingKind::Integral,
            saturation_aware: false,
        }
    }
}

/// The default β of `[sliding] residual_gain`: on the arm's study (N = 100, ESO) β = 1 gives
/// 0.327 mm RMS at 36.4 N·m/s of chattering, 0.25 gives 0.366 mm at 23.0, 0.1 0.394 mm at 21.2
/// (docs/robustness.md).
pub const DEFAULT_RESIDUAL_GAIN: f64 = 0.25;

impl Default for SimulationSection {
    fn default() -> Self {
        Self {
            duration: 20.0,
            step: 1e-4,
            control_period: 1e-3,
            initial_offset: [-0.05, 0.1, 0.0, 0.0],
            initial_state: None,
            torque_limit: None,
            stick_velocity: 1e-3,
            max_angle_error: 1.0,
            max_rate: 50.0,
        }
    }
}

impl Config {
    /// `[limits]` resolved, with `[simulation]`'s `max_angle_error` and `max_rate` where it
    /// does not set them.
    pub fn limits(&self) -> Result<limits::Limits, ConfigError> {
        let sim = &self.simulation;
        self.limits.resolve((sim.max_angle_error, sim.max_rate), 2)
    }

    /// Parses a config (all keys optional, unknown keys refused), tracking the key path of the
    /// value being read for the error. Does not [`validate`](Self::validate).
    pub fn from_toml_str(text: &str) -> Result<Config, ConfigError> {
        parse_toml(text)
    }

    /// Parses and validates.
    pub fn parse_and_validate(text: &str) -> Result<Config, ConfigError> {
        let c = Self::from_toml_str(text)?;
        c.validate()?;
        Ok(c)
    }

    /// As TOML (no comments); parses back to an equal config.
    pub fn to_toml_string(&self) -> String {
        toml::to_string(self).expect("a Config always serializes")
    }

    /// The true plant's parameters.
    pub fn plant_params(&self) -> ArmParams {
        self.plant.params()
    }

    /// The design model's parameters.
    pub fn model_params(&self) -> ArmParams {
        self.model.params()
    }

    /// The reference circle (links from the design model).
    pub fn circle(&self) -> Circle<f64> {
        Circle {
            center: self.trajectory.center,
            radius: self.trajectory.radius,
            period: self.trajectory.period,
            links: self.model.l,
        }
    }

    /// The pole-placement design (12).
    pub fn design(&self) -> Design<f64> {
        Design {
            lambda: self.pole_placement.lambda.to_vec(),
            alpha: self
                .pole_placement
                .alpha
                .iter()
                .map(|a| a.to_vec())
                .collect(),
        }
    }

    /// Number of integration steps per control period.
    pub fn substeps(&self) -> usize {
        (self.simulation.control_period / self.simulation.step)
            .round()
            .max(1.0) as usize
    }

    /// Checks every range before anything runs, and the trajectory over [`horizon`](Self::horizon);
    /// the error names the field. The rules are listed in [`validate`].
    pub fn validate(&self) -> Result<(), ConfigError> {
        validate::config(self, self.horizon())?;
        self.estimation()?;
        self.study.validate()
    }

    /// The run's `[estimator]`, resolved against the pole placement and the control period.
    pub fn estimation(&self) -> Result<crate::measurement::Estimation, ConfigError> {
        self.estimator.resolve(
            estimator::EstimatorKind::None,
            &self.pole_placement.alpha,
            self.simulation.control_period,
        )
    }

    /// The time span a simulation uses the reference over: [0, min(duration, period)] covers
    /// [0, duration], the circle being periodic.
    pub fn horizon(&self) -> f64 {
        self.simulation.duration.min(self.trajectory.period)
    }

    /// The trajectory check of [`validate`](Self::validate) over [0, `horizon`] s, for commands
    /// that evaluate the reference at any time (`gains`, `check`, `serve`: one whole lap).
    pub fn check_trajectory(&self, horizon: f64) -> Result<(), ConfigError> {
        validate::trajectory(self, horizon)
    }
}

/// The full default config as commented TOML, units for every key. Parses to
/// [`Config::default`] (tested).
pub fn default_config_text() -> &'static str {
    DEFAULT_CONFIG_TEXT
}

const DEFAULT_CONFIG_TEXT: &str = r#"# tvsmc configuration: the paper's setup (Table 1, (57), (60)-(61), docs/conventions.md section 1).
# Every key is optional; a missing key takes the value shown here. Unknown keys are errors.
# Per-channel values are arrays [channel 1, channel 2]. SI units throughout.

[scenario]
name = "default"            # scenario name (output directory name)
path = "generated"          # gains from "generated" (straight-line code) or "numeric" (dual numbers)

[plant]                     # the true arm the simulator integrates, (56)-(57)
m = [3.43, 1.55]            # link masses, kg
l = [0.2, 0.2]              # link lengths, m
r = [0.1, 0.1]              # joint to centre of gravity, m
j = [0.208, 0.03]           # inertia about the centre of gravity, kg m^2 (the model adds m r^2)
friction = [2.0, 0.25]      # Coulomb friction levels of D(thd), N m (Karnopp stick-slip)
rigid_body = false          # true: M11 += m2 l1^2, the term the paper's (57) omits

[model]                     # the controller's design model (58); friction only feeds the feed-forward
m = [3.43, 1.55]            # kg
l = [0.2, 0.2]              # m (also used by the inverse kinematics of the reference)
r = [0.1, 0.1]              # m
j = [0.208, 0.03]           # kg m^2, about the centre of gravity
friction = [2.0, 0.25]      # N m, used by [feedforward] friction = true only
rigid_body = false

[trajectory]                # end point on a circle, (60)-(61)
center = [0.3, 0.05]        # (X, Y), m
radius = 0.08               # m
period = 10.0               # s per lap (2 pi / period = pi/5 rad/s)

[pole_placement]            # (9), (12): alpha^i(p) = p^2 + alpha1 p + alpha0
lambda = [1.0, 1.0]         # lambda_i, nonzero (dimensionless for this arm: Lambda = diag(lambda))
alpha = [[100.0, 20.0], [100.0, 20.0]]   # [[alpha0 (1/s^2), alpha1 (1/s)], ...]: double pole at -10 1/s

[sliding]
law = "discrete"            # "none" (pole placement only), "continuous" (33)-(41), "discrete" (42)-(52), "super_twisting"; baselines: "computed_torque", "slotine_li", "pid" (README, Baselines)
s0 = [10.0, 10.0]           # continuous surface s(p) = p + s0, 1/s
q = [1.0, 1.0]              # continuous switching gain q of (35), N m (v has the units of torque)
k = [10.0, 10.0]            # continuous proportional reaching gain k of (35), f(sigma) = sigma, 1/s
boundary_layer = [0.0, 0.0] # width phi of sat(sigma/phi) replacing sgn(sigma), units of sigma; 0 = off
eta = [1.0, 1.0]            # discrete reaching gain of (46), in (0, 2): <= 1 monotone, > 1 alternating
xi0 = [-0.9, -0.9]          # discrete surface xi(z) = z + xi0, |xi0| < 1 (root at z = -xi0)
sample_period = 0.01        # Ts of the discrete and super-twisting laws (zero-order hold on v), s; a multiple of control_period
lipschitz = [10.0, 10.0]    # super-twisting: bound L on the disturbance's rate as sigma sees it, N m/s (default 10 x q)
# k1 = [4.74, 4.74]         # super-twisting gain, N m / (N m s)^0.5 (default Levant's 1.5 sqrt(L))
# k2 = [11.0, 11.0]         # super-twisting gain, N m/s (default Levant's 1.1 L)
discretization = "implicit" # super-twisting: "implicit" (backward Euler, no chattering from Ts) or "explicit"
residual_gain = 0.25        # super-twisting: beta in (0, 1] filtering the disturbance it cancels (1: all of the last period's, |sigma| <= L Ts^2)
reaching = "integral"       # super-twisting: "integral" (on sigma less the nominal loop's from x(0): no reaching phase) or "direct"
saturation_aware = false    # discrete, super-twisting: shorten the reaching step to the torque limit (no windup)

[feedforward]
friction = false            # add the model's Coulomb friction D(thd*) to the applied torque

[estimator]                 # how the law sees the state from the measured angles
kind = "none"               # "none": as measured (a study's encoder: rates by backward difference); "eso": extended-state observer on A(t), B(t)
# bandwidth = [50.0, 50.0]  # eso: observer bandwidth omega0 per joint, rad/s (default 5 x the fastest pole-placement pole); < 0.5 / control_period
compensate = true           # eso: subtract the estimated disturbance d^ (N m) from tau

[simulation]
duration = 20.0             # simulated time, s
step = 0.0001               # RK4 integration step, s
control_period = 0.001      # control period, s (torque held between ticks); a multiple of step
initial_offset = [-0.05, 0.1, 0.0, 0.0]    # x(0) - x*(0): rad, rad, rad/s, rad/s (behind the reference)
# initial_state = [0.0, 1.5, 0.0, 0.0]     # absolute x(0), rad and rad/s (overrides initial_offset)
# torque_limit = [20.0, 20.0]              # |tau_i| limit, N m: applied and counted (default: none)
stick_velocity = 0.001      # Karnopp zero-velocity band, rad/s
max_angle_error = 1.0       # stop the run when |th_i - th*_i| exceeds this, rad ([limits] wins)
max_rate = 50.0             # stop the run when |thd_i| exceeds this, rad/s ([limits] wins)

# [limits]                  # the controller's supervisor, for serve and every interface (docs/robots.md)
# max_angle_error = 1.0     # a measurement with |th_i - th*_i| above this is a fault, rad (the run stops)
# max_rate = 50.0           # a measured |thd_i| above this is a fault, rad/s (the run stops)
# max_gap = 5               # more control periods than this between two ticks is a fault
# max_torque_rate = [1000.0, 1000.0]   # |d tau_i / dt| limit, N m/s (default: none)
# on_fault = "reject"       # "reject": no torque, an error line; "zero": tau = 0; "hold": the last tau for max_gap ticks, then 0

# Input disturbance, N m, added to tau at the plant: the sum of any number of components.
# [[disturbance]]
# kind = "step"             # "step": amplitude for start <= t < end
# amplitude = [1.0, 0.0]    # per joint, N m
# start = 5.0               # s
# end = inf                 # s (inf = never ends)
#
# [[disturbance]]
# kind = "sine"             # "sine": amplitude sin(2 pi frequency (t - start) + phase) on [start, end)
# amplitude = [0.5, 0.2]    # N m
# frequency = 0.5           # Hz
# phase = 0.0               # rad
#
# [[disturbance]]
# kind = "pulse"            # "pulse": amplitude on [start, end), end finite
# amplitude = [2.0, 0.0]
# start = 8.0
# end = 8.5

# [study]                   # `tvsmc study` only: what is sampled per run (README, Robustness)
# mass_scale = [0.7, 1.3]           # each link's mass and inertia x U(lo, hi)
# payload_fraction = [0.0, 0.2]     # tip payload, x the arm's total mass
# coulomb_scale = [0.0, 2.0]        # the plant's Coulomb levels x U(lo, hi)
# viscous = [0.0, 0.5]              # viscous friction at every joint, N m s/rad
# disturbance_scale = [0.0, 2.0]    # every disturbance amplitude x U(lo, hi)
# encoder_counts = [4096, 16384, 65536]   # counts per revolution, one drawn per run (0: ideal)
# delay_probability = 0.5           # probability of one control tick of delay
# initial_offset = 0.1              # x(0) - x*(0) angles U(-d, d) per joint, rad
# velocity_filter = 0.002           # time constant of the rate estimate's filter, s (0: none)
"#;

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn law_names_are_the_serde_names() {
        use LawKind as L;
        let all = [
            L::None,
            L::Continuous,
            L::Discrete,
            L::SuperTwisting,
            L::ComputedTorque,
            L::SlotineLi,
            L::Pid,
        ];
        for k in all {
            let v = toml::Value::try_from(k).unwrap();
            assert_eq!(v.as_str(), Some(k.name()), "{k:?}");
        }
    }

    #[test]
    fn default_text_parses_to_default_and_validates() {
        let c = Config::from_toml_str(default_config_text()).unwrap();
        assert_eq!(c, Config::default());
        c.validate().unwrap();
        assert_eq!(Config::from_toml_str("").unwrap(), Config::default());
    }

    #[test]
    fn round_trips() {
        let mut c = Config::default();
        c.simulation.torque_limit = Some([15.0, 5.0]);
        c.disturbance.push(DisturbanceComponent {
            kind: DisturbanceKind::Sine,
            amplitude: [1.0, 0.5],
            start: 1.0,
            end: f64::INFINITY,
            frequency: 0.5,
            phase: 0.25,
        });
        let text = c.to_toml_string();
        assert_eq!(Config::from_toml_str(&text).unwrap(), c);
        assert_eq!(
            Config::from_toml_str(&Config::default().to_toml_string()).unwrap(),
            Config::default()
        );
    }

    /// The parse error of `text` (which must be refused): key path, line, column, message.
    fn parse_error(text: &str) -> (Option<String>, Option<usize>, Option<usize>, String) {
        let e = Config::from_toml_str(text).unwrap_err();
        let ConfigError::Parse {
            key, line, column, ..
        } = &e
        else {
            panic!("{e:?}")
        };
        (key.clone(), *line, *column, e.to_string())
    }

    #[test]
    fn unknown_key_is_named_with_position_and_suggestion() {
        let e = Config::from_toml_str("[sliding]\nlaw = \"discrete\"\netta = [1.0, 1.0]\n")
            .unwrap_err();
        assert_eq!(e.field(), Some("sliding.etta"));
        let ConfigError::Parse {
            suggestion, line, ..
        } = &e
        else {
            panic!("{e:?}")
        };
        assert_eq!(suggestion.as_deref(), Some("eta"));
        assert_eq!(*line, Some(3));
        let msg = e.to_string();
        assert!(
            msg.starts_with(
                "line 3, column 1: `sliding.etta`: unknown key `etta`; did you mean `eta`? \
                 (expected one of `law`, `s0`"
            ),
            "{msg}"
        );
        for (text, key, line, column, hint) in [
            (
                "[simulatoin]\n",
                "simulatoin",
                1,
                2,
                "did you mean `simulation`?",
            ),
            (
                "[trajectory]\nraduis = 0.1\n",
                "trajectory.raduis",
                2,
                1,
                "did you mean `radius`?",
            ),
            (
                "plant = { m = [1.0, 1.0], colour = 1 }",
                "plant.colour",
                1,
                27,
                "unknown key `colour` (expected one of `m`, `l`",
            ),
            // An unknown value of an enum.
            (
                "[sliding]\nlaw = \"discrte\"",
                "sliding.law",
                2,
                7,
                "unknown value `discrte`; did you mean `discrete`? (expected one of `none`",
            ),
            (
                "[[disturbance]]\nkind = \"stpe\"\namplitude = [1.0, 0.0]",
                "disturbance[0].kind",
                2,
                8,
                "did you mean `step`?",
            ),
        ] {
            let (k, l, c, msg) = parse_error(text);
            assert_eq!(k.as_deref(), Some(key), "{text}: {msg}");
            assert_eq!((l, c), (Some(line), Some(column)), "{text}: {msg}");
            assert!(msg.contains(hint), "{text}: `{msg}` lacks `{hint}`");
        }
    }

    #[test]
    fn bad_element_is_named_by_its_key_path() {
        // A multi-line array: the element's own line.
        let (k, l, c, msg) = parse_error("[plant]\nm = [\n  3.43,\n  \"x\",\n]\n");
        assert_eq!(k.as_deref(), Some("plant.m[1]"), "{msg}");
        assert_eq!((l, c), (Some(4), Some(3)));
        assert!(
            msg.starts_with("line 4, column 3: `plant.m[1]`: invalid type: string \"x\""),
            "{msg}"
        );
        // An inline table, a nested array, an array of tables.
        for (text, key, line, column) in [
            ("plant = { m = [1.0, \"x\"] }", "plant.m[1]", 1, 21),
            (
                "[pole_placement]\nalpha = [[100.0, 20.0], [true, 20.0]]",
                "pole_placement.alpha[1][0]",
                2,
                26,
            ),
            (
                "[[disturbance]]\nkind = \"step\"\namplitude = [1.0, 0.0]\n\
                 [[disturbance]]\nkind = \"sine\"\namplitude = [1.0, 0.0]\nfrequency = \"1 Hz\"",
                "disturbance[1].frequency",
                7,
                13,
            ),
        ] {
            let (k, l, c, msg) = parse_error(text);
            assert_eq!(k.as_deref(), Some(key), "{text}: {msg}");
            assert_eq!((l, c), (Some(line), Some(column)), "{text}: {msg}");
            assert!(msg.contains("invalid type"), "{msg}");
        }
        // A wrong length in an inline table names the key and the length.
        let (k, l, c, msg) = parse_error("plant = { m = [1.0, 2.0, 3.0] }");
        assert_eq!(k.as_deref(), Some("plant.m"), "{msg}");
        assert_eq!((l, c), (Some(1), Some(15)));
        assert!(
            msg.contains("invalid length 3, expected an array of length 2"),
            "{msg}"
        );
        // A missing key names its table; a syntax error has a position but no key.
        let (k, _, _, msg) = parse_error("[[disturbance]]\namplitude = [1.0, 0.0]");
        assert_eq!(k.as_deref(), Some("disturbance[0]"), "{msg}");
        assert!(msg.contains("missing field `kind`"), "{msg}");
        let (k, l, _, _) = parse_error("not toml at all = = =");
        assert_eq!((k, l), (None, Some(1)));
    }

    #[test]
    fn type_error_has_line_and_column() {
        let e = Config::from_toml_str("[trajectory]\nradius = \"big\"\n").unwrap_err();
        let ConfigError::Parse { line, column, .. } = &e else {
            panic!("{e:?}")
        };
        assert_eq!(*line, Some(2));
        assert_eq!(*column, Some(10));
        assert_eq!(e.field(), Some("trajectory.radius"));
        let msg = e.to_string();
        assert!(
            msg.starts_with("line 2, column 10: `trajectory.radius`: invalid type"),
            "{msg}"
        );
        // A wrong length, in the second of two [[disturbance]] tables.
        let text = "[[disturbance]]\nkind = \"step\"\namplitude = [1.0, 0.0]\n\
                    [[disturbance]]\nkind = \"step\"\namplitude = [1.0, 0.0, 2.0]\n";
        let e = Config::from_toml_str(text).unwrap_err();
        assert_eq!(e.field(), Some("disturbance[1].amplitude"), "{e}");
        assert!(e.to_string().starts_with("line 6, column 13: "), "{e}");
        // Array lengths are fixed: too long, too short, nested, optional.
        for (text, field) in [
            ("[plant]\nm = [1.0, 2.0, 3.0]", "plant.m"),
            ("[sliding]\neta = [1.0]", "sliding.eta"),
            (
                "[pole_placement]\nalpha = [[100.0, 20.0], [100.0]]",
                "pole_placement.alpha",
            ),
            (
                "[pole_placement]\nalpha = [[1.0, 2.0], [1.0, 2.0], [1.0, 2.0]]",
                "pole_placement.alpha",
            ),
            (
                "[simulation]\ninitial_state = [0.0, 1.5, 0.0]",
                "simulation.initial_state",
            ),
            (
                "[simulation]\ntorque_limit = [20.0, 20.0, 20.0]",
                "simulation.torque_limit",
            ),
        ] {
            let e = Config::from_toml_str(text).unwrap_err();
            assert_eq!(e.field(), Some(field), "{text}: {e}");
            let msg = e.to_string();
            assert!(
                msg.starts_with("line 2, column ") && msg.contains("invalid length"),
                "{msg}"
            );
        }
    }
}

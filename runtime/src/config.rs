//! The TOML configuration of one run: plant, design model, trajectory (60)–(61), pole placement
//! (12), sliding laws (33)–(52), friction feed-forward, simulation and input disturbance.
//!
//! Every key has a default, the paper's setup (Table 1, (57), (60)–(61), DESIGN.md §1), so an
//! empty file is a valid config. Unknown keys are rejected ([`ConfigError::Parse`] names the key,
//! the nearest valid one, and keeps toml's line and column; a wrong type or array length names
//! the dotted key, `trajectory.radius`); [`Config::validate`] checks every range, and the
//! trajectory over the horizon, before anything runs and names the offending field
//! (`sliding.eta[1]`): the rules are in [`crate::validate`].
//! [`default_config_text`] is the full default config as commented TOML (what `tvsmc config`
//! prints); it parses to [`Config::default`].
//!
//! Per-channel values are arrays `[channel 1, channel 2]`; SI units throughout (kg, m, kg·m², s,
//! rad, rad/s, N·m).

use crate::validate;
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
    pub simulation: SimulationSection,
    /// Input disturbance: the sum of these components, added to τ at the plant.
    pub disturbance: Vec<DisturbanceComponent>,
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
#[serde(rename_all = "lowercase")]
pub enum LawKind {
    /// Pole placement only, v = 0 (18).
    None,
    /// Continuous sliding mode (33)–(41).
    Continuous,
    /// Discrete sliding mode (42)–(52).
    Discrete,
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

fn infinity() -> f64 {
    f64::INFINITY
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
            simulation: SimulationSection::default(),
            disturbance: Vec::new(),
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
        }
    }
}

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

/// Why a config was refused.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum ConfigError {
    /// Not valid TOML, a wrong type, or an unknown key.
    #[error("{}", parse_message(.message, .key, .suggestion, .line, .column))]
    Parse {
        message: String,
        /// The offending key: the one toml names (unknown field, missing field), else the
        /// dotted key whose value has the wrong type or length (`trajectory.radius`).
        key: Option<String>,
        /// The nearest valid key, for an unknown one.
        suggestion: Option<String>,
        /// 1-based line and column, when known.
        line: Option<usize>,
        column: Option<usize>,
    },
    /// A value out of its range.
    #[error("{field}: {message}")]
    Invalid { field: String, message: String },
}

fn parse_message(
    message: &str,
    key: &Option<String>,
    suggestion: &Option<String>,
    line: &Option<usize>,
    column: &Option<usize>,
) -> String {
    let mut s = String::new();
    if let (Some(l), Some(c)) = (line, column) {
        s.push_str(&format!("line {l}, column {c}: "));
    }
    if let Some(k) = key {
        if !message.contains(&format!("`{k}`")) {
            s.push_str(&format!("`{k}`: "));
        }
    }
    s.push_str(message);
    if let (Some(k), Some(sug)) = (key, suggestion) {
        s.push_str(&format!(" (unknown key `{k}`; did you mean `{sug}`?)"));
    }
    s
}

impl ConfigError {
    /// The field or key this error is about, if any.
    pub fn field(&self) -> Option<&str> {
        match self {
            ConfigError::Parse { key, .. } => key.as_deref(),
            ConfigError::Invalid { field, .. } => Some(field),
        }
    }
}

impl Config {
    /// Parses a config (all keys optional, unknown keys refused). Does not [`validate`](Self::validate).
    pub fn from_toml_str(text: &str) -> Result<Config, ConfigError> {
        toml::from_str(text).map_err(|e| parse_error(text, &e))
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
    /// the error names the field. The rules are listed in [`crate::validate`].
    pub fn validate(&self) -> Result<(), ConfigError> {
        validate::config(self, self.horizon())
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

/// Trajectory bound on |cos θ2| (see [`crate::validate`]).
pub use crate::validate::COS_THETA2_BOUND;

/// Turns a toml error into [`ConfigError::Parse`], keeping the key and the line/column.
fn parse_error(text: &str, e: &toml::de::Error) -> ConfigError {
    let message = e.message().to_string();
    // The span is a byte offset; back off to a char boundary (never slice inside one).
    let start = e.span().map(|span| {
        let mut start = span.start.min(text.len());
        while !text.is_char_boundary(start) {
            start -= 1;
        }
        start
    });
    let (line, column) = match start {
        Some(start) => {
            let before = &text[..start];
            let line = before.matches('\n').count() + 1;
            let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
            (Some(line), Some(column))
        }
        None => (None, None),
    };
    let key = backticked(&message)
        .into_iter()
        .next()
        .filter(|_| {
            message.starts_with("unknown field")
                || message.starts_with("missing field")
                || message.starts_with("unknown variant")
        })
        // A wrong type or length: the key whose value is at the span.
        .or_else(|| start.and_then(|s| key_at(text, s)));
    let suggestion =
        if message.starts_with("unknown field") || message.starts_with("unknown variant") {
            key.as_ref()
                .and_then(|k| nearest(k, &backticked(&message)[1..]))
        } else {
            None
        };
    ConfigError::Parse {
        message,
        key,
        suggestion,
        line,
        column,
    }
}

/// The dotted key whose value the byte offset `start` of `text` is in (`trajectory.radius`,
/// `disturbance[1].end`), from the `key =` before it on its line and the table header above;
/// `None` when the line has no `key =` before `start`.
fn key_at(text: &str, start: usize) -> Option<String> {
    let line_start = text[..start].rfind('\n').map_or(0, |i| i + 1);
    let rest = &text[line_start..];
    let line = &rest[..rest.find('\n').unwrap_or(rest.len())];
    let eq = line.find('=')?;
    if line_start + eq >= start {
        return None;
    }
    let key = line[..eq].trim().trim_matches('"');
    if key.is_empty() || key.starts_with(['[', '#']) {
        return None;
    }
    let mut table: Option<String> = None;
    let mut arrays: Vec<(String, usize)> = Vec::new();
    for l in text[..line_start].lines().map(str::trim) {
        if let Some(h) = l.strip_prefix("[[") {
            let name = h.split("]]").next().unwrap_or_default().trim().to_string();
            let n = match arrays.iter_mut().find(|(a, _)| *a == name) {
                Some((_, n)) => {
                    *n += 1;
                    *n
                }
                None => {
                    arrays.push((name.clone(), 0));
                    0
                }
            };
            table = Some(format!("{name}[{n}]"));
        } else if let Some(h) = l.strip_prefix('[') {
            table = Some(h.split(']').next().unwrap_or_default().trim().to_string());
        }
    }
    Some(match table {
        Some(t) => format!("{t}.{key}"),
        None => key.to_string(),
    })
}

/// The `quoted` words of a serde message, in order.
fn backticked(s: &str) -> Vec<String> {
    s.split('`')
        .skip(1)
        .step_by(2)
        .map(str::to_string)
        .collect()
}

/// The candidate with the smallest edit distance to `word` (if any is reasonably close).
fn nearest(word: &str, candidates: &[String]) -> Option<String> {
    candidates
        .iter()
        .map(|c| (levenshtein(word, c), c))
        .min_by_key(|(d, _)| *d)
        .filter(|(d, c)| *d <= c.len().max(word.len()) / 2 + 1)
        .map(|(_, c)| c.clone())
}

fn levenshtein(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, &cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != cb))
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// The full default config as commented TOML, units for every key. Parses to
/// [`Config::default`] (tested).
pub fn default_config_text() -> &'static str {
    DEFAULT_CONFIG_TEXT
}

const DEFAULT_CONFIG_TEXT: &str = r#"# tvsmc configuration: the paper's setup (Table 1, (57), (60)-(61), DESIGN.md section 1).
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
law = "discrete"            # "none" (pole placement only), "continuous" (33)-(41), "discrete" (42)-(52)
s0 = [10.0, 10.0]           # continuous surface s(p) = p + s0, 1/s
q = [1.0, 1.0]              # continuous switching gain q of (35), N m (v has the units of torque)
k = [10.0, 10.0]            # continuous proportional reaching gain k of (35), f(sigma) = sigma, 1/s
boundary_layer = [0.0, 0.0] # width phi of sat(sigma/phi) replacing sgn(sigma), units of sigma; 0 = off
eta = [1.0, 1.0]            # discrete reaching gain of (46), in (0, 2): <= 1 monotone, > 1 alternating
xi0 = [-0.9, -0.9]          # discrete surface xi(z) = z + xi0, |xi0| < 1 (root at z = -xi0)
sample_period = 0.01        # Ts of the discrete law (zero-order hold on v), s; a multiple of control_period

[feedforward]
friction = false            # add the model's Coulomb friction D(thd*) to the applied torque

[simulation]
duration = 20.0             # simulated time, s
step = 0.0001               # RK4 integration step, s
control_period = 0.001      # control period, s (torque held between ticks); a multiple of step
initial_offset = [-0.05, 0.1, 0.0, 0.0]    # x(0) - x*(0): rad, rad, rad/s, rad/s (behind the reference)
# initial_state = [0.0, 1.5, 0.0, 0.0]     # absolute x(0), rad and rad/s (overrides initial_offset)
# torque_limit = [20.0, 20.0]              # |tau_i| limit, N m: applied and counted (default: none)
stick_velocity = 0.001      # Karnopp zero-velocity band, rad/s
max_angle_error = 1.0       # stop the run when |th_i - th*_i| exceeds this, rad
max_rate = 50.0             # stop the run when |thd_i| exceeds this, rad/s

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
"#;

#[cfg(test)]
mod tests {
    use super::*;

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

    #[test]
    fn unknown_key_is_named_with_position_and_suggestion() {
        let e = Config::from_toml_str("[sliding]\nlaw = \"discrete\"\netta = [1.0, 1.0]\n")
            .unwrap_err();
        assert_eq!(e.field(), Some("etta"));
        let ConfigError::Parse {
            suggestion, line, ..
        } = &e
        else {
            panic!("{e:?}")
        };
        assert_eq!(suggestion.as_deref(), Some("eta"));
        assert_eq!(*line, Some(3));
        let msg = e.to_string();
        assert!(msg.contains("etta") && msg.contains("line 3"), "{msg}");
        let e = Config::from_toml_str("[simulatoin]\n").unwrap_err();
        assert_eq!(e.field(), Some("simulatoin"));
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

    #[test]
    fn validate_names_the_field() {
        let cases: [(&str, &str); 8] = [
            ("[sliding]\neta = [1.0, 2.0]", "sliding.eta[1]"),
            ("[sliding]\nxi0 = [1.0, 0.0]", "sliding.xi0[0]"),
            ("[plant]\nm = [0.0, 1.0]", "plant.m[0]"),
            ("[model]\nr = [0.1, 0.3]", "model.r[1]"),
            (
                "[pole_placement]\nlambda = [1.0, 0.0]",
                "pole_placement.lambda[1]",
            ),
            (
                "[pole_placement]\nalpha = [[100.0, -1.0], [100.0, 20.0]]",
                "pole_placement.alpha[0][1]",
            ),
            ("[sliding]\nsample_period = 0.0105", "sliding.sample_period"),
            ("[trajectory]\nradius = 0.3", "trajectory"),
        ];
        for (text, field) in cases {
            let e = Config::parse_and_validate(text).unwrap_err();
            assert_eq!(e.field(), Some(field), "{text}: {e}");
        }
    }

    /// The error of `text` (which must be refused), its field and message.
    fn refused(text: &str) -> (String, String) {
        match Config::parse_and_validate(text) {
            Ok(_) => panic!("accepted:\n{text}"),
            Err(e) => (e.field().unwrap_or_default().to_string(), e.to_string()),
        }
    }

    /// Each rule of `crate::validate`, one representative value (and the message's reason).
    #[test]
    fn every_range_class_is_refused_with_field_and_reason() {
        let cases: &[(&str, &str, &str)] = &[
            // Arms: masses, lengths, inertias > 0; 0 < r ≤ l; friction ≥ 0.
            ("[plant]\nm = [3.43, -1.0]", "plant.m[1]", "must be > 0"),
            ("[model]\nl = [0.0, 0.2]", "model.l[0]", "must be > 0"),
            ("[plant]\nj = [0.208, 0.0]", "plant.j[1]", "must be > 0"),
            ("[plant]\nr = [0.25, 0.1]", "plant.r[0]", "not within the link"),
            ("[model]\nr = [0.1, 0.0]", "model.r[1]", "0 < r ≤ l"),
            ("[plant]\nfriction = [2.0, -0.25]", "plant.friction[1]", "must be ≥ 0"),
            ("[model]\nfriction = [-1.0, 0.25]", "model.friction[0]", "must be ≥ 0"),
            // Pole placement: λ ≠ 0, α Hurwitz.
            ("[pole_placement]\nlambda = [0.0, 1.0]", "pole_placement.lambda[0]", "nonzero"),
            (
                "[pole_placement]\nalpha = [[100.0, 20.0], [0.0, 20.0]]",
                "pole_placement.alpha[1][0]",
                "Hurwitz",
            ),
            (
                "[pole_placement]\nalpha = [[100.0, -20.0], [100.0, 20.0]]",
                "pole_placement.alpha[0][1]",
                "Hurwitz",
            ),
            // Sliding: s Hurwitz, q, k ≥ 0, η in (0, 2), |ξ0| < 1, Ts > 0 and a multiple of Tc.
            ("[sliding]\ns0 = [10.0, -1.0]", "sliding.s0[1]", "Hurwitz"),
            ("[sliding]\nq = [-1.0, 1.0]", "sliding.q[0]", "must be ≥ 0"),
            ("[sliding]\nk = [10.0, -0.5]", "sliding.k[1]", "must be ≥ 0"),
            ("[sliding]\nboundary_layer = [-0.1, 0.0]", "sliding.boundary_layer[0]", "≥ 0"),
            ("[sliding]\neta = [1.0, 2.0]", "sliding.eta[1]", "not in (0, 2)"),
            ("[sliding]\neta = [0.0, 1.0]", "sliding.eta[0]", "not in (0, 2)"),
            ("[sliding]\nxi0 = [-0.9, 1.0]", "sliding.xi0[1]", "unit circle"),
            ("[sliding]\nxi0 = [-1.5, 0.0]", "sliding.xi0[0]", "unit circle"),
            ("[sliding]\nsample_period = 0.0", "sliding.sample_period", "must be > 0"),
            ("[sliding]\nsample_period = 0.0105", "sliding.sample_period", "whole multiple"),
            ("[sliding]\nsample_period = 0.0005", "sliding.sample_period", "whole multiple"),
            (
                "[pole_placement]\nalpha = [[1e308, 20.0], [100.0, 20.0]]\n[sliding]\nsample_period = 5.0",
                "sliding.sample_period",
                "discretization",
            ),
            // Simulation: duration > 0, Tc ≥ step and a multiple of it, bounded size.
            ("[simulation]\nduration = 0.0", "simulation.duration", "must be > 0"),
            ("[simulation]\nstep = -1e-4", "simulation.step", "must be > 0"),
            (
                "[simulation]\nstep = 0.002\ncontrol_period = 0.001\n[sliding]\nsample_period = 0.01",
                "simulation.control_period",
                "shorter than the integration step",
            ),
            (
                "[simulation]\nstep = 0.0003",
                "simulation.control_period",
                "whole multiple of the integration step",
            ),
            ("[simulation]\nduration = 1e9", "simulation.duration", "control ticks"),
            (
                "[simulation]\nduration = 100.0\nstep = 1e-8\ncontrol_period = 1e-3",
                "simulation.duration",
                "integration steps",
            ),
            ("[simulation]\ntorque_limit = [20.0, 0.0]", "simulation.torque_limit[1]", "> 0"),
            ("[simulation]\nmax_rate = -1.0", "simulation.max_rate", "> 0"),
            (
                "[simulation]\ninitial_offset = [2.0, 0.0, 0.0, 0.0]",
                "simulation.initial_offset[0]",
                "max_angle_error",
            ),
            // Disturbance.
            (
                "[[disturbance]]\nkind = \"step\"\namplitude = [1.0, 0.0]\nstart = -1.0",
                "disturbance[0].start",
                "≥ 0",
            ),
            (
                "[[disturbance]]\nkind = \"pulse\"\namplitude = [1.0, 0.0]\nstart = 1.0",
                "disturbance[0].end",
                "finite end",
            ),
            (
                "[[disturbance]]\nkind = \"sine\"\namplitude = [1.0, 0.0]",
                "disturbance[0].frequency",
                "> 0",
            ),
            // Scenario name (an output directory).
            ("[scenario]\nname = \"../x\"", "scenario.name", "must not contain"),
            ("[scenario]\nname = \"\"", "scenario.name", "empty"),
        ];
        for (text, field, why) in cases {
            let (f, msg) = refused(text);
            assert_eq!(&f, field, "{text}: {msg}");
            assert!(msg.starts_with(&format!("{field}: ")), "{msg}");
            assert!(msg.contains(why), "{text}: `{msg}` lacks `{why}`");
        }
    }

    #[test]
    fn non_finite_numbers_are_refused_except_a_disturbance_end() {
        for (text, field) in [
            ("[plant]\nm = [nan, 1.55]", "plant.m[0]"),
            ("[model]\nr = [0.1, inf]", "model.r[1]"),
            ("[trajectory]\ncenter = [-inf, 0.05]", "trajectory.center[0]"),
            ("[trajectory]\nperiod = inf", "trajectory.period"),
            ("[pole_placement]\nlambda = [nan, 1.0]", "pole_placement.lambda[0]"),
            ("[sliding]\nxi0 = [nan, 0.0]", "sliding.xi0[0]"),
            ("[sliding]\nq = [inf, 1.0]", "sliding.q[0]"),
            ("[simulation]\nduration = inf", "simulation.duration"),
            ("[simulation]\ninitial_state = [0.0, 1.5, nan, 0.0]", "simulation.initial_state[2]"),
            (
                "[[disturbance]]\nkind = \"sine\"\namplitude = [1.0, 0.0]\nfrequency = 1.0\nphase = nan",
                "disturbance[0].phase",
            ),
            (
                "[[disturbance]]\nkind = \"step\"\namplitude = [1.0, 0.0]\nend = nan",
                "disturbance[0].end",
            ),
        ] {
            let (f, msg) = refused(text);
            assert_eq!(f, field, "{text}: {msg}");
            assert!(msg.contains("not a finite number") || msg.contains("before start"), "{msg}");
        }
        // Documented exception: a step that never ends.
        Config::parse_and_validate(
            "[[disturbance]]\nkind = \"step\"\namplitude = [1.0, 0.0]\nstart = 5.0\nend = inf",
        )
        .unwrap();
    }

    #[test]
    fn non_physical_mass_matrix_is_refused() {
        // Link 1 almost without inertia under a heavy link 2: J1·J2 < h², so M(θ) of (57) is
        // singular at some θ2 and indefinite at θ2 = 0 (all values pass their own ranges).
        let text = "[model]\nm = [0.01, 10.0]\nr = [0.01, 0.2]\nj = [1e-4, 1e-4]";
        let (f, msg) = refused(text);
        assert_eq!(f, "model", "{msg}");
        assert!(
            msg.contains("not positive definite") && msg.contains("det M"),
            "{msg}"
        );
        // The rigid-body arm (M11 += m2 l1²) has det M > 0 for every θ2.
        Config::parse_and_validate(&format!("{text}\nrigid_body = true")).unwrap();
        let (f, _) = refused("[plant]\nm = [0.01, 10.0]\nr = [0.01, 0.2]\nj = [1e-4, 1e-4]");
        assert_eq!(f, "plant");
    }

    #[test]
    fn trajectory_out_of_reach_names_first_time_and_amount() {
        // Centre (0, 0.3), radius 0.12: |p|² = 0.1044 + 0.072 sin(ωt), ω = π/5. It leaves the
        // reach 0.4 m when sin(ωt) = 0.7722 (t = 1.404 s); at worst |p| = 0.42 m at t = 2.5 s.
        let text = "[trajectory]\ncenter = [0.0, 0.3]\nradius = 0.12";
        let e = Config::parse_and_validate(text).unwrap_err();
        let ConfigError::Invalid { field, message } = &e else {
            panic!("{e:?}")
        };
        assert_eq!(field, "trajectory");
        let first = ((0.16 - 0.1044) / 0.072f64).asin() / (core::f64::consts::PI / 5.0);
        assert!((first - 1.404).abs() < 1e-3);
        let first = format!("at t = {} s", sig6(first));
        assert!(message.starts_with(&first), "{message} / {first}");
        assert!(
            message.contains("up to 0.02 m beyond the reach l1 + l2 = 0.4 m"),
            "{message}"
        );
        assert!(message.contains("(at t = 2.5 s)"), "{message}");
        // A simulation shorter than the first crossing does not use that part of the circle.
        let short = format!("{text}\n[simulation]\nduration = 1.0");
        let c = Config::parse_and_validate(&short).unwrap();
        let lap = c.check_trajectory(c.trajectory.period).unwrap_err();
        assert_eq!(lap, e);
        // Inside the inner limit |l1 − l2| of unequal links.
        let (f, msg) = refused("[model]\nl = [0.35, 0.1]\nr = [0.1, 0.05]");
        assert_eq!(f, "trajectory");
        assert!(
            msg.contains("inside the inner limit |l1 − l2| = 0.25 m"),
            "{msg}"
        );
    }

    fn sig6(x: f64) -> f64 {
        format!("{x:.5e}").parse().unwrap()
    }

    #[test]
    fn trajectory_near_a_singularity_names_first_time_and_distance() {
        // Radius 0.0995: at worst |p| = 0.3995 m, cos θ2 = 0.995 at t = 2.5 s.
        let (f, msg) = refused("[trajectory]\ncenter = [0.0, 0.3]\nradius = 0.0995");
        assert_eq!(f, "trajectory");
        assert!(msg.contains("kinematic singularity"), "{msg}");
        assert!(msg.contains("cos θ2 reaches 0.995"), "{msg}");
        assert!(msg.contains("(at t = 2.5 s)"), "{msg}");
        assert!(msg.contains("singularity at θ2 = 0"), "{msg}");
        let t: f64 = msg["trajectory: at t = ".len()..]
            .split(' ')
            .next()
            .unwrap()
            .parse()
            .unwrap();
        assert!(t > 1.0 && t < 2.5, "{msg}");
        // Folded: the circle passes close to the shoulder (θ2 near π).
        let (f, msg) = refused("[trajectory]\ncenter = [0.05, 0.0]\nradius = 0.04");
        assert_eq!(f, "trajectory");
        assert!(msg.contains("singularity at θ2 = π"), "{msg}");
    }
}

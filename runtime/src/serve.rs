//! The controller as a line-oriented process (`tvsmc serve`), for co-simulation with an external
//! simulator or a hardware bridge.
//!
//! Input lines: `t th1 th2 thd1 thd2` (s, rad, rad/s; separated by whitespace and/or commas) for
//! the paper's arm, `t q_1 … q_n qd_1 … qd_n` for a URDF robot of n joints ([`serve_robot`]).
//! With an observer configured (`[estimator] kind = "eso"`) a line may carry the positions
//! alone, `t th1 th2` or `t q_1 … q_n`; the observer then estimates the rates (and d̂) from the
//! positions and the torque it answered on the previous line, so lines must come once per
//! `control_period` (the rates of a full line are not used then). Each line is answered at once
//! (flushed) with `tau1 tau2 sigma1 sigma2` (N·m, N·m, σ1, σ2), or
//! `tau_1 … tau_n sigma_1 … sigma_n`, τ as the run loop computes it ([`crate::control`]):
//! u*(t) + Δu (− d̂, + the friction feed-forward F̂ sgn q̇*), clipped to `torque_limit` if
//! configured. The discrete and super-twisting laws take their sample clock from the t values
//! (a new v whenever t enters a new sample period k = ⌊t/Ts⌋). A malformed line (wrong count,
//! not a number) gets one error line on `errors` and no torque line; blank lines and lines
//! starting with `#` are ignored.
//!
//! **Faults** (`tvsmc_controller::supervisor`, bounds of `[limits]`): a value that is NaN or
//! infinite, t not after the last accepted line's or more than `max_gap` control periods after
//! it, |q_i − q*_i(t)| > `max_angle_error`, a rate |q̇_i| > `max_rate`, gains or a torque that are
//! not finite. A fault gets an error line naming the check, the joint and the values
//! (`line 7: fault angle_error: |q_2 − q*| = 1e308 exceeds max_angle_error = 1`) and latches: no
//! torque is computed until a line `reset`, which starts the controller over (law, observer,
//! clock; no answer). Meanwhile (and on the faulty line itself) `[limits] on_fault` answers:
//! `"reject"` (the default) no torque line, only the error line (`line 8: latched fault …`);
//! `"zero"` a line of zeros; `"hold"` the last good τ (σ = 0) for at most `max_gap` lines,
//! then zeros. With `status` ([`Options`]; `tvsmc serve --status`) every answer ends with a
//! status word: `ok`, or the fault's name (`not_finite`, `time_backwards`, `time_repeated`,
//! `gap`, `angle_error`, `rate`, `gains`, `output`).

use std::io::{BufRead, Write};

use crate::config::{Config, RobotConfig};
use crate::control::{Actuation, ControlTick};
use crate::gains::{GainSource, Gains};
use crate::law::Law;
use crate::measurement::Estimation;
use crate::run::RunError;
use tvsmc_controller::supervisor::{Bounds, Fault, FaultKind, OnFault, Supervisor};

/// Why serving stopped.
#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    #[error(transparent)]
    Run(#[from] RunError),
    #[error("i/o error: {0}")]
    Io(#[from] std::io::Error),
}

/// The input fields of the arm's protocol.
const ARM_FIELDS: [&str; 5] = ["t", "th1", "th2", "thd1", "thd2"];

/// How `serve` answers.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Options {
    /// End every answer with a status word (`ok` or the fault's name).
    pub status: bool,
}

/// Parses one number per name in `names` (separated by whitespace and/or commas); NaN and
/// infinities are numbers here (the supervisor refuses them, as a fault).
pub fn parse_fields<S: AsRef<str>>(line: &str, names: &[S]) -> Result<Vec<f64>, String> {
    let fields: Vec<&str> = line
        .split(|c: char| c.is_whitespace() || c == ',')
        .filter(|s| !s.is_empty())
        .collect();
    if fields.len() != names.len() {
        let all: Vec<&str> = names.iter().map(AsRef::as_ref).collect();
        return Err(format!(
            "expected {} numbers `{}`, got {}",
            names.len(),
            all.join(" "),
            fields.len()
        ));
    }
    fields
        .iter()
        .zip(names)
        .map(|(f, name)| {
            let name = name.as_ref();
            f.parse::<f64>()
                .map_err(|_| format!("{name}: `{f}` is not a number"))
        })
        .collect()
}

/// What the protocol serves for a plant of m joints: the law and what is added to its Δu.
pub struct Controller<'a> {
    /// Gains of n = 2m states and m inputs.
    pub gains: &'a dyn GainSource,
    pub law: Box<dyn Law + Send>,
    /// The input fields, `t` then the m positions and the m rates (for messages).
    pub fields: Vec<String>,
    /// The friction feed-forward, the torque limits and whether the law sees them.
    pub actuation: Actuation,
    /// How the law sees the state: as the line gives it, or through an observer.
    pub estimation: Estimation,
    /// The period the lines are expected at (the observer's step), s.
    pub control_period: f64,
    /// The supervisor's bounds and what a fault answers (`[limits]`).
    pub bounds: Bounds,
}

/// Serves until end of input. Returns an error only when the config is invalid or i/o fails.
///
/// # Panics
/// When `gains` is not sized for the arm (n = 4, m = 2).
pub fn serve(
    config: &Config,
    gains: &dyn GainSource,
    options: Options,
    input: impl BufRead,
    output: impl Write,
    errors: impl Write,
) -> Result<(), ServeError> {
    let controller = arm_controller(config, gains)?;
    serve_with(controller, options, input, output, errors)
}

/// [`serve`] for a URDF robot: lines `t q_1 … q_n qd_1 … qd_n`, answers
/// `tau_1 … tau_n sigma_1 … sigma_n`.
pub fn serve_robot(
    config: &RobotConfig,
    gains: &dyn GainSource,
    options: Options,
    input: impl BufRead,
    output: impl Write,
    errors: impl Write,
) -> Result<(), ServeError> {
    let controller = robot_controller(config, gains)?;
    serve_with(controller, options, input, output, errors)
}

/// What [`serve`] serves for the arm's `config` on `gains`: the law, actuation, estimation and
/// bounds the run loop would use (the config validated first).
///
/// # Panics
/// When `gains` is not sized for the arm (n = 4, m = 2).
pub fn arm_controller<'a>(
    config: &Config,
    gains: &'a dyn GainSource,
) -> Result<Controller<'a>, ServeError> {
    config.validate().map_err(RunError::from)?;
    assert_eq!(
        gains.dims(),
        (4, 2),
        "the line protocol is the 2-link arm's"
    );
    // What the run loop would apply: the same actuation and estimation.
    let spec = crate::run::arm::spec(config)?;
    Ok(Controller {
        gains,
        law: config.law().map_err(RunError::from)?,
        fields: ARM_FIELDS.map(String::from).to_vec(),
        bounds: spec.bounds(),
        actuation: spec.actuation,
        estimation: spec.estimator,
        control_period: spec.control_period,
    })
}

/// What [`serve_robot`] serves for the robot's `config` on `gains`.
pub fn robot_controller<'a>(
    config: &RobotConfig,
    gains: &'a dyn GainSource,
) -> Result<Controller<'a>, ServeError> {
    let n = config.dof();
    let spec = &config.run.spec;
    let fields = std::iter::once("t".to_string())
        .chain((1..=n).map(|i| format!("q_{i}")))
        .chain((1..=n).map(|i| format!("qd_{i}")))
        .collect();
    Ok(Controller {
        gains,
        law: config.law().map_err(RunError::from)?,
        fields,
        actuation: spec.actuation.clone(),
        estimation: spec.estimator.clone(),
        control_period: spec.control_period,
        bounds: spec.bounds(),
    })
}

/// The protocol for any [`Controller`]: τ_i = u*_i + Δu_i (− d̂_i) + F̂_i sgn q̇*_i, clipped to
/// the limit.
///
/// # Panics
/// When the gains, the law and the fields are not sized for one m.
pub fn serve_with(
    c: Controller,
    options: Options,
    input: impl BufRead,
    mut output: impl Write,
    mut errors: impl Write,
) -> Result<(), ServeError> {
    let gains = c.gains;
    let fields = c.fields.clone();
    let (n, m) = gains.dims();
    assert!(fields.len() == 1 + n, "a controller of {m} channels");
    let mut session = Session::new(c)?;
    let positions = &fields[..1 + m];
    for (k, line) in input.lines().enumerate() {
        let line = line?;
        let trimmed = line.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        if trimmed == "reset" {
            session.reset();
            continue;
        }
        let count = field_count(trimmed);
        let names = match session.observes() {
            true if count == positions.len() => Ok(positions),
            true if count != fields.len() => Err(format!(
                "expected {} numbers `{}`, or {} `{}` (positions only, with the observer), got \
                 {count}",
                fields.len(),
                fields.join(" "),
                positions.len(),
                positions.join(" ")
            )),
            _ => Ok(&fields[..]),
        };
        let values = match names.and_then(|names| parse_fields(trimmed, names)) {
            Ok(v) => v,
            Err(e) => {
                writeln!(errors, "line {}: {e}", k + 1)?;
                errors.flush()?;
                continue;
            }
        };
        let (t, q) = (values[0], &values[1..1 + m]);
        let qd = (values.len() == 1 + n).then(|| &values[1 + m..]);
        let result = session.step(gains, t, q, qd);
        match &result {
            Ok(()) => {}
            Err(Faulted::Latched(f)) => {
                writeln!(errors, "line {}: latched fault {f}; send `reset`", k + 1)?
            }
            Err(Faulted::New(f)) => writeln!(errors, "line {}: fault {f}", k + 1)?,
        }
        errors.flush()?;
        let (answer, status) = match result {
            Ok(()) => (session.answer(), "ok"),
            Err(f) => match session.fault_answer() {
                None => continue,
                Some(a) => (a, f.fault().kind.name()),
            },
        };
        let mut words: Vec<String> = answer
            .tau
            .iter()
            .chain(answer.sigma)
            .map(f64::to_string)
            .collect();
        if options.status {
            words.push(status.into());
        }
        writeln!(output, "{}", words.join(" "))?;
        output.flush()?;
    }
    Ok(())
}

/// Why a [`Session::step`] computed no torque.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Faulted {
    /// A fault found at this tick, now latched.
    New(Fault),
    /// The fault latched at an earlier tick (nothing was computed).
    Latched(Fault),
}

impl Faulted {
    /// The fault.
    pub fn fault(&self) -> &Fault {
        match self {
            Faulted::New(f) | Faulted::Latched(f) => f,
        }
    }
}

/// What a tick answers: τ and σ (m values each).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Answer<'a> {
    pub tau: &'a [f64],
    pub sigma: &'a [f64],
}

/// The state [`serve_with`] keeps between lines, for one controller of m joints: the law, the
/// control tick (observer and buffers), the supervisor with its latched fault and the last good
/// τ. One [`Session::step`] is one line's tick; a step allocates nothing. The gains are the
/// caller's, given at each step (the same source every time), so that a session can be kept
/// beside any owner of its [`GainSource`] (the Python package's `Controller`).
pub struct Session {
    law: Box<dyn Law + Send>,
    actuation: Actuation,
    tick: ControlTick,
    supervisor: Supervisor,
    g: Gains,
    dx: Vec<f64>,
    /// τ of the last accepted line (what `hold` answers).
    tau: Vec<f64>,
    zeros: Vec<f64>,
}

impl Session {
    /// The session of `c` (its law, actuation, estimation, period and bounds; `c.gains` gives
    /// the sizes, and must be the source given to every [`Session::step`]).
    ///
    /// # Errors
    /// The observer's bandwidth out of range for its period.
    ///
    /// # Panics
    /// When the gains and the law are not sized for one m (n = 2m states).
    pub fn new(c: Controller) -> Result<Self, ServeError> {
        let (n, m) = c.gains.dims();
        assert!(
            n == 2 * m && c.law.channels() == m,
            "a controller of {m} channels"
        );
        let zeros = vec![0.0; m];
        let tick = ControlTick::new(c.law.as_ref(), &c.estimation, &zeros, c.control_period)
            .map_err(RunError::from)?;
        Ok(Session {
            law: c.law,
            actuation: c.actuation,
            tick,
            supervisor: Supervisor::new(c.bounds),
            g: Gains::zeros(n, m),
            dx: vec![0.0; n],
            tau: vec![0.0; m],
            zeros,
        })
    }

    /// m, the number of joints.
    pub fn joints(&self) -> usize {
        self.tau.len()
    }

    /// Whether an observer forms Δx (then positions alone are enough, and given rates are not
    /// read).
    pub fn observes(&self) -> bool {
        self.tick.observes()
    }

    /// The latched fault, if any.
    pub fn fault(&self) -> Option<&Fault> {
        self.supervisor.latched()
    }

    /// `serve`'s `reset` line: the law, the observer, the clock and the latched fault start over.
    pub fn reset(&mut self) {
        self.law.reset();
        self.tick.reset(&self.zeros);
        self.supervisor.reset();
        self.tau.fill(0.0);
    }

    /// One line's tick at `t` for the positions `q` and the rates `qd` (m values each; `None`:
    /// positions only, for an observer): the supervisor's checks, the gains of `gains`, the
    /// observer, the law and τ. `Ok`: τ and σ are [`Session::answer`]; a fault latches (a
    /// non-finite output also resets the law), and [`Session::fault_answer`] says what
    /// `[limits] on_fault` answers.
    ///
    /// # Panics
    /// When `q` or `qd` does not have m values, or `gains` is not sized as the session's.
    pub fn step(
        &mut self,
        gains: &dyn GainSource,
        t: f64,
        q: &[f64],
        qd: Option<&[f64]>,
    ) -> Result<(), Faulted> {
        let m = self.joints();
        assert!(q.len() == m && qd.is_none_or(|qd| qd.len() == m));
        if let Some(f) = self.supervisor.latched() {
            return Err(Faulted::Latched(*f));
        }
        if let Err(f) = self.tick_at(gains, t, q, qd) {
            if f.kind == FaultKind::Output {
                self.law.reset();
            }
            self.supervisor.latch(f);
            return Err(Faulted::New(f));
        }
        self.supervisor.accept(t);
        self.tau.copy_from_slice(self.tick.tau());
        self.tick.applied(&self.tau, &self.g);
        Ok(())
    }

    /// τ and σ of the last accepted tick.
    pub fn answer(&self) -> Answer<'_> {
        Answer {
            tau: &self.tau,
            sigma: self.tick.sigma(),
        }
    }

    /// What a tick with a latched fault answers (`[limits] on_fault`, the tick counted): `None`
    /// for `reject`, zeros for `zero`, the last good τ for `hold` (σ = 0).
    pub fn fault_answer(&mut self) -> Option<Answer<'_>> {
        match self.supervisor.answer() {
            OnFault::Reject => None,
            OnFault::Zero => Some(Answer {
                tau: &self.zeros,
                sigma: &self.zeros,
            }),
            OnFault::Hold => Some(Answer {
                tau: &self.tau,
                sigma: &self.zeros,
            }),
        }
    }

    /// The gains of the last tick that got them (the last step's, unless it faulted before).
    pub fn gains(&self) -> &Gains {
        &self.g
    }

    /// The tick: the supervisor's checks, the gains, the observer, the law and τ; the fault
    /// found, if any (nothing recorded then).
    fn tick_at(
        &mut self,
        gains: &dyn GainSource,
        t: f64,
        q: &[f64],
        qd: Option<&[f64]>,
    ) -> Result<(), Fault> {
        let (supervisor, g, dx) = (&self.supervisor, &mut self.g, &mut self.dx);
        supervisor.check_input(t, q, qd)?;
        gains
            .gains_into(t, g)
            .map_err(|_| Fault::of(FaultKind::Gains))?;
        let xs = g.xs();
        let m = q.len();
        supervisor.check_measurement(q, qd, &xs[..m])?;
        for i in 0..m {
            dx[i] = q[i] - xs[i];
            // Positions only: the observer writes the rates (a full line's rates are not used).
            dx[m + i] = qd.map_or(0.0, |qd| qd[i] - xs[m + i]);
        }
        self.tick.observe(t, g, |i| q[i] - xs[i], dx);
        self.tick
            .control(t, g, dx, self.law.as_mut(), &self.actuation)
            .map_err(|_| Fault::of(FaultKind::Output))
    }
}

/// The number of fields of `line` (separated by whitespace and/or commas).
fn field_count(line: &str) -> usize {
    line.split(|c: char| c.is_whitespace() || c == ',')
        .filter(|s| !s.is_empty())
        .count()
}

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
//! (a new v whenever t enters a new sample period k = ⌊t/Ts⌋). A malformed line (wrong count, not a number, not finite) or a failure of
//! the gains gets one error line on `errors` and no torque line; blank lines and lines starting
//! with `#` are ignored.

use std::io::{BufRead, Write};

use crate::config::{Config, RobotConfig};
use crate::control::{Actuation, ControlTick};
use crate::gains::{GainSource, Gains};
use crate::law::Law;
use crate::measurement::Estimation;
use crate::run::RunError;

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

/// Parses one number per name in `names` (separated by whitespace and/or commas), each finite.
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
            let x: f64 = f
                .parse()
                .map_err(|_| format!("{name}: `{f}` is not a number"))?;
            if x.is_finite() {
                Ok(x)
            } else {
                Err(format!("{name}: `{f}` is not finite"))
            }
        })
        .collect()
}

/// What the protocol serves for a plant of m joints: the law and what is added to its Δu.
pub struct Controller<'a> {
    /// Gains of n = 2m states and m inputs.
    pub gains: &'a dyn GainSource,
    pub law: Box<dyn Law>,
    /// The input fields, `t` then the m positions and the m rates (for messages).
    pub fields: Vec<String>,
    /// The friction feed-forward, the torque limits and whether the law sees them.
    pub actuation: Actuation,
    /// How the law sees the state: as the line gives it, or through an observer.
    pub estimation: Estimation,
    /// The period the lines are expected at (the observer's step), s.
    pub control_period: f64,
}

/// Serves until end of input. Returns an error only when the config is invalid or i/o fails.
///
/// # Panics
/// When `gains` is not sized for the arm (n = 4, m = 2).
pub fn serve(
    config: &Config,
    gains: &dyn GainSource,
    input: impl BufRead,
    output: impl Write,
    errors: impl Write,
) -> Result<(), ServeError> {
    config.validate().map_err(RunError::from)?;
    assert_eq!(
        gains.dims(),
        (4, 2),
        "the line protocol is the 2-link arm's"
    );
    // What the run loop would apply: the same actuation and estimation.
    let spec = crate::run::arm::spec(config)?;
    let controller = Controller {
        gains,
        law: config.law().map_err(RunError::from)?,
        fields: ARM_FIELDS.map(String::from).to_vec(),
        actuation: spec.actuation,
        estimation: spec.estimator,
        control_period: spec.control_period,
    };
    serve_with(controller, input, output, errors)
}

/// [`serve`] for a URDF robot: lines `t q_1 … q_n qd_1 … qd_n`, answers
/// `tau_1 … tau_n sigma_1 … sigma_n`.
pub fn serve_robot(
    config: &RobotConfig,
    gains: &dyn GainSource,
    input: impl BufRead,
    output: impl Write,
    errors: impl Write,
) -> Result<(), ServeError> {
    let n = config.dof();
    let spec = &config.run.spec;
    let fields = std::iter::once("t".to_string())
        .chain((1..=n).map(|i| format!("q_{i}")))
        .chain((1..=n).map(|i| format!("qd_{i}")))
        .collect();
    let controller = Controller {
        gains,
        law: config.law().map_err(RunError::from)?,
        fields,
        actuation: spec.actuation.clone(),
        estimation: spec.estimator.clone(),
        control_period: spec.control_period,
    };
    serve_with(controller, input, output, errors)
}

/// The protocol for any [`Controller`]: τ_i = u*_i + Δu_i (− d̂_i) + F̂_i sgn q̇*_i, clipped to
/// the limit.
///
/// # Panics
/// When the gains, the law and the fields are not sized for one m.
pub fn serve_with(
    mut c: Controller,
    input: impl BufRead,
    mut output: impl Write,
    mut errors: impl Write,
) -> Result<(), ServeError> {
    let (n, m) = c.gains.dims();
    assert!(
        n == 2 * m && c.law.channels() == m && c.fields.len() == 1 + n,
        "a controller of {m} channels"
    );
    let mut tick = ControlTick::new(
        c.law.as_ref(),
        &c.estimation,
        &vec![0.0; m],
        c.control_period,
    )
    .map_err(RunError::from)?;
    let positions = &c.fields[..1 + m];
    let mut g = Gains::zeros(n, m);
    let mut dx = vec![0.0; n];
    let mut tau = vec![0.0; m];
    for (k, line) in input.lines().enumerate() {
        let line = line?;
        let trimmed = line.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let count = field_count(trimmed);
        let names = match tick.observes() {
            true if count == positions.len() => Ok(positions),
            true if count != c.fields.len() => Err(format!(
                "expected {} numbers `{}`, or {} `{}` (positions only, with the observer), got \
                 {count}",
                c.fields.len(),
                c.fields.join(" "),
                positions.len(),
                positions.join(" ")
            )),
            _ => Ok(&c.fields[..]),
        };
        let reply = names
            .and_then(|names| parse_fields(trimmed, names))
            .and_then(|v| {
                let (t, x) = (v[0], &v[1..]);
                c.gains
                    .gains_into(t, &mut g)
                    .map_err(|e| format!("gains at t = {t} s: {e}"))?;
                let xs = g.xs();
                for i in 0..x.len() {
                    dx[i] = x[i] - xs[i];
                }
                tick.observe(t, &g, |i| x[i] - xs[i], &mut dx);
                tick.control(t, &g, &dx, c.law.as_mut(), &c.actuation)
                    .map_err(|e| match e {
                        RunError::NonFinite { t, quantity } => {
                            format!("non-finite {quantity} at t = {t} s")
                        }
                        e => e.to_string(),
                    })?;
                tau.copy_from_slice(tick.tau());
                tick.applied(&tau, &g);
                let words: Vec<String> =
                    tau.iter().chain(tick.sigma()).map(f64::to_string).collect();
                Ok(words.join(" "))
            });
        match reply {
            Ok(r) => {
                writeln!(output, "{r}")?;
                output.flush()?;
            }
            Err(e) => {
                writeln!(errors, "line {}: {e}", k + 1)?;
                errors.flush()?;
            }
        }
    }
    Ok(())
}

/// The number of fields of `line` (separated by whitespace and/or commas).
fn field_count(line: &str) -> usize {
    line.split(|c: char| c.is_whitespace() || c == ',')
        .filter(|s| !s.is_empty())
        .count()
}

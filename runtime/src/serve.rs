//! The controller as a line-oriented process (`tvsmc serve`), for co-simulation with an external
//! simulator or a hardware bridge.
//!
//! Input lines: `t th1 th2 thd1 thd2` (s, rad, rad/s; separated by whitespace and/or commas) for
//! the paper's arm, `t q_1 … q_n qd_1 … qd_n` for a URDF robot of n joints ([`serve_robot`]).
//! Each is answered at once (flushed) with `tau1 tau2 sigma1 sigma2` (N·m, N·m, σ1, σ2), or
//! `tau_1 … tau_n sigma_1 … sigma_n`, τ as the scenario runner computes it: u*(t) + Δu
//! (+ the friction feed-forward F̂ sgn q̇*), clipped to `torque_limit` if configured. The
//! discrete law takes its sample clock from the t values (a new v whenever t enters a new sample
//! period k = ⌊t/Ts⌋). A malformed line (wrong count, not a number, not finite) or a failure of
//! the gains gets one error line on `errors` and no torque line; blank lines and lines starting
//! with `#` are ignored.

use std::io::{BufRead, Write};

use crate::config::{Config, RobotConfig};
use crate::gains::{GainSource, Gains};
use crate::law::Law;
use crate::run::applied_input;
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
    /// Coulomb levels F̂ of the friction feed-forward F̂_i sgn q̇*_i; `None`: off.
    pub feedforward: Option<Vec<f64>>,
    /// Symmetric torque limits (`inf`: none); `None`: no limit.
    pub torque_limit: Option<Vec<f64>>,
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
    let controller = Controller {
        gains,
        law: config.law().map_err(RunError::from)?,
        fields: ARM_FIELDS.map(String::from).to_vec(),
        feedforward: config
            .feedforward
            .friction
            .then(|| config.model.friction.to_vec()),
        torque_limit: config.simulation.torque_limit.map(|l| l.to_vec()),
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
    let fields = std::iter::once("t".to_string())
        .chain((1..=n).map(|i| format!("q_{i}")))
        .chain((1..=n).map(|i| format!("qd_{i}")))
        .collect();
    let controller = Controller {
        gains,
        law: config.law().map_err(RunError::from)?,
        fields,
        feedforward: config.run.spec.friction_feedforward.clone(),
        torque_limit: config.run.spec.torque_limit.clone(),
    };
    serve_with(controller, input, output, errors)
}

/// The protocol for any [`Controller`]: τ_i = u*_i + Δu_i + F̂_i sgn q̇*_i, clipped to the limit.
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
    let mut g = Gains::zeros(n, m);
    let mut out = c.law.output();
    let mut dx = vec![0.0; n];
    let mut tau = vec![0.0; m];
    for (k, line) in input.lines().enumerate() {
        let line = line?;
        let trimmed = line.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let reply = parse_fields(trimmed, &c.fields).and_then(|v| {
            let (t, x) = (v[0], &v[1..]);
            c.gains
                .gains_into(t, &mut g)
                .map_err(|e| format!("gains at t = {t} s: {e}"))?;
            let (xs, us) = (g.xs(), g.us());
            for i in 0..n {
                dx[i] = x[i] - xs[i];
            }
            c.law.control(t, &g, &dx, &mut out);
            for (i, tau) in tau.iter_mut().enumerate() {
                *tau = applied_input(
                    i,
                    (us, &out.du),
                    &xs[m..],
                    c.feedforward.as_deref(),
                    c.torque_limit.as_deref(),
                )
                .0;
            }
            if tau.iter().chain(&out.sigma).all(|v| v.is_finite()) {
                let words: Vec<String> = tau.iter().chain(&out.sigma).map(f64::to_string).collect();
                Ok(words.join(" "))
            } else {
                Err(format!("non-finite torque at t = {t} s"))
            }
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

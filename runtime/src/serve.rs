//! The controller as a line-oriented process (`tvsmc serve`), for co-simulation with an external
//! simulator or a hardware bridge.
//!
//! Input lines: `t th1 th2 thd1 thd2` (s, rad, rad/s; separated by whitespace and/or commas).
//! Each is answered at once (flushed) with `tau1 tau2 sigma1 sigma2` (N·m, N·m, σ1, σ2), τ as
//! the scenario runner computes it: u*(t) + Δu (+ D̂(θ̇*)), clipped to `torque_limit` if
//! configured. The discrete law takes its sample clock from the t values (a new v whenever t
//! enters a new sample period k = ⌊t/Ts⌋). A malformed line (wrong count, not a number, not
//! finite) or a failure of the gains gets one error line on `errors` and no torque line; blank
//! lines and lines starting with `#` are ignored.

use std::io::{BufRead, Write};

use crate::config::Config;
use crate::gains::{GainSource, Gains};

use crate::scenario::{friction_feedforward, limit_torque, RunError};

/// Why serving stopped.
#[derive(Debug, thiserror::Error)]
pub enum ServeError {
    #[error(transparent)]
    Run(#[from] RunError),
    #[error("i/o error: {0}")]
    Io(#[from] std::io::Error),
}

/// Parses `t th1 th2 thd1 thd2`.
pub fn parse_line(line: &str) -> Result<[f64; 5], String> {
    let fields: Vec<&str> = line
        .split(|c: char| c.is_whitespace() || c == ',')
        .filter(|s| !s.is_empty())
        .collect();
    if fields.len() != 5 {
        return Err(format!(
            "expected 5 numbers `t th1 th2 thd1 thd2`, got {}",
            fields.len()
        ));
    }
    let names = ["t", "th1", "th2", "thd1", "thd2"];
    let mut v = [0.0; 5];
    for (i, f) in fields.iter().enumerate() {
        let x: f64 = f
            .parse()
            .map_err(|_| format!("{}: `{f}` is not a number", names[i]))?;
        if !x.is_finite() {
            return Err(format!("{}: `{f}` is not finite", names[i]));
        }
        v[i] = x;
    }
    Ok(v)
}

/// Serves until end of input. Returns an error only when the config is invalid or i/o fails.
///
/// # Panics
/// When `gains` is not sized for the arm (n = 4, m = 2).
pub fn serve(
    config: &Config,
    gains: &dyn GainSource,
    input: impl BufRead,
    mut output: impl Write,
    mut errors: impl Write,
) -> Result<(), ServeError> {
    config.validate().map_err(RunError::from)?;
    let mut law = config.law().map_err(RunError::from)?;
    assert_eq!(
        gains.dims(),
        (4, 2),
        "the line protocol is the 2-link arm's"
    );
    let mut g = Gains::zeros(4, 2);
    let mut out = law.output();
    for (n, line) in input.lines().enumerate() {
        let line = line?;
        let trimmed = line.trim();
        if trimmed.is_empty() || trimmed.starts_with('#') {
            continue;
        }
        let reply = parse_line(trimmed).and_then(|[t, th1, th2, thd1, thd2]| {
            gains
                .gains_into(t, &mut g)
                .map_err(|e| format!("gains at t = {t} s: {e}"))?;
            let (xs, us) = (g.xs(), g.us());
            let x = [th1, th2, thd1, thd2];
            let dx: [f64; 4] = std::array::from_fn(|i| x[i] - xs[i]);
            law.control(t, &g, &dx, &mut out);
            let ff = friction_feedforward(config, [xs[2], xs[3]]);
            let (tau, _) = limit_torque(
                config,
                [us[0] + out.du[0] + ff[0], us[1] + out.du[1] + ff[1]],
            );
            if tau.iter().chain(&out.sigma).all(|v| v.is_finite()) {
                Ok(format!(
                    "{} {} {} {}",
                    tau[0], tau[1], out.sigma[0], out.sigma[1]
                ))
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
                writeln!(errors, "line {}: {e}", n + 1)?;
                errors.flush()?;
            }
        }
    }
    Ok(())
}

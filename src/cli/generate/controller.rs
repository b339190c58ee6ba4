//! The whole controller of a robot crate: `src/controller.rs` and the vendored tvsmc-controller
//! are emitted by [`tvsmc_build::controller`] (re-exported here; a build script's
//! `tvsmc_build::ControllerBuilder` writes the same module), and the self-check's ticks are
//! recorded here: `tvsmc serve`'s answers to a sequence of measurements, which the crate's
//! `Controller` must reproduce (`tests/selfcheck.rs`, `tests/c/ticks.h`).

pub use tvsmc_build::controller::*;

use super::{round_to, CliError};
use std::fmt::Write as _;
use tvsmc_codegen::Precision;
use tvsmc_runtime::config::RobotConfig;
use tvsmc_runtime::gains::{GainSource, Gains};
use tvsmc_runtime::measurement::Estimation;

/// Ticks of the self-check: 1 ms apart from t = 0, across several of the law's sample instants.
pub const TICKS: usize = 40;

/// One recorded tick: its time, the measured q (and q̇ without an observer), in the crate's
/// precision, and `tvsmc serve`'s τ and σ for them.
pub struct RecordedTick {
    pub t: f64,
    pub q: Vec<f64>,
    pub qd: Option<Vec<f64>>,
    pub tau: Vec<f64>,
    pub sigma: Vec<f64>,
}

/// `tvsmc serve`'s answers to [`TICKS`] lines on the config's controller: the reference offset
/// by 10–30 mrad per joint (a slow wave, never through 0, so no sgn flips between precisions)
/// and its rate, the values rounded to `precision` first.
pub fn record_ticks(
    config: &RobotConfig,
    precision: Precision,
) -> Result<Vec<RecordedTick>, CliError> {
    let n = config.dof();
    let source = config.gain_source().map_err(CliError::Design)?;
    let mut g = Gains::zeros(2 * n, n);
    let observes = !matches!(config.run.spec.estimator, Estimation::Direct);
    let mut input = String::new();
    let mut ticks = Vec::with_capacity(TICKS);
    for k in 0..TICKS {
        let t = k as f64 * 1e-3;
        source
            .gains_into(t, &mut g)
            .map_err(|e| CliError::Check(format!("gains at t = {t} s: {e}")))?;
        let phase = |i: usize| 7.0 * t + i as f64;
        let q: Vec<f64> = (0..n)
            .map(|i| round_to(precision, g.xs()[i] + 0.02 * (1.0 + 0.5 * phase(i).sin())))
            .collect();
        let qd: Option<Vec<f64>> = (!observes).then(|| {
            (0..n)
                .map(|i| round_to(precision, g.xs()[n + i] + 0.07 * phase(i).cos()))
                .collect()
        });
        let words: Vec<String> = std::iter::once(t)
            .chain(q.iter().copied())
            .chain(qd.iter().flatten().copied())
            .map(|v| v.to_string())
            .collect();
        input.push_str(&words.join(" "));
        input.push('\n');
        ticks.push(RecordedTick {
            t,
            q,
            qd,
            tau: Vec::new(),
            sigma: Vec::new(),
        });
    }
    let (mut out, mut err) = (Vec::new(), Vec::new());
    tvsmc_runtime::serve::serve_robot(
        config,
        &source,
        tvsmc_runtime::serve::Options::default(),
        input.as_bytes(),
        &mut out,
        &mut err,
    )
    .map_err(|e| CliError::Check(format!("recording the controller's ticks: {e}")))?;
    let answers = String::from_utf8_lossy(&out);
    let answers: Vec<&str> = answers.lines().collect();
    if !err.is_empty() || answers.len() != TICKS {
        return Err(CliError::Check(format!(
            "recording the controller's ticks: tvsmc serve answered {} of {TICKS} lines: {}",
            answers.len(),
            String::from_utf8_lossy(&err).trim()
        )));
    }
    for (tick, line) in ticks.iter_mut().zip(answers) {
        let v: Vec<f64> = line
            .split(' ')
            .map(|w| w.parse().expect("serve prints numbers"))
            .collect();
        tick.tau = v[..n].to_vec();
        tick.sigma = v[n..].to_vec();
    }
    Ok(ticks)
}

/// The self-check's test of the `Controller` against the recorded ticks.
pub fn ticks_test(krate: &str, precision: Precision, ticks: &[RecordedTick]) -> String {
    let ty = precision.type_name();
    let n = ticks[0].q.len();
    let mut s = format!(
        "\n/// One tick: time, measured q (and q̇ without an observer), `tvsmc serve`'s τ and σ.\n\
         struct Recorded {{\n    t: f64,\n    q: [{ty}; {n}],\n    qd: Option<[{ty}; {n}]>,\n    \
         tau: [f64; {n}],\n    sigma: [f64; {n}],\n}}\n\n\
         /// `tvsmc serve`'s answers to {TICKS} lines 1 ms apart on the config's controller.\n\
         static TICKS: [Recorded; {}] = [\n",
        ticks.len()
    );
    for k in ticks {
        let _ = write!(
            s,
            "    Recorded {{\n        t: {:?},\n        q: {},\n        qd: {},\n        tau: {},\n        \
             sigma: {},\n    }},\n",
            k.t,
            array(precision, &k.q),
            k.qd
                .as_ref()
                .map_or("None".into(), |qd| format!("Some({})", array(precision, qd))),
            f64s(&k.tau),
            f64s(&k.sigma),
        );
    }
    let _ = write!(
        s,
        r#"];

/// The crate's `Controller` on the config's values answers as `tvsmc serve` did, tick after
/// tick (its law's sample clock, held v, integrator and observer evolving the same way).
#[test]
fn the_controller_answers_as_tvsmc_serve() {{
    use {krate}::controller::{{Controller, DEFAULT_PARAMS}};
    let mut ctl = Controller::new(DEFAULT_PARAMS).expect("the config's values are valid");
    let (mut worst, mut failures) = ([0.0f64; 2], Vec::new());
    for k in &TICKS {{
        let at = format!("t = {{}} s", k.t);
        let tick = *ctl.try_step(k.t, &k.q, k.qd.as_ref()).expect("a tick");
        let (f, w, e) = ("Controller::try_step", &mut worst, &mut failures);
        compare(f, "tau", &at, &tick.tau, &k.tau, &mut w[0], e);
        compare(f, "sigma", &at, &tick.sigma, &k.sigma, &mut w[1], e);
    }}
    conclude("Controller::try_step", &["tau", "sigma"], &worst, &failures);
    // Bad input: zero torque, the fault latched until reset.
    let q = TICKS[1].q;
    assert_eq!(ctl.step(f64::NAN, &q, TICKS[1].qd.as_ref()), [0.0; {n}]);
    assert!(ctl.fault().is_some());
    ctl.reset();
    assert!(ctl.fault().is_none());
}}
"#
    );
    s
}

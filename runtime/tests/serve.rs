//! `serve`: one answer per valid line, flushed; errors on stderr and no torque for bad lines;
//! the discrete law's sample clock follows the t values. Its faults (`[limits]`,
//! `tvsmc_controller::supervisor`): each class of bad line — an implausible position or rate,
//! NaN and infinite values, t decreasing, t repeated, a gap of lost ticks — with each `on_fault`
//! setting: the error line naming the check and the joint, the answer (none, zeros, the last good
//! τ), the latch until `reset`, and the status column.

use tvsmc_runtime::config::Config;
use tvsmc_runtime::gains::GainSource;
use tvsmc_runtime::numeric_source::NumericSource;
use tvsmc_runtime::serve::{serve, Options};

#[test]
fn answers_valid_lines_and_reports_bad_ones() {
    let c = Config::parse_and_validate(tvsmc_runtime::scenarios::scenario("s2-pp-dsmc").unwrap())
        .unwrap();
    let g = NumericSource::new(&c.model_params(), &c.circle(), &c.design()).unwrap();
    let x0 = g.gains(0.0).unwrap().xs().to_vec();
    let input = format!(
        "{} {} {} {} {}\n\n0.005, {}, {}, {}, {}\n0.01 1 2 3\n0.01 a 2 3 4\n# comment\n0.01\t{} {} {} {}\n",
        0.0, x0[0] - 0.05, x0[1] + 0.1, x0[2], x0[3],
        x0[0] - 0.04, x0[1] + 0.09, x0[2], x0[3],
        x0[0] - 0.03, x0[1] + 0.08, x0[2], x0[3],
    );
    let (mut out, mut err) = (Vec::new(), Vec::new());
    serve(
        &c,
        &g,
        Options::default(),
        input.as_bytes(),
        &mut out,
        &mut err,
    )
    .unwrap();
    let out = String::from_utf8(out).unwrap();
    let err = String::from_utf8(err).unwrap();
    let lines: Vec<Vec<f64>> = out
        .lines()
        .map(|l| l.split(' ').map(|v| v.parse().unwrap()).collect())
        .collect();
    assert_eq!(lines.len(), 3, "{out}");
    assert!(lines.iter().all(|l| l.len() == 4));
    assert_eq!(err.lines().count(), 2, "{err}");
    assert!(
        err.contains("line 4") && err.contains("line 5") && err.contains("th1"),
        "{err}"
    );
    // Same answers as the law driven directly with the same t values.
    let mut l = c.law().unwrap();
    let mut o = l.output();
    let states = [
        (0.0, [x0[0] - 0.05, x0[1] + 0.1, x0[2], x0[3]]),
        (0.005, [x0[0] - 0.04, x0[1] + 0.09, x0[2], x0[3]]),
        (0.01, [x0[0] - 0.03, x0[1] + 0.08, x0[2], x0[3]]),
    ];
    for (k, (t, x)) in states.iter().enumerate() {
        let gt = g.gains(*t).unwrap();
        let (xs, us) = (gt.xs(), gt.us());
        let dx: [f64; 4] = std::array::from_fn(|i| x[i] - xs[i]);
        l.control(*t, &gt, &dx, &mut o);
        let ff: [f64; 2] = if c.feedforward.friction {
            std::array::from_fn(|i| c.model.friction[i] * tvsmc_runtime::law::sgn(xs[2 + i]))
        } else {
            [0.0; 2]
        };
        let tau = [us[0] + o.du[0] + ff[0], us[1] + o.du[1] + ff[1]];
        assert_eq!(lines[k], vec![tau[0], tau[1], o.sigma[0], o.sigma[1]]);
    }
}

/// Scenario s3 (disturbance, 20 N·m limit) for `duration` s with the super-twisting law,
/// saturation-aware, on the observer.
fn observed_s3(duration: f64) -> Config {
    let mut c =
        Config::parse_and_validate(tvsmc_runtime::scenarios::scenario("s3-pp-dsmc-dist").unwrap())
            .unwrap();
    c.estimator.kind = Some(tvsmc_runtime::config::estimator::EstimatorKind::Eso);
    c.sliding.law = tvsmc_runtime::config::LawKind::SuperTwisting;
    c.sliding.saturation_aware = true;
    c.simulation.duration = duration;
    c
}

/// With an observer, lines of positions alone are answered with the τ the run loop applied on
/// the same positions (the observer in both sees the same Δq and the same previous τ), bit for
/// bit, for the super-twisting law with saturation awareness and d̂ compensation.
#[test]
fn positions_alone_with_an_observer_give_the_run_loops_torque() {
    let mut c = observed_s3(1.0);
    c.simulation.initial_offset[2] = 0.0;
    c.simulation.initial_offset[3] = 0.0;
    let g = NumericSource::new(&c.model_params(), &c.circle(), &c.design()).unwrap();
    let run = tvsmc_runtime::run::arm::simulate(&c, &g).unwrap();
    let mut input = String::new();
    for r in run.record.iter() {
        input.push_str(&format!("{} {} {}\n", r.t(), r.q()[0], r.q()[1]));
    }
    // A line of three numbers is still wrong: the message names both forms.
    input.push_str("1.5 0.1 0.2 0.3\n");
    let (mut out, mut err) = (Vec::new(), Vec::new());
    serve(
        &c,
        &g,
        Options::default(),
        input.as_bytes(),
        &mut out,
        &mut err,
    )
    .unwrap();
    let out = String::from_utf8(out).unwrap();
    let err = String::from_utf8(err).unwrap();
    assert_eq!(out.lines().count(), run.record.len(), "{err}");
    for (line, r) in out.lines().zip(run.record.iter()) {
        let v: Vec<f64> = line.split(' ').map(|v| v.parse().unwrap()).collect();
        assert_eq!(&v[..2], r.tau(), "t = {}", r.t());
        assert_eq!(&v[2..], r.sigma(), "t = {}", r.t());
    }
    assert!(
        err.contains("or 3 `t th1 th2` (positions only, with the observer), got 4"),
        "{err}"
    );
}

/// An encoder glitch (one line's angle 0.1 rad off) through the observer: the torque stays
/// within the limit except on at most one line, and a second later the answers are within 5 %
/// of the limit of the clean lines'. (The lines replay a clean run, so the plant never felt the
/// glitch's torque: the observer reads the difference as a disturbance and keeps a small offset
/// that a closed loop would not; `examples/embedded/tests/observer.rs` closes the loop.)
#[test]
fn an_encoder_glitch_saturates_at_most_one_tick() {
    let mut c = observed_s3(3.0);
    c.simulation.initial_offset = [0.0; 4];
    let limit = c.simulation.torque_limit.expect("s3 has a limit");
    let g = NumericSource::new(&c.model_params(), &c.circle(), &c.design()).unwrap();
    let run = tvsmc_runtime::run::arm::simulate(&c, &g).unwrap();
    let lines = |glitch: bool| {
        let mut input = String::new();
        for (k, r) in run.record.iter().enumerate() {
            let q0 = r.q()[0] + if glitch && k == 1500 { 0.1 } else { 0.0 };
            input.push_str(&format!("{} {} {}\n", r.t(), q0, r.q()[1]));
        }
        let (mut out, mut err) = (Vec::new(), Vec::new());
        serve(
            &c,
            &g,
            Options::default(),
            input.as_bytes(),
            &mut out,
            &mut err,
        )
        .unwrap();
        assert!(err.is_empty(), "{}", String::from_utf8_lossy(&err));
        String::from_utf8(out)
            .unwrap()
            .lines()
            .map(|l| {
                l.split(' ')
                    .map(|v| v.parse().unwrap())
                    .collect::<Vec<f64>>()
            })
            .collect::<Vec<_>>()
    };
    let (clean, glitched) = (lines(false), lines(true));
    let at_limit = |a: &[Vec<f64>]| {
        a.iter()
            .filter(|v| (0..2).any(|i| v[i].abs() >= limit[i]))
            .count()
    };
    assert_eq!(at_limit(&clean), 0);
    assert!(
        at_limit(&glitched) <= 1,
        "{} ticks at the limit",
        at_limit(&glitched)
    );
    let gap = |k: usize| {
        (0..2)
            .map(|i| (glitched[k][i] - clean[k][i]).abs())
            .fold(0.0, f64::max)
    };
    assert!(gap(1500) > 0.0);
    assert!(
        gap(2500) < 0.05 * limit[0],
        "{} N m a second later",
        gap(2500)
    );
}

/// Scenario s2 (discrete law, full-state lines) with `on_fault`.
fn config(on_fault: &str) -> Config {
    let text = tvsmc_runtime::scenarios::scenario("s2-pp-dsmc").unwrap();
    let text = format!("{text}\n[limits]\non_fault = \"{on_fault}\"\n");
    Config::parse_and_validate(&text).unwrap()
}

/// A full-state line at t, `off` rad behind the reference on both joints.
fn line(g: &dyn GainSource, t: f64, off: f64) -> String {
    let x = g.gains(t).unwrap().xs().to_vec();
    format!("{t} {} {} {} {}", x[0] - off, x[1] - off, x[2], x[3])
}

struct Served {
    out: Vec<Vec<String>>,
    err: Vec<String>,
}

fn run(c: &Config, input: &str, status: bool) -> Served {
    let g = NumericSource::new(&c.model_params(), &c.circle(), &c.design()).unwrap();
    let (mut out, mut err) = (Vec::new(), Vec::new());
    serve(
        c,
        &g,
        Options { status },
        input.as_bytes(),
        &mut out,
        &mut err,
    )
    .unwrap();
    Served {
        out: String::from_utf8(out)
            .unwrap()
            .lines()
            .map(|l| l.split(' ').map(String::from).collect())
            .collect(),
        err: String::from_utf8(err)
            .unwrap()
            .lines()
            .map(String::from)
            .collect(),
    }
}

/// The bad third line of each fault class, its name and a word its message must hold.
fn faults(g: &dyn GainSource) -> Vec<(String, &'static str, &'static str)> {
    let ok = line(g, 0.002, 0.01);
    let words: Vec<&str> = ok.split(' ').collect();
    let with = |k: usize, v: &str| {
        let mut w = words.clone();
        w[k] = v;
        w.join(" ")
    };
    vec![
        (with(1, "1e308"), "angle_error", "q_1"),
        (with(2, "1.9"), "angle_error", "q_2"),
        (with(3, "-80"), "rate", "qd_1"),
        (with(2, "nan"), "not_finite", "q_2 = NaN"),
        (with(4, "inf"), "not_finite", "qd_2 = inf"),
        (with(0, "NaN"), "not_finite", "t = NaN"),
        (
            line(g, -5.0, 0.01),
            "time_backwards",
            "before the last accepted",
        ),
        (line(g, 0.001, 0.01), "time_repeated", "repeats"),
        (line(g, 0.5, 0.01), "gap", "max_gap = 0.005 s"),
    ]
}

#[test]
fn each_fault_with_each_on_fault_setting() {
    for on_fault in ["reject", "zero", "hold"] {
        let c = config(on_fault);
        let g = NumericSource::new(&c.model_params(), &c.circle(), &c.design()).unwrap();
        for (bad, name, word) in faults(&g) {
            // Two good lines, the bad one, a good one (latched), reset, a good one.
            let input = [
                line(&g, 0.0, 0.01),
                line(&g, 0.001, 0.01),
                bad.clone(),
                line(&g, 0.003, 0.01),
                "reset".into(),
                line(&g, 0.004, 0.01),
            ]
            .join("\n");
            let s = run(&c, &input, true);
            let at = format!("{on_fault}, {name} ({bad})");
            assert_eq!(s.err.len(), 2, "{at}: {:?}", s.err);
            assert!(
                s.err[0].starts_with(&format!("line 3: fault {name}: ")),
                "{at}: {}",
                s.err[0]
            );
            assert!(s.err[0].contains(word), "{at}: {}", s.err[0]);
            assert!(
                s.err[1].starts_with(&format!("line 4: latched fault {name}: ")),
                "{at}: {}",
                s.err[1]
            );
            let status: Vec<&str> = s.out.iter().map(|l| l.last().unwrap().as_str()).collect();
            let good = &s.out[1][..2];
            match on_fault {
                "reject" => assert_eq!(status, ["ok", "ok", "ok"], "{at}"),
                _ => {
                    assert_eq!(status, ["ok", "ok", name, name, "ok"], "{at}");
                    for l in &s.out[2..4] {
                        let expected: Vec<&str> = match on_fault {
                            "zero" => vec!["0", "0"],
                            _ => good.iter().map(String::as_str).collect(),
                        };
                        assert_eq!(l[..2], expected[..], "{at}: τ");
                        assert_eq!(l[2..4], ["0", "0"], "{at}: σ");
                    }
                }
            }
            // After reset the controller starts over: the last line is answered as the first
            // line of a fresh run at its time.
            let fresh = run(&c, &line(&g, 0.004, 0.01), true);
            assert_eq!(s.out.last(), fresh.out.first(), "{at}");
        }
    }
}

#[test]
fn hold_answers_the_last_torque_for_max_gap_lines_then_zero() {
    let c = config("hold");
    let g = NumericSource::new(&c.model_params(), &c.circle(), &c.design()).unwrap();
    let mut input = vec![line(&g, 0.0, 0.01), format!("{} nan 0 0 0", 0.001)];
    input.extend((2..10).map(|k| line(&g, k as f64 * 1e-3, 0.01)));
    let s = run(&c, &input.join("\n"), false);
    assert_eq!(s.out.len(), 10);
    for (k, l) in s.out.iter().enumerate().skip(1) {
        // The faulty line and the next four hold (max_gap = 5), then zeros.
        let expected: Vec<&str> = if k <= 5 {
            s.out[0][..2].iter().map(String::as_str).collect()
        } else {
            vec!["0", "0"]
        };
        assert_eq!(l[..2], expected[..], "line {}", k + 1);
        assert_eq!(l.len(), 4, "no status column without --status");
    }
}

#[test]
fn limits_replace_the_simulation_keys_and_are_validated() {
    let text = tvsmc_runtime::scenarios::scenario("s2-pp-dsmc").unwrap();
    let c = Config::parse_and_validate(&format!(
        "{text}\n[limits]\nmax_angle_error = 0.2\nmax_gap = 2\n"
    ))
    .unwrap();
    let g = NumericSource::new(&c.model_params(), &c.circle(), &c.design()).unwrap();
    let input = [
        line(&g, 0.0, 0.01),
        line(&g, 0.001, 0.25),
        "reset".into(),
        line(&g, 0.0, 0.01),
        line(&g, 0.003, 0.01),
    ]
    .join("\n");
    let s = run(&c, &input, false);
    assert_eq!(s.out.len(), 2, "{:?}", s.err);
    assert!(
        s.err[0].contains("exceeds max_angle_error = 0.2"),
        "{:?}",
        s.err
    );
    assert!(s.err[1].starts_with("line 5: fault gap: "), "{:?}", s.err);
    for (bad, key) in [
        ("max_gap = 0", "limits.max_gap"),
        ("on_fault = \"ignore\"", "limits.on_fault"),
        ("max_torque_rate = [1.0]", "limits.max_torque_rate"),
    ] {
        let e = Config::parse_and_validate(&format!("{text}\n[limits]\n{bad}\n")).unwrap_err();
        assert!(e.to_string().contains(key), "{bad}: {e}");
    }
}

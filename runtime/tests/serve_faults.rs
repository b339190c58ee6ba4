//! `serve`'s faults (`[limits]`, `tvsmc_controller::supervisor`): each class of bad line —
//! an implausible position or rate, NaN and infinite values, t decreasing, t repeated, a gap of
//! lost ticks — with each `on_fault` setting: the error line naming the check and the joint,
//! the answer (none, zeros, the last good τ), the latch until `reset`, and the status column.

use tvsmc_runtime::config::Config;
use tvsmc_runtime::gains::GainSource;
use tvsmc_runtime::numeric_source::NumericSource;
use tvsmc_runtime::serve::{serve, Options};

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

//! `tvsmc serve`: through the binary (`--status`, a fault latched until `reset`, exit 0 at the
//! end of input: a fault is an answer, not a failure of the process), and a soak test of the
//! protocol (issue 22): 10⁶ lines on the paper's arm (scenario s3, the discrete law, generated
//! gains), 1 % of them garbage or faults of every kind in seeded random order, `on_fault =
//! "reject"`: no crash, a torque line for every valid line and none for the others, and the valid
//! lines' answers equal those of a clean run of the same valid lines with the `reset`s at the same
//! points. Prints the lines per second.

use std::io::Write;
use std::process::{Command, Stdio};
use std::time::Instant;
use tvsmc::generated::GeneratedSource;
use tvsmc_runtime::config::Config;
use tvsmc_runtime::gains::{GainSource, Gains};
use tvsmc_runtime::serve::{serve, Options};

#[test]
fn status_column_fault_and_reset() {
    let c = Config::default();
    let g = GeneratedSource::new(&c.model_params(), &c.circle(), &c.design()).unwrap();
    let line = |t: f64| {
        let x = g.gains(t).unwrap().xs().to_vec();
        format!("{t} {} {} {} {}\n", x[0] - 0.01, x[1], x[2], x[3])
    };
    let input = [
        line(0.0),
        "0.001 nan 0.5 0 0\n".into(),
        line(0.002),
        "reset\n".into(),
        line(0.003),
    ]
    .concat();
    let mut child = Command::new(env!("CARGO_BIN_EXE_tvsmc"))
        .args(["serve", "--status"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert_eq!(out.status.code(), Some(0));
    let stdout = String::from_utf8(out.stdout).unwrap();
    let stderr = String::from_utf8(out.stderr).unwrap();
    let status: Vec<&str> = stdout
        .lines()
        .map(|l| l.rsplit(' ').next().unwrap())
        .collect();
    assert_eq!(status, ["ok", "ok"], "{stdout}");
    assert!(
        stdout.lines().all(|l| l.split(' ').count() == 5),
        "{stdout}"
    );
    let errors: Vec<&str> = stderr.lines().collect();
    assert_eq!(errors.len(), 2, "{stderr}");
    assert_eq!(
        errors[0],
        "line 2: fault not_finite: q_1 = NaN is not finite"
    );
    assert!(
        errors[1].starts_with("line 3: latched fault not_finite"),
        "{stderr}"
    );
}

const LINES: usize = 1_000_000;

/// xorshift64*, seeded.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_f491_4f6c_dd1d)
    }
    fn below(&mut self, n: u64) -> u64 {
        self.next() % n
    }
}

#[test]
fn a_million_lines_with_faults_and_garbage() {
    let text = tvsmc_runtime::scenarios::scenario("s3-pp-dsmc-dist").unwrap();
    let c = Config::parse_and_validate(text).unwrap();
    let g = GeneratedSource::new(&c.model_params(), &c.circle(), &c.design()).unwrap();
    let mut gains = Gains::zeros(4, 2);
    let mut rng = Rng(0x50a6_0022);
    // The soak's input, and the clean run's: the valid lines and the resets only.
    let (mut soak, mut clean) = (String::new(), String::new());
    let (mut valid, mut bad) = (0usize, 0usize);
    let mut k = 0usize;
    let mut last_t = 0.0;
    // Whether a valid line came since the last reset: a time fault needs a last accepted t.
    let mut accepted = false;
    while valid + bad < LINES {
        let t = k as f64 * 1e-3;
        if k > 0 && rng.below(100) == 0 {
            // A bad line: garbage (no reset needed) or a fault (latches: a reset follows).
            let xs = {
                g.gains_into(t, &mut gains).unwrap();
                gains.xs().to_vec()
            };
            let state = |t: f64, q1: &str| format!("{t} {q1} {} {} {}", xs[1], xs[2], xs[3]);
            let kinds = if accepted { 9 } else { 6 };
            let (line, fault) = match rng.below(kinds) {
                0 => ("garbage".to_string(), false),
                1 => (format!("{t} 0.1 0.2"), false),
                2 => (state(t, "1e308"), true),
                3 => (format!("{t} {} {} 1e3 0", xs[0], xs[1]), true),
                4 => (state(t, "nan"), true),
                5 => (state(t, "-inf"), true),
                6 => (state(last_t - 1.0, &xs[0].to_string()), true),
                7 => (state(last_t, &xs[0].to_string()), true),
                _ => (state(last_t + 1.0, &xs[0].to_string()), true),
            };
            soak.push_str(&line);
            soak.push('\n');
            if fault {
                soak.push_str("reset\n");
                clean.push_str("reset\n");
                accepted = false;
            }
            bad += 1;
            continue;
        }
        g.gains_into(t, &mut gains).unwrap();
        let xs = gains.xs();
        let off = 0.01 * ((rng.below(2001) as f64) / 1000.0 - 1.0);
        let line = format!("{t} {} {} {} {}\n", xs[0] + off, xs[1] - off, xs[2], xs[3]);
        soak.push_str(&line);
        clean.push_str(&line);
        valid += 1;
        last_t = t;
        accepted = true;
        k += 1;
    }
    assert!(bad > LINES / 200 && bad < LINES / 50, "{bad} bad lines");
    let run = |input: &str| {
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
        (
            String::from_utf8(out).unwrap(),
            String::from_utf8(err).unwrap(),
        )
    };
    let start = Instant::now();
    let (out, err) = run(&soak);
    let seconds = start.elapsed().as_secs_f64();
    let (clean_out, clean_err) = run(&clean);
    println!(
        "{} lines ({valid} valid, {bad} bad) in {seconds:.2} s: {:.0} lines/s (this build)",
        valid + bad,
        (valid + bad) as f64 / seconds
    );
    assert!(
        clean_err.is_empty(),
        "{}",
        &clean_err[..clean_err.len().min(500)]
    );
    assert_eq!(
        out.lines().count(),
        valid,
        "a torque line for every valid line"
    );
    assert_eq!(err.lines().count(), bad, "an error line for every bad one");
    assert!(
        out == clean_out,
        "the valid lines' answers differ from the clean run's"
    );
}

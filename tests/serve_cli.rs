//! `tvsmc serve` through the binary: `--status`, a fault latched until `reset`, exit 0 at the end
//! of input (a fault is an answer, not a failure of the process).

use std::io::Write;
use std::process::{Command, Stdio};
use tvsmc::generated::GeneratedSource;
use tvsmc_runtime::config::Config;
use tvsmc_runtime::gains::GainSource;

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

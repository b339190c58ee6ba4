//! The scenario runner end to end on the numeric gain path: determinism of the CSV, a clear error
//! for a diverging run, the shipped scenarios and the paper's claims they must show.

use tvsmc_runtime::config::{Config, LawKind};
use tvsmc_runtime::metrics;
use tvsmc_runtime::numeric::NumericSource;
use tvsmc_runtime::record::Sample;
use tvsmc_runtime::scenario::{run, simulate, write_csv, RunError};
use tvsmc_runtime::scenarios::SCENARIOS;

fn source(c: &Config) -> NumericSource {
    NumericSource::new(&c.model_params(), &c.circle(), &c.design()).unwrap()
}

fn scenario(name: &str) -> Config {
    let text = SCENARIOS.iter().find(|(n, _)| *n == name).unwrap().1;
    Config::parse_and_validate(text).unwrap()
}

#[test]
fn same_config_gives_byte_identical_csv() {
    let mut c = scenario("s3-pp-dsmc-dist");
    c.simulation.duration = 1.0;
    let g = source(&c);
    let a = write_csv(&run(&c, &g).unwrap());
    let b = write_csv(&run(&c, &g).unwrap());
    assert_eq!(a, b);
    let mut lines = a.lines();
    assert_eq!(lines.next().unwrap(), Sample::HEADER.join(","));
    assert_eq!(a.lines().count(), 1 + 1001);
    // Times are the decimal ones (k / 1000), and every value parses back exactly.
    let row: Vec<f64> = a
        .lines()
        .nth(4)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(row[0], 0.003);
    let samples = run(&c, &g).unwrap();
    assert_eq!(row, samples[3].values().to_vec());
}

#[test]
fn diverging_run_names_the_time_and_returns_no_samples() {
    // λ = 1e-6 leaves the pole placement unchanged (Λ⁻¹D does not depend on λ) but scales the
    // switching term q/λ to 10⁶ N·m: the arm is thrown off the reference at once.
    let mut c = scenario("s1-pp-csmc");
    c.simulation.torque_limit = None;
    c.pole_placement.lambda = [1e-6, 1e-6];
    let g = source(&c);
    let e = run(&c, &g).unwrap_err();
    let t = e.time().expect("the error names the time");
    assert!(t > 0.0 && t < 1.0, "{e}");
    assert!(
        matches!(e, RunError::Diverged { .. } | RunError::NonFinite { .. }),
        "{e:?}"
    );
    let msg = e.to_string();
    eprintln!("{msg}");
    assert!(msg.contains("t = ") && msg.contains(" s"), "{msg}");
}

#[test]
fn invalid_config_is_refused_before_running() {
    let mut c = Config::default();
    c.sliding.eta = [2.5, 1.0];
    let g = source(&Config::default());
    let e = run(&c, &g).unwrap_err();
    assert!(e.to_string().contains("sliding.eta[0]"), "{e}");
}

#[test]
fn torque_limit_is_applied_and_counted() {
    let mut c = scenario("s5-pp-dsmc-eta1.5");
    c.simulation.duration = 0.5;
    c.simulation.torque_limit = Some([5.0, 5.0]);
    let g = source(&c);
    let r = simulate(&c, &g).unwrap();
    assert!(r.saturations[0] > 0);
    assert!(r
        .samples
        .iter()
        .all(|s| s.tau[0].abs() <= 5.0 && s.tau[1].abs() <= 5.0));
}

#[test]
fn shipped_scenarios_parse_validate_and_are_named_after_their_file() {
    assert_eq!(SCENARIOS.len(), 5);
    for (name, text) in SCENARIOS {
        let c = Config::parse_and_validate(text).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(c.scenario.name, name);
    }
    assert_eq!(scenario("s1-pp-csmc").sliding.law, LawKind::Continuous);
    assert_eq!(scenario("s4-pp-dist").sliding.law, LawKind::None);
    assert_eq!(scenario("s5-pp-dsmc-eta1.5").sliding.eta, [1.5, 1.5]);
    assert_eq!(
        scenario("s3-pp-dsmc-dist").disturbance,
        scenario("s4-pp-dist").disturbance
    );
}

/// σ at the discrete sample instants k·Ts (rows are one per 1 ms tick, Ts = 10 ms).
fn sampled_sigma(samples: &[Sample], channel: usize, every: usize, n: usize) -> Vec<f64> {
    samples
        .iter()
        .step_by(every)
        .take(n)
        .map(|s| s.sigma[channel])
        .collect()
}

#[test]
fn the_paper_claims_hold_in_simulation() {
    let runs: Vec<(String, Vec<Sample>)> = SCENARIOS
        .iter()
        .map(|(name, text)| {
            let c = Config::parse_and_validate(text).unwrap();
            (
                name.to_string(),
                run(&c, &source(&c)).unwrap_or_else(|e| panic!("{name}: {e}")),
            )
        })
        .collect();
    let m: Vec<metrics::Metrics> = runs.iter().map(|(_, s)| metrics::compute(s, 2.0)).collect();
    // All converge: end-point error over the last second below 2 mm (s3 carries the disturbance),
    // 0.01 mm for the undisturbed ones.
    for (i, (name, _)) in runs.iter().enumerate() {
        let bound = if name.contains("dist") {
            if name.starts_with("s4") {
                25.0
            } else {
                2.0
            }
        } else {
            0.01
        };
        assert!(
            m[i].final_err_mm < bound,
            "{name}: final error {} mm",
            m[i].final_err_mm
        );
    }
    // s1 chatters ≥ 5× s2.
    assert!(
        m[0].chatter >= 5.0 * m[1].chatter,
        "chatter {} vs {}",
        m[0].chatter,
        m[1].chatter
    );
    // s3 RMS error ≤ 0.5× s4.
    assert!(
        m[2].rms_err_mm <= 0.5 * m[3].rms_err_mm,
        "rms {} vs {}",
        m[2].rms_err_mm,
        m[3].rms_err_mm
    );
    // η = 1.5 alternates over the reaching phase; η = 1 approaches monotonically.
    for ch in 0..2 {
        let s5 = sampled_sigma(&runs[4].1, ch, 10, 5);
        assert!(
            s5.windows(2).all(|w| w[0] * w[1] < 0.0),
            "s5 σ{}: {s5:?}",
            ch + 1
        );
        let s2 = sampled_sigma(&runs[1].1, ch, 10, 30);
        let band = 0.1 * s2[0].abs();
        assert!(
            metrics::monotone_until_band(&s2, band),
            "s2 σ{}: {s2:?}",
            ch + 1
        );
    }
}

//! The scenario runner end to end on the numeric gain path: determinism of the CSV, a clear error
//! for a diverging run, the shipped scenarios, the paper's claims they must show ([`claims`]) and
//! their figures against the recorded ones (`common/figures.rs`).

mod common {
    pub mod figures;
}
use common::figures;
use tvsmc_runtime::claims::{self, Observed};
use tvsmc_runtime::config::{Config, LawKind};
use tvsmc_runtime::metrics::{self, Metrics, TRANSIENT_S};
use tvsmc_runtime::numeric_source::NumericSource;
use tvsmc_runtime::recording::Recording;
use tvsmc_runtime::run::arm::{run, simulate};
use tvsmc_runtime::run::RunError;
use tvsmc_runtime::scenarios::SCENARIOS;
use tvsmc_runtime::summary;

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
    let a = run(&c, &g).unwrap().csv();
    let b = run(&c, &g).unwrap().csv();
    assert_eq!(a, b);
    let mut lines = a.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t,th1,th2,thd1,thd2,th1_ref,th2_ref,thd1_ref,thd2_ref,X,Y,X_ref,Y_ref,\
         tau1,tau2,du1,du2,sigma1,sigma2,dist1,dist2"
    );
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
    assert_eq!(row, samples.get(3).values().to_vec());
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
        .record
        .iter()
        .all(|s| s.tau()[0].abs() <= 5.0 && s.tau()[1].abs() <= 5.0));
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

#[test]
fn the_paper_claims_hold_and_the_figures_match_the_recorded_ones() {
    let configs: Vec<Config> = SCENARIOS
        .iter()
        .map(|(_, text)| Config::parse_and_validate(text).unwrap())
        .collect();
    let runs: Vec<(Recording, Metrics)> = configs
        .iter()
        .map(|c| {
            let s = run(c, &source(c)).unwrap_or_else(|e| panic!("{}: {e}", c.scenario.name));
            let m = metrics::compute(&s, TRANSIENT_S);
            (s, m)
        })
        .collect();
    let observed: Vec<Observed> = configs
        .iter()
        .zip(&runs)
        .map(|(c, (samples, metrics))| Observed {
            name: &c.scenario.name,
            config: c,
            record: samples,
            metrics,
        })
        .collect();
    let claims = claims::check(&observed);
    // Two ratios, two reaching claims for each of s2 and s5, five convergence claims.
    assert_eq!(claims.len(), 11, "{claims:#?}");
    for c in &claims {
        assert!(c.holds, "{c}");
    }
    let rows: Vec<(String, Metrics)> = configs
        .iter()
        .zip(&runs)
        .map(|(c, r)| (c.scenario.name.clone(), r.1.clone()))
        .collect();
    let bad = figures::regressions(&summary::summary_csv(&rows));
    assert!(
        bad.is_empty(),
        "figures moved by more than ×{}:\n{}",
        figures::FACTOR,
        bad.join("\n")
    );
}

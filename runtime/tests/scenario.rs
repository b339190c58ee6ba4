//! The scenario runner end to end on the numeric gain path: determinism of the CSV, a clear error
//! for a diverging run, the shipped scenarios, the paper's claims they must show ([`claims`]) and
//! their figures against the recorded ones (`common/figures.rs`); and the extended-state observer
//! (`[estimator] kind = "eso"`) on the paper's arm: its rate estimate from a 4096-count encoder
//! against the backward difference's on the same recorded run, the compensation of a constant
//! disturbance in closed loop, and the paper's runs unchanged without it.

mod common {
    pub mod figures;
}
use common::figures;
use tvsmc_runtime::claims::{self, Observed};
use tvsmc_runtime::config::estimator::{EstimatorKind, EstimatorSection};
use tvsmc_runtime::config::{Config, LawKind};
use tvsmc_runtime::gains::{GainSource, Gains};
use tvsmc_runtime::measurement::{quantize, Estimation, Observer, VelocityEstimator};
use tvsmc_runtime::metrics::compute;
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

// ------------------------------------------------------------------ the observer

/// The friction feed-forward of `c` at joint i.
fn ff(c: &Config, i: usize, qd_ref: &[f64]) -> f64 {
    let f = c.feedforward.friction.then(|| c.model.friction.to_vec());
    tvsmc_runtime::run::friction_feedforward(i, qd_ref, f.as_deref())
}

fn eso(bandwidth: Option<Vec<f64>>, compensate: bool) -> EstimatorSection {
    EstimatorSection {
        kind: Some(EstimatorKind::Eso),
        bandwidth,
        compensate,
    }
}

/// A 4 s run of s2 (exact sensing) replayed through a 4096-count encoder: the RMS error of the
/// rate estimate over t ≥ 1 s, rad/s, of the backward difference (unfiltered and with the study's
/// 2 ms filter) and of the observer at its default bandwidth (50 rad/s), given the same quantized
/// angles, the gains and the input applied at every tick.
#[test]
fn the_observer_rate_beats_the_backward_difference_fivefold_on_a_4096_count_encoder() {
    let mut c =
        Config::parse_and_validate(tvsmc_runtime::scenarios::scenario("s2-pp-dsmc").unwrap())
            .unwrap();
    c.simulation.duration = 4.0;
    let g = source(&c);
    let run = simulate(&c, &g).unwrap();
    let (tc, counts) = (c.simulation.control_period, 4096);
    let r0 = run.record.get(0);
    let q0 = |i: usize| quantize(r0.q()[i], counts);
    let mut bd: [VelocityEstimator; 2] =
        std::array::from_fn(|i| VelocityEstimator::new(tc, 0.0, q0(i), r0.qd()[i]));
    let mut lp: [VelocityEstimator; 2] =
        std::array::from_fn(|i| VelocityEstimator::new(tc, 0.002, q0(i), r0.qd()[i]));
    let estimation = eso(None, true)
        .resolve(EstimatorKind::None, &c.pole_placement.alpha, tc)
        .unwrap();
    assert_eq!(
        estimation,
        Estimation::Observer {
            bandwidth: vec![50.0, 50.0],
            compensate: true
        }
    );
    let dqd0: Vec<f64> = (0..2).map(|i| r0.qd()[i] - r0.qd_ref()[i]).collect();
    let mut obs = Observer::new(&estimation, &dqd0, tc).unwrap().unwrap();
    let mut gains = Gains::zeros(4, 2);
    let mut dx = [0.0; 4];
    let (mut se_bd, mut se_lp, mut se_obs, mut count) = (0.0, 0.0, 0.0, 0);
    for r in run.record.iter() {
        let t = r.t();
        g.gains_into(t, &mut gains).unwrap();
        let q: [f64; 2] = std::array::from_fn(|i| quantize(r.q()[i], counts));
        let v_bd: [f64; 2] = std::array::from_fn(|i| bd[i].update(q[i]));
        let v_lp: [f64; 2] = std::array::from_fn(|i| lp[i].update(q[i]));
        obs.update(t, &gains, |i| q[i] - gains.xs()[i], &mut dx);
        obs.applied(|i| r.tau()[i] - gains.us()[i] - ff(&c, i, r.qd_ref()));
        if t >= 1.0 {
            for i in 0..2 {
                let truth = r.qd()[i];
                se_bd += (v_bd[i] - truth).powi(2);
                se_lp += (v_lp[i] - truth).powi(2);
                se_obs += (dx[2 + i] + gains.xs()[2 + i] - truth).powi(2);
            }
            count += 2;
        }
    }
    let rms = |s: f64| (s / count as f64).sqrt();
    let (bd, lp, ob) = (rms(se_bd), rms(se_lp), rms(se_obs));
    eprintln!(
        "rate RMS error, 4096 counts: backward difference {bd:.4} rad/s, filtered (2 ms) \
         {lp:.4} rad/s, observer (50 rad/s) {ob:.4} rad/s"
    );
    assert!(5.0 * ob <= bd, "observer {ob} vs backward difference {bd}");
    assert!(
        ob < lp,
        "observer {ob} vs filtered backward difference {lp}"
    );
}

/// Pole placement alone under s4's disturbance (a step and a 0.5 Hz sine, with the plant's
/// Coulomb friction against its feed-forward) keeps 13.9 mm RMS of error; with the observer's d̂
/// subtracted it keeps 1.54 mm at the default ω₀ = 50 rad/s and 0.66 mm at 100 rad/s (measured):
/// what is left is the observer's lag, which shrinks like 1/ω₀.
#[test]
fn compensating_the_estimated_disturbance_removes_most_of_the_error() {
    let base =
        Config::parse_and_validate(tvsmc_runtime::scenarios::scenario("s4-pp-dist").unwrap())
            .unwrap();
    assert_eq!(base.sliding.law, LawKind::None);
    let g = source(&base);
    let error = |c: &Config| compute(&simulate(c, &g).unwrap().record, 2.0);
    let plain = error(&base);
    let mut c = base.clone();
    c.estimator = eso(None, true);
    let compensated = error(&c);
    c.estimator = eso(None, false);
    let observed = error(&c);
    c.estimator = eso(Some(vec![100.0; 2]), true);
    let faster = error(&c);
    eprintln!(
        "s4 RMS error: measured state {:.3} mm, observer without compensation {:.3} mm, with \
         {:.4} mm; chattering {:.1} / {:.1} / {:.1} N m/s",
        plain.rms_err_mm,
        observed.rms_err_mm,
        compensated.rms_err_mm,
        plain.chatter,
        observed.chatter,
        compensated.chatter
    );
    assert!(compensated.rms_err_mm < 0.15 * plain.rms_err_mm);
    assert!(faster.rms_err_mm < 0.6 * compensated.rms_err_mm);
    assert!(compensated.chatter < 1.2 * plain.chatter);
    // Without compensation the observer only replaces the exact state: about the same error.
    assert!((observed.rms_err_mm / plain.rms_err_mm - 1.0).abs() < 0.2);
}

/// The estimator is off by default: the paper's configs run as before (their bytes are pinned by
/// `tests/paper_golden.rs`), and a bandwidth the control period cannot carry is refused before the
/// run with the key named.
#[test]
fn off_by_default_and_a_bad_bandwidth_is_refused_with_its_key() {
    let c = Config::default();
    assert_eq!(
        c.estimator.kind_or(EstimatorKind::None),
        EstimatorKind::None
    );
    assert_eq!(c.estimation().unwrap(), Estimation::Direct);
    let mut bad = c.clone();
    bad.estimator = eso(Some(vec![50.0, 600.0]), true);
    let e = bad.validate().unwrap_err().to_string();
    assert!(e.contains("estimator.bandwidth[1]"), "{e}");
    let g = source(&c);
    assert!(simulate(&bad, &g).is_err());
}

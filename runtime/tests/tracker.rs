//! The controller crate's [`Tracker`] (what generated crates and firmware run) against `serve`
//! (the runtime's control tick) on Panda's default config (`tvsmc config --robot`:
//! super-twisting, saturation-aware, the extended-state observer, the URDF's effort limits):
//! the same lines give the same τ and σ, bit for bit, with and without the observer and with
//! the discrete law, joints clipped on the way.

use std::path::Path;
use tvsmc_controller::{AnyLaw, At, Tracker};
use tvsmc_runtime::config::robot::robot_config_text;
use tvsmc_runtime::config::RobotConfig;
use tvsmc_runtime::gains::{GainSource, Gains};
use tvsmc_runtime::serve::{self, serve_robot};
use tvsmc_urdf::{parse_file, Options};

const N: usize = 7;
const TICKS: usize = 300;

fn panda(edit: impl Fn(String) -> String) -> RobotConfig {
    let dir = Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/.."));
    let urdf = "robots/panda.urdf";
    let robot = parse_file(dir.join(urdf), "panda_link8", &Options::default()).unwrap();
    let text = edit(robot_config_text(urdf, &robot).unwrap());
    RobotConfig::from_toml_str(&text, dir).unwrap()
}

/// Measurements 1 ms apart: the reference, off by up to 0.3 rad and 1 rad/s (a slow wave per
/// joint), with a one-tick glitch of 0.5 rad on joint 2 at tick 150.
fn lines(c: &RobotConfig, positions_only: bool) -> Vec<(f64, [f64; N], [f64; N])> {
    let source = c.gain_source().unwrap();
    let mut g = Gains::zeros(2 * N, N);
    (0..TICKS)
        .map(|k| {
            let t = k as f64 * 1e-3;
            source.gains_into(t, &mut g).unwrap();
            let wave = |i: usize| 0.3 * (7.0 * t + i as f64).sin();
            let mut q: [f64; N] = std::array::from_fn(|i| g.xs()[i] + wave(i));
            if k == 150 {
                q[1] += 0.5;
            }
            let qd = match positions_only {
                true => [f64::NAN; N],
                false => std::array::from_fn(|i| g.xs()[N + i] + 7.0 * wave(i + 1)),
            };
            (t, q, qd)
        })
        .collect()
}

fn served(c: &RobotConfig, input: &[(f64, [f64; N], [f64; N])]) -> Vec<String> {
    let text: String = input
        .iter()
        .map(|(t, q, qd)| {
            let qd = qd.iter().filter(|v| v.is_finite());
            let words: Vec<String> = std::iter::once(t)
                .chain(q)
                .chain(qd)
                .map(f64::to_string)
                .collect();
            words.join(" ") + "\n"
        })
        .collect();
    let source = c.gain_source().unwrap();
    let (mut out, mut err) = (Vec::new(), Vec::new());
    serve_robot(
        c,
        &source,
        serve::Options::default(),
        text.as_bytes(),
        &mut out,
        &mut err,
    )
    .unwrap();
    assert!(err.is_empty(), "{}", String::from_utf8_lossy(&err));
    String::from_utf8(out)
        .unwrap()
        .lines()
        .map(String::from)
        .collect()
}

/// The tracker's answers as serve prints them, and the number of clipped joint-ticks.
fn tracked(c: &RobotConfig, input: &[(f64, [f64; N], [f64; N])]) -> (Vec<String>, usize) {
    let mut tracker: Tracker<f64, AnyLaw<f64, N>, N> = c.tracker().unwrap().unwrap();
    let source = c.gain_source().unwrap();
    let mut g = Gains::zeros(2 * N, N);
    let mut clipped = 0;
    let answers = input
        .iter()
        .map(|(t, q, qd)| {
            source.gains_into(*t, &mut g).unwrap();
            let at = At {
                xs: g.xs(),
                us: g.us(),
                gains: g.view(),
                model: g.model(),
            };
            let qd = qd.iter().all(|v| v.is_finite()).then_some(qd);
            let tick = tracker.try_step(*t, &at, q, qd).unwrap();
            clipped += tick.clipped.iter().filter(|c| **c).count();
            let words: Vec<String> = tick
                .tau
                .iter()
                .chain(&tick.sigma)
                .map(f64::to_string)
                .collect();
            words.join(" ")
        })
        .collect();
    (answers, clipped)
}

fn same(c: &RobotConfig, positions_only: bool) -> usize {
    let input = lines(c, positions_only);
    let (tracked, clipped) = tracked(c, &input);
    let served = served(c, &input);
    assert_eq!(served.len(), TICKS);
    for (k, (a, b)) in tracked.iter().zip(&served).enumerate() {
        assert_eq!(a, b, "tick {k}");
    }
    clipped
}

#[test]
fn the_default_config_gives_serves_answers_on_positions_alone() {
    let c = panda(|t| t);
    assert!(c.tracker::<f64, N>().unwrap().unwrap().observes());
    assert!(
        same(&c, true) > 0,
        "no joint was clipped: the test misses the limits"
    );
}

#[test]
fn measured_rates_and_the_discrete_law_give_serves_answers() {
    let c = panda(|t| {
        t.replace("kind = \"eso\"", "kind = \"none\"").replacen(
            "law = \"super_twisting\"",
            "law = \"discrete\"",
            1,
        )
    });
    assert!(!c.tracker::<f64, N>().unwrap().unwrap().observes());
    assert!(same(&c, false) > 0, "no joint was clipped");
}

#[test]
fn a_baseline_or_another_size_has_no_tracker() {
    let c = panda(|t| t.replacen("law = \"super_twisting\"", "law = \"pid\"", 1));
    assert!(c.tracker::<f64, N>().unwrap().is_none());
    assert!(panda(|t| t).tracker::<f64, 6>().unwrap().is_none());
}

/// The controller crate's references against tvsmc-core's on jets (what the numeric path
/// uses), over a joint sine and waypoints, inside, between and outside the segments.
#[test]
fn the_references_on_the_target_are_the_runtimes() {
    use tvsmc_controller::reference;
    use tvsmc_core::jet::Jet;
    use tvsmc_core::layout::{joint_jets, CHAIN_JET_LEN};
    use tvsmc_core::reference::{JointReference, JointSine};
    use tvsmc_core::waypoints::Waypoints;
    let sine = JointSine {
        center: vec![0.1, -2.0],
        amplitude: vec![0.3, 0.05],
        period: vec![3.0, 0.7],
        phase: vec![0.0, 1.2],
    };
    let target = reference::JointSine {
        center: [0.1, -2.0],
        amplitude: [0.3, 0.05],
        period: [3.0, 0.7],
        phase: [0.0, 1.2],
    };
    let times = [0.0, 1.0, 2.5, 4.0];
    let positions = [[0.0, 1.0], [0.5, 0.2], [1.5, -0.3], [1.0, 0.4]];
    let wp = Waypoints::new(
        times.to_vec(),
        positions.iter().map(|p| p.to_vec()).collect(),
    )
    .unwrap();
    let velocities: Vec<[f64; 2]> = wp.velocities().iter().map(|v| [v[0], v[1]]).collect();
    let target_wp = reference::Waypoints {
        times: &times,
        positions: &positions,
        velocities: &velocities,
    };
    for k in -5..50 {
        let t = 0.1 * k as f64 + 0.013;
        let jets = |r: &dyn Fn(Jet<f64, CHAIN_JET_LEN>) -> Vec<Jet<f64, CHAIN_JET_LEN>>| {
            joint_jets(&r(Jet::variable(t)))
        };
        for (core, target) in [
            (jets(&|t| sine.joints(t)), target.jets(t)),
            (jets(&|t| wp.joints(t)), target_wp.jets(t)),
        ] {
            for (i, (c, g)) in core.iter().zip(target.as_flattened()).enumerate() {
                assert!(
                    (c - g).abs() <= 1e-12 * c.abs().max(1.0),
                    "t = {t}, entry {i}: {c} vs {g}"
                );
            }
        }
    }
}

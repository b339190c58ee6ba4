//! A URDF robot in the closed loop, on the numeric gain path: Panda (`robots/panda.urdf`, tip
//! `panda_link8`, armature 0.1 kg·m² per joint in design and plant) tracking a joint sine inside
//! its limits under pole placement + discrete sliding mode (α = [100, 20], ξ0 = −0.9, η = 1,
//! Ts = 10 ms, λ = 1), RK4 at 0.1 ms, control at 1 ms, Karnopp Coulomb friction in the plant with
//! a matched friction feed-forward, the URDF's viscous damping unmodelled, the URDF effort limits
//! as torque limits, started 0.05 rad off the reference on every joint (68 mm at the tip). The
//! runs are short (3 s: the numeric gains cost ~0.6 ms each in release, several times that in
//! this build); the metrics are taken over t ≥ 1 s.
//!
//! The bounds, from the measured figures (final = max over the last second):
//!
//! | run | final tip error | final ‖q − q*‖ | bound | pole placement alone |
//! |---|---:|---:|---:|---:|
//! | (a) nominal | 0.0060 mm | 3.4e-5 rad | 0.02 mm, 1e-4 rad | 0.045 mm, 3.1e-4 rad |
//! | (b) input disturbance | 3.07 mm | 1.1e-2 rad | 8 mm, 0.03 rad | 31.6 mm, 0.12 rad |
//! | (c) 1 kg payload | 2.05 mm | 4.3e-3 rad | 8 mm, 0.03 rad | 22.0 mm, 0.050 rad |
//!
//! so each bound holds with a margin of 2.6× or more and fails without the sliding-mode part
//! (pole placement alone, the last column), let alone with a wrong sign (divergence). Also the
//! simulator on its own: its q̈ against the chain's forward dynamics, energy, stick–slip.

use std::sync::OnceLock;
use tvsmc_core::placement::Design;
use tvsmc_core::plant::Plant;
use tvsmc_core::reference::JointSine;
use tvsmc_runtime::config::DisturbanceKind;
use tvsmc_runtime::control::Actuation;
use tvsmc_runtime::disturbance::JointDisturbance;
use tvsmc_runtime::gains::Gains;
use tvsmc_runtime::law::{DiscreteSmc, Law, LawOutput};
use tvsmc_runtime::metrics::{compute, Metrics};
use tvsmc_runtime::numeric_source::NumericSource;
use tvsmc_runtime::plant::chain::{Chain, ChainSpec};
use tvsmc_runtime::plant::rk4::Rk4;
use tvsmc_runtime::run::robot::{simulate, JointTrajectory, RobotRun};
use tvsmc_runtime::run::{RunError, RunResult, RunSpec};
use tvsmc_urdf::{parse_file, Options, Robot as Urdf};

const N: usize = 7;
/// The window of the test metrics: the runs are 3 s long.
const TRANSIENT: f64 = 1.0;

fn panda() -> &'static Urdf {
    static ROBOT: OnceLock<Urdf> = OnceLock::new();
    ROBOT.get_or_init(|| {
        let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/panda.urdf");
        let options = Options {
            armature: Some(vec![0.1; N]),
            ..Options::default()
        };
        parse_file(path, "panda_link8", &options).unwrap()
    })
}

fn sine() -> JointSine<f64> {
    JointSine {
        center: vec![0.0, -0.3, 0.0, -2.0, 0.0, 1.6, 0.8],
        amplitude: (0..N).map(|i| 0.3 + 0.05 * i as f64).collect(),
        period: (0..N).map(|i| 3.0 + 0.5 * i as f64).collect(),
        phase: (0..N).map(|i| 0.7 * i as f64).collect(),
    }
}

/// The Coulomb levels of plant and feed-forward, N·m.
const COULOMB: [f64; N] = [1.0, 1.0, 1.0, 1.0, 0.3, 0.3, 0.3];

fn run(duration: f64) -> RobotRun {
    let robot = panda();
    RobotRun {
        design: robot.chain.clone(),
        plant: ChainSpec {
            chain: robot.chain.clone(),
            coulomb: COULOMB.to_vec(),
            viscous: robot.joints.iter().map(|j| j.damping).collect(),
            stick_velocity: 1e-3,
        },
        reference: JointTrajectory::Sine(sine()),
        spec: RunSpec {
            name: "panda".into(),
            joints: robot.joints.iter().map(|j| j.name.clone()).collect(),
            actuation: Actuation {
                feedforward: Some(COULOMB.to_vec()),
                torque_limit: Some(robot.joints.iter().map(|j| j.effort.unwrap()).collect()),
                saturation_aware: false,
                max_torque_rate: None,
            },
            duration,
            step: 1e-4,
            control_period: 1e-3,
            initial_state: None,
            initial_offset: (0..2 * N)
                .map(|i| {
                    if i < N {
                        0.05 * (-1f64).powi(i as i32)
                    } else {
                        0.0
                    }
                })
                .collect(),
            max_angle_error: 1.0,
            max_rate: 50.0,
            max_gap: 5,
            on_fault: tvsmc_controller::OnFault::Reject,
            disturbance: Vec::new(),
            estimator: Default::default(),
        },
    }
}

fn law() -> DiscreteSmc {
    DiscreteSmc::from_slices(&[[100.0, 20.0]; N], &[-0.9; N], &[1.0; N], 0.01).unwrap()
}

/// Simulates `r` (design = `r.design`) on the numeric path; the result, its metrics over
/// t ≥ [`TRANSIENT`] and the wall time.
fn closed_loop(r: &RobotRun) -> (RunResult, Metrics) {
    let start = std::time::Instant::now();
    let gains = NumericSource::mechanical(
        r.design.model::<f64>(),
        r.reference.clone(),
        &Design::default_for(N),
        0.0,
    )
    .unwrap();
    let result = simulate(r, &gains, &mut law()).unwrap();
    let m = compute(&result.record, TRANSIENT);
    eprintln!(
        "{}: {:.1} s simulated in {:.2} s; tip error RMS {:.3e} mm, max {:.3e} mm, final {:.3e} mm; \
         ‖q − q*‖ RMS {:.3e} rad, final {:.3e} rad; peak |τ| {:.3} N·m; RMS ‖σ‖ {:.3e}; \
         chatter {:.3e} N·m/s; clipped {:?}",
        r.spec.name,
        r.spec.duration,
        start.elapsed().as_secs_f64(),
        m.rms_err_mm,
        m.max_err_mm,
        m.final_err_mm,
        m.rms_joint_err,
        m.final_joint_err,
        m.peak_tau,
        m.rms_sigma,
        m.chatter,
        result.saturations
    );
    (result, m)
}

/// The undisturbed, matched run, simulated once for the tests that read it.
fn nominal() -> &'static (RunResult, Metrics) {
    static RUN: OnceLock<(RunResult, Metrics)> = OnceLock::new();
    RUN.get_or_init(|| closed_loop(&run(3.0)))
}

/// (a) Converged: from 0.05 rad off on every joint (68 mm at the tip) to within 0.02 mm of the
/// tip reference and 1e-4 rad of the joint reference over the last second; the input saturates
/// at the start only.
#[test]
fn panda_converges_under_discrete_smc() {
    let (result, m) = nominal();
    let e0 = result.record.get(0).point_err_mm();
    assert!(e0 > 60.0, "starts {e0} mm off");
    assert!(
        m.final_err_mm < 0.02,
        "final tip error {} mm",
        m.final_err_mm
    );
    assert!(
        m.final_joint_err < 1e-4,
        "final joint error {} rad",
        m.final_joint_err
    );
    assert!(
        m.max_err_mm < 0.02,
        "max tip error {} mm over t ≥ 1 s",
        m.max_err_mm
    );
    let limit: Vec<f64> = panda().joints.iter().map(|j| j.effort.unwrap()).collect();
    for row in result.record.iter().filter(|r| r.t() >= 0.1) {
        assert!(
            row.tau().iter().zip(&limit).all(|(t, l)| t.abs() < *l),
            "t = {}",
            row.t()
        );
    }
    // Clipped (and counted) at the start only, where |τ_i| sits at the limit.
    let at_limit = |i: usize| {
        result
            .record
            .iter()
            .filter(|r| r.tau()[i].abs() == limit[i])
            .count()
    };
    assert_eq!(result.saturations, (0..N).map(at_limit).collect::<Vec<_>>());
    assert!(result.saturations.iter().sum::<usize>() > 0);
}

/// (b) An input disturbance of a few % of the effort limits (a step from 1 s and a 1 Hz sine:
/// 3 % and 2 % of 87 N·m on joints 1–4, of 12 N·m on 5–7, alternating in sign) is rejected to
/// within 8 mm at the tip.
#[test]
fn panda_rejects_an_input_disturbance() {
    let mut r = run(3.0);
    r.spec.name = "panda-dist".into();
    let effort = [87.0, 87.0, 87.0, 87.0, 12.0, 12.0, 12.0];
    let component = |kind, share: f64, start| JointDisturbance {
        kind,
        amplitude: effort
            .iter()
            .enumerate()
            .map(|(i, e)| share * e * if i % 2 == 0 { 1.0 } else { -1.0 })
            .collect(),
        start,
        end: f64::INFINITY,
        frequency: 1.0,
        phase: 0.0,
    };
    r.spec.disturbance = vec![
        component(DisturbanceKind::Step, 0.03, 1.0),
        component(DisturbanceKind::Sine, 0.02, 0.0),
    ];
    let (result, m) = closed_loop(&r);
    assert!(result.record.iter().any(|t| t.dist()[0] != 0.0));
    assert!(
        m.final_err_mm < 8.0,
        "final tip error {} mm",
        m.final_err_mm
    );
    assert!(
        m.final_joint_err < 0.03,
        "final joint error {} rad",
        m.final_joint_err
    );
}

/// (c) 1 kg at the tip in the plant only (the design model does not know it): still tracks,
/// to within 8 mm.
#[test]
fn panda_tracks_with_an_unmodelled_payload() {
    let mut r = run(3.0);
    r.spec.name = "panda-payload".into();
    r.plant.chain.add_tip_payload(1.0);
    let (_, m) = closed_loop(&r);
    assert!(
        m.final_err_mm < 8.0,
        "final tip error {} mm",
        m.final_err_mm
    );
    assert!(
        m.final_joint_err < 0.03,
        "final joint error {} rad",
        m.final_joint_err
    );
}

/// (d) The same run gives the same bytes; the header is the documented one.
#[test]
fn csv_is_byte_identical_and_has_the_documented_header() {
    let again = closed_loop(&run(3.0)).0.record.csv();
    let csv = nominal().0.record.csv();
    assert!(csv == again, "two runs of the same RobotRun differ");
    let mut header = vec!["t".to_string()];
    for block in ["q{}", "qd{}", "q{}_ref", "qd{}_ref"] {
        header.extend((1..=N).map(|i| block.replace("{}", &i.to_string())));
    }
    for a in [
        "tip_x",
        "tip_y",
        "tip_z",
        "tip_x_ref",
        "tip_y_ref",
        "tip_z_ref",
    ] {
        header.push(a.into());
    }
    for block in ["tau", "du", "sigma", "dist"] {
        header.extend((1..=N).map(|i| format!("{block}{i}")));
    }
    let mut lines = csv.lines();
    assert_eq!(lines.next().unwrap(), header.join(","));
    assert_eq!(lines.clone().count(), 3001);
    // The decimal tick times, every value parsing back to the recorded f64.
    let row: Vec<f64> = lines
        .nth(1234)
        .unwrap()
        .split(',')
        .map(|v| v.parse().unwrap())
        .collect();
    assert_eq!(row[0], 1.234);
    assert_eq!(row, nominal().0.record.get(1234).values());
}

/// The discrete law with the sign of Δu flipped.
struct Flipped(DiscreteSmc);

impl Law for Flipped {
    fn channels(&self) -> usize {
        self.0.channels()
    }
    fn control(&mut self, t: f64, g: &Gains, dx: &[f64], out: &mut LawOutput) {
        self.0.control(t, g, dx, out);
        out.du.iter_mut().for_each(|u| *u = -*u);
    }
    fn reset(&mut self) {
        self.0.reset()
    }
    fn name(&self) -> &'static str {
        "flipped"
    }
}

/// A broken law (Δu with the wrong sign) makes the run diverge, and the error names the joint
/// quantity and the time.
#[test]
fn a_flipped_law_diverges_with_a_named_error() {
    let r = run(1.0);
    let gains = NumericSource::mechanical(
        r.design.model::<f64>(),
        r.reference.clone(),
        &Design::default_for(N),
        0.0,
    )
    .unwrap();
    let err = simulate(&r, &gains, &mut Flipped(law())).unwrap_err();
    let RunError::Diverged { t, quantity, .. } = &err else {
        panic!("{err}");
    };
    eprintln!("{err}");
    assert!(*t > 0.0 && *t < 1.0, "{err}");
    let joint = |s: &str| s.parse::<usize>().is_ok_and(|i| (1..=N).contains(&i));
    let named = match quantity.split_once(" - ") {
        Some((q, rest)) => q.strip_prefix('q').is_some_and(joint) && rest.ends_with("_ref (rad)"),
        None => quantity
            .strip_prefix("qd")
            .and_then(|s| s.strip_suffix(" (rad/s)"))
            .is_some_and(joint),
    };
    assert!(named, "{err}");
    assert!(err
        .to_string()
        .starts_with(&format!("simulation diverged at t = {t} s: |q")));
}

// ------------------------------------------------------------------ the simulator alone

/// Panda without friction.
fn frictionless() -> Chain {
    Chain::new(&ChainSpec {
        chain: panda().chain.clone(),
        coulomb: vec![0.0; N],
        viscous: vec![0.0; N],
        stick_velocity: 0.0,
    })
}

/// A state x = (q, q̇) away from any symmetry.
fn state() -> Vec<f64> {
    vec![
        0.3, -0.5, 0.2, -1.8, 0.4, 1.5, 0.7, 0.4, -0.3, 0.5, 0.2, -0.6, 0.3, 0.8,
    ]
}

/// (e) Without friction the simulator's q̈ is the chain's forward dynamics, and free motion
/// conserves the energy ½ q̇ᵀM q̇ + Σ m_i (−g · c_i) (c_i the body's centre of mass, root frame).
#[test]
fn frictionless_simulator_is_the_chain_and_conserves_energy() {
    let mut robot = frictionless();
    let mut rk4 = Rk4::new(N);
    let mut x = state();
    let u: Vec<f64> = (0..N).map(|i| 0.5 * i as f64 - 1.0).collect();
    let (qdd, friction) = robot.acceleration(&x, &u);
    assert_eq!(qdd, robot.model().f(&x, &u)[N..].to_vec());
    assert_eq!(friction, vec![0.0; N]);

    let chain = &panda().chain;
    let model = chain.model::<f64>();
    let energy = |x: &[f64]| {
        let (q, qd) = x.split_at(N);
        let m = model.mass(q);
        let kinetic: f64 = (0..N)
            .map(|i| {
                (0..N)
                    .map(|j| 0.5 * qd[i] * m.get(i, j) * qd[j])
                    .sum::<f64>()
            })
            .sum();
        let frames = model.frames(q);
        let potential: f64 = chain
            .links
            .iter()
            .zip(&frames)
            .map(|(l, f)| {
                let c = f.act_point(&l.com);
                -l.mass * (0..3).map(|k| chain.gravity[k] * c[k]).sum::<f64>()
            })
            .sum();
        kinetic + potential
    };
    let e0 = energy(&x);
    let h = 1e-4;
    for k in 0..5000 {
        rk4.step(&mut robot, &mut x, k as f64 * h, h, |_, u| u.fill(0.0));
    }
    let drift = (energy(&x) - e0).abs();
    eprintln!("energy {e0:.6} J, drift {drift:.2e} J over 0.5 s of free motion");
    assert!(
        drift < 1e-9 * e0.abs().max(1.0),
        "drift {drift} J of {e0} J"
    );
    assert!(x[N..].iter().any(|v| v.abs() > 1.0), "the arm moved");
}

/// (e) Stick–slip at rest: with gravity compensated, torques below the Coulomb levels hold every
/// joint (q̈ = 0, friction = the applied torque); one joint pushed past its level slips, with
/// friction at the level opposing, while the others keep holding within theirs.
#[test]
fn stick_slip_holds_below_the_level_and_releases_above() {
    let levels = [2.0, 2.0, 2.0, 2.0, 0.5, 0.5, 0.5];
    let robot = Chain::new(&ChainSpec {
        chain: panda().chain.clone(),
        coulomb: levels.to_vec(),
        viscous: vec![0.1; N],
        stick_velocity: 1e-3,
    });
    let mut x = state();
    x[N..].fill(0.0);
    let gravity = robot.model().bias(&x[..N], &x[N..]);
    let below: Vec<f64> = (0..N)
        .map(|i| 0.8 * levels[i] * if i % 2 == 0 { 1.0 } else { -1.0 })
        .collect();
    let u: Vec<f64> = (0..N).map(|i| gravity[i] + below[i]).collect();
    let (qdd, friction) = robot.acceleration(&x, &u);
    assert_eq!(qdd, vec![0.0; N], "held");
    for i in 0..N {
        assert!(
            (friction[i] - below[i]).abs() < 1e-9,
            "joint {}: {friction:?}",
            i + 1
        );
    }
    // Joint 4 at 3× its level: it slips, friction = its level opposing; the rest hold.
    let mut u = u;
    u[3] = gravity[3] + 3.0 * levels[3];
    let (qdd, friction) = robot.acceleration(&x, &u);
    assert!(qdd[3] > 0.0, "{qdd:?}");
    assert_eq!(friction[3], levels[3]);
    for i in (0..N).filter(|&i| i != 3) {
        assert!(
            friction[i].abs() <= levels[i],
            "joint {}: {friction:?}",
            i + 1
        );
    }
    // The joints still held have q̈ = 0; the slipping one accelerates by M q̈ = τ − h − F.
    let held = (0..N).filter(|&i| qdd[i] == 0.0).count();
    assert!(held >= 1, "{qdd:?}");
    // Moving faster than the band: Coulomb at the level plus viscous, and no holding.
    x[N + 1] = 0.2;
    let (_, friction) = robot.acceleration(&x, &u);
    assert!(
        (friction[1] - (levels[1] + 0.1 * 0.2)).abs() < 1e-15,
        "{friction:?}"
    );
}

//! The baselines of `tvsmc_runtime::baseline` converge on the nominal plant (design model =
//! plant, no friction, no disturbance), from the paper's initial offset on the arm and from 0.05
//! rad on every Panda joint: what a study comparing them with the tvsmc laws presupposes. A
//! baseline with a wrong sign or a wrong model term diverges or keeps a large error.

use tvsmc_core::placement::Design;
use tvsmc_core::reference::JointSine;
use tvsmc_runtime::baseline::{Baseline, BaselineKind};
use tvsmc_runtime::config::{Config, LawKind};
use tvsmc_runtime::control::Actuation;
use tvsmc_runtime::metrics::compute;
use tvsmc_runtime::metrics::compute as robot_metrics;
use tvsmc_runtime::numeric_source::NumericSource;
use tvsmc_runtime::plant::chain::ChainSpec;
use tvsmc_runtime::run::arm::simulate;
use tvsmc_runtime::run::robot::{simulate as simulate_robot, JointTrajectory, RobotRun};
use tvsmc_runtime::run::RunSpec;

const KINDS: [(LawKind, BaselineKind); 3] = [
    (LawKind::ComputedTorque, BaselineKind::ComputedTorque),
    (LawKind::SlotineLi, BaselineKind::SlotineLi),
    (LawKind::Pid, BaselineKind::Pid),
];

/// The paper's arm, friction-free and undisturbed, 6 s: final error (max over the last second)
/// per baseline, mm.
#[test]
fn baselines_track_the_nominal_arm() {
    for (law, kind) in KINDS {
        let mut c = Config::default();
        c.sliding.law = law;
        c.plant.friction = [0.0; 2];
        c.model.friction = [0.0; 2];
        c.simulation.duration = 6.0;
        let gains = NumericSource::new(&c.model_params(), &c.circle(), &c.design()).unwrap();
        let run = simulate(&c, &gains).unwrap();
        assert_eq!(run.law, kind.name());
        let m = compute(&run.record, 2.0);
        eprintln!(
            "{}: RMS {:.3e} mm, final {:.3e} mm",
            kind.name(),
            m.rms_err_mm,
            m.final_err_mm
        );
        // Computed torque and Slotine–Li cancel the model exactly: the error decays like
        // e^(−10 t) from 50 mrad; PID sees the coupling and the reference as disturbances.
        let bound = if kind == BaselineKind::Pid {
            0.05
        } else {
            1e-3
        };
        assert!(m.final_err_mm < bound, "{}: {m:?}", kind.name());
    }
}

/// Panda, 2 s along a joint sine on the numeric gain path (u* for Δu = τ − u*), nominal.
#[test]
fn baselines_track_the_nominal_panda() {
    const N: usize = 7;
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../robots/panda.urdf");
    let options = tvsmc_urdf::Options {
        armature: Some(vec![0.1; N]),
        ..Default::default()
    };
    let robot = tvsmc_urdf::parse_file(path, "panda_link8", &options).unwrap();
    let sine = JointSine {
        center: vec![0.0, -0.3, 0.0, -2.0, 0.0, 1.6, 0.8],
        amplitude: (0..N).map(|i| 0.3 + 0.05 * i as f64).collect(),
        period: (0..N).map(|i| 3.0 + 0.5 * i as f64).collect(),
        phase: (0..N).map(|i| 0.7 * i as f64).collect(),
    };
    let run = RobotRun {
        design: robot.chain.clone(),
        plant: ChainSpec {
            chain: robot.chain.clone(),
            coulomb: vec![0.0; N],
            viscous: vec![0.0; N],
            stick_velocity: 1e-3,
        },
        reference: JointTrajectory::Sine(sine),
        spec: RunSpec {
            name: "panda".into(),
            joints: robot.joints.iter().map(|j| j.name.clone()).collect(),
            actuation: Actuation {
                feedforward: None,
                torque_limit: None,
                saturation_aware: false,
                max_torque_rate: None,
            },
            duration: 2.0,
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
    };
    let model = robot.chain.model::<f64>();
    let gains = NumericSource::mechanical(
        model.clone(),
        run.reference.clone(),
        &Design::default_for(N),
        0.0,
    )
    .unwrap();
    for (_, kind) in KINDS {
        let mut law = Baseline::new(
            kind,
            model.clone(),
            run.reference.clone(),
            &[[100.0, 20.0]; N],
        );
        let result = simulate_robot(&run, &gains, &mut law).unwrap();
        let m = robot_metrics(&result.record, 1.0);
        eprintln!(
            "Panda {}: final tip error {:.3e} mm, final ‖q − q*‖ {:.3e} rad",
            kind.name(),
            m.final_err_mm,
            m.final_joint_err
        );
        // Measured: 0.026, 0.87 and 3.2 mm (from 68 mm at t = 0). Computed torque leaves the
        // lag of the torque held over the 1 ms tick, as pole placement does; Slotine–Li's
        // constant diagonal K is slower on Panda's coupled mass matrix; PID is decoupled.
        let bound = match kind {
            BaselineKind::ComputedTorque => 0.1,
            BaselineKind::SlotineLi => 3.0,
            BaselineKind::Pid => 10.0,
        };
        assert!(m.final_err_mm < bound, "{}: {m:?}", kind.name());
    }
}

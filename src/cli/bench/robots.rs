//! `tvsmc bench`'s robot figures (with the `shipped-robots` feature): gains on both paths for
//! Panda and UR5 along `configs/panda-joint-sine.toml` and `configs/ur5-joint-sine.toml`,
//! Panda's generated controller map, one RK4 step of the simulated Panda and a 2 s run.

use super::{ns_per_call, Figure};
use crate::cli::setup::{load_run, robot_gain_source};
use crate::cli::{CliError, PathKind};
use crate::generated::panda;
use std::hint::black_box;
use std::time::Instant;
use tvsmc_core::jet::Jet;
use tvsmc_core::layout;
use tvsmc_core::reference::JointReference;
use tvsmc_runtime::config::RunConfig;
use tvsmc_runtime::gains::{GainSource, Gains};

/// Simulated seconds of the Panda run whose wall time gives `sim_realtime_panda`.
const PANDA_SIM_S: f64 = 2.0;

/// A robot config of `configs/`.
fn robot_config(file: &str) -> Result<tvsmc_runtime::config::RobotConfig, CliError> {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("configs")
        .join(file);
    match load_run(&path)? {
        RunConfig::Robot(config) => Ok(*config),
        RunConfig::Arm(_) => unreachable!("{file} is a robot config"),
    }
}

/// ns per `gains_into` of `source` along the config's trajectory (1000 times over its duration).
fn gains_ns(source: &dyn GainSource, duration: f64) -> f64 {
    let (n, m) = source.dims();
    let mut g = Gains::zeros(n, m);
    ns_per_call(11, 100, |k| {
        let t = (k % 1000) as f64 * duration / 1000.0;
        source
            .gains_into(black_box(t), &mut g)
            .expect("robot gains");
        black_box(&g);
    })
}

/// The robot figures: gains on both paths for Panda and UR5 along their configs' joint sines;
/// Panda's generated controller map, one RK4 step of the simulated Panda, and a 2 s run.
pub(super) fn robots() -> Result<Vec<Figure>, CliError> {
    let config = robot_config("panda-joint-sine.toml")?;
    let ur5 = robot_config("ur5-joint-sine.toml")?;
    let duration = config.run.spec.duration;
    let source = robot_gain_source(&config, Some(PathKind::Numeric))?;
    let generated = robot_gain_source(&config, Some(PathKind::Generated))?;
    let ur5_generated = robot_gain_source(&ur5, Some(PathKind::Generated))?;
    let gains = gains_ns(source.as_ref(), duration);
    let gains_generated = gains_ns(generated.as_ref(), duration);
    let gains_ur5 = gains_ns(ur5_generated.as_ref(), ur5.run.spec.duration);
    // States along the reference, with their u* (the RK4 step's input).
    let (n, m) = source.dims();
    let mut g = Gains::zeros(n, m);
    let states: Vec<(Vec<f64>, Vec<f64>)> = (0..100)
        .map(|k| {
            let t = k as f64 * duration / 100.0;
            source.gains_into(t, &mut g).expect("numeric gains");
            (g.xs().to_vec(), g.us().to_vec())
        })
        .collect();
    // The generated controller map x → (τ, σ) from the joint jets, off the reference.
    let inertia: [f64; 77] = layout::chain_inertia(&config.model())
        .try_into()
        .expect("Panda: 77 inertial inputs");
    let design: [f64; 21] = layout::design(&config.design())
        .try_into()
        .expect("Panda: 21 design inputs");
    let sliding: [f64; 21] = tvsmc_codegen::targets::default_sliding(7)
        .try_into()
        .expect("Panda: 21 sliding inputs");
    let jets: Vec<([f64; 21], [f64; 14])> = (0..100)
        .map(|k| {
            let t = k as f64 * duration / 100.0;
            let q = config.reference().joints(Jet::<f64, 3>::variable(t));
            let flat: [f64; 21] = layout::joint_jets(&q).try_into().expect("7 joints");
            let x: [f64; 14] =
                std::array::from_fn(|i| states[k].0[i] + 0.01 * (i as f64 - 6.5) / 6.5);
            (flat, x)
        })
        .collect();
    let control = ns_per_call(11, 100, |k| {
        let (q, x) = &jets[k % jets.len()];
        black_box(panda::control_from_jets(
            black_box(q),
            &inertia,
            &design,
            x,
            &sliding,
        ));
    });
    // The generated function alone, on precomputed jets (no reference, no copy, no check).
    let bare = ns_per_call(11, 100, |k| {
        let (q, _) = &jets[k % jets.len()];
        black_box(panda::gains_from_jets(black_box(q), &inertia, &design));
    });
    let mut robot = tvsmc_runtime::plant::chain::Chain::new(&config.run.plant);
    let mut driver = tvsmc_runtime::plant::rk4::Rk4::new(config.dof());
    let h = config.run.spec.step;
    let rk4 = ns_per_call(11, 1000, |k| {
        let (x0, u) = &states[k % states.len()];
        let mut x = x0.clone();
        driver.step(&mut robot, &mut x, black_box(0.0), h, |_, out| {
            out.copy_from_slice(u)
        });
        black_box(&x);
    });
    let mut run = config.run.clone();
    run.spec.duration = PANDA_SIM_S;
    let name = &run.spec.name;
    let mut law = config
        .law()
        .map_err(|e| CliError::simulation(name, e.into()))?;
    let start = Instant::now();
    let result = tvsmc_runtime::run::robot::simulate(&run, source.as_ref(), law.as_mut())
        .map_err(|e| CliError::simulation(name, e))?;
    let wall = start.elapsed().as_secs_f64();
    black_box(&result);
    Ok(vec![
        Figure {
            key: "gains_numeric_ns_panda",
            what: "gains of the 7-joint Panda, numeric (gains_into)",
            value: gains,
            unit: "ns",
        },
        Figure {
            key: "gains_generated_ns_panda",
            what: "gains of the 7-joint Panda, generated (gains_into)",
            value: gains_generated,
            unit: "ns",
        },
        Figure {
            key: "gains_from_jets_ns_panda",
            what: "Panda gains_from_jets alone (generated; jets precomputed)",
            value: bare,
            unit: "ns",
        },
        Figure {
            key: "gains_generated_ns_ur5",
            what: "gains of the 6-joint UR5, generated (gains_into)",
            value: gains_ur5,
            unit: "ns",
        },
        Figure {
            key: "control_generated_ns_panda",
            what: "Panda controller map x → (τ, σ), generated (control_from_jets)",
            value: control,
            unit: "ns",
        },
        Figure {
            key: "rk4_step_ns_panda",
            what: "one RK4 step of the simulated Panda (4 stages)",
            value: rk4,
            unit: "ns",
        },
        Figure {
            key: "sim_realtime_panda",
            what: "simulated seconds per wall second (Panda, 2 s, numeric)",
            value: PANDA_SIM_S / wall,
            unit: "×",
        },
    ])
}

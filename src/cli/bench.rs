//! `tvsmc bench`: ns per evaluation of the gains and of the whole controller map, on both
//! paths; simulator steps per second; wall time of `tvsmc paper`. Medians over repeats, inputs
//! varied between calls so nothing is hoisted, every result consumed through `black_box`.
//!
//! The controller map is the one of the reference point in issue 5: (t, x) → (τ, σ) for the
//! continuous sliding law with λ = (1, 1), α = p² + 20p + 100, s0 = 10, q = 0.5, k = 5,
//! f(σ) = σ, no boundary layer, no friction feed-forward, τ = u* + Δu, including the reference
//! trajectory's inverse kinematics and jets.
//!
//! The robot figures (issues 11, 12) use the shipped `configs/panda-joint-sine.toml` and
//! `configs/ur5-joint-sine.toml`: ns per `gains_into` along their joint sines on both paths,
//! ns per call of Panda's generated controller map, ns per RK4 step of the simulated Panda, and
//! the real-time factor of a 2 s Panda run on the numeric path. The observer's and the
//! super-twisting law's tick on Panda (issue 21) need no generated code, nor do the numeric
//! gains of synthetic chains of 10 and 20 joints (issue 25).

use super::CliError;

mod chains;
mod observer;
#[cfg(feature = "shipped-robots")]
mod robots;
use crate::generated::{arm, GeneratedSource};
use std::hint::black_box;
use std::time::Instant;
use tvsmc_core::arm::ArmParams;
use tvsmc_core::jet::Jet;
use tvsmc_core::layout::{self, ARM_JET_LEN};
use tvsmc_core::numeric::{analyze, gains_from_jets};
use tvsmc_core::placement::Design;
use tvsmc_core::reference::{Circle, JointReference};
use tvsmc_runtime::gains::{GainSource, Gains};
use tvsmc_runtime::law::ContinuousSmc;
use tvsmc_runtime::law::Law;
use tvsmc_runtime::numeric_source::NumericSource;

/// The gains of the benchmark's continuous law (issue 5), `[s0_1, s0_2, q_1, q_2, k_1, k_2]`.
pub const SLIDING: [f64; 6] = [10.0, 10.0, 0.5, 0.5, 5.0, 5.0];

/// Runs of scenario 2 whose median wall time gives the simulator figures.
const SIM_REPEATS: usize = 11;

/// Runs of the study whose wall time gives `study_runs_per_min`.
const STUDY_RUNS: usize = 24;

/// One measured figure.
#[derive(Clone, Debug)]
pub struct Figure {
    pub key: &'static str,
    pub what: &'static str,
    pub value: f64,
    pub unit: &'static str,
}

/// Median ns per call of `f(k)` over `repeats` batches of `batch` calls.
fn ns_per_call(repeats: usize, batch: usize, mut f: impl FnMut(usize)) -> f64 {
    for k in 0..batch {
        f(k); // warm up
    }
    let mut times: Vec<f64> = (0..repeats)
        .map(|r| {
            let start = Instant::now();
            for k in 0..batch {
                f(r * batch + k);
            }
            start.elapsed().as_nanos() as f64 / batch as f64
        })
        .collect();
    times.sort_by(f64::total_cmp);
    times[times.len() / 2]
}

/// Joint jets along the circle at a few hundred times, flattened as the generated code wants.
fn jet_inputs(
    circle: &Circle<f64>,
    count: usize,
) -> Vec<([f64; 2 * ARM_JET_LEN], Vec<Jet<f64, ARM_JET_LEN>>)> {
    (0..count)
        .map(|k| {
            let t = k as f64 * circle.period / count as f64;
            let q = circle.joints(Jet::<f64, ARM_JET_LEN>::variable(t));
            let flat = layout::joint_jets(&q).try_into().expect("2 joints");
            (flat, q)
        })
        .collect()
}

/// Runs every measurement.
pub fn measure() -> Result<Vec<Figure>, CliError> {
    let (repeats, batch) = (31, 20_000);
    let params = ArmParams::paper();
    let circle = Circle::paper();
    let design = Design::default_for(2);
    let plant = params.model::<f64>();
    let s = analyze(&plant, &circle, 0.0)?;
    let (mv, rv) = (layout::arm_model(&params), layout::circle(&circle));
    let dv: [f64; 6] = layout::design(&design).try_into().expect("6 design values");
    let jets = jet_inputs(&circle, 256);
    let states: Vec<[f64; 4]> = (0..256)
        .map(|k| {
            let e = (k as f64 * 0.37).sin() * 0.01;
            let t = k as f64 * circle.period / 256.0;
            let q = circle.joints(Jet::<f64, 3>::variable(t));
            [
                q[0].re() + e,
                q[1].re() - e,
                q[0].derivative(1) + 2.0 * e,
                q[1].derivative(1) - e,
            ]
        })
        .collect();
    let mut figs = Vec::new();

    let gen_gains = ns_per_call(repeats, batch, |k| {
        let (flat, _) = &jets[k % jets.len()];
        black_box(arm::gains_from_jets(
            black_box(flat),
            black_box(&mv),
            black_box(&dv),
        ));
    });
    figs.push(Figure {
        key: "gains_generated_ns",
        what: "gains from reference jets, generated",
        value: gen_gains,
        unit: "ns",
    });
    let num_gains = ns_per_call(repeats, batch / 20, |k| {
        let (_, q) = &jets[k % jets.len()];
        black_box(gains_from_jets(&plant, black_box(q), &design, &s, 0.0));
    });
    figs.push(Figure {
        key: "gains_numeric_ns",
        what: "gains from reference jets, numeric",
        value: num_gains,
        unit: "ns",
    });

    let gen_step = ns_per_call(repeats, batch, |k| {
        let t = (k % 10_000) as f64 * 1e-3;
        let x = &states[k % states.len()];
        black_box(arm::control(
            black_box(&[t]),
            &rv,
            &mv,
            &dv,
            black_box(x),
            &SLIDING,
        ));
    });
    figs.push(Figure {
        key: "step_generated_ns",
        what: "full map (t, x) → (τ, σ), generated",
        value: gen_step,
        unit: "ns",
    });
    let source = NumericSource::new(&params, &circle, &design)?;
    let mut law = ContinuousSmc::from_slices(
        &[[100.0, 20.0]; 2],
        &[10.0; 2],
        &[0.5; 2],
        &[5.0; 2],
        &[0.0; 2],
    );
    let (mut g, mut out) = (Gains::zeros(4, 2), law.output());
    let num_step = ns_per_call(repeats, batch / 20, |k| {
        let t = (k % 10_000) as f64 * 1e-3;
        let x = &states[k % states.len()];
        source
            .gains_into(black_box(t), &mut g)
            .expect("numeric gains");
        let dx: [f64; 4] = std::array::from_fn(|i| x[i] - g.xs()[i]);
        law.control(t, &g, &dx, &mut out);
        let us = g.us();
        black_box(([us[0] + out.du[0], us[1] + out.du[1]], &out.sigma));
    });
    figs.push(Figure {
        key: "step_numeric_ns",
        what: "full map (t, x) → (τ, σ), numeric",
        value: num_step,
        unit: "ns",
    });

    // Simulator: scenario 2 on the generated path; RK4 steps per wall second.
    let configs = super::run::paper_configs()?;
    let s2 = configs
        .iter()
        .find(|c| c.scenario.name.starts_with("s2-"))
        .expect("s2 ships");
    let gsrc = GeneratedSource::new(&params, &circle, &design)?;
    // Median wall time over repeated runs (one run is ~20 ms, short enough to be disturbed).
    let mut walls = Vec::new();
    for _ in 0..SIM_REPEATS {
        let start = Instant::now();
        let run = tvsmc_runtime::run::arm::simulate(s2, &gsrc)
            .map_err(|e| CliError::simulation(&s2.scenario.name, e))?;
        walls.push(start.elapsed().as_secs_f64());
        black_box(run.record.len());
    }
    walls.sort_by(f64::total_cmp);
    let wall = walls[walls.len() / 2];
    let steps = (s2.simulation.duration / s2.simulation.step).round();
    figs.push(Figure {
        key: "sim_steps_per_s",
        what: "simulator RK4 steps per second (s2, generated path)",
        value: steps / wall,
        unit: "steps/s",
    });
    figs.push(Figure {
        key: "sim_realtime_factor",
        what: "simulated seconds per wall second (s2)",
        value: s2.simulation.duration / wall,
        unit: "×",
    });

    figs.extend(observer::figures()?);
    figs.extend(chains::figures()?);
    #[cfg(feature = "shipped-robots")]
    figs.extend(robots::robots()?);
    #[cfg(not(feature = "shipped-robots"))]
    eprintln!(
        "note: the robot keys of the gains and the simulator (`gains_*_panda`, `*_ur5`, …) need \
         Panda's and UR5's generated code: \
         `cargo run --release --features shipped-robots -- bench`"
    );

    // The robustness study on the paper's arm (s3: friction, disturbance, torque limit): runs
    // of 20 s, every law, on all cores.
    let s3 = configs
        .iter()
        .find(|c| c.scenario.name.starts_with("s3-"))
        .expect("s3 ships");
    let start = Instant::now();
    let stop = std::sync::atomic::AtomicBool::new(false);
    let target = tvsmc_runtime::study::run::Base::Arm(s3);
    let done = super::study::study_runs(target, &gsrc, STUDY_RUNS, 1, &stop, &|| {})?.len();
    figs.push(Figure {
        key: "study_runs_per_min",
        what: "`tvsmc study` runs per minute (paper arm, s3, 20 s, every law of the study, all cores)",
        value: done as f64 * 60.0 / start.elapsed().as_secs_f64(),
        unit: "runs/min",
    });

    let dir = std::env::temp_dir().join(format!("tvsmc-bench-paper-{}", std::process::id()));
    let start = Instant::now();
    super::run::paper(&dir, None)?;
    let wall = start.elapsed().as_secs_f64();
    let _ = std::fs::remove_dir_all(&dir);
    figs.push(Figure {
        key: "paper_wall_s",
        what: "wall time of `tvsmc paper` (5 scenarios, plots)",
        value: wall,
        unit: "s",
    });
    Ok(figs)
}

pub fn run(kv: bool) -> Result<(), CliError> {
    let figs = measure()?;
    for f in &figs {
        if kv {
            println!("{}={}", f.key, f.value);
        } else {
            println!("{:<52} {:>14.1} {}", f.what, f.value, f.unit);
        }
    }
    Ok(())
}

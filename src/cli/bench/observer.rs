//! `tvsmc bench`'s figures of issue 21 on Panda (`configs/panda-joint-sine.toml`, 7 joints,
//! numeric gains precomputed along its joint sine): ns per tick of the measurement supervisor
//! (issue 22), the extended-state observer and the super-twisting law, each as firmware runs it (`tvsmc-controller` with M = 7 in
//! arrays, f64, allocation-free).

use super::{ns_per_call, Figure};
use crate::cli::setup::{load_run, robot_gain_source};
use crate::cli::{CliError, PathKind};
use std::hint::black_box;
use tvsmc_controller::{
    levant_gains, Bounds, Discretization, Eso, EsoChannel, Law, Output, Square, SuperTwisting,
    SuperTwistingChannel, Supervisor,
};
use tvsmc_runtime::config::RunConfig;
use tvsmc_runtime::gains::Gains;
use tvsmc_runtime::run::RunError;

/// The name errors carry.
const BENCH: &str = "panda-joint-sine (bench)";

const N: usize = 7;
/// Gains precomputed along the trajectory, cycled through by the calls.
const POINTS: usize = 64;

/// `supervisor_tick_ns_panda`, `eso_tick_ns_panda` and `super_twisting_tick_ns_panda`.
pub(super) fn figures() -> Result<Vec<Figure>, CliError> {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("configs/panda-joint-sine.toml");
    let RunConfig::Robot(config) = load_run(&path)? else {
        unreachable!("panda-joint-sine.toml is a robot config")
    };
    let source = robot_gain_source(&config, Some(PathKind::Numeric))?;
    let (n, m) = source.dims();
    assert_eq!((n, m), (2 * N, N), "Panda has {N} joints");
    let duration = config.run.spec.duration;
    let tc = config.run.spec.control_period;
    let gains: Vec<(f64, Gains)> = (0..POINTS)
        .map(|k| {
            let t = k as f64 * duration / POINTS as f64;
            let mut g = Gains::zeros(n, m);
            source.gains_into(t, &mut g).map(|()| (t, g))
        })
        .collect::<Result<_, _>>()?;
    // Small errors that vary from call to call, so nothing is hoisted; formed outside the timed
    // calls (their sines would cost more than a supervisor tick).
    let dq = |k: usize| -> [f64; N] {
        std::array::from_fn(|i| 1e-3 * ((k * 7 + i) as f64 * 0.37).sin())
    };
    let errors: Vec<[f64; N]> = (0..POINTS).map(dq).collect();

    let mut eso = Eso::<[EsoChannel<f64>; N], Square<f64, N>>::new(&[50.0; N], tc)
        .map_err(|e| CliError::simulation(BENCH, RunError::from(e)))?;
    eso.reset(&[0.0; N]);
    let (mut dx_hat, mut d_hat) = ([0.0; 2 * N], [0.0; N]);
    let du = [0.1; N];
    let eso_ns = ns_per_call(31, 2000, |k| {
        let (t, g) = &gains[k % POINTS];
        eso.update(
            *t,
            &g.model(),
            black_box(&errors[k % POINTS]),
            &du,
            &mut dx_hat,
            &mut d_hat,
        );
        black_box((&dx_hat, &d_hat));
    });

    let s = &config.sliding;
    let arr = |v: &[f64]| -> [f64; N] { std::array::from_fn(|i| v[i]) };
    let alpha: [[f64; 2]; N] = std::array::from_fn(|i| config.alpha[i]);
    let gains_of = |i: usize| levant_gains(s.lipschitz[i]);
    let (k1, k2): ([f64; N], [f64; N]) = (
        std::array::from_fn(|i| gains_of(i).0),
        std::array::from_fn(|i| gains_of(i).1),
    );
    let mut law = SuperTwisting::<[SuperTwistingChannel<f64>; N], Square<f64, N>>::new(
        &alpha,
        &arr(&s.xi0),
        &k1,
        &k2,
        s.sample_period,
        Discretization::Implicit,
    )
    .and_then(|l| l.with_residual_gain(s.residual_gain))
    .map_err(|e| CliError::simulation(BENCH, RunError::from(e)))?;
    let (mut out_du, mut v, mut sigma) = ([0.0; N], [0.0; N], [0.0; N]);
    // Ticks 1 ms apart: one in ten is a sample instant of the 10 ms law.
    let st_ns = ns_per_call(31, 2000, |k| {
        let (_, g) = &gains[k % POINTS];
        let e = &errors[k % POINTS];
        let dx: [f64; 2 * N] = std::array::from_fn(|i| e[i % N]);
        let out = Output {
            du: &mut out_du,
            v: &mut v,
            sigma: &mut sigma,
        };
        law.control(k as f64 * tc, &g.view(), black_box(&dx), out);
        black_box(&out_du);
    });
    // The supervisor's checks of one tick: t, the 7 positions and rates finite, the time since
    // the last tick, |q − q*| and |q̇| against their bounds.
    let mut supervisor = Supervisor::new(Bounds {
        control_period: tc,
        ..Bounds::default()
    });
    // The measurements, formed outside the timed calls.
    let measured: Vec<([f64; N], [f64; N])> = (0..POINTS)
        .map(|k| {
            let (xs, e) = (gains[k].1.xs(), dq(k));
            (
                std::array::from_fn(|i| xs[i] + e[i]),
                std::array::from_fn(|i| xs[N + i] - e[i]),
            )
        })
        .collect();
    let sup_ns = ns_per_call(31, 2000, |k| {
        let (_, g) = &gains[k % POINTS];
        let (q, qd) = &measured[k % POINTS];
        let t = k as f64 * tc;
        let checked = supervisor
            .check_input(t, black_box(q), Some(qd))
            .and_then(|()| supervisor.check_measurement(q, Some(qd), &g.xs()[..N]));
        match black_box(checked) {
            Ok(()) => supervisor.accept(t),
            // k restarts with each repetition: t steps back once per 2000 calls.
            Err(_) => supervisor.reset(),
        }
    });
    Ok(vec![
        Figure {
            key: "supervisor_tick_ns_panda",
            what: "measurement supervisor, one tick (Panda, 7 joints)",
            value: sup_ns,
            unit: "ns",
        },
        Figure {
            key: "eso_tick_ns_panda",
            what: "extended-state observer, one tick (Panda, 7 joints)",
            value: eso_ns,
            unit: "ns",
        },
        Figure {
            key: "super_twisting_tick_ns_panda",
            what: "super-twisting law, one 1 kHz tick (Panda, Ts = 10 ms)",
            value: st_ns,
            unit: "ns",
        },
    ])
}

//! The Rust call beside bench_step.c (examples/c, docs/c.md): `Controller::step` of the same
//! generated crate on the same 40 recorded ticks (the crate's `tests/c/ticks.h`, read at start),
//! reset untimed after each 40, each call timed alone with `Instant` (clock_gettime, vDSO). Pin
//! it with `taskset -c CPU`. Prints bench_step.c's keys with `rust_` for `c_`. Build (`--cfg f32`
//! for an f32 crate):
//!     rustc -O --edition 2021 bench_step.rs --extern tvsmc_panda_controller=CRATE/target/release/libtvsmc_panda_controller.rlib -L CRATE/target/release/deps
//!     ./bench_step CRATE/tests/c/ticks.h [calls]
use std::time::Instant;
use tvsmc_panda_controller::controller::{Controller, DEFAULT_PARAMS, N};

#[cfg(not(f32))]
type Real = f64;
#[cfg(f32)]
type Real = f32;
const LABEL: &str = if cfg!(f32) { "f32" } else { "f64" };

struct Tick {
    t: f64,
    q: [Real; N],
    qd: Option<[Real; N]>,
}

/// The rows `{t, {q}, has_qd, {qd}, {tau}, {sigma}},` of ticks.h.
fn ticks(text: &str) -> Vec<Tick> {
    text.lines()
        .filter(|l| l.starts_with("    {"))
        .map(|l| {
            let v: Vec<f64> = l
                .replace(['{', '}'], "")
                .split(',')
                .filter(|s| !s.trim().is_empty())
                .map(|s| s.trim().parse().expect("a number"))
                .collect();
            let at = |k: usize| -> [Real; N] { std::array::from_fn(|i| v[k + i] as Real) };
            Tick {
                t: v[0],
                q: at(1),
                qd: (v[1 + N] != 0.0).then(|| at(2 + N)),
            }
        })
        .collect()
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let recorded = ticks(&std::fs::read_to_string(&args[1]).expect("ticks.h"));
    let calls: usize = args.get(2).map_or(1_000_000, |s| s.parse().unwrap());
    let mut c = Controller::new(DEFAULT_PARAMS).expect("the config's controller");
    let mut ns = vec![0u64; calls];
    let mut sink = 0.0;
    for k in 0..calls + 10_000 {
        let x = &recorded[k % recorded.len()];
        if k % recorded.len() == 0 {
            c.reset();
        }
        let t0 = Instant::now();
        let tau = c.step(x.t, &x.q, x.qd.as_ref());
        let dt = t0.elapsed().as_nanos() as u64;
        sink += f64::from(tau[0]);
        assert!(c.fault().is_none(), "t = {} s: a fault", x.t);
        if k >= 10_000 {
            ns[k - 10_000] = dt;
        }
    }
    std::hint::black_box(sink);
    ns.sort_unstable();
    let q = |p: f64| ns[((p * calls as f64) as usize).min(calls - 1)];
    let (p50, max) = (q(0.5), ns[calls - 1]);
    println!("rust_step_{LABEL}_calls={calls}");
    println!("rust_step_{LABEL}_p50_ns={p50}\nrust_step_{LABEL}_p99_ns={}", q(0.99));
    println!("rust_step_{LABEL}_p999_ns={}\nrust_step_{LABEL}_max_ns={max}", q(0.999));
    println!("rust_step_{LABEL}_max_over_p50={:.2}", max as f64 / p50 as f64);
}

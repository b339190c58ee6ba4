//! The per-tick hot path allocates nothing: the generated gains written into the caller's
//! buffer, each law (m = 2 and m = 3, the pivoted solve with Λ) written into the caller's
//! output, and a whole simulated run, whose number of allocations (validation aside) does not
//! depend on its length. Counted by a global allocator that counts the calls of the current thread.

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use tvsmc::generated::GeneratedSource;
use tvsmc_runtime::config::Config;
use tvsmc_runtime::gains::{GainSource, Gains};
use tvsmc_runtime::law::{ContinuousSmc, DiscreteSmc, Law, PolePlacement};

thread_local! {
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
}

struct Counting;

fn count() {
    let _ = ALLOCATIONS.try_with(|c| c.set(c.get() + 1));
}

// SAFETY: every call is forwarded unchanged to the system allocator; counting touches only a
// const-initialized thread-local `Cell` (no allocation, no destructor).
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count();
        System.alloc(layout)
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        count();
        System.alloc_zeroed(layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count();
        System.realloc(ptr, layout, new_size)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
}

#[global_allocator]
static COUNTING: Counting = Counting;

/// Allocations made by `f` on this thread.
fn allocations(f: impl FnOnce()) -> usize {
    let before = ALLOCATIONS.with(Cell::get);
    f();
    ALLOCATIONS.with(Cell::get) - before
}

fn scenario(name: &str) -> Config {
    Config::parse_and_validate(tvsmc_runtime::scenarios::scenario(name).unwrap()).unwrap()
}

#[test]
fn generated_gains_and_the_laws_do_not_allocate_per_tick() {
    let c = Config::default();
    let source = GeneratedSource::new(&c.model_params(), &c.circle(), &c.design()).unwrap();
    let mut g = Gains::zeros(4, 2);
    for name in ["s1-pp-csmc", "s2-pp-dsmc", "s4-pp-dist"] {
        let mut law = scenario(name).law().unwrap();
        let mut out = law.output();
        let n = allocations(|| {
            for k in 0..200 {
                let t = k as f64 * 1e-3;
                source.gains_into(t, &mut g).unwrap();
                let dx: [f64; 4] = std::array::from_fn(|i| 1e-3 * (i + 1) as f64);
                law.control(t, &g, &dx, &mut out);
            }
        });
        assert_eq!(n, 0, "{name}: {}", law.name());
    }
}

#[test]
fn three_channel_laws_do_not_allocate_per_tick() {
    let (n, m) = (6, 3);
    let t: Vec<f64> = (0..n * n)
        .map(|k| if k % (n + 1) == 0 { 1.0 } else { 0.01 })
        .collect();
    let d: Vec<f64> = (0..m * n).map(|k| k as f64).collect();
    // A zero top-left entry: the pivoted elimination exchanges rows.
    let lambda = [0.0, 0.9, 0.2, 1.1, 0.1, -0.3, 0.2, -0.4, 0.7];
    let g = Gains::from_row_major(
        n, m, &[0.0; 6], &[0.0; 3], &[0.0; 36], &[0.0; 18], &t, &d, &lambda,
    );
    let alpha = [[100.0, 20.0]; 3];
    let laws: Vec<Box<dyn Law>> = vec![
        Box::new(PolePlacement::with_channels(m)),
        Box::new(ContinuousSmc::from_slices(
            &alpha, &[10.0; 3], &[1.0; 3], &[5.0; 3], &[0.0; 3],
        )),
        Box::new(DiscreteSmc::from_slices(&alpha, &[-0.9; 3], &[1.0; 3], 0.01).unwrap()),
    ];
    for mut law in laws {
        let mut out = law.output();
        let dx = [0.01, -0.02, 0.03, 0.1, -0.1, 0.2];
        let n = allocations(|| {
            for k in 0..100 {
                law.control(k as f64 * 1e-3, &g, &dx, &mut out);
            }
        });
        assert_eq!(n, 0, "{}", law.name());
        assert!(out.du.iter().all(|x| x.is_finite()), "{out:?}");
    }
}

#[test]
fn a_simulated_run_allocates_the_same_for_any_length() {
    let source = {
        let c = Config::default();
        GeneratedSource::new(&c.model_params(), &c.circle(), &c.design()).unwrap()
    };
    use tvsmc_runtime::config::LawKind;
    // The super-twisting law with the observer and the saturation-aware window: every part of
    // the loop issue 21 added.
    for (name, observer, twisting) in [
        ("s1-pp-csmc", false, false),
        ("s3-pp-dsmc-dist", false, false),
        ("s3-pp-dsmc-dist", true, false),
        ("s3-pp-dsmc-dist", true, true),
    ] {
        let run = |duration: f64| {
            let mut c = scenario(name);
            c.simulation.duration = duration;
            if observer {
                c.estimator.kind = Some(tvsmc_runtime::config::estimator::EstimatorKind::Eso);
            }
            if twisting {
                c.sliding.law = LawKind::SuperTwisting;
                c.sliding.saturation_aware = true;
            }
            // `simulate` validates the config first, and validation samples the trajectory over
            // the run (a list that grows with it): not part of the loop, so not counted.
            let validation = allocations(|| c.validate().unwrap());
            allocations(|| {
                tvsmc_runtime::run::arm::simulate(&c, &source).unwrap();
            }) - validation
        };
        let (short, long) = (run(0.2), run(1.0));
        assert_eq!(
            short, long,
            "{name} (observer: {observer}, super-twisting: {twisting}): 0.2 s of simulation vs 1 s"
        );
    }
}

/// The robots' generated functions allocate nothing (their outputs are arrays).
#[test]
#[cfg(feature = "shipped-robots")]
fn generated_robot_functions_do_not_allocate() {
    use tvsmc::generated::panda;
    let q: [f64; 21] = std::array::from_fn(|i| 0.1 * i as f64 - 1.0);
    let inertia: [f64; 77] = std::array::from_fn(|i| 0.2 + 0.01 * i as f64);
    let design: [f64; 21] = std::array::from_fn(|i| if i < 7 { 1.0 } else { 20.0 });
    let x: [f64; 14] = std::array::from_fn(|i| 0.05 * i as f64);
    let sliding: [f64; 21] = [1.0; 21];
    let n = allocations(|| {
        for _ in 0..10 {
            std::hint::black_box(panda::gains_from_jets(&q, &inertia, &design));
            std::hint::black_box(panda::t_rate_from_jets(&q, &inertia, &design));
            std::hint::black_box(panda::control_from_jets(
                &q, &inertia, &design, &x, &sliding,
            ));
        }
    });
    assert_eq!(n, 0, "Panda's generated functions allocated");
}

/// The controller crate's `Tracker` (what generated crates and firmware run: law, observer,
/// feed-forward, limits) allocates nothing per tick, on the arm's generated gains (computed in
/// the count too), with every law and with and without the observer.
#[test]
fn the_tracker_does_not_allocate_per_tick() {
    use tvsmc_controller::{
        Actuation, AnyLaw, At, Discretization, LawParams, ObserverParams, Reaching, Tracker,
    };
    let c = Config::default();
    let source = GeneratedSource::new(&c.model_params(), &c.circle(), &c.design()).unwrap();
    let mut g = Gains::zeros(4, 2);
    let alpha = [[100.0, 20.0]; 2];
    let laws = [
        LawParams::PolePlacement,
        LawParams::Continuous {
            s0: [10.0; 2],
            q: [0.5; 2],
            k: [5.0; 2],
            boundary_layer: [0.0; 2],
        },
        LawParams::Discrete {
            xi0: [-0.9; 2],
            eta: [1.0; 2],
            sample_period: 0.01,
        },
        LawParams::SuperTwisting {
            xi0: [-0.9; 2],
            k1: [4.7; 2],
            k2: [11.0; 2],
            sample_period: 0.01,
            residual_gain: 0.25,
            discretization: Discretization::Implicit,
            reaching: Reaching::Integral,
        },
    ];
    let actuation = Actuation {
        feedforward: Some([2.0, 0.25]),
        torque_limit: Some([10.0, 5.0]),
        saturation_aware: true,
        max_torque_rate: Some([1000.0, 1000.0]),
    };
    for law in laws {
        for observer in [
            None,
            Some(ObserverParams {
                bandwidth: [50.0; 2],
                period: 1e-3,
                compensate: true,
            }),
        ] {
            let mut tracker = Tracker::new(
                AnyLaw::<f64, 2>::new(&law, &alpha).unwrap(),
                observer,
                actuation,
            )
            .unwrap();
            let n = allocations(|| {
                for k in 0..200 {
                    let t = k as f64 * 1e-3;
                    source.gains_into(t, &mut g).unwrap();
                    let at = At {
                        xs: g.xs(),
                        us: g.us(),
                        gains: g.view(),
                        model: g.model(),
                    };
                    let q = [g.xs()[0] + 0.01, g.xs()[1] - 0.02];
                    let qd = [g.xs()[2], g.xs()[3] + 0.1];
                    tracker.step(t, &at, &q, Some(&qd));
                }
            });
            assert_eq!(n, 0, "{law:?}, observer {observer:?}");
            assert_eq!(tracker.fault(), None);
        }
    }
}

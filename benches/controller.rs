//! Criterion benches of the cases `tvsmc bench` measures (for regression tracking):
//! gains from reference jets and the full controller map, generated and numeric; one simulated
//! second of scenario 2.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use tvsmc::cli::bench::SLIDING;
use tvsmc::generated::{arm, GeneratedSource};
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

fn benches(c: &mut Criterion) {
    let params = ArmParams::paper();
    let circle = Circle::paper();
    let design = Design::default_for(2);
    let plant = params.model::<f64>();
    let s = analyze(&plant, &circle, 0.0).unwrap();
    let (mv, rv) = (layout::arm_model(&params), layout::circle(&circle));
    let dv: [f64; 6] = layout::design(&design).try_into().unwrap();
    let q = circle.joints(Jet::<f64, ARM_JET_LEN>::variable(1.3));
    let flat: [f64; 2 * ARM_JET_LEN] = layout::joint_jets(&q).try_into().unwrap();
    let x = [
        q[0].re() + 0.01,
        q[1].re() - 0.01,
        q[0].derivative(1),
        q[1].derivative(1),
    ];

    c.bench_function("gains_generated", |b| {
        b.iter(|| arm::gains_from_jets(black_box(&flat), black_box(&mv), black_box(&dv)))
    });
    c.bench_function("gains_numeric", |b| {
        b.iter(|| gains_from_jets(&plant, black_box(&q), &design, &s, 0.0))
    });
    c.bench_function("step_generated", |b| {
        b.iter(|| arm::control(black_box(&[1.3]), &rv, &mv, &dv, black_box(&x), &SLIDING))
    });
    let source = NumericSource::new(&params, &circle, &design).unwrap();
    let mut law = ContinuousSmc::from_slices(
        &[[100.0, 20.0]; 2],
        &[10.0; 2],
        &[0.5; 2],
        &[5.0; 2],
        &[0.0; 2],
    );
    let (mut g, mut out) = (Gains::zeros(4, 2), law.output());
    c.bench_function("step_numeric", |b| {
        b.iter(|| {
            source.gains_into(black_box(1.3), &mut g).unwrap();
            let dx: [f64; 4] = std::array::from_fn(|i| x[i] - g.xs()[i]);
            law.control(1.3, &g, &dx, &mut out);
            let us = g.us();
            [us[0] + out.du[0], us[1] + out.du[1]]
        })
    });
    let mut cfg = tvsmc::cli::run::paper_configs().unwrap().remove(1);
    cfg.simulation.duration = 1.0;
    let gsrc = GeneratedSource::new(&params, &circle, &design).unwrap();
    c.bench_function("simulate_1s_s2", |b| {
        b.iter(|| {
            tvsmc_runtime::run::arm::simulate(black_box(&cfg), &gsrc)
                .unwrap()
                .record
                .len()
        })
    });
}

criterion_group! {
    name = controller;
    config = Criterion::default().without_plots();
    targets = benches
}
criterion_main!(controller);

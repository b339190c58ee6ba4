//! `tvsmc bench`'s long-chain figures (issue 25): ns per numeric `gains_into` of the synthetic
//! serial chains of 10 and 20 joints ([`tvsmc_urdf::synthetic::serial_chain`]) along a joint sine,
//! by the closed form of a mechanical plant (STEP 1 from jets of length 5, the gains from jets
//! of length 3). No generated code: these robots are not compiled in.

use super::{ns_per_call, Figure};
use crate::cli::CliError;
use std::hint::black_box;
use tvsmc_core::placement::Design;
use tvsmc_core::reference::JointSine;
use tvsmc_runtime::gains::{GainSource, Gains};
use tvsmc_runtime::numeric_source::NumericSource;

/// Seconds of the joint sine the gains are sampled over.
const DURATION: f64 = 4.0;

/// ns per numeric `gains_into` of the n-joint synthetic chain.
fn gains_ns(n: usize) -> Result<f64, CliError> {
    let robot = tvsmc_urdf::parse(
        &tvsmc_urdf::synthetic::serial_chain(n),
        "end",
        &Default::default(),
    )
    .expect("the synthetic chain parses");
    let reference = JointSine {
        center: vec![0.0; n],
        amplitude: vec![0.3; n],
        period: (0..n).map(|i| 4.0 + 0.2 * i as f64).collect(),
        phase: vec![0.0; n],
    };
    let source = NumericSource::mechanical(
        robot.chain.model::<f64>(),
        reference,
        &Design::default_for(n),
        0.0,
    )?;
    let mut g = Gains::zeros(2 * n, n);
    Ok(ns_per_call(5, 20, |k| {
        let t = (k % 100) as f64 * DURATION / 100.0;
        source
            .gains_into(black_box(t), &mut g)
            .expect("chain gains");
        black_box(&g);
    }))
}

pub(super) fn figures() -> Result<Vec<Figure>, CliError> {
    Ok(vec![
        Figure {
            key: "gains_numeric_ns_chain10",
            what: "gains of a 10-joint synthetic chain, numeric (gains_into)",
            value: gains_ns(10)?,
            unit: "ns",
        },
        Figure {
            key: "gains_numeric_ns_chain20",
            what: "gains of a 20-joint synthetic chain, numeric (gains_into)",
            value: gains_ns(20)?,
            unit: "ns",
        },
    ])
}

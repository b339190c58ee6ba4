//! The constants of [`PAPER_S2`] are the paper's: the generated code's inputs equal tvsmc-core's
//! layout functions on `Circle::paper()`, `ArmParams::paper()` and the default design, rounded to
//! f32, and the law's parameters are those of the shipped `configs/s2-pp-dsmc.toml`.

use tvsmc_core::arm::ArmParams;
use tvsmc_core::layout;
use tvsmc_core::placement::Design;
use tvsmc_core::reference::Circle;
use tvsmc_embedded_example::PAPER_S2;
use tvsmc_runtime::config::{Config, LawKind};

fn f32s(v: &[f64]) -> Vec<f32> {
    v.iter().map(|x| *x as f32).collect()
}

#[test]
fn generated_inputs_are_the_core_layouts() {
    assert_eq!(
        PAPER_S2.reference.to_vec(),
        f32s(&layout::circle(&Circle::paper()))
    );
    assert_eq!(
        PAPER_S2.model.to_vec(),
        f32s(&layout::arm_model(&ArmParams::paper()))
    );
    assert_eq!(
        PAPER_S2.design.to_vec(),
        f32s(&layout::design(&Design::default_for(2)))
    );
}

#[test]
fn law_parameters_are_scenario_s2() {
    let text = tvsmc_runtime::scenarios::scenario("s2-pp-dsmc").expect("shipped");
    let c = Config::parse_and_validate(text).expect("valid");
    assert_eq!(c.sliding.law, LawKind::Discrete);
    assert_eq!(PAPER_S2.xi0, c.sliding.xi0);
    assert_eq!(PAPER_S2.eta, c.sliding.eta);
    assert_eq!(PAPER_S2.sample_period, c.sliding.sample_period);
    // The config's circle, design model and pole placement are the defaults checked above.
    assert_eq!(
        PAPER_S2.reference.to_vec(),
        f32s(&layout::circle(&c.circle()))
    );
    assert_eq!(
        PAPER_S2.model.to_vec(),
        f32s(&layout::arm_model(&c.model_params()))
    );
    assert_eq!(PAPER_S2.design.to_vec(), f32s(&layout::design(&c.design())));
    // s2 turns the friction feed-forward on, with the model's Coulomb levels; PAPER_S2 leaves
    // it to the caller (τ = u* + Δu), and the closed-loop test sets it to these.
    assert!(c.feedforward.friction);
    assert_eq!(c.model_params().friction, [2.0, 0.25]);
    assert_eq!(PAPER_S2.friction_feedforward, [0.0, 0.0]);
}

/// The whole controller state (constants, the law with its held v, clock and integrator, the
/// observer, the last tick) lives in the struct: no heap, and small enough for any RAM budget.
#[test]
fn controller_state_is_small() {
    let size = std::mem::size_of::<tvsmc_embedded_example::Controller>();
    eprintln!("size_of::<Controller>() = {size} bytes");
    assert!(size <= 640, "{size} bytes");
}

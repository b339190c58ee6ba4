//! What `Controller::step` does on bad input: zero torque and a latched fault, never a panic;
//! the next valid tick computes torque again.

use tvsmc_controller::LawError;
use tvsmc_embedded_example::{Controller, Fault, Params, ParamsError, PAPER_S2};

fn on_reference(ctl: &Controller, t: f64) -> [f32; 4] {
    ctl.reference_at(t).expect("finite")
}

#[test]
fn non_finite_time_or_state_gives_zero_torque_and_a_fault() {
    let mut ctl = Controller::new(PAPER_S2).unwrap();
    let x = on_reference(&ctl, 0.0);
    let good = ctl.step(0.0, x);
    assert_eq!(ctl.fault(), None);
    let last = *ctl.last();
    for (t, x, fault) in [
        (f64::NAN, x, Fault::Time),
        (f64::INFINITY, x, Fault::Time),
        (0.0, [x[0], f32::NAN, x[2], x[3]], Fault::State),
        (0.0, [x[0], x[1], x[2], f32::NEG_INFINITY], Fault::State),
    ] {
        assert_eq!(ctl.try_step(t, x), Err(fault));
        assert_eq!(ctl.step(t, x), [0.0, 0.0]);
        assert_eq!(ctl.fault(), Some(fault));
        assert_eq!(*ctl.last(), last, "a failed tick records nothing");
        ctl.clear_fault();
    }
    // Valid input again: the same torque as before (the law's state was not touched).
    assert_eq!(ctl.step(0.0, x), good);
    assert_eq!(ctl.fault(), None);
}

#[test]
fn the_first_fault_stays_latched_until_cleared() {
    let mut ctl = Controller::new(PAPER_S2).unwrap();
    let x = on_reference(&ctl, 0.0);
    ctl.step(f64::NAN, x);
    ctl.step(0.0, [f32::NAN; 4]);
    let tau = ctl.step(0.001, on_reference(&ctl, 0.001));
    assert!(tau.iter().all(|v| v.is_finite() && *v != 0.0));
    assert_eq!(ctl.fault(), Some(Fault::Time));
    ctl.clear_fault();
    assert_eq!(ctl.fault(), None);
}

#[test]
fn overflow_in_the_law_gives_an_output_fault_and_resets_the_law() {
    let mut ctl = Controller::new(PAPER_S2).unwrap();
    let x = on_reference(&ctl, 0.0);
    let huge = [x[0] + 3e38, x[1], x[2], x[3]];
    assert_eq!(ctl.step(0.0, huge), [0.0, 0.0]);
    assert_eq!(ctl.fault(), Some(Fault::Output));
    // The held v was dropped: a fresh controller gives the same torque at the next tick.
    let mut fresh = Controller::new(PAPER_S2).unwrap();
    let x1 = on_reference(&ctl, 0.001);
    let x1 = [x1[0] - 0.01, x1[1], x1[2], x1[3]];
    assert_eq!(ctl.step(0.001, x1), fresh.step(0.001, x1));
}

#[test]
fn bad_params_fail_at_construction_or_as_a_gains_fault() {
    let bad_ts = Params {
        sample_period: 0.0,
        ..PAPER_S2
    };
    assert_eq!(
        Controller::new(bad_ts).err(),
        Some(ParamsError::Law(LawError::SamplePeriod(0.0)))
    );
    // A circle out of reach: the inverse kinematics' acos is NaN.
    let mut reference = PAPER_S2.reference;
    reference[2] = 1.0;
    let mut ctl = Controller::new(Params {
        reference,
        ..PAPER_S2
    })
    .unwrap();
    assert_eq!(ctl.reference_at(0.0), None);
    assert_eq!(ctl.step(0.0, [0.5, 1.0, 0.0, 0.0]), [0.0, 0.0]);
    assert_eq!(ctl.fault(), Some(Fault::Gains));
}

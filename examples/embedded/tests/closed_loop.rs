//! `Controller::step` in closed loop with tvsmc-runtime's simulated arm (f64, RK4 at 0.1 ms,
//! the torque held over each 1 ms control period), starting behind the reference by the paper's
//! Δθ = (−0.05, +0.1) rad: the end point converges onto the circle.

use tvsmc_core::arm::{forward_kinematics, ArmParams};
use tvsmc_embedded_example::{Controller, Params, PAPER_S2};
use tvsmc_runtime::plant::arm::Arm;
use tvsmc_runtime::plant::rk4::Rk4;
use tvsmc_runtime::plant::Plant;

/// End-point errors (mm) at every tick of `ticks` 1 ms ticks, and the peak |τ| (N·m).
fn run(params: Params, plant: ArmParams, ticks: usize) -> (Vec<f64>, f64) {
    let mut arm = Arm::new(plant, 1e-3);
    let mut rk4 = Rk4::new(2);
    let mut ctl = Controller::new(params).expect("valid");
    let x0 = ctl.reference_at(0.0).expect("finite").map(f64::from);
    let mut x = [x0[0] - 0.05, x0[1] + 0.1, x0[2], x0[3]];
    let l = plant.l;
    let (mut errors, mut peak) = (Vec::with_capacity(ticks), 0.0f64);
    for k in 0..ticks {
        let t = k as f64 * 1e-3;
        let tau = ctl.step(t, x.map(|v| v as f32));
        assert_eq!(ctl.fault(), None, "t = {t}");
        let xs = ctl.last().x_ref.map(f64::from);
        let (p, p_ref) = (
            forward_kinematics(l, [x[0], x[1]]),
            forward_kinematics(l, [xs[0], xs[1]]),
        );
        errors.push(1e3 * ((p[0] - p_ref[0]).powi(2) + (p[1] - p_ref[1]).powi(2)).sqrt());
        let tau = tau.map(f64::from);
        peak = peak.max(tau[0].abs()).max(tau[1].abs());
        arm.begin_tick(&x);
        for i in 0..10 {
            rk4.step(&mut arm, &mut x, t + i as f64 * 1e-4, 1e-4, |_, u| {
                u.copy_from_slice(&tau)
            });
        }
    }
    (errors, peak)
}

fn max_after(errors: &[f64], from: usize) -> f64 {
    errors[from..].iter().fold(0.0, |m, e| m.max(*e))
}

/// The design model as the plant (no friction), τ = u* + Δu: a second (1000 ticks) brings the
/// end point from 6 mm off to within the paper's 0.01 mm.
#[test]
fn tracks_the_nominal_arm() {
    let plant = ArmParams {
        friction: [0.0, 0.0],
        ..ArmParams::paper()
    };
    let (errors, peak) = run(PAPER_S2, plant, 1000);
    assert!(errors[0] > 5.0, "starts {} mm off", errors[0]);
    let tail = max_after(&errors, 900);
    eprintln!(
        "nominal: start {:.2} mm, max over 0.9–1 s {tail:.2e} mm, peak τ {peak:.2} N·m",
        errors[0]
    );
    assert!(tail < 0.01, "{tail} mm after 0.9 s");
    assert!(
        peak < 20.0,
        "peak τ {peak} N·m beyond the paper's 20 N·m limit"
    );
}

/// Scenario s2's plant (Karnopp stick–slip Coulomb friction (2, 0.25) N·m) with s2's friction
/// feed-forward: converged to the paper's bound (0.01 mm) within 2 s and stays there.
#[test]
fn tracks_the_arm_with_friction() {
    let params = Params {
        friction_feedforward: [2.0, 0.25],
        ..PAPER_S2
    };
    let (errors, peak) = run(params, ArmParams::paper(), 3000);
    let tail = max_after(&errors, 2000);
    eprintln!(
        "friction: start {:.2} mm, max over 2–3 s {tail:.2e} mm, peak τ {peak:.2} N·m",
        errors[0]
    );
    assert!(tail < 0.01, "{tail} mm after 2 s");
    assert!(peak < 20.0, "peak τ {peak} N·m");
    // Without the feed-forward the friction is an unmodelled disturbance of 2 N·m: tracking
    // is much worse, so the feed-forward is really applied.
    let (without, _) = run(PAPER_S2, ArmParams::paper(), 3000);
    assert!(max_after(&without, 2000) > 10.0 * tail.max(1e-4));
}

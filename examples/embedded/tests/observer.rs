//! `Controller::step_positions`: the super-twisting law on the extended-state observer, fed the
//! angles of a 4096-count encoder alone, in closed loop with tvsmc-runtime's simulated arm
//! (scenario s2's plant: Karnopp friction (2, 0.25) N·m, with its feed-forward, plus a step input
//! disturbance the model does not know), against the discrete law fed the same angles and
//! their backward difference, as a firmware without an observer would.

use tvsmc_core::arm::{forward_kinematics, ArmParams};
use tvsmc_embedded_example::{Controller, Fault, Params, OBSERVED_ST, PAPER_S2};
use tvsmc_runtime::measurement::quantize;
use tvsmc_runtime::plant::arm::Arm;
use tvsmc_runtime::plant::rk4::Rk4;
use tvsmc_runtime::plant::Plant;

const COUNTS: u64 = 4096;
const TC: f64 = 1e-3;
/// The paper's torque limit, N·m.
const LIMIT: f64 = 20.0;

/// (max end-point error over 2–3 s (mm), τ's total variation over 2–3 s per second (N·m/s)).
fn run(params: Params, observe: bool) -> (f64, f64) {
    run_with(params, observe, None).0
}

/// [`run`], with joint 1's angle read `glitch` rad off at tick 1500 if given; also the number
/// of ticks from the glitch on with |τ_i| above the paper's 20 N·m limit.
fn run_with(params: Params, observe: bool, glitch: Option<f64>) -> ((f64, f64), usize) {
    let plant = ArmParams::paper();
    let mut arm = Arm::new(plant, TC);
    let mut rk4 = Rk4::new(2);
    let mut ctl = Controller::new(params).expect("valid");
    let x0 = ctl.reference_at(0.0).expect("finite").map(f64::from);
    let mut x = [x0[0] - 0.05, x0[1] + 0.1, x0[2], x0[3]];
    let measure = |x: &[f64; 4]| [0, 1].map(|i| quantize(x[i], COUNTS));
    let mut q_prev = measure(&x);
    let (mut err, mut tv, mut tau_prev, mut over) = (0.0f64, 0.0f64, [0.0f64; 2], 0usize);
    for k in 0..3000 {
        let t = k as f64 * TC;
        let mut q = measure(&x);
        if k == 1500 {
            q[0] += glitch.unwrap_or(0.0);
        }
        let tau = if observe {
            ctl.step_positions(t, q.map(|v| v as f32))
        } else {
            let qd = [0, 1].map(|i| (q[i] - q_prev[i]) / TC);
            ctl.step(t, [q[0], q[1], qd[0], qd[1]].map(|v| v as f32))
        };
        q_prev = q;
        assert_eq!(ctl.fault(), None, "t = {t}");
        let tau = tau.map(f64::from);
        if k >= 1500 && tau.iter().any(|v| v.abs() > LIMIT) {
            over += 1;
        }
        if k >= 2000 {
            let xs = ctl.last().x_ref.map(f64::from);
            let (p, p_ref) = (
                forward_kinematics(plant.l, [x[0], x[1]]),
                forward_kinematics(plant.l, [xs[0], xs[1]]),
            );
            err = err.max(1e3 * ((p[0] - p_ref[0]).powi(2) + (p[1] - p_ref[1]).powi(2)).sqrt());
            tv += (tau[0] - tau_prev[0]).abs() + (tau[1] - tau_prev[1]).abs();
        }
        tau_prev = tau;
        // A step of (1, 0.5) N·m from 1 s, unknown to the controller.
        let d = if t >= 1.0 { [1.0, 0.5] } else { [0.0, 0.0] };
        arm.begin_tick(&x);
        for i in 0..10 {
            rk4.step(&mut arm, &mut x, t + i as f64 * 1e-4, 1e-4, |_, u| {
                u[0] = tau[0] + d[0];
                u[1] = tau[1] + d[1];
            });
        }
    }
    ((err, tv), over)
}

#[test]
fn positions_alone_track_more_smoothly_than_differentiated_angles() {
    let ff = [2.0, 0.25];
    let observed = Params {
        friction_feedforward: ff,
        ..OBSERVED_ST
    };
    let differentiated = Params {
        friction_feedforward: ff,
        ..PAPER_S2
    };
    let (err_o, tv_o) = run(observed, true);
    let (err_d, tv_d) = run(differentiated, false);
    eprintln!(
        "observer + super-twisting: {err_o:.3} mm, {tv_o:.1} N·m/s; \
         backward difference + discrete: {err_d:.3} mm, {tv_d:.1} N·m/s"
    );
    assert!(err_o < 1.0, "{err_o} mm");
    assert!(err_o < err_d, "{err_o} vs {err_d} mm");
    assert!(5.0 * tv_o < tv_d, "{tv_o} vs {tv_d} N·m/s");
}

#[test]
fn positions_need_an_observer_and_bad_ones_fault() {
    let mut ctl = Controller::new(PAPER_S2).unwrap();
    assert_eq!(ctl.step_positions(0.0, [0.1, 0.2]), [0.0, 0.0]);
    assert_eq!(ctl.fault(), Some(Fault::NoObserver));
    let mut ctl = Controller::new(OBSERVED_ST).unwrap();
    assert_eq!(ctl.step_positions(0.0, [f32::NAN, 0.2]), [0.0, 0.0]);
    assert_eq!(ctl.fault(), Some(Fault::State));
    ctl.reset();
    let q = ctl.reference_at(0.0).unwrap();
    let tau = ctl.step_positions(0.0, [q[0], q[1]]);
    assert_eq!(ctl.fault(), None);
    // On the reference, at rest relative to it: τ = u*.
    assert_eq!(tau, ctl.last().us);
    // A bandwidth too high for the period is refused.
    let mut bad = OBSERVED_ST;
    bad.observer.as_mut().unwrap().bandwidth = [600.0, 50.0];
    assert!(Controller::new(bad).is_err());
}

/// One angle read 0.1 rad off (an encoder glitch) at 1.5 s: the closed loop through the observer
/// neither diverges nor stays off (back within 1 mm from 2 s on), and the glitch's torque
/// passes the paper's 20 N·m limit on one tick at most.
#[test]
fn an_encoder_glitch_passes() {
    let params = Params {
        friction_feedforward: [2.0, 0.25],
        ..OBSERVED_ST
    };
    let ((clean, _), over_clean) = run_with(params, true, None);
    let ((err, _), over) = run_with(params, true, Some(0.1));
    eprintln!(
        "glitch: {err:.3} mm over 2–3 s (clean {clean:.3}), {over} ticks above {LIMIT} N·m \
         (clean {over_clean})"
    );
    assert_eq!(over_clean, 0);
    assert!(err < 1.0, "{err} mm");
    assert!(over <= 1, "{over} ticks");
}

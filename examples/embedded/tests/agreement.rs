//! `Controller::step` (the generated f32 gains and the discrete law on f32) against the same
//! tick computed in f64 by independent code: the numeric path of tvsmc-core
//! (`numeric::gains_at`, dual numbers over jets, no generated code) and the discrete law of
//! tvsmc-controller on f64, fed the same f32 state at every 1 ms tick of one lap of the circle.

use tvsmc_controller::{DiscreteChannel, DiscreteSmc, GainsView, Law, Output, Square};
use tvsmc_core::arm::ArmParams;
use tvsmc_core::numeric::{self, GainsAt};
use tvsmc_core::placement::Design;
use tvsmc_core::reference::Circle;
use tvsmc_embedded_example::{Controller, PAPER_S2};

type Dsmc64 = DiscreteSmc<[DiscreteChannel<f64>; 2], Square<f64, 2>>;

/// The f64 tick: gains at t on the numeric path, the f64 law, τ = u* + Δu.
struct Reference64 {
    plant: tvsmc_core::arm::ArmModel<f64>,
    circle: Circle<f64>,
    design: Design<f64>,
    structure: numeric::Structure,
    law: Dsmc64,
}

impl Reference64 {
    fn new() -> Self {
        let plant = ArmParams::paper().model::<f64>();
        let circle = Circle::paper();
        let structure = numeric::analyze(&plant, &circle, 0.0).expect("controllable");
        let p = PAPER_S2;
        let law = Dsmc64::new(&[[100.0, 20.0]; 2], &p.xi0, &p.eta, p.sample_period).expect("valid");
        Reference64 {
            plant,
            circle,
            design: Design::default_for(2),
            structure,
            law,
        }
    }

    fn gains(&self, t: f64) -> GainsAt {
        numeric::gains_at(&self.plant, &self.circle, &self.design, &self.structure, t)
            .expect("finite gains along the circle")
    }

    fn tau(&mut self, t: f64, g: &GainsAt, x: &[f64; 4]) -> [f64; 2] {
        let (tv, dv, lv) = (g.t_mat.values(), g.d.values(), g.lambda.values());
        let view = GainsView::new(4, 2, &tv, &dv, &lv);
        let dx: Vec<f64> = (0..4).map(|i| x[i] - g.xs[i]).collect();
        let (mut du, mut v, mut sigma) = ([0.0; 2], [0.0; 2], [0.0; 2]);
        let out = Output {
            du: &mut du,
            v: &mut v,
            sigma: &mut sigma,
        };
        self.law.control(t, &view, &dx, out);
        [g.us[0] + du[0], g.us[1] + du[1]]
    }
}

fn inf_norm(v: &[f64]) -> f64 {
    v.iter().fold(0.0f64, |m, x| m.max(x.abs()))
}

/// The worst figures over one lap (10 s at 1 ms ticks).
#[derive(Debug, Default)]
struct Worst {
    /// max |x*32 − x*64|∞ (rad, rad/s).
    x_ref: f64,
    /// max ‖τ32 − τ64‖∞ / ‖τ64‖∞, the f64 law acting on the f32 controller's Δx.
    tau: f64,
    /// The same with the f64 law acting on its own Δx = x − x*64 (the end-to-end error, which
    /// the discrete law's gain, ~2/Ts² on σ, makes large where τ is small: x* in f32 is off by
    /// ~1e-7 rad, against u* of ~0.01 N·m on this slow circle).
    tau_end_to_end: f64,
    /// max ‖τ32 − τ64‖∞ end to end, N·m.
    tau_abs_end_to_end: f64,
}

/// [`Worst`] along one lap, the state off the reference by a smooth pattern of amplitude
/// `offset` (rad, rad/s) that changes sign along the lap (so v and Δu switch sign too).
fn worst(offset: f64) -> Worst {
    let mut ctl = Controller::new(PAPER_S2).expect("valid");
    let (mut same_dx, mut own_dx) = (Reference64::new(), Reference64::new());
    let mut w = Worst::default();
    for k in 0..10_000 {
        let t = k as f64 * 1e-3;
        let g = same_dx.gains(t);
        let pattern = [
            (1.3 * t).sin(),
            (0.7 * t + 1.0).cos(),
            (2.1 * t + 0.5).sin(),
            (1.7 * t).cos(),
        ];
        let x32: [f32; 4] = std::array::from_fn(|i| (g.xs[i] + offset * pattern[i]) as f32);
        let x64 = x32.map(f64::from);
        let tau32 = ctl.step(t, x32).map(f64::from);
        assert_eq!(ctl.fault(), None, "t = {t}");
        let xs32 = ctl.last().x_ref.map(f64::from);
        let xs_err: Vec<f64> = (0..4).map(|i| xs32[i] - g.xs[i]).collect();
        w.x_ref = w.x_ref.max(inf_norm(&xs_err));
        // x − x*32 exactly, as the f32 controller forms it (to its last rounding).
        let at_own_reference = GainsAt {
            xs: xs32.to_vec(),
            ..g.clone()
        };
        let tau64 = same_dx.tau(t, &at_own_reference, &x64);
        let rel = |tau64: [f64; 2]| {
            inf_norm(&[tau32[0] - tau64[0], tau32[1] - tau64[1]]) / inf_norm(&tau64)
        };
        w.tau = w.tau.max(rel(tau64));
        let own = own_dx.tau(t, &g, &x64);
        w.tau_end_to_end = w.tau_end_to_end.max(rel(own));
        w.tau_abs_end_to_end = w
            .tau_abs_end_to_end
            .max(inf_norm(&[tau32[0] - own[0], tau32[1] - own[1]]));
    }
    w
}

#[test]
fn step_agrees_with_the_f64_numeric_path_along_the_circle() {
    for offset in [0.0, 0.001, 0.01, 0.1] {
        let w = worst(offset);
        eprintln!("offset {offset}: {w:?}");
        // x* in f32: a few ulps of θ* (|θ*| < 2 rad, ulp 1.2e-7 rad).
        assert!(w.x_ref <= 2e-6, "offset {offset}: x* error {:e}", w.x_ref);
        // The gains, u* and the law in f32 against f64 on the same Δx.
        assert!(
            w.tau <= 1e-4,
            "offset {offset}: τ relative error {:e}",
            w.tau
        );
        // End to end, the x* error through the law's gain: small against the N·m the law
        // applies (s2's peak τ is 12.8 N·m), though not against u* of this slow circle.
        assert!(
            w.tau_abs_end_to_end <= 3e-4,
            "offset {offset}: τ error {:e} N·m",
            w.tau_abs_end_to_end
        );
    }
}

/// Ten thousand laps later (28 h) the reference is the same: the time is reduced modulo the
/// period in f64 before it is rounded to f32 (f32 of t itself would be off by up to 8 ms there).
#[test]
fn long_uptime_keeps_the_reference() {
    let ctl = Controller::new(PAPER_S2).expect("valid");
    for t0 in [0.0, 1.234, 7.5] {
        let now = ctl.reference_at(t0).unwrap();
        let later = ctl.reference_at(t0 + 1e4 * 10.0).unwrap();
        for i in 0..4 {
            let scale = inf_norm(&now.map(f64::from)[..2]).max(1.0);
            assert!(
                f64::from((now[i] - later[i]).abs()) <= 1e-6 * scale,
                "t0 = {t0}: x*_{i} {} vs {}",
                now[i],
                later[i]
            );
        }
    }
}

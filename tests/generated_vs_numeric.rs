//! The generated path against the numeric path, entry by entry, for both emitted plants:
//! along the reference and at random off-trajectory jets; and identity (26) on the generated
//! path alone.

use tvsmc::generated::{arm, arm3};
use tvsmc_core::arm::ArmParams;
use tvsmc_core::jet::Jet;
use tvsmc_core::layout::{self, ARM_JET_LEN};
use tvsmc_core::linalg::Mat;
use tvsmc_core::narm::NLinkArm;
use tvsmc_core::numeric::{analyze, gains_at, gains_from_jets, GainsAt};
use tvsmc_core::placement::{residual, Design};
use tvsmc_core::reference::Circle;

const L: usize = ARM_JET_LEN;

/// Relative difference, absolute for entries near 0.
fn close(what: &str, t: f64, gen: &[f64], num: &[f64]) {
    assert_eq!(gen.len(), num.len(), "{what}");
    for (k, (&g, &n)) in gen.iter().zip(num).enumerate() {
        let err = (g - n).abs() / n.abs().max(1.0);
        assert!(
            err <= 1e-10,
            "{what}[{k}] at t = {t}: generated {g}, numeric {n}"
        );
    }
}

/// Every output of a generated `Gains` struct (of either plant) against the numeric path.
macro_rules! compare {
    ($t:expr, $g:expr, $n:expr) => {{
        let (t, g, n): (f64, _, &GainsAt) = ($t, $g, $n);
        close("xs", t, &g.xs, &n.xs);
        close("us", t, &g.us, &n.us);
        close("A", t, &g.a, &n.a.values());
        close("B", t, &g.b, &n.b.values());
        close("T", t, &g.t, &n.t_mat.values());
        close("D", t, &g.d, &n.d.values());
        close("Λ", t, &g.lambda, &n.lambda.values());
    }};
}

/// Deterministic pseudo-random numbers in [−1, 1) (xorshift).
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// `arm::gains` against the numeric path at `count` times `dt` apart.
fn check_arm_along(
    params: ArmParams,
    circle: Circle<f64>,
    design: Design<f64>,
    count: usize,
    dt: f64,
) {
    let plant = params.model::<f64>();
    let s = analyze(&plant, &circle, 0.0).unwrap();
    let (rv, mv) = (layout::circle(&circle), layout::arm_model(&params));
    let dv: [f64; 6] = layout::design(&design).try_into().unwrap();
    for k in 0..count {
        let t = k as f64 * dt;
        let g = arm::gains(&[t], &rv, &mv, &dv);
        let n = gains_at(&plant, &circle, &design, &s, t).unwrap();
        compare!(t, &g, &n);
    }
}

#[test]
fn arm_along_the_circle() {
    check_arm_along(
        ArmParams::paper(),
        Circle::paper(),
        Design::default_for(2),
        250,
        0.04,
    );
}

#[test]
fn arm_with_other_parameters_along_the_circle() {
    // Rigid-body model, another circle and design: the inputs are inputs, not baked constants.
    let params = ArmParams {
        rigid_body: true,
        m: [3.0, 2.0],
        ..ArmParams::paper()
    };
    let circle = Circle {
        center: [0.25, 0.1],
        radius: 0.05,
        period: 4.0,
        links: [0.2, 0.2],
    };
    let design = Design {
        lambda: vec![2.0, -0.5],
        alpha: vec![vec![36.0, 12.0], vec![64.0, 16.0]],
    };
    check_arm_along(params, circle, design, 200, 0.021);
}

fn random_jets(rng: &mut Rng, dof: usize) -> (Vec<f64>, Vec<Jet<f64, L>>) {
    let mut flat = vec![0.0; dof * L];
    for i in 0..dof {
        for k in 0..L {
            // angles in (−π, π) away from θ2 = 0, rates and higher derivatives of order 1
            flat[i * L + k] = if k == 0 {
                0.3 + 1.2 * rng.next()
            } else {
                2.0 * rng.next()
            };
        }
    }
    let jets = (0..dof)
        .map(|i| Jet::from_derivatives(&flat[i * L..(i + 1) * L]))
        .collect();
    (flat, jets)
}

#[test]
fn arm_at_random_off_trajectory_jets() {
    let params = ArmParams::paper();
    let design = Design::default_for(2);
    let plant = params.model::<f64>();
    let s = analyze(&plant, &Circle::paper(), 0.0).unwrap();
    let (mv, dv) = (layout::arm_model(&params), layout::design(&design));
    let mut rng = Rng(0x9e37_79b9_7f4a_7c15);
    for k in 0..300 {
        let (flat, q) = random_jets(&mut rng, 2);
        let g = arm::gains_from_jets(
            flat.as_slice().try_into().unwrap(),
            &mv,
            dv.as_slice().try_into().unwrap(),
        );
        let n = gains_from_jets(&plant, &q, &design, &s, k as f64);
        compare!(k as f64, &g, &n);
    }
}

#[test]
fn three_link_arm_along_its_reference_and_off_it() {
    let arm = NLinkArm::uniform(3);
    let reference = layout::nlink_default_reference(3);
    let design = Design::default_for(3);
    let s = analyze(&arm, &reference, 0.0).unwrap();
    assert_eq!(s.mu, vec![2, 2, 2]);
    let (rv, mv, dv) = (
        layout::nlink_reference(&reference),
        layout::nlink_model(&arm),
        layout::design(&design),
    );
    for k in 0..200 {
        let t = k as f64 * 0.05;
        let g = arm3::gains(
            &[t],
            rv.as_slice().try_into().unwrap(),
            mv.as_slice().try_into().unwrap(),
            dv.as_slice().try_into().unwrap(),
        );
        let n = gains_at(&arm, &reference, &design, &s, t).unwrap();
        compare!(t, &g, &n);
    }
    let mut rng = Rng(12345);
    for k in 0..200 {
        let (flat, q) = random_jets(&mut rng, 3);
        let g = arm3::gains_from_jets(
            flat.as_slice().try_into().unwrap(),
            mv.as_slice().try_into().unwrap(),
            dv.as_slice().try_into().unwrap(),
        );
        let n = gains_from_jets(&arm, &q, &design, &s, k as f64);
        compare!(k as f64, &g, &n);
    }
}

#[test]
fn identity_26_on_the_generated_path() {
    let params = ArmParams::paper();
    let circle = Circle::paper();
    let design = Design::default_for(2);
    let (mv, dv) = (layout::arm_model(&params), layout::design(&design));
    let dv: [f64; 6] = dv.as_slice().try_into().unwrap();
    let mut worst = 0.0f64;
    for k in 0..200 {
        let t = k as f64 * 0.05;
        let q = tvsmc_core::reference::JointReference::joints(&circle, Jet::<f64, L>::variable(t));
        let flat: [f64; 2 * L] = layout::joint_jets(&q).try_into().unwrap();
        let g = arm::gains_from_jets(&flat, &mv, &dv);
        let r = arm::t_rate_from_jets(&flat, &mv, &dv);
        let mat = |r: usize, c: usize, v: &[f64]| Mat::from_fn(r, c, |i, j| v[i * c + j]);
        worst = worst.max(residual(
            &mat(4, 4, &g.a),
            &mat(4, 2, &g.b),
            &mat(4, 4, &g.t),
            &mat(4, 4, &r.t_dot),
            &mat(2, 4, &g.d),
            &mat(2, 2, &g.lambda),
            &[2, 2],
            &design.alpha,
        ));
    }
    assert!(
        worst <= 1e-9,
        "identity (26) on the generated path: {worst:e}"
    );
}

/// The traced full map equals the numeric gains + the runtime's continuous law.
#[test]
fn control_map_matches_numeric_gains_and_runtime_law() {
    use tvsmc_runtime::gains::GainSource;
    use tvsmc_runtime::law::Law;
    let params = ArmParams::paper();
    let circle = Circle::paper();
    let design = Design::default_for(2);
    let source =
        tvsmc_runtime::numeric_source::NumericSource::new(&params, &circle, &design).unwrap();
    let sliding = tvsmc::cli::bench::SLIDING;
    let mut law = tvsmc_runtime::law::ContinuousSmc::from_slices(
        &[[100.0, 20.0]; 2],
        &[10.0; 2],
        &[0.5; 2],
        &[5.0; 2],
        &[0.0; 2],
    );
    let mut out = law.output();
    let (rv, mv, dv) = (
        layout::circle(&circle),
        layout::arm_model(&params),
        layout::design(&design),
    );
    let dv: [f64; 6] = dv.as_slice().try_into().unwrap();
    let mut rng = Rng(77);
    for k in 0..300 {
        let t = k as f64 * 0.033;
        let g = source.gains(t).unwrap();
        let (xs, us) = (g.xs(), g.us());
        let x: [f64; 4] = std::array::from_fn(|i| xs[i] + 0.05 * rng.next());
        let dx: [f64; 4] = std::array::from_fn(|i| x[i] - xs[i]);
        law.control(t, &g, &dx, &mut out);
        let c = arm::control(&[t], &rv, &mv, &dv, &x, &sliding);
        let tau = [us[0] + out.du[0], us[1] + out.du[1]];
        close("tau", t, &c.tau, &tau);
        close("sigma", t, &c.sigma, &out.sigma);
    }
}

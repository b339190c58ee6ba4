//! What single precision costs: the paper's arm's generated controller map in f32
//! (`generated/arm_f32.rs`, the same trace as `arm.rs` emitted with `Precision::F32`) against
//! the f64 one, along the paper's circle and at perturbed states. The error of a map is
//! ‖τ₃₂ − τ₆₄‖∞ / ‖τ₆₄‖∞ per point (σ likewise), the largest over the points, both maps fed the
//! same (f32-representable) inputs; `cargo test --test generated_f32 -- --nocapture` prints the
//! figures. σ = S T (x − x*) loses digits near the reference, and all of them to x*: computed in
//! f32 (the inverse kinematics of the circle), x* is off by ~1e-7 rad, which x − x* cannot
//! recover. Run with the f32 map's x*, the f64 map gives σ within 5.2e-7 of the f32 one: the
//! trace itself loses nothing to cancellation (a test).

use tvsmc::cli::bench::SLIDING;
use tvsmc::generated::{arm, arm_f32};
use tvsmc_core::arm::ArmParams;
use tvsmc_core::layout;
use tvsmc_core::placement::Design;
use tvsmc_core::reference::Circle;
use tvsmc_core::sample::Rng;

fn f32s<const N: usize>(v: &[f64]) -> [f32; N] {
    std::array::from_fn(|i| v[i] as f32)
}

/// `v` rounded to f32 and back: the f64 map then sees exactly the f32 map's inputs.
fn rounded<const N: usize>(v: &[f64]) -> [f64; N] {
    std::array::from_fn(|i| v[i] as f32 as f64)
}

fn rel(a: &[f32], b: &[f64]) -> f64 {
    let scale = b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let err = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (&x, &y)| m.max((x as f64 - y).abs()));
    err / scale
}

/// The largest relative errors of τ and σ at 400 times along the circle, the state off the
/// reference by up to `offset` (rad, rad/s), and how many points were left out because a σ_i
/// is within 1e-4 of 0 (there sgn σ_i may differ between the precisions: the law switches).
struct Worst {
    tau: f64,
    sigma: f64,
    /// σ of the f32 map against the f64 map run with the f32 map's x* (x shifted by
    /// x*₃₂ − x*₆₄): what is left when the reference's rounding is taken out.
    sigma_same_reference: f64,
    skipped: usize,
}

fn worst(offset: f64) -> Worst {
    let (rv, mv) = (
        rounded::<6>(&layout::circle(&Circle::paper())),
        rounded::<4>(&layout::arm_model(&ArmParams::paper())),
    );
    let dv: [f64; 6] = rounded(&layout::design(&Design::default_for(2)));
    let sliding: [f64; 6] = rounded(&SLIDING);
    let mut rng = Rng(0xf32);
    let (mut tau, mut sigma, mut skipped) = (0.0f64, 0.0f64, 0);
    let mut sigma_same_reference = 0.0f64;
    for k in 0..400 {
        let t = (k as f64 * 0.025) as f32 as f64;
        let xs = arm::gains(&[t], &rv, &mv, &dv).xs;
        let x: [f64; 4] = rounded(&std::array::from_fn::<f64, 4, _>(|i| {
            xs[i] + offset * rng.next()
        }));
        let c64 = arm::control(&[t], &rv, &mv, &dv, &x, &sliding);
        if c64.sigma.iter().any(|s| s.abs() < 1e-4) {
            skipped += 1;
            continue;
        }
        let c32 = arm_f32::control(
            &[t as f32],
            &f32s(&rv),
            &f32s(&mv),
            &f32s(&dv),
            &f32s(&x),
            &f32s(&sliding),
        );
        tau = tau.max(rel(&c32.tau, &c64.tau));
        sigma = sigma.max(rel(&c32.sigma, &c64.sigma));
        let xs32 = arm_f32::gains(&[t as f32], &f32s(&rv), &f32s(&mv), &f32s(&dv)).xs;
        let shifted: [f64; 4] = std::array::from_fn(|i| x[i] - (f64::from(xs32[i]) - xs[i]));
        let c64r = arm::control(&[t], &rv, &mv, &dv, &shifted, &sliding);
        sigma_same_reference = sigma_same_reference.max(rel(&c32.sigma, &c64r.sigma));
    }
    Worst {
        tau,
        sigma,
        sigma_same_reference,
        skipped,
    }
}

#[test]
fn single_precision_errors_of_the_arm() {
    for offset in [0.001, 0.01, 0.1] {
        let Worst {
            tau,
            sigma,
            sigma_same_reference,
            skipped,
        } = worst(offset);
        eprintln!(
            "offset {offset}: τ relative error {tau:.2e}, σ relative error {sigma:.2e}, σ against \
             f64 on the f32 reference {sigma_same_reference:.2e} ({skipped} of 400 points with \
             |σ_i| < 1e-4 left out)"
        );
        // Issue 13's goal for the paper's arm: τ to 1e-5 relative.
        assert!(tau <= 1e-5, "offset {offset}: τ relative error {tau:e}");
        assert!(sigma.is_finite() && skipped < 100);
        // With the f32 reference's rounding taken out, σ is as good as f32 arithmetic: the
        // trace loses no digits of its own to cancellation (measured ≤ 5.2e-7).
        assert!(
            sigma_same_reference <= 1e-5,
            "offset {offset}: σ on the same reference {sigma_same_reference:e}"
        );
    }
}

/// Issue 13's closed-loop goal: the paper's s2 scenario (pole placement + discrete sliding mode)
/// with the whole controller in f32 — `generated/arm_f32.rs` for the gains, the law of
/// `tvsmc-controller` on f32 — tracks within 10 % of the f64 run's RMS error (the simulated arm
/// stays f64). `tvsmc simulate --config configs/s2-pp-dsmc.toml --precision f32` is the same run.
#[test]
fn the_s2_scenario_in_single_precision_tracks_like_f64() {
    use tvsmc::cli::run::simulate_in;
    use tvsmc::cli::PathKind;
    use tvsmc_runtime::law::Precision;
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/configs/s2-pp-dsmc.toml"
    ))
    .unwrap();
    let config = tvsmc_runtime::config::Config::parse_and_validate(&text).unwrap();
    let run = |p| simulate_in(&config, PathKind::Generated, p).unwrap();
    let (r64, r32) = (run(Precision::F64), run(Precision::F32));
    let (e64, e32) = (r64.metrics.rms_err_mm, r32.metrics.rms_err_mm);
    eprintln!("s2 RMS error: f64 {e64:.4e} mm, f32 {e32:.4e} mm");
    assert!(e64.is_finite() && e64 > 0.0);
    assert!(
        (e32 - e64).abs() <= 0.1 * e64,
        "f32 RMS error {e32:e} mm against f64 {e64:e} mm"
    );
    // The f32 run is a different computation, not the f64 one relabelled.
    assert_ne!(r32.run.record, r64.run.record);
}

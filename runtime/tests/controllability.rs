//! Loss of controllability as an error, not a silent blow-up: STEP 1 on linear time-varying
//! pairs (A(t), B(t)) that the arm cannot produce (for the arm, R(t) is invertible whenever M(θ)
//! is, and the config validation refuses a mass matrix that is not positive definite), and the
//! gain sources' checks at their boundary.

use tvsmc_core::controllability::{step1, ControllabilityError};
use tvsmc_core::jet::Jet;
use tvsmc_core::linalg::Mat;
use tvsmc_runtime::config::Config;
use tvsmc_runtime::gains::{GainError, GainSource};
use tvsmc_runtime::numeric_source::NumericSource;

type J = Jet<f64, 6>;

/// ẋ = A x + b(t) u with A = 0, n = 3, and b(t) = (1, t, c·t²/2) around t0.
fn pair(t0: f64, c: f64) -> (Mat<J>, Mat<J>) {
    let t = J::variable(t0);
    let a = Mat::from_fn(3, 3, |_, _| J::constant(0.0));
    let b = Mat::from_columns(3, &[vec![J::constant(1.0), t, t * t * (0.5 * c)]]);
    (a, b)
}

#[test]
fn rank_deficient_ltv_pair_is_an_error() {
    // b⁰ = (1, t, 0), b¹ = −ḃ = (0, −1, 0), b² = 0: rank U_c = 2 < 3 at every t.
    let (a, b) = pair(0.7, 0.0);
    let e = step1(&a, &b).unwrap_err();
    assert_eq!(
        e,
        ControllabilityError::RankDeficient {
            rank: 2,
            n: 3,
            mu: vec![2]
        }
    );
    assert!(
        e.to_string()
            .contains("not controllable: rank U_c = 2 < n = 3"),
        "{e}"
    );
}

#[test]
fn the_same_pair_with_a_quadratic_third_entry_is_controllable() {
    // b² = (0, 0, c) ≠ 0: μ = (3), at any time.
    for t0 in [0.0, 0.7, -3.0] {
        let (a, b) = pair(t0, 1.0);
        let idx = step1(&a, &b).unwrap();
        assert_eq!(idx.mu, vec![3]);
        assert!(idx.margin > 0.1 && idx.margin <= 1.0, "{idx:?}");
    }
}

#[test]
fn gain_sources_refuse_non_finite_time_at_the_boundary() {
    let c = Config::default();
    let s = NumericSource::new(&c.model_params(), &c.circle(), &c.design()).unwrap();
    for t in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        assert!(
            matches!(s.gains(t), Err(GainError::NonFinite(_))),
            "t = {t}"
        );
    }
    assert!(s.gains(1.0).is_ok());
}

#[test]
fn a_model_that_validation_refuses_would_be_singular_along_the_trajectory() {
    // Why validation refuses J1·J2 ≤ h²: along the paper's circle cos θ2 ranges over
    // (−0.37, 0.84), and det M = J1 J2 − h² cos² θ2 changes sign on it.
    let text = "[model]\nm = [0.01, 10.0]\nr = [0.01, 0.2]\nj = [1e-4, 1e-4]";
    let e = Config::parse_and_validate(text).unwrap_err();
    assert_eq!(e.field(), Some("model"), "{e}");
    let c = Config::from_toml_str(text).unwrap();
    let p = c.model_params();
    let [j1, j2] = p.j_joint();
    let h = p.h();
    let (lo, hi) = c.circle().cos_theta2_range();
    let det = |c2: f64| j1 * j2 - h * h * c2 * c2;
    assert!(det(0.0) > 0.0 && det(hi) < 0.0 && lo < 0.0, "{lo} {hi}");
}

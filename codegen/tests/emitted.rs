//! The checked-in emitted sample compiles (under the workspace lints, via `include!`)
//! and agrees with the graph interpreter and with the numeric f64 path.

mod common;

mod generated {
    include!("data/sample_gen.rs");
}

use common::{emit_sample, model_and_jacobian, Rng};
use tvsmc_codegen::sym;

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn compiled_code_matches_interpreter_and_numeric_path() {
    let (_, outs) = emit_sample();
    let mut rng = Rng(0x9E37_79B9_7F4A_7C15);
    for _ in 0..200 {
        let q = [rng.next(-3.0, 3.0), rng.next(-2.0, 2.0)];
        let p = [rng.next(0.1, 2.0), rng.next(-1.0, 1.0), rng.next(0.2, 1.5)];
        let g = generated::sample(&q, &p);
        let compiled: Vec<f64> = g.f.iter().chain(&g.jac).copied().collect();
        let interpreted = sym::eval(&outs, &[&q, &p]);
        assert_eq!(
            compiled, interpreted,
            "compiled code and interpreter agree bit for bit"
        );
        let (f, jac) = model_and_jacobian(q, p);
        let numeric: Vec<f64> = f.iter().chain(&jac).copied().collect();
        for (k, (c, n)) in compiled.iter().zip(&numeric).enumerate() {
            assert!(close(*c, *n), "output {k} at q={q:?} p={p:?}: {c} vs {n}");
        }
    }
}

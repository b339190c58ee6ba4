//! A small generic computation traced by the integration tests, and its module spec.
#![allow(dead_code)] // each test binary uses a different part

use num_dual::{Dual, DualNum};
use tvsmc_codegen::{emit_module, EmitOptions, Emitted, FnSpec, Sym};

/// Path of the checked-in emitted sample, relative to the crate root.
pub const FIXTURE: &str = "tests/data/sample_gen.rs";

/// The command that writes [`FIXTURE`] (named in its first line).
pub const UPDATE_FIXTURE: &str = "UPDATE_EXPECT=1 cargo test -p tvsmc-codegen --test fixture_fresh";

/// A branch-free pendulum-like model: returns `f(q, p)` (2 values).
pub fn model<D: DualNum<Primitive = f64> + Copy>(q: [D; 2], p: [D; 3]) -> [D; 2] {
    let (s, c) = q[0].sin_cos();
    let l = (p[0] * p[0] + p[1] * p[1]).sqrt();
    let f0 = q[1] * l - s * p[2] * 9.81 + (q[0] * q[1]).atan2(l) * 0.5;
    let f1 = (c * q[1].powi(2) - s / (l + 1.0)) * 2.0 - (q[1] * q[1] + 0.5).ln() * q[0].tanh();
    [f0, f1]
}

/// `model` and its Jacobian in `q` (row-major), computed with dual numbers.
pub fn model_and_jacobian<D: DualNum<Primitive = f64> + Copy>(
    q: [D; 2],
    p: [D; 3],
) -> ([D; 2], [D; 4]) {
    let lift = |v: [D; 3]| v.map(Dual::from_re);
    let mut jac = [D::zero(); 4];
    let mut f = [D::zero(); 2];
    for j in 0..2 {
        let qd = [0, 1].map(|i| Dual::new(q[i], if i == j { D::one() } else { D::zero() }));
        let y = model(qd, lift(p));
        for i in 0..2 {
            f[i] = y[i].re;
            jac[i * 2 + j] = y[i].eps;
        }
    }
    (f, jac)
}

/// Trace `model_and_jacobian` at a sample point and emit the module.
pub fn emit_sample() -> (Emitted, Vec<Sym>) {
    tvsmc_codegen::graph::reset();
    let q = Sym::inputs(0, &[0.3, -0.2]);
    let p = Sym::inputs(1, &[1.2, 0.4, 0.8]);
    let (f, jac) = model_and_jacobian(q, p);
    let spec = FnSpec {
        name: "sample".into(),
        doc: "Sample model and its Jacobian.\n\nf(q, p) and ∂f/∂q (row-major).".into(),
        inputs: vec![("q".into(), 2), ("p".into(), 3)],
        out_struct: "Sample".into(),
        outputs: vec![("f".into(), f.to_vec()), ("jac".into(), jac.to_vec())],
    };
    let outs: Vec<Sym> = f.iter().chain(&jac).copied().collect();
    let opts = EmitOptions {
        generated_by: UPDATE_FIXTURE,
        ..EmitOptions::default()
    };
    let doc = "Sample module emitted by tvsmc-codegen's tests.";
    (emit_module(doc, &[spec], &opts), outs)
}

/// Deterministic pseudo-random numbers in [lo, hi) (xorshift64*).
pub struct Rng(pub u64);

impl Rng {
    pub fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let u = (self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64;
        lo + (hi - lo) * u
    }
}

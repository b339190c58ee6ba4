//! Prints the module emitted for a small traced computation (for eyeballing).
use num_dual::{Dual, DualNum};
use tvsmc_codegen::{emit_module, EmitOptions, FnSpec, Sym};

fn main() {
    let [t, a] = Sym::inputs(0, &[0.3, 1.7]);
    let q = Dual::new(t, Sym::constant(1.0));
    let y = q.sin() * q + Dual::from_re(a) * 2.0;
    let r = (a * a + t).sqrt() - t.cos() / 3.0 + t.atan2(a);
    let spec = FnSpec {
        name: "demo".into(),
        doc: "A demo.\n\ny = sin(t)·t + 2a".into(),
        inputs: vec![("p".into(), 2), ("unused".into(), 3)],
        out_struct: "Demo".into(),
        outputs: vec![
            ("y".into(), vec![y.re, y.eps]),
            (
                "r".into(),
                vec![r, Sym::constant(-0.25), Sym::constant(0.0), a],
            ),
        ],
    };
    let e = emit_module(
        "Demo module.\n\nSecond paragraph.",
        &[spec],
        &EmitOptions::default(),
    );
    println!("{}\n-----\n{}", e.code, e.report);
}

//! Operation count of the control map with every parameter baked in as a constant.
use tvsmc_codegen::{count_ops, graph, Sym};
use tvsmc_core::arm::ArmParams;
use tvsmc_core::jet::Jet;
use tvsmc_core::numeric::analyze;
use tvsmc_core::placement::{place, Design};
use tvsmc_core::plant::{linearize, mechanical_reference};
use tvsmc_core::reference::{Circle, JointReference};
use tvsmc_core::sliding::{continuous, Channel};

fn main() {
    let params = ArmParams::paper();
    let circle = Circle::paper();
    let s = analyze(&params.model::<f64>(), &circle, 0.0).unwrap();
    graph::reset();
    let c: Circle<Sym> = circle.lift();
    let plant = params.model::<Sym>();
    let d = Design::default_for(2).lift(Sym::constant);
    let t = Jet::<Sym, 7>::variable(Sym::input(0, 0, 0.5));
    let q = c.joints(t);
    let (xs, us) = mechanical_reference(&plant, &q);
    let (a, b) = linearize(&plant, &xs, &us);
    let p = place(&a, &b, &s.mu, &d, &s.order);
    let x: Vec<Sym> = (0..4)
        .map(|i| Sym::input(1, i, xs[i].re().value() + 0.01))
        .collect();
    let dx: Vec<Sym> = x.iter().zip(&xs).map(|(&a, b)| a - b.re()).collect();
    let ch = vec![
        Channel {
            s: vec![Sym::constant(10.0)],
            q: Sym::constant(0.5),
            k: Sym::constant(5.0)
        };
        2
    ];
    let (du, sigma) = continuous(
        &p.t.map(|j| j.re()),
        &p.d.map(|j| j.re()),
        &p.lambda.map(|j| j.re()),
        &s.mu,
        &d.alpha,
        &ch,
        &dx,
    );
    let mut out: Vec<Sym> = us.iter().zip(&du).map(|(u, &d)| u.re() + d).collect();
    out.extend(sigma);
    println!(
        "control, all constants baked: {}",
        count_ops(&out).summary()
    );
}

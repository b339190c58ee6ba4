//! Operation counts of the stages of the arm's traced map (for optimization work).
use tvsmc_codegen::{count_ops, graph, Sym};
use tvsmc_core::arm::ArmParams;
use tvsmc_core::jet::Jet;
use tvsmc_core::layout;
use tvsmc_core::numeric::analyze;
use tvsmc_core::placement::{place, Design};
use tvsmc_core::plant::{linearize, mechanical_reference};
use tvsmc_core::reference::{Circle, JointReference};

fn main() {
    let params = ArmParams::paper();
    let circle = Circle::paper();
    let s = analyze(&params.model::<f64>(), &circle, 0.0).unwrap();
    graph::reset();
    let cv = layout::circle(&circle);
    let mv = layout::arm_model(&params);
    let c = Circle {
        center: [Sym::input(1, 0, cv[0]), Sym::input(1, 1, cv[1])],
        radius: Sym::input(1, 2, cv[2]),
        period: Sym::input(1, 3, cv[3]),
        links: [Sym::input(1, 4, cv[4]), Sym::input(1, 5, cv[5])],
    };
    let plant = tvsmc_core::arm::ArmModel {
        j1: Sym::input(2, 0, mv[0]),
        j2: Sym::input(2, 1, mv[1]),
        h: Sym::input(2, 2, mv[2]),
        m11_extra: Sym::input(2, 3, mv[3]),
    };
    let dv = layout::design(&Design::default_for(2));
    let d = Design {
        lambda: vec![Sym::input(3, 0, dv[0]), Sym::input(3, 1, dv[1])],
        alpha: vec![
            vec![Sym::input(3, 2, dv[2]), Sym::input(3, 3, dv[3])],
            vec![Sym::input(3, 4, dv[4]), Sym::input(3, 5, dv[5])],
        ],
    };
    let t = Jet::<Sym, 7>::variable(Sym::input(0, 0, 0.5));
    let q = c.joints(t);
    let (xs, us) = mechanical_reference(&plant, &q);
    let (a, b) = linearize(&plant, &xs, &us);
    let p = place(&a, &b, &s.mu, &d, &s.order);
    let all = |v: &[Jet<Sym, 7>]| {
        v.iter()
            .flat_map(|j| (0..j.len()).map(|k| j.taylor(k)))
            .collect::<Vec<_>>()
    };
    println!("q jets (all orders): {}", count_ops(&all(&q)).summary());
    let xsus: Vec<Sym> = xs.iter().chain(&us).map(|j| j.re()).collect();
    println!("xs, us: {}", count_ops(&xsus).summary());
    let flat = |m: &tvsmc_core::linalg::Mat<Jet<Sym, 7>>| {
        (0..m.rows())
            .flat_map(|i| (0..m.cols()).map(move |j| (i, j)))
            .map(|(i, j)| m.get(i, j).re())
            .collect::<Vec<_>>()
    };
    println!(
        "A, B: {}",
        count_ops(&[flat(&a), flat(&b)].concat()).summary()
    );
    println!("T: {}", count_ops(&flat(&p.t)).summary());
    println!("Λ: {}", count_ops(&flat(&p.lambda)).summary());
    println!("D: {}", count_ops(&flat(&p.d)).summary());
    println!(
        "T, D, Λ: {}",
        count_ops(&[flat(&p.t), flat(&p.d), flat(&p.lambda), xsus].concat()).summary()
    );
}

//! The one integrator of every simulated plant: classical fixed-step RK4 on ẋ = f(x, τ + d)
//! through [`Plant::stage`], with the input evaluated once at each of the stage times t,
//! t + h/2 (shared by stages 2 and 3) and t + h. The buffers are allocated once ([`Rk4::new`]).

use super::Plant;

/// RK4's buffers for a plant of n joints.
#[derive(Clone, Debug)]
pub struct Rk4 {
    /// Stage derivatives k1 … k4, the stage state and the step's start state, 2n each.
    k: [Vec<f64>; 4],
    y: Vec<f64>,
    start: Vec<f64>,
    /// The input at a stage time, n.
    input: Vec<f64>,
}

impl Rk4 {
    /// The buffers for n joints.
    pub fn new(n: usize) -> Self {
        Rk4 {
            k: std::array::from_fn(|_| vec![0.0; 2 * n]),
            y: vec![0.0; 2 * n],
            start: vec![0.0; 2 * n],
            input: vec![0.0; n],
        }
    }

    /// One step of length `h` from time `t`, in place on x = (q, q̇); `input(s, u)` writes τ + d
    /// at time s into u (n values).
    ///
    /// # Panics
    /// When x is not 2n long for the n of [`Rk4::new`] and of the plant.
    pub fn step<P: Plant + ?Sized>(
        &mut self,
        plant: &mut P,
        x: &mut [f64],
        t: f64,
        h: f64,
        input: impl FnMut(f64, &mut [f64]),
    ) {
        assert!(x.len() == self.start.len() && x.len() == 2 * plant.dof());
        if x.len() == 4 {
            // Two joints (the paper's arm): the same step on stack buffers, whose lengths the
            // compiler knows (about 1.4× the steps per second of the heap buffers).
            let (mut k, mut y, mut start, mut u) = ([[0.0; 4]; 4], [0.0; 4], [0.0; 4], [0.0; 2]);
            let [k1, k2, k3, k4] = &mut k;
            rk4(
                plant,
                x,
                t,
                h,
                input,
                [k1, k2, k3, k4],
                &mut y,
                &mut start,
                &mut u,
            );
        } else {
            let Rk4 {
                k: [k1, k2, k3, k4],
                y,
                start,
                input: u,
            } = self;
            rk4(plant, x, t, h, input, [k1, k2, k3, k4], y, start, u);
        }
    }
}

/// The step of [`Rk4::step`] on the given buffers (2n: the stage derivatives, the stage state,
/// the start state; n: the input).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn rk4<P: Plant + ?Sized>(
    plant: &mut P,
    x: &mut [f64],
    t: f64,
    h: f64,
    mut input: impl FnMut(f64, &mut [f64]),
    [k1, k2, k3, k4]: [&mut [f64]; 4],
    y: &mut [f64],
    start: &mut [f64],
    u: &mut [f64],
) {
    start.copy_from_slice(x);
    let axpy = |y: &mut [f64], k: &[f64], a: f64| {
        for ((y, x), k) in y.iter_mut().zip(start.iter()).zip(k) {
            *y = x + a * k;
        }
    };
    input(t, u);
    plant.stage(start, start, u, k1);
    axpy(y, k1, h / 2.0);
    input(t + h / 2.0, u);
    plant.stage(start, y, u, k2);
    axpy(y, k2, h / 2.0);
    plant.stage(start, y, u, k3);
    axpy(y, k3, h);
    input(t + h, u);
    plant.stage(start, y, u, k4);
    for i in 0..x.len() {
        x[i] += h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
    plant.stepped(start, x);
}

//! Discrete sliding mode (42)–(52) on the pole-placed closed loop ω̇_i = A_i* ω_i + b_i* v_i
//! (29)–(32), μ = (2, 2), b_i* = (0, 1).
//!
//! The exact zero-order-hold discretization Φ_i = e^{A_i* Ts}, Γ_i = ∫₀^Ts e^{A_i* s} ds b_i*
//! ([`zoh`]), and the general law of DESIGN.md §2,
//! v_i = −(S_iᵀΓ_i)⁻¹[S_iᵀ(Φ_i − I)ω_i + η_i σ_i], which gives σ(k+1) = (1 − η)σ(k) on the
//! nominal system. It is (46) in companion coordinates: (Φ_i, Γ_i) is not in the companion form
//! (43), so the surface [ξ0_i, 1] of (45) is applied to the companion coordinates ω̃_i = P_i ω_i
//! (P_i Φ_i P_i⁻¹ = F_i*, P_i Γ_i = g_i*), i.e. S_i = P_iᵀ[ξ0_i, 1]ᵀ in ω coordinates; the sliding
//! motion then has its discrete pole at z = −ξ0_i as ξ^i(z) = z + ξ0_i says. S_i is scaled so its
//! ω_{i,1} coefficient is 1, like the continuous surface (σ has the same units in both laws; the
//! scale changes nothing else). v is computed at the sample instants t = k Ts and held between
//! them, while the −Λ⁻¹DΔx part runs at the control rate (49).

use super::pole_placement::{a_star, channel, feedback, omega};
use super::{Law, LawError, LawOutput};
use crate::gains::{Gains, M, N};

type M3 = [[f64; 3]; 3];

fn mul3(a: &M3, b: &M3) -> M3 {
    let mut c = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            c[i][j] = (0..3).map(|k| a[i][k] * b[k][j]).sum();
        }
    }
    c
}

fn norm3(a: &M3) -> f64 {
    a.iter()
        .map(|r| r.iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// e^X for a 3×3 X by scaling and squaring with a Taylor series summed to machine precision.
fn expm3(x: &M3) -> M3 {
    let norm = norm3(x);
    let squarings = if norm > 0.5 {
        (norm / 0.5).log2().ceil() as i32
    } else {
        0
    };
    let scale = 0.5_f64.powi(squarings);
    let xs: M3 = x.map(|r| r.map(|v| v * scale));
    let mut sum: M3 = [[1.0, 0.0, 0.0], [0.0, 1.0, 0.0], [0.0, 0.0, 1.0]];
    let mut term = sum;
    for k in 1..40 {
        term = mul3(&term, &xs).map(|r| r.map(|v| v / k as f64));
        for i in 0..3 {
            for j in 0..3 {
                sum[i][j] += term[i][j];
            }
        }
        if norm3(&term) <= f64::EPSILON * 1e-3 * norm3(&sum) {
            break;
        }
    }
    for _ in 0..squarings {
        sum = mul3(&sum, &sum);
    }
    sum
}

/// Exact ZOH discretization of ω̇ = A ω + b v, b = (0, 1): Φ = e^{A Ts}, Γ = ∫₀^Ts e^{A s} ds b,
/// from the exponential of the augmented matrix [[A, b], [0, 0]] Ts (Van Loan).
pub fn zoh(a: [[f64; 2]; 2], ts: f64) -> ([[f64; 2]; 2], [f64; 2]) {
    let x: M3 = [
        [a[0][0] * ts, a[0][1] * ts, 0.0],
        [a[1][0] * ts, a[1][1] * ts, ts],
        [0.0, 0.0, 0.0],
    ];
    let e = expm3(&x);
    ([[e[0][0], e[0][1]], [e[1][0], e[1][1]]], [e[0][2], e[1][2]])
}

/// Discrete sliding mode (42)–(52), ZOH on v with the sample clock t = k Ts.
#[derive(Clone, Debug)]
pub struct DiscreteSmc {
    ts: f64,
    eta: [f64; M],
    /// Φ_i, Γ_i.
    phi: [[[f64; 2]; 2]; M],
    gamma: [[f64; 2]; M],
    /// S_i in ω coordinates (scaled, `S_i[1] = 1`).
    s: [[f64; 2]; M],
    /// Sample index of the held v.
    last: Option<i64>,
    held_v: [f64; M],
}

impl DiscreteSmc {
    /// `alpha[i] = [α0, α1]` of the pole placement, ξ0_i of (44), η_i of (46), Ts.
    pub fn new(
        alpha: [[f64; 2]; M],
        xi0: [f64; M],
        eta: [f64; M],
        ts: f64,
    ) -> Result<Self, LawError> {
        if !(ts.is_finite() && ts > 0.0) {
            return Err(LawError::SamplePeriod(ts));
        }
        let mut phi = [[[0.0; 2]; 2]; M];
        let mut gamma = [[0.0; 2]; M];
        let mut s = [[0.0; 2]; M];
        for i in 0..M {
            let (f, g) = zoh(a_star(alpha[i]), ts);
            // Controllability matrix C = [Γ, ΦΓ]; p1 = row 2 of C⁻¹, p2 = p1 Φ (companion form).
            let fg = [
                f[0][0] * g[0] + f[0][1] * g[1],
                f[1][0] * g[0] + f[1][1] * g[1],
            ];
            let det = g[0] * fg[1] - fg[0] * g[1];
            let p1 = [-g[1] / det, g[0] / det];
            let p2 = [
                p1[0] * f[0][0] + p1[1] * f[1][0],
                p1[0] * f[0][1] + p1[1] * f[1][1],
            ];
            let raw = [xi0[i] * p1[0] + p2[0], xi0[i] * p1[1] + p2[1]];
            if !(det.is_finite() && det != 0.0 && raw[1].is_finite() && raw[1].abs() > 1e-300) {
                return Err(LawError::Degenerate { channel: i });
            }
            s[i] = [raw[0] / raw[1], 1.0];
            phi[i] = f;
            gamma[i] = g;
        }
        Ok(Self {
            ts,
            eta,
            phi,
            gamma,
            s,
            last: None,
            held_v: [0.0; M],
        })
    }

    /// The surface S_i in ω coordinates (scaled so that `S_i[1] = 1`).
    pub fn surface(&self, i: usize) -> [f64; 2] {
        self.s[i]
    }

    /// Φ_i and Γ_i.
    pub fn discretization(&self, i: usize) -> ([[f64; 2]; 2], [f64; 2]) {
        (self.phi[i], self.gamma[i])
    }

    /// σ_i = S_iᵀ ω_i.
    pub fn sigma(&self, i: usize, w: [f64; 2]) -> f64 {
        self.s[i][0] * w[0] + self.s[i][1] * w[1]
    }

    /// v_i = −(S_iᵀΓ_i)⁻¹[S_iᵀ(Φ_i − I)ω_i + η_i σ_i] for one channel at a sample instant.
    pub fn channel_law(&self, i: usize, w: [f64; 2]) -> f64 {
        let (s, f, g) = (self.s[i], self.phi[i], self.gamma[i]);
        let sg = s[0] * g[0] + s[1] * g[1];
        let fw = [
            f[0][0] * w[0] + f[0][1] * w[1] - w[0],
            f[1][0] * w[0] + f[1][1] * w[1] - w[1],
        ];
        let sfw = s[0] * fw[0] + s[1] * fw[1];
        -(sfw + self.eta[i] * self.sigma(i, w)) / sg
    }

    /// The index k of the sample period containing t (t = k Ts starts period k).
    pub fn sample_index(&self, t: f64) -> i64 {
        (t / self.ts + 1e-9).floor() as i64
    }

    /// The v currently held.
    pub fn held(&self) -> [f64; M] {
        self.held_v
    }
}

impl Law for DiscreteSmc {
    fn control(&mut self, t: f64, g: &Gains, dx: &[f64; N]) -> LawOutput {
        let w = omega(g, dx);
        let k = self.sample_index(t);
        if self.last != Some(k) {
            self.last = Some(k);
            for i in 0..M {
                self.held_v[i] = self.channel_law(i, channel(&w, i));
            }
        }
        let mut out = LawOutput {
            v: self.held_v,
            ..Default::default()
        };
        for i in 0..M {
            out.sigma[i] = self.sigma(i, channel(&w, i));
        }
        out.du = feedback(g, dx, out.v);
        out
    }
    fn reset(&mut self) {
        self.last = None;
        self.held_v = [0.0; M];
    }
    fn name(&self) -> &'static str {
        "discrete sliding mode"
    }
}

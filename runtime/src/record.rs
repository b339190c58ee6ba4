//! One row of `trajectory.csv`: what the simulator records at every control tick.
//!
//! Units: rad, rad/s, N·m, m; time in s. Column names are fixed (other programs read them).

/// A recorded control tick.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Sample {
    /// Time, s.
    pub t: f64,
    /// Measured joint angles θ1, θ2 (rad).
    pub th: [f64; 2],
    /// Measured joint rates θ̇1, θ̇2 (rad/s).
    pub thd: [f64; 2],
    /// Reference angles θ*(t) (rad).
    pub th_ref: [f64; 2],
    /// Reference rates θ̇*(t) (rad/s).
    pub thd_ref: [f64; 2],
    /// End point (X, Y) from forward kinematics of the measured angles (m).
    pub xy: [f64; 2],
    /// Desired end point (X*, Y*) (m).
    pub xy_ref: [f64; 2],
    /// Applied torque τ = u* + Δu (+ friction feed-forward), N·m (before the disturbance).
    pub tau: [f64; 2],
    /// Feedback part Δu, N·m.
    pub du: [f64; 2],
    /// Sliding variables σ1, σ2 (0 for the pole-placement-only law).
    pub sigma: [f64; 2],
    /// Input disturbance added to τ at the plant, N·m.
    pub dist: [f64; 2],
}

impl Sample {
    /// The CSV header, in column order.
    pub const HEADER: [&'static str; 21] = [
        "t", "th1", "th2", "thd1", "thd2", "th1_ref", "th2_ref", "thd1_ref", "thd2_ref", "X", "Y",
        "X_ref", "Y_ref", "tau1", "tau2", "du1", "du2", "sigma1", "sigma2", "dist1", "dist2",
    ];

    /// The row's values in [`Sample::HEADER`] order.
    pub fn values(&self) -> [f64; 21] {
        [
            self.t,
            self.th[0],
            self.th[1],
            self.thd[0],
            self.thd[1],
            self.th_ref[0],
            self.th_ref[1],
            self.thd_ref[0],
            self.thd_ref[1],
            self.xy[0],
            self.xy[1],
            self.xy_ref[0],
            self.xy_ref[1],
            self.tau[0],
            self.tau[1],
            self.du[0],
            self.du[1],
            self.sigma[0],
            self.sigma[1],
            self.dist[0],
            self.dist[1],
        ]
    }
}

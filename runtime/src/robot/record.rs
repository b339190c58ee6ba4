//! What a robot run records: one row per control tick, written as `trajectory.csv`.
//!
//! Columns, for n joints in chain order (joint i = the i-th movable joint root → tip, counted
//! from 1; units rad, rad/s, N·m for a revolute joint, m, m/s, N for a prismatic one):
//!
//! | columns | what |
//! |---|---|
//! | `t` | time of the control tick t_k = k·Tc, s |
//! | `q1` … `qn` | measured joint positions q |
//! | `qd1` … `qdn` | measured joint rates q̇ |
//! | `q1_ref` … `qn_ref` | reference q*(t) |
//! | `qd1_ref` … `qdn_ref` | reference rates q̇*(t) |
//! | `tip_x`, `tip_y`, `tip_z` | the tip link's origin at q, root frame, m (the simulated robot's kinematics) |
//! | `tip_x_ref`, `tip_y_ref`, `tip_z_ref` | the same at q*(t) (the design model's kinematics), m |
//! | `tau1` … `taun` | applied input τ = u* + Δu (+ F̂ sgn q̇*), after the torque limit, before the disturbance |
//! | `du1` … `dun` | the law's feedback part Δu, before the torque limit |
//! | `sigma1` … `sigman` | sliding variables σ (0 for pole placement only), N·m·s for λ = 1 |
//! | `dist1` … `distn` | input disturbance d(t) added to τ at the plant |
//!
//! 8n + 7 columns; values in Rust's shortest round-trip form (`{:?}`: `1.0`, `-2.5e-7`), so the
//! file reads back to the same f64 and the same run gives the same bytes.
//!
//! The rows are kept in one flat buffer ([`Recording`]), allocated once for the whole run.

use std::fmt::Write as _;

/// The recorded rows of a run with n joints, in time order.
#[derive(Clone, Debug, PartialEq)]
pub struct Recording {
    n: usize,
    /// Row-major, [`Recording::width`] values per row.
    data: Vec<f64>,
}

/// One row to record (slices of n values, `tip`s of 3).
#[derive(Clone, Copy, Debug)]
pub struct Row<'a> {
    pub t: f64,
    pub q: &'a [f64],
    pub qd: &'a [f64],
    pub q_ref: &'a [f64],
    pub qd_ref: &'a [f64],
    pub tip: [f64; 3],
    pub tip_ref: [f64; 3],
    pub tau: &'a [f64],
    pub du: &'a [f64],
    pub sigma: &'a [f64],
    pub dist: &'a [f64],
}

/// A recorded row, read back by quantity.
#[derive(Clone, Copy, Debug)]
pub struct Tick<'a> {
    n: usize,
    v: &'a [f64],
}

impl Tick<'_> {
    /// The n values of block `b` (0 = q, 1 = q̇, 2 = q*, 3 = q̇*, then τ, Δu, σ, d after the tips).
    fn block(&self, b: usize) -> &[f64] {
        let n = self.n;
        let start = 1 + if b < 4 { b * n } else { 6 + b * n };
        &self.v[start..start + n]
    }
    fn tip_at(&self, k: usize) -> [f64; 3] {
        let s = 1 + 4 * self.n + 3 * k;
        [self.v[s], self.v[s + 1], self.v[s + 2]]
    }
    /// s.
    pub fn t(&self) -> f64 {
        self.v[0]
    }
    pub fn q(&self) -> &[f64] {
        self.block(0)
    }
    pub fn qd(&self) -> &[f64] {
        self.block(1)
    }
    pub fn q_ref(&self) -> &[f64] {
        self.block(2)
    }
    pub fn qd_ref(&self) -> &[f64] {
        self.block(3)
    }
    /// m, root frame.
    pub fn tip(&self) -> [f64; 3] {
        self.tip_at(0)
    }
    /// m, root frame.
    pub fn tip_ref(&self) -> [f64; 3] {
        self.tip_at(1)
    }
    pub fn tau(&self) -> &[f64] {
        self.block(4)
    }
    pub fn du(&self) -> &[f64] {
        self.block(5)
    }
    pub fn sigma(&self) -> &[f64] {
        self.block(6)
    }
    pub fn dist(&self) -> &[f64] {
        self.block(7)
    }
    /// Every value, in column order.
    pub fn values(&self) -> &[f64] {
        self.v
    }
}

impl Recording {
    /// Empty, for n joints, with room for `rows` rows.
    pub fn with_capacity(n: usize, rows: usize) -> Self {
        Recording {
            n,
            data: Vec::with_capacity(rows * Self::width_for(n)),
        }
    }

    fn width_for(n: usize) -> usize {
        8 * n + 7
    }

    /// Number of joints n.
    pub fn dof(&self) -> usize {
        self.n
    }

    /// Values per row, 8n + 7.
    pub fn width(&self) -> usize {
        Self::width_for(self.n)
    }

    /// Number of rows.
    pub fn len(&self) -> usize {
        self.data.len() / self.width()
    }

    /// Whether no row is recorded.
    pub fn is_empty(&self) -> bool {
        self.data.is_empty()
    }

    /// Appends a row (no allocation within the capacity).
    ///
    /// # Panics
    /// When a slice is not n long.
    pub fn push(&mut self, r: &Row<'_>) {
        let blocks = [r.q, r.qd, r.q_ref, r.qd_ref, r.tau, r.du, r.sigma, r.dist];
        assert!(
            blocks.iter().all(|b| b.len() == self.n),
            "a row of {} joints",
            self.n
        );
        self.data.push(r.t);
        for b in &blocks[..4] {
            self.data.extend_from_slice(b);
        }
        self.data.extend_from_slice(&r.tip);
        self.data.extend_from_slice(&r.tip_ref);
        for b in &blocks[4..] {
            self.data.extend_from_slice(b);
        }
    }

    /// Row k.
    pub fn get(&self, k: usize) -> Tick<'_> {
        let w = self.width();
        Tick {
            n: self.n,
            v: &self.data[k * w..(k + 1) * w],
        }
    }

    /// The rows in time order.
    pub fn iter(&self) -> impl DoubleEndedIterator<Item = Tick<'_>> + ExactSizeIterator {
        self.data
            .chunks_exact(self.width())
            .map(|v| Tick { n: self.n, v })
    }

    /// The CSV header, in column order (see the module docs).
    pub fn header(&self) -> Vec<String> {
        let n = self.n;
        let per = |f: &dyn Fn(usize) -> String| (1..=n).map(f).collect::<Vec<_>>();
        let mut h = vec!["t".to_string()];
        h.extend(per(&|i| format!("q{i}")));
        h.extend(per(&|i| format!("qd{i}")));
        h.extend(per(&|i| format!("q{i}_ref")));
        h.extend(per(&|i| format!("qd{i}_ref")));
        for s in ["", "_ref"] {
            h.extend(["x", "y", "z"].map(|a| format!("tip_{a}{s}")));
        }
        for name in ["tau", "du", "sigma", "dist"] {
            h.extend(per(&|i| format!("{name}{i}")));
        }
        h
    }

    /// `trajectory.csv`: the header, then one line per row.
    pub fn csv(&self) -> String {
        let mut s = self.header().join(",");
        s.push('\n');
        s.reserve(self.data.len() * 20);
        for row in self.iter() {
            for (i, v) in row.values().iter().enumerate() {
                if i > 0 {
                    s.push(',');
                }
                write!(s, "{v:?}").expect("writing to a String");
            }
            s.push('\n');
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rows_read_back_by_quantity_and_header_matches() {
        let mut r = Recording::with_capacity(2, 1);
        let row = Row {
            t: 0.5,
            q: &[1.0, 2.0],
            qd: &[3.0, 4.0],
            q_ref: &[5.0, 6.0],
            qd_ref: &[7.0, 8.0],
            tip: [9.0, 10.0, 11.0],
            tip_ref: [12.0, 13.0, 14.0],
            tau: &[15.0, 16.0],
            du: &[17.0, 18.0],
            sigma: &[19.0, 20.0],
            dist: &[21.0, 1e-20],
        };
        r.push(&row);
        assert_eq!(r.len(), 1);
        let t = r.get(0);
        assert_eq!(t.t(), 0.5);
        assert_eq!(
            (t.q(), t.qd(), t.q_ref(), t.qd_ref()),
            (row.q, row.qd, row.q_ref, row.qd_ref)
        );
        assert_eq!((t.tip(), t.tip_ref()), (row.tip, row.tip_ref));
        assert_eq!(
            (t.tau(), t.du(), t.sigma(), t.dist()),
            (row.tau, row.du, row.sigma, row.dist)
        );
        assert_eq!(
            r.header().join(","),
            "t,q1,q2,qd1,qd2,q1_ref,q2_ref,qd1_ref,qd2_ref,tip_x,tip_y,tip_z,\
             tip_x_ref,tip_y_ref,tip_z_ref,tau1,tau2,du1,du2,sigma1,sigma2,dist1,dist2"
        );
        let csv = r.csv();
        let line = csv.lines().nth(1).unwrap();
        assert!(
            line.starts_with("0.5,1.0,2.0,") && line.ends_with(",21.0,1e-20"),
            "{line}"
        );
        // Every value reads back exactly, in column order.
        let back: Vec<f64> = line.split(',').map(|v| v.parse().unwrap()).collect();
        assert_eq!(back, t.values());
    }
}

//! What a run records: one row per control tick, written as `trajectory.csv`, for any plant.
//!
//! A row holds, for n joints in chain order (joint i counted from 1) and a task-space point of d
//! coordinates (the arm's end point in the plane, d = 2; a robot's tip in space, d = 3):
//!
//! | block | arm's columns | a robot's columns | what |
//! |---|---|---|---|
//! | time | `t` | `t` | time of the control tick t_k = k·Tc, s |
//! | q | `th1 th2` | `q1` … `qn` | true joint positions (rad; m for a prismatic joint) |
//! | q̇ | `thd1 thd2` | `qd1` … `qdn` | true joint rates |
//! | q* | `th1_ref th2_ref` | `q1_ref` … `qn_ref` | reference q*(t) |
//! | q̇* | `thd1_ref thd2_ref` | `qd1_ref` … `qdn_ref` | reference rates q̇*(t) |
//! | point | `X Y` | `tip_x tip_y tip_z` | the task point at q (the simulated plant's kinematics), m |
//! | point* | `X_ref Y_ref` | `tip_x_ref tip_y_ref tip_z_ref` | the desired point (the arm: the circle (60)–(61); a robot: the design model's tip at q*), m |
//! | τ | `tau1 tau2` | `tau1` … `taun` | applied input τ = u* + Δu (+ F̂ sgn q̇*), after the torque limit and the delay, before the disturbance |
//! | Δu | `du1 du2` | `du1` … `dun` | the law's feedback part, before the torque limit |
//! | σ | `sigma1 sigma2` | `sigma1` … `sigman` | sliding variables (0 for pole placement only), N·m·s for λ = 1 |
//! | d | `dist1 dist2` | `dist1` … `distn` | input disturbance d(t) added to τ at the plant |
//!
//! 1 + 8n + 2d columns ([`Columns`] names them). Values are in Rust's shortest round-trip forms,
//! so the file reads back to the same f64 and the same run gives the same bytes: `{}` for the
//! arm (`1`, `0.0000025`: the paper's files, pinned by `tests/paper_golden.rs`), `{:?}` for a
//! robot (`1.0`, `2.5e-6`). The rows are kept in one flat buffer, allocated once for the run.

use std::fmt::Write as _;

/// How a recording writes its values.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Notation {
    /// `{}`: positional digits, no exponent (the arm's `trajectory.csv`).
    Display,
    /// `{:?}`: `.0` on whole numbers, an exponent when shorter (a robot's).
    Debug,
}

/// The names of a recording's columns and how its values are written.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Columns {
    /// Prefix of the joint positions (`th`, `q`); the rates are `{position}d`.
    pub position: &'static str,
    /// The task point's coordinates (`X`, `Y`; `tip_x`, `tip_y`, `tip_z`); the desired point's
    /// are the same with `_ref`.
    pub point: &'static [&'static str],
    pub notation: Notation,
}

impl Columns {
    /// The paper's arm: θ, the end point (X, Y), `{}` values.
    pub const ARM: Columns = Columns {
        position: "th",
        point: &["X", "Y"],
        notation: Notation::Display,
    };
    /// A serial robot: q, the tip (x, y, z), `{:?}` values.
    pub const CHAIN: Columns = Columns {
        position: "q",
        point: &["tip_x", "tip_y", "tip_z"],
        notation: Notation::Debug,
    };

    /// Coordinates of the task point, d.
    pub fn point_dim(&self) -> usize {
        self.point.len()
    }

    /// The name of joint i's position (i from 0): `th1`, `q3`.
    pub fn position_name(&self, i: usize) -> String {
        format!("{}{}", self.position, i + 1)
    }

    /// The name of joint i's rate (i from 0): `thd1`, `qd3`.
    pub fn rate_name(&self, i: usize) -> String {
        format!("{}d{}", self.position, i + 1)
    }

    /// The CSV header for n joints, in column order (see the module docs).
    pub fn header(&self, n: usize) -> Vec<String> {
        let per = |f: &dyn Fn(usize) -> String| (0..n).map(f).collect::<Vec<_>>();
        let mut h = vec!["t".to_string()];
        h.extend(per(&|i| self.position_name(i)));
        h.extend(per(&|i| self.rate_name(i)));
        h.extend(per(&|i| format!("{}_ref", self.position_name(i))));
        h.extend(per(&|i| format!("{}_ref", self.rate_name(i))));
        for s in ["", "_ref"] {
            h.extend(self.point.iter().map(|a| format!("{a}{s}")));
        }
        for name in ["tau", "du", "sigma", "dist"] {
            h.extend(per(&|i| format!("{name}{}", i + 1)));
        }
        h
    }
}

/// The recorded rows of a run with n joints, in time order.
#[derive(Clone, Debug, PartialEq)]
pub struct Recording {
    n: usize,
    columns: Columns,
    /// Row-major, [`Recording::width`] values per row.
    data: Vec<f64>,
}

/// One row to record (slices of n values, points of d).
#[derive(Clone, Copy, Debug)]
pub struct Row<'a> {
    pub t: f64,
    pub q: &'a [f64],
    pub qd: &'a [f64],
    pub q_ref: &'a [f64],
    pub qd_ref: &'a [f64],
    pub point: &'a [f64],
    pub point_ref: &'a [f64],
    pub tau: &'a [f64],
    pub du: &'a [f64],
    pub sigma: &'a [f64],
    pub dist: &'a [f64],
}

/// A recorded row, read back by quantity.
#[derive(Clone, Copy, Debug)]
pub struct Tick<'a> {
    n: usize,
    d: usize,
    v: &'a [f64],
}

impl<'a> Tick<'a> {
    /// The n values of block `b` (0 = q, 1 = q̇, 2 = q*, 3 = q̇*, then τ, Δu, σ, d after the points).
    fn block(&self, b: usize) -> &'a [f64] {
        let n = self.n;
        let start = 1 + if b < 4 { b * n } else { 2 * self.d + b * n };
        &self.v[start..start + n]
    }
    fn point_at(&self, k: usize) -> &'a [f64] {
        let s = 1 + 4 * self.n + self.d * k;
        &self.v[s..s + self.d]
    }
    /// s.
    pub fn t(&self) -> f64 {
        self.v[0]
    }
    pub fn q(&self) -> &'a [f64] {
        self.block(0)
    }
    pub fn qd(&self) -> &'a [f64] {
        self.block(1)
    }
    pub fn q_ref(&self) -> &'a [f64] {
        self.block(2)
    }
    pub fn qd_ref(&self) -> &'a [f64] {
        self.block(3)
    }
    /// The task point at q, m.
    pub fn point(&self) -> &'a [f64] {
        self.point_at(0)
    }
    /// The desired task point, m.
    pub fn point_ref(&self) -> &'a [f64] {
        self.point_at(1)
    }
    pub fn tau(&self) -> &'a [f64] {
        self.block(4)
    }
    pub fn du(&self) -> &'a [f64] {
        self.block(5)
    }
    pub fn sigma(&self) -> &'a [f64] {
        self.block(6)
    }
    pub fn dist(&self) -> &'a [f64] {
        self.block(7)
    }
    /// Every value, in column order.
    pub fn values(&self) -> &'a [f64] {
        self.v
    }

    /// The task-space error ‖point − point*‖, mm. In the plane by `hypot` (the paper's
    /// end-point error), in space as √(Σ dᵢ²).
    pub fn point_err_mm(&self) -> f64 {
        let (a, b) = (self.point(), self.point_ref());
        let norm = if self.d == 2 {
            (a[0] - b[0]).hypot(a[1] - b[1])
        } else {
            a.iter()
                .zip(b)
                .map(|(a, b)| (a - b) * (a - b))
                .sum::<f64>()
                .sqrt()
        };
        norm * 1e3
    }

    /// ‖q − q*‖.
    pub fn joint_err(&self) -> f64 {
        self.q()
            .iter()
            .zip(self.q_ref())
            .map(|(a, b)| (a - b) * (a - b))
            .sum::<f64>()
            .sqrt()
    }
}

impl Recording {
    /// Empty, for n joints and the columns `columns`, with room for `rows` rows.
    pub fn with_capacity(n: usize, columns: Columns, rows: usize) -> Self {
        Recording {
            n,
            columns,
            data: Vec::with_capacity(rows * Self::width_for(n, columns.point_dim())),
        }
    }

    fn width_for(n: usize, d: usize) -> usize {
        1 + 8 * n + 2 * d
    }

    /// Number of joints n.
    pub fn dof(&self) -> usize {
        self.n
    }

    /// The column names and the notation.
    pub fn columns(&self) -> Columns {
        self.columns
    }

    /// Values per row, 1 + 8n + 2d.
    pub fn width(&self) -> usize {
        Self::width_for(self.n, self.columns.point_dim())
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
    /// When a slice is not n long or a point not d.
    pub fn push(&mut self, r: &Row<'_>) {
        let blocks = [r.q, r.qd, r.q_ref, r.qd_ref, r.tau, r.du, r.sigma, r.dist];
        let d = self.columns.point_dim();
        assert!(
            blocks.iter().all(|b| b.len() == self.n)
                && r.point.len() == d
                && r.point_ref.len() == d,
            "a row of {} joints and a point of {d}",
            self.n
        );
        self.data.push(r.t);
        for b in &blocks[..4] {
            self.data.extend_from_slice(b);
        }
        self.data.extend_from_slice(r.point);
        self.data.extend_from_slice(r.point_ref);
        for b in &blocks[4..] {
            self.data.extend_from_slice(b);
        }
    }

    /// Row k.
    pub fn get(&self, k: usize) -> Tick<'_> {
        let w = self.width();
        self.tick(&self.data[k * w..(k + 1) * w])
    }

    fn tick<'a>(&self, v: &'a [f64]) -> Tick<'a> {
        Tick {
            n: self.n,
            d: self.columns.point_dim(),
            v,
        }
    }

    /// The rows in time order.
    pub fn iter(&self) -> impl DoubleEndedIterator<Item = Tick<'_>> + ExactSizeIterator {
        self.data.chunks_exact(self.width()).map(|v| self.tick(v))
    }

    /// The rows at t ≥ `from`, in time order.
    pub fn from_time(&self, from: f64) -> impl Iterator<Item = Tick<'_>> {
        self.iter().filter(move |r| r.t() >= from)
    }

    /// The CSV header, in column order (see the module docs).
    pub fn header(&self) -> Vec<String> {
        self.columns.header(self.n)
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
                match self.columns.notation {
                    Notation::Display => write!(s, "{v}"),
                    Notation::Debug => write!(s, "{v:?}"),
                }
                .expect("writing to a String");
            }
            s.push('\n');
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row() -> Row<'static> {
        Row {
            t: 0.5,
            q: &[1.0, 2.0],
            qd: &[3.0, 4.0],
            q_ref: &[5.0, 6.0],
            qd_ref: &[7.0, 8.0],
            point: &[9.0, 10.0, 11.0],
            point_ref: &[12.0, 13.0, 14.0],
            tau: &[15.0, 16.0],
            du: &[17.0, 18.0],
            sigma: &[19.0, 20.0],
            dist: &[21.0, 1e-20],
        }
    }

    #[test]
    fn rows_read_back_by_quantity_and_header_matches() {
        let mut r = Recording::with_capacity(2, Columns::CHAIN, 1);
        let row = row();
        r.push(&row);
        assert_eq!(r.len(), 1);
        let t = r.get(0);
        assert_eq!(t.t(), 0.5);
        assert_eq!(
            (t.q(), t.qd(), t.q_ref(), t.qd_ref()),
            (row.q, row.qd, row.q_ref, row.qd_ref)
        );
        assert_eq!((t.point(), t.point_ref()), (row.point, row.point_ref));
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

    #[test]
    fn the_arm_columns_are_the_papers() {
        let mut r = Recording::with_capacity(2, Columns::ARM, 1);
        r.push(&Row {
            point: &[9.0, 10.0],
            point_ref: &[12.0, 13.0],
            ..row()
        });
        assert_eq!(
            r.header().join(","),
            "t,th1,th2,thd1,thd2,th1_ref,th2_ref,thd1_ref,thd2_ref,X,Y,X_ref,Y_ref,\
             tau1,tau2,du1,du2,sigma1,sigma2,dist1,dist2"
        );
        assert_eq!(r.width(), 21);
        let csv = r.csv();
        let line = csv.lines().nth(1).unwrap();
        assert!(
            line.starts_with("0.5,1,2,") && line.ends_with(",21,0.00000000000000000001"),
            "{line}"
        );
        assert_eq!(r.get(0).point_ref(), &[12.0, 13.0]);
        assert_eq!(r.get(0).tau(), &[15.0, 16.0]);
    }

    #[test]
    fn point_errors_in_the_plane_and_in_space() {
        let mut r = Recording::with_capacity(2, Columns::CHAIN, 1);
        r.push(&Row {
            point: &[0.003, 0.0, 0.004],
            point_ref: &[0.0; 3],
            ..row()
        });
        assert_eq!(r.get(0).point_err_mm(), 5.0);
        let mut a = Recording::with_capacity(2, Columns::ARM, 1);
        a.push(&Row {
            point: &[0.303, 0.054],
            point_ref: &[0.3, 0.05],
            ..row()
        });
        let e = a.get(0).point_err_mm();
        assert_eq!(e, (0.303f64 - 0.3).hypot(0.054 - 0.05) * 1e3);
        assert!((e - 5.0).abs() < 1e-9);
        assert!((a.get(0).joint_err() - 32f64.sqrt()).abs() < 1e-12);
    }
}

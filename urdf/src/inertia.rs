//! Rigid-body inertia: the URDF `<inertial>` rules (what is physical), moving an inertia into
//! another frame, and merging rigidly joined bodies (parallel-axis theorem).

use nalgebra::{Matrix3, SymmetricEigen, Vector3};

use crate::transform::Frame;

/// Relative tolerance on the principal moments (positive semi-definite, triangle inequality),
/// for the round-off of values printed with few digits in real URDFs.
pub(crate) const TOLERANCE: f64 = 1e-9;

/// A body's mass, centre of mass and inertia about the centre of mass, in some frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Inertia {
    /// kg.
    pub mass: f64,
    /// m.
    pub com: Vector3<f64>,
    /// About the centre of mass, with the frame's axes, kg·m².
    pub about_com: Matrix3<f64>,
}

impl Inertia {
    /// Nothing: the identity of [`Inertia::merge`].
    pub const ZERO: Inertia = Inertia {
        mass: 0.0,
        com: Vector3::new(0.0, 0.0, 0.0),
        about_com: Matrix3::new(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),
    };

    /// The same body described in the parent frame of `frame` (this inertia is given in
    /// `frame`): the centre of mass is moved, the tensor rotated, R I Rᵀ.
    pub fn in_parent_of(&self, frame: &Frame) -> Inertia {
        let r = &frame.rotation;
        Inertia {
            mass: self.mass,
            com: r * self.com + frame.translation,
            about_com: r * self.about_com * r.transpose(),
        }
    }

    /// The rigid union of bodies given in one frame: total mass, mass-weighted centre of mass, and
    /// each tensor moved to the common centre by the parallel-axis theorem,
    /// I = Σ I_k + m_k (|d_k|² E − d_k d_kᵀ) with d_k = c_k − c. Massless parts (a frame) add
    /// nothing; the union of massless parts has its centre at the origin, as Pinocchio's.
    pub fn merge(parts: &[Inertia]) -> Inertia {
        let mass: f64 = parts.iter().map(|p| p.mass).sum();
        if mass == 0.0 {
            return Inertia {
                about_com: parts.iter().map(|p| p.about_com).sum(),
                ..Inertia::ZERO
            };
        }
        let com = parts.iter().map(|p| p.com * p.mass).sum::<Vector3<f64>>() / mass;
        let about_com = parts
            .iter()
            .map(|p| {
                let d = p.com - com;
                p.about_com + (Matrix3::identity() * d.norm_squared() - d * d.transpose()) * p.mass
            })
            .sum();
        Inertia {
            mass,
            com,
            about_com,
        }
    }

    pub fn is_finite(&self) -> bool {
        self.mass.is_finite()
            && self.com.iter().all(|v| v.is_finite())
            && self.about_com.iter().all(|v| v.is_finite())
    }
}

/// Checks a URDF `<mass value>` and `<inertia>` tensor (finite values): the mass is not negative,
/// a massless body has a zero tensor, and the principal moments λ1 ≤ λ2 ≤ λ3 are non-negative
/// and satisfy the triangle inequality λ1 + λ2 ≥ λ3, both to [`TOLERANCE`] relative to λ3.
/// Returns the reason of a refusal.
pub(crate) fn check(mass: f64, tensor: &Matrix3<f64>) -> Result<(), String> {
    if mass < 0.0 {
        return Err(format!("negative mass {mass} kg"));
    }
    let scale = tensor.abs().max();
    if scale == 0.0 {
        return Ok(());
    }
    if mass == 0.0 {
        return Err(format!(
            "zero mass with a nonzero inertia tensor {}; a massless frame has ixx = ixy = … = izz = 0",
            entries(tensor)
        ));
    }
    // Scaled to entries in [−1, 1]: no overflow, and a bounded iteration (None never happens
    // for a finite symmetric 3×3, but no input may hang or panic).
    let Some(eigen) = SymmetricEigen::try_new(tensor / scale, f64::EPSILON, 1000) else {
        return Err(format!(
            "the principal moments of {} could not be computed",
            entries(tensor)
        ));
    };
    let mut l: [f64; 3] = eigen.eigenvalues.into();
    l.sort_by(f64::total_cmp);
    let tol = TOLERANCE * l[2].abs();
    let moments = || {
        format!(
            "principal moments {:e}, {:e}, {:e} kg·m²",
            l[0] * scale,
            l[1] * scale,
            l[2] * scale
        )
    };
    if l[0] < -tol {
        return Err(format!(
            "the inertia tensor is not positive semi-definite ({})",
            moments()
        ));
    }
    if l[0] + l[1] < l[2] - tol {
        return Err(format!(
            "the inertia tensor violates the triangle inequality, the two smaller principal moments sum to less than the largest ({})",
            moments()
        ));
    }
    Ok(())
}

/// The least change of a tensor (finite, symmetric, of a body with mass) that makes it pass
/// [`check`]: about its principal axes, moments below 0 set to 0, then the two smaller raised
/// by the same amount until they sum to the largest. Returns the tensor and the principal
/// moments (ascending) before and after; `None` when it already passes or its moments cannot
/// be computed.
pub(crate) fn balance(tensor: &Matrix3<f64>) -> Option<(Matrix3<f64>, [f64; 3], [f64; 3])> {
    let scale = tensor.abs().max();
    if scale == 0.0 {
        return None;
    }
    let eigen = SymmetricEigen::try_new(tensor / scale, f64::EPSILON, 1000)?;
    let mut order = [0usize, 1, 2];
    order.sort_by(|&a, &b| eigen.eigenvalues[a].total_cmp(&eigen.eigenvalues[b]));
    let before: [f64; 3] = order.map(|k| eigen.eigenvalues[k] * scale);
    let mut after = before.map(|l| l.max(0.0));
    let short = after[2] - after[0] - after[1];
    if short > 0.0 {
        after[0] += short / 2.0;
        after[1] += short / 2.0;
    }
    let mut d = Matrix3::zeros();
    for (i, &k) in order.iter().enumerate() {
        d[(k, k)] = after[i];
    }
    let v = &eigen.eigenvectors;
    let repaired = v * d * v.transpose();
    Some((repaired, before, after))
}

fn entries(t: &Matrix3<f64>) -> String {
    format!(
        "(ixx {}, ixy {}, ixz {}, iyy {}, iyz {}, izz {})",
        t[(0, 0)],
        t[(0, 1)],
        t[(0, 2)],
        t[(1, 1)],
        t[(1, 2)],
        t[(2, 2)]
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    fn diag(a: f64, b: f64, c: f64) -> Matrix3<f64> {
        Matrix3::from_diagonal(&Vector3::new(a, b, c))
    }

    #[test]
    fn check_accepts_physical_bodies_and_names_the_reason_otherwise() {
        assert!(check(0.0, &Matrix3::zeros()).is_ok());
        assert!(check(2.0, &Matrix3::zeros()).is_ok(), "a point mass");
        assert!(check(1.0, &diag(0.0, 1.0, 1.0)).is_ok(), "a thin rod");
        // A rod whose axial moment came out of a CAD export as rounding (issue 25's sweep):
        // −10⁻²² against a trace of 0.02 kg·m² is far inside 10⁻⁹ of it.
        assert!(check(0.3, &diag(-1e-22, 0.01, 0.01)).is_ok(), "a 10⁻²² rod");
        assert!(
            check(0.3, &diag(-1e-9, 0.01, 0.01)).is_err(),
            "not rounding"
        );
        assert!(
            check(1.0, &diag(1.0, 1.0, 2.0 * (1.0 + 1e-10))).is_ok(),
            "round-off"
        );
        assert!(check(-1.0, &diag(1.0, 1.0, 1.0))
            .unwrap_err()
            .contains("negative mass"));
        assert!(check(0.0, &diag(0.0, 0.0, 1e-9))
            .unwrap_err()
            .contains("zero mass"));
        let triangle = check(1.0, &diag(1.0, 1.0, 2.1)).unwrap_err();
        assert!(triangle.contains("triangle"), "{triangle}");
        let indefinite = Matrix3::new(1.0, 2.0, 0.0, 2.0, 1.0, 0.0, 0.0, 0.0, 1.0);
        let psd = check(1.0, &indefinite).unwrap_err();
        assert!(psd.contains("positive semi-definite"), "{psd}");
        // Rotated tensors have the same principal moments.
        let r = crate::transform::rpy_matrix([0.4, -0.2, 1.3]);
        assert!(check(1.0, &(r * diag(0.1, 0.2, 0.3) * r.transpose())).is_ok());
        assert!(check(1.0, &(r * diag(0.1, 0.2, 0.31) * r.transpose())).is_err());
        assert!(check(1.0, &(diag(1.0, 1.0, 1.0) * 1e300)).is_ok());
    }

    #[test]
    fn merge_is_the_parallel_axis_theorem() {
        // Point masses 1 kg at x = ±1 and 2 kg at y = 2: centre (0, 1, 0); about it (y' = y − 1)
        // Ixx = Σ m (y'² + z²) = 1 + 1 + 2, Iyy = Σ m (x² + z²) = 2, Izz = Ixx + Iyy,
        // Ixy = −Σ m x y' = −(1·1·(−1) + 1·(−1)·(−1)) = 0.
        let point = |m: f64, c: [f64; 3]| Inertia {
            mass: m,
            com: c.into(),
            about_com: Matrix3::zeros(),
        };
        let merged = Inertia::merge(&[
            point(1.0, [1.0, 0.0, 0.0]),
            point(1.0, [-1.0, 0.0, 0.0]),
            point(2.0, [0.0, 2.0, 0.0]),
        ]);
        assert_eq!(merged.mass, 4.0);
        assert_eq!(merged.com, Vector3::new(0.0, 1.0, 0.0));
        assert!((merged.about_com - diag(4.0, 2.0, 6.0)).abs().max() < 1e-14);
        // Massless parts change nothing.
        let body = Inertia {
            mass: 3.0,
            com: Vector3::new(0.1, 0.2, 0.3),
            about_com: diag(0.1, 0.2, 0.25),
        };
        let merged = Inertia::merge(&[body, Inertia::ZERO]);
        assert_eq!(merged.mass, body.mass);
        assert!((merged.com - body.com).norm() < 1e-16);
        assert!((merged.about_com - body.about_com).abs().max() < 1e-16);
        assert_eq!(Inertia::merge(&[]), Inertia::ZERO);
    }

    #[test]
    fn moving_to_the_parent_rotates_the_tensor() {
        let body = Inertia {
            mass: 2.0,
            com: Vector3::new(1.0, 0.0, 0.0),
            about_com: diag(0.1, 0.2, 0.3),
        };
        // A quarter turn about z: x → y, so the moments about x and y swap.
        let frame = Frame::from_xyz_rpy([0.0, 0.0, 5.0], [0.0, 0.0, std::f64::consts::FRAC_PI_2]);
        let moved = body.in_parent_of(&frame);
        assert_eq!(moved.mass, 2.0);
        assert!((moved.com - Vector3::new(0.0, 1.0, 5.0)).norm() < 1e-15);
        assert!((moved.about_com - diag(0.2, 0.1, 0.3)).abs().max() < 1e-15);
    }
}

//! Rigid transforms: URDF `<origin xyz rpy>` and their composition.

use nalgebra::{Matrix3, Vector3};
use tvsmc_core::chain::Placement;

/// A child frame in its parent: a point with coordinates x in the child frame has coordinates
/// `rotation · x + translation` in the parent frame (as [`Placement`]).
#[derive(Clone, Copy, Debug, PartialEq)]
pub(crate) struct Frame {
    pub rotation: Matrix3<f64>,
    pub translation: Vector3<f64>,
}

impl Frame {
    pub const IDENTITY: Frame = Frame {
        rotation: Matrix3::new(1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0),
        translation: Vector3::new(0.0, 0.0, 0.0),
    };

    /// URDF `<origin xyz="…" rpy="…">`.
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Frame {
        Frame {
            rotation: rpy_matrix(rpy),
            translation: Vector3::from(xyz),
        }
    }

    /// `child` (given in this frame) in this frame's parent.
    pub fn then(&self, child: &Frame) -> Frame {
        Frame {
            rotation: self.rotation * child.rotation,
            translation: self.rotation * child.translation + self.translation,
        }
    }

    pub fn to_placement(self) -> Placement {
        let r = &self.rotation;
        Placement {
            rotation: std::array::from_fn(|i| std::array::from_fn(|j| r[(i, j)])),
            translation: self.translation.into(),
        }
    }
}

/// URDF's roll-pitch-yaw: fixed axes, roll about x, then pitch about y, then yaw about z,
/// R = Rz(yaw) · Ry(pitch) · Rx(roll).
pub(crate) fn rpy_matrix([roll, pitch, yaw]: [f64; 3]) -> Matrix3<f64> {
    let (sr, cr) = sin_cos(roll);
    let (sp, cp) = sin_cos(pitch);
    let (sy, cy) = sin_cos(yaw);
    Matrix3::new(
        cy * cp,
        cy * sp * sr - sy * cr,
        cy * sp * cr + sy * sr,
        sy * cp,
        sy * sp * sr + cy * cr,
        sy * sp * cr - cy * sr,
        -sp,
        cp * sr,
        cp * cr,
    )
}

/// sin and cos, exact (0 and ±1) at the angles that are a multiple of π/2 to double precision
/// (`1.5707963267948966` in a URDF means a quarter turn): f64 `cos(π/2)` is 6e-17, which would
/// leave terms in the generated code that are zero in the model.
fn sin_cos(angle: f64) -> (f64, f64) {
    use std::f64::consts::FRAC_PI_2;
    let quarters = (angle / FRAC_PI_2).round();
    if (angle - quarters * FRAC_PI_2).abs() <= 4.0 * f64::EPSILON * angle.abs().max(1.0) {
        match quarters.rem_euclid(4.0) as u8 {
            0 => (0.0, 1.0),
            1 => (1.0, 0.0),
            2 => (0.0, -1.0),
            _ => (-1.0, 0.0),
        }
    } else {
        angle.sin_cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn elementary(axis: usize, angle: f64) -> Matrix3<f64> {
        let mut a = Vector3::zeros();
        a[axis] = 1.0;
        *nalgebra::Rotation3::from_axis_angle(&nalgebra::Unit::new_normalize(a), angle).matrix()
    }

    #[test]
    fn quarter_turns_are_exact() {
        for (angle, expected) in [
            (0.0, (0.0, 1.0)),
            (FRAC_PI_2, (1.0, 0.0)),
            (-FRAC_PI_2, (-1.0, 0.0)),
            (2.0 * FRAC_PI_2, (0.0, -1.0)),
            (3.0 * FRAC_PI_2, (-1.0, 0.0)),
            // the value a URDF writes for π/2, as parsed
            ("1.5707963267948966".parse().unwrap(), (1.0, 0.0)),
        ] {
            assert_eq!(sin_cos(angle), expected, "angle {angle}");
        }
        // Not a quarter turn to double precision: the ordinary values.
        let near: f64 = "1.5707963".parse().unwrap();
        assert_eq!(sin_cos(near), near.sin_cos());
        assert!(sin_cos(near).1 > 2e-8);
    }

    #[test]
    fn rpy_is_fixed_axis_x_then_y_then_z() {
        // By hand: Rx(π/2) takes y to z and z to −y; Ry(π/2) takes z to x and x to −z. So
        // R e_x = Ry(e_x) = −z, R e_y = Ry(z) = x, R e_z = Ry(−y) = −y (columns).
        let r = rpy_matrix([FRAC_PI_2, FRAC_PI_2, 0.0]);
        let expected = Matrix3::new(0.0, 1.0, 0.0, 0.0, 0.0, -1.0, -1.0, 0.0, 0.0);
        assert!((r - expected).abs().max() < 1e-15, "{r}");
        let (roll, pitch, yaw) = (0.3, -1.1, 2.5);
        let product = elementary(2, yaw) * elementary(1, pitch) * elementary(0, roll);
        assert!((rpy_matrix([roll, pitch, yaw]) - product).abs().max() < 1e-15);
    }

    #[test]
    fn composition_applies_the_child_first() {
        let a = Frame::from_xyz_rpy([1.0, 0.0, 0.0], [0.0, 0.0, FRAC_PI_2]);
        let b = Frame::from_xyz_rpy([0.0, 2.0, 0.0], [0.0, 0.0, 0.0]);
        let ab = a.then(&b);
        // b's origin is 2 along a's y, which is the parent's −x: (1 − 2, 0, 0).
        assert!((ab.translation - Vector3::new(-1.0, 0.0, 0.0)).norm() < 1e-15);
        assert_eq!(ab.rotation, a.rotation);
        let p = ab.to_placement();
        assert_eq!(p.translation, [ab.translation[0], ab.translation[1], 0.0]);
        assert_eq!(p.rotation[0][1], ab.rotation[(0, 1)]);
    }
}

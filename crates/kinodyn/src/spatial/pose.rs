//! The pose of one frame in another, and how it carries spatial vectors between them.

use super::motion::{Force, Motion, angular, linear, spatial};
use nalgebra::{Matrix3, Matrix6, Rotation3, Vector3};

/// The pose of a child frame in its parent: x_parent = R x_child + p, with R the
/// child's axes written in the parent (a rotation matrix) and p its origin (m).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// R: the child's axes in the parent's coordinates.
    pub rotation: Matrix3<f64>,
    /// p: the child's origin in the parent's coordinates (m).
    pub translation: Vector3<f64>,
}

impl Pose {
    /// The identity: the child frame is the parent frame.
    pub fn identity() -> Self {
        Pose {
            rotation: Matrix3::identity(),
            translation: Vector3::zeros(),
        }
    }

    /// The pose of URDF's `<origin xyz rpy>`: R = R_z(yaw) R_y(pitch) R_x(roll), rotations
    /// about the parent's fixed axes (rad), and p = xyz (m).
    pub fn from_xyz_rpy(xyz: [f64; 3], rpy: [f64; 3]) -> Self {
        Pose {
            rotation: rpy_matrix(rpy),
            translation: Vector3::from(xyz),
        }
    }

    /// The pose of a rotation by `angle` (rad) about the unit `axis`, in place.
    pub fn rotation_about(axis: &Vector3<f64>, angle: f64) -> Self {
        let r = Rotation3::from_axis_angle(&nalgebra::Unit::new_unchecked(*axis), angle);
        Pose {
            rotation: *r.matrix(),
            translation: Vector3::zeros(),
        }
    }

    /// The pose of a translation by `p` (m).
    pub fn translation_by(p: Vector3<f64>) -> Self {
        Pose {
            rotation: Matrix3::identity(),
            translation: p,
        }
    }

    /// self ∘ child: the pose in self's parent of a frame whose pose in self's child is
    /// `child`.
    pub fn compose(&self, child: &Pose) -> Pose {
        Pose {
            rotation: self.rotation * child.rotation,
            translation: self.rotation * child.translation + self.translation,
        }
    }

    /// A parent-frame motion written in the child frame (Featherstone's X m):
    /// ω_c = Rᵀω, v_c = Rᵀ(v − p × ω).
    pub fn motion_to_child(&self, m: &Motion) -> Motion {
        let rt = self.rotation.transpose();
        let (w, v) = (angular(m), linear(m));
        spatial(&(rt * w), &(rt * (v - self.translation.cross(&w))))
    }

    /// A child-frame force written in the parent frame (Featherstone's Xᵀ f):
    /// f_p = R f, n_p = R n + p × R f.
    pub fn force_to_parent(&self, f: &Force) -> Force {
        let (n, f) = (self.rotation * angular(f), self.rotation * linear(f));
        spatial(&(n + self.translation.cross(&f)), &f)
    }

    /// The 6 × 6 motion transform X from parent to child coordinates:
    /// `X = [Rᵀ, 0; −Rᵀ p×, Rᵀ]` (p× the matrix of x ↦ p × x), so that X m = [`Pose::motion_to_child`] and Xᵀ f =
    /// [`Pose::force_to_parent`].
    pub fn motion_matrix(&self) -> Matrix6<f64> {
        let rt = self.rotation.transpose();
        let lower = -rt * skew(&self.translation);
        let mut x = Matrix6::zeros();
        x.fixed_view_mut::<3, 3>(0, 0).copy_from(&rt);
        x.fixed_view_mut::<3, 3>(3, 0).copy_from(&lower);
        x.fixed_view_mut::<3, 3>(3, 3).copy_from(&rt);
        x
    }
}

/// R_z(yaw) R_y(pitch) R_x(roll) of URDF's rpy = (roll, pitch, yaw), rad.
pub(crate) fn rpy_matrix(rpy: [f64; 3]) -> Matrix3<f64> {
    *Rotation3::from_euler_angles(rpy[0], rpy[1], rpy[2]).matrix()
}

/// a×, the matrix of b ↦ a × b.
pub(crate) fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a[2], a[1], a[2], 0.0, -a[0], -a[1], a[0], 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rpy_is_yaw_pitch_roll_about_fixed_axes() {
        let (r, p, y) = (0.3, -0.7, 1.1);
        let rx = Rotation3::from_axis_angle(&Vector3::x_axis(), r);
        let ry = Rotation3::from_axis_angle(&Vector3::y_axis(), p);
        let rz = Rotation3::from_axis_angle(&Vector3::z_axis(), y);
        let expected = (rz * ry * rx).into_inner();
        assert!((rpy_matrix([r, p, y]) - expected).norm() < 1e-15);
    }

    #[test]
    fn the_matrix_and_the_maps_agree() {
        let pose = Pose::from_xyz_rpy([0.1, -0.4, 0.25], [0.2, 0.5, -1.3]);
        let m = Motion::new(0.3, -1.2, 0.7, 2.0, 0.1, -0.4);
        let f = Force::new(1.5, 0.2, -0.8, -0.3, 0.4, 2.2);
        let x = pose.motion_matrix();
        assert!((x * m - pose.motion_to_child(&m)).norm() < 1e-14);
        assert!((x.transpose() * f - pose.force_to_parent(&f)).norm() < 1e-14);
        // Power is frame-independent: f_c · m_c = f_p · m_p.
        let f_child = f;
        let power_child = f_child.dot(&pose.motion_to_child(&m));
        let power_parent = pose.force_to_parent(&f_child).dot(&m);
        assert!((power_child - power_parent).abs() < 1e-14);
    }
}

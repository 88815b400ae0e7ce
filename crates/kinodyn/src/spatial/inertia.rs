//! The spatial inertia of a rigid body (Featherstone 2008, §2.13).

use super::motion::{Force, Motion, angular, linear, spatial};
use super::pose::skew;
use nalgebra::{Matrix3, Matrix6, Vector3};

/// A rigid body's mass m (kg), its centre of mass c (m) and its rotational inertia I_c
/// about c (kg m²), all in the body's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RigidInertia {
    /// m (kg).
    pub mass: f64,
    /// c, the centre of mass in the body frame (m).
    pub com: Vector3<f64>,
    /// I_c, the rotational inertia about c in the body frame's axes (kg m²).
    pub inertia_com: Matrix3<f64>,
}

impl RigidInertia {
    /// The body of mass `mass` with centre of mass `com` and rotational inertia
    /// `inertia_com` about it.
    pub fn new(mass: f64, com: Vector3<f64>, inertia_com: Matrix3<f64>) -> Self {
        RigidInertia {
            mass,
            com,
            inertia_com,
        }
    }

    /// A body with no mass (a frame only).
    pub fn zero() -> Self {
        RigidInertia::new(0.0, Vector3::zeros(), Matrix3::zeros())
    }

    /// URDF's `<inertial>`: mass, the pose (xyz, rpy) of the inertia frame in the body
    /// frame and the tensor (ixx, ixy, ixz, iyy, iyz, izz) in the inertia frame's axes;
    /// rotated into the body's axes, I_c = R I Rᵀ.
    pub fn from_urdf(mass: f64, xyz: [f64; 3], rpy: [f64; 3], tensor: [f64; 6]) -> Self {
        let [ixx, ixy, ixz, iyy, iyz, izz] = tensor;
        let i = Matrix3::new(ixx, ixy, ixz, ixy, iyy, iyz, ixz, iyz, izz);
        let r = super::pose::rpy_matrix(rpy);
        RigidInertia::new(mass, Vector3::from(xyz), r * i * r.transpose())
    }

    /// The sum of two bodies rigidly joined, both written in this body's frame
    /// (`other` already carried into it): masses add, the centre of mass is the
    /// mass-weighted mean, and each rotational inertia moves to it by Steiner's theorem.
    pub fn merged(&self, other: &RigidInertia) -> RigidInertia {
        let mass = self.mass + other.mass;
        if mass == 0.0 {
            return RigidInertia::zero();
        }
        let com = (self.com * self.mass + other.com * other.mass) / mass;
        let steiner = |b: &RigidInertia| {
            let d = skew(&(b.com - com));
            b.inertia_com + d * d.transpose() * b.mass
        };
        RigidInertia::new(mass, com, steiner(self) + steiner(other))
    }

    /// The body seen from a parent frame in which the body frame has rotation `r` and
    /// origin `p`: c ↦ R c + p, I_c ↦ R I_c Rᵀ.
    pub fn in_parent(&self, r: &Matrix3<f64>, p: &Vector3<f64>) -> RigidInertia {
        RigidInertia::new(
            self.mass,
            r * self.com + p,
            r * self.inertia_com * r.transpose(),
        )
    }

    /// The 6 × 6 spatial inertia about the frame's origin:
    /// `[I_c + m c× c×ᵀ, m c×; m c×ᵀ, m 1]`, with c× the matrix of x ↦ c × x.
    pub fn matrix(&self) -> Matrix6<f64> {
        let c = skew(&self.com);
        let m = self.mass;
        let mut out = Matrix6::zeros();
        out.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(self.inertia_com + c * c.transpose() * m));
        out.fixed_view_mut::<3, 3>(0, 3).copy_from(&(c * m));
        out.fixed_view_mut::<3, 3>(3, 0)
            .copy_from(&(c.transpose() * m));
        out.fixed_view_mut::<3, 3>(3, 3)
            .copy_from(&(Matrix3::identity() * m));
        out
    }

    /// The momentum h = I m of the body moving with m = (ω, v): with v_c = v + ω × c the
    /// velocity of the centre of mass, h = (I_c ω + c × m v_c, m v_c) (N m s, N s).
    pub fn momentum(&self, m: &Motion) -> Force {
        let (w, v) = (angular(m), linear(m));
        let v_com = v - self.com.cross(&w);
        let linear_momentum = v_com * self.mass;
        spatial(
            &(self.inertia_com * w + self.com.cross(&linear_momentum)),
            &linear_momentum,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn momentum_is_the_matrix_times_the_motion() {
        let body = RigidInertia::from_urdf(
            1.7,
            [0.1, -0.2, 0.3],
            [0.4, -0.1, 0.9],
            [0.05, 0.001, -0.002, 0.04, 0.003, 0.03],
        );
        let m = Motion::new(0.3, -1.2, 0.7, 2.0, 0.1, -0.4);
        assert!((body.matrix() * m - body.momentum(&m)).norm() < 1e-14);
        // Kinetic energy ½ mᵀ I m equals ½ m |v_c|² + ½ ωᵀ I_c ω.
        let w = angular(&m);
        let v_com = linear(&m) + w.cross(&body.com);
        let t = 0.5 * body.mass * v_com.norm_squared() + 0.5 * w.dot(&(body.inertia_com * w));
        assert!((0.5 * m.dot(&(body.matrix() * m)) - t).abs() < 1e-14);
    }

    #[test]
    fn merging_keeps_the_spatial_inertia_additive() {
        let a = RigidInertia::from_urdf(
            1.0,
            [0.1, 0.0, 0.2],
            [0.0, 0.3, 0.0],
            [0.1, 0.0, 0.0, 0.2, 0.0, 0.3],
        );
        let b = RigidInertia::from_urdf(
            2.5,
            [-0.3, 0.4, 0.0],
            [0.5, 0.0, -0.2],
            [0.04, 0.01, 0.0, 0.05, -0.01, 0.06],
        );
        let sum = a.merged(&b);
        assert!((sum.matrix() - (a.matrix() + b.matrix())).norm() < 1e-13);
    }
}

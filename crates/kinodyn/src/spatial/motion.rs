//! Spatial motion and force vectors and their cross products (Featherstone 2008, §2).

use nalgebra::{Vector3, Vector6};

/// A spatial motion vector m = (ω, v): angular velocity ω (rad/s) and the velocity v
/// (m/s) of the body-fixed point at the origin of the frame it is written in (or the
/// derivatives of both, for an acceleration).
pub type Motion = Vector6<f64>;

/// A spatial force vector f = (n, f): the moment n (N m) about the origin of the frame
/// it is written in, and the force f (N).
pub type Force = Vector6<f64>;

/// The angular part (first three entries).
pub(crate) fn angular(m: &Vector6<f64>) -> Vector3<f64> {
    Vector3::new(m[0], m[1], m[2])
}

/// The linear part (last three entries).
pub(crate) fn linear(m: &Vector6<f64>) -> Vector3<f64> {
    Vector3::new(m[3], m[4], m[5])
}

/// The spatial vector (a, l): angular part a, linear part l.
pub(crate) fn spatial(a: &Vector3<f64>, l: &Vector3<f64>) -> Vector6<f64> {
    Vector6::new(a[0], a[1], a[2], l[0], l[1], l[2])
}

/// The motion cross product m × m₂ = (ω × ω₂, ω × v₂ + v × ω₂): the rate of change of
/// m₂ seen from a frame moving with m.
pub(crate) fn cross_motion(m: &Motion, m2: &Motion) -> Motion {
    let (w, v) = (angular(m), linear(m));
    let (w2, v2) = (angular(m2), linear(m2));
    spatial(&w.cross(&w2), &(w.cross(&v2) + v.cross(&w2)))
}

/// The force cross product m ×* f = (ω × n + v × f, ω × f).
pub(crate) fn cross_force(m: &Motion, f: &Force) -> Force {
    let (w, v) = (angular(m), linear(m));
    let (n, f) = (angular(f), linear(f));
    spatial(&(w.cross(&n) + v.cross(&f)), &w.cross(&f))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_force_cross_product_is_minus_the_dual_of_the_motion_cross_product() {
        // (m ×* f) · m₂ = −f · (m × m₂) for all m, m₂, f (Featherstone eq. 2.31).
        let m = Motion::new(0.3, -1.2, 0.7, 2.0, 0.1, -0.4);
        let m2 = Motion::new(-0.5, 0.9, 1.1, 0.2, -1.7, 0.6);
        let f = Force::new(1.5, 0.2, -0.8, -0.3, 0.4, 2.2);
        let lhs = cross_force(&m, &f).dot(&m2);
        let rhs = -f.dot(&cross_motion(&m, &m2));
        assert!((lhs - rhs).abs() < 1e-14, "{lhs} vs {rhs}");
        assert!(cross_motion(&m, &m).norm() < 1e-15);
    }
}

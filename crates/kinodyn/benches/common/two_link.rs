//! The planar 2-link arm of the lecture's Example 2 (angles from the downward
//! vertical), written by hand: the reference right-hand side for benchmarks.
//!
//! M(q) q̈ + b(q, q̇) = τ with
//! M11 = m1 lc1² + m2 (l1² + lc2² + 2 l1 lc2 cos q2) + I1 + I2,
//! M12 = m2 (lc2² + l1 lc2 cos q2) + I2, M22 = m2 lc2² + I2, h = m2 l1 lc2 sin q2,
//! b1 = −h (2 q̇1 q̇2 + q̇2²) + (m1 lc1 + m2 l1) g sin q1 + m2 lc2 g sin(q1 + q2),
//! b2 = h q̇1² + m2 lc2 g sin(q1 + q2).
//! State x = (q1, q2, q̇1, q̇2); ẋ = (q̇, M⁻¹(τ − b)) by the 2×2 inverse.

#![allow(dead_code)]

/// Link parameters: masses [kg], lengths [m], inertias about the centres [kg m²],
/// gravity [m/s²].
#[derive(Clone, Copy, Debug)]
pub struct TwoLink {
    pub m1: f64,
    pub m2: f64,
    pub l1: f64,
    pub lc1: f64,
    pub lc2: f64,
    pub i1: f64,
    pub i2: f64,
    pub g: f64,
}

/// The peers' case: uniform rods l = 1, lc = 0.5, m = 1, I = 1/12, g = 9.81.
pub const RODS: TwoLink = TwoLink {
    m1: 1.0,
    m2: 1.0,
    l1: 1.0,
    lc1: 0.5,
    lc2: 0.5,
    i1: 1.0 / 12.0,
    i2: 1.0 / 12.0,
    g: 9.81,
};

impl TwoLink {
    /// dx = ẋ at x with joint torques τ = u.
    #[inline]
    pub fn rhs(&self, x: &[f64], u: &[f64], dx: &mut [f64]) {
        let p = self;
        let (q1, q2, q1d, q2d) = (x[0], x[1], x[2], x[3]);
        let (s2, c2) = q2.sin_cos();
        let s1 = q1.sin();
        let s12 = (q1 + q2).sin();
        let m11 = p.m1 * p.lc1 * p.lc1
            + p.m2 * (p.l1 * p.l1 + p.lc2 * p.lc2 + 2.0 * p.l1 * p.lc2 * c2)
            + p.i1
            + p.i2;
        let m12 = p.m2 * (p.lc2 * p.lc2 + p.l1 * p.lc2 * c2) + p.i2;
        let m22 = p.m2 * p.lc2 * p.lc2 + p.i2;
        let h = p.m2 * p.l1 * p.lc2 * s2;
        let b1 = -h * (2.0 * q1d * q2d + q2d * q2d)
            + (p.m1 * p.lc1 + p.m2 * p.l1) * p.g * s1
            + p.m2 * p.lc2 * p.g * s12;
        let b2 = h * q1d * q1d + p.m2 * p.lc2 * p.g * s12;
        let (r1, r2) = (u[0] - b1, u[1] - b2);
        let det = m11 * m22 - m12 * m12;
        dx[0] = q1d;
        dx[1] = q2d;
        dx[2] = (m22 * r1 - m12 * r2) / det;
        dx[3] = (m11 * r2 - m12 * r1) / det;
    }

    /// E = ½ q̇ᵀ M q̇ + V, V = −(m1 lc1 + m2 l1) g cos q1 − m2 lc2 g cos(q1 + q2) [J].
    pub fn energy(&self, x: &[f64]) -> f64 {
        let p = self;
        let (q1, q2, q1d, q2d) = (x[0], x[1], x[2], x[3]);
        let c2 = q2.cos();
        let m11 = p.m1 * p.lc1 * p.lc1
            + p.m2 * (p.l1 * p.l1 + p.lc2 * p.lc2 + 2.0 * p.l1 * p.lc2 * c2)
            + p.i1
            + p.i2;
        let m12 = p.m2 * (p.lc2 * p.lc2 + p.l1 * p.lc2 * c2) + p.i2;
        let m22 = p.m2 * p.lc2 * p.lc2 + p.i2;
        let t = 0.5 * (m11 * q1d * q1d + 2.0 * m12 * q1d * q2d + m22 * q2d * q2d);
        let v =
            -(p.m1 * p.lc1 + p.m2 * p.l1) * p.g * q1.cos() - p.m2 * p.lc2 * p.g * (q1 + q2).cos();
        t + v
    }
}

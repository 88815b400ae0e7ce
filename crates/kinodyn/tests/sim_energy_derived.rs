//! The derived 2-link arm (`planar_2link`, compiled from its model file) run with
//! u = 0 by DOPRI5 at rtol = atol = 1e-10 over 10 s: the total energy, evaluated by
//! the lecture's closed form (not by the compiled energy tape), drifts by less than
//! 1e-8 relative.

use kinodyn::compiled::DynamicSystem;
use kinodyn::model::Model;
use kinodyn::sim::{Dopri5Options, Input, Method, Options, Status, simulate};
use std::f64::consts::FRAC_PI_4;

/// E = ½ q̇ᵀM(q)q̇ + V(q) (J) with the lecture's M and V for the file's parameters
/// (l1 = 1, lc1 = lc2 = 0.5, m1 = m2 = 1, I1 = I2 = 1/12, g = 9.81).
fn closed_form_energy(x: &[f64]) -> f64 {
    let (l1, lc1, lc2, m1, m2, i1, i2, g) = (1.0, 0.5, 0.5, 1.0, 1.0, 1.0 / 12.0, 1.0 / 12.0, 9.81);
    let c2 = x[1].cos();
    let m11 = m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * c2) + i1 + i2;
    let m12 = m2 * (lc2 * lc2 + l1 * lc2 * c2) + i2;
    let m22 = m2 * lc2 * lc2 + i2;
    let (v1, v2) = (x[2], x[3]);
    let t = 0.5 * (m11 * v1 * v1 + 2.0 * m12 * v1 * v2 + m22 * v2 * v2);
    let v = -(m1 * lc1 + m2 * l1) * g * x[0].cos() - m2 * lc2 * g * (x[0] + x[1]).cos();
    t + v
}

#[test]
fn derived_arm_keeps_its_energy_to_1e_8_relative() {
    let arm = DynamicSystem::from_model(&Model::load("planar_2link").unwrap()).unwrap();
    let method = Method::Dopri5(Dopri5Options {
        rtol: 1e-10,
        atol: 1e-10,
        ..Default::default()
    });
    let x0 = [FRAC_PI_4, 0.0, 0.0, 0.0];
    let traj = simulate(
        &arm,
        &mut Input::constant(&[0.0, 0.0]),
        &x0,
        &Options::new(0.0, 10.0, method),
    )
    .unwrap();
    assert_eq!(traj.status, Status::Finished);
    let e0 = closed_form_energy(&x0);
    assert!((e0 - (-2.0 * 9.81 * FRAC_PI_4.cos())).abs() < 1e-12);
    // the compiled energy diagnostic agrees with the closed form along the path
    let recorded = traj.energy.as_ref().unwrap();
    let mut drift: f64 = 0.0;
    for (k, x) in traj.x.iter().enumerate() {
        let e = closed_form_energy(x);
        assert!((recorded[k] - e).abs() < 1e-12 * e0.abs(), "step {k}");
        drift = drift.max((e - e0).abs() / e0.abs());
    }
    assert!(drift < 1e-8, "relative energy drift {drift:e}");
    // the arm really swings: the elbow leaves zero and q1 passes the vertical
    let (min_q1, max_q2) = traj.x.iter().fold((f64::MAX, 0.0f64), |(a, b), x| {
        (a.min(x[0]), b.max(x[1].abs()))
    });
    assert!(min_q1 < -0.5 && max_q2 > 0.1, "{min_q1} {max_q2}");
}

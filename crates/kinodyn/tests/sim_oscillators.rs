//! DOPRI5 on k uncoupled harmonic oscillators q̈ᵢ = −ωᵢ² qᵢ (n = 2k states),
//! against the closed form qᵢ = cos ωᵢt, q̇ᵢ = −ωᵢ sin ωᵢt: for every n the
//! integrator is compiled for (n ≤ 8) and beyond it (any n).

use kinodyn::sim::{Dopri5Options, FnSystem, Input, Method, Options, Status, simulate};

fn omega(i: usize) -> f64 {
    1.0 + 0.37 * i as f64
}

fn max_error(k: usize, tol: f64) -> f64 {
    let sys = FnSystem::new(2 * k, 0, |_t, x: &[f64], _u: &[f64], dx: &mut [f64]| {
        for i in 0..x.len() / 2 {
            dx[2 * i] = x[2 * i + 1];
            dx[2 * i + 1] = -omega(i) * omega(i) * x[2 * i];
        }
    });
    let x0: Vec<f64> = (0..2 * k)
        .map(|j| if j % 2 == 0 { 1.0 } else { 0.0 })
        .collect();
    let method = Method::Dopri5(Dopri5Options {
        rtol: tol,
        atol: tol,
        ..Default::default()
    });
    let traj = simulate(
        &sys,
        &mut Input::constant(&[]),
        &x0,
        &Options::new(0.0, 5.0, method),
    )
    .unwrap();
    assert_eq!(traj.status, Status::Finished);
    let mut worst = 0.0f64;
    for (&t, x) in traj.t.iter().zip(&traj.x) {
        for i in 0..k {
            let w = omega(i);
            worst = worst.max((x[2 * i] - (w * t).cos()).abs());
            worst = worst.max((x[2 * i + 1] + w * (w * t).sin()).abs());
        }
    }
    worst
}

#[test]
fn every_state_dimension_follows_the_closed_form() {
    for k in 1..=7 {
        let err = max_error(k, 1e-10);
        assert!(err < 1e-8, "n = {}: error {err:.2e}", 2 * k);
    }
}

#[test]
fn the_error_follows_the_tolerance_beyond_eight_states() {
    // n = 12: three decades tighter in tolerance, more than one decade smaller in error
    let (loose, tight) = (max_error(6, 1e-6), max_error(6, 1e-9));
    assert!(
        loose > 10.0 * tight && tight < 1e-7,
        "{loose:.2e} {tight:.2e}"
    );
}

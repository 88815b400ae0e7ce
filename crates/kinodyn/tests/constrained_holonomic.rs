//! A holonomic constraint in the multiplier and reduced forms: the pendulum as a
//! point mass in the plane with h = x² + y² − l² = 0
//! (`tests/data/constrained/point_pendulum.toml`), against the built-in `pendulum`
//! (one angle φ, m l² φ̈ + m g l sin φ = τ), with x = l sin φ, y = −l cos φ.

use kinodyn::compiled::{Baumgarte, DynamicSystem, MultiplierSystem, ReducedSystem};
use kinodyn::model::Model;
use kinodyn::sim::{
    Dopri5Options, Input, Method, Options, Output, Status, System, Trajectory, simulate,
};

const L: f64 = 1.0;

fn point_pendulum() -> Model {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/constrained/point_pendulum.toml"
    );
    Model::load(path).unwrap()
}

fn run(sys: &impl System, u: f64, x0: &[f64], method: Method) -> Trajectory {
    let opts = Options::new(0.0, 5.0, method).with_output(Output::Every(0.25));
    let traj = simulate(sys, &mut Input::constant(&[u]), x0, &opts).unwrap();
    assert_eq!(traj.status, Status::Finished);
    traj
}

fn tight() -> Method {
    Method::Dopri5(Dopri5Options {
        rtol: 1e-11,
        atol: 1e-12,
        ..Default::default()
    })
}

#[test]
fn multiplier_and_reduced_forms_follow_the_one_angle_pendulum() {
    let (phi0, w0, tau) = (0.8f64, -0.5, 0.3);
    let angle = run(
        &DynamicSystem::from_model(&Model::load("pendulum").unwrap()).unwrap(),
        tau,
        &[phi0, w0],
        tight(),
    );
    let m = point_pendulum();
    let cart = |phi: f64, w: f64| {
        [
            L * phi.sin(),
            -L * phi.cos(),
            L * phi.cos() * w,
            L * phi.sin() * w,
        ]
    };
    let mult = MultiplierSystem::from_model(&m, Baumgarte::default()).unwrap();
    let p = run(&mult, tau, &cart(phi0, w0), tight());
    let reduced = ReducedSystem::from_model(&m).unwrap();
    let xy = cart(phi0, w0);
    let r = run(&reduced, tau, &[xy[0], xy[1], w0], tight());
    for ((a, xp), xr) in angle.x.iter().zip(&p.x).zip(&r.x) {
        let want = cart(a[0], a[1]);
        for i in 0..4 {
            assert!((xp[i] - want[i]).abs() < 1e-7, "{xp:?} vs {want:?}");
        }
        for i in 0..2 {
            assert!((xr[i] - want[i]).abs() < 1e-7, "{xr:?} vs {want:?}");
        }
        assert!((xr[2] - a[1]).abs() < 1e-7);
    }
    for traj in [&p, &r] {
        let res = traj.constraint_residual.as_ref().unwrap();
        assert!(res.iter().all(|e| *e < 1e-8), "{res:?}");
    }
}

#[test]
fn the_free_pendulum_keeps_its_energy_and_the_rod_its_length() {
    let m = point_pendulum();
    let (phi0, g) = (1.2f64, 9.81);
    let x0 = [L * phi0.sin(), -L * phi0.cos(), 0.0, 0.0];
    let e0 = -g * L * phi0.cos();
    let mult = MultiplierSystem::from_model(&m, Baumgarte::default()).unwrap();
    let traj = run(&mult, 0.0, &x0, tight());
    for e in traj.energy.as_ref().unwrap() {
        assert!((e - e0).abs() < 1e-8, "{e} vs {e0}");
    }
    // The rod's tension: at the lowest point of the swing from phi0, the multiplier
    // force A λ = 2(x, y) λ balances gravity and the centripetal force,
    // |2 y λ| = m g + m v²/l with v² = 2 g l (1 − cos phi0).
    let (mut qdd, mut lambda) = ([0.0; 2], [0.0; 1]);
    let v = (2.0 * g * L * (1.0 - phi0.cos())).sqrt();
    mult.solve(&[0.0, -L, v, 0.0], &[0.0], &mut qdd, &mut lambda)
        .unwrap();
    assert!(
        ((2.0 * L * lambda[0]).abs() - (g + v * v / L)).abs() < 1e-12,
        "{lambda:?}"
    );
    assert!(
        (qdd[1] - v * v / L).abs() < 1e-12 && qdd[0].abs() < 1e-12,
        "{qdd:?}"
    );
}

#[test]
fn a_stretched_rod_returns_to_its_length_only_with_baumgarte() {
    // Start 1 % off the circle, at rest: with c̈ + 2αċ + β²c = 0 the error
    // c = h(q) decays; without it c̈ = 0 keeps it.
    let m = point_pendulum();
    let x0 = [0.0, -1.01 * L, 0.0, 0.0];
    let on = MultiplierSystem::from_model(&m, Baumgarte::default()).unwrap();
    let off = MultiplierSystem::from_model(&m, Baumgarte::OFF).unwrap();
    let h0 = 1.01f64.powi(2) - 1.0;
    assert!((on.residual(&x0) - h0).abs() < 1e-15);
    let last = |t: &Trajectory| *t.constraint_residual.as_ref().unwrap().last().unwrap();
    let (with, without) = (
        last(&run(&on, 0.0, &x0, tight())),
        last(&run(&off, 0.0, &x0, tight())),
    );
    assert!(with < 1e-9, "{with}");
    assert!((without - h0).abs() < 1e-9, "{without}");
}

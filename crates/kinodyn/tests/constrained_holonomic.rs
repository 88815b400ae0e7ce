//! A holonomic constraint in the multiplier and reduced forms: the pendulum as a
//! point mass in the plane with h = x² + y² − l² = 0
//! (`tests/data/constrained/point_pendulum.toml`), against the built-in `pendulum`
//! (one angle φ, m l² φ̈ + m g l sin φ = τ), with x = l sin φ, y = −l cos φ; and the
//! closed four-bar linkage in the reduced form, through a zero crank angle.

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

/// The four-bar linkage (`tests/data/constrained/four_bar.toml`): crank θ₁ (l1),
/// coupler θ₂ (l2), rocker θ₃ (l3), ground l0, closed by
/// Φ(q) = (l1 cos θ₁ + l2 cos θ₂ − l3 cos θ₃ − l0, l1 sin θ₁ + l2 sin θ₂ − l3 sin θ₃).
const FOUR_BAR: [f64; 4] = [1.0, 0.4, 1.2, 0.8];

fn loop_closure(q: &[f64]) -> [f64; 2] {
    let [l0, l1, l2, l3] = FOUR_BAR;
    [
        l1 * q[0].cos() + l2 * q[1].cos() - l3 * q[2].cos() - l0,
        l1 * q[0].sin() + l2 * q[1].sin() - l3 * q[2].sin(),
    ]
}

/// (θ₂, θ₃) closing the loop at the crank angle `theta1`, by Newton's method on Φ,
/// continued from the closed configuration (1, 0.3228931474826042,
/// 1.1122632475813838) in crank steps of 0.05 rad.
fn closed_at(theta1: f64) -> [f64; 3] {
    let [_, _, l2, l3] = FOUR_BAR;
    let mut q = [1.0, 0.3228931474826042, 1.1122632475813838];
    let steps = ((theta1 - q[0]).abs() / 0.05).ceil() as usize;
    let start = q[0];
    for k in 1..=steps {
        q[0] = start + (theta1 - start) * k as f64 / steps as f64;
        for _ in 0..50 {
            let f = loop_closure(&q);
            // ∂Φ/∂(θ₂, θ₃) = [[−l2 sin θ₂, l3 sin θ₃], [l2 cos θ₂, −l3 cos θ₃]]
            let (a, b) = (-l2 * q[1].sin(), l3 * q[2].sin());
            let (c, d) = (l2 * q[1].cos(), -l3 * q[2].cos());
            let det = a * d - b * c;
            q[1] -= (d * f[0] - b * f[1]) / det;
            q[2] -= (-c * f[0] + a * f[1]) / det;
        }
    }
    let f = loop_closure(&q);
    assert!(f[0].abs() < 1e-14 && f[1].abs() < 1e-14, "{f:?}");
    q
}

#[test]
fn the_reduced_four_bar_runs_through_a_zero_crank_angle_with_the_loop_closed() {
    let model = Model::load(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/constrained/four_bar.toml"
    ))
    .unwrap();
    let reduced = ReducedSystem::from_model(&model).unwrap();
    // start at θ₁ = −0.3 on the loop, the crank turning at θ̇₁ = 4 rad/s (v scaled
    // by the first entry of G's column), unforced
    let q = closed_at(-0.3);
    let mut qdot = [0.0; 3];
    reduced.qdot(&[q[0], q[1], q[2], 1.0], &mut qdot);
    assert!(qdot[0].abs() > 0.1, "θ̇₁ per unit v: {}", qdot[0]);
    let x0 = [q[0], q[1], q[2], 4.0 / qdot[0]];
    let opts = Options::new(0.0, 0.5, tight()).with_output(Output::Every(0.01));
    let traj = simulate(&reduced, &mut Input::constant(&[0.0]), &x0, &opts).unwrap();
    assert_eq!(traj.status, Status::Finished);
    let theta1: Vec<f64> = traj.x.iter().map(|x| x[0]).collect();
    let (lo, hi) = theta1
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), t| {
            (a.min(*t), b.max(*t))
        });
    assert!(
        lo < -0.25 && hi > 0.25,
        "θ₁ in [{lo}, {hi}]: it must cross 0"
    );
    // the loop stays closed and, with no input or force, the energy E = ½vᵀMv + V
    // (gravity only) is conserved
    let e0 = reduced.energy(&x0).unwrap();
    for x in traj.x.iter() {
        let phi = loop_closure(x);
        assert!(
            phi[0].abs() < 1e-8 && phi[1].abs() < 1e-8,
            "Φ = {phi:?} at {x:?}"
        );
        let e = reduced.energy(x).unwrap();
        assert!(
            (e - e0).abs() < 1e-8 * e0.abs().max(1.0),
            "E = {e}, E(0) = {e0}"
        );
    }
}

//! The dynamic unicycle of Lecture 2, Example 4, run in its three forms: reduced
//! (q̇ = Gv, M v̇ = B u with M = diag(m, J), B = I), pseudo-accelerations, and
//! multipliers (K q̈ = Aλ + S u, Baumgarte). Checked against the closed form of the
//! reduced model (v = v₀ + u₁t/m, ω = ω₀ + u₂t/J), against each other, against the
//! symbolic λ of the reduction, and against the energy balance dE/dt = vᵀBu.

use kinodyn::compiled::{Baumgarte, MultiplierSystem, PseudoAccelerationSystem, ReducedSystem};
use kinodyn::constrained_dynamics::ConstrainedDynamics;
use kinodyn::model::Model;
use kinodyn::sim::{Dopri5Options, Input, Method, Options, Output, Status, System, simulate};
use kinodyn_sym::eval;

const MASS: f64 = 1.0; // the model's m (kg)
const INERTIA: f64 = 0.1; // the model's J (kg m²)

fn model() -> Model {
    Model::load("unicycle_dynamic").unwrap()
}

fn tight() -> Method {
    Method::Dopri5(Dopri5Options {
        rtol: 1e-11,
        atol: 1e-12,
        ..Default::default()
    })
}

fn run(
    sys: &impl System,
    u: &[f64],
    x0: &[f64],
    tf: f64,
    method: Method,
) -> kinodyn::sim::Trajectory {
    let opts = Options::new(0.0, tf, method).with_output(Output::Every(0.5));
    let traj = simulate(sys, &mut Input::constant(u), x0, &opts).unwrap();
    assert_eq!(traj.status, Status::Finished);
    traj
}

/// x(t), y(t) of the reduced model with u₂ = 0: θ = θ₀ + ωt, v = v₀ + at,
/// ∫ (v₀ + as) cos θ ds and ∫ (v₀ + as) sin θ ds by parts.
fn straight_accelerating(t: f64, v0: f64, w: f64, a: f64) -> [f64; 5] {
    let th = w * t;
    let v = v0 + a * t;
    let x = v * th.sin() / w + a * th.cos() / w / w - a / w / w;
    let y = -v * th.cos() / w + a * th.sin() / w / w + v0 / w;
    [x, y, th, v, w]
}

#[test]
fn reduced_form_follows_the_closed_form_with_u2_zero() {
    let sys = ReducedSystem::from_model(&model()).unwrap();
    let (v0, w, u1) = (1.0, 0.5, 0.3);
    let traj = run(&sys, &[u1, 0.0], &[0.0, 0.0, 0.0, v0, w], 10.0, tight());
    for (t, x) in traj.t.iter().zip(&traj.x) {
        let want = straight_accelerating(*t, v0, w, u1 / MASS);
        for i in 0..5 {
            assert!(
                (x[i] - want[i]).abs() < 1e-8,
                "t = {t}, x[{i}] = {} vs {}",
                x[i],
                want[i]
            );
        }
    }
    // q̇ = Gv satisfies the constraint by construction.
    let residual = traj.constraint_residual.as_ref().unwrap();
    assert!(residual.iter().all(|r| *r < 1e-12), "{residual:?}");
}

/// Composite Simpson of f over [0, t] with `n` (even) intervals.
fn simpson(f: impl Fn(f64) -> f64, t: f64, n: usize) -> f64 {
    let h = t / n as f64;
    let mut s = f(0.0) + f(t);
    for i in 1..n {
        s += f(i as f64 * h) * if i % 2 == 1 { 4.0 } else { 2.0 };
    }
    s * h / 3.0
}

#[test]
fn reduced_form_follows_the_closed_form_with_both_inputs() {
    // v = v0 + u1 t/m, ω = ω0 + u2 t/J, θ = ω0 t + u2 t²/(2J); x, y by quadrature.
    let sys = ReducedSystem::from_model(&model()).unwrap();
    let (v0, w0, u) = (1.0, -0.4, [0.25, 0.02]);
    let traj = run(&sys, &u, &[0.0, 0.0, 0.0, v0, w0], 6.0, tight());
    let v = |s: f64| v0 + u[0] * s / MASS;
    let th = |s: f64| w0 * s + 0.5 * u[1] * s * s / INERTIA;
    for (t, x) in traj.t.iter().zip(&traj.x) {
        let t = *t;
        let want = [
            simpson(|s| v(s) * th(s).cos(), t, 4000),
            simpson(|s| v(s) * th(s).sin(), t, 4000),
            th(t),
            v(t),
            w0 + u[1] * t / INERTIA,
        ];
        for i in 0..5 {
            assert!(
                (x[i] - want[i]).abs() < 1e-8,
                "t = {t}, x[{i}] = {} vs {}",
                x[i],
                want[i]
            );
        }
    }
}

fn qdot_of(x: &[f64]) -> [f64; 6] {
    // (q, v) → (q, G(q)v)
    [x[0], x[1], x[2], x[3] * x[2].cos(), x[3] * x[2].sin(), x[4]]
}

#[test]
fn multiplier_form_with_baumgarte_agrees_with_the_reduced_form() {
    let m = model();
    let reduced = ReducedSystem::from_model(&m).unwrap();
    let mult = MultiplierSystem::from_model(&m, Baumgarte::default()).unwrap();
    let u = [0.25, 0.02];
    let x0 = [0.3, -0.2, 0.7, 1.0, -0.4];
    let r = run(&reduced, &u, &x0, 10.0, tight());
    let p = run(&mult, &u, &qdot_of(&x0), 10.0, tight());
    assert_eq!(r.t, p.t);
    for (xr, xp) in r.x.iter().zip(&p.x) {
        let want = qdot_of(xr);
        for i in 0..6 {
            assert!((xp[i] - want[i]).abs() < 1e-6, "{xp:?} vs {want:?}");
        }
    }
    let residual = p.constraint_residual.as_ref().unwrap();
    assert!(residual.iter().all(|e| *e < 1e-6), "{residual:?}");
}

#[test]
fn baumgarte_removes_a_velocity_error_that_persists_without_it() {
    // Start with a sideways slip of 1e-3 m/s: e = aᵀq̇ = sin θ ẋ − cos θ ẏ ≠ 0.
    // Without stabilisation ė = 0 exactly, so the slip stays; with α it decays as
    // e^{−2αt}.
    let m = model();
    let th = 0.7f64;
    let slip = 1e-3;
    let x0 = [
        0.0,
        0.0,
        th,
        th.cos() + slip * th.sin(),
        th.sin() - slip * th.cos(),
        0.3,
    ];
    let u = [0.1, 0.0];
    let on = MultiplierSystem::from_model(&m, Baumgarte::default()).unwrap();
    let off = MultiplierSystem::from_model(&m, Baumgarte::OFF).unwrap();
    assert!((on.residual(&x0) - slip).abs() < 1e-15);
    let a = run(&on, &u, &x0, 10.0, tight());
    let b = run(&off, &u, &x0, 10.0, tight());
    let last =
        |t: &kinodyn::sim::Trajectory| *t.constraint_residual.as_ref().unwrap().last().unwrap();
    let (with, without) = (last(&a), last(&b));
    assert!(without > 0.9 * slip, "without Baumgarte: {without}");
    assert!(with < 1e-9, "with Baumgarte: {with}");
    assert!(with * 100.0 < without);
    // After 1 s the error has decayed like e^{−2α}: α = 10 s⁻¹.
    let i1 = a.t.iter().position(|t| (*t - 1.0).abs() < 1e-12).unwrap();
    let e1 = a.constraint_residual.as_ref().unwrap()[i1];
    assert!(
        (e1 / slip - (-20.0f64).exp()).abs() < 1e-6 + 0.05 * (-20.0f64).exp(),
        "{e1}"
    );
}

#[test]
fn integration_error_drifts_without_baumgarte_on_a_long_horizon() {
    // A consistent start, a coarse RK4 step: the residual grows with the local
    // errors when nothing corrects it, and stays at the level of one step's error
    // with Baumgarte.
    let m = model();
    let x0 = qdot_of(&[0.0, 0.0, 0.0, 1.0, 2.0]);
    let u = [0.0, 0.3];
    let rk4 = Method::Rk4 { dt: 0.05 };
    let on = MultiplierSystem::from_model(&m, Baumgarte::critical(5.0)).unwrap();
    let off = MultiplierSystem::from_model(&m, Baumgarte::OFF).unwrap();
    let worst = |t: &kinodyn::sim::Trajectory| {
        t.constraint_residual
            .as_ref()
            .unwrap()
            .iter()
            .copied()
            .fold(0.0, f64::max)
    };
    let (with, without) = (
        worst(&run(&on, &u, &x0, 40.0, rk4)),
        worst(&run(&off, &u, &x0, 40.0, rk4)),
    );
    assert!(with * 100.0 < without, "with {with}, without {without}");
}

#[test]
fn multipliers_match_the_symbolic_lambda_of_the_reduction() {
    let m = model();
    let c = ConstrainedDynamics::from_model(&m).unwrap();
    let lambda = c.multipliers().unwrap();
    let sys = MultiplierSystem::from_model(&m, Baumgarte::default()).unwrap();
    for (q, v, u) in [
        ([0.1, -0.3, 0.937], [0.464, -1.4126], [-1.6262, 0.6746]),
        ([2.0, 1.0, -2.5], [3.0, 0.5], [0.0, 0.0]),
        ([0.0, 0.0, 0.0], [0.0, 1.0], [1.0, -1.0]),
    ] {
        let x = qdot_of(&[q[0], q[1], q[2], v[0], v[1]]);
        let (mut qdd, mut l) = ([0.0; 3], [0.0; 1]);
        sys.solve(&x, &u, &mut qdd, &mut l).unwrap();
        let mut at: Vec<(&str, f64)> = vec![("m", MASS), ("J", INERTIA)];
        at.extend([
            ("x", q[0]),
            ("y", q[1]),
            ("theta", q[2]),
            ("v", v[0]),
            ("omega", v[1]),
        ]);
        at.extend([("u1", u[0]), ("u2", u[1])]);
        let want = eval(&lambda[0], at.as_slice()).unwrap();
        assert!((l[0] - want).abs() < 1e-12, "{} vs {want}", l[0]);
        // And the closed form: the side force keeps the wheel on its arc, λ = −m v ω.
        assert!((l[0] + MASS * v[0] * v[1]).abs() < 1e-12);
        // q̈ = G v̇ + Ġ v with v̇ = (u1/m, u2/J), Ġv = (−v ω sin θ, v ω cos θ, 0).
        let (vd, wd) = (u[0] / MASS, u[1] / INERTIA);
        let th = q[2];
        let want_qdd = [
            vd * th.cos() - v[0] * v[1] * th.sin(),
            vd * th.sin() + v[0] * v[1] * th.cos(),
            wd,
        ];
        for i in 0..3 {
            assert!(
                (qdd[i] - want_qdd[i]).abs() < 1e-12,
                "{qdd:?} vs {want_qdd:?}"
            );
        }
    }
}

#[test]
fn energy_is_conserved_without_inputs_and_balances_the_input_power() {
    let m = model();
    let x0 = [0.0, 0.0, 0.4, 1.2, -0.7];
    let e0 = 0.5 * (MASS * 1.2f64.powi(2) + INERTIA * 0.7f64.powi(2));
    let reduced = ReducedSystem::from_model(&m).unwrap();
    let mult = MultiplierSystem::from_model(&m, Baumgarte::default()).unwrap();
    for traj in [
        run(&reduced, &[0.0, 0.0], &x0, 10.0, tight()),
        run(&mult, &[0.0, 0.0], &qdot_of(&x0), 10.0, tight()),
    ] {
        for e in traj.energy.as_ref().unwrap() {
            assert!((e - e0).abs() < 1e-9, "{e} vs {e0}");
        }
    }
    // With constant u: E(t) − E(0) = ∫ vᵀB u = u1 ∫v + u2 ∫ω, v and ω linear in t.
    let u = [0.2, -0.01];
    let traj = run(&reduced, &u, &x0, 10.0, tight());
    for (t, e) in traj.t.iter().zip(traj.energy.as_ref().unwrap()) {
        let int_v = 1.2 * t + 0.5 * u[0] / MASS * t * t;
        let int_w = -0.7 * t + 0.5 * u[1] / INERTIA * t * t;
        let want = e0 + u[0] * int_v + u[1] * int_w;
        assert!((e - want).abs() < 1e-8, "t = {t}: {e} vs {want}");
    }
}

#[test]
fn pseudo_accelerations_are_realised_by_u_equal_b_inverse_of_m_a_plus_b() {
    let m = model();
    let pseudo = PseudoAccelerationSystem::from_model(&m).unwrap();
    let reduced = ReducedSystem::from_model(&m).unwrap();
    assert_eq!(pseudo.state_names(), reduced.state_names());
    for (x, a) in [
        ([0.1, 0.2, 0.3, 1.0, -2.0], [0.5, 0.25]),
        ([-1.0, 3.0, -2.2, -0.3, 0.0], [-1.5, 4.0]),
    ] {
        let mut u = [0.0; 2];
        pseudo.realising_input(&x, &a, &mut u).unwrap();
        assert!((u[0] - MASS * a[0]).abs() < 1e-14 && (u[1] - INERTIA * a[1]).abs() < 1e-14);
        let (mut d1, mut d2) = ([0.0; 5], [0.0; 5]);
        reduced.rhs(0.0, &x, &u, &mut d1).unwrap();
        pseudo.rhs(0.0, &x, &a, &mut d2).unwrap();
        for i in 0..5 {
            assert!((d1[i] - d2[i]).abs() < 1e-14, "{d1:?} vs {d2:?}");
        }
        assert!((d2[3] - a[0]).abs() < 1e-15 && (d2[4] - a[1]).abs() < 1e-15);
    }
}

#[test]
fn state_and_input_names_follow_the_model() {
    let m = model();
    let mult = MultiplierSystem::from_model(&m, Baumgarte::default()).unwrap();
    assert_eq!(mult.input_names(), ["u1", "u2"]);
    assert_eq!(mult.dim(), 6);
    let reduced = ReducedSystem::from_model(&m).unwrap();
    assert_eq!(reduced.input_names(), ["u1", "u2"]);
    assert_eq!(reduced.dim(), 5);
    // A model that is not constrained is refused with a typed error.
    let e = ReducedSystem::from_model(&Model::load("pendulum").unwrap()).unwrap_err();
    assert!(e.to_string().contains("pendulum"), "{e}");
}

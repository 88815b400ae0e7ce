//! Linearisation and Kalman rank of hand-written control forms: pendulum, cart-pole,
//! and the two-link arm actuated at joint 1 only, upright; A checked against finite
//! differences of f, accessibility against the linear rank.

use kinodyn::analysis::analyze_drift;
use kinodyn::lie::linearization::kalman_rank;
use kinodyn::lie::{ControlSystem, linearize};
use kinodyn_sym::{Expr, Symbol, eval, parse};
use rustc_hash::FxHashMap;
use std::f64::consts::PI;

mod analysis_support;
use analysis_support::{arm_joint1_only, arm_parameters};

fn s(n: &str) -> Symbol {
    Symbol::new(n)
}
fn p(e: &str) -> Expr {
    parse(e).unwrap_or_else(|err| panic!("{e}: {err}"))
}
fn binding(pairs: &[(&str, f64)]) -> FxHashMap<Symbol, f64> {
    pairs.iter().map(|(n, v)| (s(n), *v)).collect()
}

/// ∂(f + gu)/∂x by central differences at `at`.
fn finite_difference_a(sys: &ControlSystem, at: &FxHashMap<Symbol, f64>) -> Vec<Vec<f64>> {
    let rhs = sys.rhs();
    let h = 1e-6;
    let n = sys.state.len();
    let mut a = vec![vec![0.0; n]; n];
    for (j, x) in sys.state.iter().enumerate() {
        let (mut plus, mut minus) = (at.clone(), at.clone());
        *plus.get_mut(x).unwrap() += h;
        *minus.get_mut(x).unwrap() -= h;
        for i in 0..n {
            a[i][j] = (eval(&rhs[i], &plus).unwrap() - eval(&rhs[i], &minus).unwrap()) / (2.0 * h);
        }
    }
    a
}

fn assert_close(a: &[Vec<f64>], b: &[Vec<f64>], tol: f64) {
    for (ra, rb) in a.iter().zip(b) {
        for (x, y) in ra.iter().zip(rb) {
            assert!((x - y).abs() < tol * (1.0 + y.abs()), "{x} vs {y}");
        }
    }
}

fn pendulum() -> ControlSystem {
    // m l² q̈ + m g l sin q = τ, q from the downward vertical.
    ControlSystem::new(
        vec![s("q"), s("q_dot")],
        vec![s("tau")],
        vec![p("q_dot"), p("-g/l*sin(q)")],
        vec![vec![p("0")], vec![p("1/(m*l^2)")]],
    )
}

#[test]
fn pendulum_down_and_up() {
    let sys = pendulum();
    let (g, l, m) = (9.81, 0.7, 1.3);
    for (q0, sign) in [(0.0, -1.0), (PI, 1.0)] {
        let at = binding(&[
            ("q", q0),
            ("q_dot", 0.0),
            ("tau", 0.0),
            ("g", g),
            ("l", l),
            ("m", m),
        ]);
        let lin = linearize(&sys, &at).unwrap();
        assert_close(&lin.a, &[vec![0.0, 1.0], vec![sign * g / l, 0.0]], 1e-12);
        assert_close(&lin.b, &[vec![0.0], vec![1.0 / (m * l * l)]], 1e-12);
        assert!(lin.equilibrium && lin.controllable && lin.rank == 2);
    }
    // Away from an equilibrium the point is flagged.
    let at = binding(&[
        ("q", 1.0),
        ("q_dot", 0.0),
        ("tau", 0.0),
        ("g", g),
        ("l", l),
        ("m", m),
    ]);
    assert!(!linearize(&sys, &at).unwrap().equilibrium);
}

fn cart_pole() -> ControlSystem {
    // Cart x, pole angle θ from the downward vertical, point mass mp at distance L:
    // M = [[mc + mp, mp L cos θ], [mp L cos θ, mp L²]],
    // b = (−mp L sin θ θ̇², mp g L sin θ), B = (1, 0); M⁻¹ = adj(M)/det(M).
    let det = "((mc + mp)*mp*L^2 - (mp*L*cos(theta))^2)";
    let r1 = "F + mp*L*sin(theta)*theta_dot^2";
    let r2 = "(-mp*g*L*sin(theta))";
    let xdd = format!("(mp*L^2*({r1}) - mp*L*cos(theta)*{r2})/{det}");
    let tdd = format!("(-mp*L*cos(theta)*({r1}) + (mc + mp)*{r2})/{det}");
    // split into drift (F = 0) and input parts
    let f_x = xdd.replace("F + ", "");
    let f_t = tdd.replace("F + ", "");
    ControlSystem::new(
        vec![s("x"), s("theta"), s("x_dot"), s("theta_dot")],
        vec![s("F")],
        vec![p("x_dot"), p("theta_dot"), p(&f_x), p(&f_t)],
        vec![
            vec![p("0")],
            vec![p("0")],
            vec![p(&format!("mp*L^2/{det}"))],
            vec![p(&format!("-mp*L*cos(theta)/{det}"))],
        ],
    )
}

#[test]
fn cart_pole_upright_is_controllable() {
    let sys = cart_pole();
    let (mc, mp, l, g) = (1.0, 0.1, 0.5, 9.81);
    let at = binding(&[
        ("x", 0.3),
        ("theta", PI),
        ("x_dot", 0.0),
        ("theta_dot", 0.0),
        ("F", 0.0),
        ("mc", mc),
        ("mp", mp),
        ("L", l),
        ("g", g),
    ]);
    let lin = linearize(&sys, &at).unwrap();
    assert!(lin.equilibrium);
    assert_close(&lin.a, &finite_difference_a(&sys, &at), 1e-6);
    // Textbook closed form at the top: ẍ = (mp g/mc) δθ, δθ̈ = ((mc + mp) g/(mc L)) δθ.
    assert!((lin.a[2][1] - mp * g / mc).abs() < 1e-12);
    assert!((lin.a[3][1] - (mc + mp) * g / (mc * l)).abs() < 1e-12);
    assert_eq!(lin.rank, 4);
    assert!(lin.controllable);
}

#[test]
fn two_link_arm_actuated_at_joint_1_is_controllable_upright() {
    let sys = arm_joint1_only();
    let mut pairs = arm_parameters();
    pairs.extend([
        ("q1", PI),
        ("q2", 0.0),
        ("q1_dot", 0.0),
        ("q2_dot", 0.0),
        ("tau1", 0.0),
    ]);
    let at = binding(&pairs);
    let lin = linearize(&sys, &at).unwrap();
    assert!(lin.equilibrium, "residual {}", lin.residual);
    assert_close(&lin.a, &finite_difference_a(&sys, &at), 1e-6);
    // The upper blocks are [0, I]: the state is (q, q̇).
    assert_eq!(lin.a[0], [0.0, 0.0, 1.0, 0.0]);
    assert_eq!(lin.a[1], [0.0, 0.0, 0.0, 1.0]);
    assert_eq!(lin.rank, 4);
    assert!(lin.controllable);
    // The accessibility algebra has full rank too (linear controllability implies it).
    let params: FxHashMap<Symbol, f64> = binding(&arm_parameters());
    let d = analyze_drift(sys, &params, Some(&at)).unwrap();
    assert!(d.accessible);
    assert_eq!(d.accessibility.at_point.unwrap().rank, 4);
    assert!(d.linearization.unwrap().controllable);
}

#[test]
fn one_torque_on_two_identical_oscillators_is_not_controllable() {
    // ẍ₁ = −x₁ + u, ẍ₂ = −x₂ + u: x₁ − x₂ is not steerable. Kalman rank 2.
    let a = vec![
        vec![0.0, 0.0, 1.0, 0.0],
        vec![0.0, 0.0, 0.0, 1.0],
        vec![-1.0, 0.0, 0.0, 0.0],
        vec![0.0, -1.0, 0.0, 0.0],
    ];
    let b = vec![vec![0.0], vec![0.0], vec![1.0], vec![1.0]];
    assert_eq!(kalman_rank(&a, &b), 2);
    // Symbolically, and not accessible either: the algebra of {Ax, B} is
    // span{Ax, B, AB}, of rank 3 at generic x.
    let sys = ControlSystem::new(
        vec![s("x1"), s("x2"), s("v1"), s("v2")],
        vec![s("u")],
        vec![p("v1"), p("v2"), p("-x1"), p("-x2")],
        vec![vec![p("0")], vec![p("0")], vec![p("1")], vec![p("1")]],
    );
    let at = binding(&[
        ("x1", 0.0),
        ("x2", 0.0),
        ("v1", 0.0),
        ("v2", 0.0),
        ("u", 0.0),
    ]);
    let lin = linearize(&sys, &at).unwrap();
    assert_eq!((lin.rank, lin.controllable), (2, false));
    let d = analyze_drift(sys, &FxHashMap::default(), None).unwrap();
    assert!(!d.accessible);
    // span{Ax, B, AB} at a generic x: rank K + 1 = 3 < 4.
    assert_eq!(d.accessibility.dimension(), 3);
}

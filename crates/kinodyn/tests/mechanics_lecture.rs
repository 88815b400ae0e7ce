//! The Euler-Lagrange equations of the lecture's examples against their printed forms
//! (Example 2, the 2-link arm; Example 3, the boat; Example 4, the dynamic unicycle),
//! decided exactly in normal form.

mod mechanics_support;

use kinodyn::mechanics::{
    EquationsOfMotion, MechanicsError, control_form, equations_of_motion, explicit_inverse,
};
use kinodyn::model::{Model, ModelKind};
use kinodyn_sym::{Expr, equivalent, parse};
use mechanics_support::{Rng, bindings, ev, ev_mat};

fn p(s: &str) -> Expr {
    parse(s).unwrap()
}

fn assert_matrix(got: &[Vec<Expr>], want: &[&[&str]], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: rows");
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert_eq!(g.len(), w.len(), "{what}: row {i}");
        for (j, (g, w)) in g.iter().zip(w.iter()).enumerate() {
            assert!(equivalent(g, &p(w)), "{what}[{i}][{j}] = {g}, expected {w}");
        }
    }
}

fn assert_vector(got: &[Expr], want: &[&str], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: length");
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(equivalent(g, &p(w)), "{what}[{i}] = {g}, expected {w}");
    }
}

const ARM_M: [&[&str]; 2] = [
    &[
        "m1*lc1^2 + m2*(l1^2 + lc2^2 + 2*l1*lc2*cos(q2)) + I1 + I2",
        "m2*(lc2^2 + l1*lc2*cos(q2)) + I2",
    ],
    &["m2*(lc2^2 + l1*lc2*cos(q2)) + I2", "m2*lc2^2 + I2"],
];
const H: &str = "(m2*l1*lc2*sin(q2))";

fn arm_b() -> [String; 2] {
    [
        format!(
            "-{H}*(2*q1_dot*q2_dot + q2_dot^2) + (m1*lc1 + m2*l1)*g*sin(q1) + m2*lc2*g*sin(q1+q2)"
        ),
        format!("{H}*q1_dot^2 + m2*lc2*g*sin(q1+q2)"),
    ]
}

fn check_arm(eom: &EquationsOfMotion, what: &str) {
    assert_matrix(&eom.mass_matrix, &ARM_M, &format!("{what} M"));
    let b = arm_b();
    assert_vector(&eom.b, &[&b[0], &b[1]], &format!("{what} b"));
    let c0 = format!("-{H}*q2_dot");
    let c1 = format!("-{H}*(q1_dot + q2_dot)");
    let c2 = format!("{H}*q1_dot");
    assert_matrix(
        &eom.coriolis,
        &[&[&c0, &c1], &[&c2, "0"]],
        &format!("{what} C"),
    );
    assert_vector(
        &eom.gravity,
        &[
            "(m1*lc1 + m2*l1)*g*sin(q1) + m2*lc2*g*sin(q1+q2)",
            "m2*lc2*g*sin(q1+q2)",
        ],
        &format!("{what} gravity"),
    );
}

#[test]
fn two_link_arm_from_its_mass_matrix() {
    let model = Model::load("planar_2link").unwrap();
    let eom = equations_of_motion(&model).unwrap();
    assert_eq!(eom.kind, ModelKind::Dynamic);
    check_arm(&eom, "planar_2link");
    assert_matrix(&eom.input_matrix, &[&["1", "0"], &["0", "1"]], "B");
    let joint1 = equations_of_motion(&model.with_variant("joint1_only").unwrap()).unwrap();
    assert_matrix(
        &joint1.input_matrix,
        &[&["1", "0"], &["0", "0"]],
        "B joint1_only",
    );
}

#[test]
fn two_link_arm_from_bodies() {
    let eom = equations_of_motion(&Model::load("acrobot").unwrap()).unwrap();
    check_arm(&eom, "acrobot");
    assert_matrix(&eom.input_matrix, &[&["0"], &["1"]], "B");
    assert!(equivalent(
        &eom.potential,
        &p("-(m1*lc1 + m2*l1)*g*cos(q1) - m2*lc2*g*cos(q1 + q2)")
    ));
}

#[test]
fn two_link_kinetic_energy_is_half_qdot_m_qdot() {
    let eom = equations_of_motion(&Model::load("planar_2link").unwrap()).unwrap();
    let t = format!(
        "(({})*q1_dot^2 + 2*({})*q1_dot*q2_dot + ({})*q2_dot^2)/2",
        ARM_M[0][0], ARM_M[0][1], ARM_M[1][1]
    );
    assert!(equivalent(&eom.kinetic_energy, &p(&t)));
}

#[test]
fn boat_drag_and_thrust() {
    let eom = equations_of_motion(&Model::load("boat").unwrap()).unwrap();
    assert_matrix(
        &eom.mass_matrix,
        &[&["m", "0", "0"], &["0", "m", "0"], &["0", "0", "J"]],
        "boat M",
    );
    // b = R D Rᵀ q̇ with R the rotation by theta and D = diag(d1, d2, d3).
    let (c, s) = (p("cos(theta)"), p("sin(theta)"));
    let z = Expr::zero();
    let one = Expr::one();
    let r = [
        [c.clone(), -&s, z.clone()],
        [s.clone(), c.clone(), z.clone()],
        [z.clone(), z.clone(), one],
    ];
    let d = [p("d1"), p("d2"), p("d3")];
    let qd = [p("x_dot"), p("y_dot"), p("theta_dot")];
    let rt_qd: Vec<Expr> = (0..3)
        .map(|k| Expr::add_all((0..3).map(|j| r[j][k].clone() * qd[j].clone())))
        .collect();
    for i in 0..3 {
        let want = Expr::add_all((0..3).map(|k| r[i][k].clone() * d[k].clone() * rt_qd[k].clone()));
        assert!(equivalent(&eom.b[i], &want), "boat b[{i}] = {}", eom.b[i]);
        assert!(equivalent(&eom.external[i], &-want));
    }
    assert_matrix(
        &eom.input_matrix,
        &[
            &["cos(theta)", "cos(theta)"],
            &["sin(theta)", "sin(theta)"],
            &["-r", "r"],
        ],
        "boat B",
    );
    assert_matrix(&eom.coriolis, &[&["0"; 3], &["0"; 3], &["0"; 3]], "boat C");
}

#[test]
fn boat_quadratic_drag_goes_through_the_tree_derivative() {
    // |·|³ is outside the normal form's class: f_ext = −∂R/∂q̇ by the tree route,
    // checked against central differences of R.
    let model = Model::load("boat")
        .unwrap()
        .with_variant("quadratic_drag")
        .unwrap();
    let eom = equations_of_motion(&model).unwrap();
    let r = model.dissipation().unwrap().clone();
    let mut rng = Rng(7);
    for _ in 0..10 {
        let x: Vec<f64> = (0..6).map(|_| rng.uniform(-2.0, 2.0)).collect();
        for i in 0..3 {
            let h = 1e-6;
            let (mut xp, mut xm) = (x.clone(), x.clone());
            xp[3 + i] += h;
            xm[3 + i] -= h;
            let fd = -(ev(&r, &bindings(&model, &eom, &xp, &[]))
                - ev(&r, &bindings(&model, &eom, &xm, &[])))
                / (2.0 * h);
            let got = ev(&eom.external[i], &bindings(&model, &eom, &x, &[]));
            assert!((got - fd).abs() < 1e-6 * (1.0 + fd.abs()), "{got} vs {fd}");
        }
    }
}

#[test]
fn dynamic_unicycle_keeps_k_and_s_unreduced() {
    let eom = equations_of_motion(&Model::load("unicycle_dynamic").unwrap()).unwrap();
    assert_eq!(eom.kind, ModelKind::NonholonomicDynamic);
    assert_matrix(
        &eom.mass_matrix,
        &[&["m", "0", "0"], &["0", "m", "0"], &["0", "0", "J"]],
        "K",
    );
    assert_vector(&eom.b, &["0", "0", "0"], "n");
    assert_matrix(
        &eom.input_matrix,
        &[&["cos(theta)", "0"], &["sin(theta)", "0"], &["0", "1"]],
        "S",
    );
}

#[test]
fn cart_pole_closed_form() {
    let eom = equations_of_motion(&Model::load("cart_pole").unwrap()).unwrap();
    assert_matrix(
        &eom.mass_matrix,
        &[
            &["mc + mp", "mp*lc*cos(theta)"],
            &["mp*lc*cos(theta)", "mp*lc^2 + Ip"],
        ],
        "cart-pole M",
    );
    assert_vector(
        &eom.b,
        &["-mp*lc*sin(theta)*theta_dot^2", "mp*g*lc*sin(theta)"],
        "cart-pole b",
    );
}

#[test]
fn kinematic_model_has_no_equations_of_motion() {
    let err = equations_of_motion(&Model::load("unicycle").unwrap()).unwrap_err();
    let MechanicsError::WrongKind(w) = &err else {
        panic!("{err}")
    };
    assert_eq!(
        (w.model.as_str(), w.kind),
        ("unicycle", ModelKind::Kinematic)
    );
}

#[test]
fn explicit_inverse_of_the_arm() {
    let eom = equations_of_motion(&Model::load("planar_2link").unwrap()).unwrap();
    let inv = explicit_inverse(&eom.mass_matrix).unwrap();
    // M · M⁻¹ = I exactly.
    for i in 0..2 {
        for j in 0..2 {
            let prod =
                Expr::add_all((0..2).map(|k| eom.mass_matrix[i][k].clone() * inv[k][j].clone()));
            let want = if i == j { Expr::one() } else { Expr::zero() };
            assert!(equivalent(&prod, &want), "(M M⁻¹)[{i}][{j}] = {prod}");
        }
    }
    let chain4 = Model::from_str(&mechanics_support::chain::chain_toml(4), "c4.toml").unwrap();
    let e4 = equations_of_motion(&chain4).unwrap();
    assert_eq!(
        explicit_inverse(&e4.mass_matrix).unwrap_err(),
        MechanicsError::InverseTooLarge { n: 4 }
    );
    let singular = [vec![p("a"), p("a")], vec![p("a"), p("a")]];
    assert_eq!(
        explicit_inverse(&singular).unwrap_err(),
        MechanicsError::SingularMatrix
    );
}

#[test]
fn explicit_control_form_solves_the_dynamics() {
    // f = (q̇, −M⁻¹b), g = (0, M⁻¹B): M·f_lower + b = 0 and M·g_lower = B, numerically.
    let model = Model::load("planar_2link").unwrap();
    let eom = equations_of_motion(&model).unwrap();
    let cf = control_form(&eom);
    assert_eq!(cf.state.len(), 4);
    let ex = cf.explicit().unwrap();
    let mut rng = Rng(3);
    for _ in 0..10 {
        let x: Vec<f64> = (0..4).map(|_| rng.uniform(-3.0, 3.0)).collect();
        let bnd = bindings(&model, &eom, &x, &[]);
        let m = ev_mat(&eom.mass_matrix, &bnd);
        let b: Vec<f64> = eom.b.iter().map(|e| ev(e, &bnd)).collect();
        let bm = ev_mat(&eom.input_matrix, &bnd);
        let f: Vec<f64> = ex.f.iter().map(|e| ev(e, &bnd)).collect();
        let g = ev_mat(&ex.g, &bnd);
        for i in 0..2 {
            assert!((f[i] - x[2 + i]).abs() < 1e-14);
            let r: f64 = (0..2).map(|j| m[i][j] * f[2 + j]).sum::<f64>() + b[i];
            assert!(r.abs() < 1e-9 * (1.0 + b[i].abs()), "M f + b = {r}");
            for c in 0..2 {
                assert_eq!(g[i][c], 0.0);
                let r: f64 = (0..2).map(|j| m[i][j] * g[2 + j][c]).sum::<f64>() - bm[i][c];
                assert!(r.abs() < 1e-12, "M g − B = {r}");
            }
        }
    }
}

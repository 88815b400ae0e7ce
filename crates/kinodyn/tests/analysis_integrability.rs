//! Integrability of single constraints (exact with h, integrable with a factor,
//! nonholonomic), counts of partly integrable sets from model files, and AᵀG = 0 for
//! derived feasible directions.

use kinodyn::analysis::analyze;
use kinodyn::constraints::ConstraintClass;
use kinodyn::constraints::feasible_directions::{check_feasible_directions, feasible_directions};
use kinodyn::constraints::integrability::classify;
use kinodyn::lie::generic_rank::SamplePoints;
use kinodyn::model::Model;
use kinodyn_sym::{Expr, Symbol, diff, eval, normal, parse};
use proptest::prelude::*;
use rustc_hash::FxHashMap;

fn syms(names: &[&str]) -> Vec<Symbol> {
    names.iter().map(|s| Symbol::new(s)).collect()
}
fn row(items: &[&str]) -> Vec<Expr> {
    items.iter().map(|s| parse(s).unwrap()).collect()
}

/// h − h_true is constant: equal differences at two points.
fn same_up_to_constant(h: &Expr, h_true: &str, vars: &[&str]) {
    let t = parse(h_true).unwrap();
    let p1: Vec<(&str, f64)> = vars.iter().map(|v| (*v, 0.37)).collect();
    let p2: Vec<(&str, f64)> = vars
        .iter()
        .enumerate()
        .map(|(i, v)| (*v, -0.8 + 0.45 * i as f64))
        .collect();
    let d = |p: &[(&str, f64)]| eval(h, p).unwrap() - eval(&t, p).unwrap();
    assert!(
        (d(&p1) - d(&p2)).abs() < 1e-12,
        "h = {h}, expected {h_true} + c"
    );
}

/// h from its gradient a = ∇h_true (computed by diff, an independent route to a).
fn recover(h_true: &str, vars: &[&str], params: &[&str]) {
    let q = syms(vars);
    let t = parse(h_true).unwrap();
    let a: Vec<Expr> = q.iter().map(|x| diff(&t, *x)).collect();
    let r = classify(&a, &q);
    assert_eq!(r.class, ConstraintClass::Exact, "{h_true}");
    let h = r.h.unwrap_or_else(|| panic!("no h found for {h_true}"));
    let all: Vec<&str> = vars.iter().chain(params).copied().collect();
    same_up_to_constant(&h, h_true, &all);
}

#[test]
fn circle_constraint_is_exact_with_h() {
    let q = syms(&["x", "y"]);
    let r = classify(&row(&["2*x", "2*y"]), &q);
    assert_eq!(r.class, ConstraintClass::Exact);
    same_up_to_constant(&r.h.unwrap(), "x^2 + y^2", &["x", "y"]);
}

#[test]
fn trigonometric_and_mixed_potentials_are_recovered() {
    recover("sin(q1)*cos(q2) + q1*q2", &["q1", "q2"], &[]);
    recover("l1*cos(q1) + l2*cos(q1 + q2)", &["q1", "q2"], &["l1", "l2"]);
    recover("x^2*sin(x) + y*cos(x + y)", &["x", "y"], &[]);
    recover("x^3*cos(2*x - y) + z*sin(z)", &["x", "y", "z"], &[]);
    recover("x*y*z + sin(theta/2)", &["x", "y", "z", "theta"], &[]);
}

#[test]
fn exact_outside_the_class_has_no_h() {
    // a = (1/(1 + x²), 0): h = atan x is not in the Fourier polynomial class.
    let r = classify(&row(&["1/(1 + x^2)", "0"]), &syms(&["x", "y"]));
    assert_eq!(r.class, ConstraintClass::Exact);
    assert!(r.h.is_none());
}

#[test]
fn constraints_with_an_integrating_factor() {
    // y dx − x dy: d(x/y) times y² (any 1-form in the plane is integrable).
    let r = classify(&row(&["y", "-x"]), &syms(&["x", "y"]));
    assert_eq!(r.class, ConstraintClass::Integrable);
    // The same in space: ω ∧ dω = (y dx − x dy) ∧ (−2 dx ∧ dy) = 0.
    let r = classify(&row(&["y", "-x", "0"]), &syms(&["x", "y", "z"]));
    assert_eq!(r.class, ConstraintClass::Integrable);
    // z dx + z dy + dz = z d(x + y + ln z).
    let r = classify(&row(&["z", "z", "1"]), &syms(&["x", "y", "z"]));
    assert_eq!(r.class, ConstraintClass::Integrable);
    // dx + tan z dz = d(x − ln cos z): exact, with h outside the class (ln cos z).
    let r = classify(&row(&["1", "0", "tan(z)"]), &syms(&["x", "y", "z"]));
    assert_eq!(r.class, ConstraintClass::Exact);
    assert!(r.h.is_none());
    // cos z dx + sin z dy is the unicycle's form, rotated: not integrable, and
    // dividing it by anything cannot help. With tan: dx + tan z dy = (cos z dx +
    // sin z dy)/cos z, nonholonomic too.
    let r = classify(&row(&["1", "tan(z)", "0"]), &syms(&["x", "y", "z"]));
    assert_eq!(r.class, ConstraintClass::Nonholonomic);
}

#[test]
fn unicycle_and_contact_form_are_nonholonomic() {
    let r = classify(
        &row(&["sin(theta)", "-cos(theta)", "0"]),
        &syms(&["x", "y", "theta"]),
    );
    assert_eq!(r.class, ConstraintClass::Nonholonomic);
    // The contact form dz − y dx: ω ∧ dω = dx ∧ dy ∧ dz ≠ 0.
    let r = classify(&row(&["-y", "0", "1"]), &syms(&["x", "y", "z"]));
    assert_eq!(r.class, ConstraintClass::Nonholonomic);
}

const PARTLY: &str = r#"
name = "unicycle_on_a_ramp"
[coordinates]
x = {}
y = {}
theta = { kind = "angle" }
z = {}
[constraints]
pfaffian = [
  ["sin(theta)", "-cos(theta)", -1, 1],  # the unicycle's constraint plus (dz - dtheta)
  [0, 0, -1, 1],                         # dz - dtheta = 0: exact, h = z - theta
]
"#;

#[test]
fn partly_integrable_model_counts_one_of_each() {
    let m = Model::from_str(PARTLY, "partly.toml").unwrap();
    let a = analyze(&m, None).unwrap();
    assert!(a.g_derived);
    assert_eq!(a.constraints[0].class, ConstraintClass::Nonholonomic);
    assert_eq!(a.constraints[1].class, ConstraintClass::Exact);
    same_up_to_constant(
        a.constraints[1].h.as_ref().unwrap(),
        "z - theta",
        &["z", "theta"],
    );
    assert_eq!((a.holonomic_count, a.nonholonomic_count), (1, 1));
    assert_eq!(a.growth_vector, [2, 3]);
    assert_eq!(a.controllable, Some(false));
}

#[test]
fn rolling_disk_model_from_two_constraints() {
    let text = r#"
[coordinates]
x = {}
y = {}
theta = { kind = "angle" }
phi = { kind = "angle" }
[parameters]
r = 0.3
[constraints]
pfaffian = [[1, 0, 0, "-r*cos(theta)"], [0, 1, 0, "-r*sin(theta)"]]
"#;
    let m = Model::from_str(text, "disk.toml").unwrap();
    let a = analyze(&m, None).unwrap();
    assert!(
        a.constraints
            .iter()
            .all(|c| c.class == ConstraintClass::Nonholonomic)
    );
    assert_eq!(a.growth_vector, [2, 3, 4]);
    assert_eq!((a.holonomic_count, a.nonholonomic_count), (0, 2));
    assert_eq!(a.controllable, Some(true));
}

#[test]
fn holonomic_constraint_in_a_model_is_exact_with_its_h() {
    let text = r#"
[coordinates]
x = {}
y = {}
[parameters]
l = 1.5
[constraints]
holonomic = ["x^2 + y^2 - l^2"]
"#;
    let m = Model::from_str(text, "circle.toml").unwrap();
    let a = analyze(&m, None).unwrap();
    assert_eq!(a.constraints[0].class, ConstraintClass::Exact);
    assert_eq!(
        a.constraints[0].h.as_ref().unwrap(),
        &parse("x^2 + y^2 - l^2").unwrap()
    );
    assert_eq!(a.growth_vector, [1]);
    assert_eq!((a.holonomic_count, a.nonholonomic_count), (1, 0));
    // G spans the tangent (−y, x) of the circle.
    let g = a.g.unwrap();
    let t = normal(&(&g[0][0] * parse("x").unwrap() + &g[1][0] * parse("y").unwrap()));
    assert!(t.is_zero());
}

// ----------------------------------------------------------- AᵀG = 0 for random A

fn entry() -> impl Strategy<Value = String> {
    prop_oneof![
        (-3i64..=3).prop_map(|c| c.to_string()),
        (1i64..=3, 0usize..4).prop_map(|(c, v)| format!("{c}*q{v}")),
        (0usize..4, prop_oneof![Just("sin"), Just("cos")]).prop_map(|(v, f)| format!("{f}(q{v})")),
        (0usize..4, 0usize..4).prop_map(|(v, w)| format!("sin(q{v} + q{w})")),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    #[test]
    fn derived_g_annihilates_a(rows in prop::collection::vec(prop::collection::vec(entry(), 4), 1..=2)) {
        let q: Vec<Symbol> = (0..4).map(|i| Symbol::new(&format!("q{i}"))).collect();
        let a: Vec<Vec<Expr>> = rows.iter().map(|r| r.iter().map(|s| parse(s).unwrap()).collect()).collect();
        let g = feasible_directions(&a, 4);
        let m = g[0].len();
        // AᵀG = 0 exactly in normal form ...
        for ai in &a {
            for j in 0..m {
                let dot = Expr::add_all(ai.iter().zip(&g).map(|(x, r)| x * &r[j]));
                prop_assert!(normal(&dot).is_zero());
            }
        }
        // ... and numerically at a random point (an independent route: evaluation).
        let pts = SamplePoints::new(&q, &FxHashMap::default(), 1, 17);
        for ai in &a {
            for j in 0..m {
                let dot: f64 = ai.iter().zip(&g).map(|(x, r)| {
                    eval(x, &pts.points[0]).unwrap() * eval(&r[j], &pts.points[0]).unwrap()
                }).sum();
                prop_assert!(dot.abs() < 1e-9);
            }
        }
        // G has full column rank generically, m = n − rank A.
        let pts = SamplePoints::new(&q, &FxHashMap::default(), 4, 18);
        prop_assert!(check_feasible_directions(&a, &g, &pts).is_ok());
        let a_cols: Vec<Vec<Expr>> = a.clone();
        let rank_a = kinodyn::lie::generic_rank::generic_rank(&a_cols, &pts).unwrap();
        prop_assert_eq!(m, 4 - rank_a);
    }
}

//! The analysis of the built-in models against the lecture and cases.md: constraint
//! classes, G by span, counts, growth vectors, controllability, accessibility.

use kinodyn::analysis::{AnalysisError, analyze};
use kinodyn::constraints::ConstraintClass;
use kinodyn::constraints::feasible_directions::{columns, feasible_directions};
use kinodyn::constraints::pfaffian::{constraint_matrix, constraint_rows};
use kinodyn::lie::generic_rank::{SamplePoints, evaluate_field, numeric_rank};
use kinodyn::model::Model;
use kinodyn_sym::{Symbol, normal};

fn load(name: &str) -> Model {
    Model::load(name).unwrap()
}

/// rank [G₁ | G₂] = rank G₁ = rank G₂ at each of several random points.
fn same_span(model: &Model, g1: &[Vec<kinodyn_sym::Expr>], g2: &[Vec<kinodyn_sym::Expr>]) {
    let q = model.coordinate_symbols();
    let params = model.parameter_values().into_iter().collect();
    let pts = SamplePoints::new(&q, &params, 6, 99);
    for p in 0..pts.points.len() {
        let at = |g: &[Vec<kinodyn_sym::Expr>]| -> Vec<Vec<f64>> {
            columns(g)
                .iter()
                .map(|c| evaluate_field(c, &pts).unwrap()[p].clone().unwrap())
                .collect()
        };
        let (a, b) = (at(g1), at(g2));
        let both: Vec<Vec<f64>> = a.iter().chain(&b).cloned().collect();
        assert_eq!(numeric_rank(&a), numeric_rank(&b));
        assert_eq!(
            numeric_rank(&both),
            numeric_rank(&a),
            "spans differ at point {p}"
        );
    }
}

#[test]
fn unicycle_constraint_is_nonholonomic_and_g_spans_the_printed_one() {
    let m = load("unicycle");
    let a = analyze(&m, None).unwrap();
    assert_eq!(a.constraints.len(), 1);
    assert_eq!(a.constraints[0].class, ConstraintClass::Nonholonomic);
    assert!(a.constraints[0].h.is_none());
    assert_eq!(a.growth_vector, [2, 3]);
    assert_eq!(a.degree_of_nonholonomy, Some(2));
    assert_eq!((a.holonomic_count, a.nonholonomic_count), (0, 1));
    assert_eq!(a.controllable, Some(true));
    assert!(a.drift.is_none());
    // G derived from A alone spans the lecture's G.
    let rows = constraint_rows(&m);
    let derived = feasible_directions(&constraint_matrix(&rows), 3);
    same_span(&m, m.kinematics_g().unwrap(), &derived);
}

#[test]
fn derived_unicycle_g_is_the_lecture_basis() {
    // The elimination pivots on sin θ and clears it: (cos θ, sin θ, 0), (0, 0, 1).
    let m = load("unicycle");
    let g = feasible_directions(&constraint_matrix(&constraint_rows(&m)), 3);
    let lecture = m.kinematics_g().unwrap();
    let p = |s: &str| kinodyn_sym::parse(s).unwrap();
    let col: Vec<_> = g.iter().map(|r| normal(&r[0])).collect();
    // up to sign, the first derived column is the lecture's first
    let sign = if kinodyn_sym::equivalent(&col[0], &p("cos(theta)")) {
        1
    } else {
        -1
    };
    for i in 0..3 {
        assert!(kinodyn_sym::equivalent(
            &col[i],
            &(kinodyn_sym::Expr::int(sign) * &lecture[i][0])
        ));
    }
}

#[test]
fn cars_have_growth_vector_2_3_4() {
    for name in ["car_rwd", "car_fwd"] {
        let m = load(name);
        let a = analyze(&m, None).unwrap();
        assert_eq!(a.growth_vector, [2, 3, 4], "{name}");
        assert_eq!(a.degree_of_nonholonomy, Some(3), "{name}");
        assert_eq!((a.holonomic_count, a.nonholonomic_count), (0, 2), "{name}");
        assert_eq!(a.controllable, Some(true), "{name}");
        assert!(
            a.constraints
                .iter()
                .all(|c| c.class == ConstraintClass::Nonholonomic),
            "{name}"
        );
        let derived = feasible_directions(&constraint_matrix(&constraint_rows(&m)), 4);
        same_span(&m, m.kinematics_g().unwrap(), &derived);
    }
}

#[test]
fn rwd_and_fwd_g_span_the_same_distribution() {
    // cos φ·g_rwd = g_fwd: the same directions, different scaling of v.
    let (r, f) = (load("car_rwd"), load("car_fwd"));
    same_span(&r, r.kinematics_g().unwrap(), f.kinematics_g().unwrap());
}

#[test]
fn differential_drive_is_a_unicycle() {
    let a = analyze(&load("differential_drive"), None).unwrap();
    assert_eq!(a.growth_vector, [2, 3]);
    assert_eq!(a.controllable, Some(true));
}

#[test]
fn unicycle_dynamic_is_accessible_but_not_linearly_controllable() {
    let m = load("unicycle_dynamic");
    let at = [(Symbol::new("theta"), 0.4)];
    let a = analyze(&m, Some(&at)).unwrap();
    let d = a.drift.as_ref().unwrap();
    assert_eq!(d.system.state.len(), 5);
    assert!(d.accessible);
    assert_eq!(d.accessibility.dimension(), 5);
    let lin = d.linearization.as_ref().unwrap();
    assert!(lin.equilibrium);
    // A = [[0, G(q0)], [0, 0]], B = [[0], [I]]: Kalman rank 2m = 4 < 5.
    assert_eq!(lin.rank, 4);
    assert!(!lin.controllable);
    assert!((lin.a[0][3] - 0.4f64.cos()).abs() < 1e-12);
    assert!((lin.a[1][3] - 0.4f64.sin()).abs() < 1e-12);
    assert_eq!(lin.b[3], [1.0, 0.0]);
}

#[test]
fn at_point_names_are_checked() {
    let m = load("unicycle");
    let err = analyze(&m, Some(&[(Symbol::new("zeta"), 1.0)])).unwrap_err();
    assert!(
        matches!(err, AnalysisError::UnknownPointSymbol { .. }),
        "{err}"
    );
    let err = analyze(&m, Some(&[(Symbol::new("x"), f64::NAN)])).unwrap_err();
    assert!(matches!(err, AnalysisError::NonFinite { .. }));
}

#[test]
fn unicycle_is_regular_at_every_point_tried() {
    let m = load("unicycle");
    for th in [0.0, 1.0, std::f64::consts::FRAC_PI_2, 3.0] {
        let a = analyze(&m, Some(&[(Symbol::new("theta"), th)])).unwrap();
        let p = a.at_point.unwrap();
        assert_eq!((p.rank, p.generic_rank, p.singular()), (3, 3, false));
    }
}

#[test]
fn a_dynamic_model_needs_its_control_form() {
    let err = analyze(&load("pendulum"), None).unwrap_err();
    assert_eq!(err, AnalysisError::ControlFormNeeded);
}

#[test]
fn a_g_that_violates_the_constraint_is_rejected() {
    let text = r#"
[coordinates]
x = {}
y = {}
theta = { kind = "angle" }
[constraints]
pfaffian = [["sin(theta)", "-cos(theta)", 0]]
[kinematics]
G = [["sin(theta)", 0], ["cos(theta)", 0], [0, 1]]
"#;
    // Refused when the file is read, before any analysis.
    let err = Model::from_str(text, "bad.toml").unwrap_err();
    assert_eq!(err.kind(), kinodyn::model::ErrorKind::NotFeasible, "{err}");
    assert!(err.to_string().contains("column 1"), "{err}");
}

//! The library's derivation API, `kinodyn::derive`, alone (no command line):
//!
//! - G(q) derived from the constraints of models that give only their Pfaffian
//!   rows (the unicycle, the car with its reference at either axle, the car with one
//!   trailer) satisfies AᵀG = 0 at random points and has rank n − k there;
//! - a derived G spans what the built-in model's printed G spans, and the same file
//!   always gives the same G.

use kinodyn::derive::{DeriveError, kinematics};
use kinodyn::model::{Model, ModelKind};
use kinodyn_sym::{Expr, Symbol, eval};
use nalgebra::DMatrix;
use std::collections::HashMap;

/// The unicycle by its rolling constraint alone: no sideways slip,
/// ẋ sin θ − ẏ cos θ = 0.
const UNICYCLE: &str = r#"
name = "unicycle_constraints"
[coordinates]
x = {}
y = {}
theta = { kind = "angle" }
[constraints]
pfaffian = [["sin(theta)", "-cos(theta)", 0]]
"#;

/// The car (bicycle model) with (x, y) at the rear axle, by its two wheels'
/// no-slip constraints (car_rwd's rows).
const CAR_REAR: &str = r#"
name = "car_rear_constraints"
[coordinates]
x = {}
y = {}
theta = { kind = "angle" }
phi = { kind = "angle" }
[parameters]
l = 2.5
[constraints]
pfaffian = [
  ["sin(theta)", "-cos(theta)", 0, 0],
  ["sin(theta + phi)", "-cos(theta + phi)", "-l*cos(phi)", 0],
]
[kinematics]
inputs = ["v", "omega"]
"#;

/// The car with (x, y) at the front axle: the front wheel's row
/// sin(θ+φ)ẋ − cos(θ+φ)ẏ = 0, and the rear wheel at (x, y) − l(cos θ, sin θ):
/// ẋ sin θ − ẏ cos θ + l θ̇ = 0.
const CAR_FRONT: &str = r#"
name = "car_front_constraints"
[coordinates]
x = {}
y = {}
theta = { kind = "angle" }
phi = { kind = "angle" }
[parameters]
l = 2.5
[constraints]
pfaffian = [
  ["sin(theta + phi)", "-cos(theta + phi)", 0, 0],
  ["sin(theta)", "-cos(theta)", "l", 0],
]
"#;

/// The car with one trailer hitched at the rear axle's midpoint, trailer axle at
/// distance d behind it: (x, y) − d(cos θ₁, sin θ₁), no slip
/// ẋ sin θ₁ − ẏ cos θ₁ + d θ̇₁ = 0.
const CAR_TRAILER: &str = r#"
name = "car_one_trailer_constraints"
[coordinates]
x = {}
y = {}
theta = { kind = "angle" }
phi = { kind = "angle" }
theta1 = { kind = "angle" }
[parameters]
l = 2.5
d = 1.5
[constraints]
pfaffian = [
  ["sin(theta)", "-cos(theta)", 0, 0, 0],
  ["sin(theta + phi)", "-cos(theta + phi)", "-l*cos(phi)", 0, 0],
  ["sin(theta1)", "-cos(theta1)", 0, 0, "d"],
]
"#;

/// A deterministic stream of numbers in [−1, 1) (splitmix64).
struct Points(u64);

impl Points {
    fn next(&mut self) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        (z >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }

    /// The parameters at their values and every coordinate at a random value in
    /// [−2, 2).
    fn at(&mut self, model: &Model) -> HashMap<Symbol, f64> {
        let mut at = model.parameter_values();
        for q in model.coordinate_symbols() {
            at.insert(q, 2.0 * self.next());
        }
        at
    }
}

fn numbers(rows: &[Vec<Expr>], at: &HashMap<Symbol, f64>) -> DMatrix<f64> {
    let cols = rows.first().map_or(0, Vec::len);
    DMatrix::from_fn(rows.len(), cols, |i, j| eval(&rows[i][j], at).unwrap())
}

fn rank(m: &DMatrix<f64>) -> usize {
    let svd = m.clone().svd(false, false);
    let top = svd.singular_values.max();
    svd.singular_values
        .iter()
        .filter(|s| **s > 1e-10 * top.max(1.0))
        .count()
}

/// Aᵀ G = 0 and rank G = n − k = m at 50 random points, for a G derived from `file`.
fn derived_g_is_feasible_with_full_rank(file: &str, k: usize) {
    let model = Model::from_str(file, "fixture.toml").unwrap();
    let kin = kinematics(&model).unwrap();
    let n = model.coordinates().len();
    assert!(kin.derived, "{}: the file gives no G", model.name());
    assert_eq!(kin.n_coordinates(), n);
    assert_eq!(
        kin.n_pseudo_velocities(),
        n - k,
        "{}: m = n - k",
        model.name()
    );
    let mut points = Points(17);
    for _ in 0..50 {
        let at = points.at(&model);
        let a_t = numbers(model.pfaffian(), &at);
        let g = numbers(&kin.g, &at);
        let product = &a_t * &g;
        let scale = 1.0 + a_t.norm() * g.norm();
        assert!(
            product.amax() < 1e-13 * scale,
            "{}: A^T G = {product} at {at:?}",
            model.name()
        );
        assert_eq!(
            rank(&a_t),
            k,
            "{}: the rows are independent here",
            model.name()
        );
        assert_eq!(
            rank(&g),
            n - k,
            "{}: rank G = n - k at {at:?}",
            model.name()
        );
    }
    assert_eq!(
        kinematics(&model).unwrap(),
        kin,
        "{}: the same file gives the same G",
        model.name()
    );
}

#[test]
fn g_from_the_unicycle_s_constraint() {
    derived_g_is_feasible_with_full_rank(UNICYCLE, 1);
}

#[test]
fn g_from_the_car_s_constraints_with_the_reference_at_the_rear_axle() {
    derived_g_is_feasible_with_full_rank(CAR_REAR, 2);
}

#[test]
fn g_from_the_car_s_constraints_with_the_reference_at_the_front_axle() {
    derived_g_is_feasible_with_full_rank(CAR_FRONT, 2);
}

#[test]
fn g_from_the_one_trailer_car_s_constraints() {
    derived_g_is_feasible_with_full_rank(CAR_TRAILER, 3);
}

#[test]
fn the_unicycle_s_derived_g_is_the_lecture_s() {
    let model = Model::from_str(UNICYCLE, "fixture.toml").unwrap();
    let kin = kinematics(&model).unwrap();
    let names: Vec<String> = kin.inputs.iter().map(Symbol::to_string).collect();
    assert_eq!(names, ["v1", "v2"]);
    let want = [["cos(theta)", "0"], ["sin(theta)", "0"], ["0", "1"]];
    for (row, want) in kin.g.iter().zip(want) {
        for (e, w) in row.iter().zip(want) {
            assert!(
                kinodyn_sym::equivalent(e, &kinodyn_sym::parse(w).unwrap()),
                "{e} vs {w}"
            );
        }
    }
}

/// The derived G of the constraints-only car and the built-in car_rwd's printed G
/// span the same directions: rank [G_derived | G_printed] = m at random points.
#[test]
fn the_derived_car_g_spans_the_printed_one() {
    let derived = Model::from_str(CAR_REAR, "fixture.toml").unwrap();
    let kin = kinematics(&derived).unwrap();
    let names: Vec<String> = kin.inputs.iter().map(Symbol::to_string).collect();
    assert_eq!(names, ["v", "omega"], "kinematics.inputs names them");
    for builtin in ["car_rwd", "car_fwd"] {
        let printed = Model::load(builtin).unwrap();
        let given = kinematics(&printed).unwrap();
        assert!(!given.derived);
        assert_eq!(given.g, printed.kinematics_g().unwrap());
        let mut points = Points(5);
        for _ in 0..20 {
            let at = points.at(&printed);
            let both = numbers(&kin.g, &at).columns(0, 2).into_owned();
            let both = DMatrix::from_fn(4, 4, |i, j| {
                if j < 2 {
                    both[(i, j)]
                } else {
                    numbers(&given.g, &at)[(i, j - 2)]
                }
            });
            assert_eq!(rank(&both), 2, "{builtin} at {at:?}");
        }
    }
}

#[test]
fn every_kind_with_a_kinematic_model_has_its_g() {
    for (name, variant, kind) in [
        ("unicycle", None, ModelKind::Kinematic),
        ("unicycle", Some("dynamic"), ModelKind::DynamicExtension),
        ("unicycle_dynamic", None, ModelKind::NonholonomicDynamic),
    ] {
        let mut m = Model::load(name).unwrap();
        if let Some(v) = variant {
            m = m.with_variant(v).unwrap();
        }
        assert_eq!(m.kind(), kind);
        let kin = kinematics(&m).unwrap();
        assert_eq!(kin.n_coordinates(), m.coordinates().len());
        assert_eq!(kin.n_pseudo_velocities(), 2, "{name}");
    }
    let err = kinematics(&Model::load("pendulum").unwrap()).unwrap_err();
    let DeriveError::WrongKind(w) = &err else {
        panic!("{err}")
    };
    assert_eq!(w.kind, ModelKind::Dynamic);
    assert!(err.to_string().contains("`pendulum` is dynamic"), "{err}");
}

#[test]
fn pseudo_velocity_names_must_fit_the_derived_g() {
    let three = UNICYCLE.replace(
        "[constraints]",
        "[kinematics]\ninputs = [\"a\", \"b\", \"c\"]\n[constraints]",
    );
    let model = Model::from_str(&three, "fixture.toml").unwrap();
    let err = kinematics(&model).unwrap_err();
    assert!(
        matches!(
            err,
            DeriveError::PseudoVelocityCount {
                given: 3,
                derived: 2,
                ..
            }
        ),
        "{err}"
    );
    let clash = UNICYCLE.replace("[constraints]", "[parameters]\nv2 = 1.0\n[constraints]");
    let model = Model::from_str(&clash, "fixture.toml").unwrap();
    let err = kinematics(&model).unwrap_err();
    assert!(err.to_string().contains("`v2`"), "{err}");
}

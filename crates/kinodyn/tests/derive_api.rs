//! The library's derivation API, `kinodyn::derive`, alone (no command line):
//!
//! - G(q) derived from the constraints of models that give only their Pfaffian
//!   rows (the unicycle, the car with its reference at either axle, the car with one
//!   trailer) satisfies AᵀG = 0 at random points and has rank n − k there;
//! - a derived G spans what the built-in model's printed G spans, and the same file
//!   always gives the same G.

//! - every built-in model (`models/`, each variant) and every model file under the
//!   crates' `tests/data` derives and evaluates, its ∂ẋ/∂x and ∂ẋ/∂u matching central
//!   differences of ẋ itself and ẋ = f + g u entry by entry;
//! - A(q)ᵀG(q) = 0 at random points for every such model with constraints;
//! - the unicycle's ẋ = (v cos θ, v sin θ, ω);
//! - the two-link arm's M(q) against the lecture's closed form
//!   M₁₁ = m₁l_c1² + m₂(l₁² + l_c2² + 2l₁l_c2 cos q₂) + I₁ + I₂, …, and its ẋ and τ
//!   against b = C(q, q̇)q̇ + ∇V(q) written out by hand, q̈ = M⁻¹(u − b) by Cramer's
//!   rule, with l₁ bound by an override.

use kinodyn::derive::{
    Derivation, DeriveError, DeriveOptions, Key, Report, Value, Velocities, derive, kinematics,
};
use kinodyn::evaluation::{Point, evaluate};
use kinodyn::model::{Model, ModelKind, builtin};
use kinodyn_sym::{Expr, Symbol, eval, parse};
use nalgebra::DMatrix;
use std::collections::HashMap;
use std::path::{Path, PathBuf};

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

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// The model files under `dir` and its subdirectories.
fn toml_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for e in entries {
        let path = e.unwrap().path();
        if path.is_dir() {
            // The fuzz corpus holds models built to be refused (tests/fuzz.rs).
            if path.file_name().is_some_and(|n| n == "fuzz") {
                continue;
            }
            toml_files(&path, out);
        } else if path.extension().is_some_and(|x| x == "toml") {
            out.push(path);
        }
    }
}

/// The model and each of its variants.
fn with_variants(m: Model) -> Vec<Model> {
    let mut out: Vec<Model> = m
        .variants()
        .iter()
        .map(|(v, _)| m.with_variant(v).unwrap())
        .collect();
    out.insert(0, m);
    out
}

/// Every built-in model and every model file under the crates' `tests/data`, each
/// with every variant.
fn every_model() -> Vec<Model> {
    let mut files = Vec::new();
    toml_files(&root().join("models"), &mut files);
    let mut names: Vec<String> = files
        .iter()
        .map(|p| p.file_stem().unwrap().to_string_lossy().into_owned())
        .collect();
    names.sort();
    let mut builtins: Vec<&str> = builtin::ALL.iter().map(|b| b.name).collect();
    builtins.sort();
    assert_eq!(names, builtins, "models/ and the built-in models differ");
    let mut models: Vec<Model> = builtin::ALL
        .iter()
        .flat_map(|b| with_variants(Model::load(b.name).unwrap()))
        .collect();
    let mut data = Vec::new();
    for krate in std::fs::read_dir(root().join("crates")).unwrap() {
        toml_files(&krate.unwrap().path().join("tests/data"), &mut data);
    }
    data.sort();
    assert!(data.len() >= 4, "{data:?}");
    for path in data {
        let m = Model::load(path.to_str().unwrap())
            .unwrap_or_else(|e| panic!("{}: {e}", path.display()));
        models.extend(with_variants(m));
    }
    models
}

fn label(m: &Model) -> String {
    format!(
        "{}{}",
        m.name(),
        m.variant().map_or(String::new(), |v| format!(" ({v})"))
    )
}

/// A random point of `d`: q, its velocities, inputs and accelerations, each in [−1, 1).
fn random_point(d: &Derivation, pts: &mut Points) -> Point {
    let mut at = Point {
        inputs: true,
        accelerations: true,
        ..Point::default()
    };
    let velocities: &[Symbol] = match &d.velocities {
        Velocities::None => &[],
        Velocities::Coordinates(v) | Velocities::Pseudo(v) => v,
    };
    let inputs: Vec<Symbol> = d.report.inputs.iter().map(|s| Symbol::new(s)).collect();
    for s in d
        .coordinates
        .iter()
        .chain(velocities)
        .chain(&inputs)
        .chain(&d.accelerations)
    {
        at.values.insert(*s, pts.next());
    }
    at
}

fn vector(r: &Report<f64>, key: Key) -> Vec<f64> {
    match &r
        .get(key)
        .unwrap_or_else(|| panic!("no {}", key.json()))
        .value
    {
        Value::Vector(v) => v.clone(),
        Value::Matrix(_) => panic!("{} is a matrix", key.json()),
    }
}

fn matrix(r: &Report<f64>, key: Key) -> Vec<Vec<f64>> {
    match &r
        .get(key)
        .unwrap_or_else(|| panic!("no {}", key.json()))
        .value
    {
        Value::Matrix(m) => m.clone(),
        Value::Vector(_) => panic!("{} is a vector", key.json()),
    }
}

/// The keys every model of `kind` has.
fn expected_keys(kind: ModelKind) -> &'static [Key] {
    match kind {
        ModelKind::Kinematic => &[
            Key::Drift,
            Key::InputFields,
            Key::Kinematics,
            Key::StateDerivative,
        ],
        // f, g and ẋ are left factored: their values come from evaluate.
        ModelKind::Dynamic => &[
            Key::MassMatrix,
            Key::Bias,
            Key::InputMatrix,
            Key::Coriolis,
            Key::Gravity,
            Key::InverseDynamics,
        ],
        ModelKind::NonholonomicDynamic => &[
            Key::MassMatrix,
            Key::Bias,
            Key::InputMatrix,
            Key::Drift,
            Key::InputFields,
            Key::Kinematics,
            Key::Pfaffian,
            Key::StateDerivative,
            Key::ConstrainedMass,
            Key::ConstrainedBias,
            Key::ConstrainedInputMatrix,
            Key::Multipliers,
            Key::InverseDynamics,
        ],
        ModelKind::DynamicExtension => &[
            Key::Drift,
            Key::InputFields,
            Key::Kinematics,
            Key::StateDerivative,
        ],
    }
}

#[test]
fn every_model_derives_and_evaluates_with_jacobians_matching_finite_differences() {
    let mut pts = Points(0xd3717e);
    let models = every_model();
    assert!(models.len() >= 20, "{}", models.len());
    for m in &models {
        let name = label(m);
        // The closed four-bar's symbolic Jacobians (of its reduced ẋ, λ eliminated)
        // take most of a minute in a debug build: it derives without them, and its
        // Jacobians are the numeric ones of the compiled reduced form.
        let symbolic = m.name() != "four_bar";
        let options = DeriveOptions {
            jacobians: symbolic,
            ..DeriveOptions::default()
        };
        let d = derive(m, &options).unwrap_or_else(|e| panic!("{name}: {e}"));
        assert_eq!(d.report.kind, m.kind().as_str(), "{name}");
        for key in expected_keys(m.kind()) {
            assert!(d.report.get(*key).is_some(), "{name}: no {}", key.json());
        }
        let mut at = random_point(&d, &mut pts);
        at.jacobians = true;
        let r = evaluate(&d, m, &at).unwrap_or_else(|e| panic!("{name}: {e}"));
        at.jacobians = false;
        if m.kind() == ModelKind::Dynamic && m.coordinates().len() <= 3 {
            explicit_inverse_agrees(m, &at, &r);
        }
        let state: Vec<Symbol> = d.report.state.iter().map(|s| Symbol::new(s)).collect();
        let inputs: Vec<Symbol> = d.report.inputs.iter().map(|s| Symbol::new(s)).collect();
        let xdot = vector(&r, Key::StateDerivative);
        assert_eq!(xdot.len(), state.len(), "{name}");
        // ẋ = f + g u, entry by entry.
        let (f, g) = (vector(&r, Key::Drift), matrix(&r, Key::InputFields));
        for i in 0..state.len() {
            let fgu = f[i]
                + (0..inputs.len())
                    .map(|j| g[i][j] * at.values[&inputs[j]])
                    .sum::<f64>();
            assert!(
                (xdot[i] - fgu).abs() < 1e-9,
                "{name}: xdot[{i}] = {} != {fgu}",
                xdot[i]
            );
        }
        let (Some(_), Some(_)) = (r.get(Key::StateJacobian), r.get(Key::InputJacobian)) else {
            panic!("{name}: no Jacobians");
        };
        let (dfdx, dfdu) = (
            matrix(&r, Key::StateJacobian),
            matrix(&r, Key::InputJacobian),
        );
        // ẋ alone, without the Jacobians, for the differences.
        let plain = derive(m, &DeriveOptions::default()).unwrap();
        for (wrt, jac) in [(&state, &dfdx), (&inputs, &dfdu)] {
            for (j, s) in wrt.iter().enumerate() {
                let h = 1e-6;
                let shifted = |delta: f64| {
                    let mut p = at.clone();
                    *p.values.get_mut(s).unwrap() += delta;
                    vector(&evaluate(&plain, m, &p).unwrap(), Key::StateDerivative)
                };
                let (plus, minus) = (shifted(h), shifted(-h));
                for i in 0..state.len() {
                    let fd = (plus[i] - minus[i]) / (2.0 * h);
                    assert!(
                        (jac[i][j] - fd).abs() < 1e-5 * (1.0 + fd.abs()),
                        "{name}: d xdot[{i}] / d {s} = {}, finite differences {fd}",
                        jac[i][j]
                    );
                }
            }
        }
    }
}

#[test]
fn constraint_columns_annihilate_the_feasible_directions_at_random_points() {
    let mut pts = Points(0xa76);
    let mut checked = 0;
    for m in every_model() {
        let name = label(&m);
        let d = derive(&m, &DeriveOptions::default()).unwrap();
        if d.report.get(Key::Pfaffian).is_none() {
            continue;
        }
        checked += 1;
        for _ in 0..5 {
            let at = random_point(&d, &mut pts);
            let r = evaluate(&d, &m, &at).unwrap_or_else(|e| panic!("{name}: {e}"));
            let (a, g) = (matrix(&r, Key::Pfaffian), matrix(&r, Key::Kinematics));
            let (n, k, cols) = (a.len(), a[0].len(), g[0].len());
            assert_eq!(g.len(), n, "{name}");
            for c in 0..k {
                for j in 0..cols {
                    let atg: f64 = (0..n).map(|i| a[i][c] * g[i][j]).sum();
                    let scale: f64 = (0..n).map(|i| (a[i][c] * g[i][j]).abs()).sum();
                    assert!(
                        atg.abs() < 1e-12 * (1.0 + scale),
                        "{name}: (A^T G)[{c}][{j}] = {atg}"
                    );
                }
            }
            // G has full column rank m = n − k where the constraints are independent:
            // some m × m minor of G is non-zero (checked for m ≤ 2).
            if cols <= 2 && cols + k == n {
                let minors = (0..n).flat_map(|i| (0..n).map(move |l| (i, l)));
                let det = |(i, l): (usize, usize)| {
                    if cols == 1 {
                        g[i][0].abs()
                    } else {
                        (g[i][0] * g[l][1] - g[l][0] * g[i][1]).abs()
                    }
                };
                assert!(
                    minors.map(det).fold(0.0, f64::max) > 1e-9,
                    "{name}: G is rank deficient"
                );
            }
        }
    }
    assert!(checked >= 6, "{checked} models with constraints");
}

#[test]
fn the_unicycle_moves_along_its_heading() {
    let m = Model::load("unicycle").unwrap();
    let d = derive(&m, &DeriveOptions::default()).unwrap();
    let mut pts = Points(0x1c);
    for _ in 0..10 {
        let mut at = random_point(&d, &mut pts);
        let theta = 4.0 * at.values[&Symbol::new("theta")];
        at.values.insert(Symbol::new("theta"), theta);
        let (v, omega) = (
            at.values[&Symbol::new("v")],
            at.values[&Symbol::new("omega")],
        );
        let xdot = vector(&evaluate(&d, &m, &at).unwrap(), Key::StateDerivative);
        let want = [v * theta.cos(), v * theta.sin(), omega];
        for i in 0..3 {
            assert!((xdot[i] - want[i]).abs() < 1e-14, "{xdot:?} != {want:?}");
        }
    }
}

/// The two-link arm's parameters, with l₁ = 1/2 bound as an override and the others
/// at the file's values.
struct Arm {
    l1: f64,
    lc1: f64,
    lc2: f64,
    m1: f64,
    m2: f64,
    i1: f64,
    i2: f64,
    g: f64,
}

const ARM: Arm = Arm {
    l1: 0.5,
    lc1: 0.5,
    lc2: 0.5,
    m1: 1.0,
    m2: 1.0,
    i1: 1.0 / 12.0,
    i2: 1.0 / 12.0,
    g: 9.81,
};

impl Arm {
    /// M(q) of the lecture.
    fn mass(&self, q2: f64) -> [[f64; 2]; 2] {
        let (m11, m12, m22) = (
            self.m1 * self.lc1.powi(2)
                + self.m2
                    * (self.l1.powi(2) + self.lc2.powi(2) + 2.0 * self.l1 * self.lc2 * q2.cos())
                + self.i1
                + self.i2,
            self.m2 * (self.lc2.powi(2) + self.l1 * self.lc2 * q2.cos()) + self.i2,
            self.m2 * self.lc2.powi(2) + self.i2,
        );
        [[m11, m12], [m12, m22]]
    }

    /// b = C(q, q̇)q̇ + ∇V(q), with h = m₂l₁l_c2 sin q₂:
    /// Cq̇ = (−h(2q̇₁q̇₂ + q̇₂²), h q̇₁²), ∇V = ((m₁l_c1 + m₂l₁)g sin q₁ + m₂l_c2 g sin(q₁ + q₂),
    /// m₂l_c2 g sin(q₁ + q₂)).
    fn bias(&self, q: [f64; 2], qd: [f64; 2]) -> [f64; 2] {
        let h = self.m2 * self.l1 * self.lc2 * q[1].sin();
        let s12 = (q[0] + q[1]).sin();
        [
            -h * (2.0 * qd[0] * qd[1] + qd[1] * qd[1])
                + (self.m1 * self.lc1 + self.m2 * self.l1) * self.g * q[0].sin()
                + self.m2 * self.lc2 * self.g * s12,
            h * qd[0] * qd[0] + self.m2 * self.lc2 * self.g * s12,
        ]
    }
}

#[test]
fn the_two_link_arm_matches_the_lecture_closed_form_with_a_bound_parameter() {
    let m = Model::load("planar_2link")
        .unwrap()
        .with_params(&[("l1", ARM.l1)])
        .unwrap();
    let options = DeriveOptions {
        overrides: vec![(Symbol::new("l1"), parse("1/2").unwrap())],
        ..DeriveOptions::default()
    };
    let d = derive(&m, &options).unwrap();
    assert!(!d.parameters.contains(&Symbol::new("l1")));
    let mut pts = Points(0x211);
    for _ in 0..10 {
        let at = random_point(&d, &mut pts);
        let v = |s: &str| at.values[&Symbol::new(s)];
        let (q, qd, u, qdd) = (
            [v("q1"), v("q2")],
            [v("q1_dot"), v("q2_dot")],
            [v("tau1"), v("tau2")],
            [v("q1_ddot"), v("q2_ddot")],
        );
        let r = evaluate(&d, &m, &at).unwrap();
        let (mm, b) = (ARM.mass(q[1]), ARM.bias(q, qd));
        let got = matrix(&r, Key::MassMatrix);
        for i in 0..2 {
            for j in 0..2 {
                assert!(
                    (got[i][j] - mm[i][j]).abs() < 1e-12,
                    "M[{i}][{j}] = {}",
                    got[i][j]
                );
            }
        }
        let got_b = vector(&r, Key::Bias);
        for i in 0..2 {
            assert!(
                (got_b[i] - b[i]).abs() < 1e-12,
                "b[{i}] = {} != {}",
                got_b[i],
                b[i]
            );
        }
        // q̈ = M⁻¹(u − b) by Cramer's rule.
        let det = mm[0][0] * mm[1][1] - mm[0][1] * mm[1][0];
        let rhs = [u[0] - b[0], u[1] - b[1]];
        let acc = [
            (mm[1][1] * rhs[0] - mm[0][1] * rhs[1]) / det,
            (mm[0][0] * rhs[1] - mm[1][0] * rhs[0]) / det,
        ];
        let xdot = vector(&r, Key::StateDerivative);
        let want = [qd[0], qd[1], acc[0], acc[1]];
        for i in 0..4 {
            assert!(
                (xdot[i] - want[i]).abs() < 1e-9,
                "xdot = {xdot:?}, want {want:?}"
            );
        }
        let tau = vector(&r, Key::InverseDynamics);
        for i in 0..2 {
            let want = mm[i][0] * qdd[0] + mm[i][1] * qdd[1] + b[i];
            assert!(
                (tau[i] - want).abs() < 1e-12,
                "tau[{i}] = {} != {want}",
                tau[i]
            );
        }
    }
}

/// The control form with M⁻¹ = adj(M)/det(M) written out symbolically gives, at the
/// point, the values that the factored form gives through the compiled dynamics
/// (a numeric Cholesky solve): f, g, ẋ, ∂ẋ/∂x and ∂ẋ/∂u.
fn explicit_inverse_agrees(m: &Model, at: &Point, factored: &Report<f64>) {
    let options = DeriveOptions {
        jacobians: true,
        explicit_inverse: true,
        ..DeriveOptions::default()
    };
    let d = derive(m, &options).unwrap_or_else(|e| panic!("{}: {e}", label(m)));
    assert!(d.factored.is_none());
    for key in [Key::Drift, Key::InputFields, Key::StateDerivative] {
        assert!(
            d.report.get(key).is_some(),
            "{}: no {}",
            label(m),
            key.json()
        );
    }
    let explicit = evaluate(&d, m, at).unwrap();
    for key in [
        Key::Drift,
        Key::InputFields,
        Key::StateDerivative,
        Key::StateJacobian,
        Key::InputJacobian,
    ] {
        let (a, b) = (
            explicit.get(key).unwrap().value.elements(),
            factored.get(key).unwrap().value.elements(),
        );
        assert_eq!(a.len(), b.len(), "{}: {}", label(m), key.json());
        for (x, y) in a.iter().zip(&b) {
            assert!(
                (**x - **y).abs() < 1e-9 * (1.0 + y.abs()),
                "{}: {} explicit {x} vs factored {y}",
                label(m),
                key.json()
            );
        }
    }
}

//! The readable form of derived equations against the lecture's printed forms: the
//! 2-link arm's M and b (l₁ lc₂ m₂ cos q₂ terms, no cos 2q), the boat's b = R D Rᵀ q̇
//! entry by entry in cos²θ, sin θ cos θ and sin²θ, and a dynamic car's reduced mass
//! entry m + J tan²φ/l². Every readable form parses back to the normal form of the
//! entry it prints.

use kinodyn::derive::{DeriveOptions, Key, Value, derive};
use kinodyn::model::Model;
use kinodyn_sym::print::readable;
use kinodyn_sym::{Expr, normal, parse};

/// The readable form of every element of `key`, each checked to parse back to the
/// element's normal form.
fn readable_entries(model: &str, key: Key) -> Vec<String> {
    let m = Model::load(model).unwrap();
    let d = derive(&m, &DeriveOptions::default()).unwrap();
    let entry = d
        .report
        .get(key)
        .unwrap_or_else(|| panic!("{model}: no {key:?}"));
    let elements: Vec<Expr> = match &entry.value {
        Value::Vector(v) => v.clone(),
        Value::Matrix(rows) => rows.iter().flatten().cloned().collect(),
    };
    elements
        .iter()
        .map(|e| {
            let r = readable(e);
            let back = parse(&r).unwrap_or_else(|err| panic!("{r}: {err}"));
            assert_eq!(normal(&back), normal(e), "{model} {key:?}: {r} is not {e}");
            r
        })
        .collect()
}

#[test]
fn the_two_link_arm_reads_as_the_lecture_prints_it() {
    let m = readable_entries("planar_2link", Key::MassMatrix);
    let b = readable_entries("planar_2link", Key::Bias);
    for s in m.iter().chain(&b) {
        assert!(!s.contains("(2*q"), "{s}");
    }
    let m12 = "I2 + m2*(lc2^2 + l1*lc2*cos(q2))";
    assert_eq!(
        m,
        [
            "I1 + I2 + m1*lc1^2 + m2*(l1^2 + lc2^2 + 2*l1*lc2*cos(q2))",
            m12,
            m12,
            "I2 + m2*lc2^2",
        ]
    );
    assert_eq!(
        b,
        [
            "-l1*lc2*m2*(q2_dot^2 + 2*q1_dot*q2_dot)*sin(q2) \
             + g*(lc1*m1*sin(q1) + m2*(l1*sin(q1) + lc2*sin(q1 + q2)))",
            "g*lc2*m2*sin(q1 + q2) + l1*lc2*m2*q1_dot^2*sin(q2)",
        ]
    );
}

#[test]
fn the_boat_bias_reads_as_r_d_rt_qdot() {
    let b = readable_entries("boat", Key::Bias);
    for s in &b {
        assert!(!s.contains("2*theta"), "{s}");
    }
    assert_eq!(
        b,
        [
            "x_dot*(d1*cos(theta)^2 + d2*sin(theta)^2) + y_dot*(d1 - d2)*sin(theta)*cos(theta)",
            "x_dot*(d1 - d2)*sin(theta)*cos(theta) + y_dot*(d1*sin(theta)^2 + d2*cos(theta)^2)",
            "d3*theta_dot",
        ]
    );
}

#[test]
fn the_dynamic_car_mass_entry_reads_with_a_tangent() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/models/car_dynamic.toml"
    );
    let m = readable_entries(path, Key::MassMatrix);
    assert_eq!(m[0], "m + J*tan(phi)^2/l^2");
}

//! `extension = "dynamic"` in a model file: the kind, state and input names it gives,
//! and its mistakes, each reported at its line and column.

use kinodyn::model::{ErrorKind, Extension, Model, ModelKind};

const UNICYCLE: &str = r#"format = 1
name = "u"
[coordinates]
x = {}
y = {}
theta = { kind = "angle" }
[kinematics]
inputs = ["v", "omega"]
G = [["cos(theta)", 0], ["sin(theta)", 0], [0, 1]]
"#;

#[test]
fn a_top_level_extension_makes_the_dynamic_extension() {
    let m = Model::from_str(&format!("extension = \"dynamic\"\n{UNICYCLE}"), "u.toml").unwrap();
    assert_eq!(m.kind(), ModelKind::DynamicExtension);
    assert_eq!(m.kind().as_str(), "dynamic_extension");
    assert_eq!(m.extension(), Some(Extension::Dynamic));
    assert_eq!(m.inputs(), ["v_dot", "omega_dot"]);
}

#[test]
fn the_built_in_vehicles_have_a_dynamic_variant() {
    for (name, rates) in [
        ("unicycle", ["v_dot", "omega_dot"]),
        ("car_rwd", ["v_dot", "omega_dot"]),
        ("car_fwd", ["v_dot", "omega_dot"]),
        ("differential_drive", ["omega_r_dot", "omega_l_dot"]),
    ] {
        let base = Model::load(name).unwrap();
        assert_eq!(base.kind(), ModelKind::Kinematic);
        let m = base.with_variant("dynamic").unwrap();
        assert_eq!(m.kind(), ModelKind::DynamicExtension, "{name}");
        assert_eq!(m.inputs(), rates, "{name}");
        assert_eq!(m.kinematics_g(), base.kinematics_g(), "{name}: the same G");
    }
}

#[test]
fn an_unknown_extension_is_an_error_at_its_value() {
    let e = Model::from_str(&format!("extension = \"hybrid\"\n{UNICYCLE}"), "u.toml").unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Value);
    assert_eq!(e.line_col(), Some((1, 13)));
    assert!(e.message().contains("\"dynamic\""), "{e}");
}

#[test]
fn the_extension_needs_a_kinematic_model_with_g() {
    let src = "extension = \"dynamic\"\n[coordinates]\nx = {}\ny = {}\ntheta = {}\n[constraints]\npfaffian = [[\"sin(theta)\", \"-cos(theta)\", 0]]\n";
    let e = Model::from_str(src, "c.toml").unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Structure);
    assert!(e.message().contains("kinematics.G"), "{e}");
    let src = "extension = \"dynamic\"\n[coordinates]\nq = {}\n[inputs]\nnames = [\"u\"]\n[dynamics]\nmass_matrix = [[1]]\ninput_matrix = [[1]]\n";
    let e = Model::from_str(src, "d.toml").unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Structure);
    assert_eq!(e.line_col(), Some((1, 13)));
    assert!(e.message().contains("[dynamics]"), "{e}");
}

#[test]
fn a_rate_name_that_clashes_is_reported() {
    // A parameter named `v_dot` clashes with the rate of the pseudo-velocity `v`.
    let src = format!("extension = \"dynamic\"\n{UNICYCLE}[parameters]\nv_dot = 1.0\n");
    let e = Model::from_str(&src, "u.toml").unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Name);
    assert!(e.message().contains("v_dot"), "{e}");
}

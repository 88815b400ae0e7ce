//! A model file whose pieces contradict each other (a G that does not fit the
//! constraints, a mass matrix with an identically zero determinant, an unsatisfiable
//! holonomic constraint) is bad input: every command exits 2 before any work, naming
//! the file, line and column of the key at fault.

mod common;

use common::kinodyn;

fn write(name: &str, text: &str) -> String {
    let path = std::env::temp_dir().join(format!("kinodyn_{name}_{}.toml", std::process::id()));
    std::fs::write(&path, text).expect("a temporary model file");
    path.to_str().expect("a UTF-8 path").to_string()
}

#[track_caller]
fn exits_2_at(file: &str, at: &str, needle: &str) {
    for args in [
        vec!["derive", file],
        vec!["analyze", file],
        vec!["show", file],
    ] {
        let out = kinodyn(&args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(&format!("{file}:{at}: ")), "{args:?}: {err}");
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn a_g_that_does_not_fit_the_constraints_exits_2_at_g() {
    let f = write(
        "wrong_g",
        "[coordinates]\nx = {}\ny = {}\ntheta = { kind = \"angle\" }\n[constraints]\npfaffian = [[\"sin(theta)\", \"-cos(theta)\", 0]]\n[kinematics]\nG = [[\"sin(theta)\", 0], [\"cos(theta)\", 0], [0, 1]]\n",
    );
    exits_2_at(&f, "8:5", "does not fit the constraints");
}

#[test]
fn a_mass_matrix_with_zero_determinant_exits_2_at_mass_matrix() {
    let f = write(
        "singular_mass",
        "[coordinates]\np = {}\nq = { kind = \"angle\" }\n[parameters]\nm = 1\n[dynamics]\nmass_matrix = [[\"m\", \"m*cos(q)\"], [\"m*cos(q)\", \"m*cos(q)^2\"]]\n",
    );
    exits_2_at(&f, "7:15", "identically 0");
}

#[test]
fn an_unsatisfiable_holonomic_constraint_exits_2_at_its_entry() {
    let f = write(
        "holonomic_one",
        "[coordinates]\nx = {}\ny = {}\n[constraints]\nholonomic = [\"1\"]\n[kinematics]\nG = [[1], [0]]\n",
    );
    exits_2_at(&f, "5:14", "constraints.holonomic entry 1");
}

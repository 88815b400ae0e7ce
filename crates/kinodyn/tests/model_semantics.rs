//! Models whose pieces cannot mean anything together are refused when loaded, with
//! the position of the key at fault: a G that does not fit the constraints, a mass
//! matrix whose determinant vanishes identically, a holonomic constraint with no
//! solution. Positions are found in the source text by the test itself.

use kinodyn::model::{ErrorKind, Model};

/// 1-based (line, column) of the text right after the first `prefix` in `src` (the
/// value of the key `prefix` ends with).
fn position(src: &str, prefix: &str) -> (usize, usize) {
    let at = src.find(prefix).expect("the prefix is in the source") + prefix.len();
    let before = &src[..at];
    let line = before.matches('\n').count() + 1;
    let col = before.len() - before.rfind('\n').map_or(0, |i| i + 1) + 1;
    (line, col)
}

#[track_caller]
fn refused(src: &str, kind: ErrorKind, at: &str, needle: &str) {
    let e = Model::from_str(src, "test.toml").expect_err("the model is refused");
    assert_eq!(e.kind(), kind, "{e}");
    assert_eq!(e.line_col(), Some(position(src, at)), "{e}");
    assert!(e.message().contains(needle), "`{needle}` not in: {e}");
}

const UNICYCLE_ROW: &str = "[coordinates]\nx = {}\ny = {}\ntheta = { kind = \"angle\" }\n[constraints]\npfaffian = [[\"sin(theta)\", \"-cos(theta)\", 0]]\n";

#[test]
fn a_given_g_that_breaks_the_constraint_is_refused_at_g() {
    // (sin θ, cos θ, 0) gives aᵀg = sin²θ − cos²θ ≢ 0.
    let src = format!(
        "{UNICYCLE_ROW}[kinematics]\nG = [[\"sin(theta)\", 0], [\"cos(theta)\", 0], [0, 1]]\n"
    );
    refused(
        &src,
        ErrorKind::NotFeasible,
        "G = ",
        "column 1 of G is not feasible",
    );
}

#[test]
fn a_given_g_with_too_few_columns_is_refused_at_g() {
    // One feasible column of the two that the single row leaves.
    let src =
        format!("{UNICYCLE_ROW}[kinematics]\nG = [[\"cos(theta)\"], [\"sin(theta)\"], [0]]\n");
    refused(&src, ErrorKind::NotFeasible, "G = ", "leave n - rank A = 2");
}

#[test]
fn a_given_g_with_dependent_columns_is_refused_at_g() {
    let src = format!(
        "{UNICYCLE_ROW}[kinematics]\nG = [[\"cos(theta)\", \"2*cos(theta)\"], [\"sin(theta)\", \"2*sin(theta)\"], [0, 0]]\n"
    );
    refused(&src, ErrorKind::NotFeasible, "G = ", "dependent");
}

#[test]
fn a_fitting_g_loads() {
    let src = format!(
        "{UNICYCLE_ROW}[kinematics]\nG = [[\"cos(theta)\", 0], [\"sin(theta)\", 0], [0, 1]]\n"
    );
    Model::from_str(&src, "test.toml").unwrap();
}

#[test]
fn a_mass_matrix_with_identically_zero_determinant_is_refused_at_mass_matrix() {
    // det [[m, m cos q], [m cos q, m cos²q]] = 0 for every q.
    let src = "[coordinates]\np = {}\nq = { kind = \"angle\" }\n[parameters]\nm = 1\n[dynamics]\nmass_matrix = [[\"m\", \"m*cos(q)\"], [\"m*cos(q)\", \"m*cos(q)^2\"]]\n";
    refused(src, ErrorKind::Singular, "mass_matrix = ", "identically 0");
    // A parameter at 0 in the file is the same mistake.
    let src = "[coordinates]\nz = {}\n[parameters]\nm = 0\n[dynamics]\nmass_matrix = [[\"m\"]]\n";
    refused(src, ErrorKind::Singular, "mass_matrix = ", "identically 0");
}

#[test]
fn a_mass_matrix_singular_only_on_a_thin_set_loads() {
    // det = m² sin²q vanishes at q = 0 only: a singular configuration, not a bad file.
    let src = "[coordinates]\np = {}\nq = { kind = \"angle\" }\n[parameters]\nm = 1\n[dynamics]\nmass_matrix = [[\"m\", \"m*cos(q)\"], [\"m*cos(q)\", \"m\"]]\n";
    Model::from_str(src, "test.toml").unwrap();
}

fn with_holonomic(h: &str) -> String {
    format!(
        "[coordinates]\nx = {{}}\ny = {{}}\ntheta = {{ kind = \"angle\" }}\n[parameters]\nl = 2\n[constraints]\nholonomic = [\"x - y\", \"{h}\"]\n"
    )
}

#[test]
fn an_unsatisfiable_holonomic_constraint_is_refused_at_its_entry() {
    for h in [
        "1",
        "l",
        "x^2 + y^2 + 1",
        "sin(theta) + 2",
        "-l - cos(x)^2",
        "0",
    ] {
        let src = with_holonomic(h);
        refused(
            &src,
            ErrorKind::Unsatisfiable,
            "\"x - y\", ",
            "constraints.holonomic entry 2",
        );
    }
}

#[test]
fn satisfiable_holonomic_constraints_load() {
    for h in [
        "x^2 + y^2 - l^2",
        "sin(theta) - 1",
        "x^2 - y^2 + 1",
        "l*cos(theta) - x",
    ] {
        Model::from_str(&with_holonomic(h), "test.toml").unwrap();
    }
}

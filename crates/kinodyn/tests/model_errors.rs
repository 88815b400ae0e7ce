//! Each kind of mistake in a model file gives one error naming its line and column.
//! Lines and columns are counted by hand in the sources below (1-based, in characters).

use kinodyn::model::{ErrorKind, Model, ModelError};
use miette::Diagnostic;

fn err(src: &str) -> ModelError {
    match Model::from_str(src, "test.toml") {
        Ok(_) => panic!("expected an error for:\n{src}"),
        Err(e) => e,
    }
}

#[track_caller]
fn check(src: &str, kind: ErrorKind, at: (usize, usize), needle: &str) {
    let e = err(src);
    assert_eq!(e.kind(), kind, "{e}");
    assert_eq!(e.line_col(), Some(at), "{e}");
    assert!(e.message().contains(needle), "`{needle}` not in: {e}");
    assert!(
        e.to_string()
            .starts_with(&format!("test.toml:{}:{}: ", at.0, at.1)),
        "{e}"
    );
}

/// A one-coordinate dynamic model with `extra` lines appended to `[dynamics]`.
fn one_mass(extra: &str) -> String {
    format!(
        "[coordinates]\nz = {{}}\n[parameters]\nm = 2\nc = 0.5\n[inputs]\nnames = [\"u\"]\n[dynamics]\nmass_matrix = [[\"m\"]]\ninput_matrix = [[1]]\n{extra}"
    )
}

#[test]
fn toml_syntax() {
    check(
        "[coordinates]\nx = = 1\n",
        ErrorKind::Toml,
        (2, 5),
        "invalid string",
    );
    check(
        "[coordinates]\nx = {}\n[kinematics]\nG = [[1]\n",
        ErrorKind::Toml,
        (5, 1),
        "invalid array; expected `]`",
    );
    check(
        "[parameters]\na = \"1\"\n",
        ErrorKind::Toml,
        (2, 5),
        "expected a number",
    );
    check(
        &one_mass("potential = true\n"),
        ErrorKind::Toml,
        (11, 13),
        "expected an expression",
    );
}

#[test]
fn unknown_section_or_key() {
    check(
        "[coordinates]\nx = {}\n[dynamic]\n",
        ErrorKind::UnknownKey,
        (3, 2),
        "unknown field `dynamic`",
    );
    check(
        &one_mass("mas_matrix = 1\n"),
        ErrorKind::UnknownKey,
        (11, 1),
        "expected one of `mass_matrix`",
    );
    check(
        "[coordinates]\nx = { knd = \"angle\" }\n",
        ErrorKind::UnknownKey,
        (2, 7),
        "unknown field `knd`",
    );
    check(
        "[parameters]\na = { value = 1, units = \"m\" }\n",
        ErrorKind::UnknownKey,
        (2, 18),
        "unknown field `units`",
    );
    check(
        "[coordinates]\nx = { kind = \"angel\" }\n",
        ErrorKind::Toml,
        (2, 14),
        "unknown variant `angel`",
    );
    check(
        &one_mass("[variants.v]\ndynamics.inertia = 1\n"),
        ErrorKind::UnknownKey,
        (12, 10),
        "unknown field `inertia`",
    );
}

#[test]
fn format_version() {
    check(
        "format = 2\n[coordinates]\nx = {}\n",
        ErrorKind::Format,
        (1, 10),
        "format = 2",
    );
    assert!(Model::from_str(&format!("format = 1\n{}", one_mass("")), "t").is_ok());
}

#[test]
fn expression_that_does_not_parse() {
    // `G = [["` is 7 characters; the expression starts at column 8 and ends at 17.
    check(
        "[coordinates]\ntheta = {}\n[kinematics]\nG = [[\"cos(theta\"]]\n",
        ErrorKind::Expression,
        (4, 17),
        "`)`",
    );
    check(
        &one_mass("potential = \"m * $\"\n"),
        ErrorKind::Expression,
        (11, 18),
        "unexpected character `$`",
    );
    check(
        &one_mass("potential = '''m*(z'''\n"),
        ErrorKind::Expression,
        (11, 20),
        "`)`",
    );
    // With an escape the text is not verbatim: the error sits at the string's start.
    check(
        &one_mass("potential = \"\\u0063os(z\"\n"),
        ErrorKind::Expression,
        (11, 13),
        "`)`",
    );
}

#[test]
fn symbol_out_of_place() {
    check(
        &one_mass("potential = \"m*g*z\"\n"),
        ErrorKind::UnknownSymbol,
        (11, 16),
        "unknown symbol `g`",
    );
    check(
        &one_mass("potential = \"m*z_dot^2\"\n"),
        ErrorKind::UnknownSymbol,
        (11, 16),
        "only in dynamics.forces and dynamics.dissipation",
    );
    check(
        &one_mass("potential = \"u*z\"\n"),
        ErrorKind::UnknownSymbol,
        (11, 14),
        "`u` is an input",
    );
    check(
        &one_mass("forces = [\"sin(t)\"]\n"),
        ErrorKind::UnknownSymbol,
        (11, 16),
        "time `t`",
    );
    check(
        &one_mass("forces = [\"-c*w_dot\"]\n"),
        ErrorKind::UnknownSymbol,
        (11, 15),
        "velocity (`<coordinate>_dot`)",
    );
    check(
        "[coordinates]\nx = {}\n[kinematics]\ninputs = [\"v\"]\nG = [[\"v\"]]\n",
        ErrorKind::UnknownSymbol,
        (5, 8),
        "pseudo-velocity",
    );
    // Velocities are allowed in forces and dissipation.
    let m = Model::from_str(
        &one_mass("forces = [\"-c*z_dot\"]\ndissipation = \"c*z_dot^2/2\"\n"),
        "t",
    )
    .unwrap();
    assert_eq!(
        m.forces().unwrap()[0].to_string(),
        kinodyn_sym::parse("-c*z_dot").unwrap().to_string()
    );
}

#[test]
fn matrix_of_the_wrong_shape() {
    let base = "[coordinates]\nx = {}\ny = {}\n[parameters]\nm = 1\n[inputs]\nnames = [\"u\"]\n[dynamics]\n";
    let mm = "mass_matrix = [[\"m\", 0], [0, \"m\"]]\n";
    check(
        &format!("{base}mass_matrix = [[\"m\"]]\ninput_matrix = [[1], [0]]\n"),
        ErrorKind::Shape,
        (9, 15),
        "has 1 rows; expected n = 2",
    );
    check(
        &format!("{base}mass_matrix = [[\"m\", 0], [0]]\n"),
        ErrorKind::Shape,
        (9, 26),
        "row 2 of dynamics.mass_matrix has 1 entries",
    );
    check(
        &format!("{base}{mm}input_matrix = [[1, 0], [0, 1]]\n"),
        ErrorKind::Shape,
        (10, 17),
        "expected m = 1 (one per input)",
    );
    check(
        &format!("{base}{mm}input_matrix = [[1], [0]]\nforces = [0]\n"),
        ErrorKind::Shape,
        (11, 10),
        "expected n = 2",
    );
    let kin = "[coordinates]\nx = {}\ny = {}\n";
    check(
        &format!("{kin}[kinematics]\nG = [[1], [0], [0]]\n"),
        ErrorKind::Shape,
        (5, 5),
        "has 3 rows",
    );
    check(
        &format!("{kin}[kinematics]\ninputs = [\"v\", \"w\"]\nG = [[1, 0], [0]]\n"),
        ErrorKind::Shape,
        (6, 14),
        "expected m = 2",
    );
    check(
        &format!("{kin}[kinematics]\nG = [[1, 0], [0]]\n"),
        ErrorKind::Shape,
        (5, 14),
        "rows must have equal length",
    );
    check(
        &format!("{kin}[constraints]\npfaffian = [[1, 0, 0]]\n"),
        ErrorKind::Shape,
        (5, 13),
        "has 3 entries; expected n = 2",
    );
    let body = "[coordinates]\nx = {}\n[dynamics]\n";
    check(
        &format!("{body}[[bodies]]\nname = \"b\"\nmass = 1\nposition = [\"x\"]\n"),
        ErrorKind::Shape,
        (7, 12),
        "expected 2 (planar) or 3",
    );
    check(
        &format!(
            "{body}gravity = [0, 0, -9.81]\n[[bodies]]\nname = \"b\"\nmass = 1\nposition = [\"x\", 0]\n"
        ),
        ErrorKind::Shape,
        (4, 11),
        "expected d = 2",
    );
    check(
        &format!(
            "{body}[[bodies]]\nname = \"a\"\nmass = 1\nposition = [\"x\", 0]\n[[bodies]]\nname = \"b\"\nmass = 1\nposition = [\"x\", 0, 0]\n"
        ),
        ErrorKind::Shape,
        (11, 12),
        "all bodies share one space",
    );
}

#[test]
fn mass_matrix_not_symmetric() {
    let src =
        "[coordinates]\nq = {}\np = {}\n[dynamics]\nmass_matrix = [[1, \"q\"], [\"2*q\", 1]]\n";
    check(
        src,
        ErrorKind::NotSymmetric,
        (5, 27),
        "entry (2, 1) is `2*q` but entry (1, 2) is `q`",
    );
    let same = "[coordinates]\nq = {}\np = {}\n[dynamics]\nmass_matrix = [[1, \"q*2 + 1\"], [\"1 + 2*q\", 1]]\n";
    assert!(
        Model::from_str(same, "t").is_ok(),
        "equal up to order is symmetric"
    );
}

/// Symmetric entries written as different but identical functions.
#[test]
fn mass_matrix_symmetric_up_to_trigonometric_identity() {
    let src = "[coordinates]\nq = {}\np = {}\n[dynamics]\nmass_matrix = [[1, \"cos(q)^2\"], [\"1 - sin(q)^2\", 1]]\n";
    Model::from_str(src, "t").unwrap();
}

#[test]
fn duplicate_or_reserved_name() {
    check(
        "[coordinates]\nx = {}\n[parameters]\nx = 1\n",
        ErrorKind::Name,
        (4, 1),
        "already a coordinate (line 2, column 1)",
    );
    check(
        "[coordinates]\nx = {}\n[parameters]\nx_dot = 1\n",
        ErrorKind::Name,
        (4, 1),
        "already the velocity of coordinate `x`",
    );
    check(
        &one_mass("").replace("names = [\"u\"]", "names = [\"m\"]"),
        ErrorKind::Name,
        (7, 10),
        "already a parameter",
    );
    check(
        "[coordinates]\nz = {}\n[parameters]\nc = 1\n[dynamics]\n[[bodies]]\nname = \"c\"\nmass = 1\nposition = [\"z\", 0]\n",
        ErrorKind::Name,
        (7, 8),
        "already a parameter",
    );
    check(
        "[coordinates]\nx = {}\n[kinematics]\ninputs = [\"v\", \"v\"]\n",
        ErrorKind::Name,
        (4, 16),
        "already a pseudo-velocity",
    );
    check(
        "[coordinates]\nt = {}\n",
        ErrorKind::Name,
        (2, 1),
        "reserved",
    );
    check(
        "[coordinates]\nx = {}\n[parameters]\npi = 3\n",
        ErrorKind::Name,
        (4, 1),
        "reserved",
    );
    check(
        "[coordinates]\nx = {}\n[parameters]\nsin = 3\n",
        ErrorKind::Name,
        (4, 1),
        "reserved",
    );
    check(
        "[coordinates]\nx = {}\n[parameters]\n\"2k\" = 3\n",
        ErrorKind::Name,
        (4, 1),
        "not a valid name",
    );
}

#[test]
fn structure_of_sections() {
    check(
        "[coordinates]\n[dynamics]\n",
        ErrorKind::Structure,
        (1, 1),
        "no coordinates",
    );
    check(
        "[coordinates]\nx = {}\n[dynamics]\npotential = \"x^2\"\n",
        ErrorKind::Structure,
        (3, 1),
        "needs dynamics.mass_matrix, or [[bodies]]",
    );
    check(
        "[coordinates]\nx = {}\n[dynamics]\nmass_matrix = [[1]]\n[[bodies]]\nname = \"b\"\nmass = 1\nposition = [\"x\", 0]\n",
        ErrorKind::Structure,
        (4, 15),
        "not both",
    );
    check(
        &one_mass("gravity = [0, -9.81]\n"),
        ErrorKind::Structure,
        (11, 11),
        "gravity goes with [[bodies]]",
    );
    check(
        &one_mass("").replace("input_matrix = [[1]]\n", ""),
        ErrorKind::Structure,
        (7, 9),
        "input_matrix is missing",
    );
    check(
        "[coordinates]\nx = {}\n[inputs]\nnames = [\"u\"]\n[kinematics]\nG = [[1]]\n",
        ErrorKind::Structure,
        (4, 9),
        "has no [dynamics]",
    );
    check(
        "[coordinates]\nx = {}\n[kinematics]\ninputs = [\"v\"]\n",
        ErrorKind::Structure,
        (3, 1),
        "neither kinematics.G nor a constraint",
    );
    let body = "[coordinates]\nx = {}\n[dynamics]\n[[bodies]]\nname = \"b\"\nmass = 1\n";
    check(
        &format!("{body}position = [\"x\", 0]\ninertia = 1\n"),
        ErrorKind::Structure,
        (8, 11),
        "inertia and angle go together",
    );
    check(
        &format!("{body}position = [\"x\", 0, 0]\nangle = \"x\"\n"),
        ErrorKind::Structure,
        (8, 9),
        "point mass in 3-D",
    );
}

#[test]
fn error_without_a_place_names_the_file() {
    let e = err("[coordinates]\nx = {}\n[parameters]\nm = 1\n");
    assert_eq!(e.line_col(), None);
    assert!(e.message().contains("nothing to derive"), "{e}");
    assert_eq!(e.to_string(), format!("test.toml: {}", e.message()));
}

#[test]
fn value_not_finite() {
    check(
        "[coordinates]\nx = {}\n[parameters]\nk = nan\n",
        ErrorKind::Value,
        (4, 1),
        "not a finite number",
    );
    check(
        &one_mass("potential = inf\n"),
        ErrorKind::Value,
        (11, 13),
        "not a finite number",
    );
}

#[test]
fn unknown_variant() {
    let m = Model::load("planar_2link").unwrap();
    let e = m.with_variant("joint2_only").unwrap_err();
    assert_eq!(e.kind(), ErrorKind::UnknownVariant);
    assert_eq!(e.line_col(), None);
    assert!(
        e.message()
            .contains("unknown variant `joint2_only`; it has: joint1_only"),
        "{e}"
    );
    let e = Model::load("acrobot")
        .unwrap()
        .with_variant("x")
        .unwrap_err();
    assert!(e.message().contains("it has none"), "{e}");
}

#[test]
fn variant_errors_point_into_the_variant() {
    let src = one_mass("[variants.wide]\ndynamics.input_matrix = [[1, 0]]\n");
    let m = Model::from_str(&src, "test.toml").unwrap();
    let e = m.with_variant("wide").unwrap_err();
    assert_eq!(
        (e.kind(), e.line_col()),
        (ErrorKind::Shape, Some((12, 26))),
        "{e}"
    );
}

#[test]
fn unknown_parameter_override() {
    let m = Model::load("pendulum").unwrap();
    let e = m.with_params(&[("mass", 2.0)]).unwrap_err();
    assert_eq!(
        (e.kind(), e.line_col()),
        (ErrorKind::UnknownParameter, None)
    );
    assert!(
        e.message()
            .contains("unknown parameter `mass`; the parameters are: m, l, g"),
        "{e}"
    );
    let e = m.with_params(&[("m", f64::NAN)]).unwrap_err();
    assert_eq!(e.kind(), ErrorKind::Value);
}

#[test]
fn missing_file_or_model() {
    let e = Model::load("no/such/model.toml").unwrap_err();
    assert_eq!(
        (e.kind(), e.line_col(), e.origin()),
        (ErrorKind::Io, None, "no/such/model.toml")
    );
    assert!(
        e.message().contains("not a built-in model (unicycle,"),
        "{e}"
    );
}

#[test]
fn diagnostic_carries_source_and_label() {
    let src = one_mass("potential = \"m*g*z\"\n");
    let e = err(&src);
    let labels: Vec<_> = e.labels().unwrap().collect();
    assert_eq!(labels.len(), 1);
    let offset = src.find("g*z").unwrap();
    assert_eq!((labels[0].offset(), labels[0].len()), (offset, 1));
    assert!(e.source_code().is_some());
}

#[test]
fn a_parameter_that_makes_a_denominator_zero_is_refused() {
    // The car's G has tan(phi)/l: l = 0 leaves it undefined at every state.
    let car = Model::load("car_rwd").unwrap();
    let e = car.with_params(&[("l", 0.0)]).unwrap_err();
    assert_eq!((e.kind(), e.line_col()), (ErrorKind::Value, None), "{e}");
    for needle in ["kinematics.G[2][0]", "tan(phi)", "l = 0"] {
        assert!(e.message().contains(needle), "`{needle}` not in: {e}");
    }
    // Any other wheelbase is bound, and G₃₁ is tan(φ)/l at a point.
    let short = car.with_params(&[("l", 0.5)]).unwrap();
    let g = short.kinematics_g().unwrap();
    let values = [("phi", 0.3), ("l", 0.5)];
    let v = kinodyn_sym::eval(&g[2][0], &values).unwrap();
    assert!((v - 0.3f64.tan() / 0.5).abs() < 1e-15, "{v}");

    // A denominator that is a sum of parameters, 0 at the values of the file: refused
    // when the file is read; a parameter that is 0 in a numerator only is fine.
    let src = one_mass("potential = \"m*z^2/(m - 2*c - 1)\"");
    let e = err(&src);
    assert_eq!(e.kind(), ErrorKind::Value, "{e}");
    assert!(e.message().contains("dynamics.potential"), "{e}");
    assert!(e.message().contains("c = 0.5, m = 2"), "{e}");
    let fine = Model::from_str(&one_mass("potential = \"(m - 2)*z^2/c\""), "t.toml").unwrap();
    assert!(fine.with_params(&[("m", 2.0)]).is_ok());
    assert!(fine.with_params(&[("c", 0.0)]).is_err());
}

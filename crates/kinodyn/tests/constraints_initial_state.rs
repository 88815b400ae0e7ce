//! The holonomic check of an initial configuration: hᵢ(q) and its scale against
//! closed forms, the relative tolerance, the first violated row named with its
//! place, and a constant constraint refused when the model is read.

use kinodyn::constraints::{
    HOLONOMIC_TOLERANCE, HolonomicError, check_holonomic, holonomic_residuals, holonomic_scales,
};
use kinodyn::model::{ErrorKind, Model};

fn point_pendulum() -> Model {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/tests/data/constrained/point_pendulum.toml"
    );
    Model::load(path).unwrap()
}

#[test]
fn residual_is_h_at_the_configuration() {
    // h = x² + y² − l², l = 1: zero on the circle, r² − 1 off it
    let m = point_pendulum();
    for phi in [0.0f64, 0.3, 2.0, -1.1] {
        let r = holonomic_residuals(&m, &[phi.sin(), -phi.cos()]);
        assert!(r[0].abs() < 1e-15, "{r:?}");
        assert!(check_holonomic(&m, &[phi.sin(), -phi.cos()], 1e-12).is_ok());
        let (x, y) = (1.2 * phi.sin(), -1.2 * phi.cos());
        let r = holonomic_residuals(&m, &[x, y]);
        assert!((r[0] - (1.44 - 1.0)).abs() < 1e-14, "{r:?}");
    }
    // the parameters enter at their current values: l = 2 moves the circle
    let m2 = m.with_params(&[("l", 2.0)]).unwrap();
    assert!(holonomic_residuals(&m2, &[0.0, -2.0])[0].abs() < 1e-15);
}

#[test]
fn a_configuration_off_the_constraint_names_the_row_residual_and_place() {
    let m = point_pendulum();
    match check_holonomic(&m, &[0.5, 0.0], 1e-6) {
        Err(HolonomicError::Violated {
            at,
            row,
            residual,
            scale,
            ..
        }) => {
            assert_eq!(row, 1);
            assert!((residual - (0.25 - 1.0)).abs() < 1e-15);
            // s = max(1, |x²| + |y²| + |l²|) = 0.25 + 0 + 1
            assert!((scale - 1.25).abs() < 1e-15, "{scale}");
            // line 27 of the file, at the entry's opening quote
            assert!(at.ends_with("point_pendulum.toml:27:14: "), "{at}");
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        check_holonomic(&m, &[0.5], 1e-6),
        Err(HolonomicError::Length {
            expected: 2,
            got: 1
        })
    ));
}

#[test]
fn the_tolerance_is_relative_to_the_size_of_the_terms() {
    // l = 1000: a point of the circle computed in doubles has |h| up to ~10⁶·2⁻⁵²,
    // above an absolute 10⁻¹², within τ·s = 10⁻⁹ · 2·10⁶
    let m = point_pendulum().with_params(&[("l", 1000.0)]).unwrap();
    for phi in [0.1f64, 0.7, 1.3, 2.9] {
        let q = [1000.0 * phi.sin(), -1000.0 * phi.cos()];
        let s = holonomic_scales(&m, &q)[0];
        assert!((s - 2e6).abs() < 1e-6, "{s}");
        assert!(
            check_holonomic(&m, &q, HOLONOMIC_TOLERANCE).is_ok(),
            "{phi}"
        );
        // 10⁻⁶ off radially: h ≈ 2·10⁶·10⁻⁶ = 2, relative 10⁻⁶ > τ
        let off = [q[0] * (1.0 + 1e-6), q[1] * (1.0 + 1e-6)];
        let r = holonomic_residuals(&m, &off)[0];
        assert!((r - 2.000001).abs() < 1e-6, "{r}");
        assert!(check_holonomic(&m, &off, HOLONOMIC_TOLERANCE).is_err());
    }
    // a small constraint is held to the absolute τ: s = max(1, …) = 1
    let small = point_pendulum().with_params(&[("l", 1e-3)]).unwrap();
    assert_eq!(holonomic_scales(&small, &[1e-3, 0.0]), [1.0]);
}

#[test]
fn a_constant_constraint_is_refused_when_the_model_is_read() {
    for (h, why) in [
        ("1", "never zero"),
        ("0", "constrains nothing"),
        ("pi", "never zero"),
    ] {
        let text = format!("[coordinates]\nx = {{}}\n[constraints]\nholonomic = [\"{h}\"]\n");
        let e = Model::from_str(&text, "never.toml").unwrap_err();
        assert_eq!(e.kind(), ErrorKind::Unsatisfiable, "{e}");
        assert_eq!(e.line_col(), Some((4, 14)), "{e}");
        assert!(e.to_string().contains(why), "{e}");
    }
}

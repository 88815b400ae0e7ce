//! The holonomic check of an initial configuration: hᵢ(q) and its scale against
//! closed forms, the relative tolerance, the first violated row named with its
//! place, and a constant constraint refused when the model is read; the check of
//! initial velocities against A(q)ᵀq̇ = 0; a batch's draws checked with their
//! parameters.

use kinodyn::constraints::{
    ConstraintSource, HOLONOMIC_TOLERANCE, HolonomicError, InitialStateCheck, InitialStateError,
    Tolerances, VELOCITY_TOLERANCE, VelocityError, check_holonomic, check_velocities,
    holonomic_residuals, holonomic_scales,
};
use kinodyn::model::{ErrorKind, Model};
use kinodyn::sim::batch::{BatchSpec, Nominal, check_draws};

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

#[test]
fn velocities_are_checked_against_every_constraint_row() {
    // the unicycle's Pfaffian row sin θ ẋ − cos θ ẏ = 0
    let uni = Model::load("unicycle_dynamic").unwrap();
    for theta in [0.0f64, 0.4, 2.5, -1.2] {
        let q = [0.3, -0.7, theta];
        let rolling = [2.0 * theta.cos(), 2.0 * theta.sin(), 0.7];
        assert!(check_velocities(&uni, &q, &rolling, VELOCITY_TOLERANCE).is_ok());
        // a slip of 0.1 m/s across the heading: e = sin θ·(−0.1 sin θ) − cos θ·(0.1 cos θ)
        let slip = [
            rolling[0] - 0.1 * theta.sin(),
            rolling[1] + 0.1 * theta.cos(),
            0.7,
        ];
        match check_velocities(&uni, &q, &slip, VELOCITY_TOLERANCE) {
            Err(VelocityError::Violated {
                residual,
                constraint,
                scale,
                ..
            }) => {
                assert!((residual + 0.1).abs() < 1e-14, "{residual}");
                assert_eq!(constraint, ConstraintSource::Pfaffian(0));
                // s = max(1, |sin θ ẋ| + |cos θ ẏ|)
                let s = (theta.sin() * slip[0]).abs() + (theta.cos() * slip[1]).abs();
                assert!((scale - s.max(1.0)).abs() < 1e-15, "{scale}");
            }
            other => panic!("{theta}: {other:?}"),
        }
    }
    // a holonomic row at velocity level, ∇hᵀq̇ = 2x ẋ + 2y ẏ, named at its entry
    let m = point_pendulum();
    let q = [0.6, -0.8];
    assert!(check_velocities(&m, &q, &[0.8, 0.6], VELOCITY_TOLERANCE).is_ok());
    match check_velocities(&m, &q, &[1.0, 0.0], VELOCITY_TOLERANCE) {
        Err(VelocityError::Violated {
            at,
            residual,
            constraint,
            ..
        }) => {
            assert!((residual - 1.2).abs() < 1e-15, "{residual}");
            assert_eq!(constraint, ConstraintSource::Holonomic(0));
            assert!(at.ends_with("point_pendulum.toml:27:14: "), "{at}");
        }
        other => panic!("{other:?}"),
    }
    assert!(matches!(
        check_velocities(&m, &q, &[1.0], VELOCITY_TOLERANCE),
        Err(VelocityError::Length {
            expected: 2,
            got: 1
        })
    ));
}

#[test]
fn a_batch_check_finds_the_first_draw_off_the_constraints_with_its_parameters() {
    // the point pendulum at (0.6, −0.8), the radius l drawn in [0.99, 1.01): only a
    // draw within τ·s = 10⁻⁹·(1 + l²) of l = 1 passes, so run 0 is refused, and the
    // check evaluates h with that run's l
    let m = point_pendulum();
    let check = InitialStateCheck::new(&m, Tolerances::default());
    let nominal = Nominal {
        states: vec!["x".into(), "y".into(), "phi_dot".into()],
        x0: vec![0.6, -0.8, 0.5],
        params: vec!["m".into(), "l".into(), "g".into()],
    };
    let spec = |vary: &str, runs| BatchSpec {
        runs,
        seed: 7,
        vary: vec![vary.parse().unwrap()],
    };
    let refused = check_draws(&spec("l=0.99..1.01", 5), &nominal, |d| {
        check.check(&d.x0[..2], None, &d.params)
    })
    .unwrap()
    .expect("a draw off the circle");
    assert_eq!(refused.run, 0);
    let l = refused.draw.params[0].1;
    match refused.error {
        InitialStateError::Holonomic(HolonomicError::Violated { residual, .. }) => {
            assert!(
                (residual - (1.0 - l * l)).abs() < 1e-15,
                "{residual} at l = {l}"
            );
        }
        other => panic!("{other:?}"),
    }
    // drawing the mass leaves the circle alone: every draw passes
    let none = check_draws(&spec("m=1..2", 50), &nominal, |d| {
        check.check(&d.x0[..2], None, &d.params)
    })
    .unwrap();
    assert!(none.is_none(), "{none:?}");
    // the first refused run in run order, with the batch's own draw of it
    let all = kinodyn::sim::batch::draws(&spec("m=1..2", 50), &nominal).unwrap();
    let first = all.iter().position(|d| d.params[0].1 > 1.8).unwrap();
    let refused = check_draws(&spec("m=1..2", 50), &nominal, |d| {
        if d.params[0].1 > 1.8 { Err(()) } else { Ok(()) }
    })
    .unwrap()
    .expect("a mass over 1.8 kg");
    assert_eq!((refused.run, &refused.draw), (first, &all[first]));
}

//! A model of the wrong kind is the one `model::WrongKind` error, whichever module
//! asks: it names what was asked for, the kinds that have it and the model's kind.

use kinodyn::codegen::{CodegenError, Parameters, Target, xdot_function};
use kinodyn::compiled::{CompiledKinematics, CompiledSystemError, KinematicSystem};
use kinodyn::constrained_dynamics::{ConstrainedDynamics, ConstrainedDynamicsError};
use kinodyn::derive::DeriveError;
use kinodyn::mechanics::equations_of_motion;
use kinodyn::model::{Model, ModelKind};
use kinodyn::sim::System;

#[test]
fn a_dynamic_model_has_no_compiled_kinematics() {
    let err = CompiledKinematics::from_model(&Model::load("pendulum").unwrap()).unwrap_err();
    let CompiledSystemError::Derive(DeriveError::WrongKind(w)) = &err else {
        panic!("{err:?}")
    };
    assert_eq!((w.model.as_str(), w.kind), ("pendulum", ModelKind::Dynamic));
    assert!(err.to_string().contains("`pendulum` is dynamic"), "{err}");
}

#[test]
fn kinematics_derived_from_the_constraints_compile() {
    // The unicycle given by its rolling constraint alone: G = ((cos θ, sin θ, 0),
    // (0, 0, 1)), so q̇ = (v₁ cos θ, v₁ sin θ, v₂).
    let file = "[coordinates]\nx = {}\ny = {}\ntheta = { kind = \"angle\" }\n\
                [constraints]\npfaffian = [[\"sin(theta)\", \"-cos(theta)\", \"0\"]]\n";
    let model = Model::from_str(file, "unicycle_constraints.toml").unwrap();
    let sys = KinematicSystem::from_model(&model).unwrap();
    assert_eq!(sys.input_names(), ["v1", "v2"]);
    let (theta, v1, v2) = (0.7f64, 2.0, -0.5);
    let mut dx = [0.0; 3];
    sys.rhs(0.0, &[0.0, 0.0, theta], &[v1, v2], &mut dx)
        .unwrap();
    let expected = [v1 * theta.cos(), v1 * theta.sin(), v2];
    for (a, b) in dx.iter().zip(expected) {
        assert!((a - b).abs() < 1e-14, "{dx:?} vs {expected:?}");
    }
}

#[test]
fn the_cholesky_xdot_code_needs_an_unconstrained_dynamic_model() {
    let model = Model::load("unicycle_dynamic").unwrap();
    assert_eq!(model.kind(), ModelKind::NonholonomicDynamic);
    let eom = equations_of_motion(&model).unwrap();
    let values = model.parameter_bindings();
    let err = xdot_function(&eom, Target::C, &Parameters::Folded(&values), "xdot").unwrap_err();
    let CodegenError::WrongKind(w) = &err else {
        panic!("{err:?}")
    };
    assert_eq!(w.needed, &[ModelKind::Dynamic]);
    assert!(
        err.to_string()
            .ends_with("need a dynamic model; `unicycle_dynamic` is nonholonomic_dynamic"),
        "{err}"
    );
}

#[test]
fn an_unconstrained_model_has_no_constrained_dynamics() {
    let err = ConstrainedDynamics::from_model(&Model::load("pendulum").unwrap()).unwrap_err();
    let ConstrainedDynamicsError::WrongKind(w) = &err else {
        panic!("{err:?}")
    };
    assert_eq!(w.needed, &[ModelKind::NonholonomicDynamic]);
    assert_eq!(w.kind, ModelKind::Dynamic);
}

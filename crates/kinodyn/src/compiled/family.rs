//! The systems of one model that differ only in parameter values p: a batch draws
//! p per run and takes that run's system from the family.
//!
//! How a member is made depends on the form:
//!
//! Every form keeps every parameter as an input of its tapes (the model derived
//! once): q̇ = G(q, p)v, M(q, p)q̈ + b(q, q̇, p) = B(q, p)u, the dynamic extension
//! q̇ = G(q, p)v, v̇ = a, the reduced model M(q, p)v̇ + b(q, v, p) = B(q, p)u, the
//! multiplier form and the pseudo-acceleration form (whose det(GᵀS) ≠ 0 is checked
//! at the nominal p). A member is a clone of the nominal system with p set: nothing
//! is derived or compiled per run. A p at which the model degenerates (a mass
//! matrix that is not positive definite, an expression that is not finite, such as
//! a division by a parameter drawn 0) ends that run with a failure status, and the
//! other runs go on.

use super::build::applicable_form;
use super::compiled_system::InvalidDraw;
use super::names::{coordinate_names, symbol_names};
use super::{
    CompiledDynamics, CompiledSystem, CompiledSystemError, DynamicSystem, ExtendedSystem, Form,
    MultiplierSystem, ParametricKinematicSystem, PseudoAccelerationSystem, ReducedSystem,
    SystemSpec, TreeSystem, dynamic_state_names,
};
use crate::constrained_dynamics::ConstrainedDynamics;
use crate::derive::kinematics;
use crate::mechanics::equations_of_motion;
use crate::model::Model;
use crate::sim::System;
use kinodyn_sym::Symbol;

/// The systems of one model in one form, one per set of parameter values.
///
/// `Send` and not `Sync`, like its systems: clone it per thread (what is compiled
/// or derived once is shared by the clones).
///
/// ```
/// use kinodyn::compiled::{self, SystemSpec};
/// use kinodyn::model::Model;
/// use kinodyn::sim::System;
/// let car = Model::load("car_rwd").unwrap();
/// let family = compiled::family(&car, &SystemSpec::default()).unwrap();
/// let short = family.instance(&[("l", 1.0)]);
/// let mut qdot = [0.0; 4];
/// short.rhs(0.0, &[0.0, 0.0, 0.0, 0.5], &[1.0, 0.0], &mut qdot).unwrap();
/// assert!((qdot[2] - 0.5f64.tan() / 1.0).abs() < 1e-15); // θ̇ = v tan φ / l at l = 1 m
/// ```
#[derive(Debug, Clone)]
pub struct SystemFamily {
    nominal: CompiledSystem,
    /// Every parameter with its nominal value, in file order (empty for a family
    /// of one system).
    parameters: Vec<(String, f64)>,
    members: Members,
}

/// How a member is made from the parameter values.
#[derive(Debug, Clone)]
enum Members {
    /// Every member is the nominal system.
    One,
    /// The parameters are tape inputs of the nominal system; a member sets them.
    TapeInputs,
    /// A kinematic tree: a member is the model's tree at its parameter values
    /// (evaluating the bodies' numbers, nothing derived).
    Tree(Box<Model>),
}

impl SystemFamily {
    /// A family of one system: every member is `system`, whatever the draw.
    pub fn single(system: CompiledSystem) -> SystemFamily {
        SystemFamily {
            nominal: system,
            parameters: Vec::new(),
            members: Members::One,
        }
    }

    /// The system at the model's own parameter values.
    pub fn nominal(&self) -> &CompiledSystem {
        &self.nominal
    }

    /// The parameters a member may set, with their nominal values, in file order.
    pub fn parameters(&self) -> &[(String, f64)] {
        &self.parameters
    }

    /// The member with the parameters of `draw` set (by name; the others nominal).
    ///
    /// # Panics
    /// In debug builds, when `draw` names a parameter the family does not have
    /// (programmer misuse: a family of one system has none).
    pub fn instance<S: AsRef<str>>(&self, draw: &[(S, f64)]) -> CompiledSystem {
        debug_assert!(
            draw.iter()
                .all(|(n, _)| self.parameters.iter().any(|(p, _)| p == n.as_ref())),
            "every drawn name is a parameter of the family"
        );
        if draw.is_empty() || self.parameters.is_empty() {
            return self.nominal.clone();
        }
        let values: Vec<f64> = self
            .parameters
            .iter()
            .map(|(name, nominal)| {
                draw.iter()
                    .find(|(n, _)| n.as_ref() == name)
                    .map_or(*nominal, |(_, v)| *v)
            })
            .collect();
        match &self.members {
            Members::One => self.nominal.clone(),
            Members::Tree(model) => {
                let pairs: Vec<(&str, f64)> = self
                    .parameters
                    .iter()
                    .zip(&values)
                    .map(|((n, _), v)| (n.as_str(), *v))
                    .collect();
                match model
                    .with_params(&pairs)
                    .and_then(|m| TreeSystem::from_model(&m))
                {
                    Ok(t) => CompiledSystem::Tree(t),
                    Err(e) => CompiledSystem::InvalidDraw(InvalidDraw {
                        reason: e.to_string(),
                        states: self.nominal.state_names(),
                        inputs: self.nominal.input_names(),
                    }),
                }
            }
            Members::TapeInputs => {
                let mut member = self.nominal.clone();
                match &mut member {
                    CompiledSystem::ParametricKinematic(k) => k.set_parameters(&values),
                    CompiledSystem::Unconstrained(d) => {
                        let mut dynamics = d.dynamics().clone();
                        dynamics.set_parameters(&values);
                        *d = DynamicSystem::new(dynamics, d.state_names(), d.input_names());
                    }
                    CompiledSystem::DynamicExtension(e) => e.set_parameters(&values),
                    CompiledSystem::Reduced(r) => r.set_parameters(&values),
                    CompiledSystem::Multipliers(k) => k.set_parameters(&values),
                    CompiledSystem::PseudoAccelerations(a) => a.set_parameters(&values),
                    CompiledSystem::Kinematic(_)
                    | CompiledSystem::Tree(_)
                    | CompiledSystem::InvalidDraw(_) => {
                        unreachable!("a family's members keep their parameters as tape inputs")
                    }
                }
                member
            }
        }
    }
}

/// The family of `model`'s systems in the form `spec` asks for, one per set of
/// parameter values (see the module docs for how a member is made). Its nominal
/// member is [`super::system`]'s, except that it keeps its parameters as tape
/// inputs (equal to the folded ones to rounding).
///
/// Fails as [`super::system`] does.
pub fn family(model: &Model, spec: &SystemSpec) -> Result<SystemFamily, CompiledSystemError> {
    super::with_backend(spec.backend, || build(model, spec))
}

/// [`family`] with the backend chosen.
fn build(model: &Model, spec: &SystemSpec) -> Result<SystemFamily, CompiledSystemError> {
    let form = applicable_form(model, spec)?;
    let parameters: Vec<(String, f64)> = model
        .parameters()
        .iter()
        .map(|p| (p.name.clone(), p.value))
        .collect();
    let (nominal, members) = match form {
        Form::Kinematic => {
            let g = kinematics(model)?;
            let k = ParametricKinematicSystem::new(
                &model.coordinate_symbols(),
                &g.g,
                &model.parameter_bindings(),
                coordinate_names(model),
                symbol_names(&g.inputs),
            )?;
            (CompiledSystem::ParametricKinematic(k), Members::TapeInputs)
        }
        Form::Unconstrained if model.is_spatial() => (
            CompiledSystem::Tree(TreeSystem::from_model(model)?),
            Members::Tree(Box::new(model.clone())),
        ),
        Form::Unconstrained => {
            let eom = equations_of_motion(model)?;
            let symbols: Vec<Symbol> = model.parameters().iter().map(|p| p.symbol).collect();
            let values: Vec<f64> = model.parameters().iter().map(|p| p.value).collect();
            let dynamics = CompiledDynamics::with_parameter_inputs(&eom, &symbols, &values)?;
            let system = DynamicSystem::new(
                dynamics,
                dynamic_state_names(model),
                model.inputs().to_vec(),
            );
            (CompiledSystem::Unconstrained(system), Members::TapeInputs)
        }
        Form::Reduced => {
            let c = ConstrainedDynamics::from_model(model)?;
            let r = ReducedSystem::with_parameter_inputs(&c, &model.parameter_bindings())?;
            (CompiledSystem::Reduced(r), Members::TapeInputs)
        }
        Form::Multipliers { baumgarte } => {
            let c = ConstrainedDynamics::from_model(model)?;
            let k = MultiplierSystem::with_parameter_inputs(
                &c,
                &model.parameter_bindings(),
                baumgarte,
                dynamic_state_names(model),
            )?;
            (CompiledSystem::Multipliers(k), Members::TapeInputs)
        }
        Form::DynamicExtension => {
            let e = ExtendedSystem::with_parameter_inputs(model)?;
            (CompiledSystem::DynamicExtension(e), Members::TapeInputs)
        }
        Form::PseudoAccelerations => {
            let a = PseudoAccelerationSystem::with_parameter_inputs(model)?;
            (CompiledSystem::PseudoAccelerations(a), Members::TapeInputs)
        }
    };
    Ok(SystemFamily {
        nominal,
        parameters,
        members,
    })
}

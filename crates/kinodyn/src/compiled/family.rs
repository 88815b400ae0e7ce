//! The systems of one model that differ only in parameter values p: a batch draws
//! p per run and takes that run's system from the family.
//!
//! How a member is made depends on the form:
//!
//! - q̇ = G(q, p)v and M(q, p)q̈ + b(q, q̇, p) = B(q, p)u keep every parameter as an
//!   input of their tapes: a member is a clone of the nominal system with p set,
//!   nothing is compiled per run.
//! - The reduced and multiplier forms keep their symbolic constrained model
//!   (derived once) and compile it with the member's p folded in.
//! - The dynamic extension and the pseudo-acceleration form are built again from
//!   the model file at p (the latter checks det(GᵀS) ≠ 0 at each p).
//!
//! A member whose p cannot be compiled (a value that makes an expression
//! non-finite) is a [`CompiledSystem::InvalidDraw`]: a run of it ends with the
//! status `non_finite` and the reason, and the other runs go on.

use super::build::{applicable_form, coordinate_names, symbol_names};
use super::{
    Baumgarte, CompiledDynamics, CompiledSystem, CompiledSystemError, DynamicSystem, Form,
    InvalidDraw, MultiplierSystem, ParametricKinematicSystem, ReducedSystem, SystemSpec,
    dynamic_state_names, system,
};
use crate::constrained_dynamics::ConstrainedDynamics;
use crate::derive::kinematics;
use crate::mechanics::equations_of_motion;
use crate::model::Model;
use crate::sim::System;
use kinodyn_sym::Symbol;
use std::sync::Arc;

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
    /// A member is compiled at its parameter values.
    Compiled(Arc<Compile>),
}

/// What a member is compiled from.
#[derive(Debug)]
enum Compile {
    /// The symbolic constrained model, in the reduced or the multiplier form.
    Constrained {
        dynamics: Box<ConstrainedDynamics>,
        baumgarte: Option<Baumgarte>,
        symbols: Vec<Symbol>,
        state_names: Vec<String>,
    },
    /// The model file, in a form.
    File { model: Box<Model>, form: Form },
}

impl Compile {
    /// The member at `values`, one per parameter of `parameters` (file order).
    fn member(
        &self,
        parameters: &[(String, f64)],
        values: &[f64],
    ) -> Result<CompiledSystem, CompiledSystemError> {
        match self {
            Compile::Constrained {
                dynamics,
                baumgarte,
                symbols,
                state_names,
            } => {
                let values: Vec<(Symbol, f64)> = symbols
                    .iter()
                    .copied()
                    .zip(values.iter().copied())
                    .collect();
                Ok(match baumgarte {
                    None => CompiledSystem::Reduced(ReducedSystem::new(dynamics, &values)?),
                    Some(b) => CompiledSystem::Multipliers(MultiplierSystem::new(
                        dynamics,
                        &values,
                        *b,
                        state_names.clone(),
                    )?),
                })
            }
            Compile::File { model, form } => {
                let named: Vec<(&str, f64)> = parameters
                    .iter()
                    .zip(values)
                    .map(|((n, _), v)| (n.as_str(), *v))
                    .collect();
                system(&model.with_params(&named)?, &SystemSpec::in_form(*form))
            }
        }
    }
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
            Members::TapeInputs => {
                let mut member = self.nominal.clone();
                match &mut member {
                    CompiledSystem::ParametricKinematic(k) => k.set_parameters(&values),
                    CompiledSystem::Unconstrained(d) => {
                        let mut dynamics = d.dynamics().clone();
                        dynamics.set_parameters(&values);
                        *d = DynamicSystem::new(dynamics, d.state_names(), d.input_names());
                    }
                    _ => unreachable!("only these systems keep their parameters as tape inputs"),
                }
                member
            }
            Members::Compiled(compile) => {
                compile
                    .member(&self.parameters, &values)
                    .unwrap_or_else(|e| {
                        CompiledSystem::InvalidDraw(InvalidDraw {
                            reason: format!("the parameters drawn: {e}"),
                            states: self.nominal.state_names(),
                            inputs: self.nominal.input_names(),
                        })
                    })
            }
        }
    }
}

/// The family of `model`'s systems in the form `spec` asks for, one per set of
/// parameter values (see the module docs for how a member is made). Its nominal
/// member is [`system`]'s, except that q̇ = G(q)v and M q̈ + b = B u keep their
/// parameters as tape inputs (equal to the folded ones to rounding).
///
/// Fails as [`system`] does.
pub fn family(model: &Model, spec: &SystemSpec) -> Result<SystemFamily, CompiledSystemError> {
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
        Form::Reduced | Form::Multipliers { .. } => {
            let compile = Compile::Constrained {
                dynamics: Box::new(ConstrainedDynamics::from_model(model)?),
                baumgarte: match form {
                    Form::Multipliers { baumgarte } => Some(baumgarte),
                    _ => None,
                },
                symbols: model.parameters().iter().map(|p| p.symbol).collect(),
                state_names: dynamic_state_names(model),
            };
            let values: Vec<f64> = parameters.iter().map(|(_, v)| *v).collect();
            let nominal = compile.member(&parameters, &values)?;
            (nominal, Members::Compiled(Arc::new(compile)))
        }
        Form::DynamicExtension | Form::PseudoAccelerations => {
            let nominal = system(model, &SystemSpec::in_form(form))?;
            let compile = Compile::File {
                model: Box::new(model.clone()),
                form,
            };
            (nominal, Members::Compiled(Arc::new(compile)))
        }
    };
    Ok(SystemFamily {
        nominal,
        parameters,
        members,
    })
}

//! The [`System`] a model is simulated as, and the family of systems a batch draws
//! its parameters from.
//!
//! - A kinematic model is q̇ = G(q)v with the pseudo-velocities v as inputs
//!   ([`KinematicSystem`]).
//! - An unconstrained dynamic model is ẋ = (q̇, M(q)⁻¹(B(q)u − b(q, q̇))) with
//!   x = (q, q̇) and the energy T + V as diagnostic ([`DynamicSystem`]).
//! - A constrained dynamic model is simulated in a `--form` (its reduced model, or
//!   with the multipliers λ); [`build`] says which forms this build offers.
//!
//! Where a batch varies parameters, every parameter stays an input of the compiled
//! tapes, so that each run sets its draw without compiling again.

use super::parametric::ParametricKinematics;
use crate::input::BadInput;
use clap::ValueEnum;
use kinodyn::compiled::{CompiledDynamics, DynamicSystem, KinematicSystem};
use kinodyn::mechanics::equations_of_motion;
use kinodyn::model::{Model, ModelKind};
use kinodyn::sim::{System, SystemError};

/// How a constrained dynamic model is simulated.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum Form {
    /// The reduced model in the state (q, v), q̇ = G(q)v: M = GᵀKG, B = GᵀS.
    Reduced,
    /// The full coordinates with the multipliers λ of K q̈ + n = Aλ + S u.
    Multipliers,
}

impl Form {
    /// The form's name as the command line spells it.
    pub fn name(self) -> &'static str {
        match self {
            Form::Reduced => "reduced",
            Form::Multipliers => "multipliers",
        }
    }
}

/// A model as a simulated system.
#[derive(Debug, Clone)]
pub enum SimSystem {
    /// M(q)q̈ + b(q, q̇) = B(q)u in the state (q, q̇).
    Dynamic(DynamicSystem),
    /// q̇ = G(q)v with the parameters folded in.
    Kinematic(KinematicSystem),
    /// q̇ = G(q)v with the parameters as tape inputs.
    KinematicWithParameters(ParametricKinematics),
}

impl SimSystem {
    fn inner(&self) -> &dyn System {
        match self {
            SimSystem::Dynamic(s) => s,
            SimSystem::Kinematic(s) => s,
            SimSystem::KinematicWithParameters(s) => s,
        }
    }
}

impl System for SimSystem {
    fn dim(&self) -> usize {
        self.inner().dim()
    }
    fn n_inputs(&self) -> usize {
        self.inner().n_inputs()
    }
    fn rhs(&self, t: f64, x: &[f64], u: &[f64], dx: &mut [f64]) -> Result<(), SystemError> {
        self.inner().rhs(t, x, u, dx)
    }
    fn energy(&self, x: &[f64]) -> Option<f64> {
        self.inner().energy(x)
    }
    fn constraint_residual(&self, x: &[f64]) -> Option<f64> {
        self.inner().constraint_residual(x)
    }
    fn state_names(&self) -> Vec<String> {
        self.inner().state_names()
    }
    fn input_names(&self) -> Vec<String> {
        self.inner().input_names()
    }
}

/// The systems of one model that differ only in parameter values: the nominal
/// system, and the nominal values of the parameters that are tape inputs (empty
/// when they are folded in).
#[derive(Debug, Clone)]
pub struct Family {
    /// The system at the nominal parameter values.
    pub nominal: SimSystem,
    /// The parameters kept as tape inputs, with their nominal values, in tape order.
    pub parameters: Vec<(String, f64)>,
}

impl Family {
    /// The system with the parameters of `draw` set (the others nominal).
    pub fn instance(&self, draw: &[(String, f64)]) -> SimSystem {
        if draw.is_empty() || self.parameters.is_empty() {
            return self.nominal.clone();
        }
        let values: Vec<f64> = self
            .parameters
            .iter()
            .map(|(name, nominal)| {
                draw.iter()
                    .find(|(n, _)| n == name)
                    .map_or(*nominal, |(_, v)| *v)
            })
            .collect();
        match &self.nominal {
            SimSystem::Dynamic(d) => {
                let mut dynamics = d.dynamics().clone();
                dynamics.set_parameters(&values);
                SimSystem::Dynamic(DynamicSystem::new(
                    dynamics,
                    d.state_names(),
                    d.input_names(),
                ))
            }
            SimSystem::KinematicWithParameters(k) => {
                let mut k = k.clone();
                k.set_parameters(&values);
                SimSystem::KinematicWithParameters(k)
            }
            SimSystem::Kinematic(_) => self.nominal.clone(),
        }
    }
}

/// The system MODEL is simulated as, in `form` for a constrained dynamic model;
/// with `parametric`, the parameters stay tape inputs (for a batch that varies
/// them).
///
/// `--form` on an unconstrained model is a [`BadInput`]; a form this build does
/// not offer is a failure that says so.
pub fn build(
    m: &Model,
    model_arg: &str,
    form: Option<Form>,
    parametric: bool,
) -> anyhow::Result<Family> {
    let kind = m.kind();
    match (kind, form) {
        (ModelKind::Kinematic | ModelKind::Dynamic, Some(f)) => Err(BadInput(format!(
            "--form {}: MODEL `{model_arg}` is an unconstrained {} model; --form chooses \
             how a constrained dynamic model is simulated",
            f.name(),
            kind.as_str()
        ))
        .into()),
        (ModelKind::Kinematic, None) => kinematic(m, model_arg, parametric),
        (ModelKind::Dynamic, None) => dynamic(m, parametric),
        (ModelKind::NonholonomicDynamic, form) => {
            let form = form.unwrap_or(Form::Reduced);
            Err(anyhow::anyhow!(
                "MODEL `{model_arg}` is a constrained dynamic model (K q_ddot + n = A lambda \
                 + S u with constraints); simulating it in the `{}` form (--form {}) is not \
                 available in this build",
                form.name(),
                form.name()
            ))
        }
    }
}

/// The parameters of `m` with their values, in file order.
fn parameter_values(m: &Model) -> Vec<(String, f64)> {
    m.parameters()
        .iter()
        .map(|p| (p.name.clone(), p.value))
        .collect()
}

fn kinematic(m: &Model, model_arg: &str, parametric: bool) -> anyhow::Result<Family> {
    if m.kinematics_g().is_none() {
        return Err(BadInput(format!(
            "MODEL `{model_arg}` is kinematic but gives no G(q) ([kinematics] G) to integrate"
        ))
        .into());
    }
    if parametric {
        let k = ParametricKinematics::from_model(m)?;
        return Ok(Family {
            nominal: SimSystem::KinematicWithParameters(k),
            parameters: parameter_values(m),
        });
    }
    Ok(Family {
        nominal: SimSystem::Kinematic(KinematicSystem::from_model(m)?),
        parameters: Vec::new(),
    })
}

fn dynamic(m: &Model, parametric: bool) -> anyhow::Result<Family> {
    if !parametric {
        return Ok(Family {
            nominal: SimSystem::Dynamic(DynamicSystem::from_model(m)?),
            parameters: Vec::new(),
        });
    }
    let eom = equations_of_motion(m)?;
    let symbols: Vec<_> = m.parameters().iter().map(|p| p.symbol).collect();
    let values: Vec<f64> = m.parameters().iter().map(|p| p.value).collect();
    let dynamics = CompiledDynamics::with_parameter_inputs(&eom, &symbols, &values)?;
    let system = DynamicSystem::new(
        dynamics,
        kinodyn::compiled::dynamic_state_names(m),
        m.inputs().to_vec(),
    );
    Ok(Family {
        nominal: SimSystem::Dynamic(system),
        parameters: parameter_values(m),
    })
}

//! The [`System`] a model is simulated as, and the family of systems a batch draws
//! its parameters from.
//!
//! - A kinematic model is q̇ = G(q)v with the pseudo-velocities v as inputs
//!   ([`KinematicSystem`]).
//! - An unconstrained dynamic model is ẋ = (q̇, M(q)⁻¹(B(q)u − b(q, q̇))) with
//!   x = (q, q̇) and the energy T + V as diagnostic ([`DynamicSystem`]).
//! - The dynamic extension of a kinematic model is q̇ = G(q)v, v̇ = a in the state
//!   (q, v), the accelerations a being its inputs ([`ExtendedSystem`]).
//! - A constrained dynamic model is simulated in a `--form`: its reduced model
//!   q̇ = G(q)v, M v̇ + b = B u in the state (q, v) ([`ReducedSystem`], the default),
//!   or the multiplier form K q̈ + n = Aλ + S u with Baumgarte-stabilised
//!   constraints in the state (q, q̇) ([`MultiplierSystem`]); both report the
//!   constraint residual max |Aᵀq̇|.
//!
//! Where a batch varies parameters, every parameter stays an input of the compiled
//! tapes, so that each run sets its draw without compiling again.

use super::parametric::ParametricKinematics;
use crate::input::BadInput;
use clap::ValueEnum;
use kinodyn::compiled::{
    Baumgarte, CompiledDynamics, DynamicSystem, KinematicSystem, MultiplierSystem,
    PseudoAccelerationSystem, ReducedSystem, dynamic_state_names,
};
use kinodyn::constrained_dynamics::ConstrainedDynamics;
use kinodyn::dynamic_extension::ExtendedSystem;
use kinodyn::mechanics::equations_of_motion;
use kinodyn::model::{Model, ModelKind};
use kinodyn::sim::{System, SystemError};
use kinodyn_sym::Symbol;
use std::sync::Arc;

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
    /// The reduced model of a constrained dynamic model, state (q, v).
    Reduced(ReducedSystem),
    /// The multiplier form of a constrained dynamic model, state (q, q̇).
    Multipliers(MultiplierSystem),
    /// The dynamic extension q̇ = G(q)v, v̇ = a of a kinematic model, state (q, v).
    Extended(ExtendedSystem),
    /// The reduced model of a constrained dynamic model driven by its
    /// pseudo-accelerations a = v̇ (realised by u = B⁻¹(Ma + b)), state (q, v).
    PseudoAcceleration(PseudoAccelerationSystem),
    /// A batch draw whose parameter values the model cannot be compiled with (a
    /// value making an expression non-finite): every evaluation fails with the
    /// reason, so that the run ends with status `non_finite`.
    Invalid(InvalidDraw),
}

/// A system that cannot be evaluated, with the names of the system it stands for.
#[derive(Debug, Clone)]
pub struct InvalidDraw {
    reason: String,
    states: Vec<String>,
    inputs: Vec<String>,
}

impl System for InvalidDraw {
    fn dim(&self) -> usize {
        self.states.len()
    }
    fn n_inputs(&self) -> usize {
        self.inputs.len()
    }
    fn rhs(&self, _t: f64, _x: &[f64], _u: &[f64], _dx: &mut [f64]) -> Result<(), SystemError> {
        Err(SystemError::NonFinite(self.reason.clone()))
    }
    fn state_names(&self) -> Vec<String> {
        self.states.clone()
    }
    fn input_names(&self) -> Vec<String> {
        self.inputs.clone()
    }
}

impl SimSystem {
    fn inner(&self) -> &dyn System {
        match self {
            SimSystem::Dynamic(s) => s,
            SimSystem::Kinematic(s) => s,
            SimSystem::KinematicWithParameters(s) => s,
            SimSystem::Reduced(s) => s,
            SimSystem::Multipliers(s) => s,
            SimSystem::Extended(s) => s,
            SimSystem::PseudoAcceleration(s) => s,
            SimSystem::Invalid(s) => s,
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
    /// For a model whose parameters a batch varies but whose compiled form keeps
    /// them folded in: what is compiled again at each draw.
    pub recompile: Option<Arc<Recompile>>,
}

/// What a batch compiles again at each parameter draw.
#[derive(Debug)]
pub enum Recompile {
    /// A constrained dynamic model's symbolic model, in a form.
    Constrained(Box<ConstrainedFamily>),
    /// The model file, with the function that builds its system (a dynamic
    /// extension, or a constrained model driven by its pseudo-accelerations).
    File {
        /// The model at its nominal parameter values.
        model: Box<Model>,
        /// The system of the model with a draw's parameter values.
        build: fn(&Model) -> Result<SimSystem, String>,
    },
}

impl Recompile {
    /// The system at `values`, one per entry of `parameters` (every parameter,
    /// named, in file order).
    fn compile(&self, parameters: &[(String, f64)], values: &[f64]) -> Result<SimSystem, String> {
        match self {
            Recompile::Constrained(c) => c.compile(values),
            Recompile::File { model, build } => {
                let named: Vec<(&str, f64)> = parameters
                    .iter()
                    .zip(values)
                    .map(|((n, _), v)| (n.as_str(), *v))
                    .collect();
                build(&model.with_params(&named).map_err(|e| e.to_string())?)
            }
        }
    }
}

/// A constrained dynamic model in a form, with the symbols of its parameters.
#[derive(Debug)]
pub struct ConstrainedFamily {
    dynamics: ConstrainedDynamics,
    form: Form,
    baumgarte: Baumgarte,
    symbols: Vec<Symbol>,
    state_names: Vec<String>,
}

impl ConstrainedFamily {
    /// The system at the parameter values `values` (one per symbol).
    fn compile(&self, values: &[f64]) -> Result<SimSystem, String> {
        let values: Vec<(Symbol, f64)> = self
            .symbols
            .iter()
            .copied()
            .zip(values.iter().copied())
            .collect();
        let built = match self.form {
            Form::Reduced => ReducedSystem::new(&self.dynamics, &values).map(SimSystem::Reduced),
            Form::Multipliers => MultiplierSystem::new(
                &self.dynamics,
                &values,
                self.baumgarte,
                self.state_names.clone(),
            )
            .map(SimSystem::Multipliers),
        };
        built.map_err(|e| e.to_string())
    }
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
            SimSystem::Reduced(_)
            | SimSystem::Multipliers(_)
            | SimSystem::Extended(_)
            | SimSystem::PseudoAcceleration(_) => match &self.recompile {
                Some(r) => r
                    .compile(&self.parameters, &values)
                    .unwrap_or_else(|reason| {
                        SimSystem::Invalid(InvalidDraw {
                            reason: format!("the parameters drawn: {reason}"),
                            states: self.nominal.state_names(),
                            inputs: self.nominal.input_names(),
                        })
                    }),
                None => self.nominal.clone(),
            },
            SimSystem::Kinematic(_) | SimSystem::Invalid(_) => self.nominal.clone(),
        }
    }
}

/// The system MODEL is simulated as, in `form` for a constrained dynamic model;
/// with `parametric`, the parameters stay tape inputs (for a batch that varies
/// them).
///
/// `--form` (and `--baumgarte`) on an unconstrained model is a [`BadInput`].
pub fn build(
    m: &Model,
    model_arg: &str,
    form: Option<Form>,
    baumgarte: Option<Baumgarte>,
    accelerations: bool,
    parametric: bool,
) -> anyhow::Result<Family> {
    let kind = m.kind();
    if accelerations && (kind != ModelKind::NonholonomicDynamic || form == Some(Form::Multipliers))
    {
        return Err(BadInput(format!(
            "--pseudo-accelerations: drives the reduced form of a constrained dynamic model \
             by a = v_dot; MODEL `{model_arg}` is a {} model{}",
            kind.as_str(),
            if form == Some(Form::Multipliers) {
                " in --form multipliers"
            } else {
                ""
            }
        ))
        .into());
    }
    let unconstrained = kind != ModelKind::NonholonomicDynamic;
    if baumgarte.is_some() && unconstrained {
        return Err(BadInput(format!(
            "--baumgarte: MODEL `{model_arg}` is an unconstrained {} model; the gains \
             stabilise the constraints of --form multipliers",
            kind.as_str()
        ))
        .into());
    }
    match (kind, form) {
        (_, Some(f)) if unconstrained => Err(BadInput(format!(
            "--form {}: MODEL `{model_arg}` is an unconstrained {} model; --form chooses \
             how a constrained dynamic model is simulated",
            f.name(),
            kind.as_str()
        ))
        .into()),
        (ModelKind::Kinematic, _) => kinematic(m, model_arg, parametric),
        (ModelKind::Dynamic, _) => dynamic(m, parametric),
        (ModelKind::DynamicExtension, _) => Ok(Family {
            nominal: SimSystem::Extended(ExtendedSystem::from_model(m)?),
            parameters: if parametric {
                parameter_values(m)
            } else {
                Vec::new()
            },
            recompile: recompile_file(m, parametric, |m| {
                ExtendedSystem::from_model(m)
                    .map(SimSystem::Extended)
                    .map_err(|e| e.to_string())
            }),
        }),
        (ModelKind::NonholonomicDynamic, _) if accelerations => Ok(Family {
            nominal: SimSystem::PseudoAcceleration(PseudoAccelerationSystem::from_model(m)?),
            parameters: if parametric {
                parameter_values(m)
            } else {
                Vec::new()
            },
            recompile: recompile_file(m, parametric, |m| {
                PseudoAccelerationSystem::from_model(m)
                    .map(SimSystem::PseudoAcceleration)
                    .map_err(|e| e.to_string())
            }),
        }),
        (ModelKind::NonholonomicDynamic, form) => {
            constrained(m, form.unwrap_or(Form::Reduced), baumgarte, parametric)
        }
    }
}

fn constrained(
    m: &Model,
    form: Form,
    baumgarte: Option<Baumgarte>,
    parametric: bool,
) -> anyhow::Result<Family> {
    if baumgarte.is_some() && form == Form::Reduced {
        return Err(BadInput(
            "--baumgarte: the reduced form keeps the constraints by construction; the gains \
             apply to --form multipliers"
                .to_string(),
        )
        .into());
    }
    let family = ConstrainedFamily {
        dynamics: ConstrainedDynamics::from_model(m)?,
        form,
        baumgarte: baumgarte.unwrap_or_default(),
        symbols: m.parameters().iter().map(|p| p.symbol).collect(),
        state_names: dynamic_state_names(m),
    };
    let values: Vec<f64> = m.parameters().iter().map(|p| p.value).collect();
    let nominal = family.compile(&values).map_err(anyhow::Error::msg)?;
    Ok(Family {
        nominal,
        parameters: if parametric {
            parameter_values(m)
        } else {
            Vec::new()
        },
        recompile: parametric.then(|| Arc::new(Recompile::Constrained(Box::new(family)))),
    })
}

/// For a batch that varies parameters (`parametric`): `m`'s file, rebuilt by
/// `build` at each draw.
fn recompile_file(
    m: &Model,
    parametric: bool,
    build: fn(&Model) -> Result<SimSystem, String>,
) -> Option<Arc<Recompile>> {
    parametric.then(|| {
        Arc::new(Recompile::File {
            model: Box::new(m.clone()),
            build,
        })
    })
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
            recompile: None,
        });
    }
    Ok(Family {
        nominal: SimSystem::Kinematic(KinematicSystem::from_model(m)?),
        parameters: Vec::new(),
        recompile: None,
    })
}

fn dynamic(m: &Model, parametric: bool) -> anyhow::Result<Family> {
    if !parametric {
        return Ok(Family {
            nominal: SimSystem::Dynamic(DynamicSystem::from_model(m)?),
            parameters: Vec::new(),
            recompile: None,
        });
    }
    let eom = equations_of_motion(m)?;
    let symbols: Vec<_> = m.parameters().iter().map(|p| p.symbol).collect();
    let values: Vec<f64> = m.parameters().iter().map(|p| p.value).collect();
    let dynamics = CompiledDynamics::with_parameter_inputs(&eom, &symbols, &values)?;
    let system = DynamicSystem::new(dynamics, dynamic_state_names(m), m.inputs().to_vec());
    Ok(Family {
        nominal: SimSystem::Dynamic(system),
        parameters: parameter_values(m),
        recompile: None,
    })
}

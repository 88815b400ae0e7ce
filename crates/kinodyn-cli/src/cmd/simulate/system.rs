//! `--form`, `--baumgarte` and `--pseudo-accelerations` as the [`Form`] a model is
//! simulated in, and the system (or, for a batch that varies parameters, the
//! family of systems) built by [`kinodyn::compiled`], its tapes evaluated by
//! machine code compiled at run time or (`--no-jit`) by the interpreter.

use crate::input::BadInput;
use clap::ValueEnum;
use kinodyn::compiled::{
    self, Backend, Baumgarte, CompiledSystemError, Form, SystemFamily, SystemSpec,
};
use kinodyn::model::Model;

/// How a constrained dynamic model is simulated (`--form`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum FormArg {
    /// The reduced model in the state (q, v), q̇ = G(q)v: M = GᵀKG, B = GᵀS.
    Reduced,
    /// The full coordinates with the multipliers λ of K q̈ + n = Aλ + S u.
    Multipliers,
}

impl FormArg {
    /// The form's name as the command line spells it.
    pub fn name(self) -> &'static str {
        match self {
            FormArg::Reduced => "reduced",
            FormArg::Multipliers => "multipliers",
        }
    }
}

/// The systems MODEL (`model_arg` on the command line) is simulated as, in the
/// form the flags ask for; with `parametric`, every member of the family sets its
/// parameters (for a batch that varies them), else the family is one system.
///
/// A flag that does not apply to the model is a [`BadInput`], before any work.
pub fn build(
    m: &Model,
    model_arg: &str,
    form: Option<FormArg>,
    baumgarte: Option<Baumgarte>,
    accelerations: bool,
    parametric: bool,
    backend: Backend,
) -> anyhow::Result<SystemFamily> {
    let spec = SystemSpec {
        form: form_of(m, model_arg, form, baumgarte, accelerations)?,
        backend,
    };
    let built = if parametric {
        compiled::family(m, &spec)
    } else {
        compiled::system(m, &spec).map(SystemFamily::single)
    };
    built.map_err(|e| match e {
        CompiledSystemError::WrongKind(_) => BadInput(format!("MODEL `{model_arg}`: {e}")).into(),
        e => anyhow::Error::new(e),
    })
}

/// The form of the flags, `None` for the model's own; a flag the model's form does
/// not take is a [`BadInput`] naming it.
fn form_of(
    m: &Model,
    model_arg: &str,
    form: Option<FormArg>,
    baumgarte: Option<Baumgarte>,
    accelerations: bool,
) -> Result<Option<Form>, BadInput> {
    let own = Form::of(m);
    let kind = m.kind().as_str();
    if accelerations && (!own.is_constrained() || form == Some(FormArg::Multipliers)) {
        return Err(BadInput(format!(
            "--pseudo-accelerations: drives the reduced form of a constrained dynamic model \
             by a = v_dot; MODEL `{model_arg}` is a {kind} model{}",
            if form == Some(FormArg::Multipliers) {
                " in --form multipliers"
            } else {
                ""
            }
        )));
    }
    if baumgarte.is_some() && !own.is_constrained() {
        return Err(BadInput(format!(
            "--baumgarte: MODEL `{model_arg}` is an unconstrained {kind} model; the gains \
             stabilise the constraints of --form multipliers"
        )));
    }
    if let (Some(f), false) = (form, own.is_constrained()) {
        return Err(BadInput(format!(
            "--form {}: MODEL `{model_arg}` is an unconstrained {kind} model; --form chooses \
             how a constrained dynamic model is simulated",
            f.name()
        )));
    }
    if baumgarte.is_some() && form != Some(FormArg::Multipliers) {
        return Err(BadInput(
            "--baumgarte: the reduced form keeps the constraints by construction; the gains \
             apply to --form multipliers"
                .to_string(),
        ));
    }
    Ok(match (form, accelerations) {
        (_, true) => Some(Form::PseudoAccelerations),
        (Some(FormArg::Multipliers), _) => Some(Form::Multipliers {
            baumgarte: baumgarte.unwrap_or_default(),
        }),
        (Some(FormArg::Reduced), _) => Some(Form::Reduced),
        (None, _) => None,
    })
}

//! The one error for "this model is not of the kind this needs": a kinematic model
//! asked for its equations of motion, a dynamic model asked for its kinematic model
//! q̇ = G(q)v, anything but a dynamic extension asked for ẋ = (G(q)v, 0) + (0, I)a.

use super::ModelKind;

/// A model of kind `kind` where one of `needed` is required.
///
/// ```
/// use kinodyn::model::{Model, ModelKind, WrongKind};
/// let e = WrongKind::new(&Model::load("unicycle").unwrap(), "the equations of motion",
///     &[ModelKind::Dynamic, ModelKind::NonholonomicDynamic]);
/// assert_eq!(e.to_string(),
///     "the equations of motion need a dynamic or nonholonomic_dynamic model; `unicycle` is kinematic");
/// ```
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{what} need a {} model; `{model}` is {}", kinds(needed), kind.as_str())]
pub struct WrongKind {
    /// The model's name.
    pub model: String,
    /// Its kind.
    pub kind: ModelKind,
    /// What was asked for, as a plural noun phrase ("the equations of motion").
    pub what: &'static str,
    /// The kinds that have it.
    pub needed: &'static [ModelKind],
}

impl WrongKind {
    /// The error for `model`, asked for `what`, which only models of the kinds `needed`
    /// have.
    pub fn new(model: &super::Model, what: &'static str, needed: &'static [ModelKind]) -> Self {
        WrongKind {
            model: model.name().to_string(),
            kind: model.kind(),
            what,
            needed,
        }
    }
}

/// "a", "a or b", "a, b or c".
fn kinds(needed: &[ModelKind]) -> String {
    let names: Vec<&str> = needed.iter().map(|k| k.as_str()).collect();
    match names.split_last() {
        None => String::new(),
        Some((last, [])) => (*last).to_string(),
        Some((last, rest)) => format!("{} or {last}", rest.join(", ")),
    }
}

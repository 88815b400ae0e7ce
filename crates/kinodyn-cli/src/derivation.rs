//! The symbolic report of a loaded model, whatever its kind: the kinematic entries
//! (see [`crate::kinematic`]) or the dynamic ones (see [`crate::dynamic`]), with the
//! parameters given by `--param` substituted by their values.

use crate::args::LoadedModel;
use crate::dynamic::{acceleration_names, dynamic_entries_and_equations};
use crate::extension;
use crate::kinematic;
use crate::report::Report;
use kinodyn::mechanics::EquationsOfMotion;
use kinodyn::model::ModelKind;
use kinodyn_sym::{Expr, subs};

/// A model's symbolic report, with the names code generation needs.
#[derive(Debug, Clone)]
pub struct Derived {
    /// The entries, in key order.
    pub report: Report<Expr>,
    /// The names of the parameters left symbolic (those not given by `--param`).
    pub parameters: Vec<String>,
    /// The names of the accelerations q̈ (`<coordinate>_ddot`).
    pub accelerations: Vec<String>,
    /// The equations of motion of a dynamic model (before `--param` substitution),
    /// derived once for the report and for whoever compiles them.
    pub equations: Option<EquationsOfMotion>,
}

/// Derives the report of `m`; with `jacobians`, also ∂ẋ/∂x and ∂ẋ/∂u.
pub fn derive(m: &LoadedModel, jacobians: bool) -> anyhow::Result<Derived> {
    let model = &m.model;
    if model.kind() == ModelKind::NonholonomicDynamic {
        let (report, accelerations) = crate::constrained::report(model, jacobians)?;
        return Ok(with_overrides(m, report, accelerations, None));
    }
    let accelerations = acceleration_names(model);
    let mut equations = None;
    let report = match model.kind() {
        ModelKind::Kinematic => kinematic::report(model, jacobians)?,
        ModelKind::DynamicExtension => extension::report(model, jacobians)?,
        kind => {
            let mut state: Vec<String> = model
                .coordinate_names()
                .into_iter()
                .map(str::to_string)
                .collect();
            state.extend(model.velocity_symbols().iter().map(|s| s.to_string()));
            let mut r = Report::new(model.name(), kind.as_str(), state, model.inputs().to_vec());
            let (entries, eom) = dynamic_entries_and_equations(model)?;
            for e in entries {
                r.insert(e);
            }
            equations = Some(eom);
            r
        }
    };
    Ok(with_overrides(m, report, accelerations, equations))
}

/// The report with the `--param` values substituted, and the names of the parameters
/// left symbolic.
fn with_overrides(
    m: &LoadedModel,
    mut report: Report<Expr>,
    accelerations: Vec<String>,
    equations: Option<EquationsOfMotion>,
) -> Derived {
    let model = &m.model;
    let map = m.override_map();
    if !map.is_empty() {
        let substituted = report.try_map(|e| {
            Ok::<_, std::convert::Infallible>(Some(
                e.value
                    .try_map(|x| Ok::<_, std::convert::Infallible>(subs(x, &map)))?,
            ))
        });
        let Ok(substituted) = substituted;
        report = substituted;
    }
    let parameters = model
        .parameters()
        .iter()
        .filter(|p| !map.contains_key(&p.symbol))
        .map(|p| p.name.clone())
        .collect();
    Derived {
        report,
        parameters,
        accelerations,
        equations,
    }
}

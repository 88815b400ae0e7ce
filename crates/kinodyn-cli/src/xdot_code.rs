//! The ẋ function that `derive --format rust|c` adds, self-contained and
//! allocation-free ([`kinodyn::codegen`]):
//!
//! - `<prefix>_xdot_cholesky` for a dynamic model: ẋ = (q̇, q̈) with M(q) q̈ = B(q)u − b(q, q̇)
//!   solved by an unrolled Cholesky factorisation;
//! - `<prefix>_xdot_kinematic` for a kinematic model: ẋ = G(q)u, the state x = q and the
//!   input u = v in two arrays, the sines and cosines by the bundled kernel in Rust
//!   (the report's `xdot` reads q and v from one array and calls `f64::sin`).
//!
//! Without `--fold-parameters` the parameters given by `--param` are substituted (as
//! in the rest of the output) and the others are read from the argument `p`, in file
//! order; with it, every parameter's value (the default, or `--param`'s) is folded
//! in as a constant and the function has no `p`.

use crate::args::LoadedModel;
use kinodyn::codegen::{Kinematics, Parameters, Target, kinematic_xdot_function, xdot_function};
use kinodyn::derive::Derivation;
use kinodyn::model::ModelKind;
use kinodyn_sym::Symbol;

/// The generated function's name after the prefix (`xdot` is the explicit-inverse
/// entry's).
pub const NAME: &str = "xdot_cholesky";

/// The kinematic model's generated function's name after the prefix (`xdot` is the
/// report's entry).
pub const KINEMATIC_NAME: &str = "xdot_kinematic";

/// The `{prefix}_xdot_cholesky` function of a dynamic model, or the
/// `{prefix}_xdot_kinematic` function of a kinematic one, in Rust (`rust = true`) or
/// C, after a blank line; empty for the other kinds.
pub fn xdot_code(
    d: &Derivation,
    loaded: &LoadedModel,
    rust: bool,
    fold: bool,
    prefix: &str,
) -> anyhow::Result<String> {
    let target = if rust { Target::Rust } else { Target::C };
    let code = if loaded.model.kind() == ModelKind::Kinematic {
        match kinematic_code(
            d,
            loaded,
            target,
            fold,
            &format!("{prefix}_{KINEMATIC_NAME}"),
        )? {
            Some(code) => code,
            None => return Ok(String::new()),
        }
    } else {
        let Some(eom) = &d.equations else {
            return Ok(String::new());
        };
        if eom.kind != ModelKind::Dynamic {
            return Ok(String::new());
        }
        dynamic_code(eom, d, loaded, target, fold, &format!("{prefix}_{NAME}"))?
    };
    Ok(if rust {
        format!("\n{code}")
    } else {
        format!("\n{}", code.replacen("#include <math.h>\n\n", "", 1))
    })
}

/// `xdot_kinematic` of a kinematic model, G(q) as given or derived from the
/// constraints (`kinodyn::derive::kinematics`).
fn kinematic_code(
    d: &Derivation,
    loaded: &LoadedModel,
    target: Target,
    fold: bool,
    name: &str,
) -> anyhow::Result<Option<String>> {
    let model = &loaded.model;
    let Some(k) = &d.kinematics else {
        return Ok(None);
    };
    let (g, v) = (&k.g, &k.inputs);
    let q = model.coordinate_symbols();
    Ok(Some(if fold {
        let values = model.parameter_bindings();
        let kin = Kinematics { q: &q, v, g };
        kinematic_xdot_function(&kin, target, &Parameters::Folded(&values), name)?
    } else {
        let g = d.bindings.apply_normal_rows(g);
        let kin = Kinematics { q: &q, v, g: &g };
        let params = left_symbolic(d);
        kinematic_xdot_function(&kin, target, &Parameters::Inputs(&params), name)?
    }))
}

/// `xdot_cholesky` of an unconstrained dynamic model.
fn dynamic_code(
    eom: &kinodyn::mechanics::EquationsOfMotion,
    d: &Derivation,
    loaded: &LoadedModel,
    target: Target,
    fold: bool,
    name: &str,
) -> anyhow::Result<String> {
    Ok(if fold {
        let values = loaded.model.parameter_bindings();
        xdot_function(eom, target, &Parameters::Folded(&values), name)?
    } else {
        let bound = &d.bindings;
        let mut eom = eom.clone();
        if !bound.is_empty() {
            eom.mass_matrix = bound.apply_normal_rows(&eom.mass_matrix);
            eom.b = eom.b.iter().map(|e| bound.apply_normal(e)).collect();
            eom.input_matrix = bound.apply_normal_rows(&eom.input_matrix);
        }
        xdot_function(&eom, target, &Parameters::Inputs(&left_symbolic(d)), name)?
    })
}

/// The parameters left symbolic (not given by `--param`), in file order: the
/// entries of `p`.
fn left_symbolic(d: &Derivation) -> Vec<Symbol> {
    d.parameters.clone()
}

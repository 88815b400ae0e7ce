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
use crate::derivation::Derived;
use kinodyn::codegen::{Kinematics, Parameters, Target, kinematic_xdot_function, xdot_function};
use kinodyn::model::ModelKind;
use kinodyn_sym::{Expr, Symbol, normal, subs};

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
    d: &Derived,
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

/// `xdot_kinematic` of a kinematic model with G(q) in its file (None without).
fn kinematic_code(
    d: &Derived,
    loaded: &LoadedModel,
    target: Target,
    fold: bool,
    name: &str,
) -> anyhow::Result<Option<String>> {
    let model = &loaded.model;
    let (Some(g), Some(v_names)) = (model.kinematics_g(), model.kinematics_inputs()) else {
        return Ok(None);
    };
    let q = model.coordinate_symbols();
    let v: Vec<Symbol> = v_names.iter().map(|n| Symbol::new(n)).collect();
    Ok(Some(if fold {
        let values = model.parameter_bindings();
        let kin = Kinematics { q: &q, v: &v, g };
        kinematic_xdot_function(&kin, target, &Parameters::Folded(&values), name)?
    } else {
        let g = substituted(g, &loaded.override_map());
        let kin = Kinematics {
            q: &q,
            v: &v,
            g: &g,
        };
        let params = left_symbolic(d);
        kinematic_xdot_function(&kin, target, &Parameters::Inputs(&params), name)?
    }))
}

/// `xdot_cholesky` of an unconstrained dynamic model.
fn dynamic_code(
    eom: &kinodyn::mechanics::EquationsOfMotion,
    d: &Derived,
    loaded: &LoadedModel,
    target: Target,
    fold: bool,
    name: &str,
) -> anyhow::Result<String> {
    Ok(if fold {
        let values = loaded.model.parameter_bindings();
        xdot_function(eom, target, &Parameters::Folded(&values), name)?
    } else {
        let map = loaded.override_map();
        let mut eom = eom.clone();
        if !map.is_empty() {
            eom.mass_matrix = substituted(&eom.mass_matrix, &map);
            eom.b = eom.b.iter().map(|e| substituted_one(e, &map)).collect();
            eom.input_matrix = substituted(&eom.input_matrix, &map);
        }
        xdot_function(&eom, target, &Parameters::Inputs(&left_symbolic(d)), name)?
    })
}

/// The rows with the `--param` values substituted (`map`), in normal form.
fn substituted(rows: &[Vec<Expr>], map: &rustc_hash::FxHashMap<Symbol, Expr>) -> Vec<Vec<Expr>> {
    rows.iter()
        .map(|r| r.iter().map(|e| substituted_one(e, map)).collect())
        .collect()
}

/// `e` with the `--param` values substituted (`map`), in normal form.
fn substituted_one(e: &Expr, map: &rustc_hash::FxHashMap<Symbol, Expr>) -> Expr {
    normal(&subs(e, map))
}

/// The parameters left symbolic (not given by `--param`), in file order: the
/// entries of `p`.
fn left_symbolic(d: &Derived) -> Vec<Symbol> {
    d.parameters.iter().map(|p| Symbol::new(p)).collect()
}

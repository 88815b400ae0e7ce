//! The `xdot_cholesky` function that `derive --format rust|c` adds for a dynamic
//! model: ẋ = (q̇, q̈) with M(q) q̈ = B(q)u − b(q, q̇) solved by an unrolled Cholesky
//! factorisation ([`kinodyn::codegen`]), self-contained and allocation-free.
//!
//! Without `--fold-parameters` the parameters given by `--param` are substituted (as
//! in the rest of the output) and the others are read from the argument `p`, in file
//! order; with it, every parameter's value (the default, or `--param`'s) is folded
//! in as a constant and the function has no `p`.

use crate::args::LoadedModel;
use crate::derivation::Derived;
use kinodyn::codegen::{Parameters, Target, xdot_function};
use kinodyn::model::ModelKind;
use kinodyn_sym::{Expr, Symbol, normal, subs};

/// The generated function's name (`xdot` is the explicit-inverse entry's).
pub const NAME: &str = "xdot_cholesky";

/// The `xdot_cholesky` function of a dynamic model in Rust (`rust = true`) or C,
/// after a blank line; empty for the other kinds.
pub fn xdot_code(
    d: &Derived,
    loaded: &LoadedModel,
    rust: bool,
    fold: bool,
) -> anyhow::Result<String> {
    let Some(eom) = &d.equations else {
        return Ok(String::new());
    };
    if eom.kind != ModelKind::Dynamic {
        return Ok(String::new());
    }
    let target = if rust { Target::Rust } else { Target::C };
    let code = if fold {
        let values = loaded.model.parameter_bindings();
        xdot_function(eom, target, &Parameters::Folded(&values), NAME)?
    } else {
        let map = loaded.override_map();
        let mut eom = eom.clone();
        if !map.is_empty() {
            let fix = |e: &Expr| normal(&subs(e, &map));
            eom.mass_matrix = eom
                .mass_matrix
                .iter()
                .map(|r| r.iter().map(fix).collect())
                .collect();
            eom.b = eom.b.iter().map(fix).collect();
            eom.input_matrix = eom
                .input_matrix
                .iter()
                .map(|r| r.iter().map(fix).collect())
                .collect();
        }
        let params: Vec<Symbol> = d.parameters.iter().map(|p| Symbol::new(p)).collect();
        xdot_function(&eom, target, &Parameters::Inputs(&params), NAME)?
    };
    Ok(if rust {
        format!("\n{code}")
    } else {
        format!("\n{}", code.replacen("#include <math.h>\n\n", "", 1))
    })
}

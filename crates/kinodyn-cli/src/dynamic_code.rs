//! The functions of the derivatives a dynamic model's generated code needs for ∂ẋ/∂x and ∂ẋ/∂u (what an
//! MPC or iLQR user needs), without a symbolic M⁻¹:
//!
//! - `dmass_dq` (each name after the model's prefix, `<prefix>_dmass_dq`): ∂M_ij/∂q_k, n × n × n, at `out[(i n + j) n + k]`;
//! - `db_dx`: ∂b_i/∂x_j, n × 2n, x = (q, q̇);
//! - `dinput_matrix_dq`: ∂B_ij/∂q_k, n × m × n, at `out[(i m + j) n + k]`.
//!
//! With q̈ = M⁻¹(Bu − b) (one solve with M, e.g. Cholesky), the Jacobians are
//!
//! ```text
//! ∂ẋ/∂x = [[0, I], [∂q̈/∂q, ∂q̈/∂q̇]],   ∂q̈/∂x_j = M⁻¹(∂(Bu − b)/∂x_j − (∂M/∂x_j) q̈),
//! ∂ẋ/∂u = [[0], [M⁻¹B]],
//! ```
//!
//! where only q enters M and B. These are the formulas of
//! `kinodyn::compiled::CompiledDynamics::jacobians`, so the generated code and
//! `eval --jacobians` compute the same numbers.

use kinodyn::derive::{Bindings, dynamics_derivatives};
use kinodyn::mechanics::EquationsOfMotion;
use kinodyn_sym::print::CodeError;
use kinodyn_sym::{Expr, Symbol};

/// One generated function: its name and the entries it writes (row-major), with
/// the layout for its doc comment.
#[derive(Debug, Clone)]
pub struct Block {
    /// The function's name.
    pub name: &'static str,
    /// What `out` holds.
    pub layout: String,
    /// The entries, in the order of `out`.
    pub entries: Vec<Expr>,
}

/// The three derivative blocks of a dynamic model (see the module docs), with the
/// bound parameters substituted: `kinodyn::derive::dynamics_derivatives`.
pub fn derivative_blocks(eom: &EquationsOfMotion, bindings: &Bindings) -> Vec<Block> {
    let (n, m) = (eom.q.len(), eom.inputs.len());
    let d = dynamics_derivatives(eom, bindings);
    vec![
        Block {
            name: "dmass_dq",
            layout: format!("dM_ij/dq_k at out[(i*{n} + j)*{n} + k]"),
            entries: d.dmass_dq,
        },
        Block {
            name: "db_dx",
            layout: format!("db_i/dx_j at out[i*{} + j], x = (q, q_dot)", 2 * n),
            entries: d.db_dx,
        },
        Block {
            name: "dinput_matrix_dq",
            layout: format!("dB_ij/dq_k at out[(i*{m} + j)*{n} + k]"),
            entries: d.dinput_matrix_dq,
        },
    ]
}

/// The blocks as Rust (`rust = true`) or C functions `{prefix}_{name}` reading `args`
/// (the state, then the parameters left symbolic); blocks without entries are left
/// out.
pub fn functions(
    blocks: &[Block],
    args: &[Symbol],
    rust: bool,
    prefix: &str,
) -> Result<String, CodeError> {
    let (open, close) = if rust { ("//", "") } else { ("/*", " */") };
    let mut out = format!(
        "\n{open} Jacobians: q_ddot = M^-1 (B u - b) (one solve with M);{close}\n\
         {open} d(q_ddot)/dx_j = M^-1 (d(B u - b)/dx_j - (dM/dx_j) q_ddot), d(q_ddot)/du = M^-1 B;{close}\n\
         {open} dfdx = [[0, I], [d(q_ddot)/dq, d(q_ddot)/dq_dot]], dfdu = [[0], [M^-1 B]].{close}\n"
    );
    for b in blocks {
        if b.entries.is_empty() {
            continue;
        }
        let outputs = [(b.layout.as_str(), b.entries.clone())];
        let name = format!("{prefix}_{}", b.name);
        let f = if rust {
            kinodyn_sym::rust_function(&name, args, &outputs)?
        } else {
            kinodyn_sym::c_function(&name, args, &outputs)?.replacen("#include <math.h>\n\n", "", 1)
        };
        out.push('\n');
        out.push_str(&f);
    }
    Ok(out)
}

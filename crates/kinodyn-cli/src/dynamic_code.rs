//! The derivatives a dynamic model's generated code needs for ∂ẋ/∂x and ∂ẋ/∂u (what an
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

use kinodyn::mechanics::EquationsOfMotion;
use kinodyn_sym::print::CodeError;
use kinodyn_sym::{Expr, Symbol, diff, normal};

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

/// The three derivative blocks of `eom` (see the module docs), in normal form.
pub fn derivative_blocks(eom: &EquationsOfMotion) -> Vec<Block> {
    let n = eom.q.len();
    let m = eom.inputs.len();
    let mut x = eom.q.clone();
    x.extend_from_slice(&eom.qdot);
    let d = |e: &Expr, s: Symbol| normal(&diff(e, s));
    let mut dm = Vec::with_capacity(n * n * n);
    for row in &eom.mass_matrix {
        for mij in row {
            dm.extend(eom.q.iter().map(|&qk| d(mij, qk)));
        }
    }
    let db: Vec<Expr> = eom
        .b
        .iter()
        .flat_map(|bi| x.iter().map(|&xj| d(bi, xj)).collect::<Vec<_>>())
        .collect();
    let mut dbm = Vec::with_capacity(n * m * n);
    for row in &eom.input_matrix {
        for bij in row {
            dbm.extend(eom.q.iter().map(|&qk| d(bij, qk)));
        }
    }
    vec![
        Block {
            name: "dmass_dq",
            layout: format!("dM_ij/dq_k at out[(i*{n} + j)*{n} + k]"),
            entries: dm,
        },
        Block {
            name: "db_dx",
            layout: format!("db_i/dx_j at out[i*{} + j], x = (q, q_dot)", 2 * n),
            entries: db,
        },
        Block {
            name: "dinput_matrix_dq",
            layout: format!("dB_ij/dq_k at out[(i*{m} + j)*{n} + k]"),
            entries: dbm,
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

#[cfg(test)]
mod tests {
    use super::*;
    use kinodyn::compiled::CompiledDynamics;
    use kinodyn::mechanics::equations_of_motion;
    use kinodyn::model::Model;
    use kinodyn_sym::eval;
    use std::collections::HashMap;

    /// Solves M y = r (n ≤ 4 here) by Gaussian elimination with partial pivoting.
    fn solve(mut a: Vec<Vec<f64>>, mut r: Vec<f64>) -> Vec<f64> {
        let n = r.len();
        for p in 0..n {
            let piv = (p..n)
                .max_by(|&i, &j| a[i][p].abs().total_cmp(&a[j][p].abs()))
                .unwrap();
            a.swap(p, piv);
            r.swap(p, piv);
            for i in p + 1..n {
                let l = a[i][p] / a[p][p];
                for j in p..n {
                    a[i][j] -= l * a[p][j];
                }
                r[i] -= l * r[p];
            }
        }
        let mut y = vec![0.0; n];
        for i in (0..n).rev() {
            let s: f64 = (i + 1..n).map(|j| a[i][j] * y[j]).sum();
            y[i] = (r[i] - s) / a[i][i];
        }
        y
    }

    /// dfdx and dfdu built by the module's formulas from the blocks' expressions
    /// agree with the compiled dynamics (what `eval --jacobians` prints).
    #[test]
    fn the_blocks_give_eval_s_jacobians() {
        for name in ["planar_2link", "boat", "cart_pole", "pendulum"] {
            let model = Model::load(name).unwrap();
            let eom = equations_of_motion(&model).unwrap();
            let blocks = derivative_blocks(&eom);
            let compiled = CompiledDynamics::from_model(&model).unwrap();
            let (n, m) = (eom.q.len(), eom.inputs.len());
            for seed in 0..3 {
                let x: Vec<f64> = (0..2 * n)
                    .map(|i| ((seed * 7 + i * 3) as f64 * 0.61).sin() * 1.7)
                    .collect();
                let u: Vec<f64> = (0..m).map(|j| 0.4 - 0.3 * (j + seed) as f64).collect();
                let mut at: HashMap<Symbol, f64> = model.parameter_values();
                for (s, v) in eom.q.iter().chain(&eom.qdot).zip(&x) {
                    at.insert(*s, *v);
                }
                let ev = |e: &Expr| eval(e, &at).unwrap();
                let mm: Vec<Vec<f64>> = eom
                    .mass_matrix
                    .iter()
                    .map(|r| r.iter().map(ev).collect())
                    .collect();
                let bb: Vec<Vec<f64>> = eom
                    .input_matrix
                    .iter()
                    .map(|r| r.iter().map(ev).collect())
                    .collect();
                let b: Vec<f64> = eom.b.iter().map(ev).collect();
                let (dm, db, dbm): (Vec<f64>, Vec<f64>, Vec<f64>) = (
                    blocks[0].entries.iter().map(ev).collect(),
                    blocks[1].entries.iter().map(ev).collect(),
                    blocks[2].entries.iter().map(ev).collect(),
                );
                let force: Vec<f64> = (0..n)
                    .map(|i| (0..m).map(|j| bb[i][j] * u[j]).sum::<f64>() - b[i])
                    .collect();
                let qdd = solve(mm.clone(), force);
                let (mut dfdx, mut dfdu) = (vec![0.0; 4 * n * n], vec![0.0; 2 * n * m]);
                compiled.jacobians(&x, &u, &mut dfdx, &mut dfdu).unwrap();
                for j in 0..2 * n {
                    let r: Vec<f64> = (0..n)
                        .map(|i| {
                            let mut v = -db[i * 2 * n + j];
                            if j < n {
                                v += (0..m).map(|c| dbm[(i * m + c) * n + j] * u[c]).sum::<f64>();
                                v -= (0..n)
                                    .map(|k| dm[(i * n + k) * n + j] * qdd[k])
                                    .sum::<f64>();
                            }
                            v
                        })
                        .collect();
                    let col = solve(mm.clone(), r);
                    for i in 0..n {
                        let want = dfdx[(n + i) * 2 * n + j];
                        assert!(
                            (col[i] - want).abs() < 1e-9 * (1.0 + want.abs()),
                            "{name} dfdx[{}][{j}]: {} vs {want}",
                            n + i,
                            col[i]
                        );
                    }
                }
                for c in 0..m {
                    let col = solve(mm.clone(), (0..n).map(|i| bb[i][c]).collect());
                    for i in 0..n {
                        let want = dfdu[(n + i) * m + c];
                        assert!(
                            (col[i] - want).abs() < 1e-9 * (1.0 + want.abs()),
                            "{name} dfdu"
                        );
                    }
                }
            }
        }
    }
}

//! The derivatives of M(q), b(q, q̇) and B(q) that the Jacobians of a dynamic model
//! need without a symbolic M⁻¹ (what an MPC or iLQR user's generated code needs):
//!
//! - ∂M_ij/∂q_k, n × n × n, flat at `(i n + j) n + k`;
//! - ∂b_i/∂x_j, n × 2n, x = (q, q̇), flat at `i 2n + j`;
//! - ∂B_ij/∂q_k, n × m × n, flat at `(i m + j) n + k`.
//!
//! With q̈ = M⁻¹(Bu − b) (one solve with M, e.g. Cholesky),
//!
//! ```text
//! ∂ẋ/∂x = [[0, I], [∂q̈/∂q, ∂q̈/∂q̇]],   ∂q̈/∂x_j = M⁻¹(∂(Bu − b)/∂x_j − (∂M/∂x_j) q̈),
//! ∂ẋ/∂u = [[0], [M⁻¹B]],
//! ```
//!
//! where only q enters M and B: the formulas of
//! [`CompiledDynamics::jacobians`](crate::compiled::CompiledDynamics::jacobians).

use super::Bindings;
use crate::mechanics::EquationsOfMotion;
use kinodyn_sym::{Expr, Symbol, diff, normal};

/// ∂M/∂q, ∂b/∂x and ∂B/∂q of a dynamic model, flat in the layouts of the module
/// docs, in normal form.
#[derive(Debug, Clone, PartialEq)]
pub struct DynamicsDerivatives {
    /// ∂M_ij/∂q_k at `(i n + j) n + k` (n³ entries).
    pub dmass_dq: Vec<Expr>,
    /// ∂b_i/∂x_j at `i 2n + j` (2n² entries).
    pub db_dx: Vec<Expr>,
    /// ∂B_ij/∂q_k at `(i m + j) n + k` (n² m entries).
    pub dinput_matrix_dq: Vec<Expr>,
}

/// The derivatives of `eom`'s M, b and B (see the module docs), with `bindings`
/// substituted after differentiating.
pub fn dynamics_derivatives(eom: &EquationsOfMotion, bindings: &Bindings) -> DynamicsDerivatives {
    let mut x = eom.q.clone();
    x.extend_from_slice(&eom.qdot);
    let d = |e: &Expr, s: Symbol| {
        let de = normal(&diff(e, s));
        bindings.apply(&de)
    };
    let by_q = |rows: &[Vec<Expr>]| -> Vec<Expr> {
        rows.iter()
            .flatten()
            .flat_map(|e| eom.q.iter().map(|&qk| d(e, qk)).collect::<Vec<_>>())
            .collect()
    };
    DynamicsDerivatives {
        dmass_dq: by_q(&eom.mass_matrix),
        db_dx: eom
            .b
            .iter()
            .flat_map(|bi| x.iter().map(|&xj| d(bi, xj)).collect::<Vec<_>>())
            .collect(),
        dinput_matrix_dq: by_q(&eom.input_matrix),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::compiled::CompiledDynamics;
    use crate::mechanics::equations_of_motion;
    use crate::model::Model;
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

    /// dfdx and dfdu built by the module's formulas from the derivatives agree with
    /// the compiled dynamics' Jacobians.
    #[test]
    fn the_derivatives_give_the_compiled_jacobians() {
        for name in ["planar_2link", "boat", "cart_pole", "pendulum"] {
            let model = Model::load(name).unwrap();
            let eom = equations_of_motion(&model).unwrap();
            let d = dynamics_derivatives(&eom, &Bindings::default());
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
                    d.dmass_dq.iter().map(ev).collect(),
                    d.db_dx.iter().map(ev).collect(),
                    d.dinput_matrix_dq.iter().map(ev).collect(),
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

//! The Jacobians of the multiplier form's ẋ = (q̇, q̈) at x = (q, q̇) ∈ ℝ²ⁿ, u ∈ ℝᵖ,
//! where z = (q̈, λ) solves the saddle-point system W(x) z = r(x, u) of the module
//! above. Differentiating W z = r in a state component xⱼ:
//!
//! ```text
//! ∂z/∂xⱼ = W⁻¹ (∂r/∂xⱼ − (∂W/∂xⱼ) z),
//! (∂W/∂xⱼ) z = (∂K/∂xⱼ q̈ − ∂A/∂xⱼ λ,  ∂Aᵀ/∂xⱼ q̈),
//! ∂r/∂xⱼ     = (∂(S u − n)/∂xⱼ,  −∂(Ȧᵀq̇)/∂xⱼ − 2α (∂Aᵀ/∂xⱼ q̇ + [j = n + c] Aᵀe_c) − β² ∂h/∂xⱼ),
//! ∂z/∂u      = W⁻¹ (S, 0),
//! ```
//!
//! and ∂q̇/∂x = (0, I), ∂q̇/∂u = 0. The derivatives of the tape's outputs (K, n,
//! S, Aᵀ, Ȧᵀq̇, h) come from evaluating the compiled tape once per state component
//! in dual numbers ([`crate::compiled::dual`]): exact to rounding, no expression
//! differentiated; W is factored once (LU with partial pivoting) for the 2n + p
//! solves.

use super::{Baumgarte, MultiplierSystem};
use crate::compiled::dual::Dual;
use crate::compiled::lu;
use crate::sim::SystemError;
use kinodyn_sym::compile::Workspace;

impl MultiplierSystem {
    /// ∂ẋ/∂x (2n × 2n) and ∂ẋ/∂u (2n × p), row-major, at x = (q, q̇) and u, with
    /// the Baumgarte gains in use (see the module docs for the formulas). Allocates
    /// its buffers. Fails with [`SystemError::SingularMassMatrix`] when the saddle
    /// matrix is singular.
    pub fn jacobians(
        &self,
        x: &[f64],
        u: &[f64],
        dfdx: &mut [f64],
        dfdu: &mut [f64],
    ) -> Result<(), SystemError> {
        let (n, p, k) = (self.n, self.p, self.k);
        let (w, ws) = (n + k, 2 * n);
        assert_eq!(x.len(), ws, "state x = (q, q_dot) has 2n entries");
        assert_eq!(u.len(), p, "u has p = {p} entries");
        assert_eq!(dfdx.len(), ws * ws, "df/dx is 2n × 2n");
        assert_eq!(dfdu.len(), ws * p, "df/du is 2n × p");
        let l = self.layout();
        let (mut qddot, mut lambda) = (vec![0.0; n], vec![0.0; k]);
        self.solve(x, u, &mut qddot, &mut lambda)?;
        // solve() leaves the tape's values at x in the scratch; W is set up again
        // here, to be factored and kept for the solves below
        let vals = self.scratch.borrow().vals.clone();
        let mut saddle = vec![0.0; w * w];
        for i in 0..n {
            saddle[i * w..i * w + n].copy_from_slice(&vals[i * n..(i + 1) * n]);
            for j in 0..k {
                let a = vals[l.a + j * n + i];
                saddle[i * w + n + j] = -a;
                saddle[(n + j) * w + i] = a;
            }
        }
        let mut pivots = vec![0; w];
        lu::factor(&mut saddle, w, &mut pivots).map_err(|_| SystemError::SingularMassMatrix)?;
        let qdot = &x[n..];
        let Baumgarte { alpha, beta } = self.baumgarte;
        let mut input: Vec<Dual> = x
            .iter()
            .chain(&self.parameters)
            .map(|&v| Dual::new(v, 0.0))
            .collect();
        let mut d = vec![Dual::new(0.0, 0.0); vals.len()];
        let mut work: Workspace<Dual> = self.tape.workspace();
        let mut rhs = vec![0.0; w];
        dfdx.fill(0.0);
        dfdu.fill(0.0);
        for i in 0..n {
            dfdx[i * ws + n + i] = 1.0; // ∂q̇/∂q̇ = I
        }
        for j in 0..ws {
            input[j].eps = 1.0;
            self.tape.eval(&input, &mut d, &mut work);
            input[j].eps = 0.0;
            for i in 0..n {
                let mut r = -d[l.nb + i].eps;
                for c in 0..p {
                    r += d[l.s + i * p + c].eps * u[c];
                }
                for c in 0..n {
                    r -= d[i * n + c].eps * qddot[c];
                }
                for c in 0..k {
                    r += d[l.a + c * n + i].eps * lambda[c];
                }
                rhs[i] = r;
            }
            for c in 0..k {
                let da_qdot: f64 = (0..n).map(|i| d[l.a + c * n + i].eps * qdot[i]).sum();
                let da_qddot: f64 = (0..n).map(|i| d[l.a + c * n + i].eps * qddot[i]).sum();
                let a_e = if j >= n {
                    vals[l.a + c * n + (j - n)]
                } else {
                    0.0
                };
                rhs[n + c] = -d[l.adq + c].eps
                    - 2.0 * alpha * (da_qdot + a_e)
                    - beta * beta * d[l.h + c].eps
                    - da_qddot;
            }
            lu::solve(&saddle, w, &pivots, &mut rhs);
            for i in 0..n {
                dfdx[(n + i) * ws + j] = rhs[i];
            }
        }
        for c in 0..p {
            rhs.fill(0.0);
            for i in 0..n {
                rhs[i] = vals[l.s + i * p + c];
            }
            lu::solve(&saddle, w, &pivots, &mut rhs);
            for i in 0..n {
                dfdu[(n + i) * p + c] = rhs[i];
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::Model;
    use crate::sim::System;

    /// The dynamic unicycle (a Pfaffian row) and the point pendulum (a holonomic
    /// row, so that β acts), with the default gains and with none: the Jacobians
    /// against central differences of ẋ with the step h = 10⁻⁶, whose error is
    /// O(h²·|∂³ẋ|) + O(ε/h) ≈ 10⁻⁹ here.
    #[test]
    fn jacobians_are_central_differences_of_xdot() {
        let pendulum = Model::load(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/data/constrained/point_pendulum.toml"
        ))
        .unwrap();
        let unicycle = Model::load("unicycle_dynamic").unwrap();
        for (model, baumgarte) in [
            (&unicycle, Baumgarte::default()),
            (&unicycle, Baumgarte::OFF),
            (&pendulum, Baumgarte::default()),
            (&pendulum, Baumgarte::critical(3.0)),
        ] {
            let s = MultiplierSystem::from_model(model, baumgarte).unwrap();
            let (ws, p) = (s.dim(), s.n_inputs());
            // a state off the constraints too, so that the Baumgarte terms count
            let x: Vec<f64> = (0..ws).map(|i| 0.3 + 0.17 * i as f64).collect();
            let u: Vec<f64> = (0..p).map(|c| 0.4 - 0.3 * c as f64).collect();
            let (mut dfdx, mut dfdu) = (vec![0.0; ws * ws], vec![0.0; ws * p]);
            s.jacobians(&x, &u, &mut dfdx, &mut dfdu).unwrap();
            let h = 1e-6;
            let xdot = |x: &[f64], u: &[f64]| {
                let mut f = vec![0.0; ws];
                s.rhs(0.0, x, u, &mut f).unwrap();
                f
            };
            let close = |got: f64, fd: f64, what: &str| {
                assert!(
                    (got - fd).abs() < 1e-7 * (1.0 + fd.abs()),
                    "{} {baumgarte:?}: {what} = {got}, central {fd}",
                    model.name()
                );
            };
            for j in 0..ws {
                let (mut xp, mut xm) = (x.clone(), x.clone());
                xp[j] += h;
                xm[j] -= h;
                let (fp, fm) = (xdot(&xp, &u), xdot(&xm, &u));
                for i in 0..ws {
                    close(
                        dfdx[i * ws + j],
                        (fp[i] - fm[i]) / (2.0 * h),
                        &format!("dfdx[{i}][{j}]"),
                    );
                }
            }
            for c in 0..p {
                let (mut up, mut um) = (u.clone(), u.clone());
                up[c] += h;
                um[c] -= h;
                let (fp, fm) = (xdot(&x, &up), xdot(&x, &um));
                for i in 0..ws {
                    close(
                        dfdu[i * p + c],
                        (fp[i] - fm[i]) / (2.0 * h),
                        &format!("dfdu[{i}][{c}]"),
                    );
                }
            }
        }
    }
}

//! The Jacobians of the reduced model's ẋ = (G(q)v, M(q)⁻¹(B(q)u − b(q, v))) at
//! x = (q, v) ∈ ℝⁿ⁺ᵐ, u ∈ ℝᵖ, by the formulas of the unconstrained case
//! ([`super::super::CompiledDynamics::jacobians`]):
//!
//! ```text
//! ∂(Gv)/∂xⱼ = (∂G/∂xⱼ) v + [j = n + c] G e_c,
//! ∂v̇/∂xⱼ   = M⁻¹ (∂B/∂xⱼ u − ∂b/∂xⱼ − (∂M/∂xⱼ) v̇),
//! ∂ẋ/∂u    = (0, M⁻¹B),
//! ```
//!
//! where the derivatives ∂M/∂xⱼ, ∂b/∂xⱼ, ∂B/∂xⱼ, ∂G/∂xⱼ of the tape's outputs come
//! from evaluating the compiled tape once per state component in dual numbers
//! ([`super::super::dual`]): exact to rounding, and no expression is
//! differentiated, so that a closed chain whose ẋ is too large to differentiate
//! symbolically (the four-bar linkage, G derived from its loop closure) costs
//! n + m evaluations of the tape.

use super::{ReducedSystem, Scratch};
use crate::compiled::cholesky::{self, NotPositiveDefinite};
use crate::compiled::dual::Dual;
use kinodyn_sym::compile::Workspace;

impl ReducedSystem {
    /// ∂ẋ/∂x ((n + m) × (n + m)) and ∂ẋ/∂u ((n + m) × p), row-major, at x = (q, v)
    /// and u (see the module docs for the formulas). Allocates its dual-number
    /// buffers. Fails when M(q) is not positive definite.
    pub fn jacobians(
        &self,
        x: &[f64],
        u: &[f64],
        dfdx: &mut [f64],
        dfdu: &mut [f64],
    ) -> Result<(), NotPositiveDefinite> {
        let (n, m, p) = (self.n, self.m, self.p);
        let w = n + m;
        assert_eq!(u.len(), p, "u has p = {p} entries");
        assert_eq!(dfdx.len(), w * w, "df/dx is (n + m) × (n + m)");
        assert_eq!(dfdu.len(), w * p, "df/du is (n + m) × p");
        let l = self.layout();
        let s = &mut *self.scratch.borrow_mut();
        self.eval(s, x);
        let Scratch {
            vals, factor, rhs, ..
        } = s;
        // v̇ = M⁻¹(Bu − b), with M factored for the solves below
        factor.copy_from_slice(&vals[..l.b]);
        cholesky::factor(factor, m)?;
        let mut vdot: Vec<f64> = (0..m)
            .map(|i| -vals[l.b + i] + (0..p).map(|c| vals[l.bm + i * p + c] * u[c]).sum::<f64>())
            .collect();
        cholesky::solve(factor, m, &mut vdot);
        let zero = Dual::new(0.0, 0.0);
        let mut input: Vec<Dual> = x
            .iter()
            .chain(&self.parameters)
            .map(|&v| Dual::new(v, 0.0))
            .collect();
        let mut d = vec![zero; vals.len()];
        let mut ws: Workspace<Dual> = self.tape.workspace();
        dfdx.fill(0.0);
        dfdu.fill(0.0);
        let v = &x[n..];
        for j in 0..w {
            input[j].eps = 1.0;
            self.tape.eval(&input, &mut d, &mut ws);
            input[j].eps = 0.0;
            for i in 0..n {
                let dgv: f64 = (0..m).map(|c| d[l.g + i * m + c].eps * v[c]).sum();
                let g = if j >= n {
                    vals[l.g + i * m + (j - n)]
                } else {
                    0.0
                };
                dfdx[i * w + j] = dgv + g;
            }
            for i in 0..m {
                let mut r = -d[l.b + i].eps;
                for c in 0..p {
                    r += d[l.bm + i * p + c].eps * u[c];
                }
                for c in 0..m {
                    r -= d[i * m + c].eps * vdot[c];
                }
                rhs[i] = r;
            }
            cholesky::solve(factor, m, rhs);
            for i in 0..m {
                dfdx[(n + i) * w + j] = rhs[i];
            }
        }
        for c in 0..p {
            for i in 0..m {
                rhs[i] = vals[l.bm + i * p + c];
            }
            cholesky::solve(factor, m, rhs);
            for i in 0..m {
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

    /// The four-bar linkage (G derived from its loop closure, m = 1) and the
    /// dynamic unicycle: the Jacobians against central differences of ẋ with the
    /// step h = 10⁻⁶, whose error is O(h²·|∂³ẋ|) + O(ε/h) ≈ 10⁻⁹ here.
    #[test]
    fn jacobians_are_central_differences_of_xdot() {
        let four_bar = Model::load(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/tests/data/constrained/four_bar.toml"
        ))
        .unwrap();
        let cases = [
            (
                four_bar,
                vec![1.0, 0.3228931474826042, 1.1122632475813838, 0.8],
                vec![0.5],
            ),
            (
                Model::load("unicycle_dynamic").unwrap(),
                vec![0.3, -0.2, 0.7, 1.5, -0.4],
                vec![0.2, -0.9],
            ),
        ];
        for (model, x, u) in cases {
            let s = ReducedSystem::from_model(&model).unwrap();
            let (w, p) = (x.len(), u.len());
            let (mut dfdx, mut dfdu) = (vec![0.0; w * w], vec![0.0; w * p]);
            s.jacobians(&x, &u, &mut dfdx, &mut dfdu).unwrap();
            let h = 1e-6;
            let central = |xp: &[f64], xm: &[f64], up: &[f64], um: &[f64]| {
                let (mut fp, mut fm) = (vec![0.0; w], vec![0.0; w]);
                s.xdot(xp, up, &mut fp).unwrap();
                s.xdot(xm, um, &mut fm).unwrap();
                (0..w)
                    .map(|i| (fp[i] - fm[i]) / (2.0 * h))
                    .collect::<Vec<_>>()
            };
            for j in 0..w {
                let (mut xp, mut xm) = (x.clone(), x.clone());
                xp[j] += h;
                xm[j] -= h;
                let fd = central(&xp, &xm, &u, &u);
                for i in 0..w {
                    let got = dfdx[i * w + j];
                    assert!(
                        (got - fd[i]).abs() < 1e-7 * (1.0 + fd[i].abs()),
                        "{}: dfdx[{i}][{j}] = {got}, central {}",
                        model.name(),
                        fd[i]
                    );
                }
            }
            for c in 0..p {
                let (mut up, mut um) = (u.clone(), u.clone());
                up[c] += h;
                um[c] -= h;
                let fd = central(&x, &x, &up, &um);
                for i in 0..w {
                    let got = dfdu[i * p + c];
                    assert!(
                        (got - fd[i]).abs() < 1e-7 * (1.0 + fd[i].abs()),
                        "{}: dfdu[{i}][{c}] = {got}, central {}",
                        model.name(),
                        fd[i]
                    );
                }
            }
        }
    }
}

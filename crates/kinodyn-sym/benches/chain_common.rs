//! The n-link planar chain's mass matrix, built from link positions (shared by benches).

use kinodyn_sym::{Expr, Symbol, diff};

/// M(q) = Σₖ mₖ Jₖᵀ Jₖ + Iₖ Jωₖᵀ Jωₖ for the n-link planar chain with joint angles
/// q1..qn measured from the downward vertical, centre of mass of link k at
/// pₖ = Σ_{j<k} lⱼ (sin θⱼ, −cos θⱼ) + lcₖ (sin θₖ, −cos θₖ), θₖ = q1 + … + qk.
/// Returns the upper triangle (row-major) as unsimplified expressions.
pub fn chain_mass_matrix(n: usize) -> Vec<Expr> {
    let q: Vec<Symbol> = (1..=n).map(|i| Symbol::new(&format!("q{i}"))).collect();
    let s = |name: &str, i: usize| Expr::sym(&format!("{name}{i}"));
    let mut theta = Vec::new();
    let mut acc = Expr::zero();
    for qi in &q {
        acc = acc + Expr::symbol(*qi);
        theta.push(acc.clone());
    }
    let mut positions = Vec::new();
    for k in 0..n {
        let (mut x, mut y) = (Expr::zero(), Expr::zero());
        for j in 0..k {
            x = x + s("l", j + 1) * theta[j].sin();
            y = y - s("l", j + 1) * theta[j].cos();
        }
        x = x + s("lc", k + 1) * theta[k].sin();
        y = y - s("lc", k + 1) * theta[k].cos();
        positions.push([x, y]);
    }
    let mut out = Vec::new();
    for i in 0..n {
        for j in i..n {
            let mut terms = Vec::new();
            for k in 0..n {
                let [x, y] = &positions[k];
                let jx = (diff(x, q[i]), diff(x, q[j]));
                let jy = (diff(y, q[i]), diff(y, q[j]));
                terms.push(s("m", k + 1) * (jx.0 * jx.1 + jy.0 * jy.1));
                let wi = diff(&theta[k], q[i]);
                let wj = diff(&theta[k], q[j]);
                terms.push(s("I", k + 1) * wi * wj);
            }
            out.push(Expr::add_all(terms));
        }
    }
    out
}

//! The pieces every kind shares: ẋ = f(x) + g(x)u, its Jacobians ∂ẋ/∂x and ∂ẋ/∂u,
//! and the constraint matrix A(q) (n × k) from its rows aᵢᵀ.

use kinodyn_sym::{Expr, Symbol, jacobian, normal};

/// ẋ = f(x) + g(x)u: entry i is fᵢ + Σⱼ gᵢⱼ uⱼ (f: N entries, g: N × m, u: m);
/// with `normalised`, in normal form.
pub fn state_derivative(f: &[Expr], g: &[Vec<Expr>], u: &[Symbol], normalised: bool) -> Vec<Expr> {
    f.iter()
        .zip(g)
        .map(|(fi, gi)| {
            let e = Expr::add_all(
                std::iter::once(fi.clone())
                    .chain(gi.iter().zip(u).map(|(gij, uj)| gij * Expr::symbol(*uj))),
            );
            if normalised { normal(&e) } else { e }
        })
        .collect()
}

/// ∂ẋ/∂x (N × N) and ∂ẋ/∂u (N × m) of `xdot`, each entry through `form`.
pub fn jacobians(
    xdot: &[Expr],
    x: &[Symbol],
    u: &[Symbol],
    form: impl Fn(&Expr) -> Expr,
) -> (Vec<Vec<Expr>>, Vec<Vec<Expr>>) {
    let shaped = |m: Vec<Vec<Expr>>| -> Vec<Vec<Expr>> {
        m.iter().map(|r| r.iter().map(&form).collect()).collect()
    };
    (shaped(jacobian(xdot, x)), shaped(jacobian(xdot, u)))
}

/// A(q), n × k, from its k rows aᵢᵀ of n entries: column i is aᵢ.
pub fn constraint_columns(rows: &[Vec<Expr>], n: usize) -> Vec<Vec<Expr>> {
    (0..n)
        .map(|i| rows.iter().map(|r| r[i].clone()).collect())
        .collect()
}

/// The normal form of `e` when it prints no longer than `e` does, else `e`: the same
/// value, in the form a reader takes in faster.
pub fn shorter_normal(e: &Expr) -> Expr {
    let n = normal(e);
    if n.to_string().len() <= e.to_string().len() {
        n
    } else {
        e.clone()
    }
}

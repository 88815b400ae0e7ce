//! The unrolled Cholesky solve of M y = r as generated code.
//!
//! For n fixed in the text: M = L Lᵀ column by column, the pivots
//! d_j = M_jj − Σ_{k<j} L_jk² tested against tol = max_i |M_ii| · n · ε, L_jj = √d_j,
//! r_j = 1/L_jj, L_ij = (M_ij − Σ_{k<j} L_ik L_jk) r_j for i > j; then
//! y_i = (r_i − Σ_{k<i} L_ik y_k) r_i forwards and z_i = (y_i − Σ_{k>i} L_ki z_k) r_i
//! backwards. The arithmetic and the test are those of
//! [`crate::compiled::CompiledDynamics::acceleration`]. Every quantity is a local
//! (`l_1_0`, `y_1`, …); a term with a factor known to be zero is left out.

use super::Target;

/// A scalar of the generated code: `None` when known to be zero, else its text (a
/// local's name or a literal).
pub type Term = Option<String>;

/// `a − Σ products`, with zero terms left out (`None` if nothing remains).
fn difference(a: &Term, products: &[(Term, Term)]) -> Term {
    let mut s = a.clone().unwrap_or_default();
    for (x, y) in products {
        if let (Some(x), Some(y)) = (x, y) {
            s = if s.is_empty() {
                format!("-{x} * {y}")
            } else {
                format!("{s} - {x} * {y}")
            };
        }
    }
    (!s.is_empty()).then_some(s)
}

/// Lines solving M z = f, given the upper triangle `m[i][j]` (j ≥ i; the rest is not
/// read) and `f`, as locals or literals. Returns the statements (without indentation
/// or trailing newlines) and the texts of z. The pivot test returns `Err(j)` (Rust) or
/// `1 + j` (C) from the enclosing function.
pub fn solve(target: Target, m: &[Vec<Term>], f: &[Term]) -> (Vec<String>, Vec<Term>) {
    let n = f.len();
    let rust = target.is_rust();
    let mut lines = Vec::new();
    let bind = |lines: &mut Vec<String>, name: &str, value: &str| {
        lines.push(if rust {
            format!("let {name} = {value};")
        } else {
            format!("const double {name} = {value};")
        });
    };
    let (abs, max) = if rust {
        ("f64::abs", "f64::max")
    } else {
        ("fabs", "fmax")
    };
    let diag: Vec<String> = (0..n)
        .map(|i| match &m[i][i] {
            Some(t) => format!("{abs}({t})"),
            None => "0.0".to_string(),
        })
        .collect();
    let scale = diag
        .iter()
        .skip(1)
        .fold(diag[0].clone(), |s, d| format!("{max}({s}, {d})"));
    bind(
        &mut lines,
        "tol",
        &format!("{scale} * {:?} * {:?}", n as f64, f64::EPSILON),
    );
    // l[i][j] for j ≤ i.
    let mut l: Vec<Vec<Term>> = vec![vec![None; n]; n];
    let mut inv: Vec<String> = Vec::with_capacity(n);
    for j in 0..n {
        let products: Vec<(Term, Term)> =
            (0..j).map(|k| (l[j][k].clone(), l[j][k].clone())).collect();
        let d = difference(&m[j][j], &products).unwrap_or_else(|| "0.0".to_string());
        bind(&mut lines, &format!("d_{j}"), &d);
        lines.push(if rust {
            format!("if d_{j}.is_nan() || d_{j} <= tol {{ return Err({j}); }}")
        } else {
            format!("if (!(d_{j} > tol)) return {};", j + 1)
        });
        let sqrt = if rust { "f64::sqrt" } else { "sqrt" };
        bind(&mut lines, &format!("l_{j}_{j}"), &format!("{sqrt}(d_{j})"));
        bind(&mut lines, &format!("r_{j}"), &format!("1.0 / l_{j}_{j}"));
        l[j][j] = Some(format!("l_{j}_{j}"));
        inv.push(format!("r_{j}"));
        for i in j + 1..n {
            let products: Vec<(Term, Term)> =
                (0..j).map(|k| (l[i][k].clone(), l[j][k].clone())).collect();
            if let Some(s) = difference(&m[j][i], &products) {
                let name = format!("l_{i}_{j}");
                let value = if products.iter().any(|(a, b)| a.is_some() && b.is_some()) {
                    format!("({s}) * r_{j}")
                } else {
                    format!("{s} * r_{j}")
                };
                bind(&mut lines, &name, &value);
                l[i][j] = Some(name);
            }
        }
    }
    let scaled = |s: Option<String>, r: &str, compound: bool| {
        s.map(|s| {
            if compound {
                format!("({s}) * {r}")
            } else {
                format!("{s} * {r}")
            }
        })
    };
    let mut y: Vec<Term> = vec![None; n];
    for i in 0..n {
        let products: Vec<(Term, Term)> = (0..i).map(|k| (l[i][k].clone(), y[k].clone())).collect();
        let compound = products.iter().any(|(a, b)| a.is_some() && b.is_some())
            || f[i]
                .as_deref()
                .is_some_and(|t| t.contains(' ') || t.starts_with('-'));
        if let Some(v) = scaled(difference(&f[i], &products), &inv[i], compound) {
            bind(&mut lines, &format!("y_{i}"), &v);
            y[i] = Some(format!("y_{i}"));
        }
    }
    let mut z: Vec<Term> = vec![None; n];
    for i in (0..n).rev() {
        let products: Vec<(Term, Term)> = (i + 1..n)
            .map(|k| (l[k][i].clone(), z[k].clone()))
            .collect();
        let compound = products.iter().any(|(a, b)| a.is_some() && b.is_some());
        if let Some(v) = scaled(difference(&y[i], &products), &inv[i], compound) {
            bind(&mut lines, &format!("z_{i}"), &v);
            z[i] = Some(format!("z_{i}"));
        }
    }
    (lines, z)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_diagonal_matrix_needs_no_off_diagonal_terms() {
        let m = vec![
            vec![Some("m_0_0".to_string()), None],
            vec![None, Some("m_1_1".to_string())],
        ];
        let f = vec![Some("f_0".to_string()), None];
        let (lines, z) = solve(Target::Rust, &m, &f);
        assert_eq!(
            lines,
            [
                "let tol = f64::max(f64::abs(m_0_0), f64::abs(m_1_1)) * 2.0 * 2.220446049250313e-16;",
                "let d_0 = m_0_0;",
                "if d_0.is_nan() || d_0 <= tol { return Err(0); }",
                "let l_0_0 = f64::sqrt(d_0);",
                "let r_0 = 1.0 / l_0_0;",
                "let d_1 = m_1_1;",
                "if d_1.is_nan() || d_1 <= tol { return Err(1); }",
                "let l_1_1 = f64::sqrt(d_1);",
                "let r_1 = 1.0 / l_1_1;",
                "let y_0 = f_0 * r_0;",
                "let z_0 = y_0 * r_0;",
            ]
        );
        assert_eq!(z, [Some("z_0".to_string()), None]);
    }
}

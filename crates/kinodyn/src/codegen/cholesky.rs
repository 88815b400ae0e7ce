//! The unrolled Cholesky solve of M z = f as generated code, in its square-root-free
//! form M = L D Lᵀ (L unit lower triangular, D diagonal).
//!
//! For n fixed in the text, column by column: the pivots
//! d_j = M_jj − Σ_{k<j} a_jk L_jk (= L̃_jj² of M = L̃ L̃ᵀ, the pivots of
//! [`crate::compiled::CompiledDynamics::acceleration`], tested the same way against
//! tol = max_i |M_ii| · n · ε), r_j = 1/d_j, a_ij = M_ij − Σ_{k<j} a_ik L_jk
//! (= L_ij d_j) and L_ij = a_ij r_j for i > j; then y_i = f_i − Σ_{k<i} L_ik y_k
//! forwards and z_i = y_i r_i − Σ_{k>i} L_ki z_k backwards. No square roots, one
//! division per pivot: a shorter chain of dependent operations than L̃ L̃ᵀ, which is
//! what counts when each call waits for the previous (an integrator's stages). The
//! second pivot's reciprocal comes from p₁ = d₀d₁ = d₀M₁₁ − a₁₀² as r₁ = d₀/p₁
//! (tested as p₁ > tol·d₀, d₀ > 0), so that it does not wait for r₀. Every
//! quantity is a local (`l_1_0`, `y_1`, …); a term with a factor known to be zero is
//! left out.
//!
//! For n = 2 with M₀₁ ≠ 0 the same pivots are tested and then Cramer's rule solves:
//! with p₁ = det M and r₁ = 1/p₁, z₀ = (M₁₁f₀ − M₀₁f₁)·r₁ and
//! z₁ = (d₀f₁ − M₀₁f₀)·r₁, both at once, one multiply, one subtraction and one
//! multiply after f, where the substitutions take seven operations in a chain
//! (y₁, z₁, then z₀).

use super::Target;
use super::prelude::bind;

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

/// Lines solving M z = f by M = L D Lᵀ, given the upper triangle `m[i][j]` (j ≥ i; the rest is not
/// read) and `f`, as locals or literals. Returns the statements (without indentation
/// or trailing newlines) and the texts of z. The pivot test returns `Err(j)` (Rust) or
/// `1 + j` (C) from the enclosing function.
pub fn solve(target: Target, m: &[Vec<Term>], f: &[Term]) -> (Vec<String>, Vec<Term>) {
    let n = f.len();
    let rust = target.is_rust();
    let mut lines = Vec::new();
    let bind = |lines: &mut Vec<String>, name: &str, value: &str| bind(rust, lines, name, value);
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
        &format!(
            "{scale} * {} * {}",
            ryu::Buffer::new().format_finite(n as f64),
            ryu::Buffer::new().format_finite(f64::EPSILON)
        ),
    );
    if n == 2 && m[0][1].is_some() {
        let z = cramer2(rust, m, f, &mut lines);
        return (lines, z);
    }
    // a[i][j] = L_ij D_j and l[i][j] = L_ij for j < i (L has a unit diagonal).
    let mut a: Vec<Vec<Term>> = vec![vec![None; n]; n];
    let mut l: Vec<Vec<Term>> = vec![vec![None; n]; n];
    // A difference bound to `name`, or a lone name reused as it is.
    let named = |lines: &mut Vec<String>, name: String, value: Term| -> Term {
        let v = value?;
        if v.contains(' ') || v.starts_with('-') {
            bind(lines, &name, &v);
            Some(name)
        } else {
            Some(v)
        }
    };
    for j in 0..n {
        if j == 1 && a[1][0].is_some() {
            // d₀d₁ = d₀M₁₁ − a₁₀², so r₁ = d₀/(d₀d₁) needs no r₀: the two
            // divisions run side by side instead of one after the other
            second_pivot(rust, &m[1][1], &a[1][0], &mut lines);
            bind(&mut lines, "r_1", "d_0 / p_1");
        } else {
            let products: Vec<(Term, Term)> =
                (0..j).map(|k| (a[j][k].clone(), l[j][k].clone())).collect();
            pivot(rust, j, difference(&m[j][j], &products), &mut lines);
            bind(&mut lines, &format!("r_{j}"), &format!("1.0 / d_{j}"));
        }
        for i in j + 1..n {
            let products: Vec<(Term, Term)> =
                (0..j).map(|k| (a[i][k].clone(), l[j][k].clone())).collect();
            a[i][j] = named(
                &mut lines,
                format!("a_{i}_{j}"),
                difference(&m[j][i], &products),
            );
            if let Some(aij) = &a[i][j] {
                let name = format!("l_{i}_{j}");
                bind(&mut lines, &name, &format!("{aij} * r_{j}"));
                l[i][j] = Some(name);
            }
        }
    }
    let mut y: Vec<Term> = vec![None; n];
    for i in 0..n {
        let products: Vec<(Term, Term)> = (0..i).map(|k| (l[i][k].clone(), y[k].clone())).collect();
        y[i] = named(&mut lines, format!("y_{i}"), difference(&f[i], &products));
    }
    let mut z: Vec<Term> = vec![None; n];
    for i in (0..n).rev() {
        let products: Vec<(Term, Term)> = (i + 1..n)
            .map(|k| (l[k][i].clone(), z[k].clone()))
            .collect();
        let scaled = y[i].as_ref().map(|yi| format!("{yi} * r_{i}"));
        if let Some(v) = difference(&scaled, &products) {
            bind(&mut lines, &format!("z_{i}"), &v);
            z[i] = Some(format!("z_{i}"));
        }
    }
    (lines, z)
}

/// `if value is not above bound: fail with pivot j` (Rust `Err(j)`, C `1 + j`; a
/// NaN fails).
fn pivot_test(rust: bool, value: &str, bound: &str, j: usize) -> String {
    if rust {
        format!("if {value}.is_nan() || {value} <= {bound} {{ return Err({j}); }}")
    } else {
        format!("if (!({value} > {bound})) return {};", j + 1)
    }
}

/// Pivot j: d_j bound to `value` (0 if none) and tested against tol.
fn pivot(rust: bool, j: usize, value: Term, lines: &mut Vec<String>) {
    let d = format!("d_{j}");
    bind(rust, lines, &d, &value.unwrap_or_else(|| "0.0".to_string()));
    lines.push(pivot_test(rust, &d, "tol", j));
}

/// The second pivot as p₁ = d₀d₁ = d₀M₁₁ − a₁₀², tested against tol·d₀.
fn second_pivot(rust: bool, m11: &Term, a10: &Term, lines: &mut Vec<String>) {
    let d0m11 = m11.as_ref().map(|m11| format!("d_0 * {m11}"));
    let p = difference(&d0m11, &[(a10.clone(), a10.clone())]).unwrap_or_else(|| "0.0".to_string());
    bind(rust, lines, "p_1", &p);
    lines.push(pivot_test(rust, "p_1", "tol * d_0", 1));
}

/// The pivots of M = [[M₀₀, M₀₁], [M₀₁, M₁₁]] (M₀₁ ≠ 0) tested as in [`solve`],
/// then z = adj(M) f / det M (see the module docs), after the line binding `tol`;
/// returns the texts of z.
fn cramer2(rust: bool, m: &[Vec<Term>], f: &[Term], lines: &mut Vec<String>) -> Vec<Term> {
    pivot(rust, 0, m[0][0].clone(), lines);
    second_pivot(rust, &m[1][1], &m[0][1], lines);
    let product = |a: &Term, b: &Term| match (a, b) {
        (Some(a), Some(b)) => Some(format!("{a} * {b}")),
        _ => None,
    };
    let d0 = Some("d_0".to_string());
    let numerators = [
        difference(
            &product(&m[1][1], &f[0]),
            &[(m[0][1].clone(), f[1].clone())],
        ),
        difference(&product(&d0, &f[1]), &[(m[0][1].clone(), f[0].clone())]),
    ];
    if numerators.iter().any(Option::is_some) {
        bind(rust, lines, "r_1", "1.0 / p_1");
    }
    let mut z = vec![None; 2];
    for (i, num) in numerators.iter().enumerate() {
        if let Some(num) = num {
            bind(rust, lines, &format!("z_{i}"), &format!("({num}) * r_1"));
            z[i] = Some(format!("z_{i}"));
        }
    }
    z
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
                "let r_0 = 1.0 / d_0;",
                "let d_1 = m_1_1;",
                "if d_1.is_nan() || d_1 <= tol { return Err(1); }",
                "let r_1 = 1.0 / d_1;",
                "let z_0 = f_0 * r_0;",
            ]
        );
        assert_eq!(z, [Some("z_0".to_string()), None]);
    }

    #[test]
    fn a_two_by_two_with_a_coupling_is_solved_by_cramers_rule_after_the_same_tests() {
        let t = |s: &str| Some(s.to_string());
        let m = vec![vec![t("m_0_0"), t("m_0_1")], vec![None, t("m_1_1")]];
        let f = vec![t("f_0"), None];
        let (lines, z) = solve(Target::C, &m, &f);
        assert_eq!(
            lines,
            [
                "const double tol = fmax(fabs(m_0_0), fabs(m_1_1)) * 2.0 * 2.220446049250313e-16;",
                "const double d_0 = m_0_0;",
                "if (!(d_0 > tol)) return 1;",
                "const double p_1 = d_0 * m_1_1 - m_0_1 * m_0_1;",
                "if (!(p_1 > tol * d_0)) return 2;",
                "const double r_1 = 1.0 / p_1;",
                "const double z_0 = (m_1_1 * f_0) * r_1;",
                "const double z_1 = (-m_0_1 * f_0) * r_1;",
            ]
        );
        assert_eq!(z, [t("z_0"), t("z_1")]);
    }
}

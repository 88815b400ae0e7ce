//! A report as LaTeX: one display block, `\begin{aligned}` with a line per entry
//! (`M(q) &= \begin{bmatrix} … \end{bmatrix}`), that compiles with `amsmath`.

use super::{Element, Report};
use kinodyn_sym::print::latex_comment;

/// The report as a LaTeX display block, ending in a newline.
pub fn latex<T: Element>(r: &Report<T>) -> String {
    let mut lines = Vec::new();
    for e in r.entries() {
        let rows = e.value.rows();
        let rhs = if rows.first().is_none_or(Vec::is_empty) {
            let (n, m) = (rows.len(), rows.first().map_or(0, Vec::len));
            format!(r"\left[\,\right]_{{{n} \times {m}}}")
        } else {
            bmatrix(&rows)
        };
        lines.push(format!("{} &= {rhs}", e.key.latex(r.kind)));
    }
    let title = format!(
        "{} ({}): state ({}), inputs ({}); needs \\usepackage{{amsmath}}",
        r.model,
        r.kind,
        r.state.join(", "),
        r.inputs.join(", ")
    );
    let mut s = format!("% {}\n", latex_comment(&title));
    s.push_str("\\[\n\\begin{aligned}\n");
    s.push_str(&lines.join(" \\\\[1ex]\n"));
    if !lines.is_empty() {
        s.push('\n');
    }
    s.push_str("\\end{aligned}\n\\]\n");
    s
}

/// `\begin{bmatrix} … \end{bmatrix}`, one row a line, as `kinodyn_sym::latex_matrix`
/// prints it, for any element.
fn bmatrix<T: Element>(rows: &[Vec<&T>]) -> String {
    let body: Vec<String> = rows
        .iter()
        .map(|r| r.iter().map(|x| x.latex()).collect::<Vec<_>>().join(" & "))
        .collect();
    format!(
        "\\begin{{bmatrix}}\n{}\n\\end{{bmatrix}}",
        body.join(" \\\\\n")
    )
}

#[cfg(test)]
mod tests {
    use super::super::{Entry, Key, Value};
    use super::*;
    use kinodyn_sym::{Expr, parse};

    #[test]
    fn matrices_print_as_latex_matrix_does() {
        let rows = vec![
            vec![parse("cos(theta)").unwrap(), Expr::zero()],
            vec![parse("sin(theta)").unwrap(), Expr::one()],
        ];
        let refs: Vec<Vec<&Expr>> = rows.iter().map(|r| r.iter().collect()).collect();
        assert_eq!(bmatrix(&refs), kinodyn_sym::latex_matrix(&rows));
    }

    #[test]
    fn one_aligned_block() {
        let mut r = Report::new("m", "kinematic", vec!["x".into()], vec!["v".into()]);
        r.insert(Entry {
            key: Key::StateDerivative,
            value: Value::Vector(vec![parse("v").unwrap()]),
        });
        r.insert(Entry {
            key: Key::Kinematics,
            value: Value::Matrix(vec![vec![Expr::one()]]),
        });
        let t = latex(&r);
        let want = "\\[\n\\begin{aligned}\nG(q) &= \\begin{bmatrix}\n1\n\\end{bmatrix} \\\\[1ex]\n\\dot{x} &= \\begin{bmatrix}\nv\n\\end{bmatrix}\n\\end{aligned}\n\\]\n";
        assert!(t.ends_with(want), "{t}");
    }
}

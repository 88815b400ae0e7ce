//! The factored control form of a dynamic model as `derive` prints it, as the lecture
//! writes it,
//!
//! ```text
//! x = (q, q̇),   f(x) = (q̇, −M(q)⁻¹ b(q, q̇)),   g(x) = (0, M(q)⁻¹ B(q)),
//! ```
//!
//! naming M, b and B (printed above it) instead of writing M⁻¹ out
//! (`kinodyn::derive::Factored`). In JSON the factored form is the key
//! `control_form`: `f` is the list of its 2n entries, the velocities `q1_dot`, … then
//! `-(M^-1 b)_i`, and `g` the 2n × m rows, `0` then `(M^-1 B)_i,j` (indices from 1).
//! These strings are a notation, not the expression language; the keys `f` and `g`
//! (expression strings) appear with `--explicit-inverse`, which writes
//! M⁻¹ = adj(M)/det(M) out in normal form, for n ≤ 3 only.

use serde_json::{Value as Json, json};

/// The sizes of the factored form: n coordinates (their velocity names) and m inputs.
#[derive(Debug, Clone)]
pub struct Factored {
    /// The names of q̇.
    pub velocities: Vec<String>,
    /// m.
    pub inputs: usize,
}

impl Factored {
    /// The factored form of a model with velocities `velocities` and `inputs` inputs.
    pub fn new(velocities: Vec<String>, inputs: usize) -> Self {
        Factored { velocities, inputs }
    }

    /// The notation of the library's factored form.
    pub fn of(f: &kinodyn::derive::Factored) -> Self {
        Factored::new(
            f.velocities.iter().map(ToString::to_string).collect(),
            f.inputs.len(),
        )
    }

    /// The entries of f (2n) in the notation of the module docs.
    pub fn f(&self) -> Vec<String> {
        let n = self.velocities.len();
        let mut f = self.velocities.clone();
        f.extend((1..=n).map(|i| format!("-(M^-1 b)_{i}")));
        f
    }

    /// The rows of g (2n × m) in the notation of the module docs.
    pub fn g(&self) -> Vec<Vec<String>> {
        let n = self.velocities.len();
        let mut g = vec![vec!["0".to_string(); self.inputs]; n];
        g.extend((1..=n).map(|i| {
            (1..=self.inputs)
                .map(|j| format!("(M^-1 B)_{i},{j}"))
                .collect()
        }));
        g
    }

    /// The JSON object `control_form`: `f`, `g` and the formula they stand for.
    pub fn json(&self) -> Json {
        json!({
            "form": "f = (q_dot, -M^-1 b), g = (0, M^-1 B)",
            "f": self.f(),
            "g": self.g(),
        })
    }

    /// Text for a person, after M, b and B.
    pub fn text(&self) -> String {
        let n = self.velocities.len();
        format!(
            "\nf(x) = (q_dot, -M(q)^-1 b(q, q_dot))   [2n = {} entries; q_dot = ({})]\n\
             g(x) = (0, M(q)^-1 B(q))              [{} x {}; the upper {n} rows are 0]\n\
             (M^-1 is not written out; derive --explicit-inverse does so for n <= 3, and\n\
             eval gives the values of f and g)\n",
            2 * n,
            self.velocities.join(", "),
            2 * n,
            self.inputs,
        )
    }

    /// A complete LaTeX display block of the factored f and g.
    pub fn latex(&self) -> String {
        "% the control form, factored: x = (q, \\dot{q})\n\\[\n\\begin{aligned}\n\
         f(x) &= \\begin{bmatrix} \\dot{q} \\\\ -M(q)^{-1}\\, b(q, \\dot{q}) \\end{bmatrix}, &\n\
         g(x) &= \\begin{bmatrix} 0 \\\\ M(q)^{-1} B(q) \\end{bmatrix}\n\\end{aligned}\n\\]\n"
            .to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_notation_names_each_entry() {
        let f = Factored::new(vec!["q1_dot".into(), "q2_dot".into()], 1);
        assert_eq!(f.f(), ["q1_dot", "q2_dot", "-(M^-1 b)_1", "-(M^-1 b)_2"]);
        assert_eq!(f.g(), [["0"], ["0"], ["(M^-1 B)_1,1"], ["(M^-1 B)_2,1"]]);
    }
}

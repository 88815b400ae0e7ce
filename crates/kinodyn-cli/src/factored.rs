//! The control form of a dynamic model as `derive` prints it: factored, as the lecture
//! writes it,
//!
//! ```text
//! x = (q, q̇),   f(x) = (q̇, −M(q)⁻¹ b(q, q̇)),   g(x) = (0, M(q)⁻¹ B(q)),
//! ```
//!
//! naming M, b and B (printed above it) instead of writing M⁻¹ out. In JSON the
//! factored form is the key `control_form`: `f` is the list of its 2n entries, the
//! velocities `q1_dot`, … then `-(M^-1 b)_i`, and `g` the 2n × m rows, `0` then
//! `(M^-1 B)_i,j` (indices from 1). These strings are a notation, not the expression
//! language; the keys `f` and `g` (expression strings) appear with `--explicit-inverse`,
//! which writes M⁻¹ = adj(M)/det(M) out in normal form, for n ≤ 3 only.

use crate::args::LoadedModel;
use crate::derivation::Derived;
use crate::dynamic_code::{derivative_blocks, functions};
use crate::report::{Entry, Key, Value};
use kinodyn::mechanics::{EquationsOfMotion, MechanicsError, control_form};
use kinodyn_sym::{Expr, Symbol, jacobian, normal, subs};
use serde_json::{Value as Json, json};

/// What `derive` adds for a dynamic model: the factored f and g (unless written out
/// with `--explicit-inverse`) and the derivative functions of its code. Empty for
/// the other kinds.
#[derive(Debug, Clone, Default)]
pub struct DynamicExtras {
    factored: Option<Factored>,
    blocks: Vec<crate::dynamic_code::Block>,
}

/// Adds to `d` what the flags ask for a dynamic model: with `explicit_inverse`, the
/// entries f, g, xdot (and with `jacobians` dfdx, dfdu) with M⁻¹ written out, else
/// the factored form to print; and the derivative blocks for code. `--param` values
/// are substituted as in the rest of the report.
pub fn prepare(
    d: &mut Derived,
    loaded: &LoadedModel,
    explicit_inverse: bool,
    jacobians: bool,
) -> anyhow::Result<DynamicExtras> {
    let Some(eom) = &d.equations else {
        if explicit_inverse {
            anyhow::bail!(crate::input::BadInput(format!(
                "--explicit-inverse: `{}` is a {} model; the flag writes out M(q)^-1 of a dynamic model",
                loaded.model.name(),
                loaded.model.kind().as_str()
            )));
        }
        return Ok(DynamicExtras::default());
    };
    let map = loaded.override_map();
    let fix = |e: &Expr| {
        if map.is_empty() {
            e.clone()
        } else {
            subs(e, &map)
        }
    };
    let mut blocks = derivative_blocks(eom);
    for b in &mut blocks {
        b.entries = b.entries.iter().map(fix).collect();
    }
    let factored = if explicit_inverse {
        let (f, g) = explicit_fields(eom, loaded.model.name())?;
        let u: Vec<Expr> = eom.inputs.iter().map(|s| Expr::symbol(*s)).collect();
        let xdot: Vec<Expr> = f
            .iter()
            .zip(&g)
            .map(|(fi, gi)| {
                normal(&Expr::add_all(
                    std::iter::once(fi.clone()).chain(gi.iter().zip(&u).map(|(a, b)| a * b)),
                ))
            })
            .collect();
        let mut x = eom.q.clone();
        x.extend_from_slice(&eom.qdot);
        let mut add = |key: Key, value: Value<Expr>| {
            let Ok(value) = value.try_map(|e| Ok::<_, std::convert::Infallible>(fix(e)));
            d.report.insert(Entry { key, value });
        };
        if jacobians {
            let norm = |m: Vec<Vec<Expr>>| {
                Value::Matrix(m.iter().map(|r| r.iter().map(normal).collect()).collect())
            };
            add(Key::StateJacobian, norm(jacobian(&xdot, &x)));
            add(Key::InputJacobian, norm(jacobian(&xdot, &eom.inputs)));
        }
        add(Key::Drift, Value::Vector(f));
        add(Key::InputFields, Value::Matrix(g));
        add(Key::StateDerivative, Value::Vector(xdot));
        None
    } else {
        Some(Factored::new(
            eom.qdot.iter().map(Symbol::to_string).collect(),
            eom.inputs.len(),
        ))
    };
    Ok(DynamicExtras { factored, blocks })
}

impl DynamicExtras {
    /// The factored f and g as text (empty when written out or not dynamic).
    pub fn text(&self) -> String {
        self.factored.as_ref().map_or(String::new(), Factored::text)
    }
    /// The factored f and g as a LaTeX block.
    pub fn latex(&self) -> String {
        self.factored
            .as_ref()
            .map_or(String::new(), Factored::latex)
    }
    /// `report` with the key `control_form` added when factored.
    pub fn json(&self, mut report: Json) -> Json {
        if let Some(f) = &self.factored {
            report["control_form"] = f.json();
        }
        report
    }
    /// The derivative functions (named after `prefix`), reading the state then the
    /// parameters of `d`.
    pub fn code(&self, d: &Derived, rust: bool, prefix: &str) -> anyhow::Result<String> {
        if self.blocks.is_empty() {
            return Ok(String::new());
        }
        let mut args: Vec<Symbol> = d.report.state.iter().map(|s| Symbol::new(s)).collect();
        args.extend(d.parameters.iter().map(|p| Symbol::new(p)));
        Ok(functions(&self.blocks, &args, rust, prefix)?)
    }
}

/// `--explicit-inverse` on a model whose M is too large to invert symbolically.
#[derive(Debug, Clone, thiserror::Error)]
#[error(
    "--explicit-inverse: `{model}` has n = {n} coordinates; M(q)^-1 is written out for n <= 3 only (without the flag, f and g are printed factored, and eval gives their values)"
)]
pub struct ExplicitInverseTooLarge {
    /// The model's name.
    pub model: String,
    /// Its number of coordinates.
    pub n: usize,
}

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

/// f (2n) and g (2n × m) of `eom` with M⁻¹ written out (adjugate over determinant,
/// in normal form), for n ≤ 3; the parameters stay symbols.
pub fn explicit_fields(
    eom: &EquationsOfMotion,
    model: &str,
) -> anyhow::Result<(Vec<Expr>, Vec<Vec<Expr>>)> {
    let e = control_form(eom).explicit().map_err(|e| match e {
        MechanicsError::InverseTooLarge { n } => anyhow::Error::new(crate::input::BadInput(
            ExplicitInverseTooLarge {
                model: model.to_string(),
                n,
            }
            .to_string(),
        )),
        e => anyhow::Error::new(e),
    })?;
    Ok((e.f, e.g))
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

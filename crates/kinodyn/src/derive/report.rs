//! The typed report of a model: its objects (vectors and matrices) under the keys of
//! the command line's JSON contract, symbolic ([`Expr`](kinodyn_sym::Expr)) or numeric
//! (`f64`), in one fixed order, with the model's name, kind and the names of its
//! state and inputs. Every renderer (text, LaTeX, JSON, Rust, C, a Python dict) reads
//! this one structure.
//!
//! The keys, in their order: `M`, `b`, `B`, `C`, `gravity`, `f`, `g`, `G`, `A` (the
//! Pfaffian constraints A(q), n × k), `xdot`, `K`, `n`, `S`, `lambda`, `tau`, and on
//! request `dfdx`, `dfdu`. [`Key::json`] is the contract's name of each and never
//! changes.
//!
//! Sizes: n coordinates, m inputs (a kinematic model's inputs are its m
//! pseudo-velocities), k constraint rows; the state x has n entries (kinematic), 2n
//! (dynamic, x = (q, q̇)) or n + m (x = (q, v)).

use crate::model::ModelKind;

/// What a report entry is: one of the objects of the contract, in its order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Key {
    /// M(q), the mass matrix (n × n).
    MassMatrix,
    /// b(q, q̇) = Ṁq̇ − ½∇(q̇ᵀMq̇) + ∇V − f_ext (n).
    Bias,
    /// B(q), the input matrix (n × m).
    InputMatrix,
    /// C(q, q̇), with C q̇ = Ṁq̇ − ½∇(q̇ᵀMq̇) (n × n).
    Coriolis,
    /// ∇V(q), the gravity (potential) forces (n).
    Gravity,
    /// f(x), the drift of ẋ = f(x) + g(x)u.
    Drift,
    /// g(x), the input vector fields of ẋ = f(x) + g(x)u.
    InputFields,
    /// G(q) of q̇ = G(q)v (n × m).
    Kinematics,
    /// A(q) of A(q)ᵀq̇ = 0 (n × k: one column per constraint).
    Pfaffian,
    /// ẋ = f(x) + g(x)u.
    StateDerivative,
    /// K(q), the unreduced mass matrix of a nonholonomic dynamic model (n × n).
    ConstrainedMass,
    /// n(q, q̇) − f_ext of K q̈ + n = Aλ + S u, at q̇ = G(q)v (n).
    ConstrainedBias,
    /// S(q), the unreduced input matrix (n × p).
    ConstrainedInputMatrix,
    /// λ(q, v, u), the constraint multipliers (k).
    Multipliers,
    /// τ = M q̈ + b, the inverse dynamics.
    InverseDynamics,
    /// ∂ẋ/∂x.
    StateJacobian,
    /// ∂ẋ/∂u.
    InputJacobian,
}

/// Whether `kind` is that of a nonholonomic dynamic model, whose state is (q, v).
fn nonholonomic(kind: &str) -> bool {
    kind == ModelKind::NonholonomicDynamic.as_str()
}

/// What a report entry's value depends on, besides the state x and the parameters.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Depends {
    /// The state only.
    State,
    /// The state and the inputs u.
    Inputs,
    /// The state and the accelerations q̈.
    Accelerations,
}

impl Key {
    /// The JSON key of the contract.
    pub fn json(self) -> &'static str {
        match self {
            Key::MassMatrix => "M",
            Key::Bias => "b",
            Key::InputMatrix => "B",
            Key::Coriolis => "C",
            Key::Gravity => "gravity",
            Key::Drift => "f",
            Key::InputFields => "g",
            Key::Kinematics => "G",
            Key::StateDerivative => "xdot",
            Key::ConstrainedMass => "K",
            Key::ConstrainedBias => "n",
            Key::ConstrainedInputMatrix => "S",
            Key::Multipliers => "lambda",
            Key::InverseDynamics => "tau",
            Key::Pfaffian => "A",
            Key::StateJacobian => "dfdx",
            Key::InputJacobian => "dfdu",
        }
    }

    /// The name of the entry in text, with its arguments (`M(q)`, `xdot(x, u)`), in
    /// a report of a model of `kind`: a nonholonomic dynamic model's state is
    /// (q, v), so its reduced b and τ = M v̇ + b are `b(q, v)` and `tau(q, v, v_dot)`.
    pub fn title(self, kind: &str) -> &'static str {
        match self {
            Key::Bias if nonholonomic(kind) => "b(q, v)",
            Key::InverseDynamics if nonholonomic(kind) => "tau(q, v, v_dot)",
            Key::MassMatrix => "M(q)",
            Key::Bias => "b(q, q_dot)",
            Key::InputMatrix => "B(q)",
            Key::Coriolis => "C(q, q_dot)",
            Key::Gravity => "gravity(q)",
            Key::Drift => "f(x)",
            Key::InputFields => "g(x)",
            Key::Kinematics => "G(q)",
            Key::StateDerivative => "xdot(x, u)",
            Key::ConstrainedMass => "K(q)",
            Key::ConstrainedBias => "n(q, q_dot)",
            Key::ConstrainedInputMatrix => "S(q)",
            Key::Multipliers => "lambda(x, u)",
            Key::InverseDynamics => "tau(q, q_dot, q_ddot)",
            Key::Pfaffian => "A(q)",
            Key::StateJacobian => "dfdx(x, u)",
            Key::InputJacobian => "dfdu(x, u)",
        }
    }

    /// The left-hand side in LaTeX (`M(q)`, `\dot{x}`), in a report of a model of
    /// `kind` (as [`title`](Key::title)).
    pub fn latex(self, kind: &str) -> &'static str {
        match self {
            Key::Bias if nonholonomic(kind) => "b(q, v)",
            Key::MassMatrix => "M(q)",
            Key::Bias => r"b(q, \dot{q})",
            Key::InputMatrix => "B(q)",
            Key::Coriolis => r"C(q, \dot{q})",
            Key::Gravity => r"\nabla V(q)",
            Key::Drift => "f(x)",
            Key::InputFields => "g(x)",
            Key::Kinematics => "G(q)",
            Key::StateDerivative => r"\dot{x}",
            Key::ConstrainedMass => "K(q)",
            Key::ConstrainedBias => r"n(q, \dot{q})",
            Key::ConstrainedInputMatrix => "S(q)",
            Key::Multipliers => r"\lambda",
            Key::InverseDynamics => r"\tau",
            Key::Pfaffian => "A(q)",
            Key::StateJacobian => r"\frac{\partial \dot{x}}{\partial x}",
            Key::InputJacobian => r"\frac{\partial \dot{x}}{\partial u}",
        }
    }

    /// The name of the generated Rust or C function.
    pub fn function(self) -> &'static str {
        match self {
            Key::MassMatrix => "mass_matrix",
            Key::Bias => "b",
            Key::InputMatrix => "input_matrix",
            Key::Coriolis => "coriolis",
            Key::Gravity => "gravity",
            Key::Drift => "f",
            Key::InputFields => "g",
            Key::Kinematics => "kinematics_g",
            Key::StateDerivative => "xdot",
            Key::ConstrainedMass => "constrained_mass_matrix",
            Key::ConstrainedBias => "constrained_bias",
            Key::ConstrainedInputMatrix => "constrained_input_matrix",
            Key::Multipliers => "multipliers",
            Key::InverseDynamics => "tau",
            Key::Pfaffian => "pfaffian",
            Key::StateJacobian => "dfdx",
            Key::InputJacobian => "dfdu",
        }
    }

    /// What the value depends on besides the state.
    pub fn depends(self) -> Depends {
        match self {
            Key::StateDerivative | Key::StateJacobian | Key::InputJacobian | Key::Multipliers => {
                Depends::Inputs
            }
            Key::InverseDynamics => Depends::Accelerations,
            _ => Depends::State,
        }
    }
}

/// The shape of a value: a (column) vector, or a matrix as a list of rows.
#[derive(Debug, Clone, PartialEq)]
pub enum Value<T> {
    /// A column vector.
    Vector(Vec<T>),
    /// A matrix, as its rows.
    Matrix(Vec<Vec<T>>),
}

impl<T> Value<T> {
    /// The value with `f` applied to every element.
    pub fn try_map<U, E>(&self, mut f: impl FnMut(&T) -> Result<U, E>) -> Result<Value<U>, E> {
        Ok(match self {
            Value::Vector(xs) => Value::Vector(xs.iter().map(&mut f).collect::<Result<_, E>>()?),
            Value::Matrix(rows) => Value::Matrix(
                rows.iter()
                    .map(|r| r.iter().map(&mut f).collect::<Result<Vec<U>, E>>())
                    .collect::<Result<_, E>>()?,
            ),
        })
    }

    /// The elements, row by row.
    pub fn elements(&self) -> Vec<&T> {
        match self {
            Value::Vector(xs) => xs.iter().collect(),
            Value::Matrix(rows) => rows.iter().flatten().collect(),
        }
    }

    /// The value as rows: a vector is a column.
    pub fn rows(&self) -> Vec<Vec<&T>> {
        match self {
            Value::Vector(xs) => xs.iter().map(|x| vec![x]).collect(),
            Value::Matrix(rows) => rows.iter().map(|r| r.iter().collect()).collect(),
        }
    }

    /// (rows, columns): (n, 1) for an n-vector.
    pub fn dims(&self) -> (usize, usize) {
        match self {
            Value::Vector(xs) => (xs.len(), 1),
            Value::Matrix(rows) => (rows.len(), rows.first().map_or(0, Vec::len)),
        }
    }

    /// "n-vector" or "r x c" (rows x columns).
    pub fn shape(&self) -> String {
        match self {
            Value::Vector(xs) => format!("{}-vector", xs.len()),
            Value::Matrix(rows) => {
                format!("{} x {}", rows.len(), rows.first().map_or(0, Vec::len))
            }
        }
    }
}

/// One named result.
#[derive(Debug, Clone, PartialEq)]
pub struct Entry<T> {
    /// Which object it is.
    pub key: Key,
    /// Its value.
    pub value: Value<T>,
}

/// The named results of one command, in key order, with what a reader needs to know
/// about the model: its name, kind, and the names of the state and inputs.
#[derive(Debug, Clone)]
pub struct Report<T> {
    /// The model's name.
    pub model: String,
    /// The model's kind, as [`ModelKind::as_str`] names it.
    pub kind: &'static str,
    /// The names of the state components x.
    pub state: Vec<String>,
    /// The names of the inputs u.
    pub inputs: Vec<String>,
    /// Lines of context a renderer may show under the header (the point evaluated at).
    pub notes: Vec<String>,
    entries: Vec<Entry<T>>,
}

impl<T> Report<T> {
    /// An empty report of the model `model`.
    pub fn new(model: &str, kind: &'static str, state: Vec<String>, inputs: Vec<String>) -> Self {
        Report {
            model: model.to_string(),
            kind,
            state,
            inputs,
            notes: Vec::new(),
            entries: Vec::new(),
        }
    }

    /// Adds `entry` at its place in key order, replacing an entry of the same key.
    pub fn insert(&mut self, entry: Entry<T>) {
        match self.entries.binary_search_by(|e| e.key.cmp(&entry.key)) {
            Ok(i) => self.entries[i] = entry,
            Err(i) => self.entries.insert(i, entry),
        }
    }

    /// The entries, in key order.
    pub fn entries(&self) -> &[Entry<T>] {
        &self.entries
    }

    /// The entry of `key`, if the report has it.
    pub fn get(&self, key: Key) -> Option<&Entry<T>> {
        self.entries
            .binary_search_by(|e| e.key.cmp(&key))
            .ok()
            .map(|i| &self.entries[i])
    }

    /// The same report with every entry mapped by `f` (which may drop an entry by
    /// returning `Ok(None)`).
    pub fn try_map<U, E>(
        &self,
        mut f: impl FnMut(&Entry<T>) -> Result<Option<Value<U>>, E>,
    ) -> Result<Report<U>, E> {
        let mut out = Report::new(
            &self.model,
            self.kind,
            self.state.clone(),
            self.inputs.clone(),
        );
        out.notes = self.notes.clone();
        for e in &self.entries {
            if let Some(value) = f(e)? {
                out.entries.push(Entry { key: e.key, value });
            }
        }
        Ok(out)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn entries_keep_the_contract_order() {
        let mut r: Report<f64> = Report::new("m", "kinematic", vec![], vec![]);
        for key in [
            Key::StateDerivative,
            Key::Kinematics,
            Key::MassMatrix,
            Key::Drift,
        ] {
            r.insert(Entry {
                key,
                value: Value::Vector(vec![1.0]),
            });
        }
        r.insert(Entry {
            key: Key::Drift,
            value: Value::Vector(vec![2.0]),
        });
        let keys: Vec<&str> = r.entries().iter().map(|e| e.key.json()).collect();
        assert_eq!(keys, ["M", "f", "G", "xdot"]);
        assert_eq!(r.entries()[1].value, Value::Vector(vec![2.0]));
    }
}

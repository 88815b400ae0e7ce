//! Inputs given as expressions of `t` and the state names, compiled to a tape.

use kinodyn_sym::compile::{CompileError, Workspace};
use kinodyn_sym::{Expr, ParseError, Rational, Symbol, Tape, compile, parse};
use std::fmt;
use std::sync::Arc;

/// Why input expressions could not be made into an input.
#[derive(Debug, Clone, thiserror::Error)]
pub enum InputError {
    /// Expression `index` (0-based) does not parse.
    #[error("input {index}: {error}")]
    Parse {
        /// Which expression of the list.
        index: usize,
        /// The parser's error, with its position in the expression.
        error: ParseError,
    },
    /// A symbol is neither `t`, a state name nor a given parameter.
    #[error("input expressions: {0}")]
    Compile(#[from] CompileError),
    /// A parameter's value is NaN or infinite.
    #[error("parameter `{0}` is not a finite number")]
    NonFiniteParameter(String),
}

/// u(t, x) = (e₁(t, x), …, eₘ(t, x)): expressions of the time `t` and the state
/// names, with parameters substituted by numbers, evaluated by a compiled tape
/// with inputs [t, x₁, …, xₙ].
///
/// ```
/// use kinodyn::sim::{ExpressionInput, Input};
/// let e = ExpressionInput::parse(&["k*sin(t) - theta", "2"], &["x", "theta"], &[("k", 3.0)]).unwrap();
/// let mut u = Input::Expression(e);
/// let mut out = [0.0; 2];
/// u.eval(0.5, &[1.0, 0.25], &mut out);
/// assert!((out[0] - (3.0 * 0.5f64.sin() - 0.25)).abs() < 1e-15);
/// assert_eq!(out[1], 2.0);
/// ```
#[derive(Clone)]
pub struct ExpressionInput {
    tape: Arc<Tape>,
    /// [t, x₁, …, xₙ]: n + 1 values.
    args: Vec<f64>,
    ws: Workspace,
}

impl ExpressionInput {
    /// The input of the expressions `exprs` in `t` and the `states` (in state
    /// order), with each `(name, value)` of `params` substituted.
    ///
    /// Fails if a symbol is left that is neither `t` nor a state name, or a
    /// parameter is not finite.
    pub fn new<S: AsRef<str>>(
        exprs: &[Expr],
        states: &[S],
        params: &[(&str, f64)],
    ) -> Result<Self, InputError> {
        if let Some((name, _)) = params.iter().find(|(_, v)| !v.is_finite()) {
            return Err(InputError::NonFiniteParameter(name.to_string()));
        }
        let bound: Vec<Expr> = exprs
            .iter()
            .map(|e| {
                params.iter().fold(e.clone(), |e, (name, v)| {
                    e.subs1(Symbol::new(name), &number(*v))
                })
            })
            .collect();
        let mut inputs = vec![Symbol::new("t")];
        inputs.extend(states.iter().map(|s| Symbol::new(s.as_ref())));
        let tape = compile(&bound, &inputs)?;
        Ok(ExpressionInput {
            args: vec![0.0; inputs.len()],
            ws: tape.workspace(),
            tape: Arc::new(tape),
        })
    }

    /// As [`new`](ExpressionInput::new), from expression strings.
    pub fn parse<S: AsRef<str>>(
        srcs: &[&str],
        states: &[S],
        params: &[(&str, f64)],
    ) -> Result<Self, InputError> {
        let exprs = srcs
            .iter()
            .enumerate()
            .map(|(index, s)| parse(s).map_err(|error| InputError::Parse { index, error }))
            .collect::<Result<Vec<_>, _>>()?;
        Self::new(&exprs, states, params)
    }

    /// m, the number of expressions.
    pub fn len(&self) -> usize {
        self.tape.n_outputs()
    }

    /// Whether m = 0.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// n, the number of state names the expressions were built with: the state
    /// `x` they are evaluated at must have n values.
    pub fn n_states(&self) -> usize {
        self.args.len() - 1
    }

    /// u = e(t, x).
    ///
    /// # Panics
    /// If `x` does not have [`n_states`](Self::n_states) values (programmer
    /// misuse: [`simulate`](crate::sim::simulate) checks the lengths before a
    /// run and fails with [`SimError::InputStateLength`](crate::sim::SimError)).
    pub(super) fn eval(&mut self, t: f64, x: &[f64], u: &mut [f64]) {
        assert_eq!(
            x.len(),
            self.n_states(),
            "expression input built for {} state names evaluated at a state of {} values",
            self.n_states(),
            x.len()
        );
        self.args[0] = t;
        self.args[1..].copy_from_slice(x);
        self.tape.eval(&self.args, u, &mut self.ws);
    }
}

/// The exact rational of the shortest decimal that reads back as `v` (finite).
fn number(v: f64) -> Expr {
    let text = format!("{:e}", v.abs());
    let r = Rational::parse_decimal(&text).unwrap_or_else(|| Rational::int(0));
    let e = Expr::num(r);
    if v < 0.0 { -e } else { e }
}

impl fmt::Debug for ExpressionInput {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "ExpressionInput(m = {})", self.len())
    }
}

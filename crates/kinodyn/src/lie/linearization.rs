//! Linearisation of ẋ = f(x) + g(x)u at a point, and Kalman's rank test.
//!
//! At (x₀, u₀), δẋ = A δx + B δu with
//!
//! A = ∂(f + g u)/∂x (x₀, u₀)  (n × n),  B = ∂(f + g u)/∂u (x₀, u₀) = g(x₀)  (n × m).
//!
//! The linear system is controllable iff the Kalman matrix [B, AB, …, Aⁿ⁻¹B] has rank
//! n; at an equilibrium (f(x₀) + g(x₀)u₀ = 0) that makes the nonlinear system locally
//! controllable. The test is meaningful at an equilibrium; away from one the
//! linearisation is still returned, with `equilibrium = false`.
//!
//! The input is any control system with drift given by expressions: the control form
//! of Euler-Lagrange dynamics (x = (q, q̇)), or the pseudo-acceleration form of a
//! reduced nonholonomic model (x = (q, v)). Ranks are numerical
//! ([`super::generic_rank::numeric_rank`]).

use super::generic_rank::numeric_rank;
use kinodyn_sym::{Expr, Symbol, UnboundSymbol, eval, jacobian, normal};
use rustc_hash::FxHashMap;

/// ẋ = f(x) + g(x)u: n states, m inputs; `f` has n entries and `g` is n × m (rows).
#[derive(Debug, Clone)]
pub struct ControlSystem {
    /// The n state symbols x.
    pub state: Vec<Symbol>,
    /// The m input symbols u.
    pub inputs: Vec<Symbol>,
    /// The drift f(x), n entries.
    pub f: Vec<Expr>,
    /// The input matrix g(x), n rows of m entries.
    pub g: Vec<Vec<Expr>>,
}

impl ControlSystem {
    /// A control system; panics if the sizes disagree (programmer misuse).
    pub fn new(state: Vec<Symbol>, inputs: Vec<Symbol>, f: Vec<Expr>, g: Vec<Vec<Expr>>) -> Self {
        let (n, m) = (state.len(), inputs.len());
        assert_eq!(
            f.len(),
            n,
            "ControlSystem: f has {} entries for {n} states",
            f.len()
        );
        assert_eq!(
            g.len(),
            n,
            "ControlSystem: g has {} rows for {n} states",
            g.len()
        );
        assert!(
            g.iter().all(|r| r.len() == m),
            "ControlSystem: every row of g needs {m} entries"
        );
        ControlSystem {
            state,
            inputs,
            f,
            g,
        }
    }

    /// The input vector fields g₁, …, g_m (the columns of g).
    pub fn input_fields(&self) -> Vec<Vec<Expr>> {
        (0..self.inputs.len())
            .map(|j| self.g.iter().map(|row| row[j].clone()).collect())
            .collect()
    }

    /// Whether f is identically 0 (a driftless system).
    pub fn is_driftless(&self) -> bool {
        self.f.iter().all(kinodyn_sym::normal::is_zero)
    }

    /// f(x) + g(x)u, n entries.
    pub fn rhs(&self) -> Vec<Expr> {
        self.f
            .iter()
            .zip(&self.g)
            .map(|(fi, row)| {
                Expr::add_all(
                    std::iter::once(fi.clone()).chain(
                        row.iter()
                            .zip(&self.inputs)
                            .map(|(gij, u)| gij * Expr::symbol(*u)),
                    ),
                )
            })
            .collect()
    }

    /// The symbolic Jacobians (∂(f + gu)/∂x, ∂(f + gu)/∂u), n × n and n × m, in normal
    /// form.
    pub fn jacobians(&self) -> (Vec<Vec<Expr>>, Vec<Vec<Expr>>) {
        let rhs = self.rhs();
        let nf = |m: Vec<Vec<Expr>>| {
            m.into_iter()
                .map(|r| r.iter().map(normal).collect())
                .collect()
        };
        (
            nf(jacobian(&rhs, &self.state)),
            nf(jacobian(&rhs, &self.inputs)),
        )
    }
}

/// The linearisation at one point and its Kalman rank.
#[derive(Debug, Clone, PartialEq)]
pub struct Linearization {
    /// A = ∂(f + gu)/∂x, n × n.
    pub a: Vec<Vec<f64>>,
    /// B = ∂(f + gu)/∂u, n × m.
    pub b: Vec<Vec<f64>>,
    /// rank [B, AB, …, Aⁿ⁻¹B].
    pub rank: usize,
    /// rank = n.
    pub controllable: bool,
    /// max |f(x₀) + g(x₀)u₀|: 0 at an equilibrium.
    pub residual: f64,
    /// Whether the point is an equilibrium (residual ≤ 1e-9 (1 + max |x₀|)).
    pub equilibrium: bool,
}

/// The linearisation of `system` at `point`, which binds every state, input and
/// parameter symbol. Fails on a symbol without a value.
///
/// ```
/// use kinodyn::lie::{ControlSystem, linearize};
/// use kinodyn_sym::{parse, Symbol};
/// // pendulum from the downward vertical: q̈ = −(g/l) sin q + τ/(m l²)
/// let s = |n: &str| Symbol::new(n);
/// let p = |e: &str| parse(e).unwrap();
/// let sys = ControlSystem::new(vec![s("q"), s("q_dot")], vec![s("tau")],
///     vec![p("q_dot"), p("-g/l*sin(q)")], vec![vec![p("0")], vec![p("1/(m*l^2)")]]);
/// let at = [(s("q"), std::f64::consts::PI), (s("q_dot"), 0.0), (s("tau"), 0.0),
///     (s("g"), 9.81), (s("l"), 1.0), (s("m"), 1.0)].into_iter().collect();
/// let lin = linearize(&sys, &at).unwrap();
/// assert!((lin.a[1][0] - 9.81).abs() < 1e-12); // upright: unstable
/// assert!(lin.equilibrium && lin.controllable);
/// ```
pub fn linearize(
    system: &ControlSystem,
    point: &FxHashMap<Symbol, f64>,
) -> Result<Linearization, UnboundSymbol> {
    let rhs = system.rhs();
    let (ja, jb) = (
        jacobian(&rhs, &system.state),
        jacobian(&rhs, &system.inputs),
    );
    let num = |m: &[Vec<Expr>]| -> Result<Vec<Vec<f64>>, UnboundSymbol> {
        m.iter()
            .map(|r| r.iter().map(|e| eval(e, point)).collect())
            .collect()
    };
    let (a, b) = (num(&ja)?, num(&jb)?);
    let residual = system
        .rhs()
        .iter()
        .map(|e| eval(e, point).map(f64::abs))
        .collect::<Result<Vec<_>, _>>()?
        .into_iter()
        .fold(0.0, f64::max);
    let scale = system
        .state
        .iter()
        .map(|s| point.get(s).copied().unwrap_or(0.0).abs())
        .fold(0.0, f64::max);
    let rank = kalman_rank(&a, &b);
    Ok(Linearization {
        controllable: rank == system.state.len(),
        rank,
        equilibrium: residual <= 1e-9 * (1.0 + scale),
        residual,
        a,
        b,
    })
}

/// rank [B, AB, …, Aⁿ⁻¹B] for A (n × n) and B (n × m, rows).
pub fn kalman_rank(a: &[Vec<f64>], b: &[Vec<f64>]) -> usize {
    let n = a.len();
    let m = b.first().map_or(0, Vec::len);
    let mut cols: Vec<Vec<f64>> = (0..m).map(|j| b.iter().map(|r| r[j]).collect()).collect();
    let mut block = cols.clone();
    for _ in 1..n {
        block = block
            .iter()
            .map(|c| {
                a.iter()
                    .map(|r| r.iter().zip(c).map(|(x, y)| x * y).sum())
                    .collect()
            })
            .collect();
        cols.extend(block.iter().cloned());
    }
    numeric_rank(&cols)
}

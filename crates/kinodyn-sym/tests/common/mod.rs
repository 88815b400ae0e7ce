//! Expressions shared by the printer tests: the lecture's 2-link mass matrix and one
//! expression per function of the language.

// Each test crate that includes this module uses only part of it.
#![allow(dead_code)]

use kinodyn_sym::{Expr, Func, Rational, Symbol, parse};
use proptest::prelude::*;

/// The lecture's Example 2 (planar 2-link arm), mass matrix M(q), 2×2.
pub const MASS_MATRIX: [[&str; 2]; 2] = [
    [
        "m1*lc1^2 + m2*(l1^2 + lc2^2 + 2*l1*lc2*cos(q2)) + I1 + I2",
        "m2*(lc2^2 + l1*lc2*cos(q2)) + I2",
    ],
    ["m2*(lc2^2 + l1*lc2*cos(q2)) + I2", "m2*lc2^2 + I2"],
];

/// Inputs of the generated mass-matrix function, in order.
pub const MASS_MATRIX_INPUTS: [&str; 9] = ["q1", "q2", "l1", "lc1", "lc2", "m1", "m2", "I1", "I2"];

/// Every function, sign with a compound argument, powers of each kind, π and
/// rationals, over u, v in [-1, 1] (the arguments stay in each function's domain).
pub const EVERY_FUNCTION: [&str; 14] = [
    "sin(u)*cos(v) + tan(u)/3",
    "exp(-u^2) + ln(v^2 + 1)",
    "sqrt(u^2 + v^2 + 1)*abs(u*v - 1/2)",
    "sign(u - v)*(u - v)^2 + sign(v)",
    "atan2(v, u + 2) - pi/4",
    "tanh(u) + asin(v/2) + acos(u/3)",
    "u^7 - v^-3/5",
    "(u^2 + 1)^(1/3) + (v^2 + 2)^(-1/2)",
    "(u + 3)^-2 + (v^2 + 1)^u",
    "-(u + v)*cos(u + v)^2",
    "2*u*v/(1 + u^2) - 3/7",
    "(u - v)^4 - (u*v)^3",
    "sin(u)^2 + cos(u)^2",
    "-1/2",
];

/// Inputs of the generated every-function function, in order.
pub const EVERY_FUNCTION_INPUTS: [&str; 2] = ["u", "v"];

/// Parses a test expression.
pub fn p(s: &str) -> Expr {
    parse(s).unwrap_or_else(|e| panic!("`{s}`: {e}"))
}

/// Symbols by name.
pub fn symbols(names: &[&str]) -> Vec<Symbol> {
    names.iter().map(|n| Symbol::new(n)).collect()
}

/// The mass matrix, row-major, as one output block.
pub fn mass_matrix_entries() -> Vec<Expr> {
    MASS_MATRIX.iter().flatten().map(|s| p(s)).collect()
}

/// The every-function expressions as one output block.
pub fn every_function_entries() -> Vec<Expr> {
    EVERY_FUNCTION.iter().map(|s| p(s)).collect()
}

/// A deterministic stream of uniform numbers in [lo, hi) (xorshift64*).
pub struct Uniform(u64);

impl Uniform {
    /// A stream from a seed.
    pub fn new(seed: u64) -> Self {
        Uniform(seed.max(1))
    }
    /// The next number in [lo, hi).
    pub fn next(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let r = self.0.wrapping_mul(0x2545_f491_4f6c_dd1d) >> 11;
        lo + (hi - lo) * (r as f64 / (1u64 << 53) as f64)
    }
}

/// Leaves of random expressions: symbols, small rationals, π.
fn leaf() -> impl Strategy<Value = Expr> {
    prop_oneof![
        prop::sample::select(vec!["x", "q1", "theta_dot", "lc2"]).prop_map(Expr::sym),
        (-5i64..6).prop_map(Expr::int),
        (-5i64..6, 1i64..5).prop_map(|(n, d)| Expr::num(Rational::new(n, d))),
        Just(Expr::pi()),
    ]
}

/// Random expressions of every kind of node, up to depth 4.
pub fn expr() -> impl Strategy<Value = Expr> {
    leaf().prop_recursive(4, 24, 3, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 2..4).prop_map(Expr::add_all),
            prop::collection::vec(inner.clone(), 2..4).prop_map(Expr::mul_all),
            (inner.clone(), -7i64..8, 1i64..3)
                .prop_map(|(b, n, d)| Expr::pow(b, Expr::num(Rational::new(n, d)))),
            (inner.clone(), inner.clone()).prop_map(|(b, e)| Expr::pow(b, e)),
            (
                prop::sample::select(Func::ALL.to_vec()),
                inner.clone(),
                inner
            )
                .prop_map(|(f, a, b)| {
                    let args = if f.arity() == 2 { vec![a, b] } else { vec![a] };
                    Expr::call(f, args)
                }),
        ]
    })
}

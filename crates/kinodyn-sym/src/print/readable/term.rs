//! One term c · Π fᵢ^eᵢ of a readable sum: a rational coefficient and powers of
//! factors (symbols, atoms, cos β, sin β, tan β), exponents of either sign.

use crate::expr::Expr;
use crate::rational::Rational;
use std::collections::BTreeMap;

/// The factors of a term and their exponents (never 0).
pub type Factors = BTreeMap<Expr, i32>;

/// c · Π fᵢ^eᵢ.
#[derive(Clone, PartialEq, Eq, Debug)]
pub struct RTerm {
    /// The coefficient, nonzero.
    pub coef: Rational,
    /// The factors.
    pub factors: Factors,
}

impl RTerm {
    /// The constant c.
    pub fn constant(c: Rational) -> RTerm {
        RTerm {
            coef: c,
            factors: Factors::new(),
        }
    }

    /// Multiplies by f^e.
    pub fn push(&mut self, f: Expr, e: i32) {
        if e == 0 {
            return;
        }
        let x = self.factors.entry(f.clone()).or_insert(0);
        *x += e;
        if *x == 0 {
            self.factors.remove(&f);
        }
    }

    /// self / other.
    pub fn div(&self, other: &RTerm) -> Option<RTerm> {
        let mut t = RTerm {
            coef: &self.coef / &other.coef,
            factors: self.factors.clone(),
        };
        if other.coef.is_zero() {
            return None;
        }
        for (f, e) in &other.factors {
            t.push(f.clone(), -e);
        }
        Some(t)
    }

    /// The term as an expression.
    pub fn expr(&self) -> Expr {
        Expr::mul_all(
            std::iter::once(Expr::num(self.coef.clone()))
                .chain(self.factors.iter().map(|(f, e)| f.powi(i64::from(*e)))),
        )
    }
}

/// The content of terms: the gcd of the coefficients (negative when every coefficient
/// is) times each factor to its least positive exponent over all terms.
pub fn content(terms: &[RTerm]) -> RTerm {
    let Some(first) = terms.first() else {
        return RTerm::constant(Rational::ONE);
    };
    let mut coef = first.coef.abs();
    for t in &terms[1..] {
        coef = coef.gcd(&t.coef);
    }
    if terms.iter().all(|t| t.coef.is_negative()) {
        coef = -coef;
    }
    let mut factors = Factors::new();
    for (f, &e) in &first.factors {
        let min = terms
            .iter()
            .map(|t| t.factors.get(f).copied().unwrap_or(0))
            .min()
            .unwrap_or(0);
        if e > 0 && min > 0 {
            factors.insert(f.clone(), min);
        }
    }
    RTerm { coef, factors }
}

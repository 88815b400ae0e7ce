//! Parameter values bound as expressions: `l = 2`, `phi_max = pi/6`, substituted
//! once into every object a derivation returns. The parameters not bound stay
//! symbols (generated code reads them from its parameter array).
//!
//! A bound value is an expression of numbers, kept exact (`pi/6` stays π/6, it is
//! not rounded to a float first), so that the printed objects read as the user
//! wrote them.

use super::DeriveError;
use crate::model::Model;
use kinodyn_sym::{Expr, Symbol, normal, subs};
use rustc_hash::FxHashMap;

/// Parameter symbols ↦ their values as expressions.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Bindings {
    map: FxHashMap<Symbol, Expr>,
}

impl Bindings {
    /// The bindings `pairs` of parameters of `model`. Fails, naming the model's
    /// parameters, when a symbol is not one, or when a value is not an expression of
    /// numbers.
    pub fn new(model: &Model, pairs: &[(Symbol, Expr)]) -> Result<Bindings, DeriveError> {
        let mut map = FxHashMap::default();
        for (symbol, value) in pairs {
            if !model.parameters().iter().any(|p| p.symbol == *symbol) {
                let known: Vec<&str> = model.parameters().iter().map(|p| p.name.as_str()).collect();
                return Err(DeriveError::NotAParameter {
                    name: symbol.to_string(),
                    known: if known.is_empty() {
                        "(none)".to_string()
                    } else {
                        known.join(", ")
                    },
                });
            }
            if let Err(unbound) = kinodyn_sym::eval(value, &[]) {
                return Err(DeriveError::NotANumber {
                    name: symbol.to_string(),
                    symbol: unbound.0,
                });
            }
            map.insert(*symbol, value.clone());
        }
        Ok(Bindings { map })
    }

    /// Whether nothing is bound.
    pub fn is_empty(&self) -> bool {
        self.map.is_empty()
    }

    /// Whether `parameter` is bound.
    pub fn binds(&self, parameter: Symbol) -> bool {
        self.map.contains_key(&parameter)
    }

    /// The substitution itself.
    pub fn map(&self) -> &FxHashMap<Symbol, Expr> {
        &self.map
    }

    /// `e` with the bound values substituted (as written: no normal form).
    pub fn apply(&self, e: &Expr) -> Expr {
        if self.map.is_empty() {
            e.clone()
        } else {
            subs(e, &self.map)
        }
    }

    /// `e` with the bound values substituted, in normal form: the form code
    /// generation starts from.
    pub fn apply_normal(&self, e: &Expr) -> Expr {
        normal(&subs(e, &self.map))
    }

    /// Every entry of `rows` through [`apply_normal`](Bindings::apply_normal).
    pub fn apply_normal_rows(&self, rows: &[Vec<Expr>]) -> Vec<Vec<Expr>> {
        rows.iter()
            .map(|r| r.iter().map(|e| self.apply_normal(e)).collect())
            .collect()
    }

    /// The parameters of `model` left symbolic, in file order.
    pub fn left_symbolic(&self, model: &Model) -> Vec<Symbol> {
        model
            .parameters()
            .iter()
            .filter(|p| !self.binds(p.symbol))
            .map(|p| p.symbol)
            .collect()
    }
}

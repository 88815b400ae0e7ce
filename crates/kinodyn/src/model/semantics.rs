//! The mathematical checks of a model file, run when it is loaded, after its shapes
//! and symbols are known to be right. Each failure is a [`ModelError`] at the key it
//! is about, so that a model that cannot mean anything is bad input (exit 2 on the
//! command line) before any derivation starts:
//!
//! - **Holonomic constraints** hᵢ(q) = 0 that are identically 0 (they constrain
//!   nothing and make the saddle matrix singular), or that can have no real solution:
//!   with the parameters at their values, h = c + Σ (terms of one sign) + Σ (bounded
//!   trigonometric terms) where |c| exceeds the bound of the trigonometric terms and
//!   every even-power term has the sign of c (`1`, `x^2 + 1`, `sin(theta) + 2`). A
//!   constraint outside this class is not judged.
//! - **The mass matrix** `dynamics.mass_matrix`: its determinant must not vanish
//!   identically. Decided by the rank of K at random points with the parameters at
//!   their values ([`crate::lie::generic_rank`]); a deficient rank is confirmed exactly
//!   by fraction-free elimination ([`crate::constraints::bareiss`]) when n ≤ 4. A mass
//!   matrix from `[[bodies]]` is derived later and not checked here.
//! - **A given G with constraints**: AᵀG = 0 exactly in normal form
//!   ([`crate::constraints::check_feasible_directions`]) and rank G = n − rank A at
//!   random points, so that G spans all the feasible directions and no others.

use super::context::Ctx;
use super::error::{ErrorKind, ModelError};
use super::{Model, Parameter};
use crate::constraints::bareiss;
use crate::constraints::feasible_directions::check_feasible_directions;
use crate::constraints::gaussian_elimination::to_frac;
use crate::constraints::pfaffian::constraint_rows;
use crate::lie::generic_rank::{SAMPLE_COUNT, SamplePoints, generic_rank};
use kinodyn_sym::normal::Frac;
use kinodyn_sym::normal::convert::from_expr;
use kinodyn_sym::normal::generator::{Gen, info};
use kinodyn_sym::normal::poly::Poly;
use kinodyn_sym::{Expr, Rational, Symbol, subs};
use rustc_hash::FxHashMap;
use std::ops::Range;

/// Where the keys the checks are about are written in the file.
#[derive(Debug, Clone, Default)]
pub(crate) struct Spans {
    /// `kinematics.G`.
    pub g: Option<Range<usize>>,
    /// `dynamics.mass_matrix`.
    pub mass_matrix: Option<Range<usize>>,
    /// Each entry of `constraints.holonomic`.
    pub holonomic: Vec<Range<usize>>,
}

/// The largest n for which a rank-deficient mass matrix is confirmed exactly.
const EXACT_CONFIRM_MAX: usize = 4;

fn parameter_values(parameters: &[Parameter]) -> FxHashMap<Symbol, f64> {
    parameters.iter().map(|p| (p.symbol, p.value)).collect()
}

/// Runs the checks of the module docs on `model`.
pub(crate) fn check(ctx: &Ctx, model: &Model, spans: &Spans) -> Result<(), ModelError> {
    let values = parameter_values(&model.parameters);
    for (i, h) in model.holonomic.iter().enumerate() {
        if let Some(why) = unsatisfiable(h, &values) {
            return Err(ctx.err(
                ErrorKind::Unsatisfiable,
                spans.holonomic.get(i).cloned(),
                format!("constraints.holonomic entry {} = `{h}`: {why}", i + 1),
            ));
        }
    }
    let q = model.coordinate_symbols();
    let points = SamplePoints::new(&q, &values, SAMPLE_COUNT, 0x5eed);
    let unbound = |e: kinodyn_sym::UnboundSymbol| {
        ctx.err(
            ErrorKind::UnknownSymbol,
            None,
            format!("`{}` has no value at the sample points", e.0),
        )
    };
    if let Some(k) = model
        .dynamics
        .as_ref()
        .and_then(|d| d.mass_matrix.as_deref())
    {
        let n = k.len();
        let rank = generic_rank(k, &points).map_err(unbound)?;
        let exactly_singular = n > EXACT_CONFIRM_MAX || {
            let bound = with_values(k, &model.parameters);
            let zero_rhs = vec![Vec::<Frac>::new(); n];
            bareiss::solve(&to_frac(&bound), &zero_rhs).is_none()
        };
        if rank < n && exactly_singular {
            return Err(ctx.err(
                ErrorKind::Singular,
                spans.mass_matrix.clone(),
                format!(
                    "dynamics.mass_matrix has rank {rank} < n = {n} at every sample point: its \
                     determinant is identically 0, so it is no mass matrix (K must be positive \
                     definite); check for a zero or dependent row, or a parameter at 0"
                ),
            ));
        }
    }
    let rows = constraint_rows(model);
    if let (Some(g), false) = (&model.kinematics_g, rows.is_empty()) {
        let a: Vec<Vec<Expr>> = rows.iter().map(|r| r.a.clone()).collect();
        check_feasible_directions(&a, g, &points).map_err(|e| {
            ctx.err(
                ErrorKind::NotFeasible,
                spans.g.clone(),
                format!("kinematics.G does not fit the constraints: {e}"),
            )
        })?;
        let rank_a = generic_rank(&a, &points).map_err(unbound)?;
        let (n, m) = (q.len(), g.first().map_or(0, Vec::len));
        if m + rank_a != n {
            return Err(ctx.err(
                ErrorKind::NotFeasible,
                spans.g.clone(),
                format!(
                    "kinematics.G has {m} columns, but the {} constraint rows (rank {rank_a}) \
                     leave n - rank A = {} feasible directions: G must span all of them",
                    a.len(),
                    n - rank_a
                ),
            ));
        }
    }
    Ok(())
}

/// The exact number of the double `v` (its shortest decimal form).
pub(crate) fn number(v: f64) -> Expr {
    let r = Rational::parse_decimal(&format!("{:e}", v.abs())).unwrap_or(Rational::ZERO);
    if v < 0.0 { -Expr::num(r) } else { Expr::num(r) }
}

/// The entries of `m` with every parameter replaced by its value.
fn with_values(m: &[Vec<Expr>], parameters: &[Parameter]) -> Vec<Vec<Expr>> {
    let map: FxHashMap<Symbol, Expr> = parameters
        .iter()
        .map(|p| (p.symbol, number(p.value)))
        .collect();
    m.iter()
        .map(|r| r.iter().map(|e| subs(e, &map)).collect())
        .collect()
}

/// Why h(q) = 0 cannot be satisfied (or constrains nothing), if that can be told
/// from its normal form with the parameters at `values` (see the module docs).
fn unsatisfiable(h: &Expr, values: &FxHashMap<Symbol, f64>) -> Option<String> {
    let f = from_expr(h);
    if f.is_zero() {
        return Some("it is identically 0 and constrains nothing".to_string());
    }
    // h = N/D vanishes only where N does.
    let (c, trig_bound, even_sign) = bounds(&f.num, values)?;
    let sign = if c > trig_bound && even_sign >= 0 {
        "positive"
    } else if c < -trig_bound && even_sign <= 0 {
        "negative"
    } else {
        return None;
    };
    Some(format!(
        "it is {sign} for every q (its constant part {c} outweighs every term that varies), \
         so h(q) = 0 has no solution"
    ))
}

/// For N = c + Σ trigonometric terms with parameter coefficients + Σ even-power terms:
/// (c, Σ |trigonometric coefficients|, the common sign of the even-power terms: 1, −1,
/// or 0 for none), or `None` when a term is of none of these kinds or the signs differ.
fn bounds(num: &Poly, values: &FxHashMap<Symbol, f64>) -> Option<(f64, f64, i8)> {
    let (mut c, mut trig, mut sign) = (0.0f64, 0.0f64, 0i8);
    for t in &num.terms {
        let mut value = t.coef.to_f64();
        let mut varies = false;
        for &(id, e) in t.mono.factors() {
            let x = match info(id).generator {
                Gen::Sym(s) => match values.get(&s) {
                    Some(v) => *v,
                    None if e % 2 == 0 => {
                        varies = true;
                        continue;
                    }
                    None => return None,
                },
                Gen::Pi => std::f64::consts::PI,
                Gen::Unit | Gen::Atom(_) => return None,
            };
            value *= x.powi(i32::try_from(e).ok()?);
        }
        if value == 0.0 {
            continue;
        }
        match (t.trig.is_one(), varies) {
            (true, false) => c += value,
            (false, false) => trig += value.abs(),
            (true, true) => {
                let s = if value > 0.0 { 1 } else { -1 };
                if sign != 0 && sign != s {
                    return None;
                }
                sign = s;
            }
            (false, true) => return None,
        }
    }
    Some((c, trig, sign))
}

//! Size limits of the normal form: no input takes unbounded time or memory.
//!
//! Expanding products and powers is the price of the normal form, and a short input
//! can ask for an enormous one: (a + b + … + z)⁸ has 13,884,156 terms. Every
//! multiplication of polynomials therefore checks, *before* it allocates:
//!
//! - **products**: the number of term-by-term products |A|·|B| it would take
//!   ([`Limits::max_products`], a bound on time and on the scratch it needs);
//! - **coefficient work**: the same products weighted by the size of the
//!   coefficients, |A|·w_A·|B|·w_B with w the weight of the largest coefficient of
//!   each factor ([`Rational::words`](crate::rational::Rational::words): its 64-bit
//!   words, eight times as many for a fraction, which every product reduces by a
//!   gcd), against the same [`Limits::max_products`]: the exact rationals of a
//!   product grow with every power taken, so that a few thousand terms with
//!   coefficients of a thousand bits (`(x/(27.5 + (pi + 5.2)^7)^8 + theta^2)^8`)
//!   would take minutes though their count of term products is modest;
//! - **degree**: the total degree of the result, deg A + deg B
//!   ([`Limits::max_degree`], a bound on the size of the coefficients, which grow
//!   with it: (1 + x)^n has coefficients of n bits);
//!
//! and its result, and every sum, is checked against **terms**, the number of terms
//! of one polynomial ([`Limits::max_terms`]).
//!
//! Past a limit the engine does not abort and does not fail: the product or power
//! that would be too large stays unexpanded, an atom of the normal form (its value is
//! unchanged, but identities through it are no longer decided), and the first limit
//! hit is recorded for the thread as a [`SizeLimit`]. [`checked`] runs a computation
//! and returns that record as an error; [`crate::normal::try_normal`] is
//! [`normal`](fn@crate::normal) under [`checked`]. Inside [`checked`], once a limit is hit, the rest of the
//! computation converts each expression to a single atom without expanding
//! anything, so that it ends quickly; its result is discarded.
//!
//! The limits in force are the thread's (set with [`with_limits`]) or else the
//! process's defaults ([`set_default_limits`], [`Limits::default`] until then), so
//! that a program sets them once and every thread follows.
//!
//! ```
//! use kinodyn_sym::limits::{Limits, SizeLimit};
//! use kinodyn_sym::try_normal;
//! use kinodyn_sym::parse;
//! let e = parse("(a+b+c+d+e+f+g+h+i+j+k+l+m+n+o+p+q+r+s+t+u+v+w+x+y+z)^8").unwrap();
//! let err: SizeLimit = try_normal(&e, &Limits::default()).unwrap_err();
//! assert!(err.to_string().contains("term products"));
//! let small = try_normal(&parse("(1 + x)^3").unwrap(), &Limits::default()).unwrap();
//! assert_eq!(small, parse("1 + 3*x + 3*x^2 + x^3").unwrap());
//! ```

use crate::expr::Expr;
use std::cell::{Cell, RefCell};
use std::fmt;
use std::sync::atomic::{AtomicU32, AtomicU64, Ordering};

/// The size limits of the normal form (see the module docs).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Limits {
    /// The most terms of one polynomial (a numerator or a denominator).
    pub max_terms: usize,
    /// The highest total degree of a monomial of an expanded product or power.
    pub max_degree: u32,
    /// The most term-by-term products of one multiplication of polynomials.
    pub max_products: u64,
}

impl Limits {
    /// 100,000 terms, total degree 1,000, 50,000,000 term products: a few seconds and
    /// some ten megabytes at most per product, far above what the mechanics of the
    /// built-in models and the 12-link chain need (the largest entry of its C(q, q̇)
    /// has a few thousand terms).
    pub const DEFAULT: Limits = Limits {
        max_terms: 100_000,
        max_degree: 1_000,
        max_products: 50_000_000,
    };
}

impl Default for Limits {
    fn default() -> Limits {
        Limits::DEFAULT
    }
}

/// Which limit was hit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum LimitKind {
    /// [`Limits::max_terms`].
    Terms,
    /// [`Limits::max_degree`].
    Degree,
    /// [`Limits::max_products`].
    Products,
    /// [`Limits::max_products`], the products weighted by their coefficients' words.
    Coefficients,
}

impl LimitKind {
    /// The field of [`Limits`] that bounds this size, and that raising lifts it.
    pub fn field(self) -> &'static str {
        match self {
            LimitKind::Terms => "max_terms",
            LimitKind::Degree => "max_degree",
            LimitKind::Products | LimitKind::Coefficients => "max_products",
        }
    }
}

/// A limit of the normal form was hit: which, the size asked for, the limit, and the
/// beginning of the expression whose conversion hit it (when one was being converted).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub struct SizeLimit {
    /// Which limit.
    pub kind: LimitKind,
    /// The size the operation would have reached (terms, degree or products).
    pub needed: u64,
    /// The limit in force.
    pub limit: u64,
    /// The text of the innermost expression whose normal form hit the limit, cut to
    /// [`SizeLimit::EXPR_CHARS`] characters (with `…`), if one was being converted.
    pub expr: Option<String>,
}

impl SizeLimit {
    /// How much of the expression's text an error keeps.
    pub const EXPR_CHARS: usize = 120;

    fn what(&self) -> String {
        let n = group(self.needed);
        let l = format!("the limit {} is {}", self.kind.field(), group(self.limit));
        match self.kind {
            LimitKind::Terms => format!("would have {n} terms ({l})"),
            LimitKind::Degree => format!("would have degree {n} ({l})"),
            LimitKind::Products => format!("would take {n} term products ({l})"),
            LimitKind::Coefficients => format!(
                "would take {n} term products weighted by the size of their coefficients ({l})"
            ),
        }
    }
}

impl fmt::Display for SizeLimit {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.expr {
            Some(e) => write!(f, "the normal form of `{e}` {}", self.what()),
            None => write!(f, "a normal form {}", self.what()),
        }
    }
}

/// `n` with thousands separated by commas.
fn group(n: u64) -> String {
    let s = n.to_string();
    let mut out = String::with_capacity(s.len() + s.len() / 3);
    for (i, c) in s.chars().enumerate() {
        if i > 0 && (s.len() - i) % 3 == 0 {
            out.push(',');
        }
        out.push(c);
    }
    out
}

/// The text of `e`, cut to [`SizeLimit::EXPR_CHARS`] characters: printing stops
/// there, so a huge expression costs no more than its beginning.
pub(crate) fn prefix(e: &Expr) -> String {
    /// A writer that refuses to grow past `room` characters.
    struct Bounded {
        text: String,
        room: usize,
    }
    impl fmt::Write for Bounded {
        fn write_str(&mut self, s: &str) -> fmt::Result {
            for c in s.chars() {
                if self.room == 0 {
                    return Err(fmt::Error);
                }
                self.text.push(c);
                self.room -= 1;
            }
            Ok(())
        }
    }
    let mut w = Bounded {
        text: String::new(),
        room: SizeLimit::EXPR_CHARS,
    };
    if fmt::Write::write_fmt(&mut w, format_args!("{e}")).is_err() {
        w.text.push('…');
    }
    w.text
}

static DEFAULT_TERMS: AtomicU64 = AtomicU64::new(Limits::DEFAULT.max_terms as u64);
static DEFAULT_DEGREE: AtomicU32 = AtomicU32::new(Limits::DEFAULT.max_degree);
static DEFAULT_PRODUCTS: AtomicU64 = AtomicU64::new(Limits::DEFAULT.max_products);

thread_local! {
    static THREAD: Cell<Option<Limits>> = const { Cell::new(None) };
    /// The first limit hit inside the innermost [`checked`], and how deep we are.
    static HIT: RefCell<Option<SizeLimit>> = const { RefCell::new(None) };
    static DEPTH: Cell<u32> = const { Cell::new(0) };
}

/// Makes `l` the limits of every thread that has not set its own.
pub fn set_default_limits(l: Limits) {
    DEFAULT_TERMS.store(l.max_terms as u64, Ordering::Relaxed);
    DEFAULT_DEGREE.store(l.max_degree, Ordering::Relaxed);
    DEFAULT_PRODUCTS.store(l.max_products, Ordering::Relaxed);
}

/// The limits in force on this thread.
pub fn current() -> Limits {
    THREAD.with(Cell::get).unwrap_or_else(|| Limits {
        max_terms: usize::try_from(DEFAULT_TERMS.load(Ordering::Relaxed)).unwrap_or(usize::MAX),
        max_degree: DEFAULT_DEGREE.load(Ordering::Relaxed),
        max_products: DEFAULT_PRODUCTS.load(Ordering::Relaxed),
    })
}

/// Runs `f` with `l` as this thread's limits, then restores the previous ones.
pub fn with_limits<R>(l: Limits, f: impl FnOnce() -> R) -> R {
    struct Restore(Option<Limits>);
    impl Drop for Restore {
        fn drop(&mut self) {
            THREAD.with(|t| t.set(self.0));
        }
    }
    let _restore = Restore(THREAD.with(|t| t.replace(Some(l))));
    f()
}

/// Runs `f` and returns its result, or the first [`SizeLimit`] hit while it ran (the
/// result is then discarded). Nests: an inner `checked` reports its own limit, and an
/// outer one sees it only through the inner's caller.
pub fn checked<R>(f: impl FnOnce() -> R) -> Result<R, SizeLimit> {
    /// Leaves the scope (also when `f` unwinds): the outer scope's record is restored.
    struct Scope(Option<SizeLimit>);
    impl Drop for Scope {
        fn drop(&mut self) {
            DEPTH.with(|d| d.set(d.get() - 1));
            HIT.with(|h| *h.borrow_mut() = self.0.take());
        }
    }
    let scope = Scope(HIT.with(|h| h.borrow_mut().take()));
    DEPTH.with(|d| d.set(d.get() + 1));
    let r = f();
    let hit = HIT.with(|h| h.borrow_mut().take());
    drop(scope);
    match hit {
        Some(e) => Err(e),
        None => Ok(r),
    }
}

/// [`checked`], naming `what` as the expression when the limit was hit outside the
/// conversion of an expression (in arithmetic on normal forms already built, such as
/// a determinant), so that the error always says what was too large.
pub fn checked_as<R>(what: &str, f: impl FnOnce() -> R) -> Result<R, SizeLimit> {
    checked(f).map_err(|mut limit| {
        if limit.expr.is_none() {
            limit.expr = Some(what.to_string());
        }
        limit
    })
}

/// Records that `kind` was hit (size `needed` against `limit`); the first record of a
/// [`checked`] scope stays.
pub(crate) fn hit(kind: LimitKind, needed: u64, limit: u64) {
    if DEPTH.with(Cell::get) == 0 {
        return;
    }
    HIT.with(|h| {
        let mut h = h.borrow_mut();
        if h.is_none() {
            *h = Some(SizeLimit {
                kind,
                needed,
                limit,
                expr: None,
            });
        }
    });
}

/// Whether a limit has been hit in the innermost [`checked`] scope: its result will be
/// discarded, so the rest of its work can be skipped, and nothing computed in it since
/// should be shown.
pub fn tripped() -> bool {
    DEPTH.with(Cell::get) > 0 && HIT.with(|h| h.borrow().is_some())
}

/// The atom that stands for a result discarded by [`checked`] after a limit was hit.
pub(crate) fn placeholder() -> Expr {
    Expr::symbol(crate::Symbol::new("size_limit_exceeded"))
}

/// Names `e` as the expression whose conversion hit the recorded limit, unless one
/// is named already (the innermost wins).
pub(crate) fn name_expr(e: &Expr) {
    HIT.with(|h| {
        if let Some(s) = h.borrow_mut().as_mut() {
            if s.expr.is_none() {
                s.expr = Some(prefix(e));
            }
        }
    });
}

/// Checks a multiplication of polynomials with `a.0` and `b.0` terms, whose largest
/// coefficients take `a.1` and `b.1` words, and of total degrees `da` and `db`, before
/// it allocates; records and returns the limit it would break.
pub(crate) fn check_product(
    a: (usize, u64),
    b: (usize, u64),
    da: u32,
    db: u32,
) -> Result<(), LimitKind> {
    let l = current();
    let products = (a.0 as u64).saturating_mul(b.0 as u64);
    if products > l.max_products {
        hit(LimitKind::Products, products, l.max_products);
        return Err(LimitKind::Products);
    }
    let work = products.saturating_mul(a.1.max(1).saturating_mul(b.1.max(1)));
    if work > l.max_products {
        hit(LimitKind::Coefficients, work, l.max_products);
        return Err(LimitKind::Coefficients);
    }
    let degree = u64::from(da) + u64::from(db);
    if degree > u64::from(l.max_degree) {
        hit(LimitKind::Degree, degree, u64::from(l.max_degree));
        return Err(LimitKind::Degree);
    }
    Ok(())
}

/// Checks a polynomial of `n` terms; records and returns the limit it breaks.
pub(crate) fn check_terms(n: usize) -> Result<(), LimitKind> {
    let l = current();
    if n > l.max_terms {
        hit(LimitKind::Terms, n as u64, l.max_terms as u64);
        return Err(LimitKind::Terms);
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn thousands_are_grouped() {
        assert_eq!(group(0), "0");
        assert_eq!(group(999), "999");
        assert_eq!(group(1000), "1,000");
        assert_eq!(group(564_095_001), "564,095,001");
    }

    #[test]
    fn nested_scopes_report_their_own_limit() {
        let outer = checked(|| {
            let inner = checked(|| hit(LimitKind::Terms, 5, 4));
            assert!(inner.is_err());
            assert!(!tripped(), "the inner record does not leak out");
        });
        assert!(outer.is_ok());
        let r = checked(|| {
            hit(LimitKind::Degree, 7, 6);
            hit(LimitKind::Terms, 9, 8);
        });
        assert_eq!(
            r.unwrap_err().kind,
            LimitKind::Degree,
            "the first record stays"
        );
        hit(LimitKind::Terms, 1, 0);
        assert!(!tripped(), "outside any scope nothing is recorded");
    }
}

//! Integrability of one Pfaffian constraint ω = a(q)·dq = 0, taken alone.
//!
//! - **Exact:** ω = dh, i.e. a = ∇h (the lecture's test). On a simply connected
//!   domain this holds iff ω is closed, dω = 0: ∂aᵢ/∂qⱼ = ∂aⱼ/∂qᵢ for all i < j,
//!   decided exactly in normal form. Then h is sought by integrating term by term in
//!   the Fourier polynomial class, one coordinate at a time,
//!   h = ∫a₁dq₁ + ∫(a₂ − ∂₂h₁)dq₂ + …, and kept only if ∇h = a holds in normal form.
//!   Where an antiderivative leaves the class (a quotient whose denominator depends on
//!   the variable, an atom such as √x or exp x, a polynomial in an angle times its
//!   sine) the constraint is reported exact without h. The constant of integration is
//!   0: the constraint is h(q) = c with c = h(q₀).
//! - **Integrable:** μ(q)ω is exact for some factor μ ≠ 0. By Frobenius for one form
//!   this holds iff ω ∧ dω = 0: for all i < j < k,
//!   aᵢ(∂ⱼa_k − ∂_ka_j) + aⱼ(∂_ka_i − ∂ᵢa_k) + a_k(∂ᵢa_j − ∂ⱼa_i) = 0
//!   (always true for n ≤ 2). The constraint is holonomic.
//! - **Nonholonomic:** otherwise (the unicycle's sin θ dx − cos θ dy).

use kinodyn_sym::normal::convert::{from_expr, to_expr};
use kinodyn_sym::normal::generator::{self, Gen};
use kinodyn_sym::normal::monomial::MonoId;
use kinodyn_sym::normal::poly::{Poly, Term};
use kinodyn_sym::normal::{Frac, is_zero};
use kinodyn_sym::{Expr, Rational, Symbol, diff, normal};

/// The class of one constraint taken alone.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConstraintClass {
    /// a = ∇h: holonomic, h(q) = c.
    Exact,
    /// μa = ∇h for a factor μ(q): holonomic.
    Integrable,
    /// Not integrable.
    Nonholonomic,
}

impl ConstraintClass {
    /// The name used in reports: "exact", "integrable", "nonholonomic".
    pub fn as_str(self) -> &'static str {
        match self {
            ConstraintClass::Exact => "exact",
            ConstraintClass::Integrable => "integrable",
            ConstraintClass::Nonholonomic => "nonholonomic",
        }
    }
    /// Whether the constraint is holonomic (exact or integrable).
    pub fn is_holonomic(self) -> bool {
        self != ConstraintClass::Nonholonomic
    }
}

/// The class of a constraint, and h where it is exact and h was found.
#[derive(Debug, Clone)]
pub struct Integrability {
    /// Exact, integrable or nonholonomic.
    pub class: ConstraintClass,
    /// h(q) with ∇h = a (normal form), when exact and found in the class.
    pub h: Option<Expr>,
}

/// Whether ω = a·dq is closed: ∂aᵢ/∂qⱼ = ∂aⱼ/∂qᵢ for all i < j (normal form).
pub fn is_closed(a: &[Expr], q: &[Symbol]) -> bool {
    let n = q.len();
    (0..n).all(|i| (i + 1..n).all(|j| is_zero(&(diff(&a[i], q[j]) - diff(&a[j], q[i])))))
}

/// Whether ω ∧ dω = 0 (Frobenius for one form): ω = a·dq has an integrating factor.
pub fn has_integrating_factor(a: &[Expr], q: &[Symbol]) -> bool {
    let n = q.len();
    let d: Vec<Vec<Expr>> = a
        .iter()
        .map(|ai| q.iter().map(|x| diff(ai, *x)).collect())
        .collect();
    // curl c_ij = ∂ᵢa_j − ∂ⱼa_i
    let c = |i: usize, j: usize| &d[j][i] - &d[i][j];
    for i in 0..n {
        for j in i + 1..n {
            for k in j + 1..n {
                let e = &a[i] * c(j, k) + &a[j] * c(k, i) + &a[k] * c(i, j);
                if !is_zero(&e) {
                    return false;
                }
            }
        }
    }
    true
}

/// Classifies the constraint a(q)ᵀq̇ = 0 (a has n = q.len() entries).
///
/// ```
/// use kinodyn::constraints::integrability::{classify, ConstraintClass};
/// use kinodyn_sym::{parse, Symbol, equivalent};
/// let q = [Symbol::new("x"), Symbol::new("y")];
/// let r = classify(&[parse("2*x").unwrap(), parse("2*y").unwrap()], &q);
/// assert_eq!(r.class, ConstraintClass::Exact);
/// assert!(equivalent(&r.h.unwrap(), &parse("x^2 + y^2").unwrap()));
/// ```
pub fn classify(a: &[Expr], q: &[Symbol]) -> Integrability {
    assert_eq!(
        a.len(),
        q.len(),
        "classify: a has {} entries for {} coordinates",
        a.len(),
        q.len()
    );
    if is_closed(a, q) {
        Integrability {
            class: ConstraintClass::Exact,
            h: potential(a, q),
        }
    } else if has_integrating_factor(a, q) {
        Integrability {
            class: ConstraintClass::Integrable,
            h: None,
        }
    } else {
        Integrability {
            class: ConstraintClass::Nonholonomic,
            h: None,
        }
    }
}

/// h with ∇h = a, found by term-by-term integration in the normal form's class and
/// verified by differentiation; `None` if an antiderivative leaves the class or the
/// verification fails (a not closed).
pub fn potential(a: &[Expr], q: &[Symbol]) -> Option<Expr> {
    let mut h = Frac::constant(Rational::ZERO);
    for (j, x) in q.iter().enumerate() {
        let hx = to_expr(&h);
        let r = from_expr(&(&a[j] - diff(&hx, *x)));
        if r.is_zero() {
            continue;
        }
        h = h.add(&antiderivative(&r, *x)?);
    }
    let h = to_expr(&h);
    let ok = q.iter().zip(a).all(|(x, ai)| is_zero(&(diff(&h, *x) - ai)));
    ok.then(|| normal(&h))
}

/// Whether generator `g` depends on `x`.
fn generator_depends(g: u32, x: Symbol) -> bool {
    match generator::info(g).generator {
        Gen::Sym(s) => s == x,
        Gen::Pi | Gen::Unit => false,
        Gen::Atom(e) => e.contains(x),
    }
}

fn poly_depends(p: &Poly, x: Symbol) -> bool {
    p.terms.iter().any(|t| {
        t.mono
            .factors()
            .iter()
            .any(|&(g, _)| generator_depends(g, x))
            || t.trig.freq().iter().any(|(g, _)| generator_depends(*g, x))
    })
}

/// ∫ f dx within the class: `None` when the denominator or an atom depends on x.
pub fn antiderivative(f: &Frac, x: Symbol) -> Option<Frac> {
    if poly_depends(&f.den, x) {
        return None;
    }
    let xid = generator::sym_id(x);
    let mut out = Vec::new();
    for t in &f.num.terms {
        out.extend(integrate_term(t, x, xid)?);
    }
    Some(Frac::new(Poly::from_terms(out), f.den.clone()))
}

fn with_exponent(t: &Term, xid: u32, e: u32) -> Term {
    let mut mono: Vec<(u32, u32)> = t.mono.factors().to_vec();
    mono.retain(|(g, _)| *g != xid);
    if e > 0 {
        let at = mono
            .iter()
            .position(|(g, _)| *g > xid)
            .unwrap_or(mono.len());
        mono.insert(at, (xid, e));
    }
    Term {
        coef: t.coef.clone(),
        mono: MonoId::new(&mono),
        trig: t.trig,
    }
}

/// ∫ c·x^e·rest·trig dx for one term.
fn integrate_term(t: &Term, x: Symbol, xid: u32) -> Option<Vec<Term>> {
    let e = t
        .mono
        .factors()
        .iter()
        .find(|(g, _)| *g == xid)
        .map_or(0, |(_, e)| *e);
    let k = t
        .trig
        .freq()
        .iter()
        .find(|(g, _)| *g == xid)
        .map(|(_, k)| k.clone());
    let others_depend = t
        .mono
        .factors()
        .iter()
        .any(|&(g, _)| g != xid && generator_depends(g, x))
        || t.trig
            .freq()
            .iter()
            .any(|(g, _)| *g != xid && generator_depends(*g, x));
    if others_depend {
        return None;
    }
    match k {
        None => {
            let mut r = with_exponent(t, xid, e + 1);
            r.coef = &t.coef / &Rational::int(i64::from(e) + 1);
            Some(vec![r])
        }
        Some(k) => Some(integrate_trig(t, xid, e, t.trig.is_sin(), &k)),
    }
}

/// ∫ x^e · {cos, sin}(φ) dx with ∂φ/∂x = k, by parts:
/// ∫x^e cos φ = x^e sin φ / k − (e/k)∫x^(e−1) sin φ,
/// ∫x^e sin φ = −x^e cos φ / k + (e/k)∫x^(e−1) cos φ.
fn integrate_trig(t: &Term, xid: u32, e: u32, sin: bool, k: &Rational) -> Vec<Term> {
    let mut first = with_exponent(t, xid, e);
    first.trig = t.trig.with_sin(!sin);
    let c = &t.coef / k;
    first.coef = if sin { -c } else { c };
    let mut out = vec![first];
    if e > 0 {
        let mut rest = with_exponent(t, xid, e - 1);
        rest.coef = &t.coef * &(&Rational::int(i64::from(e)) / k);
        if !sin {
            rest.coef = -rest.coef;
        }
        out.extend(integrate_trig(&rest, xid, e - 1, !sin, k));
    }
    out
}

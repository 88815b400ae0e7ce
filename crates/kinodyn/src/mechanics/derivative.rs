//! Differentiation inside the normal form.
//!
//! For a symbol x with generator id g, a term c · x^e · m · cos(k·θ) (m the other
//! generators) has
//! ∂/∂x = c e x^(e−1) m cos(k·θ) − c k_x x^e m sin(k·θ),
//! and likewise ∂/∂x sin(k·θ) = k_x cos(k·θ); the frequency vector is unchanged, so
//! the result is canonical after one merge. A quotient follows
//! ∂(N/D) = (N′D − ND′)/D². When some generator is an atom containing x (√x, |x|,
//! exp x, …) the derivative goes through the expression tree instead
//! ([`kinodyn_sym::diff`], then back into normal form).

use kinodyn_sym::Expr;
use kinodyn_sym::normal::Frac;
use kinodyn_sym::normal::convert::{from_expr, to_expr};
use kinodyn_sym::normal::generator::{self, Gen};
use kinodyn_sym::normal::poly::{Poly, Term};
use kinodyn_sym::{Rational, Symbol};
use rustc_hash::FxHashSet;
use smallvec::SmallVec;
use std::cell::RefCell;

/// ∂f/∂x in normal form.
pub fn derivative(f: &Frac, x: Symbol) -> Frac {
    let g = generator::sym_id(x);
    if has_atom_containing(&f.num, g, x) || has_atom_containing(&f.den, g, x) {
        return from_expr(&kinodyn_sym::diff(&to_expr(f), x));
    }
    let dn = poly_derivative(&f.num, g);
    if f.is_poly() {
        return Frac::poly(dn);
    }
    let dd = poly_derivative(&f.den, g);
    if dd.is_zero() {
        return Frac::new(dn, f.den.clone());
    }
    let num = dn.mul(&f.den).add_scaled(&f.num.mul(&dd), -1);
    Frac::new(num, f.den.mul(&f.den))
}

/// Whether a generator of `p` other than x itself is an atom whose expression
/// contains x.
fn has_atom_containing(p: &Poly, g: u32, x: Symbol) -> bool {
    let mut seen: SmallVec<[u32; 16]> = SmallVec::new();
    for t in &p.terms {
        let ids = t
            .mono
            .iter()
            .map(|&(id, _)| id)
            .chain(t.trig.freq.iter().map(|(id, _)| *id));
        for id in ids {
            if id == g || seen.contains(&id) {
                continue;
            }
            seen.push(id);
            if let Some(e) = atom(id) {
                if e.contains(x) {
                    return true;
                }
            }
        }
    }
    false
}

/// The expression of generator `id` when it is an atom. Symbols, π and the unit angle
/// are remembered (per thread) so that the generator table is read once for them.
fn atom(id: u32) -> Option<Expr> {
    thread_local! {
        static PLAIN: RefCell<FxHashSet<u32>> = RefCell::new(FxHashSet::default());
    }
    if PLAIN.with(|p| p.borrow().contains(&id)) {
        return None;
    }
    match generator::info(id).generator {
        Gen::Atom(e) => Some(e),
        _ => {
            PLAIN.with(|p| p.borrow_mut().insert(id));
            None
        }
    }
}

/// ∂p/∂x for a polynomial in which x (generator id `g`) occurs only as itself.
fn poly_derivative(p: &Poly, g: u32) -> Poly {
    let mut out = Vec::new();
    for t in &p.terms {
        if let Some(pos) = t.mono.iter().position(|&(id, _)| id == g) {
            let e = t.mono[pos].1;
            let mut mono = t.mono.clone();
            if e == 1 {
                mono.remove(pos);
            } else {
                mono[pos].1 = e - 1;
            }
            out.push(Term {
                coef: &t.coef * &Rational::int(i64::from(e)),
                mono,
                trig: t.trig.clone(),
            });
        }
        if let Some((_, k)) = t.trig.freq.iter().find(|(id, _)| *id == g) {
            let mut trig = t.trig.clone();
            trig.sin = !trig.sin;
            // d cos(kθ) = −k sin(kθ); d sin(kθ) = k cos(kθ).
            let c = &t.coef * k;
            out.push(Term {
                coef: if t.trig.sin { c } else { -c },
                mono: t.mono.clone(),
                trig,
            });
        }
    }
    Poly::from_terms(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use kinodyn_sym::{equivalent, parse};

    #[test]
    fn agrees_with_the_tree_derivative() {
        let x = Symbol::new("x");
        for s in [
            "x^3*sin(2*x + y)*a + cos(x - y)",
            "(x^2 + cos(x))/(1 + y*sin(x))",
            "sqrt(x)*y + abs(x)^3",
            "cos(x*y)",
        ] {
            let e = parse(s).unwrap();
            let d = to_expr(&derivative(&from_expr(&e), x));
            assert!(equivalent(&d, &kinodyn_sym::diff(&e, x)), "{s}: {d}");
        }
    }
}

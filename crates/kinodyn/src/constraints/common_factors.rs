//! The factors a vector of polynomials holds in common, divided out.
//!
//! A null-space vector of A(q)ᵀ found by elimination is multiplied by the denominators
//! of its entries to make them polynomials (see [`super::gaussian_elimination`]). That
//! product can leave a factor common to every entry: the car's first column comes out
//! as 2 sin θ · (ℓ cos φ cos θ, ℓ cos φ sin θ, sin φ, 0), which vanishes at θ = 0 although
//! the direction it stands for does not. Dividing the factor out gives the same span
//! wherever the factor is nonzero, and a column that vanishes only where the
//! constraints themselves lose rank.
//!
//! Three steps, each exact:
//! 1. for each polynomial d the vector was multiplied by, v ← v / p while p divides
//!    every entry (Fourier division, [`kinodyn_sym::normal::laurent::exact_div`]),
//!    for p the non-monomial part of d and then each of sin s and cos s for the
//!    symbols s of d. The denominator is one expanded product (the car's is
//!    cos(θ − φ) − cos(θ + φ) = 2 sin θ sin φ), and no factorisation is at hand, so
//!    the factors tried are those that make the singular sets of mechanics: the
//!    sines and cosines of single coordinates;
//! 2. the monomial content common to every nonzero entry (a power of a coordinate or
//!    a parameter) is divided out;
//! 3. when the entry at the vector's free coordinate is then a constant c, v ← v / c,
//!    so that entry is 1 (the unicycle's (0, 0, 1)).

use kinodyn_sym::normal::Frac;
use kinodyn_sym::normal::convert::{from_expr, to_expr};
use kinodyn_sym::normal::laurent::{exact_div, worth_trying};
use kinodyn_sym::normal::poly::Poly;
use kinodyn_sym::{Expr, Rational};

/// The most times one factor is divided out of one vector (a bound on the work).
const MAX_POWER: usize = 8;

/// `v` (every entry a polynomial) with the common factors of the module docs divided
/// out: first the non-monomial parts of `multipliers`, then the common monomial
/// content, then the constant at `free`.
pub fn without_common_factors(mut v: Vec<Frac>, multipliers: &[Poly], free: usize) -> Vec<Frac> {
    if v.iter().any(|x| !x.is_poly()) {
        return v;
    }
    for p in multipliers.iter().flat_map(candidates) {
        for _ in 0..MAX_POWER {
            match divided(&v, &p) {
                Some(q) => v = q,
                None => break,
            }
        }
    }
    let content = v
        .iter()
        .filter(|x| !x.is_zero())
        .map(|x| x.num.monomial_content())
        .reduce(|a, b| a.gcd(b));
    if let Some(c) = content.filter(|c| !c.is_one()) {
        v = v
            .iter()
            .map(|x| Frac::poly(x.num.div_monomial(c)))
            .collect();
    }
    if let Some(c) = v
        .get(free)
        .and_then(Frac::as_constant)
        .and_then(|c| c.recip())
    {
        v = v.iter().map(|x| Frac::poly(x.num.scale(&c))).collect();
    }
    v
}

/// The factors of d tried (step 1 of the module docs): its non-monomial part, then
/// sin s and cos s for each symbol s of d; constants left out.
fn candidates(d: &Poly) -> Vec<Poly> {
    let whole = d.div_monomial(d.monomial_content());
    let symbols = to_expr(&Frac::poly(d.clone())).symbols();
    let trig = symbols.into_iter().flat_map(|s| {
        let x = Expr::symbol(s);
        [x.sin(), x.cos()].map(|e| from_expr(&e).num)
    });
    std::iter::once(whole)
        .chain(trig)
        .filter(|p| p.as_constant().is_none())
        .collect()
}

/// v / p entry by entry, if p divides every entry exactly.
fn divided(v: &[Frac], p: &Poly) -> Option<Vec<Frac>> {
    v.iter()
        .map(|x| {
            if x.is_zero() {
                return Some(Frac::constant(Rational::ZERO));
            }
            if !worth_trying(&x.num, p) {
                return None;
            }
            exact_div(&x.num, p).map(Frac::poly)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use kinodyn_sym::{equivalent, parse};

    fn fr(s: &str) -> Frac {
        from_expr(&parse(s).unwrap())
    }

    #[test]
    fn a_trigonometric_factor_of_every_entry_is_divided_out() {
        let v = [
            "2*sin(theta)*l*cos(phi)*cos(theta)",
            "2*sin(theta)*l*cos(phi)*sin(theta)",
            "2*sin(theta)*sin(phi)",
            "0",
        ]
        .map(fr)
        .to_vec();
        let out = without_common_factors(v, &[fr("sin(theta)").num], 2);
        let want = [
            "l*cos(phi)*cos(theta)",
            "l*cos(phi)*sin(theta)",
            "sin(phi)",
            "0",
        ];
        for (o, w) in out.iter().zip(want) {
            // The free entry 2 sin φ is no constant, so the 2 stays.
            assert!(
                equivalent(&to_expr(o), &parse(&format!("2*({w})")).unwrap()),
                "{}",
                to_expr(o)
            );
        }
    }

    #[test]
    fn a_factor_of_only_some_entries_stays() {
        let v = ["cos(theta)", "sin(theta)", "0"].map(fr).to_vec();
        let out = without_common_factors(v.clone(), &[fr("sin(theta)").num], 1);
        assert_eq!(out, v);
    }

    #[test]
    fn the_free_entry_is_made_1_when_constant() {
        let v = ["x*3*cos(q)", "x*6"].map(fr).to_vec();
        let out = without_common_factors(v, &[], 1);
        assert!(equivalent(&to_expr(&out[0]), &parse("cos(q)/2").unwrap()));
        assert!(equivalent(&to_expr(&out[1]), &parse("1").unwrap()));
    }
}

//! Exact division of Fourier polynomials, by Laurent division over ℚ(i).
//!
//! With zⱼ = e^{iθⱼ}, cos(k·θ) = (z^k + z^{−k})/2 and sin(k·θ) = (z^k − z^{−k})/(2i), so a
//! Fourier polynomial is a Laurent polynomial in z (rational exponents) and an ordinary
//! polynomial in the other generators, with Gaussian-rational coefficients. The
//! lexicographic order on exponent vectors is compatible with multiplication, so for a
//! single divisor D the division algorithm (cancel the leading term of the remainder by
//! a multiple of D's) leaves remainder 0 exactly when D divides N. Each quotient exponent
//! is bounded per variable by the extreme exponents of N and D, which bounds the work
//! and ends the search early when D does not divide N.

use super::monomial::{Mono, MonoId};
use super::poly::{Poly, Term};
use super::trig::{Freq, TrigId};
use crate::rational::Rational;
use rustc_hash::FxHashMap;
use std::collections::BTreeMap;

/// A Gaussian rational a + ib.
#[derive(Clone, PartialEq, Debug)]
pub(super) struct Gauss(pub(super) Rational, pub(super) Rational);

impl Gauss {
    pub(super) fn is_zero(&self) -> bool {
        self.0.is_zero() && self.1.is_zero()
    }
    pub(super) fn add(&self, o: &Gauss) -> Gauss {
        Gauss(&self.0 + &o.0, &self.1 + &o.1)
    }
    /// The complex conjugate a − ib.
    pub(super) fn conj(&self) -> Gauss {
        Gauss(self.0.clone(), -&self.1)
    }
    pub(super) fn mul(&self, o: &Gauss) -> Gauss {
        Gauss(
            &(&self.0 * &o.0) - &(&self.1 * &o.1),
            &(&self.0 * &o.1) + &(&self.1 * &o.0),
        )
    }
    pub(super) fn sub(&self, o: &Gauss) -> Gauss {
        Gauss(&self.0 - &o.0, &self.1 - &o.1)
    }
    pub(super) fn div(&self, o: &Gauss) -> Option<Gauss> {
        let n = &(&o.0 * &o.0) + &(&o.1 * &o.1);
        let inv = n.recip()?;
        let conj = Gauss(o.0.clone(), -&o.1);
        let p = self.mul(&conj);
        Some(Gauss(&p.0 * &inv, &p.1 * &inv))
    }
}

type Key = Vec<Rational>;
type Laurent = BTreeMap<Key, Gauss>;

/// Dense variable layout: polynomial generators first, then angle generators.
struct Layout {
    poly: FxHashMap<u32, usize>,
    angle: FxHashMap<u32, usize>,
    poly_ids: Vec<u32>,
    angle_ids: Vec<u32>,
}

impl Layout {
    fn new(ps: &[&Poly]) -> Layout {
        let mut poly_ids: Vec<u32> = Vec::new();
        let mut angle_ids: Vec<u32> = Vec::new();
        for p in ps {
            for t in &p.terms {
                poly_ids.extend(t.mono.factors().iter().map(|&(g, _)| g));
                angle_ids.extend(t.trig.freq().iter().map(|(g, _)| *g));
            }
        }
        poly_ids.sort_unstable();
        poly_ids.dedup();
        angle_ids.sort_unstable();
        angle_ids.dedup();
        let index = |v: &[u32]| v.iter().enumerate().map(|(i, &g)| (g, i)).collect();
        Layout {
            poly: index(&poly_ids),
            angle: index(&angle_ids),
            poly_ids,
            angle_ids,
        }
    }

    fn len(&self) -> usize {
        self.poly_ids.len() + self.angle_ids.len()
    }

    fn to_laurent(&self, p: &Poly) -> Laurent {
        let mut out = Laurent::new();
        let np = self.poly_ids.len();
        for t in &p.terms {
            let mut key = vec![Rational::ZERO; self.len()];
            for &(g, e) in t.mono.factors() {
                key[self.poly[&g]] = Rational::int(i64::from(e));
            }
            let half = &t.coef * &Rational::new(1, 2);
            if t.trig.is_one() {
                add_to(&mut out, key, Gauss(t.coef.clone(), Rational::ZERO));
                continue;
            }
            let mut minus = key.clone();
            for (g, k) in t.trig.freq() {
                key[np + self.angle[g]] = k.clone();
                minus[np + self.angle[g]] = -k;
            }
            let (cp, cm) = if t.trig.is_sin() {
                (Gauss(Rational::ZERO, -&half), Gauss(Rational::ZERO, half))
            } else {
                (
                    Gauss(half.clone(), Rational::ZERO),
                    Gauss(half, Rational::ZERO),
                )
            };
            add_to(&mut out, key, cp);
            add_to(&mut out, minus, cm);
        }
        out
    }

    /// Back to a real Fourier polynomial; `None` if the coefficients are not those of a
    /// real function.
    fn to_poly(&self, l: &Laurent) -> Option<Poly> {
        let np = self.poly_ids.len();
        let mut terms = Vec::new();
        for (key, c) in l {
            let mut mono = Mono::new();
            for (i, e) in key[..np].iter().enumerate() {
                if !e.is_zero() {
                    mono.push((self.poly_ids[i], u32::try_from(e.to_i64()?).ok()?));
                }
            }
            let freq: Freq = key[np..]
                .iter()
                .enumerate()
                .filter(|(_, k)| !k.is_zero())
                .map(|(i, k)| (self.angle_ids[i], k.clone()))
                .collect();
            if freq.is_empty() {
                if !c.1.is_zero() {
                    return None;
                }
                terms.push(Term {
                    coef: c.0.clone(),
                    mono: MonoId::new(&mono),
                    trig: TrigId::ONE,
                });
                continue;
            }
            if freq[0].1.is_negative() {
                // The partner of a canonical exponent: check that it is the conjugate.
                let mut partner = key.clone();
                for k in partner[np..].iter_mut() {
                    *k = -&*k;
                }
                let p = l.get(&partner)?;
                if p.0 != c.0 || p.1 != -&c.1 {
                    return None;
                }
                continue;
            }
            let two = Rational::int(2);
            let mono = MonoId::new(&mono);
            if !c.0.is_zero() {
                terms.push(Term {
                    coef: &two * &c.0,
                    mono,
                    trig: TrigId::new(false, &freq),
                });
            }
            if !c.1.is_zero() {
                terms.push(Term {
                    coef: -&(&two * &c.1),
                    mono,
                    trig: TrigId::new(true, &freq),
                });
            }
        }
        Some(Poly::from_terms(terms))
    }
}

fn add_to(l: &mut Laurent, key: Key, c: Gauss) {
    match l.get_mut(&key) {
        Some(v) => {
            *v = Gauss(&v.0 + &c.0, &v.1 + &c.1);
            if v.is_zero() {
                l.remove(&key);
            }
        }
        None => {
            if !c.is_zero() {
                l.insert(key, c);
            }
        }
    }
}

fn extremes(l: &Laurent, n: usize) -> (Vec<Rational>, Vec<Rational>) {
    let mut lo: Vec<Option<Rational>> = vec![None; n];
    let mut hi: Vec<Option<Rational>> = vec![None; n];
    for key in l.keys() {
        for (i, e) in key.iter().enumerate() {
            if lo[i].as_ref().is_none_or(|v| e < v) {
                lo[i] = Some(e.clone());
            }
            if hi[i].as_ref().is_none_or(|v| e > v) {
                hi[i] = Some(e.clone());
            }
        }
    }
    let fill = |v: Vec<Option<Rational>>| v.into_iter().map(Option::unwrap_or_default).collect();
    (fill(lo), fill(hi))
}

/// Work limit of one division, in remainder updates.
const MAX_WORK: usize = 20_000;

/// Whether an exact division of `n` by `d` is small enough to attempt: a quotient has
/// at most |N| terms per term of D's leading part, so a large N over a large D is
/// left as a quotient rather than searched.
pub fn worth_trying(n: &Poly, d: &Poly) -> bool {
    d.terms.len() <= 32 && n.terms.len() * d.terms.len() <= MAX_WORK
}

/// N / D if D divides N exactly (as Fourier polynomials), else `None`.
pub fn exact_div(n: &Poly, d: &Poly) -> Option<Poly> {
    if d.is_zero() {
        return None;
    }
    let layout = Layout::new(&[n, d]);
    let dim = layout.len();
    let mut r = layout.to_laurent(n);
    let dl = layout.to_laurent(d);
    let (dlo, dhi) = extremes(&dl, dim);
    let (nlo, nhi) = extremes(&r, dim);
    let qlo: Vec<Rational> = nlo.iter().zip(&dlo).map(|(a, b)| a - b).collect();
    let qhi: Vec<Rational> = nhi.iter().zip(&dhi).map(|(a, b)| a - b).collect();
    let (dkey, dcoef) = dl.iter().next_back()?;
    let mut q = Laurent::new();
    let mut work = 0;
    while let Some((rkey, rcoef)) = r.iter().next_back() {
        let t: Key = rkey.iter().zip(dkey).map(|(a, b)| a - b).collect();
        if t.iter()
            .enumerate()
            .any(|(i, e)| e < &qlo[i] || e > &qhi[i])
        {
            return None;
        }
        let c = rcoef.div(dcoef)?;
        for (k, v) in &dl {
            let key: Key = k.iter().zip(&t).map(|(a, b)| a + b).collect();
            add_to(
                &mut r,
                key,
                Gauss(Rational::ZERO, Rational::ZERO).sub(&c.mul(v)),
            );
        }
        work += dl.len();
        if work > MAX_WORK {
            return None;
        }
        add_to(&mut q, t, c);
    }
    layout.to_poly(&q)
}

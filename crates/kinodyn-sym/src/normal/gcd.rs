//! The greatest common divisor of two Fourier polynomials, so that a quotient N/D is
//! in lowest terms.
//!
//! **The ring.** With zⱼ = e^{iθⱼ}, cos(k·θ) = (z^k + z^{−k})/2 and
//! sin(k·θ) = (z^k − z^{−k})/(2i) (see [`super::laurent`]). Scaling each angle's
//! frequencies by the least common multiple Lⱼ of their denominators (wⱼ = zⱼ^{1/Lⱼ})
//! and multiplying by a power of w (a unit of the Laurent ring) makes N and D ordinary
//! polynomials over ℚ(i) in the polynomial generators x and the wⱼ. That ring is a
//! unique factorisation domain, so the gcd exists and is unique up to a constant.
//!
//! **The algorithm: recursive primitive polynomial remainder sequences** (Brown;
//! Knuth, TAOCP vol. 2, 4.6.1). In the main variable v the gcd is
//! gcd(cont A, cont B) · pp(gcd(pp A, pp B)), the contents (gcds of the coefficients,
//! polynomials in the later variables) computed recursively; the gcd of the primitive
//! parts is the last nonzero member of the sequence R₀ = A, R₁ = B,
//! Rₖ₊₁ = pp(prem(Rₖ₋₁, Rₖ)), each member made primitive and its leading coefficient 1,
//! which keeps the coefficients from growing as a plain pseudo-remainder sequence's
//! do. Over ℚ(i) every step is exact.
//!
//! **Back to a real Fourier polynomial.** N and D are real (invariant under
//! σ: coefficients conjugated, w → 1/w), so σ(g) is a gcd too: σ(g) = c·w^m·g. With
//! m = 2p even, a·w^p·g (a = 1 + c, or i when c = −1) is σ-invariant, a real Fourier
//! polynomial with the same frequencies as the input. When m is odd the real common
//! factor needs half frequencies (1 + cos θ and sin θ share 2 cos(θ/2)); the form never
//! introduces a frequency its input did not have, so such a factor is not cancelled.
//!
//! **Soundness.** Generators are treated as independent (√a, π as an angle, exp a):
//! a divisor found in that free ring is a divisor of the true functions, and the
//! caller divides it out by exact division, so cancelling never changes the value. It
//! may miss a factor that only a relation between generators reveals.
//!
//! **Bounded work.** Only small quotients are tried ([`worth_trying`]), every
//! multiplication and division is charged to a budget of term operations weighted by
//! the size of their coefficients ([`WORK`]), coefficients are bounded
//! ([`MAX_WORDS`]), exponents are bounded, and past any bound the answer is "no
//! common factor found": the quotient keeps the form it had, still exact.

use super::laurent::{self, Gauss};
use super::monomial::{Mono, MonoId};
use super::poly::{Poly, Term};
use super::trig::{Freq, TrigId};
use crate::rational::Rational;
use num_integer::Integer;
use std::collections::BTreeMap;

/// The term operations one gcd may take (a multiplication of |A| by |B| terms costs
/// |A|·|B|, a division as many as the products it subtracts).
pub const WORK: u64 = 60_000;

/// The largest exponent (after scaling frequencies to integers) tried.
const MAX_EXPONENT: i64 = 512;

/// Whether a gcd of `n` and `d` is small enough to attempt.
pub fn worth_trying(n: &Poly, d: &Poly) -> bool {
    d.terms.len() <= 64 && n.terms.len() <= 512 && n.terms.len() * d.terms.len() <= 8_192
}

/// A real non-constant Fourier polynomial dividing both `a` and `b`, their greatest
/// common divisor (see the module docs), or `None` when they have no common factor,
/// when it would need half frequencies, or past the work bound.
pub fn common_factor(a: &Poly, b: &Poly) -> Option<Poly> {
    if a.is_zero() || b.is_zero() || a.as_constant().is_some() || b.as_constant().is_some() {
        return None;
    }
    let layout = Layout::new(&[a, b])?;
    let pa = layout.to_mpoly(a)?;
    let pb = layout.to_mpoly(b)?;
    let mut budget = Budget(WORK);
    if coprime_by_images(&pa, &pb, layout.len(), &mut budget)? {
        return None;
    }
    let g = gcd(&pa, &pb, 0, layout.len(), &mut budget)?;
    if g.is_constant() {
        return None;
    }
    let real = layout.to_real(&g)?;
    if real.as_constant().is_some() {
        return None;
    }
    let lead = real.leading()?.coef.recip()?;
    Some(real.scale(&lead))
}

/// The remaining work of one gcd.
struct Budget(u64);

impl Budget {
    fn spend(&mut self, n: usize) -> Option<()> {
        self.0 = self.0.checked_sub(u64::try_from(n).ok()?)?;
        Some(())
    }

    /// Charges n operations on coefficients of `words` 64-bit words each, and refuses
    /// coefficients past [`MAX_WORDS`]: exact rationals grow along a remainder
    /// sequence, and their gcds, not the count of terms, are then the cost.
    fn spend_on(&mut self, n: usize, words: u64) -> Option<()> {
        if words > MAX_WORDS {
            return None;
        }
        self.spend(n.checked_mul(usize::try_from(words).ok()?)?)
    }
}

/// The largest coefficient, in 64-bit words of numerator and denominator, that a gcd
/// computes with.
pub const MAX_WORDS: u64 = 32;

fn gauss_words(c: &Gauss) -> u64 {
    c.0.words().max(c.1.words())
}

/// Exponents, one per variable; the lexicographic order (variable 0 first) orders terms.
type Exps = Vec<u32>;

/// A polynomial over ℚ(i) in dense exponent vectors, terms in lexicographic order.
#[derive(Clone, PartialEq, Debug, Default)]
struct MPoly(BTreeMap<Exps, Gauss>);

fn add_into(m: &mut BTreeMap<Exps, Gauss>, k: Exps, c: Gauss) {
    match m.get_mut(&k) {
        Some(v) => {
            *v = v.add(&c);
            if v.is_zero() {
                m.remove(&k);
            }
        }
        None => {
            if !c.is_zero() {
                m.insert(k, c);
            }
        }
    }
}

impl MPoly {
    fn one(n: usize) -> MPoly {
        MPoly(BTreeMap::from([(
            vec![0; n],
            Gauss(Rational::ONE, Rational::ZERO),
        )]))
    }

    fn is_zero(&self) -> bool {
        self.0.is_empty()
    }

    fn is_constant(&self) -> bool {
        self.0.len() == 1 && self.0.keys().all(|k| k.iter().all(|&e| e == 0))
    }

    /// The degree in variable v.
    fn deg(&self, v: usize) -> u32 {
        self.0.keys().map(|k| k[v]).max().unwrap_or(0)
    }

    /// The coefficients of the powers of variable v (polynomials without v).
    fn coeffs(&self, v: usize) -> BTreeMap<u32, MPoly> {
        let mut out: BTreeMap<u32, MPoly> = BTreeMap::new();
        for (k, c) in &self.0 {
            let mut k2 = k.clone();
            k2[v] = 0;
            out.entry(k[v]).or_default().0.insert(k2, c.clone());
        }
        out
    }

    /// The leading coefficient in variable v.
    fn lc(&self, v: usize) -> MPoly {
        self.coeffs(v)
            .pop_last()
            .map(|(_, c)| c)
            .unwrap_or_default()
    }

    /// self · x_v^e.
    fn shift(&self, v: usize, e: u32) -> MPoly {
        MPoly(
            self.0
                .iter()
                .map(|(k, c)| {
                    let mut k = k.clone();
                    k[v] += e;
                    (k, c.clone())
                })
                .collect(),
        )
    }

    /// The size of the largest coefficient, in words.
    fn words(&self) -> u64 {
        self.0.values().map(gauss_words).max().unwrap_or(1)
    }

    fn mul(&self, o: &MPoly, budget: &mut Budget) -> Option<MPoly> {
        budget.spend_on(self.0.len() * o.0.len(), self.words() * o.words())?;
        let mut out = BTreeMap::new();
        for (ka, ca) in &self.0 {
            for (kb, cb) in &o.0 {
                let k: Exps = ka.iter().zip(kb).map(|(a, b)| a + b).collect();
                add_into(&mut out, k, ca.mul(cb));
            }
        }
        Some(MPoly(out))
    }

    fn sub(&self, o: &MPoly) -> MPoly {
        let mut out = self.0.clone();
        for (k, c) in &o.0 {
            add_into(
                &mut out,
                k.clone(),
                Gauss(Rational::ZERO, Rational::ZERO).sub(c),
            );
        }
        MPoly(out)
    }

    /// self / c for a constant c ≠ 0.
    fn div_const(&self, c: &Gauss) -> Option<MPoly> {
        let mut out = BTreeMap::new();
        for (k, v) in &self.0 {
            out.insert(k.clone(), v.div(c)?);
        }
        Some(MPoly(out))
    }

    /// self scaled so that its leading term (lexicographically last) has coefficient 1.
    fn monic(&self) -> Option<MPoly> {
        match self.0.last_key_value() {
            Some((_, c)) => self.div_const(c),
            None => Some(MPoly::default()),
        }
    }

    /// self / d when d divides self exactly, else `None`: the division algorithm in
    /// the lexicographic order leaves remainder 0 exactly when d divides.
    fn div_exact(&self, d: &MPoly, budget: &mut Budget) -> Option<MPoly> {
        let (dk, dc) = d.0.last_key_value()?;
        let mut r = self.0.clone();
        let mut q = BTreeMap::new();
        while let Some((rk, rc)) = r.last_key_value() {
            if rk.iter().zip(dk).any(|(a, b)| a < b) {
                return None;
            }
            let t: Exps = rk.iter().zip(dk).map(|(a, b)| a - b).collect();
            let c = rc.div(dc)?;
            budget.spend_on(d.0.len(), gauss_words(&c) * d.words())?;
            for (k, v) in &d.0 {
                let key: Exps = k.iter().zip(&t).map(|(a, b)| a + b).collect();
                add_into(
                    &mut r,
                    key,
                    Gauss(Rational::ZERO, Rational::ZERO).sub(&c.mul(v)),
                );
            }
            q.insert(t, c);
        }
        Some(MPoly(q))
    }
}

/// The points the other variables take in [`coprime_by_images`].
const POINTS: [i64; 7] = [3, -2, 5, 7, -3, 11, 2];

/// Whether gcd(a, b) is shown constant by univariate images: for each variable v,
/// with the others at fixed integers, a and b become polynomials in v; when their
/// leading coefficients in v survive and their gcd is constant, the gcd of a and b has
/// degree 0 in v (its image divides both images and keeps its degree). `Some(false)`
/// is inconclusive; `None` is past the work bound. A quick exit for the common case,
/// coprime N and D, before the recursive sequences.
fn coprime_by_images(a: &MPoly, b: &MPoly, n: usize, budget: &mut Budget) -> Option<bool> {
    let point: Vec<Rational> = (0..n)
        .map(|j| Rational::int(POINTS[j % POINTS.len()]))
        .collect();
    for v in 0..n {
        let (da, db) = (a.deg(v), b.deg(v));
        if da == 0 || db == 0 {
            continue;
        }
        let ia = image(a, v, &point, budget)?;
        let ib = image(b, v, &point, budget)?;
        if ia.len() != da as usize + 1 || ib.len() != db as usize + 1 {
            return Some(false);
        }
        if univariate_gcd_degree(ia, ib, budget)? > 0 {
            return Some(false);
        }
    }
    Some(true)
}

/// p with every variable but v at `point`: dense coefficients by power of v, the
/// leading zeros trimmed.
fn image(p: &MPoly, v: usize, point: &[Rational], budget: &mut Budget) -> Option<Vec<Gauss>> {
    let zero = || Gauss(Rational::ZERO, Rational::ZERO);
    let mut out = vec![zero(); p.deg(v) as usize + 1];
    budget.spend(p.0.len())?;
    for (k, c) in &p.0 {
        let mut x = Rational::ONE;
        for (j, &e) in k.iter().enumerate() {
            if j != v && e > 0 {
                x = &x * &point[j].powi(i64::from(e))?;
            }
        }
        budget.spend_on(1, x.words())?;
        let i = k[v] as usize;
        out[i] = out[i].add(&Gauss(&c.0 * &x, &c.1 * &x));
    }
    while out.last().is_some_and(Gauss::is_zero) {
        out.pop();
    }
    Some(out)
}

/// The degree of the gcd of two univariate polynomials over ℚ(i) (dense, nonzero), by
/// Euclid's algorithm.
fn univariate_gcd_degree(
    mut a: Vec<Gauss>,
    mut b: Vec<Gauss>,
    budget: &mut Budget,
) -> Option<usize> {
    if a.len() < b.len() {
        std::mem::swap(&mut a, &mut b);
    }
    while !b.is_empty() {
        // a mod b.
        let lead = b.last()?.clone();
        while a.len() >= b.len() {
            let c = a.last()?.div(&lead)?;
            let shift = a.len() - b.len();
            budget.spend_on(b.len(), gauss_words(&c) * gauss_words(&lead))?;
            for (i, x) in b.iter().enumerate() {
                a[i + shift] = a[i + shift].sub(&c.mul(x));
            }
            a.pop();
            while a.last().is_some_and(Gauss::is_zero) {
                a.pop();
            }
        }
        std::mem::swap(&mut a, &mut b);
    }
    Some(a.len().saturating_sub(1))
}

/// The pseudo-remainder of a by b in variable v: a multiplied by powers of b's leading
/// coefficient, reduced below b's degree.
fn prem(a: &MPoly, b: &MPoly, v: usize, budget: &mut Budget) -> Option<MPoly> {
    let db = b.deg(v);
    let lb = b.lc(v);
    let mut r = a.clone();
    while !r.is_zero() && r.deg(v) >= db {
        let dr = r.deg(v);
        let lr = r.lc(v);
        r = lb
            .mul(&r, budget)?
            .sub(&lr.mul(b, budget)?.shift(v, dr - db));
    }
    Some(r)
}

/// The content of p in variable v: the gcd of its coefficients.
fn content(p: &MPoly, v: usize, n: usize, budget: &mut Budget) -> Option<MPoly> {
    let mut g: Option<MPoly> = None;
    for c in p.coeffs(v).into_values() {
        let next = match &g {
            None => c.monic()?,
            Some(g) => gcd(g, &c, v + 1, n, budget)?,
        };
        if next.is_constant() {
            return Some(MPoly::one(n));
        }
        g = Some(next);
    }
    Some(g.unwrap_or_default())
}

/// The primitive part of p in variable v, leading coefficient 1.
fn primitive(p: &MPoly, v: usize, n: usize, budget: &mut Budget) -> Option<MPoly> {
    let c = content(p, v, n, budget)?;
    p.div_exact(&c, budget)?.monic()
}

/// gcd(a, b) for polynomials in the variables v.., leading coefficient 1.
fn gcd(a: &MPoly, b: &MPoly, v: usize, n: usize, budget: &mut Budget) -> Option<MPoly> {
    if a.is_zero() {
        return b.monic();
    }
    if b.is_zero() {
        return a.monic();
    }
    if v == n || a.is_constant() || b.is_constant() {
        return Some(MPoly::one(n));
    }
    let (da, db) = (a.deg(v), b.deg(v));
    if da == 0 && db == 0 {
        return gcd(a, b, v + 1, n, budget);
    }
    if da == 0 {
        let cb = content(b, v, n, budget)?;
        return gcd(a, &cb, v + 1, n, budget);
    }
    if db == 0 {
        let ca = content(a, v, n, budget)?;
        return gcd(&ca, b, v + 1, n, budget);
    }
    let ca = content(a, v, n, budget)?;
    let cb = content(b, v, n, budget)?;
    let c = gcd(&ca, &cb, v + 1, n, budget)?;
    let mut p = a.div_exact(&ca, budget)?;
    let mut q = b.div_exact(&cb, budget)?;
    if p.deg(v) < q.deg(v) {
        std::mem::swap(&mut p, &mut q);
    }
    let g = loop {
        let r = prem(&p, &q, v, budget)?;
        if r.is_zero() {
            break q;
        }
        if r.deg(v) == 0 {
            break MPoly::one(n);
        }
        p = q;
        q = primitive(&r, v, n, budget)?;
    };
    let g = primitive(&g, v, n, budget)?;
    g.mul(&c, budget)?.monic()
}

/// The variables: the polynomial generators, then the angle generators with the
/// scale Lⱼ of their frequencies.
struct Layout {
    poly_ids: Vec<u32>,
    angle_ids: Vec<u32>,
    scale: Vec<i64>,
}

impl Layout {
    fn new(ps: &[&Poly]) -> Option<Layout> {
        let mut poly_ids: Vec<u32> = Vec::new();
        let mut angles: BTreeMap<u32, i64> = BTreeMap::new();
        for p in ps {
            for t in &p.terms {
                poly_ids.extend(t.mono.factors().iter().map(|&(g, _)| g));
                for (g, k) in t.trig.freq() {
                    let (_, den) = k.to_small()?;
                    let l = angles.entry(*g).or_insert(1);
                    *l = l.lcm(&den);
                    if *l > MAX_EXPONENT {
                        return None;
                    }
                }
            }
        }
        poly_ids.sort_unstable();
        poly_ids.dedup();
        Some(Layout {
            poly_ids,
            angle_ids: angles.keys().copied().collect(),
            scale: angles.values().copied().collect(),
        })
    }

    fn len(&self) -> usize {
        self.poly_ids.len() + self.angle_ids.len()
    }

    /// p as a polynomial over ℚ(i), times the power of w that makes its exponents
    /// nonnegative with minimum 0 (a unit of the Laurent ring).
    fn to_mpoly(&self, p: &Poly) -> Option<MPoly> {
        let np = self.poly_ids.len();
        let mut laurent: Vec<(Vec<i64>, Gauss)> = Vec::with_capacity(2 * p.terms.len());
        for t in &p.terms {
            let mut key = vec![0i64; self.len()];
            for &(g, e) in t.mono.factors() {
                let i = self.poly_ids.binary_search(&g).ok()?;
                key[i] = i64::from(e);
            }
            if t.trig.is_one() {
                laurent.push((key, Gauss(t.coef.clone(), Rational::ZERO)));
                continue;
            }
            let mut minus = key.clone();
            for (g, k) in t.trig.freq() {
                let j = self.angle_ids.binary_search(g).ok()?;
                let e = (k * &Rational::int(self.scale[j])).to_i64()?;
                if e.abs() > MAX_EXPONENT {
                    return None;
                }
                key[np + j] = e;
                minus[np + j] = -e;
            }
            let half = &t.coef * &Rational::new(1, 2);
            let (cp, cm) = if t.trig.is_sin() {
                (Gauss(Rational::ZERO, -&half), Gauss(Rational::ZERO, half))
            } else {
                (
                    Gauss(half.clone(), Rational::ZERO),
                    Gauss(half, Rational::ZERO),
                )
            };
            laurent.push((key, cp));
            laurent.push((minus, cm));
        }
        let mut lo = vec![0i64; self.len()];
        for (k, _) in &laurent {
            for (l, e) in lo.iter_mut().zip(k) {
                *l = (*l).min(*e);
            }
        }
        let mut out = BTreeMap::new();
        for (k, c) in laurent {
            let k: Option<Exps> = k
                .iter()
                .zip(&lo)
                .map(|(e, l)| u32::try_from(e - l).ok())
                .collect();
            add_into(&mut out, k?, c);
        }
        Some(MPoly(out))
    }

    /// A real Fourier polynomial equal to g up to a unit c·w^p, or `None` when that
    /// needs half frequencies (see the module docs).
    fn to_real(&self, g: &MPoly) -> Option<Poly> {
        let np = self.poly_ids.len();
        // Centre the angle exponents: w^s·g with exponents in [−h, h].
        let mut centred: BTreeMap<Vec<i64>, Gauss> = BTreeMap::new();
        let mut shift = vec![0i64; self.len()];
        for j in np..self.len() {
            let lo = g.0.keys().map(|k| i64::from(k[j])).min()?;
            let hi = g.0.keys().map(|k| i64::from(k[j])).max()?;
            if (lo + hi) % 2 != 0 {
                return None;
            }
            shift[j] = -(lo + hi) / 2;
        }
        for (k, c) in &g.0 {
            let k: Vec<i64> = k
                .iter()
                .zip(&shift)
                .map(|(&e, s)| i64::from(e) + s)
                .collect();
            centred.insert(k, c.clone());
        }
        let reflect = |k: &[i64]| -> Vec<i64> {
            k.iter()
                .enumerate()
                .map(|(i, &e)| if i < np { e } else { -e })
                .collect()
        };
        // σ(g') = c·g': c from the leading term and its reflection.
        let (lk, lc) = centred.last_key_value()?;
        let partner = centred.get(&reflect(lk))?;
        let c = lc.conj().div(partner)?;
        let a = if c == Gauss(Rational::int(-1), Rational::ZERO) {
            Gauss(Rational::ZERO, Rational::ONE)
        } else {
            Gauss(&Rational::ONE + &c.0, c.1.clone())
        };
        let mut terms = Vec::with_capacity(centred.len());
        for (k, v) in &centred {
            let v = v.mul(&a);
            let mut mono = Mono::new();
            for (i, &e) in k[..np].iter().enumerate() {
                if e > 0 {
                    mono.push((self.poly_ids[i], u32::try_from(e).ok()?));
                }
            }
            let mono = MonoId::new(&mono);
            let freq: Freq = k[np..]
                .iter()
                .enumerate()
                .filter(|(_, e)| **e != 0)
                .map(|(j, &e)| (self.angle_ids[j], Rational::new(e, self.scale[j])))
                .collect();
            let conj = centred.get(&reflect(k))?.mul(&a).conj();
            if conj != v {
                return None;
            }
            if freq.is_empty() {
                terms.push(Term {
                    coef: v.0,
                    mono,
                    trig: TrigId::ONE,
                });
                continue;
            }
            if freq[0].1.is_negative() {
                continue;
            }
            let two = Rational::int(2);
            for (sin, coef) in [(false, &two * &v.0), (true, -&(&two * &v.1))] {
                if coef.is_zero() {
                    continue;
                }
                if let Some((sign, trig)) = TrigId::canonical(sin, freq.clone()) {
                    terms.push(Term {
                        coef: &coef * &Rational::int(i64::from(sign)),
                        mono,
                        trig,
                    });
                }
            }
        }
        let p = Poly::from_terms(terms);
        (!p.is_zero()).then_some(p)
    }
}

/// N/g and D/g for g = the gcd of N and D, when there is a common factor to cancel.
pub fn cancel(num: &Poly, den: &Poly) -> Option<(Poly, Poly)> {
    if !worth_trying(num, den) {
        return None;
    }
    let g = common_factor(num, den)?;
    Some((laurent::exact_div(num, &g)?, laurent::exact_div(den, &g)?))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::normal::convert::from_expr;
    use crate::parse;

    fn poly(s: &str) -> Poly {
        from_expr(&parse(s).unwrap()).num
    }

    #[test]
    fn finds_the_common_factor_of_polynomials_and_of_fourier_polynomials() {
        let g = common_factor(&poly("x^4 + 2*x^2*y^2 + y^4"), &poly("x^2 + y^2")).unwrap();
        assert_eq!(g, poly("x^2 + y^2"));
        // sin²θ = 1 − cos²θ: (cos θ − 1)(cos θ + 1), the gcd with 1 + cos θ.
        let g = common_factor(&poly("sin(t)^2"), &poly("a + a*cos(t)")).unwrap();
        assert_eq!(g, poly("1 + cos(t)"));
        // No common factor.
        assert_eq!(common_factor(&poly("x + 1"), &poly("x - 1")), None);
        // 1 + cos θ and sin θ share only 2 cos(θ/2): not cancelled.
        assert_eq!(common_factor(&poly("1 + cos(t)"), &poly("sin(t)")), None);
    }
}

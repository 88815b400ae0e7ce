//! The product A·B of two Fourier polynomials on packed exponents and integer
//! coefficients: the inner loop of the normal form, |A|·|B| term products.
//!
//! Two devices keep a term product to an integer addition and an integer
//! multiplication, with no interning and no gcd in the loop:
//!
//! - **Packed monomials.** Over the generators x₁ … xₙ of A and B, generator i gets bᵢ
//!   bits, enough for degᵢA + degᵢB (its highest exponent in A plus that in B), and a
//!   monomial x^e is the integer Σ eᵢ·2^(b₁+…+bᵢ₋₁). Then x^a · x^b is the sum of the
//!   two integers (no field overflows into the next), and only the distinct monomials
//!   of the result are interned. This needs Σ bᵢ ≤ 96 bits, so that the packed
//!   monomial and the 32-bit trigonometric id make one 128-bit sort key; wider
//!   products return `None` and are taken through the interned monomials.
//! - **Integer coefficients.** With d_A the least common multiple of A's
//!   denominators, A = A′/d_A where A′ has integer coefficients, and likewise B. The
//!   product-to-sum rules give each product a factor h/2, h ∈ {−2, …, 2}
//!   ([`trig::with_products`]); so A·B = Σ a′·b′·h / (2·d_A·d_B), a sum of integers
//!   divided once per term of the result. (1/2 + x)^8 squared sums its 81 products of
//!   integers, then divides 17 sums by 2^16, where products of fractions would take a
//!   gcd each. The sums are taken in `i128` when no partial sum can reach 2^127, in
//!   256 bits when no single product can (bounds from the largest |a′| and |b′|,
//!   see [`packed_product`]), and in exact integers otherwise; none allocates in the
//!   first two cases.
//!
//! Products are collected in blocks of [`CHUNK`] entries, sorted and merged, and
//! each block is added into the result, so that the scratch stays some 50 MB whatever
//! |A|·|B| is. `(pi + (l + theta + x + 0.5)^8 + x + 0.5)^6`, 15 million term products
//! on coefficients of some 120 bits, takes 2 s where products of fractions took 10 s.

use super::monomial::{Mono, MonoId};
use super::term::Term;
use super::trig::{self, TrigId};
use crate::limits;
use crate::rational::Rational;
use num_bigint::BigInt;
use num_integer::Integer;
use num_traits::{One, ToPrimitive};

/// Entries of the scratch of one block: (packed monomial · 2³² + trigonometric id,
/// integer coefficient), 48 bytes each.
const CHUNK: usize = 1 << 20;

/// The widest packed monomial, in bits (a 128-bit key less the 32-bit trigonometric id).
const PACKED_BITS: u32 = 96;

/// The generators of a product and their bit fields.
struct Packing {
    /// Generator ids, ascending.
    gens: Vec<u32>,
    /// The lowest bit of each generator's field.
    shift: Vec<u32>,
    /// Each field's mask (2^bᵢ − 1), unshifted.
    mask: Vec<u128>,
}

impl Packing {
    /// The fields for the product of `a` and `b`, or `None` when they need more than
    /// [`PACKED_BITS`] bits.
    fn of(a: &[Term], b: &[Term]) -> Option<Packing> {
        let mut highest: Vec<(u32, u64)> = Vec::new();
        for p in [a, b] {
            let mut own: Vec<(u32, u64)> = Vec::new();
            for t in p {
                for &(g, e) in t.mono.factors() {
                    match own.iter_mut().find(|(h, _)| *h == g) {
                        Some((_, m)) => *m = (*m).max(u64::from(e)),
                        None => own.push((g, u64::from(e))),
                    }
                }
            }
            for (g, e) in own {
                match highest.iter_mut().find(|(h, _)| *h == g) {
                    Some((_, m)) => *m += e,
                    None => highest.push((g, e)),
                }
            }
        }
        highest.sort_unstable();
        let mut packing = Packing {
            gens: Vec::with_capacity(highest.len()),
            shift: Vec::with_capacity(highest.len()),
            mask: Vec::with_capacity(highest.len()),
        };
        let mut used = 0u32;
        for (g, e) in highest {
            let bits = u64::BITS - e.leading_zeros();
            if used + bits > PACKED_BITS {
                return None;
            }
            packing.gens.push(g);
            packing.shift.push(used);
            packing.mask.push((1u128 << bits) - 1);
            used += bits;
        }
        Some(packing)
    }

    /// The packed monomial `m` (whose generators are all in the packing).
    fn pack(&self, m: MonoId) -> u128 {
        m.factors().iter().fold(0, |acc, &(g, e)| {
            let i = self.gens.binary_search(&g).unwrap_or(0);
            acc | (u128::from(e) << self.shift[i])
        })
    }

    /// The monomial of a packed exponent vector.
    fn unpack(&self, packed: u128) -> MonoId {
        let mut factors = Mono::new();
        for (i, &g) in self.gens.iter().enumerate() {
            let e = (packed >> self.shift[i]) & self.mask[i];
            if e > 0 {
                factors.push((g, e as u32));
            }
        }
        MonoId::new(&factors)
    }
}

/// The least common multiple of the denominators of `p`'s coefficients.
fn common_denominator(p: &[Term]) -> BigInt {
    let mut d = BigInt::one();
    for t in p {
        if !t.coef.is_integer() {
            d = d.lcm(&t.coef.denom_big());
        }
    }
    d
}

/// The packed monomial and integer coefficient d·c of each term of `p`.
fn scaled(p: &[Term], packing: &Packing, d: &BigInt) -> Vec<(u128, Rational)> {
    let d = Rational::from(d.clone());
    p.iter()
        .map(|t| (packing.pack(t.mono), &t.coef * &d))
        .collect()
}

/// The integers of a sum of products a′·b′·h: machine integers when no sum can
/// overflow, 256-bit sums of 128-bit products when no product can, exact integers
/// otherwise.
trait Integers: Sized {
    /// The type of a factor a′ or b′.
    type Factor;
    /// a′ · b′ · h, |h| ≤ 2.
    fn product(a: &Self::Factor, b: &Self::Factor, h: i8) -> Self;
    /// self + other.
    fn plus(&mut self, other: &Self);
    /// Is this 0?
    fn is_zero(&self) -> bool;
    /// As an exact rational.
    fn exact(self) -> Rational;
}

impl Integers for i128 {
    type Factor = i128;
    fn product(a: &i128, b: &i128, h: i8) -> i128 {
        a * b * i128::from(h)
    }
    fn plus(&mut self, other: &i128) {
        *self += other;
    }
    fn is_zero(&self) -> bool {
        *self == 0
    }
    fn exact(self) -> Rational {
        Rational::from_i128(self, 1)
    }
}

/// A 256-bit integer hi · 2¹²⁸ + lo, two's complement, for sums of 128-bit products.
struct Wide {
    hi: i128,
    lo: u128,
}

impl Integers for Wide {
    type Factor = i128;
    fn product(a: &i128, b: &i128, h: i8) -> Wide {
        let p = a * b * i128::from(h);
        Wide {
            hi: if p < 0 { -1 } else { 0 },
            lo: p as u128,
        }
    }
    fn plus(&mut self, other: &Wide) {
        let (lo, carry) = self.lo.overflowing_add(other.lo);
        self.lo = lo;
        self.hi = self
            .hi
            .wrapping_add(other.hi)
            .wrapping_add(i128::from(carry));
    }
    fn is_zero(&self) -> bool {
        self.hi == 0 && self.lo == 0
    }
    fn exact(self) -> Rational {
        let low = self.lo as i128;
        if (self.hi == 0 && low >= 0) || (self.hi == -1 && low < 0) {
            return Rational::from_i128(low, 1);
        }
        Rational::from((BigInt::from(self.hi) << 128) + BigInt::from(self.lo))
    }
}

impl Integers for Rational {
    type Factor = Rational;
    fn product(a: &Rational, b: &Rational, h: i8) -> Rational {
        let p = a * b;
        if h == 1 {
            p
        } else {
            &p * &Rational::int(i64::from(h))
        }
    }
    fn plus(&mut self, other: &Rational) {
        *self += other;
    }
    fn is_zero(&self) -> bool {
        Rational::is_zero(self)
    }
    fn exact(self) -> Rational {
        self
    }
}

/// The factors as machine integers and the bits of the largest, |a′| < 2^α.
fn machine(x: &[(u128, Rational)]) -> Option<(Vec<(u128, i128)>, u32)> {
    let mut bits = 0;
    let mut out = Vec::with_capacity(x.len());
    for (m, c) in x {
        let n = match c.to_i64() {
            Some(n) => i128::from(n),
            None => c.numer_big().to_i128()?,
        };
        bits = bits.max(u128::BITS - n.unsigned_abs().leading_zeros());
        out.push((*m, n));
    }
    Some((out, bits))
}

/// a · b (see the module docs), or `None` when the monomials do not fit in
/// [`PACKED_BITS`] bits; `Some(None)` when the result breaks the limit on terms (the
/// limit recorded). The caller has checked the limits on products and degree.
pub(super) fn packed_product(a: &[Term], b: &[Term]) -> Option<Option<Vec<Term>>> {
    let packing = Packing::of(a, b)?;
    let (da, db) = (common_denominator(a), common_denominator(b));
    let (xa, xb) = (scaled(a, &packing, &da), scaled(b, &packing, &db));
    let trigonometric = a.iter().chain(b).any(|t| !t.trig.is_one());
    // A·B = Σ a′b′h / divisor, h = 2 throughout (and left out) without trigonometry.
    let mut divisor = da * db;
    if trigonometric {
        divisor *= 2;
    }
    let inverse = Rational::from(divisor).recip().expect("a nonzero divisor");
    // Each coefficient of the result is a sum of at most 8·min(|A|, |B|) products
    // a′·b′·h (for a term of A and a term of the result, B's monomial is fixed, and
    // of its trigonometric parts at most 8 give the result's: ±(t ∓ t_a), sine or
    // cosine). With |a′| < 2^α, |b′| < 2^β and |h| ≤ 2, a product is below
    // 2^(α+β+1) and every partial sum below 2^(α+β+1+log₂(8·min)).
    let count = 8 * a.len().min(b.len()) as u128;
    let log = u128::BITS - count.leading_zeros();
    let product = match (machine(&xa), machine(&xb)) {
        (Some((ia, alpha)), Some((ib, beta))) if alpha + beta + 1 + log < 127 => {
            sum_of_products::<i128>(a, b, &ia, &ib, trigonometric, &packing, &inverse)
        }
        (Some((ia, alpha)), Some((ib, beta))) if alpha + beta + 1 < 127 => {
            sum_of_products::<Wide>(a, b, &ia, &ib, trigonometric, &packing, &inverse)
        }
        _ => sum_of_products::<Rational>(a, b, &xa, &xb, trigonometric, &packing, &inverse),
    };
    Some(product)
}

/// Σ a′·b′·h · `inverse` over the terms of `a` and `b`, whose packed monomials and
/// integer coefficients are `xa` and `xb`; `None` past the limit on terms.
fn sum_of_products<I: Integers>(
    a: &[Term],
    b: &[Term],
    xa: &[(u128, I::Factor)],
    xb: &[(u128, I::Factor)],
    trigonometric: bool,
    packing: &Packing,
    inverse: &Rational,
) -> Option<Vec<Term>> {
    let mut result: Vec<Term> = Vec::new();
    let mut acc: Vec<(u128, I)> =
        Vec::with_capacity((2 * a.len() * b.len()).min(CHUNK + 2 * b.len()));
    let mut rows = a.iter().zip(xa).peekable();
    while rows.peek().is_some() {
        acc.clear();
        trig::with_products(|product| {
            while let Some((ta, (pa, ca))) = rows.next_if(|_| acc.len() < CHUNK) {
                for (tb, (pb, cb)) in b.iter().zip(xb) {
                    let mono = (pa + pb) << 32;
                    if !trigonometric {
                        acc.push((mono, I::product(ca, cb, 1)));
                        continue;
                    }
                    for (h, t) in product(ta.trig, tb.trig) {
                        acc.push((mono | u128::from(t.index()), I::product(ca, cb, h)));
                    }
                }
            }
        });
        let block = collect(&mut acc, packing, inverse);
        result = if result.is_empty() {
            block
        } else {
            merge(&result, &block)
        };
        limits::check_terms(result.len()).ok()?;
    }
    Some(result)
}

/// The sum of (key, integer coefficient) pairs times `inverse`, in canonical order;
/// drains `acc`.
fn collect<I: Integers>(
    acc: &mut Vec<(u128, I)>,
    packing: &Packing,
    inverse: &Rational,
) -> Vec<Term> {
    acc.sort_unstable_by_key(|e| e.0);
    let mut terms: Vec<Term> = Vec::new();
    let mut last: Option<(u128, MonoId)> = None;
    let mut it = acc.drain(..).peekable();
    while let Some((k, mut c)) = it.next() {
        while let Some((_, d)) = it.next_if(|e| e.0 == k) {
            c.plus(&d);
        }
        if c.is_zero() {
            continue;
        }
        let packed = k >> 32;
        let mono = match last {
            Some((p, m)) if p == packed => m,
            _ => {
                let m = packing.unpack(packed);
                last = Some((packed, m));
                m
            }
        };
        let c = c.exact();
        terms.push(Term {
            coef: if inverse.is_one() { c } else { &c * inverse },
            mono,
            trig: TrigId::from_index(k as u32),
        });
    }
    terms.sort_unstable_by_key(Term::key);
    terms
}

/// The sum of two term lists sorted by [`Term::key`], sorted, zeros dropped.
fn merge(a: &[Term], b: &[Term]) -> Vec<Term> {
    let mut out = Vec::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() && j < b.len() {
        match a[i].key().cmp(&b[j].key()) {
            std::cmp::Ordering::Less => {
                out.push(a[i].clone());
                i += 1;
            }
            std::cmp::Ordering::Greater => {
                out.push(b[j].clone());
                j += 1;
            }
            std::cmp::Ordering::Equal => {
                let c = &a[i].coef + &b[j].coef;
                if !c.is_zero() {
                    out.push(Term { coef: c, ..a[i] });
                }
                i += 1;
                j += 1;
            }
        }
    }
    out.extend_from_slice(&a[i..]);
    out.extend_from_slice(&b[j..]);
    out
}

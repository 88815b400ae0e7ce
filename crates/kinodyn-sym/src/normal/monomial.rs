//! Monomials x₁^e₁ ⋯ xₙ^eₙ over the generators, interned as [`MonoId`]s.
//!
//! A monomial is the sorted list of its factors (generator id, exponent ≥ 1). The
//! product x^a · x^b = x^(a+b) adds exponents; it is cached per thread by the pair of
//! ids, so the inner loop of a polynomial product is one hash lookup.

use super::intern::{Interner, Mirror};
use rustc_hash::{FxBuildHasher, FxHashMap};
use smallvec::SmallVec;
use std::cell::RefCell;

/// A monomial's factors: (generator id, exponent ≥ 1), sorted by id.
pub type Mono = SmallVec<[(u32, u32); 4]>;

/// An interned monomial; `MonoId::ONE` is the empty product 1.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug, Default)]
pub struct MonoId(u32);

static TABLE: Interner<(u32, u32)> = Interner::new();

/// Cache entries kept per thread before the product cache is reset.
const CACHE_LIMIT: usize = 1 << 20;

thread_local! {
    static MIRROR: Mirror<(u32, u32)> = const { RefCell::new(Vec::new()) };
    static PRODUCTS: RefCell<FxHashMap<u64, MonoId>> =
        const { RefCell::new(FxHashMap::with_hasher(FxBuildHasher)) };
}

impl MonoId {
    /// The monomial 1.
    pub const ONE: MonoId = MonoId(0);

    /// The id of the monomial with these factors (sorted by generator, exponents ≥ 1).
    pub fn new(factors: &[(u32, u32)]) -> MonoId {
        debug_assert!(factors.windows(2).all(|w| w[0].0 < w[1].0));
        debug_assert!(factors.iter().all(|&(_, e)| e > 0));
        MonoId(TABLE.intern(factors))
    }

    /// The single generator g¹.
    pub fn generator(g: u32) -> MonoId {
        MonoId::new(&[(g, 1)])
    }

    /// The factors (generator id, exponent), sorted by id.
    pub fn factors(self) -> &'static [(u32, u32)] {
        TABLE.get(self.0, &MIRROR)
    }

    /// Is this 1?
    pub fn is_one(self) -> bool {
        self.0 == 0
    }

    /// The raw id (an index into the process-local table).
    pub fn index(self) -> u32 {
        self.0
    }

    /// The monomial with raw id `i` (as returned by [`MonoId::index`]).
    pub(super) fn from_index(i: u32) -> MonoId {
        MonoId(i)
    }

    /// The exponent of generator `g`.
    pub fn degree(self, g: u32) -> u32 {
        self.factors()
            .iter()
            .find(|&&(h, _)| h == g)
            .map_or(0, |&(_, e)| e)
    }

    /// The total degree Σ eᵢ (saturating).
    pub fn total_degree(self) -> u32 {
        self.factors()
            .iter()
            .fold(0u32, |d, &(_, e)| d.saturating_add(e))
    }

    /// The exponent-wise minimum gcd(x^a, x^b) = x^min(a,b).
    pub fn gcd(self, other: MonoId) -> MonoId {
        if self.is_one() || other.is_one() || self == other {
            return if self == other { self } else { MonoId::ONE };
        }
        let (a, b) = (self.factors(), other.factors());
        let mut out = Mono::new();
        let (mut i, mut j) = (0, 0);
        while i < a.len() && j < b.len() {
            if a[i].0 < b[j].0 {
                i += 1;
            } else if b[j].0 < a[i].0 {
                j += 1;
            } else {
                out.push((a[i].0, a[i].1.min(b[j].1)));
                i += 1;
                j += 1;
            }
        }
        MonoId::new(&out)
    }
}

impl std::ops::Mul for MonoId {
    type Output = MonoId;

    /// x^a · x^b, cached.
    fn mul(self, other: MonoId) -> MonoId {
        if self.is_one() {
            return other;
        }
        if other.is_one() {
            return self;
        }
        let (lo, hi) = if self.0 <= other.0 {
            (self.0, other.0)
        } else {
            (other.0, self.0)
        };
        let key = (u64::from(lo) << 32) | u64::from(hi);
        if let Some(m) = PRODUCTS.with(|p| p.borrow().get(&key).copied()) {
            return m;
        }
        let m = MonoId::new(&merge(self.factors(), other.factors()));
        PRODUCTS.with(|p| {
            let mut p = p.borrow_mut();
            if p.len() >= CACHE_LIMIT {
                p.clear();
            }
            p.insert(key, m);
        });
        m
    }
}

impl std::ops::Div for MonoId {
    type Output = MonoId;

    /// x^a / x^b for b dividing a.
    fn div(self, other: MonoId) -> MonoId {
        if other.is_one() {
            return self;
        }
        let b = other.factors();
        let mut out = Mono::new();
        let mut j = 0;
        for &(g, e) in self.factors() {
            let mut e = e;
            if j < b.len() && b[j].0 == g {
                e -= b[j].1;
                j += 1;
            }
            if e > 0 {
                out.push((g, e));
            }
        }
        MonoId::new(&out)
    }
}

/// The factors of x^a · x^b: a sorted merge adding the exponents of shared generators.
fn merge(a: &[(u32, u32)], b: &[(u32, u32)]) -> Mono {
    let mut out = Mono::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    while i < a.len() || j < b.len() {
        if j == b.len() || (i < a.len() && a[i].0 < b[j].0) {
            out.push(a[i]);
            i += 1;
        } else if i == a.len() || b[j].0 < a[i].0 {
            out.push(b[j]);
            j += 1;
        } else {
            // Saturating: exponents that large are refused before (Limits::max_degree).
            out.push((a[i].0, a[i].1.saturating_add(b[j].1)));
            i += 1;
            j += 1;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn products_gcd_and_quotients_agree_with_exponent_arithmetic() {
        let a = MonoId::new(&[(1, 2), (3, 1)]);
        let b = MonoId::new(&[(1, 1), (2, 4)]);
        let ab = a * b;
        assert_eq!(ab.factors(), &[(1, 3), (2, 4), (3, 1)]);
        assert_eq!(b * a, ab);
        assert_eq!(ab / b, a);
        assert_eq!(a.gcd(b).factors(), &[(1, 1)]);
        assert_eq!(ab.degree(2), 4);
        assert_eq!(MonoId::new(&[]), MonoId::ONE);
    }
}

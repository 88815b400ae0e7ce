//! Trigonometric monomials cos(k·θ) and sin(k·θ) with rational frequency vectors, and
//! their product-to-sum rules.
//!
//! A frequency vector k is sparse, sorted by generator id, with no zero entries, and
//! canonical: its first entry is positive (cos(−a) = cos a, sin(−a) = −sin a). The empty
//! vector with `sin = false` is the constant 1. Frequency vectors are interned, so a
//! trigonometric monomial is a [`TrigId`] (freq id · 2 + sin) and the product of two is
//! cached per thread by the pair of ids.

use super::intern::{Interner, Mirror};
use crate::rational::Rational;
use rustc_hash::{FxBuildHasher, FxHashMap};
use smallvec::SmallVec;
use std::cell::RefCell;

/// A sparse frequency vector: (generator id, rational frequency), sorted by id.
pub type Freq = SmallVec<[(u32, Rational); 3]>;

/// cos(k·θ) (`sin == false`) or sin(k·θ) (`sin == true`), as its parts.
#[derive(Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Debug, Default)]
pub struct Trig {
    /// Which of the two.
    pub sin: bool,
    /// The frequency vector k.
    pub freq: Freq,
}

/// An interned trigonometric monomial; `TrigId::ONE` is cos 0 = 1.
#[derive(Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Debug, Default)]
pub struct TrigId(u32);

static TABLE: Interner<(u32, Rational)> = Interner::new();

/// Cache entries kept per thread before the product cache is reset.
const CACHE_LIMIT: usize = 1 << 20;

/// The product of two trigonometric monomials: at most two (h, t), meaning Σ (h/2)·t.
pub type Product = SmallVec<[(i8, TrigId); 2]>;

thread_local! {
    static MIRROR: Mirror<(u32, Rational)> = const { RefCell::new(Vec::new()) };
    static PRODUCTS: RefCell<FxHashMap<u64, Product>> =
        const { RefCell::new(FxHashMap::with_hasher(FxBuildHasher)) };
}

/// Whether a frequency vector over π alone (a constant angle) has been interned in
/// this process: a fast pre-check for evaluating constant angles.
static CONSTANT_ANGLES_EXIST: std::sync::atomic::AtomicBool =
    std::sync::atomic::AtomicBool::new(false);

/// Whether any trigonometric monomial of a constant angle rπ exists (see
/// [`super::exact_values`]).
pub fn constant_angles_exist() -> bool {
    CONSTANT_ANGLES_EXIST.load(std::sync::atomic::Ordering::Relaxed)
}

/// The generator id of π, looked up once.
fn pi_id() -> u32 {
    static PI: std::sync::OnceLock<u32> = std::sync::OnceLock::new();
    *PI.get_or_init(|| super::generator::id_of(super::generator::Gen::Pi))
}

impl TrigId {
    /// The constant 1 = cos(0).
    pub const ONE: TrigId = TrigId(0);

    /// cos(k·θ) or sin(k·θ) for a canonical k (nonempty, first entry positive, no zeros).
    pub fn new(sin: bool, freq: &[(u32, Rational)]) -> TrigId {
        debug_assert!(freq.first().is_some_and(|f| !f.1.is_negative()) || !sin);
        if let [(g, _)] = freq {
            if *g == pi_id() {
                CONSTANT_ANGLES_EXIST.store(true, std::sync::atomic::Ordering::Relaxed);
            }
        }
        let id = TABLE.intern(freq);
        assert!(id < 1 << 31, "fewer than 2^31 frequency vectors");
        TrigId((id << 1) | u32::from(sin))
    }

    /// cos(k·θ) or sin(k·θ) for any k, made canonical: returns (sign, trig), or `None`
    /// when the value is 0 (sin 0). Canonical means: the first entry of k positive
    /// (cos(−a) = cos a, sin(−a) = −sin a), and π's frequency in [0, 1/2), quarter turns
    /// folded exactly (cos(a + π/2) = −sin a, sin(a + π/2) = cos a).
    pub fn canonical(mut sin: bool, mut freq: Freq) -> Option<(i8, TrigId)> {
        let pi = pi_id();
        let mut sign: i8 = 1;
        // Each pass either ends or folds π once; a fold can need one more sign flip and
        // one more fold (see the module docs), so three passes suffice.
        for _ in 0..4 {
            freq.retain(|(_, k)| !k.is_zero());
            if freq.is_empty() {
                return (!sin).then_some((sign, TrigId::ONE));
            }
            if freq[0].1.is_negative() {
                for (_, k) in freq.iter_mut() {
                    *k = -&*k;
                }
                if sin {
                    sign = -sign;
                }
            }
            let Some(i) = freq.iter().position(|(g, _)| *g == pi) else {
                break;
            };
            let quarters = (&freq[i].1 * &Rational::int(2)).floor();
            if quarters.is_zero() {
                break;
            }
            freq[i].1 = &freq[i].1 - &(&quarters * &Rational::new(1, 2));
            let Some(m) = quarters.to_i64() else {
                break;
            };
            // {cos, sin}(a + mπ/2) as ±{cos, sin} a.
            let (now_sin, s) = match (sin, m.rem_euclid(4)) {
                (_, 0) => (sin, 1),
                (false, 1) => (true, -1),
                (false, 2) => (false, -1),
                (false, _) => (true, 1),
                (true, 1) => (false, 1),
                (true, 2) => (true, -1),
                (true, _) => (false, -1),
            };
            sin = now_sin;
            sign *= s;
        }
        Some((sign, TrigId::new(sin, &freq)))
    }

    /// Is this sin (rather than cos)?
    pub fn is_sin(self) -> bool {
        self.0 & 1 == 1
    }

    /// Is this the constant 1?
    pub fn is_one(self) -> bool {
        self.0 == 0
    }

    /// The frequency vector k.
    pub fn freq(self) -> &'static [(u32, Rational)] {
        TABLE.get(self.0 >> 1, &MIRROR)
    }

    /// The raw id (an index into the process-local table).
    pub fn index(self) -> u32 {
        self.0
    }

    /// The trigonometric monomial with raw id `i` (as returned by [`TrigId::index`]).
    pub(super) fn from_index(i: u32) -> TrigId {
        TrigId(i)
    }

    /// The parts.
    pub fn to_trig(self) -> Trig {
        Trig {
            sin: self.is_sin(),
            freq: self.freq().iter().cloned().collect(),
        }
    }

    /// The same frequency vector, as cos (`false`) or sin (`true`).
    pub fn with_sin(self, sin: bool) -> TrigId {
        TrigId((self.0 & !1) | u32::from(sin))
    }
}

/// a + s·b for sparse frequency vectors, s = ±1.
fn combine(a: &[(u32, Rational)], b: &[(u32, Rational)], s: i8) -> Freq {
    let mut out = Freq::with_capacity(a.len() + b.len());
    let (mut i, mut j) = (0, 0);
    let scale = |k: &Rational| if s > 0 { k.clone() } else { -k };
    while i < a.len() || j < b.len() {
        if j == b.len() || (i < a.len() && a[i].0 < b[j].0) {
            out.push(a[i].clone());
            i += 1;
        } else if i == a.len() || b[j].0 < a[i].0 {
            out.push((b[j].0, scale(&b[j].1)));
            j += 1;
        } else {
            let k = &a[i].1 + &scale(&b[j].1);
            if !k.is_zero() {
                out.push((a[i].0, k));
            }
            i += 1;
            j += 1;
        }
    }
    out
}

/// The product of two trigonometric monomials as a sum of at most two, each with its
/// factor in halves:
/// cos a cos b = ½cos(a−b) + ½cos(a+b), sin a sin b = ½cos(a−b) − ½cos(a+b),
/// sin a cos b = ½sin(a+b) + ½sin(a−b), cos a sin b = ½sin(a+b) − ½sin(a−b).
/// Cached per thread by the pair of ids.
pub fn product(a: TrigId, b: TrigId) -> Product {
    with_products(|p| p(a, b))
}

/// Runs `f` with the product of [`product`], borrowing the thread's cache once for
/// many products.
pub fn with_products<R>(f: impl FnOnce(&mut dyn FnMut(TrigId, TrigId) -> Product) -> R) -> R {
    PRODUCTS.with(|c| {
        let mut c = c.borrow_mut();
        f(&mut |a: TrigId, b: TrigId| {
            if a.is_one() {
                return SmallVec::from_buf_and_len([(2, b), (0, TrigId::ONE)], 1);
            }
            if b.is_one() {
                return SmallVec::from_buf_and_len([(2, a), (0, TrigId::ONE)], 1);
            }
            let key = (u64::from(a.0) << 32) | u64::from(b.0);
            if let Some(p) = c.get(&key) {
                return p.clone();
            }
            let p = product_uncached(a, b);
            if c.len() >= CACHE_LIMIT {
                c.clear();
            }
            c.insert(key, p.clone());
            p
        })
    })
}

fn product_uncached(a: TrigId, b: TrigId) -> Product {
    let sum = combine(a.freq(), b.freq(), 1);
    let diff = combine(a.freq(), b.freq(), -1);
    // (sin?, factor) for the (a+b) part and the (a−b) part.
    let (plus, minus) = match (a.is_sin(), b.is_sin()) {
        (false, false) => ((false, 1), (false, 1)),
        (true, true) => ((false, -1), (false, 1)),
        (true, false) => ((true, 1), (true, 1)),
        (false, true) => ((true, 1), (true, -1)),
    };
    let mut out = Product::new();
    for ((sin, f), freq) in [(plus, sum), (minus, diff)] {
        if let Some((sign, t)) = TrigId::canonical(sin, freq) {
            out.push((sign * f, t));
        }
    }
    // The two parts coincide when a+b and a−b canonicalise alike: merge them.
    if out.len() == 2 && out[0].1 == out[1].1 {
        let (h, t) = (out[0].0 + out[1].0, out[0].1);
        out.clear();
        if h != 0 {
            out.push((h, t));
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn r(n: i64) -> Rational {
        Rational::int(n)
    }

    #[test]
    fn product_to_sum_on_ids() {
        // generators of two variables (not fixed ids: π's id depends on which test
        // interns it first, and products fold its quarter turns)
        use super::super::generator::{Gen, id_of};
        let (gx, gy) = {
            let (a, b) = (
                id_of(Gen::Sym(crate::Symbol::new("trig_test_x"))),
                id_of(Gen::Sym(crate::Symbol::new("trig_test_y"))),
            );
            (a.min(b), a.max(b))
        };
        // sin x · sin x = ½ − ½ cos 2x.
        let sx = TrigId::new(true, &[(gx, r(1))]);
        let p = product(sx, sx);
        assert_eq!(p.len(), 2);
        assert!(p.contains(&(-1, TrigId::new(false, &[(gx, r(2))]))));
        assert!(p.contains(&(1, TrigId::ONE)));
        // cos x · sin y = ½ sin(x + y) − ½ sin(x − y).
        let cx = TrigId::new(false, &[(gx, r(1))]);
        let sy = TrigId::new(true, &[(gy, r(1))]);
        let p = product(cx, sy);
        assert!(p.contains(&(1, TrigId::new(true, &[(gx, r(1)), (gy, r(1))]))));
        assert!(p.contains(&(-1, TrigId::new(true, &[(gx, r(1)), (gy, r(-1))]))));
        assert_eq!(TrigId::canonical(true, Freq::new()), None);
        assert_eq!(product(TrigId::ONE, sy).as_slice(), &[(2, sy)]);
    }
}

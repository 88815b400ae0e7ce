//! Trigonometric monomials cos(k·θ) and sin(k·θ) with rational frequency vectors, and
//! their product-to-sum rules.
//!
//! A frequency vector k is sparse, sorted by generator id, with no zero entries, and
//! canonical: its first entry is positive (cos(−a) = cos a, sin(−a) = −sin a). The empty
//! vector with `sin = false` is the constant 1.

use crate::rational::Rational;
use smallvec::SmallVec;

/// A sparse frequency vector: (generator id, rational frequency), sorted by id.
pub type Freq = SmallVec<[(u32, Rational); 3]>;

/// cos(k·θ) (`sin == false`) or sin(k·θ) (`sin == true`).
#[derive(Clone, PartialEq, Eq, Hash, PartialOrd, Ord, Debug, Default)]
pub struct Trig {
    /// Which of the two.
    pub sin: bool,
    /// The frequency vector k.
    pub freq: Freq,
}

impl Trig {
    /// The constant 1 = cos(0).
    pub fn one() -> Trig {
        Trig::default()
    }

    /// Is this the constant 1?
    pub fn is_one(&self) -> bool {
        self.freq.is_empty()
    }

    /// cos(k·θ) or sin(k·θ) for any k, made canonical: returns (sign, trig), or `None`
    /// when the value is 0 (sin 0).
    pub fn canonical(sin: bool, mut freq: Freq) -> Option<(i8, Trig)> {
        freq.retain(|(_, k)| !k.is_zero());
        if freq.is_empty() {
            return (!sin).then(|| (1, Trig::one()));
        }
        let mut sign = 1;
        if freq[0].1.is_negative() {
            for (_, k) in freq.iter_mut() {
                *k = -&*k;
            }
            if sin {
                sign = -1;
            }
        }
        Some((sign, Trig { sin, freq }))
    }
}

/// a + s·b for sparse frequency vectors, s = ±1.
fn combine(a: &Freq, b: &Freq, s: i8) -> Freq {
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
/// rational factor:
/// cos a cos b = ½cos(a−b) + ½cos(a+b), sin a sin b = ½cos(a−b) − ½cos(a+b),
/// sin a cos b = ½sin(a+b) + ½sin(a−b), cos a sin b = ½sin(a+b) − ½sin(a−b).
pub fn product(a: &Trig, b: &Trig) -> SmallVec<[(Rational, Trig); 2]> {
    let mut out = SmallVec::new();
    if a.is_one() {
        out.push((Rational::ONE, b.clone()));
        return out;
    }
    if b.is_one() {
        out.push((Rational::ONE, a.clone()));
        return out;
    }
    let half = Rational::new(1, 2);
    let sum = combine(&a.freq, &b.freq, 1);
    let diff = combine(&a.freq, &b.freq, -1);
    // (sin?, factor) for the (a+b) part and the (a−b) part.
    let (plus, minus) = match (a.sin, b.sin) {
        (false, false) => ((false, 1), (false, 1)),
        (true, true) => ((false, -1), (false, 1)),
        (true, false) => ((true, 1), (true, 1)),
        (false, true) => ((true, 1), (true, -1)),
    };
    for ((sin, f), freq) in [(plus, sum), (minus, diff)] {
        if let Some((sign, t)) = Trig::canonical(sin, freq) {
            let c = if sign * f > 0 { half.clone() } else { -&half };
            out.push((c, t));
        }
    }
    // The two parts can coincide (a+b and a−b canonicalise alike when a or b is 0 — not
    // here — or by sign folding): merge them.
    if out.len() == 2 && out[0].1 == out[1].1 {
        let c = &out[0].0 + &out[1].0;
        let t = out[0].1.clone();
        out.clear();
        if !c.is_zero() {
            out.push((c, t));
        }
    }
    out
}

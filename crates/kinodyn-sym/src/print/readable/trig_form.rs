//! A Fourier sum Σ c · x^e · {cos, sin}(n·β) written back as a polynomial in cos β
//! and sin β, one base angle β at a time, in one of four forms.
//!
//! The terms are grouped by *direction*: the frequency vector k of a term is n·β with
//! β the base angle of its direction (the gcd of the multiples n found, so each n is a
//! positive integer). By de Moivre, cos nβ + i sin nβ = (C + iS)^n with C = cos β,
//! S = sin β:
//!
//! - **homogeneous**: cos nβ = Σ_{j even} (n choose j) (−1)^{j/2} C^{n−j} S^j, and
//!   sin nβ the odd j; terms of a lower degree of the same parity are raised by
//!   (C² + S²)^k, and the constant too when it is the only direction: so
//!   (1 + cos 2θ)/2 = cos²θ and a + b cos 2θ = (a + b) C² + (a − b) S²;
//! - **cosine**: the homogeneous form with S² = 1 − C² (T_n and U_{n−1} of Chebyshev);
//! - **sine**: the homogeneous form with C² = 1 − S²;
//! - **Fourier**: cos nβ and sin nβ as they are.
//!
//! Angles with π or a unit angle in them (cos(x + π/3)) stay as they are. Each form
//! is an identity, so every choice has the value of the normal form.

use super::term::{Factors, RTerm};
use crate::expr::Expr;
use crate::normal::general::trig_expr;
use crate::normal::generator::{self, Gen};
use crate::normal::poly::Poly;
use crate::normal::trig::TrigId;
use crate::rational::Rational;
use std::collections::BTreeMap;

/// How one direction is written.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Form {
    /// Homogeneous in C and S, the constant raised too.
    HomogeneousWithConstant,
    /// Homogeneous in C and S.
    Homogeneous,
    /// In C, S to the first power at most.
    Cosine,
    /// In S, C to the first power at most.
    Sine,
    /// cos nβ and sin nβ.
    Fourier,
}

/// The forms in the order of preference among equally long results.
pub const FORMS: [Form; 5] = [
    Form::HomogeneousWithConstant,
    Form::Homogeneous,
    Form::Cosine,
    Form::Sine,
    Form::Fourier,
];

/// The highest multiple n written out by de Moivre; higher ones stay Fourier.
const MAX_MULTIPLE: u32 = 12;

/// A polynomial in C and S: (a, b) ↦ coefficient of C^a S^b.
type CS = BTreeMap<(u32, u32), Rational>;

/// One term of the Fourier sum: its factors without the trigonometric part, and the
/// trigonometric part as (direction, n, sin?) or, for an angle kept whole, a factor.
struct Slot {
    base: RTerm,
    trig: Option<(usize, u32, bool)>,
    /// Whether `base` holds an angle kept whole (then it is not a constant).
    whole: bool,
}

/// A direction: its base angle's cos and sin as expressions (the sign of sin β
/// relative to the printed sin), and the largest multiple.
struct Direction {
    cos: Expr,
    sin: Expr,
    sin_sign: Rational,
    max: u32,
}

/// A Fourier polynomial split into slots by direction.
pub struct Split {
    slots: Vec<Slot>,
    directions: Vec<Direction>,
}

impl Split {
    /// How many directions there are (each takes a [`Form`]).
    pub fn directions(&self) -> usize {
        self.directions.len()
    }

    /// The terms with direction i written in `forms[i]`, like terms merged.
    pub fn write(&self, forms: &[Form]) -> Vec<RTerm> {
        let mut out: BTreeMap<Factors, Rational> = BTreeMap::new();
        let single = self.directions.len() == 1;
        let raise_constant =
            single && forms[0] == Form::HomogeneousWithConstant && self.parity(0) == Some(0);
        for s in &self.slots {
            let cs: Option<(usize, CS)> = match s.trig {
                Some((d, n, sin)) => {
                    if forms[d] == Form::Fourier || self.directions[d].max > MAX_MULTIPLE {
                        None
                    } else {
                        Some((d, self.expand(d, n, sin, forms[d])))
                    }
                }
                None if raise_constant && !s.whole && self.directions[0].max <= MAX_MULTIPLE => {
                    let k = self.directions[0].max / 2;
                    Some((0, raise(&CS::from([((0, 0), Rational::ONE)]), k)))
                }
                None => None,
            };
            match cs {
                None => {
                    let mut t = s.base.clone();
                    if let Some((d, n, sin)) = s.trig {
                        let (e, sign) = self.multiple(d, n, sin);
                        t.coef = &t.coef * &sign;
                        t.push(e, 1);
                    }
                    add(&mut out, t);
                }
                Some((d, cs)) => {
                    let dir = &self.directions[d];
                    for ((a, b), c) in cs {
                        let mut t = s.base.clone();
                        let sign = dir.sin_sign.powi(i64::from(b)).expect("±1");
                        t.coef = &(&t.coef * &c) * &sign;
                        t.push(dir.cos.clone(), i32::try_from(a).expect("small"));
                        t.push(dir.sin.clone(), i32::try_from(b).expect("small"));
                        add(&mut out, t);
                    }
                }
            }
        }
        out.into_iter()
            .filter(|(_, c)| !c.is_zero())
            .map(|(factors, coef)| RTerm { coef, factors })
            .collect()
    }

    /// The parity shared by every multiple of direction d, if they share one.
    fn parity(&self, d: usize) -> Option<u32> {
        let mut p = None;
        for s in &self.slots {
            if let Some((e, n, _)) = s.trig {
                if e == d {
                    match p {
                        None => p = Some(n % 2),
                        Some(q) if q != n % 2 => return None,
                        _ => {}
                    }
                }
            }
        }
        p
    }

    /// cos nβ or sin nβ of direction d in `form`, as a polynomial in C and S.
    fn expand(&self, d: usize, n: u32, sin: bool, form: Form) -> CS {
        let h = de_moivre(n, sin);
        match form {
            Form::HomogeneousWithConstant | Form::Homogeneous => {
                let max = self.directions[d].max;
                if self.parity(d).is_some() {
                    raise(&h, (max - n) / 2)
                } else {
                    h
                }
            }
            Form::Cosine => eliminate(&h, true),
            Form::Sine => eliminate(&h, false),
            Form::Fourier => h,
        }
    }

    /// cos nβ or sin nβ as one factor, with its sign.
    fn multiple(&self, d: usize, n: u32, sin: bool) -> (Expr, Rational) {
        let dir = &self.directions[d];
        let Some(arg) = dir.cos.children().first() else {
            return (dir.cos.clone(), Rational::ONE);
        };
        let nb = Expr::int(i64::from(n)) * arg.clone();
        if sin {
            // sin β = sin_sign · (printed sin), and sin nβ = sin_sign · sin(n · printed arg).
            (nb.sin(), dir.sin_sign.clone())
        } else {
            (nb.cos(), Rational::ONE)
        }
    }
}

fn add(out: &mut BTreeMap<Factors, Rational>, t: RTerm) {
    let c = out.entry(t.factors).or_insert(Rational::ZERO);
    *c += &t.coef;
}

/// cos nβ (or sin nβ) = Re (or Im) (C + iS)^n.
fn de_moivre(n: u32, sin: bool) -> CS {
    let mut out = CS::new();
    let mut binom = Rational::ONE;
    for j in 0..=n {
        if (j % 2 == 1) == sin {
            let sign = if (j / 2) % 2 == 0 { 1 } else { -1 };
            out.insert((n - j, j), &binom * &Rational::int(sign));
        }
        binom = &(&binom * &Rational::int(i64::from(n - j))) / &Rational::int(i64::from(j + 1));
    }
    out
}

fn mul(a: &CS, b: &CS) -> CS {
    let mut out = CS::new();
    for ((a1, b1), c1) in a {
        for ((a2, b2), c2) in b {
            *out.entry((a1 + a2, b1 + b2)).or_insert(Rational::ZERO) += &(c1 * c2);
        }
    }
    out.retain(|_, c| !c.is_zero());
    out
}

/// p · (C² + S²)^k.
fn raise(p: &CS, k: u32) -> CS {
    let one = CS::from([((2, 0), Rational::ONE), ((0, 2), Rational::ONE)]);
    (0..k).fold(p.clone(), |acc, _| mul(&acc, &one))
}

/// p with S² = 1 − C² (`in_cos`) or C² = 1 − S² applied until the eliminated
/// power is at most 1.
fn eliminate(p: &CS, in_cos: bool) -> CS {
    let mut out = CS::new();
    for (&(a, b), c) in p {
        let (keep, gone) = if in_cos { (a, b) } else { (b, a) };
        // (1 − X²)^q · X^keep · Y^(gone mod 2), X the kept one.
        let q = gone / 2;
        let mut binom = Rational::ONE;
        for j in 0..=q {
            let sign = if j % 2 == 0 { 1 } else { -1 };
            let coef = &(&binom * &Rational::int(sign)) * c;
            let x = keep + 2 * j;
            let key = if in_cos { (x, gone % 2) } else { (gone % 2, x) };
            *out.entry(key).or_insert(Rational::ZERO) += &coef;
            binom = &(&binom * &Rational::int(i64::from(q - j))) / &Rational::int(i64::from(j + 1));
        }
    }
    out.retain(|_, c| !c.is_zero());
    out
}

/// A term before the base angles are known: its factors, (direction, multiple, sin?)
/// or the angle kept whole with its sign flip.
type RawSlot = (RTerm, Option<(usize, Rational, bool)>, Option<(Expr, bool)>);

/// Splits a Fourier polynomial into slots and directions.
pub fn split(p: &Poly) -> Split {
    let pi = generator::pi_id();
    let unit = generator::id_of(Gen::Unit);
    // Direction (primitive integer vector) ↦ index; multiples found per direction.
    let mut index: BTreeMap<Vec<(u32, Rational)>, usize> = BTreeMap::new();
    let mut multiples: Vec<Vec<Rational>> = Vec::new();
    let mut raw: Vec<RawSlot> = Vec::new();
    for t in &p.terms {
        let mut base = RTerm::constant(t.coef.clone());
        for &(g, e) in t.mono.factors() {
            base.push(generator::to_expr(g), i32::try_from(e).unwrap_or(i32::MAX));
        }
        if t.trig.is_one() {
            raw.push((base, None, None));
            continue;
        }
        let freq = t.trig.freq();
        if freq.iter().any(|(g, _)| *g == pi || *g == unit) {
            raw.push((base, None, Some(trig_expr(t.trig))));
            continue;
        }
        let g = freq
            .iter()
            .skip(1)
            .fold(freq[0].1.abs(), |g, (_, k)| g.gcd(k));
        let g = g.recip().expect("nonzero frequency");
        let dir: Vec<(u32, Rational)> = freq.iter().map(|(x, k)| (*x, k * &g)).collect();
        let n = g.recip().expect("nonzero");
        let next = index.len();
        let d = *index.entry(dir).or_insert(next);
        if d == multiples.len() {
            multiples.push(Vec::new());
        }
        multiples[d].push(n.clone());
        raw.push((base, Some((d, n, t.trig.is_sin())), None));
    }
    let mut bases = vec![Rational::ONE; multiples.len()];
    for (d, ns) in multiples.iter().enumerate() {
        // gcd(1, n₁, n₂, …) = 1/lcm of the denominators: the coarsest angle of which
        // every n and the direction itself are multiples (cos 2q has base angle q).
        bases[d] = ns.iter().fold(Rational::ONE, |g, n| g.gcd(n));
    }
    let mut directions: Vec<Direction> = Vec::with_capacity(bases.len());
    let mut dirs: Vec<(&Vec<(u32, Rational)>, usize)> =
        index.iter().map(|(k, &v)| (k, v)).collect();
    dirs.sort_by_key(|&(_, v)| v);
    for (dir, d) in dirs {
        let beta: Vec<(u32, Rational)> = dir.iter().map(|(x, k)| (*x, k * &bases[d])).collect();
        let (cos, _) = trig_expr(TrigId::new(false, &beta));
        let (sin, flip) = trig_expr(TrigId::new(true, &beta));
        directions.push(Direction {
            cos,
            sin,
            sin_sign: Rational::int(if flip { -1 } else { 1 }),
            max: 0,
        });
    }
    let mut slots = Vec::with_capacity(raw.len());
    for (mut base, trig, whole) in raw {
        if let Some((e, flip)) = whole {
            let is_sin = matches!(e.node(), crate::expr::Node::Call(crate::expr::Func::Sin, _));
            if flip && is_sin {
                base.coef = -&base.coef;
            }
            base.push(e, 1);
            slots.push(Slot {
                base,
                trig: None,
                whole: true,
            });
            continue;
        }
        let trig = trig.map(|(d, n, sin)| {
            let m = (&n / &bases[d])
                .to_i64()
                .and_then(|m| u32::try_from(m).ok())
                .unwrap_or(u32::MAX);
            directions[d].max = directions[d].max.max(m);
            (d, m, sin)
        });
        slots.push(Slot {
            base,
            trig,
            whole: false,
        });
    }
    Split { slots, directions }
}

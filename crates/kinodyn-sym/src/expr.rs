//! The expression DAG: immutable, hash-consed, cheap to clone.
//!
//! Every [`Expr`] is interned: two structurally equal expressions are the same node,
//! so `==` is a pointer comparison and common subexpressions are shared. The
//! constructors apply only light, always-valid rewrites (flattening, constant folding,
//! `0·x = 0`, `x^1 = x`, like operands sorted); deciding identity is the job of the
//! normal form ([`crate::normal`](mod@crate::normal)).

pub use crate::func::Func;
use crate::rational::Rational;
use crate::symbol::Symbol;
use rustc_hash::FxHasher;
use std::cmp::Ordering;
use std::hash::{Hash, Hasher};
use std::sync::{Arc, Mutex, OnceLock, Weak};

/// One node of the DAG. Children are [`Expr`]s, themselves interned.
#[derive(Debug)]
pub enum Node {
    /// An exact rational constant.
    Num(Rational),
    /// The constant π.
    Pi,
    /// A named variable.
    Sym(Symbol),
    /// A sum of two or more terms, sorted.
    Add(Box<[Expr]>),
    /// A product of two or more factors, sorted, at most one numeric and first.
    Mul(Box<[Expr]>),
    /// base ^ exponent.
    Pow(Expr, Expr),
    /// A function applied to its arguments.
    Call(Func, Box<[Expr]>),
}

/// An immutable, hash-consed expression. Cloning is a reference-count increment.
#[derive(Clone)]
pub struct Expr(Arc<Node>);

// ---------------------------------------------------------------- interning

fn shallow_hash(node: &Node) -> u64 {
    let mut h = FxHasher::default();
    std::mem::discriminant(node).hash(&mut h);
    match node {
        Node::Num(r) => r.hash(&mut h),
        Node::Pi => {}
        Node::Sym(s) => s.hash(&mut h),
        Node::Add(xs) | Node::Mul(xs) => xs.iter().for_each(|x| x.addr().hash(&mut h)),
        Node::Pow(a, b) => {
            a.addr().hash(&mut h);
            b.addr().hash(&mut h);
        }
        Node::Call(f, xs) => {
            f.hash(&mut h);
            xs.iter().for_each(|x| x.addr().hash(&mut h));
        }
    }
    h.finish()
}

fn shallow_eq(a: &Node, b: &Node) -> bool {
    let same = |x: &[Expr], y: &[Expr]| x.len() == y.len() && x.iter().zip(y).all(|(p, q)| p == q);
    match (a, b) {
        (Node::Num(x), Node::Num(y)) => x == y,
        (Node::Pi, Node::Pi) => true,
        (Node::Sym(x), Node::Sym(y)) => x == y,
        (Node::Add(x), Node::Add(y)) | (Node::Mul(x), Node::Mul(y)) => same(x, y),
        (Node::Pow(a1, b1), Node::Pow(a2, b2)) => a1 == a2 && b1 == b2,
        (Node::Call(f, x), Node::Call(g, y)) => f == g && same(x, y),
        _ => false,
    }
}

const SHARDS: usize = 64;

/// One shard of the interning table: hash → the live nodes with that hash.
#[derive(Default)]
struct Shard {
    map: rustc_hash::FxHashMap<u64, Vec<Weak<Node>>>,
    /// Insertions since the last sweep of dead entries.
    inserted: usize,
    /// Buckets left after the last sweep.
    live: usize,
}

impl Shard {
    /// Drops dead entries and empty buckets once the shard has grown past twice its
    /// size at the last sweep, so rebuilding and dropping expressions does not grow
    /// the table without bound (amortised O(1) per insertion).
    fn sweep_if_grown(&mut self) {
        if self.inserted <= self.live.max(1024) {
            return;
        }
        self.map.retain(|_, bucket| {
            bucket.retain(|w| w.strong_count() > 0);
            !bucket.is_empty()
        });
        self.live = self.map.len();
        self.inserted = 0;
    }
}

struct Interner {
    shards: Vec<Mutex<Shard>>,
}

fn interner() -> &'static Interner {
    static I: OnceLock<Interner> = OnceLock::new();
    I.get_or_init(|| Interner {
        shards: (0..SHARDS)
            .map(|_| Mutex::new(Default::default()))
            .collect(),
    })
}

fn intern(node: Node) -> Expr {
    let h = shallow_hash(&node);
    let shard = &interner().shards[(h as usize) % SHARDS];
    let mut shard = shard.lock().unwrap_or_else(|e| e.into_inner());
    shard.sweep_if_grown();
    let bucket = shard.map.entry(h).or_default();
    let mut found = None;
    bucket.retain(|w| match w.upgrade() {
        Some(arc) => {
            if found.is_none() && shallow_eq(&arc, &node) {
                found = Some(arc);
            }
            true
        }
        None => false,
    });
    if let Some(arc) = found {
        return Expr(arc);
    }
    let arc = Arc::new(node);
    bucket.push(Arc::downgrade(&arc));
    shard.inserted += 1;
    Expr(arc)
}

impl PartialEq for Expr {
    fn eq(&self, other: &Self) -> bool {
        Arc::ptr_eq(&self.0, &other.0)
    }
}
impl Eq for Expr {}
impl Hash for Expr {
    fn hash<H: Hasher>(&self, state: &mut H) {
        self.addr().hash(state)
    }
}

// ---------------------------------------------------------------- structural order

fn rank(n: &Node) -> u8 {
    match n {
        Node::Num(_) => 0,
        Node::Pi => 1,
        Node::Sym(_) => 2,
        Node::Pow(..) => 3,
        Node::Mul(_) => 4,
        Node::Add(_) => 5,
        Node::Call(..) => 6,
    }
}

fn cmp_slices(a: &[Expr], b: &[Expr]) -> Ordering {
    for (x, y) in a.iter().zip(b) {
        match x.cmp(y) {
            Ordering::Equal => {}
            o => return o,
        }
    }
    a.len().cmp(&b.len())
}

impl Ord for Expr {
    /// A total order on structure (never on addresses), so sorted output is stable.
    fn cmp(&self, other: &Self) -> Ordering {
        if self == other {
            return Ordering::Equal;
        }
        match (self.node(), other.node()) {
            (Node::Num(a), Node::Num(b)) => a.cmp(b),
            (Node::Sym(a), Node::Sym(b)) => a.cmp(b),
            (Node::Add(a), Node::Add(b)) | (Node::Mul(a), Node::Mul(b)) => cmp_slices(a, b),
            (Node::Pow(a1, b1), Node::Pow(a2, b2)) => a1.cmp(a2).then_with(|| b1.cmp(b2)),
            (Node::Call(f, a), Node::Call(g, b)) => f.cmp(g).then_with(|| cmp_slices(a, b)),
            (a, b) => rank(a).cmp(&rank(b)),
        }
    }
}
impl PartialOrd for Expr {
    fn partial_cmp(&self, other: &Self) -> Option<Ordering> {
        Some(self.cmp(other))
    }
}

// ---------------------------------------------------------------- constructors

impl Expr {
    /// The node behind this expression.
    pub fn node(&self) -> &Node {
        &self.0
    }

    /// The node's address: identity within this process (equal expressions share it).
    pub fn addr(&self) -> usize {
        Arc::as_ptr(&self.0) as usize
    }

    /// An exact rational constant.
    pub fn num(r: Rational) -> Expr {
        intern(Node::Num(r))
    }
    /// An integer constant.
    pub fn int(n: i64) -> Expr {
        Expr::num(Rational::int(n))
    }
    /// 0
    pub fn zero() -> Expr {
        Expr::int(0)
    }
    /// 1
    pub fn one() -> Expr {
        Expr::int(1)
    }
    /// π
    pub fn pi() -> Expr {
        intern(Node::Pi)
    }
    /// A symbol, by name.
    pub fn sym(name: &str) -> Expr {
        intern(Node::Sym(Symbol::new(name)))
    }
    /// A symbol.
    pub fn symbol(s: Symbol) -> Expr {
        intern(Node::Sym(s))
    }

    /// The rational value, if this is a constant.
    pub fn as_num(&self) -> Option<&Rational> {
        match self.node() {
            Node::Num(r) => Some(r),
            _ => None,
        }
    }
    /// The symbol, if this is one.
    pub fn as_symbol(&self) -> Option<Symbol> {
        match self.node() {
            Node::Sym(s) => Some(*s),
            _ => None,
        }
    }
    /// Is this the constant 0?
    pub fn is_zero(&self) -> bool {
        self.as_num().is_some_and(Rational::is_zero)
    }
    /// Is this the constant 1?
    pub fn is_one(&self) -> bool {
        self.as_num().is_some_and(Rational::is_one)
    }

    /// Σ terms: flattened, numbers folded, like terms with numeric coefficients merged,
    /// sorted.
    pub fn add_all<I: IntoIterator<Item = Expr>>(terms: I) -> Expr {
        let mut flat: Vec<Expr> = Vec::new();
        let mut constant = Rational::ZERO;
        for t in terms {
            match t.node() {
                Node::Num(r) => constant = &constant + r,
                Node::Add(xs) => {
                    for x in xs.iter() {
                        match x.node() {
                            Node::Num(r) => constant = &constant + r,
                            _ => flat.push(x.clone()),
                        }
                    }
                }
                _ => flat.push(t),
            }
        }
        // Merge c1·x + c2·x.
        let mut split: Vec<(Expr, Rational)> = flat.iter().map(Expr::split_coefficient).collect();
        split.sort_by(|a, b| a.0.cmp(&b.0));
        let mut merged: Vec<Expr> = Vec::with_capacity(split.len() + 1);
        let mut i = 0;
        while i < split.len() {
            let mut c = split[i].1.clone();
            let mut j = i + 1;
            while j < split.len() && split[j].0 == split[i].0 {
                c = &c + &split[j].1;
                j += 1;
            }
            if !c.is_zero() {
                merged.push(Expr::mul_all([Expr::num(c), split[i].0.clone()]));
            }
            i = j;
        }
        if !constant.is_zero() {
            merged.push(Expr::num(constant));
        }
        match merged.len() {
            0 => Expr::zero(),
            1 => merged.pop().expect("one term"),
            _ => {
                merged.sort();
                intern(Node::Add(merged.into_boxed_slice()))
            }
        }
    }

    /// Splits `c·rest` into (rest, c); a non-product has coefficient 1.
    pub fn split_coefficient(&self) -> (Expr, Rational) {
        match self.node() {
            Node::Mul(xs) => match xs[0].node() {
                Node::Num(c) => {
                    let rest = if xs.len() == 2 {
                        xs[1].clone()
                    } else {
                        intern(Node::Mul(xs[1..].to_vec().into_boxed_slice()))
                    };
                    (rest, c.clone())
                }
                _ => (self.clone(), Rational::ONE),
            },
            Node::Num(c) => (Expr::one(), c.clone()),
            _ => (self.clone(), Rational::ONE),
        }
    }

    /// Π factors: flattened, numbers folded, equal bases' integer powers merged, sorted;
    /// 0 if any factor is 0.
    pub fn mul_all<I: IntoIterator<Item = Expr>>(factors: I) -> Expr {
        let mut flat: Vec<Expr> = Vec::new();
        let mut constant = Rational::ONE;
        let push = |x: &Expr, flat: &mut Vec<Expr>, constant: &mut Rational| match x.node() {
            Node::Num(r) => *constant = &*constant * r,
            _ => flat.push(x.clone()),
        };
        for f in factors {
            match f.node() {
                Node::Mul(xs) => xs.iter().for_each(|x| push(x, &mut flat, &mut constant)),
                _ => push(&f, &mut flat, &mut constant),
            }
        }
        if constant.is_zero() {
            return Expr::zero();
        }
        // Merge x^a · x^b = x^(a+b) for numeric a, b.
        let mut split: Vec<(Expr, Expr)> = flat
            .iter()
            .map(|x| match x.node() {
                Node::Pow(b, e) if e.as_num().is_some() => (b.clone(), e.clone()),
                _ => (x.clone(), Expr::one()),
            })
            .collect();
        split.sort_by(|a, b| a.0.cmp(&b.0));
        let mut merged: Vec<Expr> = Vec::with_capacity(split.len() + 1);
        let mut i = 0;
        while i < split.len() {
            let mut j = i + 1;
            let mut e = split[i].1.clone();
            while j < split.len() && split[j].0 == split[i].0 {
                e = Expr::add_all([e, split[j].1.clone()]);
                j += 1;
            }
            let p = Expr::pow(split[i].0.clone(), e);
            match p.node() {
                Node::Num(r) => constant = &constant * r,
                Node::Mul(xs) => {
                    for x in xs.iter() {
                        match x.node() {
                            Node::Num(r) => constant = &constant * r,
                            _ => merged.push(x.clone()),
                        }
                    }
                }
                _ => merged.push(p),
            }
            i = j;
        }
        if constant.is_zero() {
            return Expr::zero();
        }
        merged.sort();
        if merged.is_empty() {
            return Expr::num(constant);
        }
        if !constant.is_one() {
            merged.insert(0, Expr::num(constant));
        }
        if merged.len() == 1 {
            return merged.pop().expect("one factor");
        }
        intern(Node::Mul(merged.into_boxed_slice()))
    }

    /// The product node of `factors`, which the caller guarantees to be exactly what
    /// [`Expr::mul_all`] would build from them: two or more, no product among them, at
    /// most one number and first, distinct bases, sorted.
    pub(crate) fn mul_canonical(factors: Vec<Expr>) -> Expr {
        debug_assert!(factors.len() >= 2);
        debug_assert!(factors[1..].is_sorted());
        intern(Node::Mul(factors.into_boxed_slice()))
    }

    /// The sum node of `terms`, which the caller guarantees to be exactly what
    /// [`Expr::add_all`] would build from them: two or more, no sum among them, at most
    /// one number, no two alike up to a numeric coefficient, sorted.
    pub(crate) fn add_canonical(terms: Vec<Expr>) -> Expr {
        debug_assert!(terms.len() >= 2);
        debug_assert!(terms.is_sorted());
        intern(Node::Add(terms.into_boxed_slice()))
    }

    /// base ^ exponent, with numeric powers folded when exact and small.
    pub fn pow(base: Expr, exponent: Expr) -> Expr {
        if exponent.is_zero() {
            return Expr::one();
        }
        if exponent.is_one() {
            return base;
        }
        if base.is_one() {
            return base;
        }
        if let (Some(b), Some(e)) = (base.as_num(), exponent.as_num()) {
            if let Some(e) = e.to_i64() {
                if let Some(r) = b.powi(e) {
                    return Expr::num(r);
                }
            }
        }
        // (x^a)^b = x^(ab) for integer b; (x·y)^n = x^n·y^n for integer n.
        if let Some(n) = exponent.as_num().filter(|e| e.is_integer()) {
            match base.node() {
                Node::Pow(b, a) => {
                    if let Some(a) = a.as_num() {
                        return Expr::pow(b.clone(), Expr::num(a * n));
                    }
                }
                Node::Mul(xs) => {
                    return Expr::mul_all(
                        xs.iter().map(|x| Expr::pow(x.clone(), exponent.clone())),
                    );
                }
                _ => {}
            }
        }
        intern(Node::Pow(base, exponent))
    }

    /// f(args). Panics if the number of arguments is wrong (programmer misuse).
    pub fn call(f: Func, args: Vec<Expr>) -> Expr {
        assert_eq!(
            args.len(),
            f.arity(),
            "{} takes {} argument(s)",
            f.name(),
            f.arity()
        );
        if let Some(v) = fold_call(f, &args) {
            return v;
        }
        intern(Node::Call(f, args.into_boxed_slice()))
    }

    /// sin x
    pub fn sin(&self) -> Expr {
        Expr::call(Func::Sin, vec![self.clone()])
    }
    /// cos x
    pub fn cos(&self) -> Expr {
        Expr::call(Func::Cos, vec![self.clone()])
    }
    /// tan x
    pub fn tan(&self) -> Expr {
        Expr::call(Func::Tan, vec![self.clone()])
    }
    /// exp x
    pub fn exp(&self) -> Expr {
        Expr::call(Func::Exp, vec![self.clone()])
    }
    /// ln x
    pub fn ln(&self) -> Expr {
        Expr::call(Func::Ln, vec![self.clone()])
    }
    /// √x
    pub fn sqrt(&self) -> Expr {
        Expr::call(Func::Sqrt, vec![self.clone()])
    }
    /// x^n for an integer n.
    pub fn powi(&self, n: i64) -> Expr {
        Expr::pow(self.clone(), Expr::int(n))
    }
    /// 1/x
    pub fn recip(&self) -> Expr {
        self.powi(-1)
    }

    /// The children of this node, in order.
    pub fn children(&self) -> &[Expr] {
        match self.node() {
            Node::Add(xs) | Node::Mul(xs) | Node::Call(_, xs) => xs,
            Node::Pow(..) => {
                // Pow holds two fields, not a slice; callers match on Pow directly.
                &[]
            }
            _ => &[],
        }
    }

    /// Does `s` occur in this expression?
    pub fn contains(&self, s: Symbol) -> bool {
        match self.node() {
            Node::Sym(x) => *x == s,
            Node::Num(_) | Node::Pi => false,
            Node::Pow(a, b) => a.contains(s) || b.contains(s),
            Node::Add(xs) | Node::Mul(xs) | Node::Call(_, xs) => xs.iter().any(|x| x.contains(s)),
        }
    }

    /// The symbols that occur, sorted by name, each once.
    pub fn symbols(&self) -> Vec<Symbol> {
        let mut out = Vec::new();
        let mut seen = rustc_hash::FxHashSet::default();
        self.visit(
            &mut |e| {
                if let Node::Sym(s) = e.node() {
                    out.push(*s);
                }
            },
            &mut seen,
        );
        out.sort();
        out.dedup();
        out
    }

    /// Calls `f` once on each distinct node, children before parents.
    pub fn visit(&self, f: &mut dyn FnMut(&Expr), seen: &mut rustc_hash::FxHashSet<usize>) {
        if !seen.insert(self.addr()) {
            return;
        }
        match self.node() {
            Node::Pow(a, b) => {
                a.visit(f, seen);
                b.visit(f, seen);
            }
            Node::Add(xs) | Node::Mul(xs) | Node::Call(_, xs) => {
                xs.iter().for_each(|x| x.visit(f, seen))
            }
            _ => {}
        }
        f(self)
    }
}

/// Exact values of functions at the constants where they are rational.
fn fold_call(f: Func, args: &[Expr]) -> Option<Expr> {
    let x = &args[0];
    match (f, x.as_num()) {
        (Func::Sin | Func::Tan | Func::Asin | Func::Tanh, Some(r)) if r.is_zero() => {
            Some(Expr::zero())
        }
        (Func::Cos | Func::Exp, Some(r)) if r.is_zero() => Some(Expr::one()),
        (Func::Ln, Some(r)) if r.is_one() => Some(Expr::zero()),
        (Func::Acos, Some(r)) if r.is_one() => Some(Expr::zero()),
        (Func::Abs, Some(r)) => Some(Expr::num(r.abs())),
        (Func::Sign, Some(r)) => Some(Expr::int(if r.is_zero() {
            0
        } else if r.is_negative() {
            -1
        } else {
            1
        })),
        (Func::Sqrt, Some(r)) if r.is_zero() || r.is_one() => Some(x.clone()),
        _ => None,
    }
}

// ---------------------------------------------------------------- operators

macro_rules! binop {
    ($tr:ident, $f:ident, $body:expr) => {
        impl std::ops::$tr<&Expr> for &Expr {
            type Output = Expr;
            fn $f(self, o: &Expr) -> Expr {
                let g: fn(&Expr, &Expr) -> Expr = $body;
                g(self, o)
            }
        }
        impl std::ops::$tr<Expr> for Expr {
            type Output = Expr;
            fn $f(self, o: Expr) -> Expr {
                (&self).$f(&o)
            }
        }
        impl std::ops::$tr<&Expr> for Expr {
            type Output = Expr;
            fn $f(self, o: &Expr) -> Expr {
                (&self).$f(o)
            }
        }
        impl std::ops::$tr<Expr> for &Expr {
            type Output = Expr;
            fn $f(self, o: Expr) -> Expr {
                self.$f(&o)
            }
        }
    };
}
binop!(Add, add, |a, b| Expr::add_all([a.clone(), b.clone()]));
binop!(Sub, sub, |a, b| Expr::add_all([a.clone(), -b]));
binop!(Mul, mul, |a, b| Expr::mul_all([a.clone(), b.clone()]));
binop!(Div, div, |a, b| Expr::mul_all([a.clone(), b.recip()]));

impl std::ops::Neg for &Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        Expr::mul_all([Expr::int(-1), self.clone()])
    }
}
impl std::ops::Neg for Expr {
    type Output = Expr;
    fn neg(self) -> Expr {
        -&self
    }
}

impl From<i64> for Expr {
    fn from(n: i64) -> Self {
        Expr::int(n)
    }
}
impl From<Rational> for Expr {
    fn from(r: Rational) -> Self {
        Expr::num(r)
    }
}
impl From<Symbol> for Expr {
    fn from(s: Symbol) -> Self {
        Expr::symbol(s)
    }
}

impl std::fmt::Debug for Expr {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        std::fmt::Display::fmt(self, f)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hash_consing_shares_equal_trees() {
        let x = Expr::sym("x");
        let y = Expr::sym("y");
        let a = (&x + &y).sin() * &x;
        let b = &x * (&y + &x).sin();
        assert_eq!(a, b);
        assert_eq!(a.addr(), b.addr());
    }

    #[test]
    fn light_rewrites() {
        let x = Expr::sym("x");
        assert_eq!(&x - &x, Expr::zero());
        assert_eq!(&x * &x, x.powi(2));
        assert_eq!(&x / &x, Expr::one());
        assert_eq!(Expr::int(2) * Expr::int(3) + Expr::int(1), Expr::int(7));
        assert_eq!(&x + &x, Expr::int(2) * &x);
        assert_eq!(Expr::int(0) * x.sin(), Expr::zero());
    }
}

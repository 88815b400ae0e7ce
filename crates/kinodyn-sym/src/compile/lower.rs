//! Lowering: the expression DAG → instructions over SSA values.
//!
//! Each distinct DAG node is lowered once (nodes are hash-consed, so this is common
//! subexpression elimination over the whole list of expressions), and every emitted
//! instruction is value-numbered, so that equal operations on equal operands are
//! computed once even where they do not correspond to one node (the prefix `a·b` of
//! `a·b·c` and `a·b·d`). Along the way:
//!
//! - **Constant folding**: a node without symbols (numbers, π, functions of them) is
//!   evaluated once, at compile time, exactly as [`crate::eval()`] would; the symbol-free
//!   terms of a sum and factors of a product are folded into one constant.
//! - **Sums**: the constant term first, then `a + (−c)·b` becomes `a − c·b`; a sum of
//!   only negative terms is one negation of the sum of their magnitudes, and as a
//!   factor of a product its sign goes to the product's (so that `a − b·(−s)` is
//!   `a + b·s`, one multiply-add, no negation). n-ary sums become chains of binary ops.
//! - **Products**: the numeric coefficient multiplies once; `−1` is a negation (or a
//!   subtraction in the enclosing sum); factors with negative integer or half-integer
//!   exponents form one denominator, so `a·b⁻¹` is `a / b`.
//! - **Powers**: integer powers up to 64 by squaring and multiplication (shared
//!   between `x²`, `x³`, `x⁴`, …), larger ones by `powi`; half-integer powers by
//!   `sqrt` (x^(3/2) = x·√x); other real exponents by `pow`.
//! - **sin/cos pairing and angle addition**, as planned by `trig.rs`: one `sin_cos`
//!   where two of sin(x), cos(x), tan(x) occur; sin(a + b), cos(a + b) from the
//!   sines and cosines of a and b where those are computed anyway.

use super::error::CompileError;
use super::instr::{Instr, Reg};
use crate::expr::{Expr, Func, Node};
use crate::rational::Rational;
use crate::symbol::Symbol;
use rustc_hash::FxHashMap;
use std::f64::consts::PI;

/// Integer powers above this are computed by `powi` instead of products.
const MAX_UNROLLED_POWER: i64 = 64;

/// What an SSA value is.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub(super) enum Kind {
    /// The input of this index (its value id is the same index).
    Input,
    /// The constant of this index in [`Ssa::consts`].
    Const(u32),
    /// The result of an instruction.
    Temp,
}

/// Straight-line code over SSA values: every value is written once.
pub(super) struct Ssa {
    /// Number of inputs; values `0..n_inputs` are the inputs.
    pub n_inputs: usize,
    /// What each value id is.
    pub kinds: Vec<Kind>,
    /// Constant values, by constant index.
    pub consts: Vec<f64>,
    /// The instructions, in an order where every operand is defined before use.
    pub code: Vec<Instr>,
    /// The value of each expression.
    pub outputs: Vec<Reg>,
}

/// Lowers `exprs` over `inputs` (value `i` is `inputs[i]`).
pub(super) fn lower(exprs: &[Expr], inputs: &[Symbol]) -> Result<Ssa, CompileError> {
    let mut input_of = FxHashMap::default();
    for (i, s) in inputs.iter().enumerate() {
        let i = Reg::try_from(i).expect("more than 2^32 inputs");
        if input_of.insert(*s, i).is_some() {
            return Err(CompileError::DuplicateInput(s.name().to_string()));
        }
    }
    let mut l = Lowerer {
        input_of,
        index: 0,
        kinds: vec![Kind::Input; inputs.len()],
        consts: Vec::new(),
        const_of: FxHashMap::default(),
        code: Vec::new(),
        numbering: FxHashMap::default(),
        memo: FxHashMap::default(),
        products: FxHashMap::default(),
        powers: FxHashMap::default(),
        folded: FxHashMap::default(),
        trig: super::trig::plan(exprs),
        sin_cos: FxHashMap::default(),
    };
    let mut outputs = Vec::with_capacity(exprs.len());
    for (i, e) in exprs.iter().enumerate() {
        l.index = i;
        outputs.push(l.value(e)?);
    }
    Ok(Ssa {
        n_inputs: inputs.len(),
        kinds: l.kinds,
        consts: l.consts,
        code: l.code,
        outputs,
    })
}

struct Lowerer {
    input_of: FxHashMap<Symbol, Reg>,
    /// Index of the expression being lowered, for error messages.
    index: usize,
    kinds: Vec<Kind>,
    consts: Vec<f64>,
    const_of: FxHashMap<u64, Reg>,
    code: Vec<Instr>,
    /// Instruction (destination 0) → its value.
    numbering: FxHashMap<Instr, Reg>,
    /// Node address → value.
    memo: FxHashMap<usize, Reg>,
    /// Product node address → (value of its magnitude, is its coefficient negative).
    products: FxHashMap<usize, (Reg, bool)>,
    /// (value, n) → value of valueⁿ.
    powers: FxHashMap<(Reg, i64), Reg>,
    /// Node address → its value if it has no symbols.
    folded: FxHashMap<usize, Option<f64>>,
    trig: super::trig::TrigPlan,
    /// Argument value → (sin, cos) values.
    sin_cos: FxHashMap<Reg, (Reg, Reg)>,
}

impl Lowerer {
    fn new_temp(&mut self) -> Reg {
        let v = Reg::try_from(self.kinds.len()).expect("more than 2^32 values");
        self.kinds.push(Kind::Temp);
        v
    }

    /// The value of `ins` (written with destination 0), emitted unless already computed.
    fn emit(&mut self, ins: Instr) -> Reg {
        let key = match ins {
            Instr::Add(d, a, b) => Instr::Add(d, a.min(b), a.max(b)),
            Instr::Mul(d, a, b) => Instr::Mul(d, a.min(b), a.max(b)),
            other => other,
        };
        if let Some(&v) = self.numbering.get(&key) {
            return v;
        }
        let v = self.new_temp();
        self.code.push(key.with_destination(v));
        self.numbering.insert(key, v);
        v
    }

    fn constant(&mut self, c: f64) -> Reg {
        if let Some(&v) = self.const_of.get(&c.to_bits()) {
            return v;
        }
        let k = u32::try_from(self.consts.len()).expect("more than 2^32 constants");
        let v = Reg::try_from(self.kinds.len()).expect("more than 2^32 values");
        self.kinds.push(Kind::Const(k));
        self.consts.push(c);
        self.const_of.insert(c.to_bits(), v);
        v
    }

    /// The value of `e` if it contains no symbol, computed as [`crate::eval()`] does.
    fn fold(&mut self, e: &Expr) -> Option<f64> {
        if let Some(v) = self.folded.get(&e.addr()) {
            return *v;
        }
        let v = self.fold_node(e);
        self.folded.insert(e.addr(), v);
        v
    }

    fn fold_node(&mut self, e: &Expr) -> Option<f64> {
        Some(match e.node() {
            Node::Num(r) => r.to_f64(),
            Node::Pi => PI,
            Node::Sym(_) => return None,
            Node::Add(xs) => {
                let mut acc = 0.0;
                for x in xs.iter() {
                    acc += self.fold(x)?;
                }
                acc
            }
            Node::Mul(xs) => {
                let mut acc = 1.0;
                for x in xs.iter() {
                    acc *= self.fold(x)?;
                }
                acc
            }
            Node::Pow(b, p) => {
                let bv = self.fold(b)?;
                match p.as_num().and_then(Rational::to_i64) {
                    Some(n) if n.unsigned_abs() <= i32::MAX as u64 => bv.powi(n as i32),
                    _ => bv.powf(self.fold(p)?),
                }
            }
            Node::Call(f, xs) => {
                let mut args = [0.0; 2];
                for (i, x) in xs.iter().enumerate() {
                    args[i] = self.fold(x)?;
                }
                f.apply(&args[..xs.len()])
            }
        })
    }

    /// The value of `e`.
    fn value(&mut self, e: &Expr) -> Result<Reg, CompileError> {
        if let Some(&v) = self.memo.get(&e.addr()) {
            return Ok(v);
        }
        let v = if let Some(c) = self.fold(e) {
            self.constant(c)
        } else {
            match e.node() {
                Node::Num(r) => self.constant(r.to_f64()),
                Node::Pi => self.constant(PI),
                Node::Sym(s) => {
                    *self
                        .input_of
                        .get(s)
                        .ok_or_else(|| CompileError::UnboundSymbol {
                            symbol: s.name().to_string(),
                            index: self.index,
                        })?
                }
                Node::Add(xs) => self.sum(xs)?,
                Node::Mul(xs) => self.signed_product(e, xs)?,
                Node::Pow(_, p) if p.as_num().is_some() => {
                    self.signed_product(e, std::slice::from_ref(e))?
                }
                Node::Pow(b, p) => {
                    let (b, p) = (self.value(b)?, self.value(p)?);
                    self.emit(Instr::Pow(0, b, p))
                }
                Node::Call(f, args) => self.call(*f, args)?,
            }
        };
        self.memo.insert(e.addr(), v);
        Ok(v)
    }

    /// (magnitude, negative) of a term of a sum: a product with a negative coefficient
    /// gives its magnitude, to be subtracted.
    fn term(&mut self, t: &Expr) -> Result<(Reg, bool), CompileError> {
        match t.node() {
            Node::Mul(xs) => self.product(t, xs),
            _ => Ok((self.value(t)?, false)),
        }
    }

    fn sum(&mut self, terms: &[Expr]) -> Result<Reg, CompileError> {
        let (v, negative) = self.signed_sum(terms)?;
        Ok(if negative {
            self.emit(Instr::Neg(0, v))
        } else {
            v
        })
    }

    /// (value, false) of the sum of `terms`, or (magnitude, true) for a sum of only
    /// negative terms, whose negation a product or an enclosing sum takes over.
    fn signed_sum(&mut self, terms: &[Expr]) -> Result<(Reg, bool), CompileError> {
        let mut c = 0.0;
        let (mut pos, mut neg) = (Vec::new(), Vec::new());
        for t in terms {
            if let Some(k) = self.fold(t) {
                c += k;
                continue;
            }
            let (v, negative) = self.term(t)?;
            if negative { neg.push(v) } else { pos.push(v) }
        }
        if c != 0.0 {
            // The constant starts the chain, so that every product term can fuse.
            let k = self.constant(c);
            pos.insert(0, k);
        }
        let Some((&first, rest)) = pos.split_first() else {
            let Some(total) = self.chain(&neg, |a, b| Instr::Add(0, a, b)) else {
                return Ok((self.constant(c), false));
            };
            return Ok((total, true));
        };
        let mut acc = first;
        for &p in rest {
            acc = self.emit(Instr::Add(0, acc, p));
        }
        for &n in &neg {
            acc = self.emit(Instr::Sub(0, acc, n));
        }
        Ok((acc, false))
    }

    /// Left-to-right chain of a binary operation; `None` for no operands.
    fn chain(&mut self, xs: &[Reg], op: impl Fn(Reg, Reg) -> Instr) -> Option<Reg> {
        let (&first, rest) = xs.split_first()?;
        let mut acc = first;
        for &x in rest {
            acc = self.emit(op(acc, x));
        }
        Some(acc)
    }

    fn signed_product(&mut self, node: &Expr, factors: &[Expr]) -> Result<Reg, CompileError> {
        let (m, negative) = self.product(node, factors)?;
        Ok(if negative {
            self.emit(Instr::Neg(0, m))
        } else {
            m
        })
    }

    /// (|c|·Π numerator / Π denominator, c < 0) for the product `node` of `factors`.
    fn product(&mut self, node: &Expr, factors: &[Expr]) -> Result<(Reg, bool), CompileError> {
        if let Some(&r) = self.products.get(&node.addr()) {
            return Ok(r);
        }
        let mut c = 1.0;
        let mut flipped = false;
        let (mut num, mut den) = (Vec::new(), Vec::new());
        for f in factors {
            if let Some(k) = self.fold(f) {
                c *= k;
                continue;
            }
            if let Node::Add(ts) = f.node() {
                // (−s)·rest = −(s·rest) exactly: the product carries the sign.
                let (v, negative) = self.signed_sum(ts)?;
                flipped ^= negative;
                num.push(v);
                continue;
            }
            if let Node::Pow(b, p) = f.node() {
                if let Some(r) = p.as_num() {
                    let twice = r * &Rational::int(2);
                    if r.is_negative() && twice.is_integer() {
                        den.push(self.power(b, &-r)?);
                    } else {
                        num.push(self.power(b, r)?);
                    }
                    continue;
                }
            }
            num.push(self.value(f)?);
        }
        let negative = (c < 0.0) ^ flipped;
        let m = c.abs();
        let mul = |a, b| Instr::Mul(0, a, b);
        let mut n = self.chain(&num, mul);
        if m != 1.0 {
            if let Some(p) = n {
                let k = self.constant(m);
                n = Some(self.emit(Instr::Mul(0, k, p)));
            }
        }
        let d = self.chain(&den, mul);
        let v = match (n, d) {
            (Some(n), Some(d)) => self.emit(Instr::Div(0, n, d)),
            (Some(n), None) => n,
            (None, Some(d)) => {
                let k = self.constant(m);
                self.emit(Instr::Div(0, k, d))
            }
            (None, None) => self.constant(m),
        };
        self.products.insert(node.addr(), (v, negative));
        Ok((v, negative))
    }

    /// The value of bᵉ for a rational e.
    fn power(&mut self, b: &Expr, e: &Rational) -> Result<Reg, CompileError> {
        let v = self.value(b)?;
        if let Some(n) = e.to_i64().filter(|_| e.is_integer()) {
            return Ok(self.int_power(v, n));
        }
        let twice = e * &Rational::int(2);
        if let Some(k) = twice.to_i64().filter(|&k| twice.is_integer() && k > 0) {
            let s = self.emit(Instr::Sqrt(0, v));
            return Ok(if k == 1 {
                s
            } else {
                let p = self.int_power(v, (k - 1) / 2);
                self.emit(Instr::Mul(0, p, s))
            });
        }
        let k = self.constant(e.to_f64());
        Ok(self.emit(Instr::Pow(0, v, k)))
    }

    /// The value of vⁿ: by squaring and multiplication for small n.
    fn int_power(&mut self, v: Reg, n: i64) -> Reg {
        match n {
            0 => return self.constant(1.0),
            1 => return v,
            _ => {}
        }
        if let Some(&p) = self.powers.get(&(v, n)) {
            return p;
        }
        let p = if n < 0 {
            let one = self.constant(1.0);
            match n.checked_neg() {
                Some(m) => {
                    let q = self.int_power(v, m);
                    self.emit(Instr::Div(0, one, q))
                }
                None => {
                    let k = self.constant(n as f64);
                    self.emit(Instr::Pow(0, v, k))
                }
            }
        } else if n > MAX_UNROLLED_POWER {
            match i32::try_from(n) {
                Ok(n) => self.emit(Instr::Powi(0, v, n)),
                Err(_) => {
                    let k = self.constant(n as f64);
                    self.emit(Instr::Pow(0, v, k))
                }
            }
        } else if n % 2 == 0 {
            let h = self.int_power(v, n / 2);
            self.emit(Instr::Square(0, h))
        } else {
            let q = self.int_power(v, n - 1);
            self.emit(Instr::Mul(0, q, v))
        };
        self.powers.insert((v, n), p);
        p
    }

    /// The (sin, cos) values of `a` from one `sin_cos`.
    fn sin_cos_of(&mut self, a: Reg) -> (Reg, Reg) {
        if let Some(&sc) = self.sin_cos.get(&a) {
            return sc;
        }
        let (s, c) = (self.new_temp(), self.new_temp());
        self.code.push(Instr::SinCos(s, c, a));
        self.sin_cos.insert(a, (s, c));
        (s, c)
    }

    /// (sin, cos) of p + q by angle addition; only the parts `f` needs are emitted
    /// (the other is returned as the same register, unused).
    fn angle_sum(&mut self, f: Func, p: &Expr, q: &Expr) -> Result<(Reg, Reg), CompileError> {
        let (pv, qv) = (self.value(p)?, self.value(q)?);
        let (sp, cp) = self.sin_cos_of(pv);
        let (sq, cq) = self.sin_cos_of(qv);
        let sin = |l: &mut Self| {
            let (u, v) = (l.emit(Instr::Mul(0, sp, cq)), l.emit(Instr::Mul(0, cp, sq)));
            l.emit(Instr::Add(0, u, v))
        };
        let cos = |l: &mut Self| {
            let (u, v) = (l.emit(Instr::Mul(0, cp, cq)), l.emit(Instr::Mul(0, sp, sq)));
            l.emit(Instr::Sub(0, u, v))
        };
        Ok(match f {
            Func::Sin => {
                let s = sin(self);
                (s, s)
            }
            Func::Cos => {
                let c = cos(self);
                (c, c)
            }
            _ => (sin(self), cos(self)),
        })
    }

    fn call(&mut self, f: Func, args: &[Expr]) -> Result<Reg, CompileError> {
        let x = args[0].addr();
        if matches!(f, Func::Sin | Func::Cos | Func::Tan) {
            let sc = if let Some((p, q)) = self.trig.angle_sums.get(&x).cloned() {
                Some(self.angle_sum(f, &p, &q)?)
            } else if self.trig.paired.contains(&x) {
                let a = self.value(&args[0])?;
                Some(self.sin_cos_of(a))
            } else {
                None
            };
            if let Some((s, c)) = sc {
                return Ok(match f {
                    Func::Sin => s,
                    Func::Cos => c,
                    _ => self.emit(Instr::Div(0, s, c)),
                });
            }
        }
        let a = self.value(&args[0])?;
        let ins = match f {
            Func::Sin => Instr::Sin(0, a),
            Func::Cos => Instr::Cos(0, a),
            Func::Tan => Instr::Tan(0, a),
            Func::Exp => Instr::Exp(0, a),
            Func::Ln => Instr::Ln(0, a),
            Func::Sqrt => Instr::Sqrt(0, a),
            Func::Abs => Instr::Abs(0, a),
            Func::Sign => Instr::Sign(0, a),
            Func::Tanh => Instr::Tanh(0, a),
            Func::Asin => Instr::Asin(0, a),
            Func::Acos => Instr::Acos(0, a),
            Func::Atan2 => {
                let x = self.value(&args[1])?;
                Instr::Atan2(0, a, x)
            }
        };
        Ok(self.emit(ins))
    }
}

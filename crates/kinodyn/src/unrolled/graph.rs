//! The recorded trace: an expression DAG of f64 operations with constant folding and
//! hash-consing, built by running an algorithm on [`Var`] numbers.
//!
//! Each node is one IEEE operation (+, −, ×, ÷, negation, sin, cos) on inputs,
//! constants or earlier nodes, so the nodes are in an evaluation order. While
//! recording, operations on constants are computed (in f64, as the algorithm would),
//! x + 0, x − 0, x·1, x/1 and 0 − x, x·(−1) are x and −x, x·0 and 0/x are 0, x − x
//! is 0, and negations move outwards ((−a)·b = −(a·b), a + (−b) = a − b, −(a − b) =
//! b − a), so that they cancel; all of these are exact in IEEE arithmetic for finite
//! operands. An operation already recorded on the same operands (either order for
//! + and ×) is the same node.

use rustc_hash::FxHashMap;
use std::cell::RefCell;
use std::ops::{Add, Div, Mul, Neg, Sub};

/// A value of the trace: a constant, or node `k`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Value {
    /// A number known while recording.
    Const(f64),
    /// The result of node k.
    Node(u32),
}

impl Value {
    fn key(self) -> Key {
        match self {
            Value::Const(c) => Key::Const(c.to_bits()),
            Value::Node(k) => Key::Node(k),
        }
    }

    /// Is this the constant `c`?
    pub fn is(self, c: f64) -> bool {
        matches!(self, Value::Const(x) if x == c)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
enum Key {
    Const(u64),
    Node(u32),
}

/// One operation of the trace.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Op {
    /// Input k of the traced function.
    Input(u32),
    /// a + b
    Add(Value, Value),
    /// a − b
    Sub(Value, Value),
    /// a · b
    Mul(Value, Value),
    /// a / b
    Div(Value, Value),
    /// −a
    Neg(Value),
    /// sin a
    Sin(Value),
    /// cos a
    Cos(Value),
}

impl Op {
    fn key(self) -> (u8, Key, Key) {
        let none = Key::Node(u32::MAX);
        match self {
            Op::Input(k) => (0, Key::Node(k), none),
            Op::Add(a, b) => (1, a.key(), b.key()),
            Op::Sub(a, b) => (2, a.key(), b.key()),
            Op::Mul(a, b) => (3, a.key(), b.key()),
            Op::Div(a, b) => (4, a.key(), b.key()),
            Op::Neg(a) => (5, a.key(), none),
            Op::Sin(a) => (6, a.key(), none),
            Op::Cos(a) => (7, a.key(), none),
        }
    }

    /// The operands.
    pub fn operands(self) -> ([Value; 2], usize) {
        let z = Value::Const(0.0);
        match self {
            Op::Input(_) => ([z, z], 0),
            Op::Add(a, b) | Op::Sub(a, b) | Op::Mul(a, b) | Op::Div(a, b) => ([a, b], 2),
            Op::Neg(a) | Op::Sin(a) | Op::Cos(a) => ([a, z], 1),
        }
    }
}

/// The order of commutative operands in a node: constants first, then by node index.
fn ordered(a: Value, b: Value) -> (Value, Value) {
    let rank = |v: Value| match v {
        Value::Const(_) => (0, 0),
        Value::Node(k) => (1, k),
    };
    if rank(a) <= rank(b) { (a, b) } else { (b, a) }
}

/// The trace: nodes in evaluation order.
#[derive(Debug, Default, Clone)]
pub struct Graph {
    nodes: RefCell<Vec<Op>>,
    index: RefCell<FxHashMap<(u8, Key, Key), u32>>,
}

impl Graph {
    /// An empty trace.
    pub fn new() -> Self {
        Graph::default()
    }

    /// The nodes, in evaluation order.
    pub fn nodes(&self) -> Vec<Op> {
        self.nodes.borrow().clone()
    }

    /// The number of nodes.
    pub fn len(&self) -> usize {
        self.nodes.borrow().len()
    }

    /// Whether nothing has been recorded.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The operation of node `k`.
    pub fn op(&self, k: u32) -> Op {
        self.nodes.borrow()[k as usize]
    }

    /// The recorded `op`, or the node already recording it.
    fn node(&self, op: Op) -> Value {
        let key = op.key();
        if let Some(&k) = self.index.borrow().get(&key) {
            return Value::Node(k);
        }
        let mut nodes = self.nodes.borrow_mut();
        let k = u32::try_from(nodes.len()).expect("more than 2^32 nodes");
        nodes.push(op);
        self.index.borrow_mut().insert(key, k);
        Value::Node(k)
    }

    /// Input `k` of the traced function.
    pub fn input(&self, k: u32) -> Value {
        self.node(Op::Input(k))
    }

    /// `a` is −x: x.
    fn negated(&self, a: Value) -> Option<Value> {
        match a {
            Value::Node(k) => match self.op(k) {
                Op::Neg(x) => Some(x),
                _ => None,
            },
            Value::Const(_) => None,
        }
    }

    /// a + b.
    pub fn add(&self, a: Value, b: Value) -> Value {
        use Value::Const;
        match (a, b) {
            (Const(x), Const(y)) => Const(x + y),
            (Const(z), y) | (y, Const(z)) if z == 0.0 => y,
            (x, Const(c)) | (Const(c), x) if c < 0.0 => self.sub(x, Const(-c)),
            _ => match (self.negated(a), self.negated(b)) {
                (Some(x), Some(y)) => {
                    let s = self.add(x, y);
                    self.neg(s)
                }
                (None, Some(y)) => self.sub(a, y),
                (Some(x), None) => self.sub(b, x),
                (None, None) => {
                    let (a, b) = ordered(a, b);
                    self.node(Op::Add(a, b))
                }
            },
        }
    }

    /// a − b.
    pub fn sub(&self, a: Value, b: Value) -> Value {
        use Value::Const;
        match (a, b) {
            (Const(x), Const(y)) => Const(x - y),
            (x, Const(0.0)) => x,
            (Const(0.0), y) => self.neg(y),
            (x, y) if x == y => Const(0.0),
            (x, Const(c)) if c < 0.0 => self.add(x, Const(-c)),
            _ => match (self.negated(a), self.negated(b)) {
                (_, Some(y)) => self.add(a, y),
                (Some(x), None) => {
                    let s = self.add(x, b);
                    self.neg(s)
                }
                (None, None) => self.node(Op::Sub(a, b)),
            },
        }
    }

    /// a · b.
    pub fn mul(&self, a: Value, b: Value) -> Value {
        use Value::Const;
        match (a, b) {
            (Const(x), Const(y)) => Const(x * y),
            (Const(z), _) | (_, Const(z)) if z == 0.0 => Const(0.0),
            (Const(o), y) | (y, Const(o)) if o == 1.0 => y,
            (Const(c), y) | (y, Const(c)) if c < 0.0 => {
                let p = self.mul(Const(-c), y);
                self.neg(p)
            }
            _ => match (self.negated(a), self.negated(b)) {
                (Some(x), Some(y)) => self.mul(x, y),
                (Some(x), None) => {
                    let p = self.mul(x, b);
                    self.neg(p)
                }
                (None, Some(y)) => {
                    let p = self.mul(a, y);
                    self.neg(p)
                }
                (None, None) => {
                    let (a, b) = ordered(a, b);
                    self.node(Op::Mul(a, b))
                }
            },
        }
    }

    /// a / b.
    pub fn div(&self, a: Value, b: Value) -> Value {
        use Value::Const;
        match (a, b) {
            (Const(x), Const(y)) => Const(x / y),
            (Const(0.0), _) => Const(0.0),
            (x, Const(1.0)) => x,
            (Const(c), y) if c < 0.0 => {
                let q = self.div(Const(-c), y);
                self.neg(q)
            }
            (x, Const(c)) if c < 0.0 => {
                let q = self.div(x, Const(-c));
                self.neg(q)
            }
            _ => match (self.negated(a), self.negated(b)) {
                (Some(x), Some(y)) => self.div(x, y),
                (Some(x), None) => {
                    let q = self.div(x, b);
                    self.neg(q)
                }
                (None, Some(y)) => {
                    let q = self.div(a, y);
                    self.neg(q)
                }
                (None, None) => self.node(Op::Div(a, b)),
            },
        }
    }

    /// −a.
    pub fn neg(&self, a: Value) -> Value {
        match a {
            Value::Const(c) => Value::Const(-c),
            Value::Node(k) => match self.op(k) {
                Op::Neg(x) => x,
                Op::Sub(x, y) => self.sub(y, x),
                _ => self.node(Op::Neg(a)),
            },
        }
    }

    /// sin a.
    pub fn sin(&self, a: Value) -> Value {
        match a {
            Value::Const(c) => Value::Const(c.sin()),
            _ => self.node(Op::Sin(a)),
        }
    }

    /// cos a.
    pub fn cos(&self, a: Value) -> Value {
        match a {
            Value::Const(c) => Value::Const(c.cos()),
            _ => self.node(Op::Cos(a)),
        }
    }

    /// The recording number of `v` in this trace.
    pub fn var(&self, v: Value) -> Var<'_> {
        Var {
            graph: self,
            value: v,
        }
    }

    /// The values of `outputs` at `inputs` (in f64, node by node; sin and cos from
    /// the standard library).
    ///
    /// # Panics
    /// If an input node's index is not below `inputs.len()` (programmer misuse).
    pub fn eval(&self, outputs: &[Value], inputs: &[f64]) -> Vec<f64> {
        let nodes = self.nodes.borrow();
        let mut x = vec![0.0; nodes.len()];
        let get = |x: &[f64], v: Value| match v {
            Value::Const(c) => c,
            Value::Node(k) => x[k as usize],
        };
        for (k, op) in nodes.iter().enumerate() {
            x[k] = match *op {
                Op::Input(i) => inputs[i as usize],
                Op::Add(a, b) => get(&x, a) + get(&x, b),
                Op::Sub(a, b) => get(&x, a) - get(&x, b),
                Op::Mul(a, b) => get(&x, a) * get(&x, b),
                Op::Div(a, b) => get(&x, a) / get(&x, b),
                Op::Neg(a) => -get(&x, a),
                Op::Sin(a) => get(&x, a).sin(),
                Op::Cos(a) => get(&x, a).cos(),
            };
        }
        outputs.iter().map(|&v| get(&x, v)).collect()
    }

    /// Which nodes `outputs` read, directly or through other nodes.
    pub fn reachable(&self, outputs: &[Value]) -> Vec<bool> {
        let nodes = self.nodes.borrow();
        let mut live = vec![false; nodes.len()];
        for v in outputs {
            if let Value::Node(k) = v {
                live[*k as usize] = true;
            }
        }
        for k in (0..nodes.len()).rev() {
            if live[k] {
                let (ops, n) = nodes[k].operands();
                for v in &ops[..n] {
                    if let Value::Node(j) = v {
                        live[*j as usize] = true;
                    }
                }
            }
        }
        live
    }
}

/// A number that records its operations in a [`Graph`].
#[derive(Debug, Clone, Copy)]
pub struct Var<'g> {
    graph: &'g Graph,
    /// What it is in the graph.
    pub value: Value,
}

macro_rules! binary {
    ($tr:ident, $f:ident) => {
        impl<'g> $tr for Var<'g> {
            type Output = Var<'g>;
            fn $f(self, b: Var<'g>) -> Var<'g> {
                self.graph.var(self.graph.$f(self.value, b.value))
            }
        }
    };
}
binary!(Add, add);
binary!(Sub, sub);
binary!(Mul, mul);
binary!(Div, div);

impl<'g> Neg for Var<'g> {
    type Output = Var<'g>;
    fn neg(self) -> Var<'g> {
        self.graph.var(self.graph.neg(self.value))
    }
}

impl super::real::Real for Var<'_> {
    fn sin_cos(self) -> (Self, Self) {
        let g = self.graph;
        (g.var(g.sin(self.value)), g.var(g.cos(self.value)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn folding_keeps_the_value_and_drops_the_trivial_operations() {
        let g = Graph::new();
        let (x, y) = (g.input(0), g.input(1));
        let one = Value::Const(1.0);
        assert_eq!(g.mul(x, one), x);
        assert_eq!(g.add(Value::Const(0.0), x), x);
        assert_eq!(g.sub(x, x), Value::Const(0.0));
        let nx = g.neg(x);
        // (−x)·y + x·y = 0 through the negation moving out.
        let p = g.mul(nx, y);
        let q = g.mul(y, x);
        assert_eq!(g.add(p, q), Value::Const(0.0));
        assert_eq!(g.neg(g.neg(x)), x);
        let e = g.sub(g.mul(Value::Const(-2.0), x), g.div(y, Value::Const(-4.0)));
        let v = g.eval(&[e], &[0.3, 1.7])[0];
        assert_eq!(v, -2.0 * 0.3 - 1.7 / -4.0);
    }
}

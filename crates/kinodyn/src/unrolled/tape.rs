//! A recorded trace as a [`Tape`] of `kinodyn_sym`, node by node
//! ([`TapeBuilder`]): the interpreter (and whatever else runs tapes) evaluates the
//! unrolled algorithms with their sharing and folding kept.

use super::graph::{Graph, Op, Value};
use kinodyn_sym::Tape;
use kinodyn_sym::compile::{Instr, Reg, TapeBuilder};

/// The tape computing `outputs` from the graph's `n_inputs` inputs.
pub(super) fn tape(graph: &Graph, outputs: &[Value], n_inputs: usize) -> Tape {
    let live = graph.reachable(outputs);
    let nodes = graph.nodes();
    let mut b = TapeBuilder::new(n_inputs);
    let mut reg: Vec<Reg> = vec![0; nodes.len()];
    let value = |b: &mut TapeBuilder, reg: &[Reg], v: Value| match v {
        Value::Const(c) => b.constant(c),
        Value::Node(k) => reg[k as usize],
    };
    for (k, op) in nodes.iter().enumerate() {
        if !live[k] {
            continue;
        }
        reg[k] = match *op {
            Op::Input(i) => b.input(i as usize),
            Op::Add(x, y) => {
                let (x, y) = (value(&mut b, &reg, x), value(&mut b, &reg, y));
                b.push(Instr::Add(0, x, y))
            }
            Op::Sub(x, y) => {
                let (x, y) = (value(&mut b, &reg, x), value(&mut b, &reg, y));
                b.push(Instr::Sub(0, x, y))
            }
            Op::Mul(x, y) => {
                let (x, y) = (value(&mut b, &reg, x), value(&mut b, &reg, y));
                b.push(Instr::Mul(0, x, y))
            }
            Op::Div(x, y) => {
                let (x, y) = (value(&mut b, &reg, x), value(&mut b, &reg, y));
                b.push(Instr::Div(0, x, y))
            }
            Op::Neg(x) => {
                let x = value(&mut b, &reg, x);
                b.push(Instr::Neg(0, x))
            }
            Op::Sin(x) => {
                let x = value(&mut b, &reg, x);
                b.sin_cos(x).0
            }
            Op::Cos(x) => {
                let x = value(&mut b, &reg, x);
                b.sin_cos(x).1
            }
        };
    }
    let outs: Vec<Reg> = outputs.iter().map(|&v| value(&mut b, &reg, v)).collect();
    b.finish(&outs)
}

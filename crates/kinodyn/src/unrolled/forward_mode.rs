//! Forward-mode differentiation of a recorded trace: every node carries its
//! tangent, a + Σⱼ a′ⱼεⱼ with εⱼεₖ = 0 (dual numbers with one ε per input), by the
//! chain rule, (a ± b)′ = a′ ± b′, (ab)′ = a′b + ab′, (a/b)′ = (a′ − (a/b)b′)/b,
//! (sin a)′ = cos a · a′, (cos a)′ = −sin a · a′. The tangents are recorded in the
//! same trace (folded and shared like the values: a tangent entry that is a
//! constant zero costs nothing), so the derivatives compile to straight-line code
//! and tapes as the values do.

use super::graph::{Graph, Op, Value};

/// ∂outputsᵢ/∂inputⱼ for j < `n_inputs`, recorded in `graph`: row i of the result
/// is output i's gradient.
pub(super) fn jacobian(graph: &Graph, outputs: &[Value], n_inputs: usize) -> Vec<Vec<Value>> {
    let zero = Value::Const(0.0);
    let live = graph.reachable(outputs);
    let nodes = graph.nodes();
    let mut tangent: Vec<Vec<Value>> = vec![Vec::new(); nodes.len()];
    let of = |tangent: &[Vec<Value>], v: Value, j: usize| match v {
        Value::Const(_) => zero,
        Value::Node(k) => tangent[k as usize].get(j).copied().unwrap_or(zero),
    };
    for (k, op) in nodes.iter().enumerate() {
        if !live[k] {
            continue;
        }
        let this = Value::Node(u32::try_from(k).expect("node index"));
        let t: Vec<Value> = (0..n_inputs)
            .map(|j| match *op {
                Op::Input(i) => Value::Const(f64::from(u8::from(i as usize == j))),
                Op::Add(a, b) => graph.add(of(&tangent, a, j), of(&tangent, b, j)),
                Op::Sub(a, b) => graph.sub(of(&tangent, a, j), of(&tangent, b, j)),
                Op::Mul(a, b) => {
                    let l = graph.mul(of(&tangent, a, j), b);
                    let r = graph.mul(a, of(&tangent, b, j));
                    graph.add(l, r)
                }
                Op::Div(a, b) => {
                    let db = graph.mul(this, of(&tangent, b, j));
                    let num = graph.sub(of(&tangent, a, j), db);
                    graph.div(num, b)
                }
                Op::Neg(a) => graph.neg(of(&tangent, a, j)),
                Op::Sin(a) => graph.mul(graph.cos(a), of(&tangent, a, j)),
                Op::Cos(a) => {
                    let p = graph.mul(graph.sin(a), of(&tangent, a, j));
                    graph.neg(p)
                }
            })
            .collect();
        tangent[k] = t;
    }
    outputs
        .iter()
        .map(|&o| (0..n_inputs).map(|j| of(&tangent, o, j)).collect())
        .collect()
}

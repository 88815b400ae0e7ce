//! Property tests: tapes of random expression trees against the tree evaluator.

use kinodyn_sym::compile::{Instr, compile_jacobian, compile_with_jacobian};
use kinodyn_sym::{Expr, Func, Node, Rational, Symbol, compile, eval};
use proptest::prelude::*;

const NAMES: [&str; 3] = ["x", "y", "z"];

fn syms() -> Vec<Symbol> {
    NAMES.iter().map(|n| Symbol::new(n)).collect()
}

/// Random expressions whose value is finite and smooth for x, y, z ∈ [−2, 2]:
/// divisions, logarithms and square roots only of quantities bounded away from 0,
/// inverse trigonometric functions only of |·| < 1, sign only of a symbol.
fn expr() -> impl Strategy<Value = Expr> {
    let leaf = prop_oneof![
        (0..3usize).prop_map(|i| Expr::sym(NAMES[i])),
        (-4i64..5).prop_map(Expr::int),
        (-5i64..6, 1i64..4).prop_map(|(n, d)| Expr::num(Rational::new(n, d))),
        Just(Expr::pi()),
    ];
    leaf.prop_recursive(4, 40, 3, |inner| {
        prop_oneof![
            prop::collection::vec(inner.clone(), 2..4).prop_map(Expr::add_all),
            prop::collection::vec(inner.clone(), 2..4).prop_map(Expr::mul_all),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| a - b),
            inner.clone().prop_map(|a| -a),
            (inner.clone(), inner.clone()).prop_map(|(a, b)| a / (Expr::int(2) + b.sin())),
            (inner.clone(), -3i64..5).prop_map(|(a, n)| (Expr::int(2) + a.cos()).powi(n)),
            (inner.clone(), 0..4i64).prop_map(|(a, n)| a.powi(n)),
            (inner.clone(), -3i64..4).prop_map(|(a, k)| Expr::pow(
                Expr::int(1) + a.powi(2),
                Expr::num(Rational::new(k, 2))
            )),
            inner.clone().prop_map(|a| a.sin()),
            inner.clone().prop_map(|a| a.cos()),
            inner.clone().prop_map(|a| a.sin() * a.cos()),
            (inner.clone(), inner.clone(), 0..4usize).prop_map(|(a, b, k)| {
                // Angle sums beside sines and cosines of their parts.
                let parts = [a.sin(), a.cos(), b.sin(), b.cos()];
                let sum = &a + &b;
                parts[k].clone() * (&parts[(k + 2) % 4] + sum.sin()) + sum.cos()
            }),
            inner
                .clone()
                .prop_map(|a| Expr::call(Func::Tanh, vec![a]).tan()),
            inner
                .clone()
                .prop_map(|a| Expr::call(Func::Tanh, vec![a]).exp()),
            inner.clone().prop_map(|a| (Expr::int(1) + a.powi(2)).ln()),
            inner
                .clone()
                .prop_map(|a| (Expr::int(1) + a.powi(2)).sqrt()),
            inner.clone().prop_map(|a| Expr::call(Func::Abs, vec![a])),
            (inner.clone(), 0..3usize)
                .prop_map(|(a, i)| a * Expr::call(Func::Sign, vec![Expr::sym(NAMES[i])])),
            inner.clone().prop_map(|a| Expr::call(
                Func::Asin,
                vec![Expr::call(Func::Tanh, vec![a]) / Expr::int(2)]
            )),
            inner.clone().prop_map(|a| Expr::call(
                Func::Acos,
                vec![Expr::call(Func::Tanh, vec![a]) / Expr::int(2)]
            )),
            (inner.clone(), inner.clone())
                .prop_map(|(a, b)| Expr::call(Func::Atan2, vec![a, Expr::int(3) + b.sin()])),
            (inner.clone(), inner).prop_map(|(a, b)| Expr::pow(Expr::int(2) + a.sin(), b.sin())),
        ]
    })
}

fn point() -> impl Strategy<Value = [f64; 3]> {
    [-2.0..2.0f64, -2.0..2.0f64, -2.0..2.0f64]
}

fn tree(e: &Expr, x: &[f64; 3]) -> f64 {
    eval(e, &[("x", x[0]), ("y", x[1]), ("z", x[2])]).unwrap()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(1.0)
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 192, ..ProptestConfig::default() })]

    #[test]
    fn tape_equals_tree(es in prop::collection::vec(expr(), 1..4), x in point()) {
        let tape = compile(&es, &syms()).unwrap();
        let out = tape.eval_vec(&x);
        for (e, o) in es.iter().zip(&out) {
            let want = tree(e, &x);
            prop_assert!(close(*o, want, 1e-12), "tape {o} vs tree {want} for {e}\n{tape}");
        }
    }

    #[test]
    fn batch_equals_single(es in prop::collection::vec(expr(), 1..3), xs in prop::collection::vec(point(), 0..5)) {
        let tape = compile(&es, &syms()).unwrap();
        let flat: Vec<f64> = xs.iter().flatten().copied().collect();
        let mut outs = vec![0.0; xs.len() * es.len()];
        let mut ws = tape.workspace();
        tape.eval_batch(&flat, &mut outs, &mut ws);
        for (p, x) in xs.iter().enumerate() {
            let single = tape.eval_vec(x);
            prop_assert_eq!(&outs[p * es.len()..(p + 1) * es.len()], &single[..]);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// Two angles computed before their sines and cosines (as outputs): the two
    /// `sin_cos` run as one two-lane `SinCos2`, and the tape still equals the tree.
    #[test]
    fn paired_sin_cos_equal_the_tree(a in expr(), c in expr(), x in point()) {
        // A two-term sum may be planned by angle addition instead of a call.
        prop_assume!(!a.symbols().is_empty() && !matches!(a.node(), Node::Add(ts) if ts.len() == 2));
        let y = Expr::sym("y");
        let b = &a + &y * &y + Expr::int(1);
        let es = [
            a.clone(),
            b.clone(),
            a.sin() * b.cos() + a.cos() * b.sin() * (Expr::int(2) + c.powi(2)),
        ];
        let tape = compile(&es, &syms()).unwrap();
        let pairs = tape.instructions().iter().filter(|i| matches!(i, Instr::SinCos2(..))).count();
        prop_assert!(pairs >= 1, "no SinCos2 in\n{tape}");
        let out = tape.eval_vec(&x);
        for (e, o) in es.iter().zip(&out) {
            let want = tree(e, &x);
            prop_assert!(close(*o, want, 1e-12), "tape {o} vs tree {want} for {e}\n{tape}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    /// ∂eᵢ/∂xⱼ from the tape against central differences of the tree, h = 1e-5
    /// (truncation ~h²·f‴, rounding ~ε/h). Points avoid |xⱼ| < 2h where sign and
    /// abs of a symbol could jump.
    #[test]
    fn jacobian_tape_equals_finite_differences(es in prop::collection::vec(expr(), 1..3), x in point()) {
        prop_assume!(x.iter().all(|v| v.abs() > 1e-3));
        let vars = syms();
        let jac = compile_jacobian(&es, &vars, &vars).unwrap();
        let both = compile_with_jacobian(&es, &vars, &vars).unwrap();
        let j = jac.eval_vec(&x);
        let vj = both.eval_vec(&x);
        let h = 1e-5;
        for (i, e) in es.iter().enumerate() {
            prop_assert!(close(vj[i], tree(e, &x), 1e-12));
            for k in 0..3 {
                let central = |h: f64| {
                    let (mut xp, mut xm) = (x, x);
                    xp[k] += h;
                    xm[k] -= h;
                    (tree(e, &xp) - tree(e, &xm)) / (2.0 * h)
                };
                let (fd, fd_half) = (central(h), central(h / 2.0));
                let got = j[i * 3 + k];
                prop_assert!(close(vj[es.len() + i * 3 + k], got, 1e-12));
                // Where halving h moves the difference quotient, the function varies too
                // fast here for h to resolve it: finite differences decide nothing.
                if !close(fd, fd_half, 1e-6) {
                    continue;
                }
                prop_assert!(close(got, fd_half, 1e-5), "∂/∂{}: tape {got} vs fd {fd_half} for {e}", NAMES[k]);
            }
        }
    }
}

//! Property tests of the normal form against evaluation at random points: it keeps
//! the value; value-preserving rewrites (half-angle, double-angle, expanded powers)
//! reach the same form; expressions that evaluate differently have different forms.

use kinodyn_sym::{Expr, Func, Node, Rational, equivalent, eval, normal};
use proptest::prelude::*;

fn leaf() -> impl Strategy<Value = Expr> {
    prop_oneof![
        3 => prop::sample::select(&["x", "y", "z"][..]).prop_map(Expr::sym),
        1 => (-4i64..=4, 1i64..=3).prop_map(|(n, d)| Expr::num(Rational::new(n, d))),
    ]
}

/// Linear combinations of the symbols, the arguments of sin and cos in mechanics.
fn angle() -> impl Strategy<Value = Expr> {
    prop::collection::vec(
        (-2i64..=2, prop::sample::select(&["x", "y", "z"][..])),
        1..3,
    )
    .prop_map(|terms| Expr::add_all(terms.into_iter().map(|(k, s)| Expr::int(k) * Expr::sym(s))))
}

/// Trigonometric polynomials, with quotients by positive polynomials when `quotients`.
fn expression(quotients: bool) -> impl Strategy<Value = Expr> {
    let base = prop_oneof![
        3 => leaf(),
        2 => angle().prop_map(|a| a.sin()),
        2 => angle().prop_map(|a| a.cos()),
    ];
    base.prop_recursive(3, 24, 2, move |inner| {
        let mut options = vec![
            (inner.clone(), inner.clone())
                .prop_map(|(a, b)| a + b)
                .boxed(),
            (inner.clone(), inner.clone())
                .prop_map(|(a, b)| a - b)
                .boxed(),
            (inner.clone(), inner.clone())
                .prop_map(|(a, b)| a * b)
                .boxed(),
            (inner.clone(), 2i64..=3)
                .prop_map(|(a, n)| a.powi(n))
                .boxed(),
        ];
        if quotients {
            options.push(
                (inner.clone(), inner.clone())
                    .prop_map(|(a, b)| a / (b.powi(2) + Expr::one()))
                    .boxed(),
            );
        }
        prop::strategy::Union::new(options)
    })
}

/// Rewrites that keep the value: sin u = 2 sin(u/2) cos(u/2), cos u = cos²(u/2) −
/// sin²(u/2), (Σ xᵢ)² = Σᵢ Σⱼ xᵢ xⱼ.
fn rewrite(e: &Expr) -> Expr {
    let half = Expr::num(Rational::new(1, 2));
    match e.node() {
        Node::Call(Func::Sin, a) => {
            let h = rewrite(&a[0]) * half;
            Expr::int(2) * h.sin() * h.cos()
        }
        Node::Call(Func::Cos, a) => {
            let h = rewrite(&a[0]) * half;
            h.cos().powi(2) - h.sin().powi(2)
        }
        Node::Pow(b, n) if n.as_num() == Some(&Rational::int(2)) => {
            let b = rewrite(b);
            match b.node() {
                Node::Add(xs) => {
                    Expr::add_all(xs.iter().flat_map(|u| xs.iter().map(move |v| u * v)))
                }
                _ => b.powi(2),
            }
        }
        Node::Pow(b, n) => Expr::pow(rewrite(b), n.clone()),
        Node::Add(xs) => Expr::add_all(xs.iter().map(rewrite)),
        Node::Mul(xs) => Expr::mul_all(xs.iter().map(rewrite)),
        Node::Call(f, xs) => Expr::call(*f, xs.iter().map(rewrite).collect()),
        _ => e.clone(),
    }
}

fn value(e: &Expr, p: [f64; 3]) -> f64 {
    eval(e, &[("x", p[0]), ("y", p[1]), ("z", p[2])]).expect("x, y, z bound")
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(128))]

    #[test]
    fn normal_form_keeps_the_value(e in expression(true), p in prop::array::uniform3(-2.0f64..2.0)) {
        let n = normal(&e);
        prop_assert!(close(value(&e, p), value(&n, p)), "{e} -> {n}");
    }

    #[test]
    fn value_preserving_rewrites_reach_the_same_form(e in expression(false)) {
        let r = rewrite(&e);
        prop_assert_eq!(normal(&r), normal(&e), "{} rewritten as {}", e, r);
    }

    #[test]
    fn value_preserving_rewrites_are_equivalent_with_quotients(e in expression(true)) {
        prop_assert!(equivalent(&rewrite(&e), &e), "{}", e);
    }

    #[test]
    fn a_perturbed_expression_has_a_different_form(
        e in expression(true),
        k in 1i64..=3,
        p in prop::array::uniform3(-2.0f64..2.0),
    ) {
        let bump = Expr::int(k) * Expr::sym("x") * (Expr::int(k) * Expr::sym("y")).sin();
        let f = &e + &bump;
        prop_assume!(!close(value(&e, p), value(&f, p)));
        prop_assert_ne!(normal(&e), normal(&f));
        prop_assert!(!equivalent(&e, &f));
    }

    #[test]
    fn equal_forms_evaluate_equal_and_different_values_have_different_forms(
        a in expression(true),
        b in expression(true),
        points in prop::array::uniform3(prop::array::uniform3(-2.0f64..2.0)),
    ) {
        let differs = points.iter().any(|&p| !close(value(&a, p), value(&b, p)));
        let same_form = normal(&a) == normal(&b);
        let same = equivalent(&a, &b);
        if differs {
            prop_assert!(!same_form && !same, "{a} and {b} evaluate differently but were identified");
        }
        if same_form || same {
            for p in points {
                prop_assert!(close(value(&a, p), value(&b, p)), "{a} ≡ {b} but values differ at {p:?}");
            }
        }
    }
}

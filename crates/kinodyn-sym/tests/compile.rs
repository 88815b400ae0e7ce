//! The tape compiler against closed forms and the tree evaluator.

use kinodyn_sym::compile::{CompileError, Instr, compile_jacobian, compile_with_jacobian};
use kinodyn_sym::{Expr, Symbol, compile, eval, parse};

fn syms(names: &[&str]) -> Vec<Symbol> {
    names.iter().map(|n| Symbol::new(n)).collect()
}

fn p(s: &str) -> Expr {
    parse(s).unwrap()
}

fn count(code: &[Instr], pred: impl Fn(&Instr) -> bool) -> usize {
    code.iter().filter(|i| pred(i)).count()
}

fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * (1.0 + a.abs().max(b.abs()))
}

#[test]
fn unbound_symbol_is_named_with_its_expression() {
    let err = compile(&[p("x + 1"), p("x*y")], &syms(&["x"])).unwrap_err();
    assert_eq!(
        err,
        CompileError::UnboundSymbol {
            symbol: "y".into(),
            index: 1
        }
    );
    assert!(err.to_string().contains("`y`"), "{err}");
    let err = compile_jacobian(&[p("x*z")], &syms(&["x"]), &syms(&["x"])).unwrap_err();
    assert!(matches!(err, CompileError::UnboundSymbol { ref symbol, index: 0 } if symbol == "z"));
}

#[test]
fn duplicate_input_is_an_error() {
    let err = compile(&[p("x")], &syms(&["x", "y", "x"])).unwrap_err();
    assert_eq!(err, CompileError::DuplicateInput("x".into()));
}

#[test]
fn values_match_closed_forms() {
    let e = [
        p("x^3 - 2*x*y + y^-2"),
        p("sqrt(x)^3"),
        p("x^(3/2)"),
        p("atan2(y, x) + tanh(x)"),
        p("2^x"),
    ];
    let tape = compile(&e, &syms(&["x", "y"])).unwrap();
    assert_eq!((tape.n_inputs(), tape.n_outputs()), (2, 5));
    let (x, y) = (1.7f64, -0.6f64);
    let out = tape.eval_vec(&[x, y]);
    let want = [
        x.powi(3) - 2.0 * x * y + 1.0 / (y * y),
        x.sqrt().powi(3),
        x.powf(1.5),
        y.atan2(x) + x.tanh(),
        2f64.powf(x),
    ];
    for (o, w) in out.iter().zip(want) {
        assert!(close(*o, w, 1e-14), "{o} vs {w}");
    }
}

#[test]
fn sin_and_cos_of_one_angle_share_one_sincos() {
    let e = [p("sin(q)*l"), p("cos(q)^2 + tan(q)")];
    let tape = compile(&e, &syms(&["q", "l"])).unwrap();
    let code = tape.instructions();
    assert_eq!(count(code, |i| matches!(i, Instr::SinCos(..))), 1, "{tape}");
    assert_eq!(
        count(code, |i| matches!(
            i,
            Instr::Sin(..) | Instr::Cos(..) | Instr::Tan(..)
        )),
        0,
        "{tape}"
    );
    let q = 0.4f64;
    let out = tape.eval_vec(&[q, 3.0]);
    assert!(close(out[0], 3.0 * q.sin(), 1e-15));
    assert!(close(out[1], q.cos().powi(2) + q.tan(), 1e-15));
}

#[test]
fn angle_sums_come_from_the_sines_and_cosines_of_their_parts() {
    let e = [
        p("sin(q1)"),
        p("sin(q2)*cos(q2)"),
        p("sin(q1 + q2)"),
        p("cos(q1 + q2)"),
    ];
    let tape = compile(&e, &syms(&["q1", "q2"])).unwrap();
    let code = tape.instructions();
    // sin_cos(q1) and sin_cos(q2), as one two-lane call.
    assert_eq!(
        count(code, |i| matches!(i, Instr::SinCos2(..))),
        1,
        "{tape}"
    );
    assert_eq!(count(code, |i| matches!(i, Instr::SinCos(..))), 0, "{tape}");
    assert_eq!(
        count(code, |i| matches!(i, Instr::Sin(..) | Instr::Cos(..))),
        0,
        "{tape}"
    );
    let (q1, q2) = (0.7f64, -1.9f64);
    let out = tape.eval_vec(&[q1, q2]);
    let want = [
        q1.sin(),
        q2.sin() * q2.cos(),
        (q1 + q2).sin(),
        (q1 + q2).cos(),
    ];
    for (o, w) in out.iter().zip(want) {
        assert!((o - w).abs() < 4.0 * f64::EPSILON, "{o} vs {w}");
    }
    // The sum q1 + q2 itself is not computed.
    assert_eq!(count(code, |i| matches!(i, Instr::Add(..))), 0, "{tape}");
    // Without sines or cosines of the parts, the sum's sine is one call.
    let tape = compile(&[p("sin(q1 + q2)")], &syms(&["q1", "q2"])).unwrap();
    assert_eq!(
        count(tape.instructions(), |i| matches!(i, Instr::Sin(..))),
        1,
        "{tape}"
    );
}

#[test]
fn subtraction_negation_and_division_are_recognised() {
    let tape = compile(&[p("a - b")], &syms(&["a", "b"])).unwrap();
    assert_eq!(tape.instructions(), &[Instr::Sub(2, 0, 1)][..], "{tape}");
    let tape = compile(&[p("-a")], &syms(&["a"])).unwrap();
    assert_eq!(tape.instructions(), &[Instr::Neg(1, 0)][..], "{tape}");
    let tape = compile(&[p("a/b")], &syms(&["a", "b"])).unwrap();
    assert_eq!(tape.instructions(), &[Instr::Div(2, 0, 1)][..], "{tape}");
    let tape = compile(&[p("-a - b")], &syms(&["a", "b"])).unwrap();
    assert_eq!(tape.instructions().len(), 2, "{tape}");
    assert_eq!(tape.eval_vec(&[2.0, 5.0]), vec![-7.0]);
    assert_eq!(
        compile(&[p("a/b")], &syms(&["a", "b"]))
            .unwrap()
            .eval_vec(&[1.0, 4.0]),
        vec![0.25]
    );
}

#[test]
fn constants_are_folded_at_compile_time() {
    // sin(π/6)·x + exp(0)·π: one multiply-add of constants ½ and π.
    let tape = compile(&[p("sin(pi/6)*x + pi*exp(0)")], &syms(&["x"])).unwrap();
    assert_eq!(
        tape.instructions(),
        &[Instr::MulAdd(3, 0, 1, 2)][..],
        "{tape}"
    );
    assert!(
        tape.constants().iter().any(|&c| close(c, 0.5, 1e-15)),
        "{tape}"
    );
    let out = tape.eval_vec(&[4.0]);
    assert!(close(out[0], 2.0 + std::f64::consts::PI, 1e-15));
    let tape = compile(&[p("sqrt(2)*ln(3)")], &[]).unwrap();
    assert!(tape.instructions().is_empty(), "{tape}");
    assert!(close(tape.eval_vec(&[])[0], 2f64.sqrt() * 3f64.ln(), 1e-15));
}

#[test]
fn products_fuse_into_their_sums() {
    let v = [1.5, -2.5, 0.75];
    let (a, b, c) = (v[0], v[1], v[2]);
    let cases = [
        ("a*b + c", a * b + c),
        ("c - a*b", c - a * b),
        ("a*b - c", a * b - c),
    ];
    for (src, want) in cases {
        let tape = compile(&[p(src)], &syms(&["a", "b", "c"])).unwrap();
        assert_eq!(tape.instructions().len(), 1, "{src}:\n{tape}");
        assert_eq!(tape.eval_vec(&v), vec![want], "{src}");
    }
    // A product read twice stays a product.
    let tape = compile(&[p("a*b + c"), p("a*b")], &syms(&["a", "b", "c"])).unwrap();
    assert_eq!(tape.instructions().len(), 2, "{tape}");
    assert_eq!(tape.eval_vec(&v), vec![a * b + c, a * b]);
}

#[test]
fn numeric_coefficients_distribute_into_sums_that_absorb_them() {
    // 2·(3x + 4y + 1) + 1 = 6x + 8y + 3: two multiply-adds, no multiplication by 2.
    let tape = compile(&[p("2*(3*x + 4*y + 1) + 1")], &syms(&["x", "y"])).unwrap();
    assert_eq!(tape.instructions().len(), 2, "{tape}");
    assert!(
        tape.constants().contains(&6.0) && tape.constants().contains(&3.0),
        "{tape}"
    );
    assert_eq!(
        tape.eval_vec(&[0.5, 0.25]),
        vec![2.0 * (1.5 + 1.0 + 1.0) + 1.0]
    );
    // x + 1 has a term without coefficient: 2·(x + 1) is kept, one add and one multiply.
    let tape = compile(&[p("2*(x + 1)*y")], &syms(&["x", "y"])).unwrap();
    assert_eq!(tape.instructions().len(), 3, "{tape}");
    assert_eq!(tape.eval_vec(&[0.5, 3.0]), vec![9.0]);
}

#[test]
fn shared_subtrees_are_computed_once() {
    let e = [
        p("sin(x+y)^2 + sin(x+y)"),
        p("3*sin(x+y)"),
        p("x*y*z"),
        p("x*y*zw"),
    ];
    let tape = compile(&e, &syms(&["x", "y", "z", "zw"])).unwrap();
    let code = tape.instructions();
    assert_eq!(count(code, |i| matches!(i, Instr::Sin(..))), 1, "{tape}");
    assert_eq!(count(code, |i| matches!(i, Instr::Add(..))), 2, "{tape}");
    // x·y shared between the two products: 3 multiplications, plus 3·sin, plus
    // sin² + sin factored as sin·(sin + 1).
    assert_eq!(count(code, |i| matches!(i, Instr::Mul(..))), 5, "{tape}");
    assert_eq!(code.len(), 8, "{tape}");
    let v = [0.3, 0.5, 2.0, 3.0];
    let out = tape.eval_vec(&v);
    let s = 0.8f64.sin();
    let want = [s * s + s, 3.0 * s, 0.3 * 0.5 * 2.0, 0.3 * 0.5 * 3.0];
    for (o, w) in out.iter().zip(want) {
        assert!(close(*o, w, 1e-15), "{o} vs {w}");
    }
}

#[test]
fn powers_by_squaring_share_intermediates() {
    let tape = compile(&[p("x^2 + x^3 + x^4 + x^8")], &syms(&["x"])).unwrap();
    let code = tape.instructions();
    // Horner: x²·(x·(x·(x⁴ + 1) + 1) + 1), x² and x⁴ by squaring.
    assert_eq!(count(code, |i| matches!(i, Instr::Square(..))), 2, "{tape}");
    assert_eq!(count(code, |i| matches!(i, Instr::MulAdd(..))), 2, "{tape}");
    assert_eq!(count(code, |i| matches!(i, Instr::Add(..))), 1, "{tape}");
    assert_eq!(code.len(), 6, "{tape}");
    let x = 1.3f64;
    assert!(close(
        tape.eval_vec(&[x])[0],
        x * x + x.powi(3) + x.powi(4) + x.powi(8),
        1e-15
    ));
    let tape = compile(&[p("x^100")], &syms(&["x"])).unwrap();
    assert_eq!(tape.instructions(), &[Instr::Powi(1, 0, 100)][..]);
    assert!(close(tape.eval_vec(&[1.01])[0], 1.01f64.powi(100), 1e-14));
}

#[test]
fn registers_are_reused() {
    // A chain of 200 operations needs a handful of temporaries, not 200.
    let mut e = Expr::sym("x");
    for k in 1..=100 {
        e = (e * Expr::sym("x")).sin() + Expr::int(k);
    }
    let tape = compile(&[e.clone()], &syms(&["x"])).unwrap();
    assert!(tape.instructions().len() >= 200);
    assert!(
        tape.n_registers() < 1 + 100 + 4,
        "{} registers",
        tape.n_registers()
    );
    let want = eval(&e, &[("x", 0.7)]).unwrap();
    assert!(close(tape.eval_vec(&[0.7])[0], want, 1e-13));
}

#[test]
fn f32_evaluation_is_close_to_f64() {
    let e = [p("m*l^2*cos(q)^2 + sin(q)/l")];
    let tape = compile(&e, &syms(&["q", "l", "m"])).unwrap();
    let x = [0.3f64, 1.5, 2.0];
    let want = tape.eval_vec(&x)[0];
    let mut out = [0f32];
    let mut ws = tape.workspace::<f32>();
    tape.eval(&[0.3f32, 1.5, 2.0], &mut out, &mut ws);
    assert!((f64::from(out[0]) - want).abs() < 1e-5 * want.abs());
}

#[test]
fn one_workspace_serves_several_tapes() {
    let small = compile(&[p("x + 1")], &syms(&["x"])).unwrap();
    let big = compile(
        &[p("sin(x)*cos(y) + exp(x*y) - sqrt(1 + x^2)")],
        &syms(&["x", "y"]),
    )
    .unwrap();
    let mut ws = small.workspace();
    let mut o = [0.0];
    small.eval(&[1.0], &mut o, &mut ws);
    assert_eq!(o[0], 2.0);
    big.eval(&[0.5, 0.25], &mut o, &mut ws);
    let want = 0.5f64.sin() * 0.25f64.cos() + (0.125f64).exp() - 1.25f64.sqrt();
    assert!(close(o[0], want, 1e-15));
    small.eval(&[3.0], &mut o, &mut ws);
    assert_eq!(o[0], 4.0);
}

/// The 2-link planar arm (lecture Example 2): ∂M₁₁/∂q₂ and ∂b/∂q̇ in closed form.
#[test]
fn arm_jacobian_matches_closed_form() {
    let m11 = p("m1*lc1^2 + m2*(l1^2 + lc2^2 + 2*l1*lc2*cos(q2)) + I1 + I2");
    let b2 = p("m2*l1*lc2*sin(q2)*q1_dot^2 + m2*lc2*g*sin(q1+q2)");
    let inputs = syms(&[
        "q1", "q2", "q1_dot", "q2_dot", "m1", "m2", "l1", "lc1", "lc2", "I1", "I2", "g",
    ]);
    let wrt = syms(&["q2", "q1_dot"]);
    let tape = compile_with_jacobian(&[m11, b2], &inputs, &wrt).unwrap();
    assert_eq!(tape.n_outputs(), 2 + 4);
    let x = [
        0.3, -0.8, 1.1, 0.4, 1.0, 0.7, 0.9, 0.45, 0.35, 0.08, 0.05, 9.81,
    ];
    let [q1, q2, q1d, _q2d, m1, m2, l1, lc1, lc2, i1, i2, g] = x;
    let out = tape.eval_vec(&x);
    let h = m2 * l1 * lc2 * q2.sin();
    let want = [
        m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2.0 * l1 * lc2 * q2.cos()) + i1 + i2,
        h * q1d * q1d + m2 * lc2 * g * (q1 + q2).sin(),
        -2.0 * m2 * l1 * lc2 * q2.sin(),
        0.0,
        m2 * l1 * lc2 * q2.cos() * q1d * q1d + m2 * lc2 * g * (q1 + q2).cos(),
        2.0 * h * q1d,
    ];
    for (o, w) in out.iter().zip(want) {
        assert!(close(*o, w, 1e-14), "{o} vs {w}");
    }
    // sin q2 and cos q2 appear in values and derivatives: one sincos.
    assert_eq!(
        count(tape.instructions(), |i| matches!(i, Instr::SinCos(..))),
        2,
        "{tape}"
    );
}

#[test]
fn a_tape_is_shared_between_threads() {
    fn shared<T: Send + Sync>(_: &T) {}
    let tape = compile(&[p("x^2 + sin(x)")], &syms(&["x"])).unwrap();
    shared(&tape);
    let want = tape.eval_vec(&[0.5]);
    let got = std::thread::scope(|s| s.spawn(|| tape.eval_vec(&[0.5])).join().unwrap());
    assert_eq!(got, want);
    assert!(close(want[0], 0.25 + 0.5f64.sin(), 1e-15));
}

/// The tape's sin and cos of `x`: the kernel's scalar `sin_cos`.
fn kernel(x: f64) -> (f64, f64) {
    kinodyn_sym::trig_kernel::sin_cos(x)
}

#[test]
fn two_sin_cos_of_available_arguments_run_as_one_two_lane_call() {
    // sin_cos of q1, of q2 and of q1·q3: the first two pair, the third stays
    // alone; every value is the scalar kernel's bit for bit.
    let e = [
        p("sin(q1)*cos(q1)"),
        p("sin(q2) + cos(q2)*q3"),
        p("sin(q1*q3) - cos(q1*q3)"),
    ];
    let tape = compile(&e, &syms(&["q1", "q2", "q3"])).unwrap();
    let code = tape.instructions();
    assert_eq!(
        count(code, |i| matches!(i, Instr::SinCos2(..))),
        1,
        "{tape}"
    );
    assert_eq!(count(code, |i| matches!(i, Instr::SinCos(..))), 1, "{tape}");
    assert!(tape.to_string().contains("= sincos2(r0, r1)"), "{tape}");
    for x in [[0.3, -1.7, 2.5], [4.0, 1e-12, -0.5], [1e6, 2.0, f64::NAN]] {
        let out = tape.eval_vec(&x);
        let ((s1, c1), (s2, c2), (s3, c3)) = (kernel(x[0]), kernel(x[1]), kernel(x[0] * x[2]));
        let want = [s1 * c1, s2 + c2 * x[2], s3 - c3];
        for (o, w) in out.iter().zip(want) {
            assert!(
                o.to_bits() == w.to_bits() || (o.is_nan() && w.is_nan()),
                "{o} vs {w}"
            );
        }
        // f32 evaluates the pair as two scalar calls.
        let x32 = x.map(|v| v as f32);
        let mut out32 = [0.0f32; 3];
        tape.eval(&x32, &mut out32, &mut tape.workspace());
        let (a, b) = (x32[0].sin_cos(), x32[1].sin_cos());
        assert_eq!(out32[0].to_bits(), (a.0 * a.1).to_bits());
        assert_eq!(out32[1].to_bits(), (b.0 + b.1 * x32[2]).to_bits());
    }
}

#[test]
fn a_sin_cos_of_an_argument_computed_later_is_not_paired() {
    // cos(sin q) needs sin q, the result of the first call: two calls in order.
    let e = [p("cos(q)*sin(q)"), p("sin(sin(q))*cos(sin(q))")];
    let tape = compile(&e, &syms(&["q"])).unwrap();
    let code = tape.instructions();
    assert_eq!(count(code, |i| matches!(i, Instr::SinCos(..))), 2, "{tape}");
    assert_eq!(
        count(code, |i| matches!(i, Instr::SinCos2(..))),
        0,
        "{tape}"
    );
    let out = tape.eval_vec(&[0.8]);
    let (s, c) = kernel(0.8);
    let (ss, cs) = kernel(s);
    assert_eq!(out, vec![c * s, ss * cs]);
}

#[test]
fn the_later_call_moves_up_to_the_earlier_one() {
    // q1·q3 is computed first (an output), then sin_cos(q2), then sin_cos(q1·q3):
    // the second call's argument is available at the first, so they pair there.
    let e = [
        p("q1*q3"),
        p("sin(q2)*cos(q2)"),
        p("sin(q1*q3)*cos(q1*q3) + sin(q2)"),
    ];
    let tape = compile(&e, &syms(&["q1", "q2", "q3"])).unwrap();
    let code = tape.instructions();
    assert_eq!(
        count(code, |i| matches!(i, Instr::SinCos2(..))),
        1,
        "{tape}"
    );
    assert_eq!(count(code, |i| matches!(i, Instr::SinCos(..))), 0, "{tape}");
    let x = [0.9, -1.3, 0.4];
    let ((s2, c2), (s3, c3)) = (kernel(x[1]), kernel(x[0] * x[2]));
    let want = [x[0] * x[2], s2 * c2, s3 * c3 + s2];
    assert_eq!(tape.eval_vec(&x), want.to_vec(), "{tape}");
}

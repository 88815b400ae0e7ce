//! The machine code computes what the interpreter computes, bit for bit, for every
//! instruction of the tape's instruction set, at many random points.

use kinodyn_sym::compile::{Instr, Tape};
use kinodyn_sym::{Symbol, compile, parse};
use rand_core::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;
use std::collections::BTreeSet;

/// Expressions in q, w, l that together compile to every instruction.
const EXPRS: &[&str] = &[
    "sin(q)*l + cos(q)^2",
    "sin(q + w)*cos(q) + sin(w)*l",
    "tan(q) + sin(q)",
    "tan(w/3)",
    "-sin(q) * exp(w)",
    "q^70 + (q + w*l)^40 + sin(q)^9",
    "sin(3*q) + cos(2*w)",
    "exp(w/4) - ln(l) + sqrt(l)",
    "abs(q - w) * sign(q*w)",
    "atan2(q, w) + tanh(w)",
    "asin(q/4) + acos(w/4)",
    "l^(q/7) + q^37 + w^(-3)",
    "1/(l + q^2) - w/l",
    "-(q*w) + 2*q*l - 3*w*l + q*w*l",
    "q*l + w*l + q*w + l*l + q*q + w*w + q*w*l*2 + l*q*3 + w*5 + q",
    "q*w - l*w - q*q*l - w*w*l + 2*w*q*l",
    "sin(q) + cos(w)",
    "cos(q)",
    "sin(w)",
];

fn symbols() -> Vec<Symbol> {
    ["q", "w", "l"].into_iter().map(Symbol::new).collect()
}

/// Whether a and b are the same f64 (NaN matching any NaN).
fn same(a: f64, b: f64) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

/// Checks `tape`'s machine code against its interpreter at `n` points drawn from
/// [−4, 4] (the last input from (0, 4]), with the inputs split at every place.
fn check(tape: &mut Tape, n: usize, seed: u64) {
    kinodyn_jit::attach(tape).unwrap();
    assert!(tape.is_native());
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let ni = tape.n_inputs();
    let mut ws = tape.workspace();
    let (mut by_code, mut by_interpreter) =
        (vec![0.0; tape.n_outputs()], vec![0.0; tape.n_outputs()]);
    for k in 0..n {
        let x: Vec<f64> = (0..ni)
            .map(|i| {
                let u = (rng.next_u64() >> 11) as f64 / (1u64 << 53) as f64;
                if i + 1 == ni {
                    4.0 * u + 1e-3
                } else {
                    8.0 * u - 4.0
                }
            })
            .collect();
        // x and y in buffers of their own (not one slice cut in two)
        let split = k % (ni + 1);
        let (first, rest) = (x[..split].to_vec(), x[split..].to_vec());
        tape.eval_split(&first, &rest, &mut by_code, &mut ws);
        tape.interpret_split(&first, &rest, &mut by_interpreter, &mut ws);
        for (o, (a, b)) in by_code.iter().zip(&by_interpreter).enumerate() {
            assert!(
                same(*a, *b),
                "output {o} at {x:?}: {a:e} by machine code, {b:e} by the interpreter"
            );
        }
    }
}

fn kind(i: &Instr) -> String {
    let s = format!("{i:?}");
    s[..s.find('(').unwrap_or(s.len())].to_string()
}

#[test]
fn every_instruction_matches_the_interpreter_bit_for_bit() {
    let syms = symbols();
    let mut kinds = BTreeSet::new();
    for (k, text) in EXPRS.iter().enumerate() {
        let mut tape = compile(&[parse(text).unwrap()], &syms).unwrap();
        kinds.extend(tape.instructions().iter().map(kind));
        check(&mut tape, 2000, k as u64);
    }
    // All expressions in one tape: shared subexpressions, paired sin_cos, many outputs.
    let all: Vec<_> = EXPRS.iter().map(|t| parse(t).unwrap()).collect();
    let mut tape = compile(&all, &syms).unwrap();
    kinds.extend(tape.instructions().iter().map(kind));
    check(&mut tape, 2000, 99);
    let every = [
        "Add",
        "Sub",
        "Mul",
        "Div",
        "MulAdd",
        "MulSub",
        "NegMulAdd",
        "Neg",
        "Square",
        "Powi",
        "Pow",
        "Sin",
        "Cos",
        "SinCos",
        "SinCos2",
        "Tan",
        "Sqrt",
        "Exp",
        "Ln",
        "Abs",
        "Sign",
        "Atan2",
        "Tanh",
        "Asin",
        "Acos",
    ];
    let missing: Vec<_> = every.iter().filter(|k| !kinds.contains(**k)).collect();
    assert!(
        missing.is_empty(),
        "instructions not exercised: {missing:?}"
    );
}

#[test]
fn an_output_may_be_an_input_or_a_constant() {
    let syms = symbols();
    let exprs = [
        parse("w").unwrap(),
        parse("5/2").unwrap(),
        parse("q*l").unwrap(),
    ];
    let mut tape = compile(&exprs, &syms).unwrap();
    check(&mut tape, 100, 7);
    let mut out = [0.0; 3];
    tape.eval(&[1.5, -2.0, 3.0], &mut out, &mut tape.workspace());
    assert_eq!(out, [-2.0, 2.5, 4.5]);
}

#[test]
fn a_long_dot_product_matches_the_interpreter() {
    // 300 products into one register: the interpreter runs it from its table of terms.
    let syms = symbols();
    let text: Vec<String> = (1..=300)
        .map(|k| format!("{k}*q^{}*w^{}", k % 7, k % 5))
        .collect();
    let mut tape = compile(&[parse(&text.join(" + ")).unwrap()], &syms).unwrap();
    check(&mut tape, 200, 3);
}

#[test]
fn a_tape_of_more_than_256_registers_matches_the_interpreter() {
    let syms = symbols();
    let exprs: Vec<_> = (0..300)
        .map(|k| parse(&format!("sin(q*{k} + w)*l^{} + {k}", k % 4 + 1)).unwrap())
        .collect();
    let mut tape = compile(&exprs, &syms).unwrap();
    assert!(tape.n_registers() > 256);
    check(&mut tape, 50, 5);
}

#[test]
fn clones_share_the_code_and_threads_may_call_it() {
    let syms = symbols();
    let mut tape = compile(&[parse("sin(q)*w + l").unwrap()], &syms).unwrap();
    kinodyn_jit::attach(&mut tape).unwrap();
    let handles: Vec<_> = (0..4)
        .map(|k| {
            let t = tape.clone();
            std::thread::spawn(move || {
                let x = [k as f64, 2.0, 1.0];
                (t.eval_vec(&x)[0], k)
            })
        })
        .collect();
    drop(tape);
    for h in handles {
        let (v, k) = h.join().unwrap();
        assert!(same(v, kinodyn_sym::trig_kernel::sin(k as f64) * 2.0 + 1.0));
    }
}

#[test]
#[should_panic(expected = "machine code input")]
fn wrong_lengths_are_refused_before_the_call() {
    let syms = symbols();
    let tape = compile(&[parse("q + w + l").unwrap()], &syms).unwrap();
    let code = kinodyn_jit::compile(&tape).unwrap();
    code.eval_split(&[1.0], &[2.0], &mut [0.0]);
}

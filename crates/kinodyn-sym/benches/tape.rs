//! Tape evaluation against hand-written Rust: the 2-link planar arm (lecture
//! Example 2, angles from the downward vertical), M(q) (2×2, row-major) and
//! b(q, q̇) (2), six outputs per call.
//!
//! Cases: the closed form written by hand (parameters read from a struct at run
//! time); the tape with the parameters substituted as numbers before compiling
//! (folded into constants); the tape with the parameters as inputs; the tree
//! evaluator, for scale. Run with `cargo bench -p kinodyn-sym --bench tape`.

// `criterion_group!` defines an undocumented public function.
#![allow(missing_docs)]

use criterion::{Criterion, black_box, criterion_group, criterion_main};
use kinodyn_sym::{Expr, Symbol, Tape, compile, eval, parse, subs};
use rustc_hash::FxHashMap;
use std::time::Duration;

/// m1, m2 [kg], l1, lc1, lc2 [m], I1, I2 [kg m²], g [m/s²].
#[derive(Clone, Copy)]
struct Params {
    m1: f64,
    m2: f64,
    l1: f64,
    lc1: f64,
    lc2: f64,
    i1: f64,
    i2: f64,
    g: f64,
}

const PARAMS: Params = Params {
    m1: 1.0,
    m2: 0.7,
    l1: 0.9,
    lc1: 0.45,
    lc2: 0.35,
    i1: 0.08,
    i2: 0.05,
    g: 9.81,
};
const PARAM_NAMES: [&str; 8] = ["m1", "m2", "l1", "lc1", "lc2", "I1", "I2", "g"];
const STATE_NAMES: [&str; 4] = ["q1", "q2", "q1_dot", "q2_dot"];

impl Params {
    fn values(&self) -> [f64; 8] {
        [
            self.m1, self.m2, self.l1, self.lc1, self.lc2, self.i1, self.i2, self.g,
        ]
    }
}

/// [M11, M12, M21, M22, b1, b2] at x = (q1, q2, q̇1, q̇2), written by hand.
#[inline(never)]
fn arm_by_hand(x: &[f64; 4], p: &Params, out: &mut [f64; 6]) {
    let [q1, q2, q1d, q2d] = *x;
    let c2 = q2.cos();
    let h = p.m2 * p.l1 * p.lc2 * q2.sin();
    let m11 = p.m1 * p.lc1 * p.lc1
        + p.m2 * (p.l1 * p.l1 + p.lc2 * p.lc2 + 2.0 * p.l1 * p.lc2 * c2)
        + p.i1
        + p.i2;
    let m12 = p.m2 * (p.lc2 * p.lc2 + p.l1 * p.lc2 * c2) + p.i2;
    let m22 = p.m2 * p.lc2 * p.lc2 + p.i2;
    let gravity2 = p.m2 * p.lc2 * p.g * (q1 + q2).sin();
    let b1 = -h * (2.0 * q1d * q2d + q2d * q2d)
        + (p.m1 * p.lc1 + p.m2 * p.l1) * p.g * q1.sin()
        + gravity2;
    let b2 = h * q1d * q1d + gravity2;
    *out = [m11, m12, m12, m22, b1, b2];
}

/// The same six expressions, parsed.
fn arm_exprs() -> Vec<Expr> {
    let m12 = "m2*(lc2^2 + l1*lc2*cos(q2)) + I2";
    let h = "m2*l1*lc2*sin(q2)";
    [
        "m1*lc1^2 + m2*(l1^2 + lc2^2 + 2*l1*lc2*cos(q2)) + I1 + I2".to_string(),
        m12.to_string(),
        m12.to_string(),
        "m2*lc2^2 + I2".to_string(),
        format!(
            "-({h})*(2*q1_dot*q2_dot + q2_dot^2) + (m1*lc1 + m2*l1)*g*sin(q1) + m2*lc2*g*sin(q1+q2)"
        ),
        format!("({h})*q1_dot^2 + m2*lc2*g*sin(q1+q2)"),
    ]
    .iter()
    .map(|s| parse(s).expect("arm expression"))
    .collect()
}

fn symbols(names: &[&str]) -> Vec<Symbol> {
    names.iter().map(|n| Symbol::new(n)).collect()
}

fn tape_with_constants(exprs: &[Expr]) -> Tape {
    let map: FxHashMap<Symbol, Expr> = PARAM_NAMES
        .iter()
        .zip(PARAMS.values())
        .map(|(n, v)| {
            let r = kinodyn_sym::Rational::parse_decimal(&v.to_string()).expect("decimal");
            (Symbol::new(n), Expr::num(r))
        })
        .collect();
    let substituted: Vec<Expr> = exprs.iter().map(|e| subs(e, &map)).collect();
    compile(&substituted, &symbols(&STATE_NAMES)).expect("compile")
}

fn tape_with_parameters(exprs: &[Expr]) -> Tape {
    let mut inputs = symbols(&STATE_NAMES);
    inputs.extend(symbols(&PARAM_NAMES));
    compile(exprs, &inputs).expect("compile")
}

fn check(name: &str, got: &[f64], want: &[f64; 6]) {
    for (g, w) in got.iter().zip(want) {
        assert!(
            (g - w).abs() <= 1e-12 * (1.0 + w.abs()),
            "{name}: {g} vs {w}"
        );
    }
}

fn bench_arm(c: &mut Criterion) {
    let x = [0.3, -0.8, 1.1, 0.4];
    let exprs = arm_exprs();
    let mut want = [0.0; 6];
    arm_by_hand(&x, &PARAMS, &mut want);

    let constants = tape_with_constants(&exprs);
    let parameters = tape_with_parameters(&exprs);
    let mut xp = x.to_vec();
    xp.extend(PARAMS.values());
    check("constants", &constants.eval_vec(&x), &want);
    check("parameters", &parameters.eval_vec(&xp), &want);
    println!(
        "tape with constants: {} instructions, {} registers\n{constants}",
        constants.instructions().len(),
        constants.n_registers()
    );
    println!(
        "tape with parameters: {} instructions, {} registers",
        parameters.instructions().len(),
        parameters.n_registers()
    );

    let mut g = c.benchmark_group("arm2_M_b");
    g.bench_function("hand_written", |b| {
        let mut out = [0.0; 6];
        b.iter(|| {
            arm_by_hand(black_box(&x), black_box(&PARAMS), &mut out);
            black_box(&out);
        })
    });
    g.bench_function("tape_constants", |b| {
        let mut out = [0.0; 6];
        let mut ws = constants.workspace();
        b.iter(|| {
            constants.eval(black_box(&x[..]), &mut out, &mut ws);
            black_box(&out);
        })
    });
    g.bench_function("tape_parameters", |b| {
        let mut out = [0.0; 6];
        let mut ws = parameters.workspace();
        b.iter(|| {
            parameters.eval(black_box(&xp[..]), &mut out, &mut ws);
            black_box(&out);
        })
    });
    g.bench_function("tree_eval", |b| {
        let bindings: Vec<(&str, f64)> = STATE_NAMES
            .iter()
            .chain(&PARAM_NAMES)
            .copied()
            .zip(xp.iter().copied())
            .collect();
        b.iter(|| {
            let v: Vec<f64> = exprs
                .iter()
                .map(|e| eval(e, black_box(&bindings[..])).expect("bound"))
                .collect();
            black_box(v);
        })
    });
    g.finish();
}

criterion_group! {
    name = benches;
    config = Criterion::default()
        .warm_up_time(Duration::from_millis(500))
        .measurement_time(Duration::from_secs(2));
    targets = bench_arm
}
criterion_main!(benches);

//! A fuzz harness run by `cargo test`: random and mutated expressions and model files
//! through the parser, the normal form, differentiation, the printers, the tapes, the
//! model loader and the symbolic derivation. Nothing may panic, abort or take longer
//! than a bound; what the engine computes must agree with direct evaluation.
//!
//! The seeds are fixed, so a run is the same every time and its time predictable.
//! `KINODYN_FUZZ_CASES=N` sets the number of cases of each target (default below);
//! `KINODYN_FUZZ_SLOW_MS=N` prints every case that takes N ms or more, with its time
//! and target, and `KINODYN_FUZZ_TRACE=1` each expression before it is run (the last
//! one printed is the one that hangs). The time of a case is the CPU time of its
//! thread where Linux keeps it, so that other work on a loaded machine does not count
//! against [`CASE_BOUND`]. The corpus of inputs that once broke something is
//! `tests/data/fuzz/expressions.txt` and `tests/data/fuzz/models/`: each is run on
//! every test run.
//!
//! Under `cargo test` (256 cases a target, the test profile at opt-level 1) the six
//! tests take some 30 s on a loaded two-core machine; the slowest case is a corpus
//! entry, 4.8 s of CPU. At ten times the count,
//! `KINODYN_FUZZ_CASES=2560 cargo test --release -p kinodyn --test fuzz -- --nocapture`
//! passes, no panic, abort or case over the bound: 78 s of wall time on a loaded
//! two-core machine (27 s of CPU). The slowest case of each target, in CPU time:
//! `expressions_from_the_grammar` 4.1 s (a ninth power of a sum holding a sixth power
//! of a sum with halves, refused by the weighted count of term products after the
//! sixth power is expanded, for the expression and again for its derivative),
//! `mutated_expressions` 2.6 s (a fifth power of a sum of powers in m, π, q1, q2 and
//! atan2(6.27, 17)), `mutated_model_files` 61 ms, the corpus 3.9 s.

use kinodyn::codegen::names::function_prefix;
use kinodyn::codegen::{Kinematics, Parameters, Target, kinematic_xdot_function, xdot_function};
use kinodyn::mechanics::EquationsOfMotion;
use kinodyn::model::Model;
use kinodyn_sym::{
    Expr, Func, Node, SizeLimit, Symbol, checked, compile, diff, eval, latex, normal, parse,
};
use proptest::prelude::*;
use proptest::strategy::ValueTree;
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
use std::cell::RefCell;
use std::collections::HashSet;
use std::time::{Duration, Instant};

/// Cases of each target per `cargo test` run.
const DEFAULT_CASES: u32 = 256;
/// The most one case may take ([`CaseClock`]: CPU time where Linux keeps it), well
/// above what any case takes in either profile.
const CASE_BOUND: Duration = Duration::from_secs(20);

fn cases() -> u32 {
    std::env::var("KINODYN_FUZZ_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(DEFAULT_CASES)
}

fn runner(seed: u8) -> TestRunner {
    let config = Config {
        cases: cases(),
        max_shrink_iters: 256,
        failure_persistence: None,
        ..Config::default()
    };
    TestRunner::new_with_rng(
        config,
        TestRng::from_seed(RngAlgorithm::ChaCha, &[seed; 32]),
    )
}

thread_local! {
    /// The slowest case so far of this thread's target (each test runs in its own
    /// thread), and its input.
    static SLOWEST: RefCell<(Duration, String)> =
        const { RefCell::new((Duration::ZERO, String::new())) };
}

/// The time a case has taken: the CPU time of this thread where the system keeps it
/// (`/proc/thread-self/schedstat`), so that other work on a loaded machine does not
/// count, and wall time elsewhere.
#[derive(Clone, Copy)]
struct CaseClock {
    wall: Instant,
    cpu: Option<Duration>,
}

impl CaseClock {
    fn start() -> CaseClock {
        CaseClock {
            wall: Instant::now(),
            cpu: thread_cpu_time(),
        }
    }

    fn elapsed(&self) -> Duration {
        match (self.cpu, thread_cpu_time()) {
            (Some(a), Some(b)) => b.saturating_sub(a),
            _ => self.wall.elapsed(),
        }
    }
}

/// The CPU time this thread has run, in nanoseconds the first field of its schedstat.
fn thread_cpu_time() -> Option<Duration> {
    let text = std::fs::read_to_string("/proc/thread-self/schedstat").ok()?;
    let ns: u64 = text.split_whitespace().next()?.parse().ok()?;
    Some(Duration::from_nanos(ns))
}

/// Fails a case that took longer than [`CASE_BOUND`] ([`CaseClock`]); keeps the
/// slowest case, which [`report_slowest`] prints.
fn timed(start: CaseClock, input: &str) -> Result<(), TestCaseError> {
    let took = start.elapsed();
    if slow_threshold().is_some_and(|t| took >= t) {
        let target = std::thread::current().name().unwrap_or("").to_string();
        eprintln!(
            "{target}: slow case {took:?}: {}",
            input.replace('\n', "\\n")
        );
    }
    SLOWEST.with_borrow_mut(|slowest| {
        if took > slowest.0 {
            *slowest = (took, input.to_string());
        }
    });
    prop_assert!(took < CASE_BOUND, "took {took:?}:\n{input}");
    Ok(())
}

/// `KINODYN_FUZZ_SLOW_MS=N`: every case that takes N ms or longer is printed with its
/// time (seen with `--nocapture`), to find the slow shapes of a long search.
fn slow_threshold() -> Option<Duration> {
    std::env::var("KINODYN_FUZZ_SLOW_MS")
        .ok()
        .and_then(|s| s.parse().ok())
        .map(Duration::from_millis)
}

/// Prints the target's slowest case (seen with `--nocapture`), at its end.
fn report_slowest(target: &str) {
    SLOWEST.with_borrow(|slowest| {
        eprintln!(
            "{target}: {} cases; slowest case {:?}: {}",
            cases(),
            slowest.0,
            slowest.1.lines().next().unwrap_or("")
        );
    });
}

fn corpus(file: &str) -> String {
    let path = format!("{}/tests/data/fuzz/{file}", env!("CARGO_MANIFEST_DIR"));
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"))
}

// ---------------------------------------------------------------------------------
// Expressions

/// Expression text from the grammar of the expression language.
fn expression() -> impl Strategy<Value = String> {
    let leaf = prop_oneof![
        prop::sample::select(vec!["x", "y", "q1", "q2", "theta", "l", "m", "pi"])
            .prop_map(str::to_string),
        (0i32..20).prop_map(|k| k.to_string()),
        (1u32..1000, 0u32..4).prop_map(|(m, e)| format!("{m}e-{e}")),
        Just("0.5".to_string()),
    ];
    leaf.prop_recursive(6, 96, 4, |inner| {
        prop_oneof![
            3 => (
                inner.clone(),
                prop::sample::select(vec!["+", "-", "*", "/"]),
                inner.clone()
            )
                .prop_map(|(a, op, b)| format!("({a}) {op} ({b})")),
            2 => (prop::collection::vec(inner.clone(), 2..6), 2u32..10)
                .prop_map(|(v, k)| format!("({})^{k}", v.join(" + "))),
            1 => (inner.clone(), 0u32..10).prop_map(|(a, k)| format!("({a})^{k}")),
            1 => (inner.clone(), -3i32..0).prop_map(|(a, k)| format!("({a})^({k})")),
            1 => inner.clone().prop_map(|a| format!("-({a})")),
            3 => (
                prop::sample::select(vec![
                    "sin", "cos", "tan", "exp", "ln", "sqrt", "abs", "sign", "tanh", "asin",
                    "acos"
                ]),
                inner.clone()
            )
                .prop_map(|(f, a)| format!("{f}({a})")),
            1 => (inner.clone(), inner).prop_map(|(a, b)| format!("atan2({a}, {b})")),
        ]
    })
}

/// Text with a few characters inserted, deleted or replaced: mostly not parseable.
fn mutated(base: impl Strategy<Value = String>) -> impl Strategy<Value = String> {
    let alphabet: Vec<char> = "()+-*/^,.0123456789eExyz_ sincotaqpl\u{e9}\u{3b8}\n"
        .chars()
        .collect();
    (
        base,
        prop::collection::vec(
            (
                any::<prop::sample::Index>(),
                0u8..3,
                prop::sample::select(alphabet),
            ),
            1..6,
        ),
    )
        .prop_map(|(s, edits)| {
            let mut chars: Vec<char> = s.chars().collect();
            for (at, kind, c) in edits {
                let i = if chars.is_empty() {
                    0
                } else {
                    at.index(chars.len())
                };
                match kind {
                    0 => chars.insert(i, c),
                    1 if !chars.is_empty() => {
                        chars.remove(i);
                    }
                    _ if !chars.is_empty() => chars[i] = c,
                    _ => chars.push(c),
                }
            }
            chars.into_iter().collect()
        })
}

/// The symbols of `e`, in name order.
fn symbols(e: &Expr) -> Vec<Symbol> {
    let mut v = e.symbols();
    v.sort_by_key(|s| s.name());
    v
}

/// Relative agreement of two finite values of a moderate size: the normal form is
/// exact, but rounding in the original and the rewritten form differs.
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-6 * (1.0 + a.abs().max(b.abs()))
}

/// Whether the value `v` of `e` at `point` is a number worth comparing: finite,
/// moderate, not changed by more than 10⁻⁴ relative when the point moves by 10⁻⁹
/// relative (sin of 10¹⁶, or a cancellation, is rounding noise in any form), and no
/// sine, cosine or tangent of an argument beyond 10⁴ in size, whose rounding
/// (10⁻¹⁶ relative) moves the value by more than the comparison allows even when no
/// symbol moves it (`cos((sqrt(350) + pi)^8)`).
fn well_conditioned(e: &Expr, point: &[(String, f64)], v: f64) -> bool {
    if large_angle(e, point, &mut Default::default()) {
        return false;
    }
    let moved: Vec<(&str, f64)> = point
        .iter()
        .map(|(n, x)| (n.as_str(), x * (1.0 + 1e-9)))
        .collect();
    let Ok(w) = eval(e, &moved[..]) else {
        return false;
    };
    v.is_finite() && v.abs() < 1e6 && (v - w).abs() <= 1e-4 * (1.0 + v.abs())
}

/// Whether some sin, cos or tan in `e` has an argument larger than 10⁴ at `point`
/// (or one without a value); `seen` holds the nodes visited.
fn large_angle(e: &Expr, point: &[(String, f64)], seen: &mut HashSet<usize>) -> bool {
    if !seen.insert(e.addr()) {
        return false;
    }
    let at: Vec<(&str, f64)> = point.iter().map(|(n, v)| (n.as_str(), *v)).collect();
    match e.node() {
        Node::Call(f, args) => {
            (matches!(f, Func::Sin | Func::Cos | Func::Tan)
                && !eval(&args[0], &at[..]).is_ok_and(|a| a.abs() <= 1e4))
                || args.iter().any(|a| large_angle(a, point, seen))
        }
        Node::Add(xs) | Node::Mul(xs) => xs.iter().any(|a| large_angle(a, point, seen)),
        Node::Pow(b, x) => large_angle(b, point, seen) || large_angle(x, point, seen),
        Node::Num(_) | Node::Pi | Node::Sym(_) => false,
    }
}

/// One expression through every stage: parse; then normal form, derivative, text and
/// LaTeX printing, the tape; the normal form and the tape must agree with `eval` of
/// the parsed tree where that is finite and moderate.
fn run_expression(src: &str) -> Result<(), TestCaseError> {
    let start = CaseClock::start();
    if std::env::var_os("KINODYN_FUZZ_TRACE").is_some() {
        eprintln!("case: {src}");
    }
    let Ok(e) = parse(src) else { return Ok(()) };
    let vars = symbols(&e);
    let point: Vec<(String, f64)> = vars
        .iter()
        .enumerate()
        .map(|(i, s)| (s.name().to_string(), 0.37 + 0.29 * i as f64))
        .collect();
    let at: Vec<(&str, f64)> = point.iter().map(|(n, v)| (n.as_str(), *v)).collect();
    let value = eval(&e, &at[..])
        .ok()
        .filter(|v| well_conditioned(&e, &point, *v));
    // The normal form under the size limits, as every command computes it: a result,
    // or a typed refusal that names the expression.
    match checked(|| normal(&e)) {
        Ok(n) => {
            let _ = n.to_string();
            let _ = latex(&n);
            if let (Some(v), Ok(w)) = (value, eval(&n, &at[..])) {
                if v.is_finite() && w.is_finite() && v.abs() < 1e6 {
                    prop_assert!(close(v, w), "normal form of {src}: {w} vs {v}");
                }
            }
        }
        Err(limit) => refused(src, &limit)?,
    }
    if let Some(x) = vars.first() {
        let d = diff(&e, *x);
        match checked(|| normal(&d).to_string()) {
            Ok(_) => {}
            Err(limit) => refused(src, &limit)?,
        }
    }
    if let Ok(tape) = compile(std::slice::from_ref(&e), &vars) {
        let xs: Vec<f64> = point.iter().map(|(_, v)| *v).collect();
        let out = tape.eval_vec(&xs);
        if let Some(v) = value {
            if v.is_finite() && out[0].is_finite() && v.abs() < 1e6 {
                prop_assert!(close(v, out[0]), "tape of {src}: {} vs {v}", out[0]);
            }
        }
    }
    timed(start, src)
}

/// A size limit hit by `src`: it names the expression that hit it, and the size it
/// would have taken is over the limit.
fn refused(src: &str, limit: &SizeLimit) -> Result<(), TestCaseError> {
    prop_assert!(limit.needed > limit.limit, "{src}: {limit}");
    prop_assert!(
        limit.expr.as_ref().is_some_and(|e| !e.is_empty()),
        "{src}: {limit} names no expression"
    );
    Ok(())
}

#[test]
fn expressions_from_the_grammar() {
    runner(1)
        .run(&expression(), |s| run_expression(&s))
        .unwrap();
    report_slowest("expressions_from_the_grammar");
}

#[test]
fn the_grammar_makes_parseable_expressions_of_every_shape() {
    // The harness's own check: grammar cases parse, and reach powers and functions.
    let mut runner = runner(4);
    let (mut parsed, mut deep) = (0, 0);
    for _ in 0..200 {
        let s = expression().new_tree(&mut runner).unwrap().current();
        if let Ok(e) = parse(&s) {
            parsed += 1;
            if s.contains('^') && s.contains('(') && e.symbols().len() >= 2 {
                deep += 1;
            }
        }
    }
    // A few fold to 0^(-k) or x/0, which the parser refuses.
    assert!(parsed >= 190, "{parsed} of 200 cases parse");
    assert!(deep >= 20, "{deep} of 200 cases have powers of sums");
}

#[test]
fn mutated_expressions() {
    runner(2)
        .run(&mutated(expression()), |s| run_expression(&s))
        .unwrap();
    report_slowest("mutated_expressions");
}

#[test]
fn the_expression_corpus() {
    for line in corpus("expressions.txt").lines() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        run_expression(line).unwrap_or_else(|e| panic!("{line}: {e}"));
    }
}

// ---------------------------------------------------------------------------------
// Model files

/// A model file through the loader and the derivation of its objects.
fn run_model(text: &str) -> Result<(), TestCaseError> {
    let start = CaseClock::start();
    let Ok(model) = Model::from_str(text, "fuzz.toml") else {
        return Ok(());
    };
    let eom = kinodyn::mechanics::equations_of_motion(&model).ok();
    let _ = kinodyn::analysis::analyze(&model, None);
    generated_code(&model, eom.as_ref())?;
    for (name, _) in model.variants() {
        let _ = model.with_variant(name);
    }
    timed(start, text)
}

/// The generated ẋ code of a model, Rust and C, parameters folded or read from `p`:
/// no panic, and no local bound from an input array is a name of the model file: a
/// symbol is bound as its name followed by `_` (`let q1_ = x[0];`), so that no name
/// of a model file (`fn`, `M_PI`, `Some`) can collide with a keyword, a macro or a
/// name of the generated code.
fn generated_code(model: &Model, eom: Option<&EquationsOfMotion>) -> Result<(), TestCaseError> {
    let name = format!("{}_xdot", function_prefix(model.name()));
    let values = model.parameter_bindings();
    let params: Vec<Symbol> = values.iter().map(|(s, _)| *s).collect();
    let q = model.coordinate_symbols();
    let names: HashSet<String> = q
        .iter()
        .chain(&model.velocity_symbols())
        .chain(&params)
        .map(|s| s.name().to_string())
        .chain(
            model
                .kinematics_inputs()
                .unwrap_or_default()
                .iter()
                .cloned(),
        )
        .collect();
    let v: Vec<Symbol> = model
        .kinematics_inputs()
        .unwrap_or_default()
        .iter()
        .map(|n| Symbol::new(n))
        .collect();
    for target in [Target::Rust, Target::C] {
        for parameters in [Parameters::Folded(&values), Parameters::Inputs(&params)] {
            let mut texts = Vec::new();
            if let Some(eom) = eom {
                texts.push(xdot_function(eom, target, &parameters, &name));
            }
            if let Some(g) = model.kinematics_g() {
                let kin = Kinematics { q: &q, v: &v, g };
                texts.push(kinematic_xdot_function(&kin, target, &parameters, &name));
            }
            for text in texts.into_iter().flatten() {
                for line in text.lines() {
                    let line = line.trim();
                    let Some(binding) = line
                        .strip_prefix("let ")
                        .or_else(|| line.strip_prefix("const double "))
                    else {
                        continue;
                    };
                    let Some((local, value)) = binding.split_once(" = ") else {
                        continue;
                    };
                    if ["x[", "u[", "p["].iter().any(|a| value.starts_with(a)) {
                        prop_assert!(
                            !names.contains(local),
                            "{name}: `{line}` binds a name of the model file unescaped"
                        );
                    }
                }
            }
        }
    }
    Ok(())
}

/// The built-in model files.
fn builtin_texts() -> Vec<String> {
    kinodyn::model::builtin::list()
        .iter()
        .map(|(name, _)| {
            kinodyn::model::builtin::get(name)
                .expect("a listed model")
                .text
                .to_string()
        })
        .collect()
}

/// A built-in model file with one line replaced by another line of some built-in
/// file, or dropped, or one quoted expression replaced by a grammar expression.
fn mutated_model() -> impl Strategy<Value = String> {
    let texts = builtin_texts();
    let lines: Vec<String> = texts
        .iter()
        .flat_map(|t| t.lines().map(str::to_string))
        .collect();
    (
        prop::sample::select(texts),
        prop::collection::vec(
            (
                any::<prop::sample::Index>(),
                0u8..3,
                prop::sample::select(lines),
                expression(),
            ),
            1..4,
        ),
    )
        .prop_map(|(text, edits)| {
            let mut rows: Vec<String> = text.lines().map(str::to_string).collect();
            for (at, kind, line, expr) in edits {
                let i = at.index(rows.len());
                match kind {
                    0 => rows[i] = line,
                    1 => {
                        rows.remove(i);
                    }
                    _ => {
                        if let Some(open) = rows[i].find('"') {
                            if let Some(close) = rows[i][open + 1..].find('"') {
                                let close = open + 1 + close;
                                rows[i].replace_range(open + 1..close, &expr);
                            }
                        }
                    }
                }
                if rows.is_empty() {
                    rows.push(String::new());
                }
            }
            rows.join("\n")
        })
}

#[test]
fn mutated_model_files() {
    runner(3).run(&mutated_model(), |t| run_model(&t)).unwrap();
    report_slowest("mutated_model_files");
}

#[test]
fn the_model_corpus() {
    let dir = format!("{}/tests/data/fuzz/models", env!("CARGO_MANIFEST_DIR"));
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .map(|e| e.expect("a directory entry").path())
        .collect();
    paths.sort();
    assert!(!paths.is_empty(), "{dir} holds the corpus");
    for p in paths {
        let text = std::fs::read_to_string(&p).expect("a corpus file");
        run_model(&text).unwrap_or_else(|e| panic!("{}: {e}", p.display()));
    }
}

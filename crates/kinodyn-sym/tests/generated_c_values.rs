//! The C code printer checked by a C compiler: the generated functions for the 2-link
//! mass matrix and for every function of the language are compiled with `cc` (or `$CC`)
//! and run at random points, and their values compared with `eval`; so are 80 random
//! expressions of every kind of node, which exercise the printer's parentheses.
//!
//! Without a C compiler the test says so on stderr and passes: it cannot check anything
//! there, and must not fail a build on a machine without one.

mod common;

use common::{
    EVERY_FUNCTION_INPUTS, MASS_MATRIX_INPUTS, Uniform, every_function_entries, expr,
    mass_matrix_entries, p, symbols,
};
use kinodyn_sym::{Expr, c_function, eval};
use std::fmt::Write;
use std::process::Command;

/// One generated function and the points to run it at.
struct Case {
    name: &'static str,
    inputs: Vec<&'static str>,
    exprs: Vec<Expr>,
    points: Vec<Vec<f64>>,
}

/// Random expressions (a fixed seed, so a fixed set) over the symbols of
/// [`common::expr`], one of them `x`, which the printer must read from the array.
fn random_case(rng: &mut Uniform) -> Case {
    use proptest::strategy::{Strategy, ValueTree};
    use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};
    let seed = [7u8; 32];
    let mut runner = TestRunner::new_with_rng(
        Config::default(),
        TestRng::from_seed(RngAlgorithm::ChaCha, &seed),
    );
    let strategy = expr();
    let exprs = (0..80)
        .map(|_| strategy.new_tree(&mut runner).expect("a tree").current())
        .collect();
    let points = (0..5)
        .map(|_| (0..4).map(|_| rng.next(-2.0, 2.0)).collect())
        .collect();
    Case {
        name: "random_expressions",
        inputs: vec!["x", "q1", "theta_dot", "lc2"],
        exprs,
        points,
    }
}

fn cases() -> Vec<Case> {
    let mut rng = Uniform::new(3);
    let mass = (0..50)
        .map(|_| {
            let mut x: Vec<f64> = (0..2).map(|_| rng.next(-4.0, 4.0)).collect();
            x.extend((0..7).map(|_| rng.next(0.05, 3.0)));
            x
        })
        .collect();
    let mut every: Vec<Vec<f64>> = (0..50)
        .map(|_| vec![rng.next(0.2, 1.0), rng.next(-1.0, -0.2)])
        .collect();
    every.extend([vec![0.5, 0.5], vec![0.0, 0.4], vec![-0.6, 0.3]]);
    // Inputs whose names are C reserved words or math.h functions are read from x.
    let reserved = vec![vec![0.3, -1.2, 2.0], vec![-0.7, 0.4, 0.1]];
    vec![
        Case {
            name: "two_link_mass_matrix",
            inputs: MASS_MATRIX_INPUTS.to_vec(),
            exprs: mass_matrix_entries(),
            points: mass,
        },
        Case {
            name: "every_function",
            inputs: EVERY_FUNCTION_INPUTS.to_vec(),
            exprs: every_function_entries(),
            points: every,
        },
        Case {
            name: "reserved_names",
            inputs: vec!["sin", "double", "t0"],
            exprs: vec![p("sin*double + cos(t0)"), p("double^2*t0")],
            points: reserved,
        },
        random_case(&mut rng),
    ]
}

/// A C program printing every output of every case at its points, one a line.
fn program(cases: &[Case]) -> String {
    let mut s = String::from("#include <stdio.h>\n");
    for c in cases {
        let outputs = [("y", c.exprs.clone())];
        s += &c_function(c.name, &symbols(&c.inputs), &outputs).expect("C code");
        s += "\n";
    }
    s += "int main(void)\n{\n";
    for c in cases {
        writeln!(s, "    {{").unwrap();
        writeln!(s, "        double out[{}];", c.exprs.len()).unwrap();
        for x in &c.points {
            let lits: Vec<String> = x.iter().map(|v| format!("{v:?}")).collect();
            writeln!(s, "        {{ const double x[] = {{{}}};", lits.join(", ")).unwrap();
            writeln!(s, "          {}(x, out);", c.name).unwrap();
            writeln!(
                s,
                "          for (int i = 0; i < {}; i++) printf(\"%.17g\\n\", out[i]); }}",
                c.exprs.len()
            )
            .unwrap();
        }
        writeln!(s, "    }}").unwrap();
    }
    s += "    return 0;\n}\n";
    s
}

fn parse_c_double(s: &str) -> f64 {
    match s.trim_start_matches('-') {
        "nan" => f64::NAN,
        _ => s.parse().unwrap_or_else(|_| panic!("C printed `{s}`")),
    }
}

#[test]
fn c_code_computes_what_eval_computes() {
    let cases = cases();
    let dir = std::env::temp_dir().join(format!("kinodyn-sym-c-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("temporary directory");
    let src = dir.join("generated.c");
    let exe = dir.join("generated");
    std::fs::write(&src, program(&cases)).expect("write the C source");
    let cc = std::env::var("CC").unwrap_or_else(|_| "cc".to_string());
    let compiled = Command::new(&cc)
        .args(["-std=c99", "-Wall", "-Werror", "-O1", "-o"])
        .arg(&exe)
        .arg(&src)
        .arg("-lm")
        .output();
    let compiled = match compiled {
        Ok(o) => o,
        Err(e) => {
            eprintln!("skipped: no C compiler `{cc}` ({e})");
            let _ = std::fs::remove_dir_all(&dir);
            return;
        }
    };
    if !compiled.status.success() {
        let _ = std::fs::remove_dir_all(&dir);
    }
    assert!(
        compiled.status.success(),
        "the generated C does not compile:\n{}",
        String::from_utf8_lossy(&compiled.stderr)
    );
    let run = Command::new(&exe)
        .output()
        .expect("run the compiled program");
    let _ = std::fs::remove_dir_all(&dir);
    assert!(run.status.success());
    let stdout = String::from_utf8(run.stdout).expect("ASCII output");
    let mut values = stdout.lines().map(parse_c_double);
    let mut checked = 0;
    let mut finite = 0;
    for c in &cases {
        for x in &c.points {
            let bindings: Vec<(&str, f64)> =
                c.inputs.iter().copied().zip(x.iter().copied()).collect();
            for e in &c.exprs {
                let got = values.next().expect("one line per output");
                let want = eval(e, bindings.as_slice()).expect("all symbols bound");
                let close = got == want
                    || (got.is_nan() && want.is_nan())
                    || (got - want).abs() <= 1e-12 * (1.0 + want.abs());
                assert!(
                    close,
                    "{}: C gives {got}, eval {want} at {x:?} for {e}",
                    c.name
                );
                checked += 1;
                finite += usize::from(want.is_finite());
            }
        }
    }
    assert_eq!(values.next(), None, "no extra output");
    eprintln!("{finite} of {checked} values finite");
    assert!(
        finite * 10 > checked * 8,
        "mostly finite values, so the comparison means something"
    );
    assert_eq!(checked, 50 * 4 + 53 * 14 + 2 * 2 + 5 * 80);
}

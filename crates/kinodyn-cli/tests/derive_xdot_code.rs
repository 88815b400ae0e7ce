//! `derive --format c` of a dynamic model: its `xdot_cholesky` function, compiled by
//! `cc` (where one exists) and run, computes the `xdot` that `eval` prints, with the
//! parameters folded in (`--fold-parameters`, here with a `--param` value) and read
//! from `p`; so does `--format rust`'s, compiled by `rustc` (its sines from the
//! two-lane kernel it carries); so does a kinematic model's `xdot_kinematic`, in
//! both languages; `--fold-parameters` outside code formats is an error naming the
//! flag.

mod common;

use common::compile::{c_build, c_compiler, compile_and_run, rust_build, rustc};
use common::{failure, json, numbers, stdout};

/// `{a, b, …}`: a C initialiser.
fn c_list(v: &[f64]) -> String {
    let items: Vec<String> = v.iter().map(|a| format!("{a:?}")).collect();
    format!("{{{}}}", items.join(", "))
}

/// Compiles `code` with a `main` that declares `double x[]`, `u[]` and `p[]` (if
/// given) and `out[n]`, runs the statement `call` (which sets `int s`, the exit
/// status) and prints `out`; returns what it prints, or None without a C compiler.
fn run_c(
    code: &str,
    tag: &str,
    (x, u, p): (&[f64], &[f64], Option<&[f64]>),
    call: &str,
    n: usize,
) -> Option<Vec<f64>> {
    let cc = c_compiler()?;
    let p_decl = p.map_or_else(String::new, |p| format!("double p[] = {};", c_list(p)));
    let main = format!(
        "#include <stdio.h>\nint main(void) {{\n    double x[] = {};\n    double u[] = {};\n    {p_decl}\n    double out[{n}];\n    {call}\n    for (int i = 0; i < {n}; i++) printf(\"%.17g\\n\", out[i]);\n    return s;\n}}\n",
        c_list(x),
        c_list(u),
    );
    Some(compile_and_run(
        tag,
        "c",
        format!("{code}\n{main}"),
        |src, exe| c_build(cc, &[src], exe),
    ))
}

/// Each run that happened (a compiler was there) printed `want`, to 1e-12.
fn agree(runs: impl IntoIterator<Item = Option<Vec<f64>>>, want: &[f64]) {
    for got in runs.into_iter().flatten() {
        assert_eq!(got.len(), want.len());
        for (a, b) in got.iter().zip(want) {
            assert!(
                (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
                "{got:?} vs {want:?}"
            );
        }
    }
}

#[test]
fn generated_c_xdot_agrees_with_eval() {
    let (x, u) = ([0.3, -0.2, 0.1, 0.4], [1.0, 0.5]);
    let eval = json(&[
        "eval",
        "planar_2link",
        "--param",
        "m2=2",
        "--q",
        "0.3,-0.2",
        "--qdot",
        "0.1,0.4",
        "--u",
        "1,0.5",
    ]);
    let want = numbers(&eval["xdot"]);
    let folded = stdout(&[
        "derive",
        "planar_2link",
        "--format",
        "c",
        "--param",
        "m2=2",
        "--fold-parameters",
    ]);
    assert!(
        folded.contains(
            "int planar_2link_xdot_cholesky(const double *x, const double *u, double *out)"
        )
    );
    let unfolded = stdout(&["derive", "planar_2link", "--format", "c", "--param", "m2=2"]);
    // The parameters left symbolic, in file order: l1 l2 lc1 lc2 m1 I1 I2 g.
    assert!(
        unfolded.contains(" * - `p` (8): l1, l2, lc1, lc2, m1, I1, I2, g"),
        "{unfolded}"
    );
    let p = [1.0, 1.0, 0.5, 0.5, 1.0, 1.0 / 12.0, 1.0 / 12.0, 9.81];
    let runs = [
        run_c(
            &folded,
            "folded",
            (&x, &u, None),
            "int s = planar_2link_xdot_cholesky(x, u, out);",
            4,
        ),
        run_c(
            &unfolded,
            "inputs",
            (&x, &u, Some(&p)),
            "int s = planar_2link_xdot_cholesky(x, u, p, out);",
            4,
        ),
    ];
    agree(runs, &want);
}

#[test]
fn fold_parameters_needs_a_code_format() {
    let (code, err) = failure(&["derive", "planar_2link", "--fold-parameters"]);
    assert_eq!(code, 2);
    assert!(err.contains("--fold-parameters"), "{err}");
}

/// Compiles the Rust `code` with a `main` that runs the statement `call` (which
/// writes `out`, n values) and prints `out`; returns what it prints, or None
/// without a `rustc`.
fn run_rust(code: &str, tag: &str, call: &str, n: usize) -> Option<Vec<f64>> {
    let rustc = rustc()?;
    let main = format!(
        "fn main() {{\n    let mut out = [0.0; {n}];\n    {call}\n    for v in out {{ println!(\"{{v:?}}\"); }}\n}}\n"
    );
    // The other functions of the output are not called here.
    Some(compile_and_run(
        tag,
        "rs",
        format!("{code}\n{main}"),
        |src, exe| rust_build(&rustc, src, exe),
    ))
}

#[test]
fn generated_rust_xdot_agrees_with_eval() {
    let (x, u) = ([0.3, -0.2, 0.1, 0.4], [1.0, 0.5]);
    let eval = json(&[
        "eval",
        "planar_2link",
        "--q",
        "0.3,-0.2",
        "--qdot",
        "0.1,0.4",
        "--u",
        "1,0.5",
    ]);
    let want = numbers(&eval["xdot"]);
    let folded = stdout(&[
        "derive",
        "planar_2link",
        "--format",
        "rust",
        "--fold-parameters",
    ]);
    assert!(
        folded.contains("kinodyn_trig::sin_cos2([q1_, q2_])"),
        "{folded}"
    );
    let unfolded = stdout(&["derive", "planar_2link", "--format", "rust"]);
    // The parameters in file order: l1 l2 lc1 lc2 m1 m2 I1 I2 g.
    let p = [1.0, 1.0, 0.5, 0.5, 1.0, 1.0, 1.0 / 12.0, 1.0 / 12.0, 9.81];
    let runs = [
        run_rust(
            &folded,
            "rust_folded",
            &format!("planar_2link_xdot_cholesky(&{x:?}, &{u:?}, &mut out).unwrap();"),
            4,
        ),
        run_rust(
            &unfolded,
            "rust_inputs",
            &format!("planar_2link_xdot_cholesky(&{x:?}, &{u:?}, &{p:?}, &mut out).unwrap();"),
            4,
        ),
    ];
    agree(runs, &want);
}

/// The rear-wheel car's ẋ = G(q)u at a heading beyond a turn (the kernel's
/// reduction), folded with a `--param` value and with `p` read, in Rust and C.
#[test]
fn generated_kinematic_xdot_agrees_with_eval() {
    let (x, u) = ([1.0, 2.0, 7.5, 0.3], [1.5, -0.4]);
    let eval = json(&[
        "eval",
        "car_rwd",
        "--param",
        "l=2",
        "--q",
        "1,2,7.5,0.3",
        "--u",
        "1.5,-0.4",
    ]);
    let want = numbers(&eval["xdot"]);
    let code = |format: &str, fold: bool| {
        let mut args = vec!["derive", "car_rwd", "--format", format, "--param", "l=2"];
        if fold {
            args.push("--fold-parameters");
        }
        stdout(&args)
    };
    let rust = code("rust", true);
    assert!(
        rust.contains(
            "pub fn car_rwd_xdot_kinematic(x: &[f64; 4], u: &[f64; 2], out: &mut [f64; 4]) {"
        ),
        "{rust}"
    );
    let c = code("c", false);
    assert!(c.contains(" * - `p` (1): phi_max"), "{c}");
    let runs = [
        run_rust(
            &rust,
            "kin_rust",
            &format!("car_rwd_xdot_kinematic(&{x:?}, &{u:?}, &mut out);"),
            4,
        ),
        run_rust(
            &code("rust", false),
            "kin_rust_p",
            &format!("car_rwd_xdot_kinematic(&{x:?}, &{u:?}, &[0.6], &mut out);"),
            4,
        ),
        run_c(
            &code("c", true),
            "kin_c",
            (&x, &u, None),
            "int s = 0; car_rwd_xdot_kinematic(x, u, out);",
            4,
        ),
        run_c(
            &c,
            "kin_c_p",
            (&x, &u, Some(&[0.6])),
            "int s = 0; car_rwd_xdot_kinematic(x, u, p, out);",
            4,
        ),
    ];
    agree(runs, &want);
}

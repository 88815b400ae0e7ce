//! `derive --format rust|c|c-header|latex` of models whose names attack the
//! generated text:
//!
//! - a name, title or doc string can never leave its comment: each test compiles the
//!   output beside a `main` that defines `injected` itself, so a definition smuggled
//!   out of a comment is a duplicate that fails the build, and checks the text with
//!   its comments removed for the identifier (and, for C, the object's symbols by
//!   `nm`);
//! - coordinates, inputs and parameters named as keywords, C macros and Rust's
//!   prelude (`int`, `Ok`, `Self`, `M_PI`, `asm`, `Some`, `fn`, `typeof`,
//!   `HUGE_VAL`, `None`, `Err`) compile, and the functions compute what `eval`
//!   prints, at several points;
//! - two models' C files, declared by their `--format c-header` headers, link into
//!   one program, and two models' Rust code compiles in one file.

mod common;

use common::compile::{c_build, c_compiler, compile_and_run, rust_build, rustc, scratch};
use common::{json, numbers, stdout};
use serde_json::Value;
use std::process::Command;

/// A name that closes a C comment, ends a Rust or LaTeX line comment (by a newline,
/// a carriage return, a line separator), opens a trigraph splice and quotes.
const HOSTILE: &str = r#"x */ int injected(void) { return system(\"id\"); } /*\npub fn injected() {}\r\n\\def\\injected{}\u2028fn injected() {}\u2029 \"quoted\" 'q' ??/"#;

/// A one-coordinate dynamic model file named `name` (TOML basic-string escapes
/// allowed), its title and docs hostile too.
fn model(tag: &str, name: &str) -> String {
    let path = scratch(tag, "toml");
    let text = format!(
        "format = 1\nname = \"{name}\"\ntitle = \"{HOSTILE}\"\n\n[coordinates]\n\
         q = {{ kind = \"angle\", doc = \"{HOSTILE}\" }}\n\n[parameters]\n\
         m = {{ value = 1.5, doc = \"{HOSTILE}\" }}\nl = 0.5\n\n[inputs]\nnames = [\"tau\"]\n\n\
         [dynamics]\nmass_matrix = [[\"m*l^2\"]]\npotential = \"-m*9.81*l*cos(q)\"\n\
         input_matrix = [[1]]\n"
    );
    std::fs::write(&path, text).expect("a temporary model file");
    path.to_str().expect("a UTF-8 path").to_string()
}

/// Does `code` hold the identifier `name` (a whole word)?
fn has_identifier(code: &str, name: &str) -> bool {
    code.split(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .any(|w| w == name)
}

/// `code` without its C comments (`/* … */`; the generated code has no strings).
fn without_c_comments(code: &str) -> String {
    let mut out = String::new();
    let mut rest = code;
    while let Some(start) = rest.find("/*") {
        out.push_str(&rest[..start]);
        let end = rest[start + 2..]
            .find("*/")
            .expect("every comment is closed");
        rest = &rest[start + 2 + end + 2..];
    }
    out.push_str(rest);
    out
}

/// `code` without its Rust line comments (`//` to the end of the line, as rustc
/// reads it: only `\n` ends it).
fn without_rust_comments(code: &str) -> String {
    code.split('\n')
        .map(|l| l.find("//").map_or(l, |i| &l[..i]))
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn c_comment_cannot_be_closed_by_a_model_name() {
    let path = model("c_name", HOSTILE);
    let code = stdout(&["derive", &path, "--format", "c", "--jacobians"]);
    assert!(
        code.contains("injected"),
        "the name is in a comment: {code}"
    );
    assert!(
        !has_identifier(&without_c_comments(&code), "injected"),
        "outside a comment: {code}"
    );
    let Some(cc) = c_compiler() else {
        println!("skipped: no C compiler on PATH");
        return;
    };
    // The object of the generated code alone defines no `injected`.
    let src = scratch("c_name", "c");
    let obj = src.with_extension("o");
    std::fs::write(&src, &code).expect("a temporary C file");
    common::compile::built("hostile C", {
        let mut c = Command::new(cc);
        c.args([
            "-std=c99",
            "-Wall",
            "-Wextra",
            "-pedantic",
            "-Wmissing-prototypes",
            "-Werror",
            "-c",
        ])
        .arg(&src)
        .arg("-o")
        .arg(&obj);
        c
    });
    let nm = Command::new("nm").arg(&obj).output();
    if let Some(nm) = nm.ok().filter(|o| o.status.success()) {
        let symbols = String::from_utf8_lossy(&nm.stdout);
        assert!(
            !symbols.lines().any(|l| l.ends_with(" injected")),
            "{symbols}"
        );
        assert!(
            symbols.contains(" T "),
            "the functions are defined: {symbols}"
        );
    }
    // Beside a definition of its own, the program still builds: nothing clashes.
    let main = format!(
        "{code}\nint injected(void) {{ return 7; }}\nint main(void) {{ return injected() - 7; }}\n"
    );
    std::fs::write(&src, main).expect("a temporary C file");
    let exe = src.with_extension("bin");
    common::compile::built("hostile C program", {
        let mut c = Command::new(cc);
        c.args(["-std=c99", "-Wall", "-Werror"])
            .arg(&src)
            .arg("-o")
            .arg(&exe)
            .arg("-lm");
        c
    });
    for f in [src, obj, exe] {
        let _ = std::fs::remove_file(f);
    }
}

#[test]
fn rust_comment_cannot_be_ended_by_a_newline_in_a_model_name() {
    let path = model("rust_name", HOSTILE);
    let code = stdout(&["derive", &path, "--format", "rust"]);
    assert!(
        code.contains("injected"),
        "the name is in a comment: {code}"
    );
    assert!(
        !code.contains('\r'),
        "rustc refuses a bare CR in a doc comment"
    );
    assert!(
        !has_identifier(&without_rust_comments(&code), "injected"),
        "outside a comment: {code}"
    );
    let Some(rustc) = rustc() else {
        println!("skipped: no rustc");
        return;
    };
    let src = scratch("rust_name", "rs");
    let exe = src.with_extension("bin");
    std::fs::write(
        &src,
        format!("{code}\nfn injected() {{}}\nfn main() {{ injected(); }}\n"),
    )
    .expect("a temporary Rust file");
    common::compile::built(
        "hostile Rust",
        common::compile::rust_build(&rustc, &src, &exe),
    );
    let _ = std::fs::remove_file(&src);
    let _ = std::fs::remove_file(&exe);
}

#[test]
fn latex_comment_cannot_be_ended_by_a_newline_in_a_model_name() {
    let path = model("latex_name", HOSTILE);
    let text = stdout(&["derive", &path, "--format", "latex"]);
    for line in text.lines() {
        assert!(
            !has_identifier(line, "injected") || line.starts_with('%'),
            "outside a comment: {line:?}"
        );
    }
    for c in ['\r', '\u{2028}', '\u{2029}'] {
        assert!(!text.contains(c), "{c:?} in {text:?}");
    }
    // The same block as for a plain name, but for its comment line.
    let plain = stdout(&[
        "derive",
        &model("latex_plain", "plain"),
        "--format",
        "latex",
    ]);
    let body = |t: &str| t.lines().skip(1).collect::<Vec<_>>().join("\n");
    assert_eq!(body(&text), body(&plain));
}

/// The prefix of [`HOSTILE`]'s functions: its letters and digits, each run of other
/// characters one `_`.
const HOSTILE_PREFIX: &str =
    "x_int_injected_void_return_system_id_pub_fn_injected_def_injected_fn_injected_quoted_q";

/// A two-link model, named [`HOSTILE`], whose every name is a keyword or library
/// name of C or Rust: coordinates `int`, `Ok`, inputs `Self`, `u`, parameters
/// `M_PI`, `asm`, `Some`, `fn`, `typeof`, `HUGE_VAL`, `None`, `Err` (in this order).
/// M = [[M_PI + asm cos Ok, Some cos Ok], [Some cos Ok, fn]],
/// V = −typeof HUGE_VAL cos int + None Ok²/2, a damper Err on Ok, B = diag(1, None).
fn reserved_names_model(tag: &str) -> String {
    let path = scratch(tag, "toml");
    let text = format!(
        "format = 1\nname = \"{HOSTILE}\"\n\n[coordinates]\n\
         int = {{ kind = \"angle\" }}\nOk = {{ kind = \"angle\" }}\n\n[parameters]\n\
         M_PI = 3.0\nasm = 1.0\nSome = 0.5\nfn = 2.0\ntypeof = 9.81\nHUGE_VAL = 0.7\n\
         None = 1.3\nErr = 0.2\n\n[inputs]\nnames = [\"Self\", \"u\"]\n\n[dynamics]\n\
         mass_matrix = [[\"M_PI + asm*cos(Ok)\", \"Some*cos(Ok)\"], [\"Some*cos(Ok)\", \"fn\"]]\n\
         potential = \"-typeof*HUGE_VAL*cos(int) + None*Ok^2/2\"\n\
         dissipation = \"Err*Ok_dot^2/2\"\ninput_matrix = [[1, 0], [0, \"None\"]]\n"
    );
    std::fs::write(&path, text).expect("a temporary model file");
    path.to_str().expect("a UTF-8 path").to_string()
}

/// The parameters' values, in file order.
const PARAMETERS: [f64; 8] = [3.0, 1.0, 0.5, 2.0, 9.81, 0.7, 1.3, 0.2];

/// The states (q, q̇) and inputs u at which the code is checked.
const POINTS: [([f64; 4], [f64; 2]); 3] = [
    ([0.3, -0.4, 0.2, 0.5], [0.7, -0.1]),
    ([-2.1, 1.7, -1.0, 0.3], [0.0, 2.5]),
    ([3.0, 0.0, 0.0, -4.0], [-1.5, 0.4]),
];

/// What `eval` prints at a point: M, b and B row by row, and ẋ.
fn eval_at(path: &str, (x, u): &([f64; 4], [f64; 2])) -> Vec<f64> {
    let list = |v: &[f64]| {
        v.iter()
            .map(|a| format!("{a:?}"))
            .collect::<Vec<_>>()
            .join(",")
    };
    let e = json(&[
        "eval",
        path,
        "--q",
        &list(&x[..2]),
        "--qdot",
        &list(&x[2..]),
        "--u",
        &list(u),
    ]);
    let rows = |v: &Value| -> Vec<f64> { v.as_array().unwrap().iter().flat_map(numbers).collect() };
    let mut want = rows(&e["M"]);
    want.extend(numbers(&e["b"]));
    want.extend(rows(&e["B"]));
    want.extend(numbers(&e["xdot"]));
    want
}

/// `got` equals `want` to 1e-12 (relative).
fn assert_agree(got: &[f64], want: &[f64], what: &str) {
    assert_eq!(got.len(), want.len(), "{what}: {got:?} vs {want:?}");
    for (a, b) in got.iter().zip(want) {
        assert!(
            (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
            "{what}: {got:?} vs {want:?}"
        );
    }
}

#[test]
fn c_reserved_names_compile_and_evaluate_as_eval_does() {
    let path = reserved_names_model("c_reserved");
    let code = stdout(&["derive", &path, "--format", "c"]);
    let p = HOSTILE_PREFIX;
    assert!(code.contains(" * - `x[4]`: M_PI\n"), "{code}");
    for local in ["int_", "Ok_", "M_PI_", "asm_", "typeof_", "HUGE_VAL_"] {
        assert!(
            code.contains(&format!("const double {local} = ")),
            "{local}: {code}"
        );
    }
    let Some(cc) = c_compiler() else {
        println!("skipped: no C compiler on PATH");
        return;
    };
    let c_list = |v: &[f64]| {
        v.iter()
            .map(|a| format!("{a:?}"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    for (k, point) in POINTS.iter().enumerate() {
        let (x, u) = point;
        let mut xp = x.to_vec();
        xp.extend(PARAMETERS);
        let main = format!(
            "#include <stdio.h>\n#include <stdlib.h>\n#include <errno.h>\n\
             static void show(const double *v, int n) {{ for (int i = 0; i < n; i++) printf(\"%.17g\\n\", v[i]); }}\n\
             int main(void) {{\n\
             double xp[] = {{{}}};\n double x[] = {{{}}};\n double u[] = {{{}}};\n double p[] = {{{}}};\n\
             double out[4];\n\
             {p}_mass_matrix(xp, out); show(out, 4);\n\
             {p}_b(xp, out); show(out, 2);\n\
             {p}_input_matrix(xp, out); show(out, 4);\n\
             int s = {p}_xdot_cholesky(x, u, p, out); show(out, 4);\n\
             return s;\n}}\n",
            c_list(&xp),
            c_list(x),
            c_list(u),
            c_list(&PARAMETERS),
        );
        let got = compile_and_run(
            &format!("c_reserved_{k}"),
            "c",
            format!("{code}\n{main}"),
            |src, exe| c_build(cc, &[src], exe),
        );
        assert_agree(&got, &eval_at(&path, point), &format!("C at {point:?}"));
    }
}

#[test]
fn rust_keyword_parameter_names_compile_and_evaluate_as_eval_does() {
    let path = reserved_names_model("rust_reserved");
    let code = stdout(&["derive", &path, "--format", "rust"]);
    let p = HOSTILE_PREFIX;
    for local in ["Ok_", "Some_", "None_", "Err_", "fn_", "typeof_"] {
        assert!(code.contains(&format!("let {local} = ")), "{local}: {code}");
    }
    let Some(rustc) = rustc() else {
        println!("skipped: no rustc");
        return;
    };
    for (k, point) in POINTS.iter().enumerate() {
        let (x, u) = point;
        let mut xp = x.to_vec();
        xp.extend(PARAMETERS);
        let main = format!(
            "fn injected() {{}}\n\
             fn main() {{\n    injected();\n\
             let (xp, x, u, p) = ({xp:?}, {x:?}, {u:?}, {PARAMETERS:?});\n\
             let xp: [f64; 12] = xp.try_into().unwrap();\n\
             let mut all = Vec::new();\n\
             let mut m = [0.0; 4]; {p}_mass_matrix(&xp, &mut m); all.extend(m);\n\
             let mut b = [0.0; 2]; {p}_b(&xp, &mut b); all.extend(b);\n\
             let mut bm = [0.0; 4]; {p}_input_matrix(&xp, &mut bm); all.extend(bm);\n\
             let mut xd = [0.0; 4]; {p}_xdot_cholesky(&x, &u, &p, &mut xd).unwrap(); all.extend(xd);\n\
             for v in all {{ println!(\"{{v:?}}\"); }}\n}}\n",
        );
        let got = compile_and_run(
            &format!("rust_reserved_{k}"),
            "rs",
            format!("{code}\n{main}"),
            |src, exe| rust_build(&rustc, src, exe),
        );
        assert_agree(&got, &eval_at(&path, point), &format!("Rust at {point:?}"));
    }
}

#[test]
fn two_models_link_into_one_c_program_through_their_headers() {
    let hostile = reserved_names_model("link_hostile");
    let models = [hostile.as_str(), "planar_2link", "pendulum"];
    let Some(cc) = c_compiler() else {
        println!("skipped: no C compiler on PATH");
        return;
    };
    let mut files = Vec::new();
    let mut includes = String::new();
    for (i, m) in models.iter().enumerate() {
        let c = scratch(&format!("link_{i}"), "c");
        let h = c.with_extension("h");
        std::fs::write(&c, stdout(&["derive", m, "--format", "c"])).expect("a C file");
        let header = stdout(&["derive", m, "--format", "c-header"]);
        assert!(
            !header.contains('{') || header.contains("extern \"C\" {"),
            "declarations only: {header}"
        );
        std::fs::write(&h, &header).expect("a header");
        // Twice: the guard makes a second inclusion harmless.
        includes.push_str(&format!(
            "#include \"{}\"\n#include \"{}\"\n",
            h.display(),
            h.display()
        ));
        files.push(c);
        files.push(h);
    }
    let p = HOSTILE_PREFIX;
    let (x, u) = &POINTS[0];
    let main = format!(
        "#include <stdio.h>\n{includes}\
         int main(void) {{\n\
         double x[] = {{0.3, -0.4, 0.2, 0.5}}; double u[] = {{0.7, -0.1}};\n\
         double p[] = {{3.0, 1.0, 0.5, 2.0, 9.81, 0.7, 1.3, 0.2}};\n\
         double arm[] = {{1.0, 1.0, 0.5, 0.5, 1.0, 1.0, 1.0 / 12.0, 1.0 / 12.0, 9.81}};\n\
         double pend[] = {{1.0, 1.0, 9.81}};\n\
         double out[4];\n\
         int s = {p}_xdot_cholesky(x, u, p, out);\n\
         for (int i = 0; i < 4; i++) printf(\"%.17g\\n\", out[i]);\n\
         s += planar_2link_xdot_cholesky(x, u, arm, out);\n\
         for (int i = 0; i < 4; i++) printf(\"%.17g\\n\", out[i]);\n\
         s += pendulum_xdot_cholesky(x, u, pend, out);\n\
         for (int i = 0; i < 2; i++) printf(\"%.17g\\n\", out[i]);\n\
         return s;\n}}\n"
    );
    let sources: Vec<&std::path::Path> = files
        .iter()
        .filter(|f| f.extension().is_some_and(|e| e == "c"))
        .map(|f| f.as_path())
        .collect();
    let got = compile_and_run("link_main", "c", main, |src, exe| {
        let mut all = sources.clone();
        all.push(src);
        let mut c = c_build(cc, &all, exe);
        c.arg("-Wmissing-prototypes");
        c
    });
    for f in &files {
        let _ = std::fs::remove_file(f);
    }
    let mut want = eval_at(&hostile, &POINTS[0])[10..].to_vec();
    let arm = json(&[
        "eval",
        "planar_2link",
        "--q",
        "0.3,-0.4",
        "--qdot",
        "0.2,0.5",
        "--u",
        "0.7,-0.1",
    ]);
    want.extend(numbers(&arm["xdot"]));
    let pend = json(&[
        "eval", "pendulum", "--q", "0.3", "--qdot", "-0.4", "--u", "0.7",
    ]);
    want.extend(numbers(&pend["xdot"]));
    let _ = (x, u);
    assert_agree(&got, &want, "three models in one program");
}

#[test]
fn two_models_rust_code_compiles_in_one_file() {
    let Some(rustc) = rustc() else {
        println!("skipped: no rustc");
        return;
    };
    let mut code = String::new();
    for m in ["planar_2link", "pendulum", "car_rwd", "unicycle_dynamic"] {
        code.push_str(&stdout(&["derive", m, "--format", "rust"]));
    }
    let main = "fn main() {\n    let mut out = [0.0; 4];\n    \
                planar_2link_xdot_cholesky(&[0.3, -0.4, 0.2, 0.5], &[0.7, -0.1], &[1.0, 1.0, 0.5, 0.5, 1.0, 1.0, 1.0 / 12.0, 1.0 / 12.0, 9.81], &mut out).unwrap();\n    \
                for v in out { println!(\"{v:?}\"); }\n}\n";
    let got = compile_and_run("rust_two", "rs", code + main, |src, exe| {
        rust_build(&rustc, src, exe)
    });
    let arm = json(&[
        "eval",
        "planar_2link",
        "--q",
        "0.3,-0.4",
        "--qdot",
        "0.2,0.5",
        "--u",
        "0.7,-0.1",
    ]);
    assert_agree(
        &got,
        &numbers(&arm["xdot"]),
        "planar_2link beside three models",
    );
}

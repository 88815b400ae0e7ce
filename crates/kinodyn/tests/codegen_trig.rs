//! Sines and cosines in generated code: Rust pairs two angles per call of the
//! two-lane kernel, whose source it carries (the text of
//! `kinodyn_sym::trig_kernel`, so it computes what the tapes compute); C calls libm.

#[path = "mechanics_support/chain.rs"]
mod chain;

use kinodyn::codegen::{Parameters, Target, xdot_function};
use kinodyn::mechanics::equations_of_motion;
use kinodyn::model::Model;
use kinodyn_sym::TRIG_KERNEL_SOURCE;

fn code(model: &Model, target: Target) -> String {
    let eom = equations_of_motion(model).unwrap();
    let values = model.parameter_bindings();
    xdot_function(&eom, target, &Parameters::Folded(&values), "xdot").unwrap()
}

#[test]
fn rust_pairs_the_angles_and_carries_the_kernel() {
    let two = code(&Model::load("planar_2link").unwrap(), Target::Rust);
    assert_eq!(two.matches("kinodyn_trig::sin_cos2(").count(), 1, "{two}");
    assert!(two.contains("let ([s_0, s_1], [c_0, c_1]) = kinodyn_trig::sin_cos2([q1_, q2_]);"));
    assert!(!two.contains("f64::sin"), "{two}");
    // The kernel's text, line by line, inside the function.
    let body: Vec<&str> = two.lines().map(str::trim).collect();
    let start = body
        .iter()
        .position(|l| *l == "mod kinodyn_trig {")
        .unwrap();
    for (i, l) in TRIG_KERNEL_SOURCE.lines().enumerate() {
        assert_eq!(body[start + 1 + i], l.trim(), "kernel line {i}");
    }
    // Six angles of the chain: three calls; the sums q1 + q2, … by angle addition.
    let six = code(
        &Model::from_str(&chain::chain_toml(6), "chain6.toml").unwrap(),
        Target::Rust,
    );
    assert_eq!(six.matches("kinodyn_trig::sin_cos2(").count(), 3, "{six}");
    assert_eq!(six.matches("mod kinodyn_trig {").count(), 1);
}

#[test]
fn c_calls_libm() {
    let two = code(&Model::load("planar_2link").unwrap(), Target::C);
    assert!(!two.contains("kinodyn_trig"), "{two}");
    assert!(
        two.contains("= sin(q1_);") && two.contains("= cos(q2_);"),
        "{two}"
    );
}

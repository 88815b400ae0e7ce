//! Shared pieces of the analysis tests: the two-link arm's control form, written by
//! hand from the lecture's closed forms of M(q) and b(q, q̇).

use kinodyn::lie::ControlSystem;
use kinodyn_sym::{Expr, Symbol, parse};

fn s(n: &str) -> Symbol {
    Symbol::new(n)
}
fn p(e: &str) -> Expr {
    parse(e).unwrap_or_else(|err| panic!("{e}: {err}"))
}

/// The lecture's two-link arm (Example 2), B = [[1], [0]]: f = (q̇, −M⁻¹b), g = (0, M⁻¹B).
pub fn arm_joint1_only() -> ControlSystem {
    let m11 = "(m1*lc1^2 + m2*(l1^2 + lc2^2 + 2*l1*lc2*cos(q2)) + I1 + I2)";
    let m12 = "(m2*(lc2^2 + l1*lc2*cos(q2)) + I2)";
    let m22 = "(m2*lc2^2 + I2)";
    let h = "(m2*l1*lc2*sin(q2))";
    let b1 = format!(
        "(-{h}*q2_dot*q1_dot - {h}*(q1_dot + q2_dot)*q2_dot + (m1*lc1 + m2*l1)*g*sin(q1) + m2*lc2*g*sin(q1 + q2))"
    );
    let b2 = format!("({h}*q1_dot^2 + m2*lc2*g*sin(q1 + q2))");
    let det = format!("({m11}*{m22} - {m12}^2)");
    // M⁻¹ = [[m22, −m12], [−m12, m11]]/det
    let f3 = format!("-({m22}*{b1} - {m12}*{b2})/{det}");
    let f4 = format!("-(-{m12}*{b1} + {m11}*{b2})/{det}");
    ControlSystem::new(
        vec![s("q1"), s("q2"), s("q1_dot"), s("q2_dot")],
        vec![s("tau1")],
        vec![p("q1_dot"), p("q2_dot"), p(&f3), p(&f4)],
        vec![
            vec![p("0")],
            vec![p("0")],
            vec![p(&format!("{m22}/{det}"))],
            vec![p(&format!("-{m12}/{det}"))],
        ],
    )
}

/// The uniform-rod parameters of the peer benchmarks.
pub fn arm_parameters() -> Vec<(&'static str, f64)> {
    vec![
        ("l1", 1.0),
        ("lc1", 0.5),
        ("lc2", 0.5),
        ("m1", 1.0),
        ("m2", 1.0),
        ("I1", 1.0 / 12.0),
        ("I2", 1.0 / 12.0),
        ("g", 9.81),
    ]
}

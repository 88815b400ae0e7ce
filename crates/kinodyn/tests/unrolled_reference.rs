//! The unrolled recursive algorithms against Pinocchio and against the numeric
//! spatial algorithms, on the UR5 and the Panda arm (fingers locked) at the 20
//! states of `tests/data/spatial/*.json`: the committed generated Rust
//! (`benches/generated/*_dynamics.rs`, kept fresh by `unrolled_fresh.rs`), the
//! tapes, and the trace evaluated node by node, all to 1e-10 relative. The double
//! pendulum (continuous joint, signed axis, rotated inertias) through its tape.
//!
//! The Jacobians of the ABA by forward-mode differentiation of the trace: ∂q̈/∂τ
//! equals M⁻¹ (from Pinocchio's M), and ∂q̈/∂q, ∂q̈/∂q̇ agree with central
//! differences of the numeric ABA.

#[path = "unrolled_support/robots.rs"]
mod robots;

#[path = "../benches/generated/ur5_dynamics.rs"]
mod ur5;

#[path = "../benches/generated/panda_dynamics.rs"]
mod panda;

use kinodyn::spatial::{KinematicTree, forward_dynamics, inverse_dynamics, mass_matrix};
use kinodyn::unrolled::{Algorithm, unroll};
use nalgebra::{DMatrix, DVector};
use robots::{load, matrix, tree, vector};
use serde_json::Value;

/// |a − b| ≤ tol (1 + max|b|), entry by entry.
fn assert_close(what: &str, a: &[f64], b: &[f64], tol: f64) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    let scale = 1.0 + b.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    let err = a
        .iter()
        .zip(b)
        .fold(0.0f64, |m, (x, y)| m.max((x - y).abs()));
    assert!(
        err <= tol * scale,
        "{what}: error {err:e}\n{a:?}\nvs\n{b:?}"
    );
}

/// A generated function of three input arrays (ABA, RNEA).
type ThreeInputs<const N: usize> = fn(&[f64; N], &[f64; N], &[f64; N], &mut [f64; N]);

/// The generated functions of one robot.
struct Generated<const N: usize, const NN: usize> {
    aba: ThreeInputs<N>,
    rnea: ThreeInputs<N>,
    crba: fn(&[f64; N], &mut [f64; NN]),
}

fn array<const N: usize>(v: &DVector<f64>) -> [f64; N] {
    std::array::from_fn(|i| v[i])
}

fn rows(m: &DMatrix<f64>) -> Vec<f64> {
    let n = m.nrows();
    (0..n * n).map(|k| m[(k / n, k % n)]).collect()
}

fn join(parts: &[&DVector<f64>]) -> Vec<f64> {
    parts.iter().flat_map(|p| p.iter().copied()).collect()
}

fn state(s: &Value) -> [DVector<f64>; 4] {
    [
        vector(&s["q"]),
        vector(&s["v"]),
        vector(&s["tau"]),
        vector(&s["a"]),
    ]
}

/// The tapes and traces of the three algorithms against Pinocchio at every state.
fn check_programs(name: &str, data: &Value, tree: &KinematicTree) {
    let programs = [
        Algorithm::ForwardDynamics,
        Algorithm::InverseDynamics,
        Algorithm::MassMatrix,
    ]
    .map(|a| unroll(tree, a));
    let tapes = programs.each_ref().map(|p| p.tape());
    for (k, s) in data["states"].as_array().unwrap().iter().enumerate() {
        let what = |o: &str| format!("{name} state {k}: {o}");
        let [q, v, tau, a] = state(s);
        let expected = [
            join(&[&vector(&s["aba"])]),
            join(&[&vector(&s["tau_rnea"])]),
            rows(&matrix(&s["M"])),
        ];
        let inputs = [join(&[&q, &v, &tau]), join(&[&q, &v, &a]), join(&[&q])];
        for i in 0..3 {
            let alg = programs[i].algorithm.short_name();
            assert_close(
                &what(&format!("{alg} tape")),
                &tapes[i].eval_vec(&inputs[i]),
                &expected[i],
                1e-10,
            );
            assert_close(
                &what(&format!("{alg} trace")),
                &programs[i].eval(&inputs[i]),
                &expected[i],
                1e-10,
            );
        }
        // The numeric algorithms give the same (both are kinodyn's).
        assert_close(
            &what("numeric aba"),
            forward_dynamics(tree, &q, &v, &tau).as_slice(),
            &expected[0],
            1e-10,
        );
        assert_close(
            &what("numeric rnea"),
            inverse_dynamics(tree, &q, &v, &a).as_slice(),
            &expected[1],
            1e-10,
        );
        assert_close(
            &what("numeric crba"),
            &rows(&mass_matrix(tree, &q)),
            &expected[2],
            1e-10,
        );
    }
}

fn check_generated<const N: usize, const NN: usize>(name: &str, f: &Generated<N, NN>) {
    let data = load(name);
    let tree = tree(&data);
    assert_eq!(tree.dof(), N);
    check_programs(name, &data, &tree);
    for (k, s) in data["states"].as_array().unwrap().iter().enumerate() {
        let what = |o: &str| format!("{name} state {k}: generated {o}");
        let [q, v, tau, a] = state(s);
        let (q, v, tau, a) = (array(&q), array(&v), array(&tau), array(&a));
        let mut out = [0.0; N];
        (f.aba)(&q, &v, &tau, &mut out);
        assert_close(&what("aba"), &out, vector(&s["aba"]).as_slice(), 1e-10);
        (f.rnea)(&q, &v, &a, &mut out);
        assert_close(
            &what("rnea"),
            &out,
            vector(&s["tau_rnea"]).as_slice(),
            1e-10,
        );
        let mut m = [0.0; NN];
        (f.crba)(&q, &mut m);
        assert_close(&what("crba"), &m, &rows(&matrix(&s["M"])), 1e-10);
    }
}

#[test]
fn the_generated_ur5_code_and_tapes_agree_with_pinocchio() {
    check_generated(
        "ur5",
        &Generated {
            aba: ur5::ur5_aba,
            rnea: ur5::ur5_rnea,
            crba: ur5::ur5_crba,
        },
    );
}

#[test]
fn the_generated_panda_code_and_tapes_agree_with_pinocchio() {
    check_generated(
        "panda",
        &Generated {
            aba: panda::panda_aba,
            rnea: panda::panda_rnea,
            crba: panda::panda_crba,
        },
    );
}

#[test]
fn the_double_pendulum_tapes_agree_with_pinocchio() {
    let data = load("double_pendulum");
    check_programs("double_pendulum", &data, &tree(&data));
}

/// ∂q̈/∂(q, q̇, τ) by forward mode at the first states: ∂q̈/∂τ = M⁻¹ to 1e-9, the
/// rest against central differences (step 1e-6) of the numeric ABA to 1e-6.
fn check_jacobian(name: &str) {
    let data = load(name);
    let tree = tree(&data);
    let n = tree.dof();
    let program = unroll(&tree, Algorithm::ForwardDynamics).with_jacobian();
    let tape = program.tape();
    for s in data["states"].as_array().unwrap().iter().take(4) {
        let [q, v, tau, _] = state(s);
        let x = join(&[&q, &v, &tau]);
        let out = tape.eval_vec(&x);
        assert_close(
            &format!("{name}: values"),
            &out[..n],
            vector(&s["aba"]).as_slice(),
            1e-10,
        );
        assert_close(
            &format!("{name}: trace and tape"),
            &program.eval(&x),
            &out,
            1e-12,
        );
        let jac = |i: usize, j: usize| out[n + i * 3 * n + j];
        let m_inv = matrix(&s["M"]).try_inverse().unwrap();
        let d_tau: Vec<f64> = (0..n * n).map(|k| jac(k / n, 2 * n + k % n)).collect();
        assert_close(
            &format!("{name}: dqdd/dtau = M^-1"),
            &d_tau,
            &rows(&m_inv),
            1e-9,
        );
        let h = 1e-6;
        for part in 0..2 {
            let mut fd = Vec::with_capacity(n * n);
            let mut ad = Vec::with_capacity(n * n);
            for j in 0..n {
                let shifted = |d: f64| {
                    let (mut q, mut v) = (q.clone(), v.clone());
                    if part == 0 {
                        q[j] += d;
                    } else {
                        v[j] += d;
                    }
                    forward_dynamics(&tree, &q, &v, &tau)
                };
                let column = (shifted(h) - shifted(-h)) / (2.0 * h);
                for i in 0..n {
                    fd.push(column[i]);
                    ad.push(jac(i, part * n + j));
                }
            }
            let what = ["dqdd/dq", "dqdd/dv"][part];
            assert_close(&format!("{name}: {what}"), &ad, &fd, 1e-6);
        }
    }
}

#[test]
fn the_ur5_aba_jacobians_by_forward_mode_agree_with_differences() {
    check_jacobian("ur5");
}

#[test]
fn the_panda_aba_jacobians_by_forward_mode_agree_with_differences() {
    check_jacobian("panda");
}

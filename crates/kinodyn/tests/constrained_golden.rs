//! The compiled constrained forms of `unicycle_dynamic` against the SymPy values of
//! `tests/data/golden/unicycle_dynamic.json` (`tools/golden_models.py`, which solves
//! the multiplier form [K −A; Aᵀ 0][q̈; λ] = [Su − n; −Ȧᵀq̇] and the reduced form
//! independently): M, b, B, f, g, xdot, the energy, λ and the realising input.

mod common;

use common::golden::{self, assert_matrix_close, assert_vector_close};
use kinodyn::compiled::{Baumgarte, MultiplierSystem, ReducedSystem};
use kinodyn::sim::System;

const TOL: f64 = 1e-12;

fn rows(flat: &[f64], width: usize) -> Vec<Vec<f64>> {
    flat.chunks(width).map(<[f64]>::to_vec).collect()
}

#[test]
fn reduced_and_multiplier_forms_match_sympy() {
    let g = golden::load("unicycle_dynamic", None);
    let model = g.load_model();
    let reduced = ReducedSystem::from_model(&model).unwrap();
    let mult = MultiplierSystem::from_model(&model, Baumgarte::default()).unwrap();
    let (n, m, p) = (3, 2, 2);
    for case in &g.cases {
        let what = |k: &str| format!("{} {k}", case.label);
        let (q, v, u) = (
            case.vector("q").unwrap(),
            case.vector("v").unwrap(),
            case.vector("u").unwrap(),
        );
        let x: Vec<f64> = q.iter().chain(&v).copied().collect();
        let (mut mm, mut b, mut bm) = (vec![0.0; m * m], vec![0.0; m], vec![0.0; m * p]);
        reduced.terms(&x, &mut mm, &mut b, &mut bm);
        assert_matrix_close(&rows(&mm, m), &case.matrix("M").unwrap(), TOL, &what("M"));
        assert_vector_close(&b, &case.vector("b").unwrap(), TOL, &what("b"));
        assert_matrix_close(&rows(&bm, p), &case.matrix("B").unwrap(), TOL, &what("B"));
        let (mut f, mut gm) = (vec![0.0; n + m], vec![0.0; (n + m) * p]);
        reduced.drift_and_input_fields(&x, &mut f, &mut gm).unwrap();
        assert_vector_close(&f, &case.vector("f").unwrap(), TOL, &what("f"));
        assert_matrix_close(&rows(&gm, p), &case.matrix("g").unwrap(), TOL, &what("g"));
        let mut xdot = vec![0.0; n + m];
        reduced.rhs(0.0, &x, &u, &mut xdot).unwrap();
        assert_vector_close(&xdot, &case.vector("xdot").unwrap(), TOL, &what("xdot"));
        let e = reduced.energy(&x).unwrap();
        assert!((e - case.scalar("energy").unwrap()).abs() < TOL, "{e}");
        // tau = M v̇ + b is B u for the u that realises v̇; here B = I.
        let mut u_a = vec![0.0; p];
        reduced
            .input_for_pseudo_acceleration(&x, &case.vector("vdot").unwrap(), &mut u_a)
            .unwrap();
        assert_vector_close(&u_a, &case.vector("tau").unwrap(), TOL, &what("tau"));
        // The multiplier form at q̇ = Gv.
        let gq = case.matrix("G").unwrap();
        let qdot: Vec<f64> = gq
            .iter()
            .map(|r| r.iter().zip(&v).map(|(a, b)| a * b).sum())
            .collect();
        let xq: Vec<f64> = q.iter().chain(&qdot).copied().collect();
        let (mut qdd, mut lambda) = (vec![0.0; n], vec![0.0; 1]);
        mult.solve(&xq, &u, &mut qdd, &mut lambda).unwrap();
        assert_vector_close(
            &lambda,
            &case.vector("lambda").unwrap(),
            TOL,
            &what("lambda"),
        );
        assert!(mult.residual(&xq) < TOL);
        assert!((mult.energy(&xq).unwrap() - e).abs() < TOL);
        let (mut k, mut nb, mut s, mut at) =
            (vec![0.0; 9], vec![0.0; 3], vec![0.0; 6], vec![0.0; 3]);
        mult.terms(&xq, &mut k, &mut nb, &mut s, &mut at);
        assert_matrix_close(&rows(&k, n), &case.matrix("K").unwrap(), TOL, &what("K"));
        assert_vector_close(&nb, &case.vector("n").unwrap(), TOL, &what("n"));
        assert_matrix_close(&rows(&s, p), &case.matrix("S").unwrap(), TOL, &what("S"));
        let a: Vec<f64> = case.matrix("A").unwrap().iter().map(|r| r[0]).collect();
        assert_vector_close(&at, &a, TOL, &what("A"));
    }
}

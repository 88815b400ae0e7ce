//! Identities of the Euler-Lagrange equations at random states, each checked by an
//! independent route: the expression tree (kinodyn_sym::diff, eval) against the
//! normal-form derivation.

mod mechanics_support;

use kinodyn::mechanics::{EquationsOfMotion, equations_of_motion};
use kinodyn::model::Model;
use kinodyn_sym::{Expr, Symbol, diff};
use mechanics_support::{Rng, bindings, close, ev, ev_mat, models, random_state};
use nalgebra::DMatrix;

const STATES: usize = 8;

/// T built on the tree: from the bodies' velocities ṗ = Σ ∂p/∂qⱼ q̇ⱼ and θ̇, or from
/// the given M.
fn tree_kinetic_energy(model: &Model, eom: &EquationsOfMotion) -> Expr {
    let qd: Vec<Expr> = eom.qdot.iter().map(|&s| Expr::symbol(s)).collect();
    let rate =
        |e: &Expr| Expr::add_all(eom.q.iter().zip(&qd).map(|(&q, v)| diff(e, q) * v.clone()));
    let half = Expr::num(kinodyn_sym::Rational::new(1, 2));
    match model.mass_matrix() {
        Some(m) => {
            let mut terms = Vec::new();
            for i in 0..m.len() {
                for j in 0..m.len() {
                    terms.push(half.clone() * m[i][j].clone() * qd[i].clone() * qd[j].clone());
                }
            }
            Expr::add_all(terms)
        }
        None => Expr::add_all(model.bodies().iter().flat_map(|b| {
            let mut t: Vec<Expr> = b
                .position
                .iter()
                .map(|p| half.clone() * b.mass.clone() * rate(p).powi(2))
                .collect();
            if let (Some(i), Some(a)) = (&b.inertia, &b.angle) {
                t.push(half.clone() * i.clone() * rate(a).powi(2));
            }
            t
        })),
    }
}

/// V built on the tree: −Σ m gᵀp plus the file's potential.
fn tree_potential(model: &Model) -> Expr {
    let mut terms: Vec<Expr> = model.potential().into_iter().cloned().collect();
    if let Some(g) = model.gravity() {
        for b in model.bodies() {
            for (p, gi) in b.position.iter().zip(g) {
                terms.push(-(b.mass.clone() * gi.clone() * p.clone()));
            }
        }
    }
    Expr::add_all(terms)
}

fn sym(s: Symbol) -> Expr {
    Expr::symbol(s)
}

#[test]
fn bias_equals_the_lagrangian_route() {
    // bᵢ = Σⱼ ∂²T/∂q̇ᵢ∂qⱼ q̇ⱼ − ∂T/∂qᵢ + ∂V/∂qᵢ − fᵢ + ∂R/∂q̇ᵢ, all on the tree.
    let mut rng = Rng(11);
    for model in models() {
        let eom = equations_of_motion(&model).unwrap();
        let n = eom.q.len();
        let t = tree_kinetic_energy(&model, &eom);
        let v = tree_potential(&model);
        let b_tree: Vec<Expr> = (0..n)
            .map(|i| {
                let dt_dqd = diff(&t, eom.qdot[i]);
                let mut terms: Vec<Expr> = (0..n)
                    .map(|j| diff(&dt_dqd, eom.q[j]) * sym(eom.qdot[j]))
                    .collect();
                terms.push(-diff(&t, eom.q[i]));
                terms.push(diff(&v, eom.q[i]));
                if let Some(f) = model.forces() {
                    terms.push(-f[i].clone());
                }
                if let Some(r) = model.dissipation() {
                    terms.push(diff(r, eom.qdot[i]));
                }
                Expr::add_all(terms)
            })
            .collect();
        for _ in 0..STATES {
            let x = random_state(&mut rng, n);
            let bnd = bindings(&model, &eom, &x, &[]);
            for i in 0..n {
                let (got, want) = (ev(&eom.b[i], &bnd), ev(&b_tree[i], &bnd));
                assert!(
                    close(got, want, 1e-10),
                    "{} b[{i}]: {got} vs {want}",
                    model.name()
                );
            }
            let (tt, te) = (ev(&eom.kinetic_energy, &bnd), ev(&t, &bnd));
            assert!(close(tt, te, 1e-12), "{} T: {tt} vs {te}", model.name());
            let (vv, ve) = (ev(&eom.potential, &bnd), ev(&v, &bnd));
            assert!(close(vv, ve, 1e-12), "{} V: {vv} vs {ve}", model.name());
        }
    }
}

#[test]
fn mass_matrix_is_symmetric_positive_definite() {
    let mut rng = Rng(12);
    for model in models() {
        let eom = equations_of_motion(&model).unwrap();
        let n = eom.q.len();
        for _ in 0..STATES {
            let x = random_state(&mut rng, n);
            let m = ev_mat(&eom.mass_matrix, &bindings(&model, &eom, &x, &[]));
            for i in 0..n {
                for j in 0..n {
                    assert_eq!(m[i][j], m[j][i], "{} M not symmetric", model.name());
                }
            }
            let mm = DMatrix::from_fn(n, n, |i, j| m[i][j]);
            assert!(
                mm.cholesky().is_some(),
                "{} M not positive definite at {x:?}",
                model.name()
            );
        }
    }
}

#[test]
fn mdot_minus_2c_is_skew_and_c_qdot_completes_b() {
    let mut rng = Rng(13);
    for model in models() {
        let eom = equations_of_motion(&model).unwrap();
        let n = eom.q.len();
        // Ṁ = Σₖ ∂M/∂qₖ q̇ₖ on the tree.
        let mdot: Vec<Vec<Expr>> = eom
            .mass_matrix
            .iter()
            .map(|r| {
                r.iter()
                    .map(|e| Expr::add_all((0..n).map(|k| diff(e, eom.q[k]) * sym(eom.qdot[k]))))
                    .collect()
            })
            .collect();
        for _ in 0..STATES {
            let x = random_state(&mut rng, n);
            let bnd = bindings(&model, &eom, &x, &[]);
            let md = ev_mat(&mdot, &bnd);
            let c = ev_mat(&eom.coriolis, &bnd);
            for i in 0..n {
                for j in 0..n {
                    let s = (md[i][j] - 2.0 * c[i][j]) + (md[j][i] - 2.0 * c[j][i]);
                    assert!(
                        s.abs() < 1e-10,
                        "{} (Ṁ − 2C) not skew at ({i},{j}): {s}",
                        model.name()
                    );
                }
                let cq: f64 = (0..n).map(|j| c[i][j] * x[n + j]).sum();
                let lhs = cq + ev(&eom.gravity[i], &bnd) - ev(&eom.external[i], &bnd);
                let b = ev(&eom.b[i], &bnd);
                assert!(
                    close(lhs, b, 1e-10),
                    "{} Cq̇ + ∇V − f = {lhs}, b = {b}",
                    model.name()
                );
            }
        }
    }
}

#[test]
fn bodies_mass_matrix_equals_sum_of_jacobian_products() {
    // M = Σ m JᵀJ + I JωᵀJω with the Jacobians on the tree, for the 3-link chain.
    let model = Model::from_str(&mechanics_support::chain::chain_toml(3), "c3.toml").unwrap();
    let eom = equations_of_motion(&model).unwrap();
    let q = &eom.q;
    let mut rng = Rng(14);
    for _ in 0..STATES {
        let x = random_state(&mut rng, 3);
        let bnd = bindings(&model, &eom, &x, &[]);
        let m = ev_mat(&eom.mass_matrix, &bnd);
        for i in 0..3 {
            for j in 0..3 {
                let mut want = 0.0;
                for b in model.bodies() {
                    let mass = ev(&b.mass, &bnd);
                    for p in &b.position {
                        want += mass * ev(&diff(p, q[i]), &bnd) * ev(&diff(p, q[j]), &bnd);
                    }
                    let (inertia, angle) = (b.inertia.as_ref().unwrap(), b.angle.as_ref().unwrap());
                    want += ev(inertia, &bnd)
                        * ev(&diff(angle, q[i]), &bnd)
                        * ev(&diff(angle, q[j]), &bnd);
                }
                assert!(
                    close(m[i][j], want, 1e-12),
                    "M[{i}][{j}] {} vs {want}",
                    m[i][j]
                );
            }
        }
    }
}

#[test]
fn velocity_product_terms_complete_b_in_normal_form() {
    // Ṁq̇ − ½∇(q̇ᵀMq̇) by its own formula, plus ∇V − f_ext, is b (which is built from C q̇).
    for model in models() {
        let eom = equations_of_motion(&model).unwrap();
        let v = kinodyn::mechanics::velocity_product_terms(&eom.mass_matrix, &eom.q, &eom.qdot);
        for i in 0..eom.q.len() {
            let sum = v[i].clone() + eom.gravity[i].clone() - eom.external[i].clone();
            assert!(
                kinodyn_sym::equivalent(&sum, &eom.b[i]),
                "{} b[{i}]",
                model.name()
            );
        }
    }
}

//! The compiled evaluators against the expression tree (kinodyn_sym::eval), a dense
//! inverse (nalgebra), central finite differences and energy conservation.

mod mechanics_support;

use kinodyn::compiled::{CompiledDynamics, CompiledKinematics};
use kinodyn::mechanics::{MechanicsError, equations_of_motion};
use kinodyn::model::Model;
use kinodyn_sym::Symbol;
use mechanics_support::{Rng, bindings, close, ev, ev_mat, models, random_state};
use nalgebra::{DMatrix, DVector};

const STATES: usize = 6;

fn flat(m: &[Vec<f64>]) -> Vec<f64> {
    m.iter().flatten().copied().collect()
}

#[test]
fn compiled_terms_equal_tree_evaluation() {
    let mut rng = Rng(21);
    for model in models() {
        let eom = equations_of_motion(&model).unwrap();
        let (n, m) = (eom.q.len(), eom.inputs.len());
        let folded = CompiledDynamics::from_model(&model).unwrap();
        // Parameters as inputs, set to other values than the model's.
        let params: Vec<_> = model.parameters().iter().map(|p| p.symbol).collect();
        let other: Vec<(String, f64)> = model
            .parameters()
            .iter()
            .map(|p| (p.name.clone(), p.value * 1.3 + 0.01))
            .collect();
        let other_ref: Vec<(&str, f64)> = other.iter().map(|(s, v)| (s.as_str(), *v)).collect();
        let model2 = model.with_params(&other_ref).unwrap();
        let values: Vec<f64> = model.parameters().iter().map(|p| p.value).collect();
        let mut inputs = CompiledDynamics::with_parameter_inputs(&eom, &params, &values).unwrap();
        inputs.set_parameters(&other.iter().map(|(_, v)| *v).collect::<Vec<_>>());
        for _ in 0..STATES {
            let x = random_state(&mut rng, n);
            for (cd, md) in [(&folded, &model), (&inputs, &model2)] {
                let bnd = bindings(md, &eom, &x, &[]);
                let (mut mm, mut b, mut bm) = (vec![0.0; n * n], vec![0.0; n], vec![0.0; n * m]);
                cd.terms(&x, &mut mm, &mut b, &mut bm);
                let want_m = flat(&ev_mat(&eom.mass_matrix, &bnd));
                let want_b: Vec<f64> = eom.b.iter().map(|e| ev(e, &bnd)).collect();
                let want_bm = flat(&ev_mat(&eom.input_matrix, &bnd));
                for (g, w) in mm
                    .iter()
                    .chain(&b)
                    .chain(&bm)
                    .zip(want_m.iter().chain(&want_b).chain(&want_bm))
                {
                    assert!(close(*g, *w, 1e-11), "{}: {g} vs {w}", model.name());
                }
                let e = ev(&eom.kinetic_energy, &bnd) + ev(&eom.potential, &bnd);
                assert!(close(cd.energy(&x), e, 1e-11), "{} energy", model.name());
            }
        }
    }
}

#[test]
fn control_form_agrees_with_a_dense_inverse() {
    let mut rng = Rng(22);
    for model in models() {
        let eom = equations_of_motion(&model).unwrap();
        let (n, m) = (eom.q.len(), eom.inputs.len());
        let cd = CompiledDynamics::from_model(&model).unwrap();
        for _ in 0..STATES {
            let x = random_state(&mut rng, n);
            let u: Vec<f64> = (0..m).map(|_| rng.uniform(-1.0, 1.0)).collect();
            let bnd = bindings(&model, &eom, &x, &[]);
            let mm = ev_mat(&eom.mass_matrix, &bnd);
            let inv = DMatrix::from_fn(n, n, |i, j| mm[i][j])
                .try_inverse()
                .unwrap();
            let b = DVector::from_iterator(n, eom.b.iter().map(|e| ev(e, &bnd)));
            let bmat = ev_mat(&eom.input_matrix, &bnd);
            let bm = DMatrix::from_fn(n, m, |i, j| bmat[i][j]);
            let f_low = -&inv * &b;
            let g_low = &inv * &bm;
            let (mut f, mut g) = (vec![0.0; 2 * n], vec![0.0; 2 * n * m]);
            cd.drift_and_input_fields(&x, &mut f, &mut g).unwrap();
            let mut xdot = vec![0.0; 2 * n];
            cd.xdot(&x, &u, &mut xdot).unwrap();
            for i in 0..n {
                assert_eq!(f[i], x[n + i]);
                assert!(
                    close(f[n + i], f_low[i], 1e-10),
                    "{} f: {} vs {}",
                    model.name(),
                    f[n + i],
                    f_low[i]
                );
                let mut fu = f[n + i];
                for c in 0..m {
                    assert_eq!(g[i * m + c], 0.0);
                    assert!(
                        close(g[(n + i) * m + c], g_low[(i, c)], 1e-10),
                        "{} g",
                        model.name()
                    );
                    fu += g_low[(i, c)] * u[c];
                }
                assert!(
                    close(xdot[n + i], fu, 1e-10),
                    "{} xdot = f + g u",
                    model.name()
                );
            }
            // Inverse dynamics: τ = M q̈ + b gives back B u.
            let mut tau = vec![0.0; n];
            cd.inverse_dynamics(&x, &xdot[n..], &mut tau);
            for i in 0..n {
                let bu: f64 = (0..m).map(|c| bmat[i][c] * u[c]).sum();
                assert!(
                    (tau[i] - bu).abs() < 1e-9 * (1.0 + b[i].abs()),
                    "{} τ",
                    model.name()
                );
            }
        }
    }
}

#[test]
fn jacobians_equal_central_differences() {
    let mut rng = Rng(23);
    for model in models() {
        let eom = equations_of_motion(&model).unwrap();
        let (n, m) = (eom.q.len(), eom.inputs.len());
        let w = 2 * n;
        let cd = CompiledDynamics::from_model(&model).unwrap();
        for _ in 0..3 {
            let x = random_state(&mut rng, n);
            let u: Vec<f64> = (0..m).map(|_| rng.uniform(-1.0, 1.0)).collect();
            let (mut a, mut bu) = (vec![0.0; w * w], vec![0.0; w * m]);
            cd.jacobians(&x, &u, &mut a, &mut bu).unwrap();
            let h = 1e-6;
            let (mut fp, mut fm) = (vec![0.0; w], vec![0.0; w]);
            for j in 0..w + m {
                let (mut xp, mut xm, mut up, mut um) = (x.clone(), x.clone(), u.clone(), u.clone());
                if j < w {
                    xp[j] += h;
                    xm[j] -= h;
                } else {
                    up[j - w] += h;
                    um[j - w] -= h;
                }
                cd.xdot(&xp, &up, &mut fp).unwrap();
                cd.xdot(&xm, &um, &mut fm).unwrap();
                for i in 0..w {
                    let fd = (fp[i] - fm[i]) / (2.0 * h);
                    let got = if j < w {
                        a[i * w + j]
                    } else {
                        bu[i * m + j - w]
                    };
                    assert!(
                        (got - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                        "{} ∂ẋ{i}/∂{j}: {got} vs {fd}",
                        model.name()
                    );
                }
            }
        }
    }
}

fn rk4(cd: &CompiledDynamics, x: &mut [f64], dt: f64, u: &[f64]) {
    let w = x.len();
    let (mut k1, mut k2, mut k3, mut k4, mut y) = (
        vec![0.0; w],
        vec![0.0; w],
        vec![0.0; w],
        vec![0.0; w],
        vec![0.0; w],
    );
    cd.xdot(x, u, &mut k1).unwrap();
    for i in 0..w {
        y[i] = x[i] + 0.5 * dt * k1[i];
    }
    cd.xdot(&y, u, &mut k2).unwrap();
    for i in 0..w {
        y[i] = x[i] + 0.5 * dt * k2[i];
    }
    cd.xdot(&y, u, &mut k3).unwrap();
    for i in 0..w {
        y[i] = x[i] + dt * k3[i];
    }
    cd.xdot(&y, u, &mut k4).unwrap();
    for i in 0..w {
        x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
    }
}

#[test]
fn two_link_arm_conserves_energy() {
    let cd = CompiledDynamics::from_model(&Model::load("planar_2link").unwrap()).unwrap();
    let mut x = vec![1.2, -0.7, 0.5, 1.5];
    let e0 = cd.energy(&x);
    let mut moved = 0.0f64;
    for _ in 0..2000 {
        rk4(&cd, &mut x, 1e-3, &[0.0, 0.0]);
        moved = moved.max((x[0] - 1.2).abs());
    }
    let drift = (cd.energy(&x) - e0).abs() / e0.abs();
    assert!(moved > 0.1, "the arm swings");
    assert!(drift < 1e-8, "relative energy drift {drift}");
    // With a torque the energy changes: the check above can fail.
    let mut y = vec![1.2, -0.7, 0.5, 1.5];
    for _ in 0..200 {
        rk4(&cd, &mut y, 1e-3, &[1.0, 0.0]);
    }
    assert!((cd.energy(&y) - e0).abs() > 1e-3);
}

#[test]
fn indefinite_mass_matrix_is_an_error_value() {
    let text = "format = 1\n[coordinates]\nx = {}\ny = {}\n[parameters]\na = 2.0\n[dynamics]\nmass_matrix = [[1, \"a\"], [\"a\", 1]]\n";
    let model = Model::from_str(text, "bad.toml").unwrap();
    let cd = CompiledDynamics::from_model(&model).unwrap();
    let mut out = [0.0; 4];
    let err = cd.xdot(&[0.0; 4], &[], &mut out).unwrap_err();
    assert_eq!(err.pivot, 1);
    assert!((err.value - (1.0 - 4.0)).abs() < 1e-12);
}

#[test]
fn unbound_and_non_finite_parameters_are_errors() {
    let model = Model::load("planar_2link").unwrap();
    let eom = equations_of_motion(&model).unwrap();
    assert!(matches!(
        CompiledDynamics::new(&eom, &[]).unwrap_err(),
        MechanicsError::Compile(_)
    ));
    let mut values: Vec<_> = model
        .parameters()
        .iter()
        .map(|p| (p.symbol, p.value))
        .collect();
    values[0].1 = f64::NAN;
    assert!(matches!(
        CompiledDynamics::new(&eom, &values).unwrap_err(),
        MechanicsError::NonFiniteParameter { .. }
    ));
}

#[test]
fn kinematic_models_evaluate_g_v() {
    for name in ["unicycle", "car_rwd", "car_fwd", "differential_drive"] {
        let model = Model::load(name).unwrap();
        let Some(g) = model.kinematics_g() else {
            continue;
        };
        let ck = CompiledKinematics::from_model(&model).unwrap();
        let (n, m) = (g.len(), g[0].len());
        let q: Vec<Symbol> = model.coordinate_symbols();
        let mut rng = Rng(24);
        for _ in 0..STATES {
            let qv: Vec<f64> = (0..n).map(|_| rng.uniform(-1.2, 1.2)).collect();
            let v: Vec<f64> = (0..m).map(|_| rng.uniform(-1.0, 1.0)).collect();
            let mut bnd = model.parameter_values();
            for (s, x) in q.iter().zip(&qv) {
                bnd.insert(*s, *x);
            }
            let gv = ev_mat(g, &bnd);
            let mut out = vec![0.0; n];
            ck.xdot(&qv, &v, &mut out);
            for i in 0..n {
                let want: f64 = (0..m).map(|c| gv[i][c] * v[c]).sum();
                assert!(close(out[i], want, 1e-12), "{name} q̇[{i}]");
            }
            let (mut a, mut b) = (vec![0.0; n * n], vec![0.0; n * m]);
            ck.jacobians(&qv, &v, &mut a, &mut b);
            for (got, want) in b.iter().zip(flat(&gv)) {
                assert!(close(*got, want, 1e-12), "{name} G");
            }
            let h = 1e-6;
            let (mut fp, mut fm) = (vec![0.0; n], vec![0.0; n]);
            for j in 0..n {
                let (mut qp, mut qm) = (qv.clone(), qv.clone());
                qp[j] += h;
                qm[j] -= h;
                ck.xdot(&qp, &v, &mut fp);
                ck.xdot(&qm, &v, &mut fm);
                for i in 0..n {
                    let fd = (fp[i] - fm[i]) / (2.0 * h);
                    assert!(
                        (a[i * n + j] - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                        "{name} ∂q̇{i}/∂q{j}"
                    );
                }
            }
        }
    }
}

//! The built-in models as loaded agree with the SymPy reference values of
//! `tests/data/golden/` (written by `tools/golden_models.py`) wherever the loader alone
//! gives the value: the given M(q) or K(q), B(q) or S(q), G(q), q̇ = G(q)v, AᵀG, and the
//! energy ½q̇ᵀMq̇ + V of a model whose mass matrix is given. The derived quantities
//! (b, C, f, g, tau, dfdx, ...) are compared by the mechanics tests.

mod common;

use common::golden::{self, Golden, assert_matrix_close, assert_vector_close, close};
use kinodyn::model::{Model, builtin};
use kinodyn_sym::{Expr, Symbol, eval};
use std::collections::HashMap;

const TOL: f64 = 1e-13;

fn values(rows: &[Vec<Expr>], b: &HashMap<Symbol, f64>) -> Vec<Vec<f64>> {
    rows.iter()
        .map(|r| r.iter().map(|e| eval(e, b).unwrap()).collect())
        .collect()
}

fn times(a: &[Vec<f64>], v: &[f64]) -> Vec<f64> {
    a.iter()
        .map(|r| r.iter().zip(v).map(|(x, y)| x * y).sum())
        .collect()
}

fn product(a: &[Vec<f64>], b: &[Vec<f64>]) -> Vec<Vec<f64>> {
    let cols = b.first().map_or(0, Vec::len);
    a.iter()
        .map(|r| {
            (0..cols)
                .map(|j| r.iter().zip(b).map(|(x, row)| x * row[j]).sum())
                .collect()
        })
        .collect()
}

#[test]
fn every_builtin_model_and_variant_has_a_golden_file_and_no_other_is_there() {
    let mut expected = Vec::new();
    for b in builtin::ALL {
        let m = Model::load(b.name).unwrap();
        expected.push(format!("{}.json", b.name));
        for (v, _) in m.variants() {
            expected.push(format!("{}.{v}.json", b.name));
        }
    }
    expected.sort();
    let found: Vec<String> = golden::all().into_iter().map(|g| g.file).collect();
    assert_eq!(found, expected);
}

#[test]
fn headers_name_the_model_as_loaded() {
    for g in golden::all() {
        let m = g.load_model();
        let what = &g.file;
        assert_eq!(g.kind, m.kind().as_str(), "{what}: kind");
        assert_eq!(g.coordinates, m.coordinate_names(), "{what}: coordinates");
        let mut params: Vec<(String, f64)> = m
            .parameters()
            .iter()
            .map(|p| (p.name.clone(), p.default))
            .collect();
        params.sort_by(|a, b| a.0.cmp(&b.0));
        // 17 significant digits read back to the same f64
        assert_eq!(g.parameters, params, "{what}: parameters");
        let pseudo = m.kinematics_inputs().map(<[String]>::to_vec);
        match g.kind.as_str() {
            "dynamic" => {
                assert!(g.pseudo_velocities.is_empty(), "{what}");
                assert_eq!(g.inputs, m.inputs(), "{what}: inputs");
            }
            "kinematic" => {
                assert_eq!(Some(g.pseudo_velocities.clone()), pseudo, "{what}");
                assert_eq!(g.inputs, g.pseudo_velocities, "{what}: inputs are v");
            }
            _ => {
                assert_eq!(Some(g.pseudo_velocities.clone()), pseudo, "{what}");
                assert_eq!(g.inputs, m.inputs(), "{what}: inputs");
            }
        }
        assert_eq!(g.cases.len(), 3, "{what}: three cases");
    }
}

/// M (or K), B (or S) and the energy of the models that give a mass matrix.
#[test]
fn given_mass_and_input_matrices_match() {
    let mut checked = 0;
    for g in golden::all() {
        let m = g.load_model();
        let (m_key, b_key) = match g.kind.as_str() {
            "dynamic" => ("M", "B"),
            "nonholonomic_dynamic" => ("K", "S"),
            _ => continue,
        };
        for case in &g.cases {
            let what = format!("{} ({})", g.file, case.label);
            let at = g.bindings(&m, case);
            let b = values(m.input_matrix().unwrap(), &at);
            assert_matrix_close(
                &b,
                &case.matrix(b_key).unwrap(),
                TOL,
                &format!("{what} {b_key}"),
            );
            let Some(mm) = m.mass_matrix() else {
                assert!(!m.bodies().is_empty(), "{what}: bodies give M");
                continue;
            };
            let mv = values(mm, &at);
            assert_matrix_close(
                &mv,
                &case.matrix(m_key).unwrap(),
                TOL,
                &format!("{what} {m_key}"),
            );
            // T + V with T = ½ q̇ᵀMq̇ (dynamic) or ½ (Gv)ᵀK(Gv) (nonholonomic)
            let qdot = match case.vector("qdot") {
                Some(qd) => qd,
                None => times(&case.matrix("G").unwrap(), &case.vector("v").unwrap()),
            };
            let t: f64 = 0.5
                * qdot
                    .iter()
                    .zip(times(&mv, &qdot))
                    .map(|(a, b)| a * b)
                    .sum::<f64>();
            let v = m.potential().map_or(0.0, |p| eval(p, &at).unwrap());
            let want = case.scalar("energy").unwrap();
            assert!(
                close(t + v, want, TOL),
                "{what}: energy {} vs golden {want}",
                t + v
            );
            checked += 1;
        }
    }
    // pendulum (2), planar_2link (2), boat (2), unicycle_dynamic: 7 files × 3 cases
    assert_eq!(checked, 21);
}

/// G, q̇ = G v and AᵀG of the models that give G.
#[test]
fn kinematics_match() {
    let mut checked = 0;
    for g in golden::all() {
        let m = g.load_model();
        let Some(gm) = m.kinematics_g() else { continue };
        for case in &g.cases {
            let what = format!("{} ({})", g.file, case.label);
            let at = g.bindings(&m, case);
            let gv = values(gm, &at);
            assert_matrix_close(&gv, &case.matrix("G").unwrap(), TOL, &format!("{what} G"));
            let v = case.vector("v").unwrap();
            let qdot = times(&gv, &v);
            if g.kind == "kinematic" {
                assert_vector_close(
                    &qdot,
                    &case.vector("xdot").unwrap(),
                    TOL,
                    &format!("{what} xdot"),
                );
                assert_matrix_close(&gv, &case.matrix("g").unwrap(), TOL, &format!("{what} g"));
            } else {
                let xdot = case.vector("xdot").unwrap();
                assert_vector_close(
                    &qdot,
                    &xdot[..qdot.len()],
                    TOL,
                    &format!("{what} xdot[..n]"),
                );
            }
            let at_g = product(&values(m.pfaffian(), &at), &gv);
            assert_matrix_close(
                &at_g,
                &case.matrix("AtG").unwrap(),
                TOL,
                &format!("{what} AtG"),
            );
            assert!(
                at_g.iter().flatten().all(|x| x.abs() < 1e-14),
                "{what}: AᵀG = 0"
            );
            checked += 1;
        }
    }
    // unicycle, differential_drive, car_rwd, car_fwd (each also as its dynamic
    // extension), unicycle_dynamic
    assert_eq!(checked, 27);
}

/// Each case holds the keys of its kind (tools/README.md), sized for the model's state.
#[test]
fn cases_hold_the_keys_of_their_kind() {
    let keys: &[(&str, &[&str])] = &[
        (
            "dynamic",
            &[
                "q", "qdot", "u", "qddot", "M", "b", "B", "C", "gravity", "f", "g", "xdot", "tau",
                "dfdx", "dfdu", "energy",
            ],
        ),
        (
            "kinematic",
            &["q", "v", "G", "xdot", "AtG", "f", "g", "dfdx", "dfdu"],
        ),
        (
            "dynamic_extension",
            &["q", "v", "u", "G", "AtG", "f", "g", "xdot", "dfdx", "dfdu"],
        ),
        (
            "nonholonomic_dynamic",
            &[
                "q", "v", "u", "vdot", "K", "S", "G", "AtG", "M", "b", "B", "f", "g", "xdot",
                "tau", "dfdx", "dfdu", "lambda", "energy",
            ],
        ),
    ];
    for g in golden::all() {
        let (_, want) = keys.iter().find(|(k, _)| *k == g.kind).unwrap();
        let n = g.coordinates.len();
        for case in &g.cases {
            for k in *want {
                assert!(case.has(k), "{} ({}): no `{k}`", g.file, case.label);
            }
            let state = match g.kind.as_str() {
                "dynamic" => 2 * n,
                "kinematic" => n,
                _ => n + g.pseudo_velocities.len(),
            };
            let dfdx = case.matrix("dfdx").unwrap();
            assert_eq!(dfdx.len(), state, "{}: dfdx rows", g.file);
            assert!(
                dfdx.iter().all(|r| r.len() == state),
                "{}: dfdx columns",
                g.file
            );
            assert_eq!(
                case.vector("xdot").unwrap().len(),
                state,
                "{}: xdot",
                g.file
            );
        }
    }
    let g: Golden = golden::load("planar_2link", Some("joint1_only"));
    assert_eq!(g.variant.as_deref(), Some("joint1_only"));
    assert!(g.symbolic.contains_key("M") && g.symbolic.contains_key("b"));
}

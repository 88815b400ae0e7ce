//! The analysis against SymPy: brackets, growth vectors, null spaces, potentials and
//! the arm's linearisation, from tests/data/analysis_reference.json (written by
//! tools/analysis_reference.py; the Rust suite does not need Python).

use kinodyn::constraints::feasible_directions::{columns, feasible_directions};
use kinodyn::constraints::integrability::potential;
use kinodyn::lie::accessibility::accessibility;
use kinodyn::lie::generic_rank::{SamplePoints, evaluate_field, numeric_rank};
use kinodyn::lie::{lie_bracket, linearize};
use kinodyn_sym::{Expr, Symbol, equivalent, eval, normal, parse};
use rustc_hash::FxHashMap;
use serde_json::Value;
use std::f64::consts::PI;

mod analysis_support;
use analysis_support::{arm_joint1_only, arm_parameters};

fn reference() -> Value {
    let text = include_str!("data/analysis_reference.json");
    let v: Value = serde_json::from_str(text).unwrap();
    assert_eq!(v["generated_by"], "tools/analysis_reference.py");
    v
}

fn exprs(v: &Value) -> Vec<Expr> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|e| parse(e.as_str().unwrap()).unwrap_or_else(|err| panic!("{e}: {err}")))
        .collect()
}
fn matrix(v: &Value) -> Vec<Vec<Expr>> {
    v.as_array().unwrap().iter().map(exprs).collect()
}
fn state(v: &Value) -> Vec<Symbol> {
    v.as_array()
        .unwrap()
        .iter()
        .map(|s| Symbol::new(s.as_str().unwrap()))
        .collect()
}
fn params(v: &Value) -> FxHashMap<Symbol, f64> {
    v.as_object()
        .unwrap()
        .iter()
        .map(|(k, x)| (Symbol::new(k), x.as_f64().unwrap()))
        .collect()
}

#[test]
fn brackets_and_growth_vectors_match_sympy() {
    let r = reference();
    let vehicles = r["vehicles"].as_array().unwrap();
    assert_eq!(vehicles.len(), 9);
    for v in vehicles {
        let name = v["name"].as_str().unwrap();
        let q = state(&v["state"]);
        let f = matrix(&v["fields"]);
        let b12 = lie_bracket(&f[0], &f[1], &q);
        let b112 = lie_bracket(&f[0], &b12, &q);
        let b212 = lie_bracket(&f[1], &b12, &q);
        for (word, ours) in [
            ("[g1, g2]", &b12),
            ("[g1, [g1, g2]]", &b112),
            ("[g2, [g1, g2]]", &b212),
        ] {
            let theirs = exprs(&v["brackets"][word]);
            for (a, b) in ours.iter().zip(&theirs) {
                assert!(equivalent(a, b), "{name} {word}: {a} vs SymPy {b}");
            }
        }
        let pts = SamplePoints::new(&q, &params(&v["parameters"]), 5, 11);
        let names = ["g1".to_string(), "g2".to_string()];
        let acc = accessibility(&f, &names, &q, &pts, None).unwrap();
        let expected: Vec<usize> = v["growth_vector"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_u64().unwrap() as usize)
            .collect();
        assert_eq!(acc.growth_vector, expected, "{name}");
    }
}

#[test]
fn null_spaces_match_sympy_by_span() {
    let r = reference();
    for c in r["null_spaces"].as_array().unwrap() {
        let name = c["name"].as_str().unwrap();
        let q = state(&c["state"]);
        let a = matrix(&c["a"]);
        let theirs = matrix(&c["G"]);
        // SymPy's G annihilates A in our normal form ...
        for ai in &a {
            for gj in columns(&theirs) {
                let dot = Expr::add_all(ai.iter().zip(&gj).map(|(x, y)| x * y));
                assert!(normal(&dot).is_zero(), "{name}");
            }
        }
        // ... and spans what ours spans, at random points.
        let ours = feasible_directions(&a, q.len());
        let pts = SamplePoints::new(&q, &params(&c["parameters"]), 5, 12);
        let vals = |g: &[Vec<Expr>]| -> Vec<Vec<Option<Vec<f64>>>> {
            columns(g)
                .iter()
                .map(|c| evaluate_field(c, &pts).unwrap())
                .collect()
        };
        let (vo, vt) = (vals(&ours), vals(&theirs));
        for p in 0..pts.points.len() {
            let at = |v: &[Vec<Option<Vec<f64>>>]| -> Option<Vec<Vec<f64>>> {
                v.iter().map(|c| c[p].clone()).collect()
            };
            let (Some(o), Some(t)) = (at(&vo), at(&vt)) else {
                continue;
            };
            let both: Vec<Vec<f64>> = o.iter().chain(&t).cloned().collect();
            assert_eq!(numeric_rank(&o), numeric_rank(&t), "{name}");
            assert_eq!(
                numeric_rank(&both),
                numeric_rank(&t),
                "{name}: spans differ"
            );
        }
    }
}

#[test]
fn potentials_match_sympy_up_to_a_constant() {
    let r = reference();
    for c in r["potentials"].as_array().unwrap() {
        let q = state(&c["state"]);
        let a = exprs(&c["a"]);
        let theirs = parse(c["h"].as_str().unwrap()).unwrap();
        let ours = potential(&a, &q).unwrap_or_else(|| panic!("no h for {:?}", c["a"]));
        let diff_at = |k: f64| {
            let at: FxHashMap<Symbol, f64> = q
                .iter()
                .enumerate()
                .map(|(i, s)| (*s, k * (i as f64 + 1.0) - 0.4))
                .collect();
            eval(&ours, &at).unwrap() - eval(&theirs, &at).unwrap()
        };
        assert!(
            (diff_at(0.3) - diff_at(-0.7)).abs() < 1e-12,
            "{ours} vs {theirs}"
        );
    }
}

#[test]
fn arm_linearization_matches_sympy_lagrangian() {
    let r = reference();
    let lin_ref = &r["linearization"];
    let sys = arm_joint1_only();
    let mut at: FxHashMap<Symbol, f64> = arm_parameters()
        .into_iter()
        .map(|(k, v)| (Symbol::new(k), v))
        .collect();
    for (k, v) in [
        ("q1", PI),
        ("q2", 0.0),
        ("q1_dot", 0.0),
        ("q2_dot", 0.0),
        ("tau1", 0.0),
    ] {
        at.insert(Symbol::new(k), v);
    }
    let lin = linearize(&sys, &at).unwrap();
    let num = |v: &Value| -> Vec<Vec<f64>> {
        v.as_array()
            .unwrap()
            .iter()
            .map(|r| {
                r.as_array()
                    .unwrap()
                    .iter()
                    .map(|x| x.as_f64().unwrap())
                    .collect()
            })
            .collect()
    };
    for (ours, theirs) in [(&lin.a, num(&lin_ref["A"])), (&lin.b, num(&lin_ref["B"]))] {
        for (ro, rt) in ours.iter().zip(&theirs) {
            for (x, y) in ro.iter().zip(rt) {
                assert!((x - y).abs() < 1e-9 * (1.0 + y.abs()), "{x} vs SymPy {y}");
            }
        }
    }
    assert_eq!(lin.rank as u64, lin_ref["kalman_rank"].as_u64().unwrap());
}

#[test]
fn dynamic_extensions_growth_vectors_match_sympy() {
    let r = reference();
    let ext = r["extensions"].as_array().unwrap();
    assert_eq!(ext.len(), 4);
    for e in ext {
        let name = e["model"].as_str().unwrap();
        let model = kinodyn::model::Model::load(name)
            .unwrap()
            .with_variant("dynamic")
            .unwrap();
        let a = kinodyn::analysis::analyze(&model, None).unwrap();
        let d = a.drift.unwrap();
        let want: Vec<usize> = e["growth_vector"]
            .as_array()
            .unwrap()
            .iter()
            .map(|x| x.as_u64().unwrap() as usize)
            .collect();
        assert_eq!(d.accessibility.growth_vector, want, "{name}");
        assert_eq!(d.system.state.len(), e["state"].as_array().unwrap().len());
        assert!(d.accessible, "{name}: accessible at generic points (v ≠ 0)");
    }
}

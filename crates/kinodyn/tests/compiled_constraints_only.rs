//! Kinematic models that give their Pfaffian constraints A(q)ᵀq̇ = 0 and no G:
//! `kinodyn::compiled::system` simulates them with the G spanning the null space of
//! Aᵀ. Along the path Aᵀq̇ = 0 (to rounding), and the path is the G-given model's
//! where the bases agree: the unicycle's derived basis is the printed one; the
//! car's differs from the printed one by an invertible T(q) (G_derived =
//! G_given T), so that driving the derived model by v is driving the printed one
//! by T(q)v.

use kinodyn::compiled::{self, SystemSpec};
use kinodyn::constraints::pfaffian::constraint_rows;
use kinodyn::model::Model;
use kinodyn::sim::{Dopri5Options, Input, Method, Options, Output, System, Trajectory, simulate};
use kinodyn_sym::eval;
use std::collections::HashMap;

/// The built-in model's file without its `[kinematics]` table: only the constraints.
fn constraints_only(name: &str) -> Model {
    let text = kinodyn::model::builtin::get(name).unwrap().text;
    let start = text.find("[kinematics]").unwrap();
    let end = text[start..]
        .find("\n[variants")
        .map_or(text.len(), |i| start + i);
    let stripped = format!("{}{}", &text[..start], &text[end..]);
    let model = Model::from_str(&stripped, &format!("{name}_constraints_only.toml")).unwrap();
    assert!(model.kinematics_g().is_none());
    model
}

fn opts(tf: f64) -> Options {
    let method = Method::Dopri5(Dopri5Options {
        rtol: 1e-11,
        atol: 1e-11,
        ..Default::default()
    });
    Options::new(0.0, tf, method).with_output(Output::Every(0.05))
}

/// max over the samples of |A(q)ᵀq̇|, q̇ = f(q, v) of the system that ran.
fn residual(model: &Model, system: &impl System, traj: &Trajectory) -> f64 {
    let rows = constraint_rows(model);
    let q = model.coordinate_symbols();
    let mut worst = 0.0f64;
    for k in 0..traj.t.len() {
        let (x, u) = (traj.x.get(k).unwrap(), traj.u.get(k).unwrap());
        let mut qdot = vec![0.0; x.len()];
        system.rhs(traj.t[k], x, u, &mut qdot).unwrap();
        let mut at: HashMap<_, f64> = model.parameter_values();
        at.extend(q.iter().copied().zip(x.iter().copied()));
        for row in &rows {
            let r: f64 = row
                .a
                .iter()
                .zip(&qdot)
                .map(|(a, qd)| eval(a, &at).unwrap() * qd)
                .sum();
            worst = worst.max(r.abs());
        }
    }
    worst
}

fn max_difference(a: &Trajectory, b: &Trajectory) -> f64 {
    assert_eq!(a.t, b.t);
    (0..a.t.len())
        .flat_map(|k| {
            let (x, y) = (a.x.get(k).unwrap(), b.x.get(k).unwrap());
            x.iter()
                .zip(y)
                .map(|(p, q)| (p - q).abs())
                .collect::<Vec<_>>()
        })
        .fold(0.0, f64::max)
}

#[test]
fn the_unicycle_from_its_constraint_alone_rolls_as_the_given_one() {
    let derived = constraints_only("unicycle");
    let given = Model::load("unicycle").unwrap();
    let s = compiled::system(&derived, &SystemSpec::default()).unwrap();
    assert_eq!(s.input_names(), ["v1", "v2"]);
    let (x0, u) = ([0.2, -0.1, 0.4], [1.0, 0.7]);
    let traj = simulate(&s, &mut Input::constant(&u), &x0, &opts(4.0)).unwrap();
    assert!(traj.status.is_success());
    let r = residual(&derived, &s, &traj);
    assert!(r < 1e-9, "|A^T q_dot| = {r:e}");
    let g = compiled::system(&given, &SystemSpec::default()).unwrap();
    let reference = simulate(&g, &mut Input::constant(&u), &x0, &opts(4.0)).unwrap();
    let d = max_difference(&traj, &reference);
    assert!(d < 1e-12, "{d:e} from the given G");
    // it went round: θ = 0.4 + 0.7 t, on a circle of radius v/ω
    let (_, end) = traj.last().unwrap();
    assert!((end[2] - (0.4 + 0.7 * 4.0)).abs() < 1e-9);
}

/// The columns of G(q) (n × m) of a kinematic system: its q̇ for v = e_j.
fn columns(s: &impl System, q: &[f64]) -> Vec<Vec<f64>> {
    (0..s.n_inputs())
        .map(|j| {
            let mut e = vec![0.0; s.n_inputs()];
            e[j] = 1.0;
            let mut g = vec![0.0; q.len()];
            s.rhs(0.0, q, &e, &mut g).unwrap();
            g
        })
        .collect()
}

/// T(q) (2 × 2, row-major) with G_derived = G_given T: the least-squares solve
/// (G_givenᵀG_given)T = G_givenᵀG_derived, and the largest misfit of the columns
/// (0 when both bases span the same null space).
fn change_of_basis(derived: &impl System, given: &impl System, q: &[f64]) -> ([f64; 4], f64) {
    let (d, g) = (columns(derived, q), columns(given, q));
    let dot = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x * y).sum::<f64>();
    let (a, b, c) = (dot(&g[0], &g[0]), dot(&g[0], &g[1]), dot(&g[1], &g[1]));
    let det = a * c - b * b;
    let mut t = [0.0; 4];
    for j in 0..2 {
        let (r0, r1) = (dot(&g[0], &d[j]), dot(&g[1], &d[j]));
        t[j] = (c * r0 - b * r1) / det;
        t[2 + j] = (a * r1 - b * r0) / det;
    }
    let misfit = (0..2)
        .flat_map(|j| (0..q.len()).map(move |i| (j, i)))
        .map(|(j, i)| (d[j][i] - g[0][i] * t[j] - g[1][i] * t[2 + j]).abs())
        .fold(0.0, f64::max);
    (t, misfit)
}

#[test]
fn the_car_from_its_constraints_alone_drives_as_the_given_one() {
    let derived = constraints_only("car_rwd");
    let given = Model::load("car_rwd").unwrap();
    let s = compiled::system(&derived, &SystemSpec::default()).unwrap();
    let g = compiled::system(&given, &SystemSpec::default()).unwrap();
    // Both bases span the null space of Aᵀ: G_derived = G_given T(q) at generic states.
    for q in [[0.3, -0.2, 0.9, 0.4], [1.0, 2.0, -2.5, -0.7]] {
        let (t, misfit) = change_of_basis(&s, &g, &q);
        assert!(misfit < 1e-13, "{misfit:e} at {q:?}");
        assert!(
            (t[0] * t[3] - t[1] * t[2]).abs() > 1e-3,
            "T(q) invertible at {q:?}"
        );
    }
    let (x0, v) = ([0.0, 0.0, 0.3, 0.1], [0.4, 0.2]);
    let traj = simulate(&s, &mut Input::constant(&v), &x0, &opts(3.0)).unwrap();
    assert!(traj.status.is_success());
    let r = residual(&derived, &s, &traj);
    assert!(r < 1e-9, "|A^T q_dot| = {r:e}");
    // The printed model driven by T(q)v follows the same path.
    let pair = std::sync::Mutex::new((s.clone(), g.clone()));
    let mapped = Input::closure(2, move |_t, q: &[f64], u: &mut [f64]| {
        let pair = pair.lock().unwrap();
        let (t, _) = change_of_basis(&pair.0, &pair.1, q);
        u[0] = t[0] * v[0] + t[1] * v[1];
        u[1] = t[2] * v[0] + t[3] * v[1];
    });
    let reference = simulate(&g, &mut mapped.clone(), &x0, &opts(3.0)).unwrap();
    let d = max_difference(&traj, &reference);
    assert!(d < 1e-8, "{d:e} from the given G");
    let (_, end) = traj.last().unwrap();
    assert!(end[0].hypot(end[1]) > 0.1, "it drove: {end:?}");
}

#[test]
fn a_constraints_only_batch_sets_parameters_in_the_derived_g() {
    // The derived G carries the wheelbase l; a family member at l = 1 m is the
    // system compiled from the file at l = 1 m.
    let derived = constraints_only("car_rwd");
    let family = compiled::family(&derived, &SystemSpec::default()).unwrap();
    let member = family.instance(&[("l", 1.0)]);
    let folded = compiled::system(
        &derived.with_params(&[("l", 1.0)]).unwrap(),
        &SystemSpec::default(),
    )
    .unwrap();
    let (x, v) = ([0.3, -0.2, 0.9, 0.4], [1.3, -0.4]);
    let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
    member.rhs(0.0, &x, &v, &mut a).unwrap();
    folded.rhs(0.0, &x, &v, &mut b).unwrap();
    for i in 0..4 {
        assert!((a[i] - b[i]).abs() < 1e-14, "{a:?} vs {b:?}");
    }
    let mut nominal = [0.0; 4];
    family.nominal().rhs(0.0, &x, &v, &mut nominal).unwrap();
    assert!(
        a.iter().zip(&nominal).any(|(a, b)| (a - b).abs() > 1e-3),
        "l was set"
    );
}

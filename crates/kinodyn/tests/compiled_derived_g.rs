//! G(q) derived from the constraints alone, through the library: for the unicycle,
//! both cars, a car towing one trailer and a closed-chain four-bar linkage (the
//! built-ins stripped of their `[kinematics]` table, the others test models that
//! give only constraints),
//!
//! - A(q)ᵀG(q) = 0 at seeded random points, A evaluated from the constraint rows and
//!   G from the compiled system's q̇ = G(q)eⱼ (two independent routes), and G has
//!   full column rank m = n − k there (so that G = 0 cannot pass);
//! - the compiled system's columns are the symbolic G of `derive::kinematics`
//!   evaluated at the point;
//! - a simulation under seeded constant inputs keeps |A(q)ᵀq̇| < 10⁻⁹ along the path,
//!   and the four-bar's loop stays closed (|h(q)| at the integration error).

use kinodyn::compiled::{self, CompiledSystem, SystemSpec};
use kinodyn::constraints::pfaffian::{ConstraintRow, constraint_rows};
use kinodyn::derive::kinematics;
use kinodyn::model::Model;
use kinodyn::sim::{Dopri5Options, Input, Method, Options, Output, System, simulate};
use kinodyn_sym::{Symbol, eval};
use std::collections::HashMap;

/// A built-in model's file without its `[kinematics]` table: the constraints alone.
fn constraints_only(name: &str) -> Model {
    let text = kinodyn::model::builtin::get(name).unwrap().text;
    let start = text.find("[kinematics]").unwrap();
    let end = text[start..]
        .find("\n[variants")
        .map_or(text.len(), |i| start + i);
    let stripped = format!("{}{}", &text[..start], &text[end..]);
    Model::from_str(&stripped, &format!("{name}_constraints_only.toml")).unwrap()
}

fn test_model(file: &str) -> Model {
    let path = format!("{}/tests/data/models/{file}", env!("CARGO_MANIFEST_DIR"));
    Model::load(&path).unwrap()
}

/// The five models, each giving constraints and no G.
fn models() -> Vec<Model> {
    let mut all: Vec<Model> = ["unicycle", "car_rwd", "car_fwd"]
        .into_iter()
        .map(constraints_only)
        .collect();
    all.push(test_model("car_trailer.toml"));
    all.push(test_model("four_bar_kinematic.toml"));
    for m in &all {
        assert!(m.kinematics_g().is_none(), "{}: no G given", m.name());
    }
    all
}

/// A small deterministic generator (SplitMix64) for the random points.
struct SplitMix(u64);

impl SplitMix {
    fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^= z >> 31;
        lo + (hi - lo) * (z >> 11) as f64 / (1u64 << 53) as f64
    }
}

/// The bindings of q and the model's parameters.
fn at(model: &Model, q: &[f64]) -> HashMap<Symbol, f64> {
    let mut b = model.parameter_values();
    b.extend(
        model
            .coordinate_symbols()
            .into_iter()
            .zip(q.iter().copied()),
    );
    b
}

/// A(q)ᵀ (k × n) from the constraint rows, evaluated.
fn a_transpose(model: &Model, rows: &[ConstraintRow], q: &[f64]) -> Vec<Vec<f64>> {
    let b = at(model, q);
    rows.iter()
        .map(|r| r.a.iter().map(|a| eval(a, &b).unwrap()).collect())
        .collect()
}

/// The columns of G(q) (m of n entries) of a kinematic system: its q̇ for v = eⱼ.
fn columns(s: &CompiledSystem, q: &[f64]) -> Vec<Vec<f64>> {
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

fn dot(a: &[f64], b: &[f64]) -> f64 {
    a.iter().zip(b).map(|(x, y)| x * y).sum()
}

fn norm(a: &[f64]) -> f64 {
    dot(a, a).sqrt()
}

/// The smallest pivot of the Gram matrix of the unit-scaled columns by Gaussian
/// elimination with partial pivoting: > 0 exactly when they are independent (1 for
/// orthonormal columns).
fn smallest_gram_pivot(cols: &[Vec<f64>]) -> f64 {
    let unit: Vec<Vec<f64>> = cols
        .iter()
        .map(|c| c.iter().map(|x| x / norm(c)).collect())
        .collect();
    let m = unit.len();
    let mut g: Vec<Vec<f64>> = (0..m)
        .map(|i| (0..m).map(|j| dot(&unit[i], &unit[j])).collect())
        .collect();
    let mut smallest = f64::INFINITY;
    for c in 0..m {
        let p = (c..m)
            .max_by(|&a, &b| g[a][c].abs().total_cmp(&g[b][c].abs()))
            .unwrap();
        g.swap(c, p);
        smallest = smallest.min(g[c][c].abs());
        for r in c + 1..m {
            let f = g[r][c] / g[c][c];
            for j in c..m {
                g[r][j] -= f * g[c][j];
            }
        }
    }
    smallest
}

/// A random configuration of the model: generic angles and positions, and for the
/// four-bar one on its loop (θ₁ drawn, θ₂ and θ₃ by intersecting the circles of
/// the coupler and the rocker; `on_loop` only asks for it).
fn configuration(model: &Model, rng: &mut SplitMix, on_loop: bool) -> Vec<f64> {
    if model.name() == "four_bar_kinematic" && on_loop {
        let p = model.parameter_values();
        let value = |name: &str| p[&Symbol::new(name)];
        let (l0, l1, l2, l3) = (value("l0"), value("l1"), value("l2"), value("l3"));
        let t1 = rng.uniform(0.3, 2.5);
        // The crank tip A, the rocker pivot D; B on both circles |B − A| = l2,
        // |B − D| = l3, on the upper branch.
        let (ax, ay) = (l1 * t1.cos(), l1 * t1.sin());
        let (dx, dy) = (l0 - ax, -ay);
        let dist = dx.hypot(dy);
        let along = (l2 * l2 - l3 * l3 + dist * dist) / (2.0 * dist);
        let across = (l2 * l2 - along * along).sqrt();
        let (ux, uy) = (dx / dist, dy / dist);
        let (bx, by) = (ax + along * ux - across * uy, ay + along * uy + across * ux);
        let t2 = (by - ay).atan2(bx - ax);
        let t3 = by.atan2(bx - l0);
        return vec![t1, t2, t3];
    }
    model
        .coordinate_names()
        .iter()
        .map(|name| match *name {
            "phi" => rng.uniform(-1.0, 1.0),
            "x" | "y" => rng.uniform(-3.0, 3.0),
            _ => rng.uniform(-3.0, 3.0),
        })
        .collect()
}

#[test]
fn derived_g_is_in_the_null_space_of_a_transpose_with_full_rank() {
    let mut rng = SplitMix(2026);
    for model in models() {
        let name = model.name().to_string();
        let rows = constraint_rows(&model);
        let (n, k) = (model.coordinates().len(), rows.len());
        let symbolic = kinematics(&model).unwrap();
        assert!(symbolic.derived, "{name}");
        assert_eq!(symbolic.g[0].len(), n - k, "{name}: m = n − k");
        let system = compiled::system(&model, &SystemSpec::default()).unwrap();
        assert_eq!(system.n_inputs(), n - k, "{name}");
        for _ in 0..25 {
            let q = configuration(&model, &mut rng, false);
            let a = a_transpose(&model, &rows, &q);
            let g = columns(&system, &q);
            for (j, col) in g.iter().enumerate() {
                for (i, row) in a.iter().enumerate() {
                    let r = dot(row, col);
                    let scale = norm(row) * norm(col);
                    assert!(
                        r.abs() <= 1e-13 * scale,
                        "{name} at {q:?}: row {i} · column {j} = {r:e} (scale {scale:e})"
                    );
                }
                // the tape's column is the symbolic G evaluated
                let b = at(&model, &q);
                for (i, gi) in col.iter().enumerate() {
                    let want = eval(&symbolic.g[i][j], &b).unwrap();
                    assert!(
                        (gi - want).abs() <= 1e-13 * (1.0 + want.abs()),
                        "{name} at {q:?}: G[{i}][{j}] = {gi} vs {want}"
                    );
                }
            }
            let pivot = smallest_gram_pivot(&g);
            assert!(pivot > 1e-6, "{name} at {q:?}: rank deficient ({pivot:e})");
        }
    }
}

#[test]
fn simulating_a_derived_g_keeps_the_constraints() {
    let mut rng = SplitMix(77);
    let opts = Options::new(
        0.0,
        2.0,
        Method::Dopri5(Dopri5Options {
            rtol: 1e-11,
            atol: 1e-11,
            ..Default::default()
        }),
    )
    .with_output(Output::Every(0.02));
    for model in models() {
        let name = model.name().to_string();
        let rows = constraint_rows(&model);
        let system = compiled::system(&model, &SystemSpec::default()).unwrap();
        for _ in 0..3 {
            let q0 = configuration(&model, &mut rng, true);
            let v: Vec<f64> = (0..system.n_inputs())
                .map(|j| rng.uniform(0.2, 0.6) * if j % 2 == 0 { 1.0 } else { -1.0 })
                .collect();
            let traj = simulate(&system, &mut Input::constant(&v), &q0, &opts).unwrap();
            assert!(traj.status.is_success(), "{name}: {}", traj.status);
            let (t_end, q_end) = traj.last().unwrap();
            assert_eq!(t_end, 2.0, "{name}");
            assert!(q_end.iter().all(|x| x.is_finite()), "{name}: {q_end:?}");
            let moved = q_end.iter().zip(&q0).map(|(a, b)| (a - b).abs());
            assert!(moved.fold(0.0, f64::max) > 1e-3, "{name}: it moved");
            let mut worst = 0.0f64;
            let mut loop_gap = 0.0f64;
            for s in 0..traj.t.len() {
                let (q, u) = (traj.x.get(s).unwrap(), traj.u.get(s).unwrap());
                let mut qdot = vec![0.0; q.len()];
                system.rhs(traj.t[s], q, u, &mut qdot).unwrap();
                for row in a_transpose(&model, &rows, q) {
                    worst = worst.max(dot(&row, &qdot).abs());
                }
                let b = at(&model, q);
                for h in rows.iter().filter_map(|r| r.h.as_ref()) {
                    loop_gap = loop_gap.max(eval(h, &b).unwrap().abs());
                }
            }
            assert!(worst < 1e-9, "{name}: |A^T q_dot| = {worst:e}");
            // The holonomic rows hold at position level too: q₀ closes the loop and
            // q̇ stays tangent to it, so h(q) is only the integration error.
            assert!(loop_gap < 1e-8, "{name}: |h(q)| = {loop_gap:e}");
        }
    }
}

#[test]
fn the_trailer_follows_its_hitch() {
    // Along any path of the derived G, the trailer's heading obeys its rolling
    // constraint θ̇₁ = (ẏ cos θ₁ − ẋ sin θ₁)/d, with d = 1.5 m; checked against
    // the rear axle's velocity, which is along the car's heading.
    let model = test_model("car_trailer.toml");
    let system = compiled::system(&model, &SystemSpec::default()).unwrap();
    let mut rng = SplitMix(5);
    for _ in 0..20 {
        let q = configuration(&model, &mut rng, false);
        let v = [rng.uniform(-1.0, 1.0), rng.uniform(-1.0, 1.0)];
        let mut qd = [0.0; 5];
        system.rhs(0.0, &q, &v, &mut qd).unwrap();
        let (theta, theta1) = (q[2], q[4]);
        let speed = qd[0] * theta.cos() + qd[1] * theta.sin();
        // no side slip of the rear axle: (ẋ, ẏ) = speed (cos θ, sin θ)
        assert!((qd[0] - speed * theta.cos()).abs() < 1e-12);
        assert!((qd[1] - speed * theta.sin()).abs() < 1e-12);
        let want = speed * (theta - theta1).sin() / 1.5;
        assert!((qd[4] - want).abs() < 1e-12, "{} vs {want}", qd[4]);
    }
}

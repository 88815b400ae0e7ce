//! Shared pieces of the mechanics tests: models, a small random generator, evaluation.

#![allow(dead_code)]

use kinodyn::mechanics::EquationsOfMotion;
use kinodyn::model::Model;
use kinodyn_sym::{Expr, Symbol, eval};
use std::collections::HashMap;

pub mod chain;

/// xorshift64*: reproducible pseudo-random numbers.
pub struct Rng(pub u64);

impl Rng {
    /// Uniform in [lo, hi).
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        let r = self.0.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11;
        lo + (hi - lo) * (r as f64 / (1u64 << 53) as f64)
    }
}

/// A spherical pendulum (a point mass in 3-D), with a viscous force on theta given
/// as `forces` and one on phi as a Rayleigh function.
pub const SPHERICAL_PENDULUM: &str = r#"
format = 1
name = "spherical_pendulum"
[coordinates]
theta = { kind = "angle" }
phi = { kind = "angle" }
[parameters]
m = 0.7
l = 1.3
g = 9.81
c = 0.2
k = 0.3
[inputs]
names = ["tau"]
[dynamics]
gravity = [0, 0, "-g"]
forces = ["-c*theta_dot", 0]
dissipation = "k*phi_dot^2/2"
input_matrix = [[0], [1]]
[[bodies]]
name = "bob"
mass = "m"
position = ["l*sin(theta)*cos(phi)", "l*sin(theta)*sin(phi)", "-l*cos(theta)"]
"#;

/// The models the property tests run on, by name.
pub fn models() -> Vec<Model> {
    let mut v: Vec<Model> = [
        "planar_2link",
        "acrobot",
        "cart_pole",
        "boat",
        "unicycle_dynamic",
    ]
    .iter()
    .map(|n| Model::load(n).unwrap())
    .collect();
    v.push(
        Model::load("boat")
            .unwrap()
            .with_variant("quadratic_drag")
            .unwrap(),
    );
    v.push(Model::from_str(SPHERICAL_PENDULUM, "spherical_pendulum.toml").unwrap());
    v.push(Model::from_str(&chain::chain_toml(3), "chain3.toml").unwrap());
    v
}

/// A random state x = (q, q̇) for a model; the spherical pendulum's theta is kept
/// away from the poles, where its mass matrix is singular.
pub fn random_state(rng: &mut Rng, n: usize) -> Vec<f64> {
    (0..2 * n)
        .map(|i| {
            if i == 0 {
                rng.uniform(0.3, 2.8)
            } else {
                rng.uniform(-2.0, 2.0)
            }
        })
        .collect()
}

/// Bindings of the model's parameters (current values), q and q̇ at `x`, and u.
pub fn bindings(
    model: &Model,
    eom: &EquationsOfMotion,
    x: &[f64],
    u: &[f64],
) -> HashMap<Symbol, f64> {
    let mut b = model.parameter_values();
    for (s, v) in eom.q.iter().chain(&eom.qdot).zip(x) {
        b.insert(*s, *v);
    }
    for (s, v) in eom.inputs.iter().zip(u) {
        b.insert(*s, *v);
    }
    b
}

/// The value of an expression (every symbol bound).
pub fn ev(e: &Expr, b: &HashMap<Symbol, f64>) -> f64 {
    eval(e, b).unwrap()
}

/// The values of a matrix of expressions.
pub fn ev_mat(m: &[Vec<Expr>], b: &HashMap<Symbol, f64>) -> Vec<Vec<f64>> {
    m.iter()
        .map(|r| r.iter().map(|e| ev(e, b)).collect())
        .collect()
}

/// |a − b| ≤ tol · max(1, |a|, |b|).
pub fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * 1f64.max(a.abs()).max(b.abs())
}

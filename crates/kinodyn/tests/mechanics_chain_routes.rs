//! The 3-link chain's M and b from `equations_of_motion` (M from the link Jacobians, b
//! from the Christoffel symbols, all in the normal form) against two independent
//! routes: the Lagrangian differentiated on the expression tree (compared exactly with
//! `equivalent`), and finite differences of the energy computed numerically from the
//! chain's geometry at random states.

mod mechanics_support;

use kinodyn::mechanics::{control_form, equations_of_motion};
use kinodyn::model::Model;
use kinodyn_sym::{Expr, Rational, Symbol, diff, equivalent, parse};
use mechanics_support::{Rng, bindings, close, ev, ev_mat};
use std::collections::HashMap;

const N: usize = 3;

fn chain() -> Model {
    Model::from_str(&mechanics_support::chain::chain_toml(N), "chain3.toml").unwrap()
}

/// L = T − V on the tree: T = Σ ½mₖ|ṗₖ|² + ½Iₖθ̇ₖ² with ṗ = Σⱼ ∂p/∂qⱼ q̇ⱼ, V = Σ mₖ g yₖ.
fn tree_energies(q: &[Symbol], qd: &[Symbol]) -> (Expr, Expr) {
    let p = |s: &str| parse(s).unwrap();
    let rate = |e: &Expr| {
        Expr::add_all(
            q.iter()
                .zip(qd)
                .map(|(&qi, &v)| diff(e, qi) * Expr::symbol(v)),
        )
    };
    let half = Expr::num(Rational::new(1, 2));
    let (mut t, mut v) = (Vec::new(), Vec::new());
    let theta = |k: usize| {
        (1..=k)
            .map(|j| format!("q{j}"))
            .collect::<Vec<_>>()
            .join(" + ")
    };
    for k in 1..=N {
        let mut x = format!("lc{k}*sin({})", theta(k));
        let mut y = format!("-lc{k}*cos({})", theta(k));
        for j in 1..k {
            x += &format!(" + l{j}*sin({})", theta(j));
            y += &format!(" - l{j}*cos({})", theta(j));
        }
        let (x, y, th) = (p(&x), p(&y), p(&theta(k)));
        let (m, i) = (p(&format!("m{k}")), p(&format!("I{k}")));
        let (vx, vy, w) = (rate(&x), rate(&y), rate(&th));
        t.push(half.clone() * m.clone() * (vx.powi(2) + vy.powi(2)));
        t.push(half.clone() * i * w.powi(2));
        v.push(m * p("g") * y);
    }
    (Expr::add_all(t), Expr::add_all(v))
}

#[test]
fn m_and_b_equal_the_lagrangian_on_the_tree() {
    let model = chain();
    let eom = equations_of_motion(&model).unwrap();
    let (q, qd) = (&eom.q, &eom.qdot);
    let (t, v) = tree_energies(q, qd);
    for i in 0..N {
        // Mᵢⱼ = ∂²T/∂q̇ᵢ∂q̇ⱼ.
        let dt_dqdi = diff(&t, qd[i]);
        for j in 0..N {
            let mij = diff(&dt_dqdi, qd[j]);
            assert!(equivalent(&eom.mass_matrix[i][j], &mij), "M[{i}][{j}]");
        }
        // bᵢ = Σₖ ∂²T/∂q̇ᵢ∂qₖ q̇ₖ − ∂T/∂qᵢ + ∂V/∂qᵢ (d/dt ∂T/∂q̇ᵢ without its M q̈ part).
        let mut terms: Vec<Expr> = (0..N)
            .map(|k| diff(&dt_dqdi, q[k]) * Expr::symbol(qd[k]))
            .collect();
        terms.push(-diff(&t, q[i]));
        terms.push(diff(&v, q[i]));
        assert!(equivalent(&eom.b[i], &Expr::add_all(terms)), "b[{i}]");
    }
    // The factored control form carries −b.
    let cf = control_form(&eom);
    for i in 0..N {
        assert!(
            equivalent(&cf.drift_force[i], &-eom.b[i].clone()),
            "−b[{i}]"
        );
    }
}

/// The chain's energies from its geometry, numerically, in closed form.
struct Chain {
    m: [f64; N],
    inertia: [f64; N],
    l: [f64; N],
    lc: [f64; N],
    g: f64,
}

impl Chain {
    fn from(values: &HashMap<Symbol, f64>) -> Chain {
        let get = |s: String| values[&Symbol::new(&s)];
        let each = |p: &str| std::array::from_fn(|k| get(format!("{p}{}", k + 1)));
        Chain {
            m: each("m"),
            inertia: each("I"),
            l: each("l"),
            lc: each("lc"),
            g: get("g".into()),
        }
    }

    /// The heights yₖ of the centres of mass.
    fn heights(&self, q: &[f64]) -> Vec<f64> {
        let mut out = Vec::new();
        let (mut base, mut th) = (0.0, 0.0);
        for k in 0..N {
            th += q[k];
            out.push(base - self.lc[k] * th.cos());
            base -= self.l[k] * th.cos();
        }
        out
    }

    /// T = Σ ½mₖ|ṗₖ|² + ½Iₖθ̇ₖ², with θ̇ₖ = q̇₁ + … + q̇ₖ and
    /// ṗₖ = Σ_{j<k} lⱼθ̇ⱼ(cos θⱼ, sin θⱼ) + lcₖθ̇ₖ(cos θₖ, sin θₖ).
    fn kinetic(&self, q: &[f64], qd: &[f64]) -> f64 {
        let (mut th, mut w) = (0.0, 0.0);
        let mut base = [0.0, 0.0];
        let mut t = 0.0;
        for k in 0..N {
            th += q[k];
            w += qd[k];
            let (s, c) = th.sin_cos();
            let v = [base[0] + self.lc[k] * w * c, base[1] + self.lc[k] * w * s];
            t += 0.5 * self.m[k] * (v[0] * v[0] + v[1] * v[1]) + 0.5 * self.inertia[k] * w * w;
            base = [base[0] + self.l[k] * w * c, base[1] + self.l[k] * w * s];
        }
        t
    }

    fn potential(&self, q: &[f64]) -> f64 {
        let y = self.heights(q);
        (0..N).map(|k| self.m[k] * self.g * y[k]).sum()
    }
}

/// x + s·eᵢ.
fn along(x: &[f64], i: usize, s: f64) -> Vec<f64> {
    let mut y = x.to_vec();
    y[i] += s;
    y
}

#[test]
fn m_and_b_match_finite_differences_of_the_energy() {
    let model = chain();
    let eom = equations_of_motion(&model).unwrap();
    let chain = Chain::from(&model.parameter_values());
    let mut rng = Rng(11);
    for _ in 0..5 {
        let q: Vec<f64> = (0..N).map(|_| rng.uniform(-3.0, 3.0)).collect();
        let qd: Vec<f64> = (0..N).map(|_| rng.uniform(-2.0, 2.0)).collect();
        let x: Vec<f64> = q.iter().chain(&qd).copied().collect();
        let bnd = bindings(&model, &eom, &x, &[]);
        let m = ev_mat(&eom.mass_matrix, &bnd);
        // T is quadratic in q̇: Mᵢⱼ = T(eᵢ + eⱼ) − T(eᵢ − eⱼ) over 2 (polarisation).
        for i in 0..N {
            for j in 0..N {
                let plus = along(&along(&[0.0; N], i, 1.0), j, 1.0);
                let minus = along(&along(&[0.0; N], i, 1.0), j, -1.0);
                let fd = (chain.kinetic(&q, &plus) - chain.kinetic(&q, &minus)) / 2.0;
                assert!(close(m[i][j], fd, 1e-7), "M[{i}][{j}] {} vs {fd}", m[i][j]);
            }
        }
        // bᵢ = Σₖ ∂²T/∂q̇ᵢ∂qₖ q̇ₖ − ∂T/∂qᵢ + ∂V/∂qᵢ by central differences.
        let h = 1e-4;
        let dt_dqd = |q: &[f64], i: usize| {
            (chain.kinetic(q, &along(&qd, i, h)) - chain.kinetic(q, &along(&qd, i, -h))) / (2.0 * h)
        };
        for i in 0..N {
            let mut fd = 0.0;
            for k in 0..N {
                let d = (dt_dqd(&along(&q, k, h), i) - dt_dqd(&along(&q, k, -h), i)) / (2.0 * h);
                fd += d * qd[k];
            }
            fd -= (chain.kinetic(&along(&q, i, h), &qd) - chain.kinetic(&along(&q, i, -h), &qd))
                / (2.0 * h);
            fd += (chain.potential(&along(&q, i, h)) - chain.potential(&along(&q, i, -h)))
                / (2.0 * h);
            let b = ev(&eom.b[i], &bnd);
            assert!(close(b, fd, 1e-5), "b[{i}] {b} vs {fd}");
        }
    }
}

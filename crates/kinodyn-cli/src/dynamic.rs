//! The report of a dynamic model M(q)q̈ + b(q, q̇) = B(q)u: M, b, B, C, the gravity
//! forces ∇V and the inverse dynamics τ = M q̈ + b, from Euler-Lagrange (the library's
//! `mechanics` module).

use crate::report::{Entry, Key, Value};
use kinodyn::mechanics::EquationsOfMotion;
use kinodyn::model::Model;
use kinodyn_sym::{Expr, Symbol};

/// The symbolic entries of the dynamic model `model` (a nonholonomic dynamic model's
/// reduced entries are [`crate::constrained`]'s).
///
/// The derivation is `kinodyn::mechanics::equations_of_motion`, passed through
/// [`equation_entries`].
#[cfg(test)]
pub fn dynamic_entries(model: &Model) -> anyhow::Result<Vec<Entry<Expr>>> {
    Ok(dynamic_entries_and_equations(model)?.0)
}

/// As [`dynamic_entries`], with the equations of motion they were taken from (so that
/// a caller compiles them without deriving them again).
pub fn dynamic_entries_and_equations(
    model: &Model,
) -> anyhow::Result<(Vec<Entry<Expr>>, EquationsOfMotion)> {
    let e = kinodyn::mechanics::equations_of_motion(model)?;
    let parts = EquationParts {
        mass_matrix: &e.mass_matrix,
        b: &e.b,
        coriolis: &e.coriolis,
        gravity: &e.gravity,
        input_matrix: &e.input_matrix,
    };
    let entries = equation_entries(parts, &acceleration_names(model));
    Ok((entries, e))
}

/// The pieces of M(q)q̈ + b(q, q̇) = B(q)u, as `kinodyn::mechanics::EquationsOfMotion`
/// holds them.
#[derive(Debug, Clone, Copy)]
pub struct EquationParts<'a> {
    /// M(q), n × n.
    pub mass_matrix: &'a [Vec<Expr>],
    /// b(q, q̇), n.
    pub b: &'a [Expr],
    /// C(q, q̇), n × n.
    pub coriolis: &'a [Vec<Expr>],
    /// ∇V(q), n.
    pub gravity: &'a [Expr],
    /// B(q), n × m.
    pub input_matrix: &'a [Vec<Expr>],
}

/// The names of q̈ of the model: `<coordinate>_ddot`.
pub fn acceleration_names(model: &Model) -> Vec<String> {
    model
        .coordinate_names()
        .iter()
        .map(|n| format!("{n}_ddot"))
        .collect()
}

/// The entries M, b, B, C, gravity and τ = M q̈ + b (q̈ the symbols `accelerations`).
pub fn equation_entries(p: EquationParts<'_>, accelerations: &[String]) -> Vec<Entry<Expr>> {
    let qddot: Vec<Expr> = accelerations
        .iter()
        .map(|n| Expr::symbol(Symbol::new(n)))
        .collect();
    let tau: Vec<Expr> = p
        .mass_matrix
        .iter()
        .zip(p.b)
        .map(|(row, bi)| {
            Expr::add_all(
                row.iter()
                    .zip(&qddot)
                    .map(|(mij, aj)| Expr::mul_all([mij.clone(), aj.clone()]))
                    .chain([bi.clone()]),
            )
        })
        .collect();
    [
        (Key::MassMatrix, Value::Matrix(p.mass_matrix.to_vec())),
        (Key::Bias, Value::Vector(p.b.to_vec())),
        (Key::InputMatrix, Value::Matrix(p.input_matrix.to_vec())),
        (Key::Coriolis, Value::Matrix(p.coriolis.to_vec())),
        (Key::Gravity, Value::Vector(p.gravity.to_vec())),
        (Key::InverseDynamics, Value::Vector(tau)),
    ]
    .into_iter()
    .map(|(key, value)| Entry { key, value })
    .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use kinodyn_sym::{eval, parse};

    #[test]
    fn tau_is_m_qddot_plus_b() {
        // The pendulum: M = m l², b = m g l sin q; τ = m l² q̈ + m g l sin q.
        let m = vec![vec![parse("m*l^2").unwrap()]];
        let b = vec![parse("m*g*l*sin(q)").unwrap()];
        let entries = equation_entries(
            EquationParts {
                mass_matrix: &m,
                b: &b,
                coriolis: &[vec![Expr::zero()]],
                gravity: &b,
                input_matrix: &[vec![Expr::one()]],
            },
            &["q_ddot".to_string()],
        );
        let keys: Vec<&str> = entries.iter().map(|e| e.key.json()).collect();
        assert_eq!(keys, ["M", "b", "B", "C", "gravity", "tau"]);
        let Value::Vector(tau) = &entries[5].value else {
            panic!("tau is a vector")
        };
        let at = [
            ("m", 2.0),
            ("l", 0.5),
            ("g", 9.81),
            ("q", 0.3),
            ("q_ddot", -1.5),
        ];
        let want = 2.0 * 0.25 * -1.5 + 2.0 * 9.81 * 0.5 * 0.3f64.sin();
        assert!((eval(&tau[0], &at).unwrap() - want).abs() < 1e-12);
    }

    #[test]
    fn the_two_link_arm_gives_the_lecture_s_mass_matrix() {
        let m = Model::load("planar_2link").unwrap();
        let entries = dynamic_entries(&m).unwrap();
        let Value::Matrix(mm) = &entries[0].value else {
            panic!("M is a matrix")
        };
        let printed = kinodyn_sym::parse("m2*(lc2^2 + l1*lc2*cos(q2)) + I2").unwrap();
        assert!(kinodyn_sym::equivalent(&mm[0][1], &printed), "{}", mm[0][1]);
    }
}

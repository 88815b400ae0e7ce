//! The kinematic model q̇ = G(q)v of any model that has one: G(q) (n × m) as the
//! file gives it, or derived from the constraints as a basis of the null space of
//! A(q)ᵀ (k × n), so that A(q)ᵀG(q) = 0.
//!
//! This is the one place every front takes G from; a model with constraints and no
//! `kinematics.G` is as usable as one that gives G.
//!
//! # The basis of a derived G
//!
//! The constraint rows are the Pfaffian rows aᵢᵀ in file order, then ∇hᵢ for each
//! holonomic hᵢ(q) = 0 ([`crate::constraints::pfaffian::constraint_rows`]). Aᵀ is brought to
//! reduced row echelon form by exact elimination
//! ([`feasible_directions`](fn@crate::constraints::feasible_directions)); each coordinate that is not a
//! pivot gives one column of G, with entry 1 in that coordinate and minus the
//! eliminated entries in the pivot coordinates, and the column is then multiplied by
//! its denominators until every entry is a polynomial in the coordinates' sines,
//! cosines and the parameters, and divided by the factors all its entries then share
//! ([`crate::constraints::common_factors`]), so that it does not vanish where only a
//! multiplier does. So m = n − rank A, and the columns are ordered by
//! their free coordinate. For the unicycle (a = (sin θ, −cos θ, 0)) this is the
//! lecture's (cos θ, sin θ, 0), (0, 0, 1).
//!
//! The basis is *stable*: it depends only on the constraint rows as written (their
//! order and expressions), never on the model's name, a sample point or a run, so
//! the same file always gives the same G, the same pseudo-velocities and the same
//! reduced model. It may differ from a basis printed in a book by an invertible
//! change of the pseudo-velocities; any basis of the same span describes the same
//! motions. On the thin set where a pivot of the elimination vanishes, the derived
//! columns may lose rank.
//!
//! The pseudo-velocities v are named by `kinematics.inputs` (which must have m
//! names), else `v1, …, vm`.
//!
//! A G the file gives is returned as given; that it satisfies AᵀG = 0 with rank m is
//! the model loader's check, at the position of `G` in the file.

use super::DeriveError;
use crate::constraints::feasible_directions::feasible_directions;
use crate::constraints::pfaffian::{constraint_matrix, constraint_rows};
use crate::model::{Model, ModelKind, WrongKind};
use kinodyn_sym::{Expr, Symbol};

/// The kinematic model q̇ = G(q)v of a model.
#[derive(Debug, Clone, PartialEq)]
pub struct Kinematics {
    /// G(q), n × m, as its n rows; parameters stay symbols.
    pub g: Vec<Vec<Expr>>,
    /// The m pseudo-velocities v.
    pub inputs: Vec<Symbol>,
    /// Whether G was derived from the constraints (the file gives none).
    pub derived: bool,
}

impl Kinematics {
    /// n, the number of coordinates (rows of G).
    pub fn n_coordinates(&self) -> usize {
        self.g.len()
    }

    /// m, the number of pseudo-velocities (columns of G).
    pub fn n_pseudo_velocities(&self) -> usize {
        self.inputs.len()
    }

    /// q̇ = G(q)v (n entries), each row Σⱼ Gᵢⱼ vⱼ.
    pub fn velocities(&self) -> Vec<Expr> {
        self.g
            .iter()
            .map(|row| {
                Expr::add_all(
                    row.iter()
                        .zip(&self.inputs)
                        .map(|(gij, vj)| gij * Expr::symbol(*vj)),
                )
            })
            .collect()
    }
}

/// The kinds of model that have a kinematic model q̇ = G(q)v.
const WITH_KINEMATICS: &[ModelKind] = &[
    ModelKind::Kinematic,
    ModelKind::NonholonomicDynamic,
    ModelKind::DynamicExtension,
];

/// The kinematic model q̇ = G(q)v of `model`: its `kinematics.G`, or G derived from
/// its constraints in the basis of the module docs.
///
/// Fails with [`DeriveError::WrongKind`] for a model with neither (an unconstrained
/// dynamic model), and when the pseudo-velocities cannot be named: `kinematics.inputs`
/// of another length than m, or a name `v<j>` that the model already uses.
///
/// ```
/// use kinodyn::derive::kinematics;
/// use kinodyn::model::Model;
/// use kinodyn_sym::{eval, Expr};
/// // The unicycle given by its rolling constraint alone.
/// let file = "[coordinates]\nx = {}\ny = {}\ntheta = { kind = \"angle\" }\n\
///             [constraints]\npfaffian = [[\"sin(theta)\", \"-cos(theta)\", \"0\"]]\n";
/// let model = Model::from_str(file, "unicycle_constraints.toml").unwrap();
/// let k = kinematics(&model).unwrap();
/// assert!(k.derived);
/// assert_eq!(k.inputs.iter().map(|v| v.to_string()).collect::<Vec<_>>(), ["v1", "v2"]);
/// // Aᵀ G = 0 at a point.
/// let at = [("theta", 0.7)];
/// for j in 0..2 {
///     let dot = Expr::add_all((0..3).map(|i| &model.pfaffian()[0][i] * &k.g[i][j]));
///     assert!(eval(&dot, &at).unwrap().abs() < 1e-15);
/// }
/// ```
pub fn kinematics(model: &Model) -> Result<Kinematics, DeriveError> {
    let (g, derived) = match model.kinematics_g() {
        Some(g) => (g.to_vec(), false),
        None => {
            let rows = constraint_rows(model);
            if rows.is_empty() || !WITH_KINEMATICS.contains(&model.kind()) {
                return Err(
                    WrongKind::new(model, "the feasible directions G(q)", WITH_KINEMATICS).into(),
                );
            }
            let n = model.coordinates().len();
            (feasible_directions(&constraint_matrix(&rows), n), true)
        }
    };
    let m = g.first().map_or(0, Vec::len);
    let inputs = match model.kinematics_inputs() {
        Some(names) if names.len() == m => names.iter().map(|s| Symbol::new(s)).collect(),
        Some(names) => {
            return Err(DeriveError::PseudoVelocityCount {
                model: model.name().to_string(),
                given: names.len(),
                derived: m,
            });
        }
        None => numbered(model, m)?,
    };
    Ok(Kinematics { g, inputs, derived })
}

/// `v1, …, vm`, checked against the names the model already uses.
fn numbered(model: &Model, m: usize) -> Result<Vec<Symbol>, DeriveError> {
    let taken = |name: &str| {
        model
            .coordinates()
            .iter()
            .any(|c| c.name == name || &*c.velocity.name() == name)
            || model.parameters().iter().any(|p| p.name == name)
            || model.inputs().iter().any(|u| u == name)
    };
    (1..=m)
        .map(|j| {
            let name = format!("v{j}");
            if taken(&name) {
                Err(DeriveError::PseudoVelocityName {
                    model: model.name().to_string(),
                    name,
                    m,
                })
            } else {
                Ok(Symbol::new(&name))
            }
        })
        .collect()
}

//! The kinematic model q̇ = G(q)v of a model file, given or derived from its
//! constraints.
//!
//! A file that gives `[kinematics] G` (n × m) is taken at its word. A file that
//! gives only its constraints A(q)ᵀq̇ = 0 (k Pfaffian rows, and ∇hᵢ for each
//! holonomic hᵢ(q) = 0) gets the G whose columns span the null space of Aᵀ, by
//! exact Gauss-Jordan elimination
//! ([`crate::constraints::feasible_directions::feasible_directions`]): for the
//! unicycle (cos θ, sin θ, 0) and (0, 0, 1). The basis is the elimination's, with
//! each column freed of denominators; it is stable (the same file gives the same
//! G) but need not be the one a book prints, so the pseudo-velocities v may be
//! scaled against a given G's. Where a pivot of the elimination vanishes the
//! columns lose rank: the rear-wheel car's driving column is 2 l sin θ cos φ times
//! (cos θ, sin θ, tan φ / l, 0), zero where sin θ = 0.

use super::CompiledSystemError;
use crate::constraints::feasible_directions::feasible_directions;
use crate::constraints::pfaffian::constraint_rows;
use crate::model::Model;
use kinodyn_sym::Expr;

/// q̇ = G(q)v: G (n rows of m entries) and the names of the m pseudo-velocities v.
#[derive(Debug, Clone)]
pub struct FeasibleVelocities {
    /// G(q), n × m, row-major as rows.
    pub g: Vec<Vec<Expr>>,
    /// The names of v: `[kinematics] inputs`, else `v1, …, v_m`.
    pub names: Vec<String>,
}

/// The model's G, given or spanning the null space of its constraint rows Aᵀ, with
/// the names of v. Fails when the file names a number of pseudo-velocities other
/// than the m columns of the derived G.
///
/// ```
/// use kinodyn::compiled::feasible_velocities;
/// use kinodyn::model::Model;
/// let text = "name = \"rolling_disk\"\n[coordinates]\nx = {}\ny = {}\ntheta = {}\n\
///             [constraints]\npfaffian = [[\"sin(theta)\", \"-cos(theta)\", 0]]\n";
/// let g = feasible_velocities(&Model::from_str(text, "rolling_disk.toml").unwrap()).unwrap();
/// assert_eq!((g.g.len(), g.names.as_slice()), (3, &["v1".to_string(), "v2".to_string()][..]));
/// ```
pub fn feasible_velocities(model: &Model) -> Result<FeasibleVelocities, CompiledSystemError> {
    let g = match model.kinematics_g() {
        Some(g) => g.to_vec(),
        None => {
            let rows: Vec<Vec<Expr>> = constraint_rows(model).into_iter().map(|r| r.a).collect();
            feasible_directions(&rows, model.coordinates().len())
        }
    };
    let m = g.first().map_or(0, Vec::len);
    let names = match model.kinematics_inputs() {
        Some(names) if names.len() == m => names.to_vec(),
        Some(names) => {
            return Err(CompiledSystemError::PseudoVelocityCount {
                model: model.name().to_string(),
                names: names.len(),
                columns: m,
            });
        }
        None => (1..=m).map(|j| format!("v{j}")).collect(),
    };
    Ok(FeasibleVelocities { g, names })
}

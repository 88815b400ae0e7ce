//! Euler-Lagrange dynamics: M(q)q̈ + b(q, q̇) = B(q)u and the control form.
//!
//! From the kinetic energy T = ½ q̇ᵀM(q)q̇ (M given, or derived from bodies:
//! [`kinetic_energy`](mod@kinetic_energy)), the potential V(q) ([`potential`]), the
//! external forces f_ext = f − ∂R/∂q̇ ([`dissipation`]) and B(q), the Euler-Lagrange
//! equations give b = Ṁq̇ − ½∇(q̇ᵀMq̇) + ∇V − f_ext ([`euler_lagrange`]); the Coriolis
//! matrix C(q, q̇) from the Christoffel symbols ([`christoffel`]) has
//! C q̇ = Ṁq̇ − ½∇(q̇ᵀMq̇); the control form is ẋ = f(x) + g(x)u ([`control_form`](fn@control_form)).
//!
//! Everything is symbolic, parameters stay symbols, and every result is in normal form
//! ([`kinodyn_sym::normal`](mod@kinodyn_sym::normal)). The work is done inside the normal form (a derivative of
//! Fourier polynomials, [`derivative`]) and converted to expressions once.
//!
//! For a nonholonomic dynamic model (constraints and dynamics) the same derivation
//! gives K(q) as `mass_matrix`, n(q, q̇) as `b` and S(q) as `input_matrix`,
//! unreduced: K q̈ + n = Aλ + S u.
//!
//! ```
//! use kinodyn::mechanics::equations_of_motion;
//! use kinodyn::model::Model;
//! use kinodyn_sym::{equivalent, parse};
//! let eom = equations_of_motion(&Model::load("planar_2link").unwrap()).unwrap();
//! let b2 = parse("m2*l1*lc2*sin(q2)*q1_dot^2 + m2*lc2*g*sin(q1 + q2)").unwrap();
//! assert!(equivalent(&eom.b[1], &b2));
//! ```

pub mod christoffel;
pub mod control_form;
pub mod derivative;
pub mod dissipation;
pub mod euler_lagrange;
pub mod kinetic_energy;
mod mass_derivatives;
pub mod potential;

mod accumulate;

pub use christoffel::{CoriolisMatrix, coriolis_matrix};
pub use control_form::{ControlForm, ExplicitControlForm, control_form, explicit_inverse};
pub use dissipation::external_forces;
pub use euler_lagrange::velocity_product_terms;
pub use kinetic_energy::{kinetic_energy, mass_matrix_from_bodies};
pub use potential::{gradient, gravity_potential};

use crate::model::{Model, ModelKind, WrongKind};
use kinodyn_sym::normal::Frac;
use kinodyn_sym::normal::convert::from_expr;
use kinodyn_sym::normal::output::ExprBuilder;
use kinodyn_sym::{Expr, Symbol};

/// Why equations of motion could not be derived or used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MechanicsError {
    /// The model has no Euler-Lagrange dynamics (no `[dynamics]` or `[[bodies]]`): a
    /// kinematic model or its dynamic extension.
    #[error(transparent)]
    WrongKind(#[from] WrongKind),
    /// The model is a kinematic tree of spatial bodies: its dynamics are evaluated
    /// numerically by the recursive algorithms ([`crate::spatial`]), not derived.
    #[error(
        "`{model}` is a kinematic tree of spatial bodies: its M(q), b(q, q_dot) and q_ddot are evaluated numerically (RNEA, CRBA, ABA), and there are no symbolic equations of motion to derive"
    )]
    SpatialTree {
        /// The model's name.
        model: String,
    },
    /// An explicit symbolic inverse was asked of a matrix larger than 3 × 3.
    #[error(
        "an explicit symbolic inverse is built for n ≤ 3 only (here n = {n}); solve numerically instead"
    )]
    InverseTooLarge {
        /// The matrix size.
        n: usize,
    },
    /// The determinant is identically zero.
    #[error("the matrix is singular: its determinant is identically 0")]
    SingularMatrix,
    /// A parameter value given for folding is not finite.
    #[error("parameter `{name}` = {value} is not finite")]
    NonFiniteParameter {
        /// The parameter's name.
        name: String,
        /// The value given.
        value: f64,
    },
    /// A symbol has no value and is not an input of the evaluator.
    #[error("cannot compile: {0}")]
    Compile(#[from] kinodyn_sym::compile::CompileError),
    /// A normal form of the derivation went over the symbolic engine's size limits
    /// ([`kinodyn_sym::limits`]; each can be raised).
    #[error(transparent)]
    SizeLimit(#[from] kinodyn_sym::SizeLimit),
}

/// M(q)q̈ + b(q, q̇) = B(q)u with its pieces, all in normal form.
///
/// Sizes: n coordinates, m inputs. Units follow the model: M in kg (or kg m²),
/// b, ∇V and f_ext in N (or N m), T and V in J.
#[derive(Debug, Clone)]
pub struct EquationsOfMotion {
    /// The name of the model this comes from.
    pub model: String,
    /// What kind of model this comes from (dynamic or nonholonomic dynamic).
    pub kind: ModelKind,
    /// The coordinates q (n).
    pub q: Vec<Symbol>,
    /// The velocities q̇ (n), named `<q>_dot`.
    pub qdot: Vec<Symbol>,
    /// The inputs u (m).
    pub inputs: Vec<Symbol>,
    /// The model's parameters, in file order (they stay symbols in every expression).
    pub parameters: Vec<Symbol>,
    /// M(q), n × n, symmetric (K(q) for a nonholonomic dynamic model).
    pub mass_matrix: Vec<Vec<Expr>>,
    /// b(q, q̇) = Ṁq̇ − ½∇(q̇ᵀMq̇) + ∇V − f_ext (n(q, q̇) for a nonholonomic model).
    pub b: Vec<Expr>,
    /// C(q, q̇), n × n, from the Christoffel symbols: C q̇ = Ṁq̇ − ½∇(q̇ᵀMq̇). Built on
    /// first use (it is the largest output and b does not need it); derefs to
    /// `Vec<Vec<Expr>>`.
    pub coriolis: CoriolisMatrix,
    /// ∇V (n).
    pub gravity: Vec<Expr>,
    /// f_ext = forces − ∂R/∂q̇ (n).
    pub external: Vec<Expr>,
    /// B(q), n × m (S(q) for a nonholonomic model).
    pub input_matrix: Vec<Vec<Expr>>,
    /// V(q): the bodies' gravity potential plus the model's potential.
    pub potential: Expr,
    /// T = ½ q̇ᵀ M q̇.
    pub kinetic_energy: Expr,
}

/// The Euler-Lagrange equations of a dynamic or nonholonomic dynamic model.
///
/// Fails with [`MechanicsError::WrongKind`] for a kinematic model (or its dynamic
/// extension, which has no Euler-Lagrange dynamics), and with
/// [`MechanicsError::SizeLimit`] when a normal form of the derivation would go over the
/// size limits in force ([`kinodyn_sym::limits`]).
pub fn equations_of_motion(model: &Model) -> Result<EquationsOfMotion, MechanicsError> {
    kinodyn_sym::limits::checked_as("the Euler-Lagrange equations", || {
        derive_equations_of_motion(model)
    })?
}

/// [`equations_of_motion`] without its check of the size limits.
fn derive_equations_of_motion(model: &Model) -> Result<EquationsOfMotion, MechanicsError> {
    if matches!(
        model.kind(),
        ModelKind::Kinematic | ModelKind::DynamicExtension
    ) {
        return Err(WrongKind::new(
            model,
            "the equations of motion (from [dynamics] or [[bodies]])",
            &[ModelKind::Dynamic, ModelKind::NonholonomicDynamic],
        )
        .into());
    }
    if model.is_spatial() {
        return Err(MechanicsError::SpatialTree {
            model: model.name().to_string(),
        });
    }
    let q = model.coordinate_symbols();
    let qdot = model.velocity_symbols();
    let m: Vec<Vec<Frac>> = match model.mass_matrix() {
        Some(mm) => mm
            .iter()
            .map(|r| r.iter().map(from_expr).collect())
            .collect(),
        None => kinetic_energy::bodies_mass_matrix(model.bodies(), &q),
    };
    let v = potential::potential_frac(model.bodies(), model.gravity(), model.potential());
    let grad_v: Vec<Frac> = q.iter().map(|&s| derivative::derivative(&v, s)).collect();
    let external = dissipation::external_forces_frac(model.forces(), model.dissipation(), &qdot);
    let dm = mass_derivatives::mass_derivatives(&m, &q);
    let velocity = christoffel::velocity_terms(&dm, &qdot);
    let b = euler_lagrange::bias(&velocity, &grad_v, &external);
    let t = kinetic_energy::kinetic_energy_frac(&m, &qdot);
    let input_matrix = model
        .input_matrix()
        .unwrap_or(&[])
        .iter()
        .map(|r| r.iter().map(kinodyn_sym::normal).collect())
        .collect();
    // One builder for every output: monomials and trigonometric factors are shared.
    let mut out = ExprBuilder::new();
    let mut vec_expr = |v: &[Frac]| v.iter().map(|f| out.frac(f)).collect::<Vec<Expr>>();
    let b_expr = vec_expr(&b);
    let gravity = vec_expr(&grad_v);
    let external = vec_expr(&external);
    let mass_matrix = kinetic_energy::symmetric_to_exprs(&m, &mut out);
    let coriolis = CoriolisMatrix::new(dm, qdot.clone());
    Ok(EquationsOfMotion {
        model: model.name().to_string(),
        kind: model.kind(),
        q,
        qdot,
        inputs: model.inputs().iter().map(|s| Symbol::new(s)).collect(),
        parameters: model.parameters().iter().map(|p| p.symbol).collect(),
        mass_matrix,
        coriolis,
        gravity,
        external,
        input_matrix,
        potential: out.frac(&v),
        kinetic_energy: out.frac(&t),
        b: b_expr,
    })
}

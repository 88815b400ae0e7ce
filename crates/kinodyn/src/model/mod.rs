//! Model files: the TOML description of a system → an immutable [`Model`].
//!
//! A model names its n coordinates q (in file order), their velocities `q_dot`, its
//! parameters with default values, its inputs, and the symbolic pieces: the mass
//! matrix M(q) (or bodies from which kinodyn derives it), the potential V(q), external
//! forces f_ext(q, q̇), a Rayleigh dissipation R(q, q̇), the input matrix B(q) (n × m),
//! Pfaffian constraints A(q)ᵀq̇ = 0 (k rows of length n), holonomic constraints
//! h(q) = 0, and a kinematic model q̇ = G(q)v (G is n × m).
//!
//! The file format is documented key by key in docs/model-format.md. The decisions
//! behind it:
//!
//! - **Order.** Coordinates and parameters keep the order of the file; q is the
//!   coordinates in that order.
//! - **Parameters** are `l1 = 1.0`, or `l1 = { value = 1.0, unit = "m", doc = "length
//!   of link 1" }` (unit and doc optional). Values are finite numbers.
//! - **Coordinates** are `q1 = { kind = "angle", unit = "rad", doc = "…" }`, every key
//!   optional (`x = {}`); kind is "angle" or "length" (the default).
//! - **Where symbols may appear.** Coordinates and parameters: everywhere.
//!   Velocities `<coord>_dot`: only in `dynamics.forces` and `dynamics.dissipation`.
//!   Inputs (they enter through `input_matrix` only), pseudo-velocities, body names and
//!   time `t`: nowhere. `pi` is π.
//! - **Names** are identifiers, each declared once across coordinates, velocities,
//!   parameters, inputs, pseudo-velocities and bodies; `pi`, `t` and the function
//!   names are reserved.
//! - **Dynamics** exist when `[dynamics]` or `[[bodies]]` is present. They need
//!   `mass_matrix` or `[[bodies]]`, not both; `gravity` goes with bodies only (with a
//!   mass matrix, write gravity into `potential`); with bodies, `potential` adds to
//!   the gravity potential. `input_matrix` is required when `[inputs] names` is not
//!   empty; with no inputs, B is n × 0. `[inputs]` without dynamics is an error.
//! - **Bodies**: a planar body has a 2-entry `position` and optionally `inertia` with
//!   `angle` (both or neither); a 3-entry `position` is a point mass in 3-D, without
//!   `inertia` or `angle`. All bodies have one dimension, and `gravity` has it too.
//! - **Kinematics**: `G` is n × m; `inputs`, when given, has m names; without them
//!   the columns are `v1, …, vm`. `inputs` alone needs constraints to derive G from.
//! - **Kind** ([`ModelKind`]): no dynamics → kinematic (needs G or a constraint);
//!   dynamics and no constraint and no G → dynamic; dynamics with constraints
//!   (Pfaffian or holonomic) or G → nonholonomic dynamic.
//! - **Variants** `[variants.NAME]` hold the sections of a model (not `format`, `name`,
//!   `source`) plus `doc = "…"`; a variant replaces each key it gives and leaves the
//!   others (see `variant.rs`). Variants do not stack: [`Model::with_variant`] starts
//!   from the file.
//! - **Extension** `extension = "dynamic"` (at the top of the file, or in a variant)
//!   turns a kinematic model q̇ = G(q)v into its dynamic extension v̇ = a: state
//!   x = (q, v), inputs the pseudo-accelerations `<v>_dot` ([`ModelKind::DynamicExtension`]).
//!   It needs `kinematics.G` and no dynamics. See docs/model-format.md.
//! - **Built-in names** win over files in [`Model::load`].
//! - **Bounds.** A model file is read up to [`DEFAULT_MAX_FILE_BYTES`] (or the bound
//!   given to [`Model::load_bounded`]); every expression is brought to normal form once
//!   when it is read, and one over the size limits of [`kinodyn_sym::limits`] is an
//!   [`ErrorKind::TooLarge`] at its key, so that no derivation starts on it.
//!
//! Nothing is derived here: Euler-Lagrange and the constraint analyses work on top.
//!
//! ```
//! use kinodyn::model::{Model, ModelKind};
//! let m = Model::load("unicycle").unwrap();
//! assert_eq!(m.kind(), ModelKind::Kinematic);
//! assert_eq!(m.coordinate_names(), ["x", "y", "theta"]);
//! let g = m.kinematics_g().unwrap();
//! let at = [("theta", 0.3)];
//! assert!((kinodyn_sym::eval(&g[1][0], &at).unwrap() - 0.3f64.sin()).abs() < 1e-15);
//! let err = Model::from_str("[coordinates]\nx = {}\n[kinematics]\nG = [[\"cos(\"]]\n", "bad.toml")
//!     .unwrap_err();
//! assert_eq!(err.line_col(), Some((4, 12)));
//! ```

pub mod builtin;
mod context;
mod dynamics;
mod error;
mod expression;
mod file;
mod load;
mod merged;
mod read;
mod scope;
mod semantics;
mod spatial_bodies;
mod spatial_tree;
mod types;
mod variant;
mod wrong_kind;
mod zero_denominator;

pub use error::{ErrorKind, ModelError};
pub use read::DEFAULT_MAX_FILE_BYTES;
pub use spatial_tree::TreeDynamics;
use types::Dynamics;
pub use types::{
    Body, Coordinate, CoordinateKind, Extension, ModelKind, Parameter, SpatialBody, SpatialJoint,
    SpatialJointKind,
};
pub use wrong_kind::WrongKind;

use kinodyn_sym::{Expr, Symbol};
use std::collections::HashMap;
use std::sync::Arc;

/// An immutable model of a mechanical system, loaded from a model file.
///
/// Sizes: n = number of coordinates; m = number of inputs (`[inputs] names` for a
/// dynamic model, the pseudo-velocities for a kinematic one); k = number of Pfaffian
/// constraint rows.
#[derive(Debug, Clone)]
pub struct Model {
    pub(crate) name: String,
    pub(crate) title: String,
    pub(crate) source: Option<String>,
    pub(crate) origin: String,
    pub(crate) text: Arc<str>,
    pub(crate) variant: Option<String>,
    pub(crate) variants: Vec<(String, Option<String>)>,
    pub(crate) overrides: Vec<(String, f64)>,
    pub(crate) coordinates: Vec<Coordinate>,
    pub(crate) parameters: Vec<Parameter>,
    pub(crate) inputs: Vec<String>,
    pub(crate) dynamics: Option<Dynamics>,
    pub(crate) pfaffian: Vec<Vec<Expr>>,
    pub(crate) holonomic: Vec<Expr>,
    /// The byte span of each holonomic constraint's entry in `text`.
    pub(crate) holonomic_at: Vec<std::ops::Range<usize>>,
    pub(crate) kinematics_inputs: Option<Vec<String>>,
    pub(crate) kinematics_g: Option<Vec<Vec<Expr>>>,
    pub(crate) extension: Option<Extension>,
}

impl Model {
    /// An error of `kind` about the model as a whole (no place in its file).
    pub(crate) fn flag_error(&self, kind: ErrorKind, message: String) -> ModelError {
        ModelError::at(kind, &self.origin, &self.text, None, message)
    }

    /// The model's name (`name = "…"`, else the file's stem).
    pub fn name(&self) -> &str {
        &self.name
    }
    /// A one-line description.
    pub fn title(&self) -> &str {
        &self.title
    }
    /// Where the model comes from (`source = "Lecture 2, Example 2"`), if given.
    pub fn source(&self) -> Option<&str> {
        self.source.as_deref()
    }
    /// The file name or built-in name it was loaded from.
    pub fn origin(&self) -> &str {
        &self.origin
    }
    /// The model file's text, as written.
    pub fn text(&self) -> &str {
        &self.text
    }
    /// The model as one model file of its own: the file's text with the variant merged
    /// in (its keys replacing the file's, the `[variants]` table dropped) and the
    /// parameter overrides written as the parameters' values. Comments and layout are
    /// kept where the variant does not replace them. Loading it gives this model.
    ///
    /// ```
    /// use kinodyn::model::Model;
    /// let m = Model::load("planar_2link").unwrap().with_variant("joint1_only").unwrap();
    /// let m = m.with_params(&[("l1", 2.0)]).unwrap();
    /// let again = Model::from_str(&m.merged_text(), "merged.toml").unwrap();
    /// assert_eq!(again.parameters()[0].value, 2.0);
    /// assert!(again.variants().is_empty());
    /// ```
    pub fn merged_text(&self) -> String {
        merged::merged_text(&self.text, self.variant(), &self.overrides)
            .unwrap_or_else(|| self.text.to_string())
    }
    /// The parameter values set by [`Model::with_params`], in the order they were set:
    /// (name, value).
    pub fn parameter_overrides(&self) -> &[(String, f64)] {
        &self.overrides
    }
    /// The variant merged in, if any.
    pub fn variant(&self) -> Option<&str> {
        self.variant.as_deref()
    }
    /// The variants the file offers: (name, description).
    pub fn variants(&self) -> &[(String, Option<String>)] {
        &self.variants
    }

    /// Kinematic, dynamic, nonholonomic dynamic, or the dynamic extension of a
    /// kinematic model (see [`ModelKind`]).
    pub fn kind(&self) -> ModelKind {
        if self.extension == Some(Extension::Dynamic) {
            return ModelKind::DynamicExtension;
        }
        match (
            &self.dynamics,
            !self.pfaffian.is_empty() || !self.holonomic.is_empty() || self.kinematics_g.is_some(),
        ) {
            (None, _) => ModelKind::Kinematic,
            (Some(_), false) => ModelKind::Dynamic,
            (Some(_), true) => ModelKind::NonholonomicDynamic,
        }
    }

    /// The n coordinates, in file order.
    pub fn coordinates(&self) -> &[Coordinate] {
        &self.coordinates
    }
    /// The names of the n coordinates.
    pub fn coordinate_names(&self) -> Vec<&str> {
        self.coordinates.iter().map(|c| c.name.as_str()).collect()
    }
    /// The symbols q of the n coordinates.
    pub fn coordinate_symbols(&self) -> Vec<Symbol> {
        self.coordinates.iter().map(|c| c.symbol).collect()
    }
    /// The symbols q̇ (`q_dot`) of the n velocities.
    pub fn velocity_symbols(&self) -> Vec<Symbol> {
        self.coordinates.iter().map(|c| c.velocity).collect()
    }

    /// The parameters, in file order, with their current values.
    pub fn parameters(&self) -> &[Parameter] {
        &self.parameters
    }
    /// The current parameter values as (symbol, value) pairs in file order, to
    /// fold into compiled code.
    pub fn parameter_bindings(&self) -> Vec<(Symbol, f64)> {
        self.parameters
            .iter()
            .map(|p| (p.symbol, p.value))
            .collect()
    }
    /// The current parameter values by symbol, for evaluation.
    pub fn parameter_values(&self) -> HashMap<Symbol, f64> {
        self.parameters
            .iter()
            .map(|p| (p.symbol, p.value))
            .collect()
    }

    /// The m input names u of a dynamic model (`[inputs] names`); empty for a kinematic
    /// one; for a dynamic extension, the pseudo-accelerations `<v>_dot`.
    pub fn inputs(&self) -> &[String] {
        &self.inputs
    }

    /// The extension the file (or its variant) asks for (`extension = "dynamic"`).
    pub fn extension(&self) -> Option<Extension> {
        self.extension
    }

    /// M(q) (n × n, symmetric), when given as `mass_matrix`; for a nonholonomic
    /// dynamic model this is K(q). `None` when the model lists bodies instead.
    pub fn mass_matrix(&self) -> Option<&[Vec<Expr>]> {
        self.dynamics.as_ref()?.mass_matrix.as_deref()
    }
    /// The bodies from which M(q) and the gravity potential are derived (may be empty).
    pub fn bodies(&self) -> &[Body] {
        self.dynamics.as_ref().map_or(&[], |d| &d.bodies)
    }
    /// Gravity's acceleration vector (2 or 3 entries, as the body positions), if given.
    pub fn gravity(&self) -> Option<&[Expr]> {
        self.dynamics.as_ref()?.gravity.as_deref()
    }
    /// V(q), the potential given in the file (not including the bodies' gravity).
    pub fn potential(&self) -> Option<&Expr> {
        self.dynamics.as_ref()?.potential.as_ref()
    }
    /// f_ext(q, q̇), n generalised external forces, if given.
    pub fn forces(&self) -> Option<&[Expr]> {
        self.dynamics.as_ref()?.forces.as_deref()
    }
    /// The Rayleigh function R(q, q̇); it adds f_ext = −∂R/∂q̇.
    pub fn dissipation(&self) -> Option<&Expr> {
        self.dynamics.as_ref()?.dissipation.as_ref()
    }
    /// B(q), n × m (S(q) for a nonholonomic dynamic model); `None` for a kinematic model.
    pub fn input_matrix(&self) -> Option<&[Vec<Expr>]> {
        self.dynamics.as_ref().map(|d| d.input_matrix.as_slice())
    }

    /// The k Pfaffian rows a_i(q)ᵀ, each of length n: A(q)ᵀq̇ = 0.
    pub fn pfaffian(&self) -> &[Vec<Expr>] {
        &self.pfaffian
    }
    /// The holonomic constraints h_i(q) = 0.
    pub fn holonomic(&self) -> &[Expr] {
        &self.holonomic
    }
    /// Where the holonomic constraint `i` (from 0) is written: 1-based line and
    /// column (in characters) of its entry in [`Model::text`], if it has one.
    pub fn holonomic_position(&self, i: usize) -> Option<(usize, usize)> {
        let at = self.holonomic_at.get(i)?;
        self.text
            .get(..at.start)
            .map(|_| error::line_col(&self.text, at.start))
    }
    /// G(q), n × m, of q̇ = G(q)v, when the file gives it.
    pub fn kinematics_g(&self) -> Option<&[Vec<Expr>]> {
        self.kinematics_g.as_deref()
    }
    /// The names of the m pseudo-velocities v, when the file gives them (or gives G,
    /// whose columns then are `v1, …, vm`).
    pub fn kinematics_inputs(&self) -> Option<&[String]> {
        self.kinematics_inputs.as_deref()
    }
    /// The inputs a user drives the model with: the pseudo-velocities v of a
    /// kinematic model (as the file names them; none when it gives constraints only,
    /// see [`crate::derive::kinematics()`] for the derived names), else the inputs u
    /// ([`Model::inputs`]).
    pub fn driven_inputs(&self) -> Vec<String> {
        match self.kind() {
            ModelKind::Kinematic => self
                .kinematics_inputs()
                .map_or_else(Vec::new, <[String]>::to_vec),
            _ => self.inputs().to_vec(),
        }
    }
}

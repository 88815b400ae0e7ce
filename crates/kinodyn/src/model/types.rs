//! The plain pieces a [`super::Model`] is made of.

use kinodyn_sym::{Expr, Symbol};

/// Whether a coordinate lives on a circle (wrapped in reports and plots) or on a line.
/// It changes no algebra.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CoordinateKind {
    /// An angle, in radians.
    Angle,
    /// A length (the default), in metres, or any other unbounded coordinate.
    Length,
}

/// A generalised coordinate q_i and its velocity q̇_i (`q_dot`).
#[derive(Debug, Clone, PartialEq)]
pub struct Coordinate {
    /// The name, as in the file.
    pub name: String,
    /// The coordinate's symbol q_i.
    pub symbol: Symbol,
    /// The velocity's symbol q̇_i, named `<name>_dot`.
    pub velocity: Symbol,
    /// Angle or length.
    pub kind: CoordinateKind,
    /// Unit, if the file gives one.
    pub unit: Option<String>,
    /// Description, if the file gives one.
    pub doc: Option<String>,
}

/// A parameter with its default and current value.
#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// The name, as in the file.
    pub name: String,
    /// Its symbol.
    pub symbol: Symbol,
    /// The default value given in the file (after the variant, if any).
    pub default: f64,
    /// The current value: the default, or an override from `with_params`.
    pub value: f64,
    /// Unit, if the file gives one.
    pub unit: Option<String>,
    /// Description, if the file gives one.
    pub doc: Option<String>,
}

/// A rigid body of a bodies model, from which T = Σ ½ m|ṗ|² + ½ I θ̇² and
/// V = −Σ m g·p are derived.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// The body's name (a label, not a symbol).
    pub name: String,
    /// Mass m (kg).
    pub mass: Expr,
    /// Moment of inertia I about the centre of mass (kg m²), planar bodies only.
    pub inertia: Option<Expr>,
    /// Position p(q) of the centre of mass: 2 entries (planar) or 3 (point mass in 3-D).
    pub position: Vec<Expr>,
    /// Orientation θ(q) in the plane (planar bodies only).
    pub angle: Option<Expr>,
}

impl Body {
    /// 2 for a planar body, 3 for a point mass in 3-D.
    pub fn dimension(&self) -> usize {
        self.position.len()
    }
}

/// The kind of a spatial body's joint to its parent.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum SpatialJointKind {
    /// A rotation by q (rad) about the axis, with position limits.
    Revolute,
    /// A rotation by q (rad) about the axis, without limits (one angle coordinate).
    Continuous,
    /// A translation by q (m) along the axis.
    Prismatic,
    /// No motion: the body is welded to its parent.
    Fixed,
}

impl SpatialJointKind {
    /// The name in a model file and in URDF: `revolute`, `continuous`, `prismatic`,
    /// `fixed`.
    pub fn as_str(self) -> &'static str {
        match self {
            SpatialJointKind::Revolute => "revolute",
            SpatialJointKind::Continuous => "continuous",
            SpatialJointKind::Prismatic => "prismatic",
            SpatialJointKind::Fixed => "fixed",
        }
    }
}

/// The joint that joins a spatial body to its parent (or to the world).
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialJoint {
    /// Revolute, continuous, prismatic or fixed.
    pub kind: SpatialJointKind,
    /// The index (into the model's coordinates) of the joint's coordinate; `None`
    /// for a fixed joint.
    pub coordinate: Option<usize>,
    /// The axis in the joint frame (any nonzero length), default (1, 0, 0).
    pub axis: [Expr; 3],
    /// The joint frame's origin in the parent's frame (m), URDF's `<origin xyz>`.
    pub xyz: [Expr; 3],
    /// The joint frame's orientation in the parent's frame, roll, pitch, yaw about
    /// fixed axes (rad): R = R_z(yaw) R_y(pitch) R_x(roll), URDF's `<origin rpy>`.
    pub rpy: [Expr; 3],
    /// Viscous damping d ≥ 0 (N m s/rad or N s/m): the joint force −d q̇.
    pub damping: Expr,
    /// Metadata kept for the user: the joint's own name (URDF's), position limits
    /// (rad or m), effort (N m or N), velocity (rad/s or m/s) and friction limits.
    pub name: Option<String>,
    /// Lower position limit.
    pub lower: Option<f64>,
    /// Upper position limit.
    pub upper: Option<f64>,
    /// Effort limit.
    pub effort: Option<f64>,
    /// Velocity limit.
    pub velocity: Option<f64>,
    /// Coulomb friction (metadata; not in the dynamics).
    pub friction: Option<f64>,
}

/// A rigid body of a kinematic tree: its parent, its joint, and its mass, centre of
/// mass and 3 × 3 inertia tensor in its own frame. Every number is an expression of
/// the parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct SpatialBody {
    /// The body's name.
    pub name: String,
    /// The index of the parent among the spatial bodies (it comes earlier), or
    /// `None` for a body joined to the fixed world.
    pub parent: Option<usize>,
    /// The joint to the parent.
    pub joint: SpatialJoint,
    /// m (kg).
    pub mass: Expr,
    /// c, the centre of mass in the body frame (m).
    pub com: [Expr; 3],
    /// The tensor about c (kg m²), in axes rotated by `inertia_rpy` from the body's.
    pub inertia: [[Expr; 3]; 3],
    /// The orientation of the inertia's axes in the body frame (rad, as `rpy`).
    pub inertia_rpy: [Expr; 3],
    /// Meshes or other drawing references (URDF `<visual>` meshes); no part of the
    /// dynamics.
    pub visual: Vec<String>,
}

/// The kinds of model: the three of the model-file contract, and the dynamic
/// extension of a kinematic model (`extension = "dynamic"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelKind {
    /// No dynamics: q̇ = G(q)v, state q, inputs the pseudo-velocities v.
    Kinematic,
    /// Dynamics and no constraints: M(q)q̈ + b(q, q̇) = B(q)u, state (q, q̇).
    Dynamic,
    /// Dynamics and constraints (or a given G): K(q)q̈ + n = Aλ + S(q)u with
    /// Aᵀq̇ = 0, reduced to state (q, v).
    NonholonomicDynamic,
    /// A kinematic model q̇ = G(q)v extended with v̇ = a (`extension = "dynamic"`):
    /// state x = (q, v), inputs the pseudo-accelerations a, ẋ = (G(q)v, 0) + (0, I)a.
    DynamicExtension,
}

/// A transformation of the model the file describes (`extension = "…"`).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Extension {
    /// `extension = "dynamic"`: the dynamic extension of q̇ = G(q)v, with the
    /// pseudo-velocities v as states and their rates a = v̇ (named `<v>_dot`) as inputs.
    Dynamic,
}

impl ModelKind {
    /// The name used in JSON output: "kinematic", "dynamic", "nonholonomic_dynamic",
    /// "dynamic_extension".
    pub fn as_str(self) -> &'static str {
        match self {
            ModelKind::Kinematic => "kinematic",
            ModelKind::Dynamic => "dynamic",
            ModelKind::NonholonomicDynamic => "nonholonomic_dynamic",
            ModelKind::DynamicExtension => "dynamic_extension",
        }
    }
}

/// The symbolic dynamics of a model: T = ½ q̇ᵀM(q)q̇ (given or from bodies), V(q),
/// f_ext(q, q̇), R(q, q̇) and B(q).
#[derive(Debug, Clone)]
pub(crate) struct Dynamics {
    pub mass_matrix: Option<Vec<Vec<Expr>>>,
    pub bodies: Vec<Body>,
    pub spatial: Vec<SpatialBody>,
    pub gravity: Option<Vec<Expr>>,
    pub potential: Option<Expr>,
    pub forces: Option<Vec<Expr>>,
    pub dissipation: Option<Expr>,
    pub input_matrix: Vec<Vec<Expr>>,
}

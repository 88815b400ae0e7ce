//! Spatial rigid-body dynamics of kinematic trees (Featherstone, *Rigid Body Dynamics
//! Algorithms*, 2008): the numeric route for 3-D arms, beside the symbolic
//! Euler-Lagrange route of [`crate::mechanics`].
//!
//! A [`KinematicTree`] is a tree of rigid bodies, each joined to its parent by a
//! revolute, prismatic or fixed joint. Its coordinates q are the joint positions of
//! the moving joints, in tree order (parents before children). The algorithms give the
//! terms of M(q)q̈ + b(q, q̇) = τ:
//!
//! - [`inverse_dynamics`] (RNEA): τ = M(q)q̈ + b(q, q̇), O(n);
//! - [`mass_matrix`] (CRBA): M(q), O(n²);
//! - [`forward_dynamics`] (ABA): q̈ = M(q)⁻¹(τ − b(q, q̇)), O(n);
//! - [`forward_kinematics`] and [`frame_jacobian`]: every body's pose in the world and
//!   the Jacobian of a body frame's velocity.
//!
//! Conventions. Spatial vectors put the angular part first: a motion (twist)
//! m = (ω, v) in rad/s and m/s, a force (wrench) f = (n, f) in N m and N, both taken at
//! the origin of the frame they are written in. Gravity enters as the base's fictitious
//! upward acceleration a₀ = (0, −g). Units: m, kg, kg m², rad; τ in N m for revolute
//! and N for prismatic joints.
//!
//! ```
//! use kinodyn::spatial::{Body, Joint, KinematicTree, Pose, RigidInertia, forward_dynamics,
//!     inverse_dynamics};
//! use nalgebra::{DVector, Matrix3, Vector3};
//!
//! // A pendulum: a point mass m = 2 kg at l = 0.5 m below a revolute joint about y.
//! let bob = RigidInertia::new(2.0, Vector3::new(0.0, 0.0, -0.5), Matrix3::zeros());
//! let tree = KinematicTree::new(
//!     vec![Body::new("bob", None, Joint::revolute(Vector3::y()), Pose::identity(), bob)],
//!     Vector3::new(0.0, 0.0, -9.81),
//! )
//! .unwrap();
//! // τ = m l² q̈ + m g l sin q; at q = 0.3, q̈ = 0 it is the gravity torque alone.
//! let q = DVector::from_vec(vec![0.3]);
//! let tau = inverse_dynamics(&tree, &q, &DVector::zeros(1), &DVector::zeros(1));
//! assert!((tau[0] - 2.0 * 9.81 * 0.5 * 0.3f64.sin()).abs() < 1e-12);
//! let qdd = forward_dynamics(&tree, &q, &DVector::zeros(1), &tau);
//! assert!(qdd[0].abs() < 1e-12);
//! ```

mod aba;
mod crba;
mod inertia;
mod joint;
mod kinematics;
mod motion;
mod pose;
mod rnea;
mod tree;

pub use aba::forward_dynamics;
pub use crba::mass_matrix;
pub use inertia::RigidInertia;
pub use joint::{Joint, JointKind};
pub use kinematics::{forward_kinematics, frame_jacobian};
pub use motion::{Force, Motion};
pub use pose::Pose;
pub use rnea::{bias_forces, gravity_forces, inverse_dynamics};
pub use tree::{Body, KinematicTree, TreeError};

//! URDF, the Unified Robot Description Format, read into a [`KinematicTree`].
//!
//! What is read, and how:
//!
//! - `<link>`: its `<inertial>` (`<origin xyz rpy>`, `<mass value>`, `<inertia ixx ixy
//!   ixz iyy iyz izz>`); a link without one has no mass. Visual and collision
//!   geometry play no part in the dynamics; the visual meshes' file names are kept
//!   ([`UrdfRobot::visuals`]) as references for drawing.
//! - `<joint>` elements that are children of `<robot>` (a `<joint>` inside a
//!   `<transmission>` names an actuated joint, not a joint, and is skipped), of type
//!   `revolute`, `continuous` (one angle coordinate, like a revolute joint without
//!   limits), `prismatic` or `fixed`, with `<parent link>`, `<child link>`, `<origin
//!   xyz rpy>` (default 0), `<axis xyz>` (default (1, 0, 0), any sign and length),
//!   `<limit lower upper effort velocity>` and `<dynamics damping friction>` kept as
//!   [`JointInfo`], and `<mimic>`.
//! - `floating` and `planar` joints are refused; so is a `<mimic>` joint unless it or
//!   the joint it follows is locked (see [`UrdfOptions::locked`]): a locked joint
//!   becomes a fixed joint at its given value (a mimic joint at multiplier × value +
//!   offset), as for a gripper held shut.
//! - The tree is rooted at the one link that is no joint's child, fixed to the world;
//!   bodies come in depth-first order of the joints as written, so the coordinates are
//!   the moving joints in that order.
//! - Gravity is (0, 0, −9.81) m/s² unless given in [`UrdfOptions::gravity`].
//!
//! Every error names the line and column of the element at fault.
//!
//! ```
//! use kinodyn::urdf::{UrdfOptions, read_urdf};
//! let text = r#"<robot name="pendulum">
//!   <link name="base"/>
//!   <link name="bob">
//!     <inertial><origin xyz="0 0 -0.5"/><mass value="2"/>
//!       <inertia ixx="0" ixy="0" ixz="0" iyy="0" iyz="0" izz="0"/></inertial>
//!   </link>
//!   <joint name="hinge" type="continuous">
//!     <parent link="base"/><child link="bob"/><axis xyz="0 1 0"/>
//!   </joint>
//! </robot>"#;
//! let robot = read_urdf(text, &UrdfOptions::default()).unwrap();
//! assert_eq!(robot.name, "pendulum");
//! assert_eq!(robot.tree.dof(), 1);
//! assert_eq!(robot.joints[0].name, "hinge");
//! ```

mod model_file;
mod read;

pub use model_file::model_file;
pub use read::read_urdf;

use crate::spatial::KinematicTree;
use nalgebra::Vector3;

/// How to read a URDF file.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfOptions {
    /// Joints held at a value (rad or m), read as fixed joints.
    pub locked: Vec<(String, f64)>,
    /// The gravitational acceleration in the world frame (m/s²).
    pub gravity: Vector3<f64>,
}

impl Default for UrdfOptions {
    fn default() -> Self {
        UrdfOptions {
            locked: Vec::new(),
            gravity: Vector3::new(0.0, 0.0, -9.81),
        }
    }
}

/// What a URDF file says of one moving joint beyond its motion: kept for the user,
/// for limits on a plan, and for damping as dissipation.
#[derive(Debug, Clone, PartialEq)]
pub struct JointInfo {
    /// The joint's name.
    pub name: String,
    /// The link it moves.
    pub child: String,
    /// `<limit lower upper>` (rad or m), absent for a continuous joint.
    pub position_limits: Option<(f64, f64)>,
    /// `<limit effort>` (N m or N).
    pub effort_limit: Option<f64>,
    /// `<limit velocity>` (rad/s or m/s).
    pub velocity_limit: Option<f64>,
    /// `<dynamics damping>` (N m s/rad or N s/m), 0 when absent.
    pub damping: f64,
    /// `<dynamics friction>` (N m or N), 0 when absent.
    pub friction: f64,
}

/// A robot read from URDF.
#[derive(Debug, Clone, PartialEq)]
pub struct UrdfRobot {
    /// `<robot name>`.
    pub name: String,
    /// The bodies, one per link (the root link first, fixed to the world).
    pub tree: KinematicTree,
    /// One entry per coordinate, in the tree's coordinate order.
    pub joints: Vec<JointInfo>,
    /// For each body (in tree order), the `filename`s of its link's visual meshes:
    /// references for drawing, no part of the dynamics.
    pub visuals: Vec<Vec<String>>,
    /// For each body, the rpy (rad) of its joint's `<origin>` as written (zero for the
    /// root); the body's `origin` holds its rotation matrix.
    pub origin_rpy: Vec<[f64; 3]>,
}

/// A URDF text that cannot be read, at a line and column (1-based).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("{line}:{column}: {message}")]
pub struct UrdfError {
    /// The line (1-based).
    pub line: u32,
    /// The column (1-based).
    pub column: u32,
    /// What is wrong.
    pub message: String,
}

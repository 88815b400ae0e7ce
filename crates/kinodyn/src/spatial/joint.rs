//! Joints: how a body moves relative to its parent.

use super::motion::Motion;
use super::pose::Pose;
use nalgebra::Vector3;

/// The kind of a joint, with its unit axis in the joint frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum JointKind {
    /// A rotation by q (rad) about the axis.
    Revolute(Vector3<f64>),
    /// A translation by q (m) along the axis.
    Prismatic(Vector3<f64>),
    /// No motion: the body is welded to its parent.
    Fixed,
}

/// A joint: its kind and, for a moving joint, its motion subspace S, the twist of the
/// body per unit of q̇ in the body's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Joint {
    /// The kind, with the axis normalised.
    pub kind: JointKind,
}

impl Joint {
    /// A revolute joint about `axis` (any nonzero length; normalised here).
    pub fn revolute(axis: Vector3<f64>) -> Self {
        Joint {
            kind: JointKind::Revolute(axis.normalize()),
        }
    }

    /// A prismatic joint along `axis` (normalised here).
    pub fn prismatic(axis: Vector3<f64>) -> Self {
        Joint {
            kind: JointKind::Prismatic(axis.normalize()),
        }
    }

    /// A fixed joint.
    pub fn fixed() -> Self {
        Joint {
            kind: JointKind::Fixed,
        }
    }

    /// Whether the joint moves (and so has a coordinate).
    pub fn moves(&self) -> bool {
        !matches!(self.kind, JointKind::Fixed)
    }

    /// The pose of the body frame in the joint frame at joint position q.
    pub fn pose(&self, q: f64) -> Pose {
        match self.kind {
            JointKind::Revolute(a) => Pose::rotation_about(&a, q),
            JointKind::Prismatic(a) => Pose::translation_by(a * q),
            JointKind::Fixed => Pose::identity(),
        }
    }

    /// S: (a, 0) for a revolute joint, (0, a) for a prismatic one, 0 for a fixed one.
    /// The axis is the same in the joint and the body frame.
    pub fn motion_subspace(&self) -> Motion {
        match self.kind {
            JointKind::Revolute(a) => Motion::new(a[0], a[1], a[2], 0.0, 0.0, 0.0),
            JointKind::Prismatic(a) => Motion::new(0.0, 0.0, 0.0, a[0], a[1], a[2]),
            JointKind::Fixed => Motion::zeros(),
        }
    }
}

//! A kinematic tree of rigid bodies: the bodies in tree order and their coordinates.

use super::inertia::RigidInertia;
use super::joint::Joint;
use super::pose::Pose;
use nalgebra::{DVector, Vector3};

/// One body of a tree: the joint that joins it to its parent (or to the fixed world),
/// where that joint sits, and the body's inertia.
#[derive(Debug, Clone, PartialEq)]
pub struct Body {
    /// The body's name (a URDF link's name).
    pub name: String,
    /// The index of the parent body, or `None` for a body joined to the world.
    pub parent: Option<usize>,
    /// The joint to the parent.
    pub joint: Joint,
    /// The pose of the joint frame in the parent's frame (URDF's joint `<origin>`); at
    /// q = 0 the body frame is the joint frame.
    pub origin: Pose,
    /// The body's inertia in its own frame.
    pub inertia: RigidInertia,
}

impl Body {
    /// A body named `name`.
    pub fn new(
        name: &str,
        parent: Option<usize>,
        joint: Joint,
        origin: Pose,
        inertia: RigidInertia,
    ) -> Self {
        Body {
            name: name.to_string(),
            parent,
            joint,
            origin,
            inertia,
        }
    }
}

/// A tree that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum TreeError {
    /// A body's parent does not come before it.
    #[error("body `{body}`: its parent (index {parent}) must come before it in the tree")]
    ParentOrder {
        /// The body.
        body: String,
        /// The parent index given.
        parent: usize,
    },
    /// A number that is not finite, a zero axis, or a negative mass.
    #[error("body `{body}`: {what}")]
    BadNumber {
        /// The body.
        body: String,
        /// What is wrong.
        what: String,
    },
    /// A state vector of the wrong length.
    #[error("{what} has {found} entries where the tree has {expected} coordinates")]
    Shape {
        /// Which vector.
        what: &'static str,
        /// Its length.
        found: usize,
        /// The number of coordinates.
        expected: usize,
    },
}

/// Rigid bodies in tree order (each parent before its children), with gravity.
#[derive(Debug, Clone, PartialEq)]
pub struct KinematicTree {
    bodies: Vec<Body>,
    /// The coordinate index of each body's joint, `None` for fixed joints.
    coordinate: Vec<Option<usize>>,
    gravity: Vector3<f64>,
}

impl KinematicTree {
    /// The tree of `bodies`, under the gravitational acceleration `gravity` (m/s², in the
    /// world frame; (0, 0, −9.81) for z up). The coordinates are the moving joints' in
    /// the order of `bodies`.
    pub fn new(bodies: Vec<Body>, gravity: Vector3<f64>) -> Result<Self, TreeError> {
        let bad = |b: &Body, what: &str| TreeError::BadNumber {
            body: b.name.clone(),
            what: what.to_string(),
        };
        if !gravity.iter().all(|g| g.is_finite()) {
            return Err(TreeError::BadNumber {
                body: "world".into(),
                what: "gravity is not finite".into(),
            });
        }
        let mut coordinate = Vec::with_capacity(bodies.len());
        let mut n = 0;
        for (i, b) in bodies.iter().enumerate() {
            if let Some(p) = b.parent {
                if p >= i {
                    return Err(TreeError::ParentOrder {
                        body: b.name.clone(),
                        parent: p,
                    });
                }
            }
            let s = b.joint.motion_subspace();
            if !s.iter().all(|x| x.is_finite()) || (b.joint.moves() && s.norm() < 0.5) {
                return Err(bad(b, "the joint axis is zero or not finite"));
            }
            let o = &b.origin;
            if !o
                .rotation
                .iter()
                .chain(o.translation.iter())
                .all(|x| x.is_finite())
            {
                return Err(bad(b, "the joint origin is not finite"));
            }
            let r = &b.inertia;
            if !(r.mass.is_finite() && r.mass >= 0.0) {
                return Err(bad(b, "the mass is negative or not finite"));
            }
            if !r
                .com
                .iter()
                .chain(r.inertia_com.iter())
                .all(|x| x.is_finite())
            {
                return Err(bad(b, "the centre of mass or the inertia is not finite"));
            }
            coordinate.push(b.joint.moves().then(|| {
                n += 1;
                n - 1
            }));
        }
        Ok(KinematicTree {
            bodies,
            coordinate,
            gravity,
        })
    }

    /// The bodies, in tree order.
    pub fn bodies(&self) -> &[Body] {
        &self.bodies
    }

    /// The gravitational acceleration (m/s²) in the world frame.
    pub fn gravity(&self) -> Vector3<f64> {
        self.gravity
    }

    /// The number n of coordinates (moving joints).
    pub fn dof(&self) -> usize {
        self.coordinate.iter().flatten().count()
    }

    /// The coordinate of body `i`'s joint, `None` for a fixed joint.
    pub fn coordinate(&self, i: usize) -> Option<usize> {
        self.coordinate[i]
    }

    /// The pose of body `i`'s frame in its parent's frame at the coordinates `q`:
    /// origin ∘ joint(qᵢ).
    pub fn parent_pose(&self, i: usize, q: &DVector<f64>) -> Pose {
        let b = &self.bodies[i];
        let qi = self.coordinate[i].map_or(0.0, |k| q[k]);
        b.origin.compose(&b.joint.pose(qi))
    }

    /// The value of body `i`'s coordinate in `x` (0 for a fixed joint).
    pub(crate) fn at(&self, i: usize, x: &DVector<f64>) -> f64 {
        self.coordinate[i].map_or(0.0, |k| x[k])
    }

    /// Asserts that each vector has one entry per coordinate (a caller's mistake).
    ///
    /// # Panics
    /// Naming the first vector whose length is wrong.
    pub(crate) fn assert_lengths(&self, vectors: &[(&'static str, &DVector<f64>)]) {
        for (what, x) in vectors {
            if let Err(e) = self.check_len(what, x) {
                panic!("{e}");
            }
        }
    }

    /// Checks that `x` has one entry per coordinate.
    pub fn check_len(&self, what: &'static str, x: &DVector<f64>) -> Result<(), TreeError> {
        if x.len() == self.dof() {
            Ok(())
        } else {
            Err(TreeError::Shape {
                what,
                found: x.len(),
                expected: self.dof(),
            })
        }
    }
}

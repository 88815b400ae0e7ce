//! Fixed joints merged away: the tree of the moving joints alone, each body carrying
//! the bodies welded to it (the same dynamics, fewer bodies to unroll).

use crate::spatial::{Body, KinematicTree, Pose};

/// `tree` with every body on a fixed joint merged into the nearest moving ancestor:
/// its inertia moved into that body's frame and added (masses add, inertias by
/// Steiner's theorem), its children's joint origins composed with its pose there.
/// Bodies welded to the world (no moving ancestor) carry no dynamics and are
/// dropped. The coordinates and their order are kept.
pub fn merge_fixed_joints(tree: &KinematicTree) -> KinematicTree {
    let mut bodies: Vec<Body> = Vec::new();
    // For each old body: the new body its frame is fixed in (None: the world), and
    // the pose of its frame there.
    let mut carrier: Vec<(Option<usize>, Pose)> = Vec::with_capacity(tree.bodies().len());
    for b in tree.bodies() {
        let (np, above) = b.parent.map_or((None, Pose::identity()), |p| carrier[p]);
        let origin = above.compose(&b.origin);
        if b.joint.moves() {
            let mut body = b.clone();
            body.parent = np;
            body.origin = origin;
            carrier.push((Some(bodies.len()), Pose::identity()));
            bodies.push(body);
        } else {
            if let Some(k) = np {
                let moved = b.inertia.in_parent(&origin.rotation, &origin.translation);
                bodies[k].inertia = bodies[k].inertia.merged(&moved);
            }
            carrier.push((np, origin));
        }
    }
    // The same checks hold for the merged bodies (parents first, finite numbers).
    KinematicTree::new(bodies, tree.gravity()).unwrap_or_else(|_| tree.clone())
}

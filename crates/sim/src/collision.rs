//! Optional bone-on-bone contact: each bone's convex hull collides with every bone it is not
//! jointed to (multibody joints switch contact off between the bodies they connect).

use glam::Vec3;
use hand_model::{Mesh, Model};
use rapier3d::prelude::*;

/// Attaches a convex-hull collider per bone to its body.
pub fn add_colliders(
    model: &Model,
    meshes: &[Mesh],
    handles: &[RigidBodyHandle],
    centres: &[Vec3],
    origin: Vec3,
    colliders: &mut ColliderSet,
    bodies: &mut RigidBodySet,
) {
    for (bone, mesh) in model.bones.iter().zip(meshes) {
        let centre = centres[bone.body];
        let local: Vec<Vec3> = mesh
            .positions
            .iter()
            .map(|p| *p - origin - centre)
            .collect();
        let Some(builder) = ColliderBuilder::convex_hull(&local) else {
            continue;
        };
        // Mass comes from the meshes already; the collider adds shape only.
        let collider = builder.density(0.0).friction(0.3).build();
        colliders.insert_with_parent(collider, handles[bone.body], bodies);
    }
}

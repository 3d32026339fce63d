//! Optional bone-on-bone contact: convex hulls that collide with every body they are not
//! jointed to (multibody joints switch contact off between the bodies they connect).
//!
//! A phalanx is the convex hull of its bone mesh. The palm is one hull around its 14 bones and
//! the tendons that ride on it, since the flexor tendons and the soft tissue around them, not
//! the metacarpals, are what a closing fingertip meets.

use glam::Vec3;
use hand_model::{Mesh, Model};
use rapier3d::prelude::*;

/// The point clouds whose convex hulls make up `body`'s collision shape, in rest-pose model
/// coordinates: one per bone, or for a body of several bones (the palm) one around all of them
/// and the muscle control points riding on it.
pub fn collision_shape_points(model: &Model, meshes: &[Mesh], body: usize) -> Vec<Vec<Vec3>> {
    let bones = &model.bodies[body].bones;
    if bones.len() == 1 {
        return vec![meshes[bones[0]].positions.clone()];
    }
    let mut cloud: Vec<Vec3> = bones
        .iter()
        .flat_map(|&b| meshes[b].positions.iter().copied())
        .collect();
    cloud.extend(
        model
            .muscles
            .iter()
            .flat_map(|m| &m.points)
            .filter(|p| p.body == body)
            .map(|p| p.rest),
    );
    vec![cloud]
}

/// Attaches the collision hulls of every moving body (the fixed forearm gets none).
pub fn add_colliders(
    model: &Model,
    meshes: &[Mesh],
    handles: &[RigidBodyHandle],
    centres: &[Vec3],
    origin: Vec3,
    colliders: &mut ColliderSet,
    bodies: &mut RigidBodySet,
) {
    for (body, b) in model.bodies.iter().enumerate() {
        if b.parent.is_none() {
            continue;
        }
        for cloud in collision_shape_points(model, meshes, body) {
            let local: Vec<Vec3> = cloud.iter().map(|p| *p - origin - centres[body]).collect();
            let Some(builder) = ColliderBuilder::convex_hull(&local) else {
                continue;
            };
            // Mass comes from the meshes already; the collider adds shape only.
            let collider = builder.density(0.0).friction(0.3).build();
            colliders.insert_with_parent(collider, handles[body], bodies);
        }
    }
}

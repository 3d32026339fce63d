//! Optional bone-on-bone contact: convex hulls that collide with every body they are not
//! jointed to (multibody joints switch contact off between the bodies they connect) and do not
//! already touch at rest. Bodies whose hulls overlap in the rest pose are neighbours across a
//! joint capsule or a ligament (the radius and the carpus across the wrist's link, the thumb's
//! metacarpal and the palm across the CMC's link, adjacent metacarpals): they never collide,
//! or they would push apart from the first step. Every moving body gets a collision group of
//! its own for this; beyond 32 moving bodies the rest share the last one.
//!
//! A phalanx is the convex hull of its bone mesh. The palm is one hull around its 14 bones and
//! the tendons that ride on it, since the flexor tendons and the soft tissue around them, not
//! the metacarpals, are what a closing fingertip meets.

use std::collections::HashMap;

use glam::{IVec3, Vec3};
use hand_model::mesh::bounds;
use hand_model::{BodyId, Mesh, Model};
use rapier3d::prelude::*;

/// The most points a convex hull is built from. A denser cloud (a scanned mesh of millions
/// of triangles) is thinned first by [`thin_for_hull`], so building the hulls takes
/// milliseconds whatever the mesh; the thesis's meshes have 370 vertices a bone.
pub const MAX_HULL_POINTS: usize = 4096;

/// Grid cells per axis when thinning a cloud: 16^3 = 4096 cells at most, one point each.
const HULL_GRID: i32 = 16;

/// A cloud of at most [`MAX_HULL_POINTS`] points whose convex hull is close to that of
/// `cloud`: the cloud's box is cut into a 16^3 grid, and each occupied cell keeps its point
/// farthest from the cloud's centre, so the hull loses at most one cell's size (1/16 of the
/// box) where it is thinned. Clouds within the limit are returned as they are.
pub fn thin_for_hull(cloud: &[Vec3]) -> Vec<Vec3> {
    if cloud.len() <= MAX_HULL_POINTS {
        return cloud.to_vec();
    }
    let (min, max) = bounds(cloud.iter().copied());
    let centre = (min + max) * 0.5;
    let cell = ((max - min) / HULL_GRID as f32).max(Vec3::splat(1e-6));
    let mut kept: HashMap<IVec3, (f32, usize)> = HashMap::new();
    for (i, p) in cloud.iter().enumerate() {
        let key = ((*p - min) / cell)
            .floor()
            .as_ivec3()
            .clamp(IVec3::ZERO, IVec3::splat(HULL_GRID - 1));
        let d = p.distance_squared(centre);
        let entry = kept.entry(key).or_insert((d, i));
        // Ties go to the earlier point, so the result does not depend on hashing order.
        if d > entry.0 {
            *entry = (d, i);
        }
    }
    let mut indices: Vec<usize> = kept.into_values().map(|(_, i)| i).collect();
    indices.sort_unstable();
    indices.into_iter().map(|i| cloud[i]).collect()
}

/// The point clouds whose convex hulls make up `body`'s collision shape, in rest-pose model
/// coordinates: one per bone, or for a body of several bones (the palm) one around all of them
/// and the muscle control points riding on it (before [`thin_for_hull`]).
pub fn collision_shape_points(model: &Model, meshes: &[Mesh], body: BodyId) -> Vec<Vec<Vec3>> {
    let bones = &model.bodies[body].bones;
    if bones.len() == 1 {
        return vec![meshes[bones[0].index()].positions.clone()];
    }
    let mut cloud: Vec<Vec3> = bones
        .iter()
        .flat_map(|&b| meshes[b.index()].positions.iter().copied())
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

/// Attaches the collision hulls of every moving body (the fixed root, the forearm, gets none).
pub fn add_colliders(
    model: &Model,
    meshes: &[Mesh],
    handles: &[RigidBodyHandle],
    centres: &[Vec3],
    origin: Vec3,
    colliders: &mut ColliderSet,
    bodies: &mut RigidBodySet,
) {
    let hulls = body_hulls(model, meshes, centres, origin);
    let groups = rest_contact_groups(&hulls);
    for (hull, groups) in hulls.into_iter().zip(groups) {
        for shape in hull.shapes {
            // Mass comes from the meshes already; the collider adds shape only.
            let collider = ColliderBuilder::new(shape)
                .density(0.0)
                .friction(0.3)
                .collision_groups(groups)
                .build();
            colliders.insert_with_parent(collider, handles[hull.body.index()], bodies);
        }
    }
}

/// A moving body's convex hulls in its own frame, and where that frame sits at rest.
struct BodyHulls {
    body: BodyId,
    shapes: Vec<SharedShape>,
    rest: Pose,
}

/// Each moving body's hulls, about its rest centre of mass (`centres`, simulation
/// coordinates, which are model coordinates less `origin`).
fn body_hulls(model: &Model, meshes: &[Mesh], centres: &[Vec3], origin: Vec3) -> Vec<BodyHulls> {
    model
        .body_ids()
        .filter(|&b| model.bodies[b].parent.is_some())
        .map(|body| {
            let offset = origin + centres[body.index()];
            let shapes = collision_shape_points(model, meshes, body)
                .iter()
                .filter_map(|cloud| {
                    let local: Vec<Vec3> =
                        thin_for_hull(cloud).iter().map(|p| *p - offset).collect();
                    SharedShape::convex_hull(&local)
                })
                .collect();
            BodyHulls {
                body,
                shapes,
                rest: Pose::from_translation(offset),
            }
        })
        .collect()
}

/// One collision group per body of `hulls` (the 32nd and later share the last), each
/// filtering out the bodies whose hulls already touch its own at rest.
fn rest_contact_groups(hulls: &[BodyHulls]) -> Vec<InteractionGroups> {
    let bit = |i: usize| 1u32 << i.min(31);
    let touching = |a: &BodyHulls, b: &BodyHulls| {
        a.shapes.iter().any(|sa| {
            b.shapes.iter().any(|sb| {
                rapier3d::parry::query::distance(&a.rest, sa.as_ref(), &b.rest, sb.as_ref())
                    .is_ok_and(|d| d.distance <= 0.0)
            })
        })
    };
    let mut masks = vec![0u32; hulls.len()];
    for i in 0..hulls.len() {
        for j in i + 1..hulls.len() {
            if touching(&hulls[i], &hulls[j]) {
                masks[i] |= bit(j);
                masks[j] |= bit(i);
            }
        }
    }
    masks
        .iter()
        .enumerate()
        .map(|(i, &touch)| {
            InteractionGroups::new(
                Group::from_bits_truncate(bit(i)),
                Group::from_bits_truncate(!touch),
                InteractionTestMode::And,
            )
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The bodies whose hulls touch at rest, as name pairs.
    fn touching(model: &Model) -> Vec<(String, String)> {
        let meshes = hand_model::load_meshes(model).unwrap();
        let centres = vec![Vec3::ZERO; model.bodies.len()];
        let hulls = body_hulls(model, &meshes, &centres, Vec3::ZERO);
        let groups = rest_contact_groups(&hulls);
        let mut pairs = Vec::new();
        for (i, a) in hulls.iter().enumerate() {
            for (j, b) in hulls.iter().enumerate().skip(i + 1) {
                if !groups[i].test(groups[j]) {
                    let name = |h: &BodyHulls| model.bodies[h.body].name.clone();
                    pairs.push((name(a), name(b)));
                }
            }
        }
        pairs
    }

    #[test]
    fn bodies_touching_at_rest_never_collide_and_in_the_thesis_hand_only_jointed_ones_touch() {
        // The joint already switches those pairs' contacts off: nothing changes there.
        let thesis = hand_model::thesis_model().unwrap();
        for (a, b) in touching(&thesis) {
            let parent = |x: &str| thesis.bodies[thesis.body(x).unwrap()].parent;
            let jointed = parent(&b) == thesis.body(&a) || parent(&a) == thesis.body(&b);
            assert!(jointed, "{a} and {b} touch at rest");
        }
        let pairs = touching(&hand_model::hand25_model().unwrap());
        for (a, b) in [("radius", "palm"), ("palm", "thumb.metacarpal")] {
            assert!(
                pairs.contains(&(a.to_string(), b.to_string())),
                "{a} and {b} touch at rest: {pairs:?}"
            );
        }
    }
}

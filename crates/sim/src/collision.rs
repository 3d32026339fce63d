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
//!
//! A body may also carry a hull of its soft tissue, as the caller gives it: a fingertip's
//! pulp (the skin's vertices that follow its distal phalanx), which collides with the other
//! pulps only. Two pads pressed together then stop where their skins meet, as real pulps do,
//! not 6 mm deeper where their bones would (measured on the library's pinches), while a
//! fingertip closing on the palm still meets the palm's hull with its bone, as before; pulps
//! that touch at rest never collide, as bones that do.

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

/// What the collision hulls are built from: the model, its bone meshes (bone order) and the
/// soft tissue whose hulls some bodies also carry ([`crate::SimOptions::soft_tissue`]).
#[derive(Clone, Copy)]
pub struct HullSources<'a> {
    /// The model whose moving bodies get hulls.
    pub model: &'a Model,
    /// Its bone meshes.
    pub meshes: &'a [Mesh],
    /// Rest-pose points of a body's soft tissue, per body.
    pub soft_tissue: &'a [(BodyId, Vec<Vec3>)],
}

/// The point cloud whose convex hull is `body`'s bone collision shape, in rest-pose model
/// coordinates (before [`thin_for_hull`]): its bone, or for a body of several bones (the palm)
/// all of them and the muscle control points riding on it.
pub fn collision_shape_points(model: &Model, meshes: &[Mesh], body: BodyId) -> Vec<Vec3> {
    let bones = &model.bodies[body].bones;
    let mut cloud: Vec<Vec3> = bones
        .iter()
        .flat_map(|&b| meshes[b.index()].positions.iter().copied())
        .collect();
    if bones.len() > 1 {
        cloud.extend(
            model
                .muscles
                .iter()
                .flat_map(|m| &m.points)
                .filter(|p| p.body == body)
                .map(|p| p.rest),
        );
    }
    cloud
}

/// The `user_data` of a soft-tissue collider, which tells its contacts from the bones'.
pub const SOFT_TISSUE_TAG: u128 = 1;

/// The first collision-group bit of the soft-tissue hulls; bone hulls use the bits below it
/// (the 24th moving body and later share the last of those).
const SOFT_TISSUE_FIRST_BIT: usize = 24;

/// Attaches the collision hulls of every moving body (the fixed root, the forearm, gets none),
/// and the soft-tissue hulls of the bodies that have them.
pub fn add_colliders(
    sources: HullSources,
    handles: &[RigidBodyHandle],
    centres: &[Vec3],
    origin: Vec3,
    colliders: &mut ColliderSet,
    bodies: &mut RigidBodySet,
) {
    let bones = bone_hulls(sources, centres, origin);
    let pads = soft_tissue_hulls(sources, centres, origin);
    let groups = collision_groups(sources.model, &bones, &pads);
    let tags =
        std::iter::repeat_n(0, bones.len()).chain(std::iter::repeat_n(SOFT_TISSUE_TAG, pads.len()));
    for ((hull, groups), tag) in bones.into_iter().chain(pads).zip(groups).zip(tags) {
        if let Some(shape) = hull.shape {
            // Mass comes from the meshes already; the collider adds shape only.
            let collider = ColliderBuilder::new(shape)
                .density(0.0)
                .friction(0.3)
                .collision_groups(groups)
                .user_data(tag)
                .build();
            colliders.insert_with_parent(collider, handles[hull.body.index()], bodies);
        }
    }
}

/// The collision groups of the bone hulls and then the soft-tissue hulls: bones meet bones and
/// soft tissue meets soft tissue, never each other, and no pair that touches at rest. Bones
/// that one joint connects never meet either: the joint is their contact. (Rapier switches
/// contacts off between the two bodies of a multibody joint, but a two-hinge joint runs
/// through a light link, so without this a proximal phalanx met the palm at its MCP.)
fn collision_groups(
    model: &Model,
    bones: &[BodyHull],
    pads: &[BodyHull],
) -> Vec<InteractionGroups> {
    let bone_bits: Vec<u32> = (0..bones.len())
        .map(|i| 1 << i.min(SOFT_TISSUE_FIRST_BIT - 1))
        .collect();
    let pad_bits: Vec<u32> = (0..pads.len())
        .map(|i| 1 << (SOFT_TISSUE_FIRST_BIT + i).min(31))
        .collect();
    let mut groups = rest_contact_groups(bones, &bone_bits, |a, b| {
        model.bodies[a].parent == Some(b) || model.bodies[b].parent == Some(a)
    });
    groups.extend(rest_contact_groups(pads, &pad_bits, |_, _| false));
    groups
}

/// A moving body's convex hull in its own frame, and where that frame sits at rest.
struct BodyHull {
    body: BodyId,
    shape: Option<SharedShape>,
    rest: Pose,
}

impl BodyHull {
    /// The hull of `cloud` (rest-pose model coordinates) for `body`, about its rest centre of
    /// mass (`centres`, simulation coordinates, which are model coordinates less `origin`).
    fn new(body: BodyId, cloud: &[Vec3], centres: &[Vec3], origin: Vec3) -> Self {
        let offset = origin + centres[body.index()];
        let local: Vec<Vec3> = thin_for_hull(cloud).iter().map(|p| *p - offset).collect();
        Self {
            body,
            shape: SharedShape::convex_hull(&local),
            rest: Pose::from_translation(offset),
        }
    }
}

/// Each moving body's bone hull.
fn bone_hulls(sources: HullSources, centres: &[Vec3], origin: Vec3) -> Vec<BodyHull> {
    let HullSources { model, meshes, .. } = sources;
    model
        .body_ids()
        .filter(|&b| model.bodies[b].parent.is_some())
        .map(|body| {
            let cloud = collision_shape_points(model, meshes, body);
            BodyHull::new(body, &cloud, centres, origin)
        })
        .collect()
}

/// The soft tissue's hulls: a fingertip's pulp, which meets the other pulps (a pinch, an
/// opposition) and nothing else, so that only pads touching pads change from the bones'
/// contacts.
fn soft_tissue_hulls(sources: HullSources, centres: &[Vec3], origin: Vec3) -> Vec<BodyHull> {
    sources
        .soft_tissue
        .iter()
        .filter(|(body, points)| sources.model.bodies[*body].parent.is_some() && !points.is_empty())
        .map(|(body, points)| BodyHull::new(*body, points, centres, origin))
        .collect()
}

/// For hulls with group bits `bits`: each a member of its own, filtering in the others of
/// `bits` but those whose hulls already touch its own at rest and those `jointed` to it.
fn rest_contact_groups(
    hulls: &[BodyHull],
    bits: &[u32],
    jointed: impl Fn(BodyId, BodyId) -> bool,
) -> Vec<InteractionGroups> {
    let touching = |a: &BodyHull, b: &BodyHull| match (&a.shape, &b.shape) {
        (Some(sa), Some(sb)) => {
            rapier3d::parry::query::distance(&a.rest, sa.as_ref(), &b.rest, sb.as_ref())
                .is_ok_and(|d| d.distance <= 0.0)
        }
        _ => false,
    };
    let all = bits.iter().fold(0, |acc, b| acc | b);
    let mut masks = vec![0u32; hulls.len()];
    for i in 0..hulls.len() {
        for j in i + 1..hulls.len() {
            if jointed(hulls[i].body, hulls[j].body) || touching(&hulls[i], &hulls[j]) {
                masks[i] |= bits[j];
                masks[j] |= bits[i];
            }
        }
    }
    masks
        .iter()
        .zip(bits)
        .map(|(&touch, &own)| {
            InteractionGroups::new(
                Group::from_bits_truncate(own),
                Group::from_bits_truncate(all & !touch),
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
        let sources = HullSources {
            model,
            meshes: &meshes,
            soft_tissue: &[],
        };
        let hulls = bone_hulls(sources, &centres, Vec3::ZERO);
        let bits: Vec<u32> = (0..hulls.len()).map(|i| 1 << i).collect();
        let groups = rest_contact_groups(&hulls, &bits, |_, _| false);
        let mut pairs = Vec::new();
        for (i, a) in hulls.iter().enumerate() {
            for (j, b) in hulls.iter().enumerate().skip(i + 1) {
                if !groups[i].test(groups[j]) {
                    let name = |h: &BodyHull| model.bodies[h.body].name.clone();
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

    #[test]
    fn pulps_meet_pulps_and_never_bones() {
        let model = hand_model::hand25_model().unwrap();
        let meshes = hand_model::load_meshes(&model).unwrap();
        let skin = hand_model::load_skin(&model, &meshes).unwrap().unwrap();
        let soft_tissue = skin.pulps(&model);
        let sources = HullSources {
            model: &model,
            meshes: &meshes,
            soft_tissue: &soft_tissue,
        };
        let centres = vec![Vec3::ZERO; model.bodies.len()];
        let bones = bone_hulls(sources, &centres, Vec3::ZERO);
        let pads = soft_tissue_hulls(sources, &centres, Vec3::ZERO);
        assert_eq!(pads.len(), 5, "a pulp for each fingertip");
        let groups = collision_groups(sources.model, &bones, &pads);
        let (bone_groups, pad_groups) = groups.split_at(bones.len());
        let name = |h: &BodyHull| model.bodies[h.body].name.clone();
        for (pad, group) in pads.iter().zip(pad_groups) {
            for other in bone_groups {
                assert!(!group.test(*other), "{}'s pulp meets a bone", name(pad));
            }
        }
        let thumb = pads.iter().position(|p| name(p) == "thumb.distal").unwrap();
        for (i, pad) in pads.iter().enumerate().filter(|&(i, _)| i != thumb) {
            assert!(
                pad_groups[thumb].test(pad_groups[i]),
                "the thumb's pulp meets {}'s",
                name(pad)
            );
        }
        // The distal bones still meet each other.
        let distal = |n: &str| bones.iter().position(|b| name(b) == n).unwrap();
        assert!(bone_groups[distal("thumb.distal")].test(bone_groups[distal("index.distal")]));
    }
}

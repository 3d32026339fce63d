//! The skin: one closed surface at rest, bound to the rigid bodies it covers and deformed by
//! dual-quaternion skinning (Kavan, Collins, Zara and O'Sullivan, "Geometric skinning with
//! approximate dual quaternion blending", ACM TOG 2008).
//!
//! Each vertex follows the body whose bones lie nearest to it (and the next nearest too where
//! the two are within [`CLEFT_BLEND_MM`] of equally near); near a joint it blends with the
//! body across it (the parent, or the children weighed by nearness), by a smoothstep along the child's long axis over a band
//! [`BLEND_FRACTION`] of the shorter neighbouring segment on either side of the pivot. Dual
//! quaternions blend the two motions as one screw, so a bent knuckle keeps its girth where
//! linear blending would pinch it (the candy-wrapper collapse). The renderer does the same in
//! its vertex shader; [`Skin::deform`] is the reference the geometry tests hold it to.

use std::collections::HashMap;

use glam::{IVec3, Quat, Vec3};

use crate::model::Model;
use crate::pose::RigidTransform;
use crate::{BodyId, Mesh};

/// Bodies a vertex may follow.
pub const MAX_INFLUENCES: usize = 4;

/// Half the width of a joint's blend band, as a fraction of the shorter of the two segments
/// it joins (pivot to pivot): 0.45 gives the wrist about 43 mm, an MCP about 20 mm and a PIP
/// about 12 mm. Narrower bands fold the palmar skin of a fully flexed joint (the band's twist
/// rate times the skin's distance from the axis passes 1: at 0.35, 13 triangles turned over
/// with the wrist extended 70 degrees, against 1 at 0.45); much wider ones let a segment's
/// skin slide over its bone.
pub const BLEND_FRACTION: f32 = 0.45;

/// Where two bodies' bones lie within this much of equally near (mm), a vertex follows both,
/// evenly where they are equally near: the webs and clefts between digits, which would fold
/// over where two fingers of a fist bend by different angles if each vertex followed one.
pub const CLEFT_BLEND_MM: f32 = 8.0;

/// Passes of weight smoothing over the skin's edges after binding (each moves a vertex's
/// weights half way to the mean of its neighbours'): they take the steps out of the weights
/// where a vertex's nearest bone changes from one edge to the next (the webs, the palmar
/// creases), which fold triangles when the two sides move apart. Without them a fist folded 1
/// triangle and the pose library's count-and-point poses 1-2 each; with 4, none; each joint
/// alone at either end of its range folded 262 in all, 118 with 4 passes.
pub const WEIGHT_SMOOTHING_PASSES: usize = 4;

/// The weight by which a skin vertex must follow a fingertip's body to count as its pulp
/// ([`Skin::pulps`]): half or more, the skin over the distal phalanx up to its joint's crease.
/// Only the vertices that follow it almost rigidly (0.9) left the pad's proximal part, by the
/// crease, out of the hull, and in `asl7` that part went 3.5 mm into the thumb's pad.
pub const PULP_WEIGHT: f32 = 0.5;

/// The bodies a skin vertex follows and how much: weights sum to 1, unused slots weigh 0.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Influence {
    /// Body indices.
    pub bodies: [u32; MAX_INFLUENCES],
    /// Weights, in the order of `bodies`.
    pub weights: [f32; MAX_INFLUENCES],
}

impl Influence {
    /// Whether the vertex follows `body` by `min_weight` or more.
    pub fn follows(&self, body: BodyId, min_weight: f32) -> bool {
        self.bodies
            .iter()
            .zip(self.weights)
            .any(|(&b, w)| b as usize == body.index() && w >= min_weight)
    }
}

/// A skin mesh at rest with each vertex's influences.
#[derive(Clone, Debug)]
pub struct Skin {
    /// The surface at rest (closed, outward-wound).
    pub mesh: Mesh,
    /// One per vertex of `mesh`.
    pub influences: Vec<Influence>,
}

/// A unit dual quaternion: a rigid motion as `real + eps dual`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DualQuat {
    /// The rotation.
    pub real: Quat,
    /// Half the translation times the rotation.
    pub dual: Quat,
}

impl DualQuat {
    /// The dual quaternion of a rigid motion.
    pub fn from_rigid(t: &RigidTransform) -> Self {
        let translation = Quat::from_xyzw(t.translation.x, t.translation.y, t.translation.z, 0.0);
        Self {
            real: t.rotation,
            dual: translation * t.rotation * 0.5,
        }
    }

    /// The rigid motion of the normalised weighted sum of `motions` (each weight's sign
    /// flipped where a rotation lies in the other hemisphere from the first, so that blends
    /// take the short way round).
    pub fn blend(motions: impl IntoIterator<Item = (Self, f32)>) -> RigidTransform {
        let mut real = Quat::from_xyzw(0.0, 0.0, 0.0, 0.0);
        let mut dual = real;
        let mut pivot: Option<Quat> = None;
        for (q, w) in motions {
            let reference = *pivot.get_or_insert(q.real);
            let w = if reference.dot(q.real) < 0.0 { -w } else { w };
            real += q.real * w;
            dual += q.dual * w;
        }
        let norm = real.length();
        if norm < 1e-9 {
            return RigidTransform::IDENTITY;
        }
        let (real, dual) = (real * (1.0 / norm), dual * (1.0 / norm));
        // With a unit real part, dual = t real / 2 + (a part along real, which the
        // normalisation of a true dual quaternion removes): t = 2 dual conj(real).
        let t = (dual * real.conjugate()) * 2.0;
        RigidTransform {
            rotation: real,
            translation: Vec3::new(t.x, t.y, t.z),
        }
    }
}

impl Skin {
    /// Binds `mesh` to the bodies of `model` whose bones are `bones` (bone order, at rest).
    pub fn bind(model: &Model, bones: &[Mesh], mesh: Mesh) -> Self {
        let joints = joint_bands(model);
        let nearest = NearestBody::new(model, bones);
        let n_bodies = model.bodies.len();
        // Dense weights per vertex over the bodies: each of the two nearest bodies blended
        // across the joint nearest the vertex among its own and its children's, the two
        // mixed by how much nearer the first is, then smoothed over the surface.
        let mut weights: Vec<f32> = vec![0.0; mesh.positions.len() * n_bodies];
        for (v, &p) in mesh.positions.iter().enumerate() {
            let row = &mut weights[v * n_bodies..(v + 1) * n_bodies];
            let ((d1, first), second) = nearest.two_nearest(p);
            let share = match second {
                Some((d2, _)) => 0.5 + 0.5 * smoothstep((d2 - d1) / CLEFT_BLEND_MM * 2.0 - 1.0),
                None => 1.0,
            };
            for (body, amount) in [(first, share)]
                .into_iter()
                .chain(second.map(|(_, b)| (b, 1.0 - share)))
            {
                add_body_weights(&joints, body, p, amount, row);
            }
        }
        let neighbours = mesh.vertex_neighbours();
        for _ in 0..WEIGHT_SMOOTHING_PASSES {
            let previous = weights.clone();
            for (v, around) in neighbours.iter().enumerate() {
                if around.is_empty() {
                    continue;
                }
                let share = 0.5 / around.len() as f32;
                let row = &mut weights[v * n_bodies..(v + 1) * n_bodies];
                for (b, w) in row.iter_mut().enumerate() {
                    *w = 0.5 * previous[v * n_bodies + b]
                        + share
                            * around
                                .iter()
                                .map(|&u| previous[u as usize * n_bodies + b])
                                .sum::<f32>();
                }
            }
        }
        let influences = weights
            .chunks_exact(n_bodies)
            .map(strongest_influences)
            .collect();
        Self { mesh, influences }
    }

    /// The skin with bodies moved by `bodies` (each body's motion from rest): positions and
    /// normals by dual-quaternion blending, the triangles unchanged.
    pub fn deform(&self, bodies: &[RigidTransform]) -> Mesh {
        let mut out = self.mesh.clone();
        self.deform_into(bodies, &mut out.positions, &mut out.normals);
        out
    }

    /// Writes the positions and normals of [`Skin::deform`] into `positions` and `normals`
    /// (one per vertex), for a caller that deforms the skin every frame.
    pub fn deform_into(
        &self,
        bodies: &[RigidTransform],
        positions: &mut [Vec3],
        normals: &mut [Vec3],
    ) {
        let motions: Vec<DualQuat> = bodies.iter().map(DualQuat::from_rigid).collect();
        for (v, ((p, n), inf)) in positions
            .iter_mut()
            .zip(normals.iter_mut())
            .zip(&self.influences)
            .enumerate()
        {
            let t = self.blended(&motions, inf);
            *p = t.apply(self.mesh.positions[v]);
            *n = t.rotation * self.mesh.normals[v];
        }
    }

    /// Each fingertip's soft tissue: for every body that carries a `tip`, the rest positions
    /// of the skin's vertices that follow it by [`PULP_WEIGHT`] or more, the pulp and the
    /// tissue round the distal phalanx.
    pub fn pulps(&self, model: &Model) -> Vec<(BodyId, Vec<Vec3>)> {
        model
            .body_ids()
            .filter(|&b| model.bodies[b].tip.is_some())
            .map(|b| (b, self.vertices_following(b, PULP_WEIGHT)))
            .collect()
    }

    /// The rest positions of the vertices that follow `body` by at least `min_weight`.
    pub fn vertices_following(&self, body: BodyId, min_weight: f32) -> Vec<Vec3> {
        self.mesh
            .positions
            .iter()
            .zip(&self.influences)
            .filter(|(_, inf)| inf.follows(body, min_weight))
            .map(|(p, _)| *p)
            .collect()
    }

    /// The blended motion of one vertex's influences.
    pub fn blended(&self, motions: &[DualQuat], influence: &Influence) -> RigidTransform {
        DualQuat::blend(
            influence
                .bodies
                .iter()
                .zip(influence.weights)
                .filter(|(_, w)| *w > 0.0)
                .map(|(b, w)| (motions[*b as usize], w)),
        )
    }
}

/// The [`MAX_INFLUENCES`] heaviest of one vertex's weights over every body, renormalised
/// (ties to the lower body index).
fn strongest_influences(row: &[f32]) -> Influence {
    let mut order: Vec<usize> = (0..row.len()).collect();
    order.sort_by(|&a, &b| row[b].total_cmp(&row[a]).then(a.cmp(&b)));
    let mut influence = Influence {
        bodies: [0; MAX_INFLUENCES],
        weights: [0.0; MAX_INFLUENCES],
    };
    for (slot, &body) in order.iter().take(MAX_INFLUENCES).enumerate() {
        influence.bodies[slot] = body as u32;
        influence.weights[slot] = row[body];
    }
    let total: f32 = influence.weights.iter().sum();
    if total > 0.0 {
        for w in &mut influence.weights {
            *w /= total;
        }
    } else {
        influence.weights[0] = 1.0;
    }
    influence
}

/// Adds `amount` of a vertex at `p` on `body` to `row`, shared across the body's joints: its
/// own (towards its parent) by the smoothstep along its axis, and its children's by theirs,
/// each child's weighed by the inverse square of its pivot's distance, so that no weight
/// jumps where a different joint becomes the nearest.
fn add_body_weights(joints: &[JointBand], body: usize, p: Vec3, amount: f32, row: &mut [f32]) {
    // How much stays off the parent.
    let own = joints.iter().find(|j| j.child == body);
    let kept = own.map_or(1.0, |j| j.share(p));
    if let Some(j) = own {
        row[j.parent] += amount * (1.0 - kept);
    }
    pass_to_children(joints, body, p, amount * kept, row);
}

/// Adds `amount` of a vertex at `p` to `body` and across its children's joints, each child's
/// part by the smoothstep along its axis and the inverse square of its pivot's distance, and
/// on down through the child's own children: a vertex that lies past a child's joint and its
/// grandchild's (the distal ulna, whose child the radius carries the hand) follows both.
fn pass_to_children(joints: &[JointBand], body: usize, p: Vec3, amount: f32, row: &mut [f32]) {
    let children: Vec<(&JointBand, f32)> = joints
        .iter()
        .filter(|j| j.parent == body)
        .map(|j| (j, 1.0 / j.centre.distance_squared(p).max(1e-6)))
        .collect();
    let total: f32 = children.iter().map(|(_, w)| w).sum();
    let mut passed = 0.0;
    for (j, w) in &children {
        let to_child = j.share(p) * (w / total);
        if to_child > 0.0 {
            pass_to_children(joints, j.child, p, amount * to_child, row);
        }
        passed += to_child;
    }
    row[body] += amount * (1.0 - passed);
}

/// `3x^2 - 2x^3` of `s` mapped from [-1, 1] to [0, 1].
fn smoothstep(s: f32) -> f32 {
    let x = ((s + 1.0) * 0.5).clamp(0.0, 1.0);
    x * x * (3.0 - 2.0 * x)
}

/// Where a joint's skin blends between its parent and child bodies.
#[derive(Clone, Copy, Debug)]
struct JointBand {
    parent: usize,
    child: usize,
    /// The pivot (the child's first joint).
    centre: Vec3,
    /// The child's long axis, pointing away from the parent.
    long: Vec3,
    /// Half the band's width (mm).
    half_width: f32,
}

impl JointBand {
    /// How much of a vertex at `p` goes to the child: 0 before the band, 1 past it.
    fn share(&self, p: Vec3) -> f32 {
        smoothstep((p - self.centre).dot(self.long) / self.half_width)
    }
}

/// One band per body with a parent.
fn joint_bands(model: &Model) -> Vec<JointBand> {
    let pivot = |b: BodyId| model.bodies[b].joints.first().map(|j| j.position);
    // Where a body's segment ends: the mean of its children's pivots, leaving out children
    // hinged near its base (less than half as far from its pivot as the farthest child: the
    // 25-degree hand's thumb, ring and little metacarpals hinge on the palm at the carpus,
    // not where the palm ends at the knuckles).
    let far_end = |b: BodyId| {
        let ends: Vec<Vec3> = model
            .body_ids()
            .filter(|&c| model.bodies[c].parent == Some(b))
            .filter_map(pivot)
            .collect();
        let base = pivot(b)?;
        let reach = ends.iter().map(|e| e.distance(base)).fold(0.0, f32::max);
        let ends: Vec<Vec3> = ends
            .into_iter()
            .filter(|e| e.distance(base) >= 0.5 * reach)
            .collect();
        (!ends.is_empty()).then(|| ends.iter().sum::<Vec3>() / ends.len() as f32)
    };
    model
        .body_ids()
        .filter_map(|child| {
            let parent = model.bodies[child].parent?;
            let centre = pivot(child)?;
            // The parent's segment: from its own pivot, or for the fixed root its bones'
            // pivot (the elbow, Table B.1).
            let parent_start = pivot(parent).or_else(|| {
                model.bodies[parent]
                    .bones
                    .first()
                    .map(|&b| model.bones[b].pivot)
            })?;
            let parent_length = parent_start.distance(centre);
            let (long, child_length) = match far_end(child) {
                Some(end) => ((end - centre).normalize_or_zero(), end.distance(centre)),
                // A last segment carries on its parent's direction, about as long.
                None => ((centre - parent_start).normalize_or_zero(), parent_length),
            };
            let half_width = BLEND_FRACTION * parent_length.min(child_length);
            (long != Vec3::ZERO && half_width > 0.0).then_some(JointBand {
                parent: parent.index(),
                child: child.index(),
                centre,
                long,
                half_width,
            })
        })
        .collect()
}

/// The body of the nearest bone vertex, found through a hash grid of the vertices.
struct NearestBody {
    cell: f32,
    cells: HashMap<IVec3, Vec<(Vec3, usize)>>,
}

impl NearestBody {
    /// Cell size (mm): about the skin's thickness, so most searches end one ring out.
    const CELL_MM: f32 = 8.0;
    /// Rings searched at most (a vertex further than this from every bone follows the root).
    const MAX_RINGS: i32 = 12;

    fn new(model: &Model, bones: &[Mesh]) -> Self {
        let mut cells: HashMap<IVec3, Vec<(Vec3, usize)>> = HashMap::new();
        for (bone, mesh) in model.bones.iter().zip(bones) {
            for &p in &mesh.positions {
                cells
                    .entry(Self::key(p, Self::CELL_MM))
                    .or_default()
                    .push((p, bone.body.index()));
            }
        }
        Self {
            cell: Self::CELL_MM,
            cells,
        }
    }

    fn key(p: Vec3, cell: f32) -> IVec3 {
        (p / cell).floor().as_ivec3()
    }

    /// The nearest body's distance and index, and the next nearest other body's within
    /// [`CLEFT_BLEND_MM`] more, if any.
    fn two_nearest(&self, p: Vec3) -> ((f32, usize), Option<(f32, usize)>) {
        let centre = Self::key(p, self.cell);
        // Per body, its nearest bone vertex's squared distance.
        let mut nearest: Vec<(f32, usize)> = Vec::new();
        for ring in 0..=Self::MAX_RINGS {
            for z in -ring..=ring {
                for y in -ring..=ring {
                    for x in -ring..=ring {
                        if x.abs().max(y.abs()).max(z.abs()) != ring {
                            continue;
                        }
                        let Some(points) = self.cells.get(&(centre + IVec3::new(x, y, z))) else {
                            continue;
                        };
                        for &(q, body) in points {
                            let d = q.distance_squared(p);
                            match nearest.iter_mut().find(|(_, b)| *b == body) {
                                Some(entry) => entry.0 = entry.0.min(d),
                                None => nearest.push((d, body)),
                            }
                        }
                    }
                }
            }
            // Everything within `ring` cells is searched: a nearer point would be in them.
            let best = nearest.iter().map(|e| e.0).fold(f32::INFINITY, f32::min);
            if best.sqrt() + CLEFT_BLEND_MM <= ring as f32 * self.cell {
                break;
            }
        }
        // Ties go to the lower body index, so the result does not depend on the hash map's
        // order.
        nearest.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
        let mut found = nearest.into_iter().map(|(d, b)| (d.sqrt(), b));
        let first = found.next().unwrap_or((0.0, 0));
        let second = found.next().filter(|(d, _)| *d - first.0 < CLEFT_BLEND_MM);
        (first, second)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn weight_passes_on_past_a_grandchilds_joint() {
        // A chain along x: body 0 to body 1 at x = 0, body 1 to body 2 at x = 10.
        let band = |parent, child, x: f32| JointBand {
            parent,
            child,
            centre: Vec3::new(x, 0.0, 0.0),
            long: Vec3::X,
            half_width: 2.0,
        };
        let joints = [band(0, 1, 0.0), band(1, 2, 10.0)];
        // A vertex on body 0 past both joints belongs to body 2, as one on body 1 would.
        let mut row = [0.0; 3];
        add_body_weights(&joints, 0, Vec3::new(20.0, 0.0, 0.0), 1.0, &mut row);
        assert_eq!(row, [0.0, 0.0, 1.0]);
        // Within the second band it is shared between bodies 1 and 2, and sums to one.
        let mut row = [0.0; 3];
        add_body_weights(&joints, 0, Vec3::new(10.0, 0.0, 0.0), 1.0, &mut row);
        assert!(
            (row[1] - 0.5).abs() < 1e-6 && (row[2] - 0.5).abs() < 1e-6,
            "{row:?}"
        );
        // Short of the first joint's band it stays on body 0.
        let mut row = [0.0; 3];
        add_body_weights(&joints, 0, Vec3::new(-5.0, 0.0, 0.0), 1.0, &mut row);
        assert_eq!(row, [1.0, 0.0, 0.0]);
    }

    #[test]
    fn a_single_motion_comes_back_unchanged() {
        let t = RigidTransform::about_axis(Vec3::new(10.0, -4.0, 2.0), Vec3::Z, 0.9);
        let back = DualQuat::blend([(DualQuat::from_rigid(&t), 1.0)]);
        let p = Vec3::new(3.0, 7.0, -1.0);
        assert!((back.apply(p) - t.apply(p)).length() < 1e-4);
    }

    #[test]
    fn an_even_blend_of_two_turns_about_one_pivot_is_the_half_turn() {
        // Dual quaternions interpolate the screw: half of a 90 degree turn about a pivot is
        // 45 degrees about the same pivot, so a point keeps its distance from the pivot.
        let pivot = Vec3::new(50.0, 20.0, 0.0);
        let a = RigidTransform::IDENTITY;
        let b = RigidTransform::about_axis(pivot, Vec3::Z, std::f32::consts::FRAC_PI_2);
        let half = DualQuat::blend([
            (DualQuat::from_rigid(&a), 0.5),
            (DualQuat::from_rigid(&b), 0.5),
        ]);
        let expected = RigidTransform::about_axis(pivot, Vec3::Z, std::f32::consts::FRAC_PI_4);
        let p = pivot + Vec3::new(0.0, 12.0, 3.0);
        assert!((half.apply(p) - expected.apply(p)).length() < 1e-3);
        assert!((half.apply(p).distance(pivot) - p.distance(pivot)).abs() < 1e-3);
    }

    #[test]
    fn blends_take_the_short_way_round() {
        let t = RigidTransform::about_axis(Vec3::ZERO, Vec3::X, 0.4);
        let mut flipped = DualQuat::from_rigid(&t);
        flipped.real = -flipped.real;
        flipped.dual = -flipped.dual;
        let blended = DualQuat::blend([(DualQuat::from_rigid(&t), 0.5), (flipped, 0.5)]);
        let p = Vec3::new(1.0, 2.0, 3.0);
        assert!((blended.apply(p) - t.apply(p)).length() < 1e-4);
    }
}

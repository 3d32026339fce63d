//! The skin: one closed surface at rest, bound to the rigid bodies it covers and deformed by
//! dual-quaternion skinning (Kavan, Collins, Zara and O'Sullivan, "Geometric skinning with
//! approximate dual quaternion blending", ACM TOG 2008).
//!
//! Each vertex follows the body whose bones lie nearest to it (and the next nearest too where
//! the two are within [`CLEFT_BLEND_MM`] of equally near); near a joint it blends with the
//! body across it (the parent, or the children weighed by nearness), by a smoothstep along the child's long axis over a band
//! [`BLEND_FRACTION`] of the shorter neighbouring segment on either side of the pivot; across
//! a joint that turns its body about its own length (the radius about the ulna) the skin
//! twists instead, each section of the forearm turning about the axis by a share that moves
//! the two bones least against it, leaning towards each bone over it. Dual
//! quaternions blend the two motions as one screw, so a bent knuckle keeps its girth where
//! linear blending would pinch it (the candy-wrapper collapse). The renderer does the same in
//! its vertex shader; [`Skin::deform`] is the reference the geometry tests hold it to.
//! Where the twist's share varies round the forearm the sections' area would change with the
//! turn; [`SkinTwist`] scales each section's offsets from the axis back to it before the blend.

use std::collections::HashMap;

use glam::{IVec3, Quat, Vec3};

use crate::model::Model;
use crate::pose::RigidTransform;
use crate::{BodyId, Mesh};

mod knuckle;
mod twist;

pub use knuckle::Knuckle;
pub use twist::SkinTwist;
use twist::TwistProfile;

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
/// With 8 mm the web between the ring and little fingers folded where one finger's
/// metacarpal cups alone (the ring's at 10 degrees: 1 triangle with 8 smoothing passes); 10
/// folds none.
pub const CLEFT_BLEND_MM: f32 = 10.0;

/// Passes of weight smoothing over the skin's edges after binding (each moves a vertex's
/// weights half way to the mean of its neighbours'): they take the steps out of the weights
/// where a vertex's nearest bone changes from one edge to the next (the webs, the palmar
/// creases), which fold triangles when the two sides move apart. Without them a fist folded 1
/// triangle and the pose library's count-and-point poses 1-2 each; with 4, none. On the
/// 25-degree hand, 4 left the ring-little web folding where one of the two metacarpals cups
/// alone (the ring's at 10 degrees 7 triangles, the little's at 25 degrees 3, `asl6` 2); 8
/// fold none there, and with each joint alone at either end of its range 29 triangles in all
/// against 104 (the thesis's joints at their ends, which no pose asks for together).
pub const WEIGHT_SMOOTHING_PASSES: usize = 8;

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
    /// What keeps the sections' area over the first joint that turns a body about its length
    /// (the forearm's pronation), where the model has one.
    pub twist: Option<SkinTwist>,
    /// The hinges whose skin wraps round their heads on the outside of the bend: one per
    /// joint band across a body's length.
    pub knuckles: Vec<Knuckle>,
    /// Per vertex, the knuckle whose band it lies in, if any.
    pub knuckle_of_vertex: Vec<Option<OnKnuckle>>,
}

/// A skin vertex's place on a knuckle's band.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct OnKnuckle {
    /// The knuckle: an index into [`Skin::knuckles`].
    pub knuckle: u8,
    /// How much of the wrap the vertex takes, by how wholly it follows the knuckle's two
    /// sides ([`WRAP_FOLLOWING`]): 1 on the finger, less in the webs beside it.
    pub weight: f32,
}

/// The share of a vertex's weight on a knuckle's parent and child (and the bodies the child
/// carries) below which it takes none of the wrap, and from which it takes all: the webs
/// between fingers, which follow the fingers on either side, fold where neighbours bend by
/// different angles and wrap round different heads (a vertex of the index-middle web shared
/// about 0.75 against 0.25 folded a triangle over in `pinch` wrapped wholly).
pub const WRAP_FOLLOWING: [f32; 2] = [0.75, 1.0];

/// The least range (degrees) of a knuckle's hinge: the fingers' and thumb's MCPs, PIPs, DIPs
/// and the thumb's IP span 75-135, the palm's cupping joints and the thumb's CMC 10-60,
/// whose bands cover the palm, where the skin has no one head to wrap.
pub const KNUCKLE_RANGE_DEG: f32 = 70.0;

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
        let joints = joint_bands(model, bones, &mesh);
        let nearest = NearestBody::new(model, bones);
        let n_bodies = model.bodies.len();
        // Dense weights per vertex over the bodies: each of the two nearest bodies blended
        // across the joint nearest the vertex among its own and its children's, the two
        // mixed by how much nearer the first is, then smoothed over the surface.
        // Each vertex's row depends on its position alone, so the rows are filled on all
        // cores (the nearest-bone search is most of the binding's time).
        let mut weights: Vec<f32> = vec![0.0; mesh.positions.len() * n_bodies];
        let threads = std::thread::available_parallelism().map_or(1, |n| n.get());
        let per_thread = mesh.positions.len().div_ceil(threads).max(1);
        std::thread::scope(|scope| {
            for (positions, rows) in mesh
                .positions
                .chunks(per_thread)
                .zip(weights.chunks_mut(per_thread * n_bodies))
            {
                let (joints, nearest) = (&joints, &nearest);
                scope.spawn(move || {
                    for (&p, row) in positions.iter().zip(rows.chunks_exact_mut(n_bodies)) {
                        let ((d1, first), second) = nearest.two_nearest(p);
                        let share = match second {
                            Some((d2, _)) => {
                                0.5 + 0.5 * smoothstep((d2 - d1) / CLEFT_BLEND_MM * 2.0 - 1.0)
                            }
                            None => 1.0,
                        };
                        for (body, amount) in [(first, share)]
                            .into_iter()
                            .chain(second.map(|(_, b)| (b, 1.0 - share)))
                        {
                            add_body_weights(joints, body, p, amount, row);
                        }
                    }
                });
            }
        });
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
        let gaps = MotionGap::new(model);
        let influences: Vec<Influence> = weights
            .chunks_exact(n_bodies)
            .zip(&mesh.positions)
            .map(|(row, &p)| strongest_influences(row, p, &gaps))
            .collect();
        let twist = joints.iter().find_map(|j| match &j.blend {
            Blend::Twist(profile) => Some(profile.correction(j.parent, j.child, &mesh)),
            Blend::Across { .. } => None,
        });
        let knuckles: Vec<Knuckle> = joints.iter().filter_map(|j| j.knuckle(model)).collect();
        let knuckle_of_vertex = influences
            .iter()
            .map(|inf| knuckle_of(model, &knuckles, inf))
            .collect();
        Self {
            mesh,
            influences,
            twist,
            knuckles,
            knuckle_of_vertex,
        }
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
        for ((p, n), (t, rest, normal)) in positions
            .iter_mut()
            .zip(normals.iter_mut())
            .zip(self.posed(bodies))
        {
            *p = t.apply(rest);
            *n = t.rotation * normal;
        }
    }

    /// The positions of [`Skin::deform`] alone, one vertex at a time.
    pub fn deformed_positions(&self, bodies: &[RigidTransform]) -> impl Iterator<Item = Vec3> {
        self.posed(bodies).map(|(t, rest, _)| t.apply(rest))
    }

    /// Per vertex, its blended motion and the rest position and normal it moves: its
    /// section's area kept at the twist joint's angle in `bodies`, and wrapped round its
    /// knuckle's head.
    fn posed(
        &self,
        bodies: &[RigidTransform],
    ) -> impl Iterator<Item = (RigidTransform, Vec3, Vec3)> + '_ {
        let motions: Vec<DualQuat> = bodies.iter().map(DualQuat::from_rigid).collect();
        let angle = self.twist.as_ref().map_or(0.0, |t| t.angle(bodies));
        // Per knuckle, its angle and its parent's rotation.
        let bends: Vec<(f32, Quat)> = self
            .knuckles
            .iter()
            .map(|k| (k.angle(bodies), bodies[k.parent as usize].rotation))
            .collect();
        self.mesh
            .positions
            .iter()
            .zip(&self.mesh.normals)
            .zip(&self.influences)
            .zip(&self.knuckle_of_vertex)
            .enumerate()
            .map(move |(v, (((&p, &n), influence), knuckle))| {
                let rest = self
                    .twist
                    .as_ref()
                    .map_or(p, |t| t.rest_position(v, p, angle));
                let t = self.blended(&motions, influence);
                let (rest, n) = match knuckle {
                    Some(on) => {
                        let k = on.knuckle as usize;
                        let (knuckle, (bend, parent)) = (&self.knuckles[k], bends[k]);
                        let turn = knuckle.turn_of(parent, t.rotation);
                        knuckle.wrap(rest, n, bend, turn, on.weight)
                    }
                    None => (rest, n),
                };
                (t, rest, n)
            })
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

/// One vertex's weights over every body cut to [`MAX_INFLUENCES`] bodies, heaviest first:
/// while more than that many weigh anything, one body's weight goes to another's, the pair
/// that costs least: the weight squared times how far the vertex can move between the two
/// ([`MotionGap`]), so that a light weight goes first unless its body can move far from the
/// rest. Dropping the lightest outright (renormalising the others) took the radius's tenth off
/// a vertex of the palm's proximal skin that also followed the thumb's, ring's and little
/// finger's metacarpals, whose neighbours kept theirs: a step in the weights that folded the
/// palmar skin with the wrist flexed (4 triangles at 80 degrees). The weight alone times the
/// distance folded one in `thumbs_up`, by the middle finger's knuckle, where neighbours chose
/// between the thumb's 3 % and the index's 7 %.
fn strongest_influences(row: &[f32], p: Vec3, gaps: &MotionGap) -> Influence {
    let mut kept: Vec<(usize, f32)> = row
        .iter()
        .enumerate()
        .filter(|(_, w)| **w > 0.0)
        .map(|(b, w)| (b, *w))
        .collect();
    if kept.len() > MAX_INFLUENCES {
        let n = kept.len();
        let gap: Vec<f32> = (0..n * n)
            .map(|k| gaps.between(kept[k / n].0, kept[k % n].0, p))
            .collect();
        let mut alive = vec![true; n];
        for _ in MAX_INFLUENCES..n {
            // (cost, the body folded, the relative it goes to)
            let mut best: Option<(f32, usize, usize)> = None;
            for i in (0..n).filter(|&i| alive[i]) {
                for j in (0..n).filter(|&j| alive[j] && j != i) {
                    let cost = kept[i].1 * kept[i].1 * gap[i * n + j];
                    if best.is_none_or(|(c, _, _)| cost < c) {
                        best = Some((cost, i, j));
                    }
                }
            }
            let (_, folded, into) = best.expect("more than one body");
            kept[into].1 += kept[folded].1;
            alive[folded] = false;
        }
        kept = kept
            .into_iter()
            .zip(alive)
            .filter_map(|(k, a)| a.then_some(k))
            .collect();
    }
    kept.sort_by(|a, b| b.1.total_cmp(&a.1).then(a.0.cmp(&b.0)));
    let mut influence = Influence {
        bodies: [0; MAX_INFLUENCES],
        weights: [0.0; MAX_INFLUENCES],
    };
    for (slot, &(body, weight)) in kept.iter().enumerate() {
        influence.bodies[slot] = body as u32;
        influence.weights[slot] = weight;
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

/// The knuckle whose band a vertex with `influence` lies in: of those whose parent and whose
/// child (with the bodies it carries) it both follows, the one it shares most evenly.
fn knuckle_of(model: &Model, knuckles: &[Knuckle], influence: &Influence) -> Option<OnKnuckle> {
    let carried_by = |body: u32, child: u32| {
        model.is_ancestor(BodyId::new(child as usize), BodyId::new(body as usize))
    };
    knuckles
        .iter()
        .enumerate()
        .map(|(k, knuckle)| {
            let (mut parent, mut child) = (0.0f32, 0.0f32);
            for (&b, &w) in influence.bodies.iter().zip(&influence.weights) {
                if b == knuckle.parent {
                    parent += w;
                } else if carried_by(b, knuckle.child) {
                    child += w;
                }
            }
            (k, parent.min(child), parent + child)
        })
        .filter(|(_, shared, _)| *shared > 0.0)
        .max_by(|a, b| a.1.total_cmp(&b.1).then(b.0.cmp(&a.0)))
        .and_then(|(k, _, following)| {
            Some(OnKnuckle {
                knuckle: u8::try_from(k).ok()?,
                weight: smoothstep_over(WRAP_FOLLOWING, following),
            })
        })
}

/// How far a point that follows one body can move against another: over the joints on the
/// path between the two through the body tree, the sum of each joint's range (radians) times
/// the point's distance from its axis.
struct MotionGap {
    bodies: usize,
    /// Row-major, `bodies` by `bodies`: the joints between each pair.
    paths: Vec<Vec<PathJoint>>,
}

/// A hinge on the path between two bodies: a point on its axis, the unit axis, and its range
/// (radians).
type PathJoint = (Vec3, Vec3, f32);

impl MotionGap {
    fn new(model: &Model) -> Self {
        let bodies = model.bodies.len();
        // Each body's chain up to the root, with the joints passed on the way to each ancestor.
        let chains: Vec<Vec<(usize, Vec<PathJoint>)>> = model
            .body_ids()
            .map(|mut body| {
                let mut chain = vec![(body.index(), Vec::new())];
                let mut passed = Vec::new();
                while let Some(parent) = model.bodies[body].parent {
                    passed.extend(model.bodies[body].joints.iter().map(|j| {
                        let range = (j.range_deg[1] - j.range_deg[0]).to_radians();
                        (j.position, j.axis.normalize(), range)
                    }));
                    chain.push((parent.index(), passed.clone()));
                    body = parent;
                }
                chain
            })
            .collect();
        let mut paths = Vec::with_capacity(bodies * bodies);
        for up_a in &chains {
            for up_b in &chains {
                // Through the lowest common ancestor (a fixed root is common to all).
                let path = up_a
                    .iter()
                    .find_map(|(ancestor, below_a)| {
                        let (_, below_b) = up_b.iter().find(|(c, _)| c == ancestor)?;
                        Some([below_a.as_slice(), below_b].concat())
                    })
                    .unwrap_or_default();
                paths.push(path);
            }
        }
        Self { bodies, paths }
    }

    /// How far (mm) `p` can move if it follows body `b` instead of body `a`.
    fn between(&self, a: usize, b: usize, p: Vec3) -> f32 {
        self.paths[a * self.bodies + b]
            .iter()
            .map(|&(pivot, axis, range)| range * (p - pivot).reject_from_normalized(axis).length())
            .sum()
    }
}

/// Adds `amount` of a vertex at `p` on `body` to `row`, shared across the body's joints: its
/// own (towards its parent) by its band's share, and its children's by theirs, each child's
/// weighed by the inverse square of its pivot's distance, so that no weight jumps where a
/// different joint becomes the nearest.
fn add_body_weights(joints: &[JointBand], body: usize, p: Vec3, amount: f32, row: &mut [f32]) {
    let kept = match joints.iter().find(|j| j.child == body) {
        Some(own) => {
            let kept = own.share(p);
            pass_to_ancestors(joints, own.parent, p, amount * (1.0 - kept), row);
            kept
        }
        None => 1.0,
    };
    pass_to_children(joints, body, p, amount * kept, row);
}

/// Adds `amount` of a vertex at `p` to `body`, less what the body's own band passes on to
/// its parent, and so on up: a vertex by a child's pivot that lies within its parent's band
/// too (the thumb's metacarpal, hinged on the palm a finger's breadth from the wrist) follows
/// its grandparent as much as its parent's own skin there does, where giving the parent all
/// of it put a step in the weights that folded the wrist's palmar skin in full flexion.
fn pass_to_ancestors(joints: &[JointBand], body: usize, p: Vec3, amount: f32, row: &mut [f32]) {
    let own = joints.iter().find(|j| j.child == body);
    let kept = own.map_or(1.0, |j| j.share(p));
    row[body] += amount * kept;
    if let Some(j) = own {
        pass_to_ancestors(joints, j.parent, p, amount * (1.0 - kept), row);
    }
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
    smoothstep_over([-1.0, 1.0], s)
}

/// `3t^2 - 2t^3` of `x` mapped from `[e0, e1]` to [0, 1] (clamped).
fn smoothstep_over([e0, e1]: [f32; 2], x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Where a joint's skin blends between its parent and child bodies.
#[derive(Clone, Debug)]
struct JointBand {
    parent: usize,
    child: usize,
    /// The pivot (the child's first joint).
    centre: Vec3,
    /// How the share goes from the parent to the child.
    blend: Blend,
}

/// How a joint's band shares a vertex between the parent and the child.
#[derive(Clone, Debug)]
enum Blend {
    /// A joint that bends the child across its length: a smoothstep along the child's long
    /// axis, `long` pointing away from the parent, over `half_width` (mm) either side of the
    /// pivot; `from_parent` is the parent's segment's direction into the pivot.
    Across {
        long: Vec3,
        from_parent: Vec3,
        half_width: f32,
    },
    /// A joint that turns the child about its own length beside the parent (the radius about
    /// the ulna in pronation): the forearm's skin twists along its length.
    Twist(TwistProfile),
}

impl JointBand {
    /// The knuckle of a band across the child's length where the child is a segment of a
    /// digit (it carries one body at most) and its hinge of the widest range (the flexion of
    /// a two-hinge MCP) spans [`KNUCKLE_RANGE_DEG`] or more; the outside of the bend across
    /// the hinge from the child's long axis.
    fn knuckle(&self, model: &Model) -> Option<Knuckle> {
        let Blend::Across {
            long, from_parent, ..
        } = self.blend
        else {
            return None;
        };
        let carried = model
            .body_ids()
            .filter(|&b| model.bodies[b].parent == Some(BodyId::new(self.child)))
            .count();
        let range = |j: &crate::model::Joint| j.range_deg[1] - j.range_deg[0];
        let hinge = model.bodies[BodyId::new(self.child)]
            .joints
            .iter()
            .max_by(|a, b| range(a).total_cmp(&range(b)))
            .filter(|j| carried <= 1 && range(j) >= KNUCKLE_RANGE_DEG)?;
        let axis = hinge.axis.normalize();
        let child = long.reject_from_normalized(axis).normalize_or_zero();
        let parent = from_parent.reject_from_normalized(axis).normalize_or_zero();
        if child == Vec3::ZERO || parent == Vec3::ZERO {
            return None;
        }
        let rest_bend = parent.cross(child).dot(axis).atan2(parent.dot(child));
        let bisector = Quat::from_axis_angle(axis, 0.5 * rest_bend) * parent;
        Some(Knuckle {
            child: self.child as u32,
            parent: self.parent as u32,
            origin: hinge.position,
            axis,
            outside: bisector.cross(axis),
            rest_bend,
        })
    }

    /// How much of a vertex at `p` goes to the child: 0 before the band, 1 past it.
    fn share(&self, p: Vec3) -> f32 {
        match &self.blend {
            Blend::Across {
                long, half_width, ..
            } => smoothstep((p - self.centre).dot(*long) / half_width),
            Blend::Twist(profile) => profile.share(p),
        }
    }
}

/// A joint whose axis lies within this angle of the child's long axis turns the child about
/// its length (a twist), not across it.
const TWIST_AXIS_DEG: f32 = 30.0;

/// One band per body with a parent; `bones` (bone order, at rest) and the `skin` at rest shape
/// a twist joint's.
fn joint_bands(model: &Model, bones: &[Mesh], skin: &Mesh) -> Vec<JointBand> {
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
            if long == Vec3::ZERO {
                return None;
            }
            let joints = &model.bodies[child].joints;
            let twist = joints
                .iter()
                .all(|j| j.axis.dot(long).abs() >= TWIST_AXIS_DEG.to_radians().cos());
            let blend = if twist {
                let vertices = |body: BodyId| -> Vec<Vec3> {
                    model.bodies[body]
                        .bones
                        .iter()
                        .flat_map(|&b| bones[b.index()].positions.iter().copied())
                        .collect()
                };
                let axis = joints[0].axis.normalize();
                let reach = joints[0].range_deg.map(f32::abs);
                Blend::Twist(TwistProfile::new(
                    centre,
                    axis,
                    reach[0].max(reach[1]).to_radians(),
                    &vertices(child),
                    &vertices(parent),
                    skin,
                )?)
            } else {
                let half_width = BLEND_FRACTION * parent_length.min(child_length);
                if half_width <= 0.0 {
                    return None;
                }
                Blend::Across {
                    long,
                    from_parent: (centre - parent_start).normalize_or_zero(),
                    half_width,
                }
            };
            Some(JointBand {
                parent: parent.index(),
                child: child.index(),
                centre,
                blend,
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

    /// A band across a hinge at `x` on the x axis, the child beyond it.
    fn band_along_x(parent: usize, child: usize, x: f32, half_width: f32) -> JointBand {
        JointBand {
            parent,
            child,
            centre: Vec3::new(x, 0.0, 0.0),
            blend: Blend::Across {
                long: Vec3::X,
                from_parent: Vec3::X,
                half_width,
            },
        }
    }

    #[test]
    fn weight_passes_on_past_a_grandchilds_joint() {
        // A chain along x: body 0 to body 1 at x = 0, body 1 to body 2 at x = 10.
        let joints = [band_along_x(0, 1, 0.0, 2.0), band_along_x(1, 2, 10.0, 2.0)];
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
    fn weight_given_to_a_parent_passes_on_through_the_parents_band() {
        // Body 1 hinges on body 0 at x = 0 and body 2 on body 1 at x = 3, inside body 1's band:
        // a vertex of body 2 at its own pivot gives half to body 1, and of that half, body 1's
        // band passes its grandparent's share on to body 0, as body 1's own skin there does.
        let joints = [band_along_x(0, 1, 0.0, 4.0), band_along_x(1, 2, 3.0, 4.0)];
        let p = Vec3::new(3.0, 0.0, 0.0);
        let mut row = [0.0; 3];
        add_body_weights(&joints, 2, p, 1.0, &mut row);
        let own = joints[0].share(p);
        assert!((0.8..1.0).contains(&own), "{own}");
        let expected = [0.5 * (1.0 - own), 0.5 * own, 0.5];
        for (got, want) in row.iter().zip(expected) {
            assert!((got - want).abs() < 1e-6, "{row:?} against {expected:?}");
        }
    }

    #[test]
    fn a_fifth_influence_goes_where_it_moves_least() {
        // Body 4, the lightest, can move far from the others (a long joint between); body 3,
        // a little heavier, hardly moves against body 0. Body 3's weight goes to body 0, and
        // body 4 keeps its own.
        let joint = |range| vec![(Vec3::ZERO, Vec3::Z, range)];
        let mut paths = vec![Vec::new(); 25];
        for a in 0..5 {
            for b in 0..5 {
                if a != b {
                    paths[a * 5 + b] = match (a.min(b), a.max(b)) {
                        (0, 3) => joint(0.1),
                        (_, 4) => joint(3.0),
                        _ => joint(1.0),
                    };
                }
            }
        }
        let gaps = MotionGap { bodies: 5, paths };
        let influence = strongest_influences(&[0.4, 0.25, 0.2, 0.1, 0.05], Vec3::X * 10.0, &gaps);
        assert_eq!(influence.bodies, [0, 1, 2, 4]);
        let expected = [0.5, 0.25, 0.2, 0.05];
        for (got, want) in influence.weights.iter().zip(expected) {
            assert!((got - want).abs() < 1e-6, "{:?}", influence.weights);
        }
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

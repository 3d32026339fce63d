//! The skin: a closed surface grown around the rest-pose bones and muscle tubes, as the zero
//! set of an implicit field, polygonised by surface nets, smoothed and decimated.
//!
//! The field is a smooth union of one distance field per source (a bone, or a muscle's tube
//! within one part of the hand), each offset outwards by the soft tissue that covers it
//! ([`tissue`]). Sources are grouped by part (the forearm, the palm, each digit): smooth
//! unions blend the sources of a part, each digit into the palm and the hand into the forearm,
//! while two digits only ever meet in a hard union, so fingers lying side by side keep the
//! cleft between them.

use anyhow::{Result, anyhow, bail};
use glam::{UVec3, Vec3};
use hand_draw::HandGeometry;
use hand_model::frame::HandFrame;
use hand_model::mesh::bounds;
use hand_model::mesh_query::closest_on_triangle;
use hand_model::pose::RigidTransform;
use hand_model::{Mesh, Model, Muscle};

use crate::decimate::{compact, decimate, order_for_drawing};
use crate::quality::improve;
use crate::remesh::{fill_ambiguous_faces, polygonise};
use crate::skeleton::{BoneRole, DIGITS, Segment, bone_targets};
use crate::voxels::{Grid, Region};

mod digit_hull;

use digit_hull::DigitHull;

/// Grid spacing of the field (mm): a finger is 10 samples across.
pub const VOXEL_MM: f32 = 1.5;
/// The shipped skin's triangle budget: about a third of the bones', enough that the
/// silhouette of a finger (16-20 mm across) is a smooth curve at 1280x720.
pub const TRIANGLE_BUDGET: usize = 20_000;
/// Taubin smoothing passes (lambda 0.5, mu -0.53) that take the voxel steps out of the
/// surface without shrinking it.
const SMOOTHING_PASSES: usize = 12;
/// Blend radii of the smooth unions (mm): within the forearm (bellies and both bones into one
/// limb), within the palm (across the metacarpals), within a digit, a digit into the palm, and
/// the hand into the forearm at the wrist. A smooth union of radius k fills gaps up to about
/// k/2 wide: at 12 mm in the forearm, the tube of `mla008_wrist` arched over a gap beside the
/// ulna near the elbow and left a tunnel through the skin (genus 1); at 16 mm the limb is
/// solid (genus 0), as a forearm is, whose muscles fill the space between its bones.
const BLEND_FOREARM: f32 = 16.0;
const BLEND_PALM: f32 = 9.0;
const BLEND_DIGIT: f32 = 3.0;
const BLEND_DIGIT_INTO_PALM: f32 = 5.0;
const BLEND_WRIST: f32 = 14.0;
/// Skin and fat over a muscle belly in the forearm and over a tendon in the hand (mm).
const COVER_FOREARM: f32 = 3.5;
const COVER_HAND: f32 = 1.2;

/// The soft tissue over a bone (mm): skin and subcutaneous tissue, with the muscles the model
/// lacks (the thenar and hypothenar muscles, the interossei) folded in.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tissue {
    /// On the palmar side.
    pub palmar: f32,
    /// On the dorsal side.
    pub dorsal: f32,
    /// Past the distal end (the fingertip); 0 where the bone ends inside its neighbour.
    pub tip: f32,
}

/// The soft tissue over a bone of `role`. Values lie within the ranges reported for adult
/// hands by ultrasound and MRI: dorsal skin and subcutis 1.5-3 mm over the fingers and 3-4 mm
/// over the metacarpals; the fingertip pulp 5-7 mm; the palmar pad 8-10 mm over the
/// metacarpals; the thenar eminence 12-15 mm and the hypothenar 10-12 mm thick; 4-6 mm of
/// subcutaneous tissue over the distal forearm.
pub fn tissue(role: BoneRole) -> Tissue {
    let t = |palmar, dorsal, tip| Tissue {
        palmar,
        dorsal,
        tip,
    };
    match role {
        BoneRole::Phalanx {
            segment: Segment::Distal,
            ..
        } => t(6.0, 1.8, 3.5),
        BoneRole::Phalanx { digit: 0, .. } => t(5.0, 2.2, 0.0),
        BoneRole::Phalanx { .. } => t(4.0, 2.0, 0.0),
        BoneRole::Metacarpal { digit: 0 } => t(13.0, 3.0, 0.0),
        BoneRole::Metacarpal { digit: 4 } => t(11.0, 3.0, 0.0),
        BoneRole::Metacarpal { .. } => t(9.0, 3.0, 0.0),
        BoneRole::Carpal { .. } => t(9.0, 4.0, 0.0),
        BoneRole::Sesamoid => t(3.0, 3.0, 0.0),
        BoneRole::Radius | BoneRole::Ulna => t(5.0, 5.0, 0.0),
    }
}

/// A part of the hand whose sources blend into one another.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Part {
    Forearm,
    Palm,
    Digit(usize),
}

impl Part {
    fn slot(self) -> usize {
        match self {
            Part::Forearm => 0,
            Part::Palm => 1,
            Part::Digit(d) => 2 + d,
        }
    }

    fn blend(self) -> f32 {
        match self {
            Part::Forearm => BLEND_FOREARM,
            Part::Palm => BLEND_PALM,
            Part::Digit(_) => BLEND_DIGIT,
        }
    }
}

/// What the generator made, for its report.
#[derive(Clone, Debug)]
pub struct Skin {
    /// The closed, outward-wound skin at rest.
    pub mesh: Mesh,
    /// Triangles straight out of surface nets, before decimation.
    pub raw_triangles: usize,
    /// The enclosed volume (mm^3).
    pub volume: f32,
}

impl Skin {
    /// The skin as the OBJ text `make-skin` writes for `model`: a header saying what it is
    /// and how it was made, then the mesh.
    pub fn obj(&self, model: &Model) -> String {
        let header = format!(
            "the skin of {} at rest: an implicit surface around its bones and muscle tubes\n\
             generated by `cargo run --release -p hand-tools --bin make-skin` \
             ({VOXEL_MM} mm grid, {} triangles from surface nets, budget {TRIANGLE_BUDGET})\n\
             units: mm, rest-pose world coordinates",
            model.name, self.raw_triangles
        );
        self.mesh.to_obj(&header)
    }
}

/// The skin of `model` around its bone `meshes` (bone order) at rest.
pub fn generate(model: &Model, meshes: &[Mesh]) -> Result<Skin> {
    generate_over(model, meshes, None)
}

/// The skin of `model` around its bone `meshes` (bone order) at rest, grown over `base`'s
/// where one is given: every muscle `base` has is taken as `base` draws it and as its bodies
/// part it (a model derived from `base`, whose sheaths move a tendon's points onto other
/// bodies, keeps `base`'s skin there), and `model`'s own muscles are added; so the skin
/// holds `base`'s and grows only where the new muscles need it.
pub fn generate_over(model: &Model, meshes: &[Mesh], base: Option<&Model>) -> Result<Skin> {
    let frame = HandFrame::of(model)?;
    let targets = bone_targets(model).map_err(|e| anyhow!(e))?;
    let part_of_body = body_parts(model, &targets);
    let base_parts = base
        .map(|b| bone_targets(b).map(|targets| body_parts(b, &targets)))
        .transpose()
        .map_err(|e| anyhow!(e))?;
    let mut sources = muscle_sources(model, meshes, &part_of_body);
    if let (Some(base), Some(base_parts)) = (base, &base_parts) {
        sources.retain(|m| base.muscle(&m.muscle.id).is_none());
        sources.extend(muscle_sources(base, meshes, base_parts));
    }
    // Muscle origins reach past the bones (above the elbow): the grid holds both.
    let (lo, hi) = bounds(
        meshes
            .iter()
            .flat_map(|m| m.positions.iter().copied())
            .chain(sources.iter().flat_map(|m| m.tube.0.iter().copied())),
    );
    let reach = 15.0 + BLEND_WRIST;
    let grid = Grid::around(lo, hi, reach, VOXEL_MM);
    let mut parts = vec![vec![f32::INFINITY; grid.len()]; 2 + DIGITS.len()];

    for ((bone, mesh), target) in model.bones.iter().zip(meshes).zip(&targets) {
        let part = part_of_body[bone.body.index()];
        let tissue = tissue(target.role);
        let thickness = bone_tissue(model, &frame, bone, target);
        let band = tissue.palmar.max(tissue.dorsal).max(tissue.tip) + part.blend() + 2.0;
        let (region, field) = bone_field(&grid, mesh, band, thickness);
        blend_into(&grid, &mut parts, part, &region, &field);
    }
    let hand = HandBones {
        model,
        meshes,
        targets: &targets,
        part_of_body: &part_of_body,
    };
    add_finger_fill(&grid, &mut parts, &hand);
    add_digit_hulls(&grid, &mut parts, &hand, &sources);
    add_muscle_fields(&grid, &mut parts, &sources);
    skin_surface(&grid, parts, reach)
}

/// The dorsal direction of `bone` (of `target`): long x flexion axis for a phalanx (its axis
/// is dorsal x long; an MCP's other hinge spreads the finger), the hand's dorsal otherwise.
fn dorsal_of(
    model: &Model,
    frame: &HandFrame,
    bone: &hand_model::Bone,
    target: &crate::skeleton::BoneTarget,
) -> Vec3 {
    let body = &model.bodies[bone.body];
    let flexion = body
        .joints
        .iter()
        .find(|j| !j.name.ends_with("_abduction"))
        .or(body.joints.first());
    match (target.role, flexion) {
        (BoneRole::Phalanx { .. }, Some(j)) => target.axis().cross(j.axis).normalize(),
        _ => frame.dorsal,
    }
}

/// How thick the soft tissue over `bone` (of `target`) is in the direction `u` out of its
/// surface: its [`tissue`] on the palmar side, blended to the dorsal round the bone
/// ([`dorsal_of`]) and to the tip's past its distal end.
fn bone_tissue(
    model: &Model,
    frame: &HandFrame,
    bone: &hand_model::Bone,
    target: &crate::skeleton::BoneTarget,
) -> impl Fn(Vec3) -> f32 + use<> {
    let tissue = tissue(target.role);
    let dorsal = dorsal_of(model, frame, bone, target);
    let long = target.axis();
    move |u: Vec3| {
        let side = smoothstep(-0.7, 0.7, u.dot(dorsal));
        let t = tissue.palmar + (tissue.dorsal - tissue.palmar) * side;
        let tip = smoothstep(0.3, 0.9, u.dot(long));
        t + (tissue.tip - t).max(0.0) * tip
    }
}

/// A model's bones as the skin's fields read them: each with its mesh, its target (role and
/// axis) and its body's part of the hand.
struct HandBones<'a> {
    model: &'a Model,
    meshes: &'a [Mesh],
    targets: &'a [crate::skeleton::BoneTarget],
    part_of_body: &'a [Part],
}

impl<'a> HandBones<'a> {
    /// Each phalanx with its mesh, its target, its segment and its body's part.
    fn phalanges(
        &self,
    ) -> impl Iterator<
        Item = (
            &'a hand_model::Bone,
            &'a Mesh,
            &'a crate::skeleton::BoneTarget,
            Segment,
            Part,
        ),
    > + use<'a> {
        let parts = self.part_of_body;
        self.model
            .bones
            .iter()
            .zip(self.meshes)
            .zip(self.targets)
            .filter_map(move |((bone, mesh), target)| match target.role {
                BoneRole::Phalanx { segment, .. } => {
                    Some((bone, mesh, target, segment, parts[bone.body.index()]))
                }
                _ => None,
            })
    }
}

/// The share of a phalanx's vertices near each end whose distance from its axis sets the round
/// of soft tissue there ([`add_finger_fill`]).
const FINGER_FILL_PERCENTILE: f32 = 0.85;

/// Rounds each finger's proximal and intermediate phalanges out to a tapered cylinder about its
/// axis, as wide at each end as the bone's head or base (the [`FINGER_FILL_PERCENTILE`] of its
/// vertices' distances from the axis in that end's third) plus the dorsal tissue: the soft
/// tissue round a phalanx's shaft (the flexor sheath, the extensor apparatus, the neurovascular
/// bundles and fat) fills it out to a round finger, where an offset of the bone alone left the
/// fingers knobby at the joints (the heads and bases are wider than the shafts) and ridged over
/// each tendon.
fn add_finger_fill(grid: &Grid, parts: &mut [Vec<f32>], hand: &HandBones) {
    for (_, mesh, target, segment, part) in hand.phalanges() {
        // The distal phalanx keeps its own shape: the pulp and the nail bed.
        if segment == Segment::Distal {
            continue;
        }
        let axis = target.axis();
        let length = target.length();
        let mut thirds: [Vec<f32>; 2] = [Vec::new(), Vec::new()];
        for p in &mesh.positions {
            let along = (*p - target.start).dot(axis) / length;
            let radial = (*p - target.start - axis * (along * length)).length();
            if (0.0..1.0 / 3.0).contains(&along) {
                thirds[0].push(radial);
            } else if (2.0 / 3.0..=1.0).contains(&along) {
                thirds[1].push(radial);
            }
        }
        let radii: Vec<f32> = thirds
            .iter_mut()
            .map(|d| {
                d.sort_by(f32::total_cmp);
                d.get(
                    ((d.len() as f32 * FINGER_FILL_PERCENTILE) as usize)
                        .min(d.len().saturating_sub(1)),
                )
                .copied()
                .unwrap_or(0.0)
            })
            .collect();
        let cover = tissue(target.role).dorsal;
        let (region, field) = tube_field(
            grid,
            &[target.start, target.start + axis * length],
            &radii,
            &[0],
            cover,
            part.blend(),
        );
        blend_into(grid, parts, part, &region, &field);
    }
}

/// How far (mm) a phalanx's [`DigitHull`] takes in its neighbours' tissue past each end of
/// its bone: about a condyle's length, so that the hulls on either side of a joint both hold
/// the joint's widest part and no step is left where one ends.
const HULL_OVERLAP_MM: f32 = 6.0;

/// Rounds each phalanx's segment out to a [`DigitHull`]: the solid round its bone moved out
/// by its tissue (each vertex along its normal), its digit's other phalanges' within
/// [`HULL_OVERLAP_MM`] of its ends, and its digit's long tendons' tubes with their cover there;
/// where an offset of the bone and the tubes alone left the fingers knobby at the joints
/// and ridged over each tendon.
fn add_digit_hulls(
    grid: &Grid,
    parts: &mut [Vec<f32>],
    hand: &HandBones,
    sources: &[MuscleSource],
) {
    let model = hand.model;
    let frame = HandFrame::of(model).expect("the skin's model has a hand frame");
    // Each phalanx's surface moved out by its tissue, with its part.
    let offsets: Vec<(Part, Vec<Vec3>)> = hand
        .phalanges()
        .map(|(bone, mesh, target, _, part)| {
            let thickness = bone_tissue(model, &frame, bone, target);
            let moved = mesh
                .positions
                .iter()
                .zip(&mesh.normals)
                .map(|(&p, &n)| p + n * thickness(n))
                .collect();
            (part, moved)
        })
        .collect();
    for (bone, mesh, target, _, part) in hand.phalanges() {
        let axis = target.axis();
        let dorsal = dorsal_of(model, &frame, bone, target)
            .reject_from_normalized(axis)
            .normalize();
        let along = |p: Vec3| (p - target.start).dot(axis);
        let (lo, hi) = mesh
            .positions
            .iter()
            .map(|&p| along(p))
            .fold((f32::INFINITY, f32::NEG_INFINITY), |(lo, hi), s| {
                (lo.min(s), hi.max(s))
            });
        let within = |p: &Vec3| (lo - HULL_OVERLAP_MM..=hi + HULL_OVERLAP_MM).contains(&along(*p));
        let mut points: Vec<Vec3> = offsets
            .iter()
            .filter(|(p, _)| *p == part)
            .flat_map(|(_, moved)| moved.iter().copied().filter(within))
            .collect();
        let across = [dorsal, axis.cross(dorsal)];
        for source in sources.iter().filter(|s| s.born_in_forearm()) {
            let (samples, radii) = &source.tube;
            for (&c, &r) in samples.iter().zip(radii) {
                if !within(&c) || source.part_at(c) != part {
                    continue;
                }
                let reach = r + COVER_HAND;
                points.extend((0..8).map(|j| {
                    let a = j as f32 / 8.0 * std::f32::consts::TAU;
                    c + (across[0] * a.cos() + across[1] * a.sin()) * reach
                }));
            }
        }
        let Some(hull) = DigitHull::new(target.start, axis, dorsal, &points, grid.voxel) else {
            continue;
        };
        let region = hull.region(grid, part.blend() + grid.voxel);
        let field: Vec<f32> = region
            .points()
            .map(|p| hull.distance(grid.point(p)))
            .collect();
        blend_into(grid, parts, part, &region, &field);
    }
}

/// A muscle the skin grows around: its tube at rest and the part of the hand each of its
/// control points' bodies belongs to.
struct MuscleSource<'a> {
    muscle: &'a Muscle,
    /// Centreline samples and radii at rest, as the renderer draws them.
    tube: (Vec<Vec3>, Vec<f32>),
    /// Per body of the muscle's model, its part.
    parts: &'a [Part],
}

impl MuscleSource<'_> {
    /// Whether the muscle arises in the forearm (the long flexors and extensors), not in the
    /// hand (the interossei, lumbricals and thenar and hypothenar muscles).
    fn born_in_forearm(&self) -> bool {
        self.muscle
            .points
            .iter()
            .any(|p| self.parts[p.body.index()] == Part::Forearm)
    }

    /// The part of the hand a point of the muscle's tube belongs to: its nearest control
    /// point's body's.
    fn part_at(&self, p: Vec3) -> Part {
        let nearest = self
            .muscle
            .points
            .iter()
            .min_by(|a, b| a.rest.distance(p).total_cmp(&b.rest.distance(p)))
            .expect("a muscle has control points");
        self.parts[nearest.body.index()]
    }
}

/// Every muscle of `model` as a source, its bodies parted by `part_of_body`.
fn muscle_sources<'a>(
    model: &'a Model,
    meshes: &[Mesh],
    part_of_body: &'a [Part],
) -> Vec<MuscleSource<'a>> {
    let rest = vec![RigidTransform::IDENTITY; model.bodies.len()];
    let tubes = HandGeometry::new(model, meshes.to_vec()).muscle_tubes(&rest);
    model
        .muscles
        .iter()
        .zip(tubes)
        .map(|(muscle, tube)| MuscleSource {
            muscle,
            tube,
            parts: part_of_body,
        })
        .collect()
}

/// Blends every muscle's tube into `parts`, each segment into the part of the body its
/// nearest control point rides on.
fn add_muscle_fields(grid: &Grid, parts: &mut [Vec<f32>], sources: &[MuscleSource]) {
    for source in sources {
        let (samples, radii) = &source.tube;
        let segments: Vec<(usize, Part)> = (0..samples.len().saturating_sub(1))
            .map(|k| (k, source.part_at((samples[k] + samples[k + 1]) / 2.0)))
            .collect();
        for part in (0..2 + DIGITS.len()).filter_map(|s| {
            segments
                .iter()
                .find(|(_, p)| p.slot() == s)
                .map(|(_, p)| *p)
        }) {
            let cover = if part == Part::Forearm {
                COVER_FOREARM
            } else {
                COVER_HAND
            };
            let mine: Vec<usize> = segments
                .iter()
                .filter(|(_, p)| *p == part)
                .map(|(k, _)| *k)
                .collect();
            let (region, field) = tube_field(grid, samples, radii, &mine, cover, part.blend());
            blend_into(grid, parts, part, &region, &field);
        }
    }
}

/// The skin around the parts' fields: the hand's digits blended into the palm, the palm into
/// the forearm, polygonised, smoothed and decimated to a closed surface.
fn skin_surface(grid: &Grid, parts: Vec<Vec<f32>>, reach: f32) -> Result<Skin> {
    // The hand: each digit blended into the palm, digits against one another hard.
    let mut field: Vec<f32> = (0..grid.len())
        .map(|i| {
            let palm = parts[1][i];
            let hand = (0..DIGITS.len())
                .map(|d| smooth_min(palm, parts[2 + d][i], BLEND_DIGIT_INTO_PALM))
                .fold(palm, f32::min);
            smooth_min(parts[0][i], hand, BLEND_WRIST)
        })
        .collect();
    drop(parts);
    let mut inside = enclosed(grid, &field);
    let shape = grid.shape();
    fill_ambiguous_faces(&shape, &mut inside);
    for (f, inside) in field.iter_mut().zip(&inside) {
        // Cavities (deep inside a thick bone, where its distance exceeds its tissue) are
        // solid; infinite values become a bounded distance for surface nets.
        let magnitude = if f.is_finite() { f.abs() } else { 2.0 * reach };
        *f = if *inside {
            -magnitude.max(1e-3)
        } else {
            magnitude.max(1e-3)
        };
    }
    let surface = largest_component(&polygonise(&field, &shape, grid.origin, grid.voxel));
    let raw_triangles = surface.indices.len() / 3;
    let smoothed = taubin_smooth(&surface, SMOOTHING_PASSES);
    let (decimated, _) = decimate(&smoothed, TRIANGLE_BUDGET)
        .ok_or(anyhow!("no triangle budget kept the skin closed"))?;
    let mesh = order_for_drawing(&improve(&decimated));
    if !mesh.is_watertight() {
        bail!("the skin is not closed");
    }
    let volume = mesh.solid_properties().volume;
    Ok(Skin {
        mesh,
        raw_triangles,
        volume,
    })
}

/// Each body's part of the hand: the fixed root is the forearm, the body of the metacarpals
/// the palm, and a phalanx's body its digit.
fn body_parts(model: &Model, targets: &[crate::skeleton::BoneTarget]) -> Vec<Part> {
    let mut parts = vec![Part::Palm; model.bodies.len()];
    for (bone, target) in model.bones.iter().zip(targets) {
        parts[bone.body.index()] = match target.role {
            BoneRole::Phalanx { digit, .. } => Part::Digit(digit),
            BoneRole::Radius | BoneRole::Ulna => Part::Forearm,
            _ => Part::Palm,
        };
    }
    parts
}

/// The polynomial smooth minimum of `a` and `b` with blend radius `k` (Quilez): equal to
/// `min(a, b)` where they differ by more than `k`.
pub fn smooth_min(a: f32, b: f32, k: f32) -> f32 {
    let h = (k - (a - b).abs()).max(0.0) / k;
    a.min(b) - h * h * k * 0.25
}

fn smoothstep(e0: f32, e1: f32, x: f32) -> f32 {
    let t = ((x - e0) / (e1 - e0)).clamp(0.0, 1.0);
    t * t * (3.0 - 2.0 * t)
}

/// Smooth-unions a source's `field` over `region` into its `part`'s field (one of `parts`,
/// by [`Part::slot`]) with the part's blend radius.
fn blend_into(grid: &Grid, parts: &mut [Vec<f32>], part: Part, region: &Region, field: &[f32]) {
    let (part, k) = (&mut parts[part.slot()], part.blend());
    for (p, &f) in region.points().zip(field) {
        if f.is_finite() {
            let i = grid.index(p);
            part[i] = if part[i].is_finite() {
                smooth_min(part[i], f, k)
            } else {
                f
            };
        }
    }
}

/// A bone's offset distance field within `band` mm of `mesh`: the distance to the nearest
/// point of the surface less the tissue `thickness` in the direction from that point, by
/// exact closest points next to the triangles propagated outwards (Danielsson's vector
/// distance transform, two sweeps each way).
fn bone_field(
    grid: &Grid,
    mesh: &Mesh,
    band: f32,
    thickness: impl Fn(Vec3) -> f32,
) -> (Region, Vec<f32>) {
    let (lo, hi) = bounds(mesh.positions.iter().copied());
    let region = grid.region(lo, hi, band);
    let mut closest = vec![Vec3::splat(f32::INFINITY); region.len()];
    let mut best = vec![f32::INFINITY; region.len()];
    for t in mesh.indices.chunks_exact(3) {
        let [a, b, c] = [t[0], t[1], t[2]].map(|i| mesh.positions[i as usize]);
        let (tlo, thi) = bounds([a, b, c]);
        let Some(near) = grid.region(tlo, thi, grid.voxel).intersect(&region) else {
            continue;
        };
        for p in near.points() {
            let x = grid.point(p);
            let q = closest_on_triangle(x, a, b, c);
            let d = q.distance_squared(x);
            let k = region.local(p);
            if d < best[k] {
                best[k] = d;
                closest[k] = q;
            }
        }
    }
    propagate_closest(grid, &region, &mut closest, &mut best);
    let field = region
        .points()
        .zip(&closest)
        .map(|(p, &c)| {
            if !c.is_finite() {
                return f32::INFINITY;
            }
            let x = grid.point(p);
            let d = x.distance(c);
            if d > band {
                f32::INFINITY
            } else if d < 1e-4 {
                -thickness(Vec3::ZERO)
            } else {
                d - thickness((x - c) / d)
            }
        })
        .collect();
    (region, field)
}

/// Sweeps closest points from each grid point to its neighbours, forwards then backwards,
/// twice: each point ends with (nearly always) the nearest of the seeded surface points.
fn propagate_closest(grid: &Grid, region: &Region, closest: &mut [Vec3], best: &mut [f32]) {
    let d = region.dims().as_ivec3();
    let offsets: Vec<glam::IVec3> = (-1..=1)
        .flat_map(|z| (-1..=1).flat_map(move |y| (-1..=1).map(move |x| glam::IVec3::new(x, y, z))))
        .filter(|o| *o != glam::IVec3::ZERO)
        .collect();
    let points: Vec<UVec3> = region.points().collect();
    for _ in 0..2 {
        for forwards in [true, false] {
            let order: Box<dyn Iterator<Item = usize>> = if forwards {
                Box::new(0..points.len())
            } else {
                Box::new((0..points.len()).rev())
            };
            for k in order {
                let p = points[k];
                let q = (p - region.lo).as_ivec3();
                let x = grid.point(p);
                for o in &offsets {
                    let n = q + *o;
                    if n.cmplt(glam::IVec3::ZERO).any() || n.cmpge(d).any() {
                        continue;
                    }
                    let j = (n.x + d.x * (n.y + d.y * n.z)) as usize;
                    let c = closest[j];
                    if c.x.is_finite() {
                        let dist = c.distance_squared(x);
                        if dist < best[k] {
                            best[k] = dist;
                            closest[k] = c;
                        }
                    }
                }
            }
        }
    }
}

/// A muscle's offset distance field around its segments `segments` (segment `k` runs from
/// sample `k` to `k + 1`): the distance to the tube's surface plus `cover` mm of skin, within
/// the blend radius `k` of it.
fn tube_field(
    grid: &Grid,
    samples: &[Vec3],
    radii: &[f32],
    segments: &[usize],
    cover: f32,
    k: f32,
) -> (Region, Vec<f32>) {
    let ends = segments.iter().flat_map(|&s| [samples[s], samples[s + 1]]);
    let (lo, hi) = bounds(ends);
    let widest = radii.iter().copied().fold(0.0, f32::max);
    let band = widest + cover + k + grid.voxel;
    let region = grid.region(lo, hi, band);
    let mut field = vec![f32::INFINITY; region.len()];
    for &s in segments {
        let (a, b) = (samples[s], samples[s + 1]);
        let (ra, rb) = (radii[s], radii[s + 1]);
        let reach = ra.max(rb) + cover + k + grid.voxel;
        let (slo, shi) = bounds([a, b]);
        let Some(near) = grid.region(slo, shi, reach).intersect(&region) else {
            continue;
        };
        let ab = b - a;
        let length2 = ab.length_squared().max(1e-9);
        for p in near.points() {
            let x = grid.point(p);
            let t = ((x - a).dot(ab) / length2).clamp(0.0, 1.0);
            let f = x.distance(a + ab * t) - (ra + (rb - ra) * t) - cover;
            let j = region.local(p);
            field[j] = field[j].min(f);
        }
    }
    (region, field)
}

/// Which grid points are enclosed: every point not reachable from the grid's boundary through
/// points where `field` is positive.
fn enclosed(grid: &Grid, field: &[f32]) -> Vec<bool> {
    let mut outside = vec![false; grid.len()];
    let d = grid.dims;
    let mut stack: Vec<UVec3> = Vec::new();
    let full = Region {
        lo: UVec3::ZERO,
        hi: d - 1,
    };
    for p in full.points() {
        let on_boundary = p.cmpeq(UVec3::ZERO).any() || p.cmpeq(d - 1).any();
        if on_boundary && field[grid.index(p)] > 0.0 {
            outside[grid.index(p)] = true;
            stack.push(p);
        }
    }
    while let Some(p) = stack.pop() {
        for axis in 0..3 {
            for step in [-1i32, 1] {
                let mut q = p.as_ivec3();
                q[axis] += step;
                if q.cmplt(glam::IVec3::ZERO).any() || q.cmpge(d.as_ivec3()).any() {
                    continue;
                }
                let q = q.as_uvec3();
                let i = grid.index(q);
                if !outside[i] && field[i] > 0.0 {
                    outside[i] = true;
                    stack.push(q);
                }
            }
        }
    }
    outside.iter().map(|o| !o).collect()
}

/// The connected piece of `mesh` with the most triangles (surface nets can leave specks
/// where two fields graze each other).
fn largest_component(mesh: &Mesh) -> Mesh {
    let n = mesh.positions.len();
    let mut parent: Vec<usize> = (0..n).collect();
    fn root(parent: &mut [usize], mut i: usize) -> usize {
        while parent[i] != i {
            parent[i] = parent[parent[i]];
            i = parent[i];
        }
        i
    }
    for t in mesh.indices.chunks_exact(3) {
        for (a, b) in [(t[0], t[1]), (t[1], t[2])] {
            let (ra, rb) = (root(&mut parent, a as usize), root(&mut parent, b as usize));
            parent[ra.max(rb)] = ra.min(rb);
        }
    }
    let mut count = vec![0usize; n];
    for t in mesh.indices.chunks_exact(3) {
        count[root(&mut parent, t[0] as usize)] += 1;
    }
    let biggest = (0..n)
        .max_by_key(|&i| (count[i], std::cmp::Reverse(i)))
        .unwrap_or(0);
    let indices: Vec<u32> = mesh
        .indices
        .chunks_exact(3)
        .filter(|t| root(&mut parent, t[0] as usize) == biggest)
        .flatten()
        .copied()
        .collect();
    compact(&mesh.positions, &indices)
}

/// Taubin's lambda-mu smoothing ("A signal processing approach to fair surface design",
/// SIGGRAPH 1995) over the uniform umbrella operator: `passes` pairs of a shrinking and an
/// inflating step, which smooth without the shrinkage of plain Laplacian smoothing.
fn taubin_smooth(mesh: &Mesh, passes: usize) -> Mesh {
    let neighbours = mesh.vertex_neighbours();
    let mut positions = mesh.positions.clone();
    for _ in 0..passes {
        for factor in [0.5f32, -0.53] {
            let previous = positions.clone();
            for (p, around) in positions.iter_mut().zip(&neighbours) {
                if around.is_empty() {
                    continue;
                }
                let mean = around.iter().map(|&j| previous[j as usize]).sum::<Vec3>()
                    / around.len() as f32;
                *p += (mean - *p) * factor;
            }
        }
    }
    Mesh::from_triangles(positions, mesh.indices.clone())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn smooth_min_is_min_away_from_the_blend_and_below_it_within() {
        assert_eq!(smooth_min(1.0, 5.0, 2.0), 1.0);
        assert!(smooth_min(1.0, 1.0, 2.0) < 1.0);
        assert!((smooth_min(1.0, 1.0, 2.0) - 0.5).abs() < 1e-6);
    }

    #[test]
    fn a_bone_field_offsets_a_cube_by_its_tissue() {
        let mesh = crate::remesh::tests::cube(10.0);
        let grid = Grid::around(Vec3::ZERO, Vec3::splat(10.0), 8.0, 0.5);
        // 2 mm of tissue on +z, 4 mm elsewhere.
        let (region, field) = bone_field(&grid, &mesh, 6.0, |u| if u.z > 0.9 { 2.0 } else { 4.0 });
        let at = |x: Vec3| {
            region
                .points()
                .zip(&field)
                .min_by(|a, b| {
                    grid.point(a.0)
                        .distance(x)
                        .total_cmp(&grid.point(b.0).distance(x))
                })
                .map(|(p, f)| (grid.point(p), *f))
                .unwrap()
        };
        let (p, f) = at(Vec3::new(5.0, 5.0, 13.0));
        assert!((f - (p.z - 10.0 - 2.0)).abs() < 1e-3, "{p} {f}");
        let (p, f) = at(Vec3::new(-3.0, 5.0, 5.0));
        assert!((f - (-p.x - 4.0)).abs() < 1e-3, "{p} {f}");
    }
}

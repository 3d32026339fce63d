//! Registers MyoHand's anatomical bone meshes onto a model's skeleton.
//!
//! The source is a right hand, the thesis's a left hand: every source point is first mirrored
//! (the triangles' winding flipped with it). One similarity (rotation, uniform scale,
//! translation) then fits the mirrored wrist and MCP joint centres onto the model's
//! (Umeyama), which orients the whole hand: palmar faces towards the flexor tendons, the radius
//! on the thumb side. Each long bone is then laid exactly onto its own joint ends
//! ([`BoneTarget`]) by the smallest rotation and a stretch along its axis, its girth kept from
//! the global fit; the carpals move as one group, fitted between the wrist centre and the
//! metacarpal bases. Source meshes with holes are rebuilt closed ([`rebuild_closed`]), and every
//! bone is decimated to its triangle budget ([`triangle_budget`]).

use anyhow::{Context, Result, anyhow};
use glam::{Affine3A, Mat3, Vec3};
use hand_model::{Mesh, Model};

use crate::decimate::decimate;
use crate::myohand::{ELBOW_BODY, MyoHand, WRIST_BODY, body_for, child_of};
use crate::register::{fit_similarity, segment_map};
use crate::remesh::rebuild_closed;
use crate::skeleton::{BoneRole, BoneTarget, Segment, bone_targets};

/// Triangles per phalanx.
pub const PHALANX_TRIANGLES: usize = 1200;
/// Triangles per metacarpal.
pub const METACARPAL_TRIANGLES: usize = 1600;
/// Triangles per carpal.
pub const CARPAL_TRIANGLES: usize = 800;
/// Triangles for the radius and for the ulna.
pub const FOREARM_TRIANGLES: usize = 2500;
/// Triangles for any other bone (a generated capsule has 704).
pub const OTHER_TRIANGLES: usize = 1000;

/// Grid points along a defective source mesh's longest side when it is rebuilt...
const REBUILD_SAMPLES: f32 = 48.0;
/// ... but no finer than this (mm) ...
const REBUILD_MIN_VOXEL: f32 = 0.2;
/// ... and no coarser (a third of the radius's thinnest part).
const REBUILD_MAX_VOXEL: f32 = 0.6;
/// Grid spacings tried, as multiples of the first, until the rebuilt surface decimates to its
/// budget closed (a finer grid resolves thin parts into pinches that decimation cannot keep
/// manifold).
const REBUILD_COARSENING: [f32; 5] = [1.0, 1.25, 1.5, 2.0, 2.5];

/// The most triangles a bone of `role` may have: the whole default skeleton stays under
/// 60 000 (14 phalanges, 5 metacarpals, 8 carpals, radius, ulna and the capsule sesamoid:
/// 41 704).
pub fn triangle_budget(role: BoneRole) -> usize {
    match role {
        BoneRole::Phalanx { .. } => PHALANX_TRIANGLES,
        BoneRole::Metacarpal { .. } => METACARPAL_TRIANGLES,
        BoneRole::Carpal { .. } => CARPAL_TRIANGLES,
        BoneRole::Radius | BoneRole::Ulna => FOREARM_TRIANGLES,
        BoneRole::Sesamoid => OTHER_TRIANGLES,
    }
}

/// One registered bone and how well it fitted.
#[derive(Clone, Debug)]
pub struct RegisteredBone {
    /// The mesh in the model's rest-pose coordinates (mm), closed and outward-facing.
    pub mesh: Mesh,
    /// The MyoHand body it came from.
    pub source: String,
    /// The map from MyoHand's tree (mm, unmirrored) to the model's rest pose that placed it:
    /// it carries the body's sites and joint axes over too.
    pub map: Affine3A,
    /// After the global fit, how far the bone's start and end lay from their targets (mm);
    /// for a carpal, the group fit's RMS residual (twice).
    pub residual_mm: [f32; 2],
    /// The rotation that then laid the bone onto its targets (degrees; 0 for a carpal).
    pub turn_deg: f32,
    /// The stretch along the bone's axis that then matched its length (1 for a carpal).
    pub stretch: f32,
    /// Whether the source mesh had holes and was rebuilt closed.
    pub rebuilt: bool,
    /// Meshoptimizer's relative error from decimation.
    pub decimation_error: f32,
}

/// The registration of a whole model.
#[derive(Clone, Debug)]
pub struct Registration {
    /// Per bone of the model, in bone order; `None` where the data set lacks the bone.
    pub bones: Vec<Option<RegisteredBone>>,
    /// RMS residual of the global fit (mm).
    pub global_rms_mm: f32,
    /// The global fit's scale (model mm per MyoHand mm).
    pub global_scale: f32,
}

/// Registers every bone of `model` that MyoHand has.
pub fn register(model: &Model, myo: &MyoHand) -> Result<Registration> {
    let targets = bone_targets(model).map_err(|e| anyhow!(e))?;
    let mirror = Affine3A::from_mat3(Mat3::from_diagonal(Vec3::new(-1.0, 1.0, 1.0)));
    let wrist = mirror.transform_point3(myo.origin(WRIST_BODY)?);
    let centre = targets
        .iter()
        .find(|t| matches!(t.role, BoneRole::Radius | BoneRole::Ulna))
        .map(|t| t.start)
        .ok_or(anyhow!(
            "the model has no radius or ulna to give the wrist centre"
        ))?;

    // Each bone's source mesh, read once.
    let meshes: Vec<Option<(String, Mesh)>> = targets
        .iter()
        .map(|t| {
            body_for(t.role)
                .map(|b| myo.mesh(&b).map(|m| (b, m)))
                .transpose()
        })
        .collect::<Result<_>>()?;
    // Source ends of every segment-mapped bone, mirrored.
    let ends: Vec<Option<[Vec3; 2]>> = targets
        .iter()
        .zip(&meshes)
        .map(|(t, mesh)| match mesh {
            Some((_, mesh)) if segment_role(t.role) => {
                source_ends(myo, t.role, mesh).map(|e| Some(e.map(|p| mirror.transform_point3(p))))
            }
            _ => Ok(None),
        })
        .collect::<Result<_>>()?;

    // The global fit: the wrist and the five MCP joint centres, which the rigid palm carries
    // in both models whatever their digits' rest poses (the thesis's rest pose curls the
    // fingers, MyoHand's straightens them).
    let (mut src, mut dst) = (vec![wrist], vec![centre]);
    for (t, e) in targets.iter().zip(&ends) {
        if let (BoneRole::Metacarpal { .. }, Some(e)) = (t.role, e) {
            src.push(e[1]);
            dst.push(t.end);
        }
    }
    let (global, global_rms_mm) = fit_similarity(&src, &dst);
    let global_scale = global.matrix3.determinant().cbrt();

    // The carpal group: wrist centre and metacarpal bases.
    let (mut src, mut dst) = (vec![wrist], vec![centre]);
    for (t, e) in targets.iter().zip(&ends) {
        if let (BoneRole::Metacarpal { .. }, Some(e)) = (t.role, e) {
            src.push(e[0]);
            dst.push(t.start);
        }
    }
    let (carpal_fit, carpal_rms) = fit_similarity(&src, &dst);

    let bones = targets
        .iter()
        .zip(&ends)
        .zip(meshes)
        .map(|((target, ends), mesh)| {
            let Some((body, mesh)) = mesh else {
                return Ok(None);
            };
            let placed = match ends {
                Some(ends) => place_segment(global, *ends, target),
                None => Placement {
                    map: carpal_fit,
                    residual_mm: [carpal_rms; 2],
                    turn_deg: 0.0,
                    stretch: 1.0,
                },
            };
            let map = placed.map * mirror;
            build_bone(&mesh, map, triangle_budget(target.role))
                .with_context(|| format!("MyoHand body {body}"))
                .map(|(mesh, rebuilt, decimation_error)| {
                    Some(RegisteredBone {
                        mesh,
                        source: body,
                        map,
                        residual_mm: placed.residual_mm,
                        turn_deg: placed.turn_deg,
                        stretch: placed.stretch,
                        rebuilt,
                        decimation_error,
                    })
                })
        })
        .collect::<Result<_>>()?;
    Ok(Registration {
        bones,
        global_rms_mm,
        global_scale,
    })
}

/// Whether bones of `role` are laid onto their own two ends (all but the carpals).
fn segment_role(role: BoneRole) -> bool {
    !matches!(role, BoneRole::Carpal { .. } | BoneRole::Sesamoid)
}

/// Where a bone goes: the map from mirrored source to model coordinates, and its fit.
struct Placement {
    map: Affine3A,
    residual_mm: [f32; 2],
    turn_deg: f32,
    stretch: f32,
}

/// The global fit, then the smallest correction that puts `ends` on the target's ends.
fn place_segment(global: Affine3A, ends: [Vec3; 2], target: &BoneTarget) -> Placement {
    let fitted = ends.map(|p| global.transform_point3(p));
    let to = [target.start, target.end];
    let axis = (fitted[1] - fitted[0]).normalize();
    Placement {
        map: segment_map(fitted, to) * global,
        residual_mm: [fitted[0].distance(to[0]), fitted[1].distance(to[1])],
        turn_deg: axis.angle_between(target.axis()).to_degrees(),
        stretch: target.length() / fitted[0].distance(fitted[1]),
    }
}

/// The two ends of the source bone of `role` (unmirrored MyoHand mm, its mesh `mesh`),
/// matching [`BoneTarget`]'s: joint centres where the body tree has them, the bone's own
/// extreme along its axis at a fingertip and at a metacarpal's base.
fn source_ends(myo: &MyoHand, role: BoneRole, mesh: &Mesh) -> Result<[Vec3; 2]> {
    let body = body_for(role).ok_or(anyhow!("MyoHand has no bone for {role:?}"))?;
    let origin = myo.origin(&body)?;
    let farthest = |from: Vec3, dir: Vec3| {
        let reach = mesh
            .positions
            .iter()
            .map(|v| (*v - from).dot(dir))
            .fold(0.0, f32::max);
        from + dir * reach
    };
    match role {
        BoneRole::Phalanx {
            digit,
            segment: Segment::Distal,
        } => {
            let parent = if digit == 0 {
                "proximal_thumb_r".to_owned()
            } else {
                format!("midph{}_r", digit + 1)
            };
            let dir = (origin - myo.origin(&parent)?).normalize();
            Ok([origin, farthest(origin, dir)])
        }
        BoneRole::Phalanx { .. } => {
            let child = child_of(&body).ok_or(anyhow!("no child of {body}"))?;
            Ok([origin, myo.origin(&child)?])
        }
        BoneRole::Metacarpal { .. } => {
            let child = child_of(&body).ok_or(anyhow!("no child of {body}"))?;
            let mcp = myo.origin(&child)?;
            let dir = (origin - mcp).normalize();
            Ok([farthest(mcp, dir), mcp])
        }
        BoneRole::Radius | BoneRole::Ulna => Ok([myo.origin(WRIST_BODY)?, myo.origin(ELBOW_BODY)?]),
        BoneRole::Carpal { .. } | BoneRole::Sesamoid => {
            Err(anyhow!("{role:?} has no segment of its own"))
        }
    }
}

/// `mesh` moved by `map` (winding flipped where it mirrors), closed if it was not, decimated
/// to `budget`; with whether it was rebuilt and the decimation error.
fn build_bone(mesh: &Mesh, map: Affine3A, budget: usize) -> Result<(Mesh, bool, f32)> {
    let positions = mesh
        .positions
        .iter()
        .map(|p| map.transform_point3(*p))
        .collect();
    let mut moved = Mesh::from_triangles(positions, mesh.indices.clone());
    if map.matrix3.determinant() < 0.0 {
        // A mirror turns the mesh inside out.
        moved.flip_winding();
    }
    let rebuilt = !moved.is_watertight();
    let (decimated, error) = if rebuilt {
        let (lo, hi) = hand_model::mesh::bounds(moved.positions.iter().copied());
        let fine =
            ((hi - lo).max_element() / REBUILD_SAMPLES).clamp(REBUILD_MIN_VOXEL, REBUILD_MAX_VOXEL);
        REBUILD_COARSENING
            .iter()
            .find_map(|k| {
                let closed = rebuild_closed(&moved, fine * k);
                closed
                    .is_watertight()
                    .then(|| decimate(&closed, budget))
                    .flatten()
            })
            .ok_or(anyhow!(
                "no rebuild from {fine:.2} mm grids up decimates to {budget} triangles closed"
            ))?
    } else {
        decimate(&moved, budget)
            .ok_or(anyhow!("no decimation to {budget} triangles stays closed"))?
    };
    if decimated.solid_properties().volume <= 0.0 {
        return Err(anyhow!("the registered mesh faces inward"));
    }
    Ok((decimated, rebuilt, error))
}

/// How deep each muscle control point lies inside the mesh of the bone it rides on:
/// `(muscle id, point index, bone name, depth mm)` for every point, deepest first.
pub fn control_point_depths(model: &Model, meshes: &[Mesh]) -> Vec<(String, usize, String, f32)> {
    let mut depths: Vec<_> = model
        .muscles
        .iter()
        .flat_map(|m| {
            m.points.iter().enumerate().map(move |(k, p)| {
                let depth = meshes[p.bone.index()].depth_of(p.rest);
                (m.id.clone(), k, model.bones[p.bone].name.clone(), depth)
            })
        })
        .collect();
    depths.sort_by(|a, b| b.3.total_cmp(&a.3));
    depths
}

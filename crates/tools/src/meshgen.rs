//! Generates a capsule mesh for a bone from the model's joints and muscle paths: the fallback
//! for bones the anatomical data set lacks (the thesis's sesamoid) and for user models.
//!
//! Each bone is a closed surface of revolution around
//! its long axis: a shaft with rounded heads at the joints for the long bones (phalanges,
//! metacarpals, radius and ulna), rounded blocks for the carpals and the sesamoid. Lengths
//! come from the joint positions; thicknesses from how far the muscle control points riding
//! on the bone lie from its axis (the tendons run over the bone's surface). Cross-sections are
//! elliptical, flatter in the dorsal-palmar direction, as phalanges and metacarpals are.

use glam::Vec3;
use hand_model::frame::HandFrame;
use hand_model::mesh::ring_strip_indices;
use hand_model::{BoneId, Mesh, Model};

use crate::skeleton::{BoneRole, BoneTarget, Segment};

/// Vertices around each ring of a bone mesh.
const AROUND: usize = 16;
/// Rings along each bone, poles included.
const ALONG: usize = 24;
/// Gap left at each joint between neighbouring bones (mm).
const JOINT_GAP: f32 = 1.0;
/// Dorsal-palmar thickness relative to the side-to-side width.
const FLATTEN: f32 = 0.8;

/// The shape of one bone.
#[derive(Clone, Copy, Debug)]
pub struct BoneShape {
    /// Start of the long axis (mm).
    pub start: Vec3,
    /// End of the long axis (mm).
    pub end: Vec3,
    /// The dorsal direction (for the flattened cross-section).
    pub dorsal: Vec3,
    /// Shaft radius (mm).
    pub shaft: f32,
    /// Head radius at the start and at the end (mm).
    pub heads: [f32; 2],
    /// Roundness of the ends: 2 for an ellipsoid, larger for a blunter, longer body.
    pub roundness: f32,
}

impl BoneShape {
    /// The closed, outward-facing triangle mesh of this shape.
    pub fn mesh(&self) -> Mesh {
        let axis = self.end - self.start;
        let along = axis.normalize();
        let dorsal = (self.dorsal - along * self.dorsal.dot(along)).normalize();
        // Rings run counter-clockwise about `along`: from `side` towards `dorsal`.
        let side = dorsal.cross(along);
        let mut positions = vec![self.start];
        for k in 1..ALONG - 1 {
            let u = (1.0 - (std::f32::consts::PI * k as f32 / (ALONG - 1) as f32).cos()) / 2.0;
            let radius = self.radius_at(u);
            let centre = self.start + axis * u;
            for i in 0..AROUND {
                let a = std::f32::consts::TAU * i as f32 / AROUND as f32;
                positions.push(centre + (side * a.cos() + dorsal * (a.sin() * FLATTEN)) * radius);
            }
        }
        positions.push(self.end);
        let last = (positions.len() - 1) as u32;
        let ring = |k: usize, i: usize| (1 + (k - 1) * AROUND + i % AROUND) as u32;
        let mut indices = Vec::new();
        for i in 0..AROUND {
            indices.extend([0, ring(1, i + 1), ring(1, i)]);
            indices.extend([last, ring(ALONG - 2, i), ring(ALONG - 2, i + 1)]);
        }
        ring_strip_indices(1, ALONG - 2, AROUND, &mut indices);
        Mesh::from_triangles(positions, indices)
    }

    fn radius_at(&self, u: f32) -> f32 {
        let p = self.roundness;
        let envelope = (1.0 - (2.0 * u - 1.0).abs().powf(p)).max(0.0).powf(1.0 / p);
        let bump = |d: f32| (-(d / 0.12) * (d / 0.12)).exp();
        let profile = self.shaft
            + (self.heads[0] - self.shaft) * bump(u)
            + (self.heads[1] - self.shaft) * bump(1.0 - u);
        profile * envelope
    }
}

/// The capsule shape of one bone from its target.
pub fn capsule(model: &Model, bone: BoneId, target: &BoneTarget, frame: &HandFrame) -> BoneShape {
    match target.role {
        BoneRole::Phalanx { segment, .. } => {
            let mut shape = long_bone(model, bone, target.start, target.end, frame.dorsal);
            if segment == Segment::Distal {
                shape.heads[1] = shape.shaft * 1.1; // the tuft of a distal phalanx is small
            }
            shape
        }
        BoneRole::Metacarpal { .. } => {
            long_bone(model, bone, target.start, target.end, frame.dorsal)
        }
        BoneRole::Carpal { slot } => carpal(slot, frame),
        BoneRole::Sesamoid => BoneShape {
            start: target.start,
            end: target.end,
            dorsal: frame.dorsal,
            shaft: 2.5,
            heads: [2.5, 2.5],
            roundness: 2.0,
        },
        BoneRole::Radius => forearm_bone(target.end, true, frame),
        BoneRole::Ulna => forearm_bone(target.end, false, frame),
    }
}

/// Median distance from the segment `a`-`b` of the control points riding on `bone`, or `None`.
fn tendon_clearance(model: &Model, bone: BoneId, a: Vec3, b: Vec3) -> Option<f32> {
    let dir = (b - a).normalize();
    let len = (b - a).length();
    let mut d: Vec<f32> = model
        .muscles
        .iter()
        .flat_map(|m| &m.points)
        .filter(|p| p.bone == bone)
        .filter_map(|p| {
            let s = (p.rest - a).dot(dir);
            (0.0..=len)
                .contains(&s)
                .then(|| (p.rest - a - dir * s).length())
        })
        .collect();
    d.sort_by(f32::total_cmp);
    d.get(d.len() / 2).copied()
}

/// A long bone from `a` to `b` whose thickness follows its tendons.
fn long_bone(model: &Model, bone: BoneId, a: Vec3, b: Vec3, dorsal: Vec3) -> BoneShape {
    let dir = (b - a).normalize();
    let (start, end) = (a + dir * JOINT_GAP, b - dir * JOINT_GAP);
    let length = (end - start).length();
    let clearance = tendon_clearance(model, bone, a, b).unwrap_or(0.18 * length);
    let shaft = (0.5 * clearance).clamp(1.5, 0.12 * length + 1.5);
    BoneShape {
        start,
        end,
        dorsal,
        shaft,
        heads: [shaft * 1.45, shaft * 1.3],
        roundness: 4.0,
    }
}

/// The carpals in two rows of four across the wrist, in the model's carpal order.
fn carpal(slot: usize, frame: &HandFrame) -> BoneShape {
    let (row, col) = (slot / 4 % 2, slot % 4);
    let across = [10.5, 3.5, -3.5, -10.5][col];
    let at = frame.centre + frame.long * (7.0 + 11.0 * row as f32) + frame.radial * across;
    BoneShape {
        start: at - frame.long * 5.0,
        end: at + frame.long * 5.0,
        dorsal: frame.dorsal,
        shaft: 4.2,
        heads: [4.2, 4.2],
        roundness: 2.5,
    }
}

/// Radius (thumb side) or ulna, from the elbow pivot of Table B.1 to the wrist.
fn forearm_bone(elbow: Vec3, radius: bool, frame: &HandFrame) -> BoneShape {
    let side = if radius { 1.0 } else { -1.0 };
    let distal = frame.centre - frame.long * 4.0 + frame.radial * (side * 9.0);
    let proximal =
        elbow + frame.radial * (side * 7.0) - frame.long * if radius { 0.0 } else { 15.0 };
    let (shaft, heads) = if radius {
        (5.0, [10.0, 6.5])
    } else {
        (4.5, [5.5, 8.5])
    };
    BoneShape {
        start: distal,
        end: proximal,
        dorsal: frame.dorsal,
        shaft,
        heads,
        roundness: 6.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn shapes_are_closed_solids_with_outward_normals() {
        let shape = BoneShape {
            start: Vec3::ZERO,
            end: Vec3::X * 30.0,
            dorsal: Vec3::Z,
            shaft: 3.0,
            heads: [4.0, 3.5],
            roundness: 4.0,
        };
        let mesh = shape.mesh();
        assert!(mesh.is_watertight());
        let solid = mesh.solid_properties();
        assert!(solid.volume > 0.0, "triangles face outward");
        // Between a thin and a fat cylinder of the same length.
        let pi = std::f32::consts::PI;
        assert!(
            solid.volume > pi * 2.0f32.powi(2) * 30.0 && solid.volume < pi * 4.0f32.powi(2) * 30.0
        );
        let centre = solid.centroid;
        let outward = mesh
            .positions
            .iter()
            .zip(&mesh.normals)
            .filter(|(p, n)| (**p - centre).dot(**n) > 0.0)
            .count();
        assert_eq!(outward, mesh.positions.len());
    }
}

//! Anatomical directions on each bone: along it, towards its back and towards its radial
//! side, for landmarks and for the signs of new hinge axes.

use glam::Vec3;
use hand_model::BoneId;

use super::Sources;
use crate::skeleton::{BoneRole, DIGITS};

/// Three orthonormal directions on a bone.
#[derive(Clone, Copy, Debug)]
pub struct BoneFrame {
    /// From the bone's proximal joint towards its distal one.
    pub long: Vec3,
    /// Towards the bone's extensor side.
    pub dorsal: Vec3,
    /// Towards its radial side; for the thumb, its lateral side, away from the index finger.
    pub radial: Vec3,
}

impl BoneFrame {
    /// The direction `l` along, `d` dorsal and `r` radial, normalised.
    pub fn towards(&self, [l, d, r]: [f32; 3]) -> Vec3 {
        (self.long * l + self.dorsal * d + self.radial * r).normalize()
    }
}

/// The frame of bone `bone`. A digit's bones take `dorsal` from their flexion axis (which is
/// dorsal x long), a metacarpal from its MCP's; carpals and the forearm take the hand's.
pub fn bone_frame(s: &Sources, bone: BoneId) -> BoneFrame {
    let hand = &s.hand;
    let target = &s.targets[bone.index()];
    let digit = match target.role {
        BoneRole::Phalanx { digit, .. } | BoneRole::Metacarpal { digit } => Some(digit),
        _ => None,
    };
    let Some(digit) = digit else {
        return BoneFrame {
            long: hand.long,
            dorsal: hand.dorsal,
            radial: hand.radial,
        };
    };
    let long = target.axis();
    let joint = match target.role {
        BoneRole::Metacarpal { .. } => s
            .thesis
            .joint(&format!("{}.mcp", DIGITS[digit]))
            .map(|(_, j)| j),
        _ => s.thesis.bodies[s.thesis.bones[bone].body].joints.last(),
    };
    let axis = joint.map_or(hand.radial, |j| j.axis);
    let dorsal = long.cross(axis).normalize();
    let radial = if digit == 0 {
        // The thumb's lateral side faces away from the index finger.
        let lateral = dorsal.cross(long).normalize();
        let away = s
            .thesis
            .joint("thumb.mcp")
            .zip(s.thesis.joint("index.mcp"))
            .map_or(hand.radial, |((_, t), (_, i))| t.position - i.position);
        if lateral.dot(away) >= 0.0 {
            lateral
        } else {
            -lateral
        }
    } else {
        let r = hand.radial - long * hand.radial.dot(long);
        (r - dorsal * r.dot(dorsal)).normalize()
    };
    BoneFrame {
        long,
        dorsal,
        radial,
    }
}

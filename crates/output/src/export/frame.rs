//! The frame both exports are written in: hand-centred and upright, as glTF and Blender
//! expect, instead of the thesis's model coordinates (which put the wrist 1.6 m from the
//! origin, the hand on its side).

use glam::{Mat3, Quat, Vec3};
use hand_model::Model;
use hand_model::frame::{HandFrame, MissingJoint};
use hand_model::pose::RigidTransform;

/// The export frame: the origin at the wrist centre (the first wrist joint's axis, where the
/// hand turns on the forearm), +Y along the hand from the wrist towards the middle finger's
/// knuckle, +Z out of the palm (the palm faces +Z), +X = Y x Z (towards the little finger for
/// the thesis's left hand: seen from +Z, the palm towards the viewer, its thumb is on the left). Lengths stay in millimetres here; each format scales them.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ExportFrame {
    /// Model coordinates to export coordinates.
    rotation: Quat,
    /// The wrist centre in model coordinates (mm).
    wrist: Vec3,
}

impl ExportFrame {
    /// The export frame of `model`, read off its wrist and knuckles ([`HandFrame`]).
    pub fn of(model: &Model) -> Result<Self, MissingJoint> {
        let hand = HandFrame::of(model)?;
        let (y, z) = (hand.long, -hand.dorsal);
        let x = y.cross(z);
        // The rows of the model-to-export rotation are the export axes in model coordinates.
        let rotation = Quat::from_mat3(&Mat3::from_cols(x, y, z).transpose()).normalize();
        Ok(Self {
            rotation,
            wrist: hand.centre,
        })
    }

    /// A point in model coordinates, in export coordinates (mm).
    pub fn point(&self, p: Vec3) -> Vec3 {
        self.rotation * (p - self.wrist)
    }

    /// A direction in model coordinates, in export coordinates.
    pub fn direction(&self, v: Vec3) -> Vec3 {
        self.rotation * v
    }

    /// A body's motion from rest (model coordinates), as the same motion in export
    /// coordinates: `point(motion.apply(p)) == export_motion.apply(point(p))`.
    pub fn motion(&self, motion: &RigidTransform) -> RigidTransform {
        RigidTransform {
            rotation: self.rotation(motion.rotation),
            translation: self.point(motion.apply(self.wrist)),
        }
    }

    /// A rotation in model coordinates, as the same rotation in export coordinates.
    pub fn rotation(&self, q: Quat) -> Quat {
        (self.rotation * q * self.rotation.inverse()).normalize()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_hand_stands_upright_at_the_origin_with_the_palm_to_plus_z() {
        let model = hand_model::thesis_model().unwrap();
        let frame = ExportFrame::of(&model).unwrap();
        let joint = |name: &str| frame.point(model.joint(name).unwrap().1.position);
        assert!(joint("wrist.flexion").length() < 1e-3);
        let knuckle = joint("middle.mcp");
        assert!(knuckle.y > 50.0 && knuckle.x.abs() < 1e-2 && knuckle.z.abs() < 1e-2);
        // A left hand seen palm first has its thumb on the left, -X.
        assert!(joint("index.mcp").x < joint("little.mcp").x - 30.0);
        // Flexion turns the fingers towards the palm, +Z.
        let mcp = model.joint("index.mcp").unwrap().1;
        let tip = model.joint("index.dip").unwrap().1.position;
        let flexed = RigidTransform::about_axis(mcp.position, mcp.axis, 0.5);
        let moved = frame.point(flexed.apply(tip)) - frame.point(tip);
        assert!(moved.z > 5.0, "{moved}");
    }

    #[test]
    fn motions_commute_with_the_change_of_frame() {
        let model = hand_model::thesis_model().unwrap();
        let frame = ExportFrame::of(&model).unwrap();
        let motion = RigidTransform::about_axis(
            Vec3::new(10.0, -40.0, 900.0),
            Vec3::new(0.3, 0.5, -0.8).normalize(),
            0.7,
        );
        let p = Vec3::new(-20.0, 15.0, 1700.0);
        let a = frame.point(motion.apply(p));
        let b = frame.motion(&motion).apply(frame.point(p));
        assert!(a.distance(b) < 1e-2, "{a} {b}");
    }
}

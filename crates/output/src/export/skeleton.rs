//! The skeleton both exports write: a joint per rigid body at its pivot, in the export frame.

use glam::{Quat, Vec3};
use hand_model::frame::MissingJoint;
use hand_model::pose::RigidTransform;
use hand_model::{BodyId, Model};

use super::ExportFrame;

/// The model's bodies as a skeleton of joints in the [`ExportFrame`]: each body's pivot (its
/// first joint's centre; the wrist centre, the export frame's origin, for the fixed root) and
/// parent.
pub struct Skeleton {
    /// The frame the pivots and motions are given in.
    pub frame: ExportFrame,
    /// Pivot per body (mm, export frame).
    pub pivots: Vec<Vec3>,
    /// Parent per body.
    pub parents: Vec<Option<usize>>,
    /// Name per body.
    pub names: Vec<String>,
}

impl Skeleton {
    /// The skeleton of `model`, or an error naming the joint its export frame needs.
    pub fn of(model: &Model) -> Result<Self, MissingJoint> {
        let frame = ExportFrame::of(model)?;
        Ok(Self {
            frame,
            pivots: model
                .bodies
                .iter()
                .map(|b| {
                    b.joints
                        .first()
                        .map_or(Vec3::ZERO, |j| frame.point(j.position))
                })
                .collect(),
            parents: model
                .bodies
                .iter()
                .map(|b| b.parent.map(BodyId::index))
                .collect(),
            names: model.bodies.iter().map(|b| b.name.clone()).collect(),
        })
    }

    /// Body `b`'s rest offset from its parent's pivot (from the origin for a root), mm.
    pub fn offset(&self, b: usize) -> Vec3 {
        self.pivots[b] - self.parents[b].map_or(Vec3::ZERO, |p| self.pivots[p])
    }

    /// Body `b`'s transform relative to its parent's, for bodies at `bodies` (motion from
    /// rest, model coordinates): the rotation, and the translation of its pivot in the
    /// parent's frame (mm), both in the export frame.
    pub fn local(&self, bodies: &[RigidTransform], b: usize) -> (Quat, Vec3) {
        let moved = |i: usize| self.frame.motion(&bodies[i]);
        let motion = moved(b);
        let origin = motion.apply(self.pivots[b]);
        match self.parents[b] {
            None => (motion.rotation, origin),
            Some(p) => {
                let parent = moved(p);
                let inverse = parent.rotation.inverse();
                (
                    (inverse * motion.rotation).normalize(),
                    inverse * (origin - parent.apply(self.pivots[p])),
                )
            }
        }
    }

    /// Body `b`'s children, in body order.
    pub fn children(&self, b: usize) -> Vec<usize> {
        (0..self.parents.len())
            .filter(|&c| self.parents[c] == Some(b))
            .collect()
    }

    /// The bodies with no parent.
    pub fn roots(&self) -> Vec<usize> {
        (0..self.parents.len())
            .filter(|&b| self.parents[b].is_none())
            .collect()
    }
}

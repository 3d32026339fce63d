//! The hand's anatomical directions, read off the model's wrist: for placing generated bones
//! and cameras.

use glam::Vec3;

use crate::model::Model;

/// The model lacks a joint that the hand's frame is read from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "the model has no joint `{0}`, which places the hand for cameras and generated bones (it needs wrist.flexion, middle.mcp, index.mcp and little.mcp)"
)]
pub struct MissingJoint(pub &'static str);

/// The wrist centre and three orthonormal anatomical directions.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HandFrame {
    /// The wrist centre (the first wrist joint's position), mm.
    pub centre: Vec3,
    /// From the wrist towards the middle finger's MCP.
    pub long: Vec3,
    /// Towards the back of the hand, where the extensors run.
    pub dorsal: Vec3,
    /// Towards the thumb side (from the little finger's MCP towards the index's).
    pub radial: Vec3,
}

impl HandFrame {
    /// The frame of `model`, or an error naming the joint it lacks.
    pub fn of(model: &Model) -> Result<Self, MissingJoint> {
        let joint =
            |name: &'static str| model.joint(name).map(|(_, j)| j).ok_or(MissingJoint(name));
        let flex = joint("wrist.flexion")?;
        let centre = flex.position;
        let long = (joint("middle.mcp")?.position - centre).normalize();
        // The flexion axis is dorsal x long, so dorsal = long x axis.
        let dorsal = long.cross(flex.axis).normalize();
        let radial = joint("index.mcp")?.position - joint("little.mcp")?.position;
        let radial = (radial - long * radial.dot(long) - dorsal * radial.dot(dorsal)).normalize();
        Ok(Self {
            centre,
            long,
            dorsal,
            radial,
        })
    }
}

//! What each bone of a model is and where its joint ends lie: the targets that both the
//! capsule generator and the anatomical registration build a bone mesh between.

use glam::Vec3;
use hand_model::frame::HandFrame;
use hand_model::{BodyId, Model};

use crate::anatomy::{DISTAL_FRACTION, THUMB_DISTAL_FRACTION};

/// The digits, thumb first, in radial-to-ulnar order.
pub const DIGITS: [&str; 5] = ["thumb", "index", "middle", "ring", "little"];

/// A phalanx's place along its digit.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Segment {
    /// The proximal phalanx.
    Proximal,
    /// The intermediate (middle) phalanx; the thumb has none.
    Intermediate,
    /// The distal phalanx, ending at the fingertip.
    Distal,
}

/// What a bone is, as far as its shape goes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BoneRole {
    /// A phalanx of digit `digit` (an index into [`DIGITS`]).
    Phalanx {
        /// Index into [`DIGITS`].
        digit: usize,
        /// Which phalanx.
        segment: Segment,
    },
    /// The metacarpal of digit `digit` (an index into [`DIGITS`]).
    Metacarpal {
        /// Index into [`DIGITS`].
        digit: usize,
    },
    /// The `slot`-th carpal in the model's bone order.
    Carpal {
        /// 0 for the model's first carpal, 1 for the next ...
        slot: usize,
    },
    /// The radius (thumb side of the forearm).
    Radius,
    /// The ulna (little-finger side of the forearm).
    Ulna,
    /// The thumb's sesamoid.
    Sesamoid,
}

/// A bone's role and the two ends of its long axis (mm, rest pose).
#[derive(Clone, Copy, Debug)]
pub struct BoneTarget {
    /// What the bone is.
    pub role: BoneRole,
    /// The proximal end: the joint centre it turns about (a phalanx), its base among the
    /// carpals (a metacarpal), the wrist centre (radius, ulna, carpals).
    pub start: Vec3,
    /// The distal end: the next joint's centre, the fingertip estimate (a distal phalanx), the
    /// MCP pivot (a metacarpal), the elbow (radius, ulna), the metacarpal bases' mean (carpals).
    pub end: Vec3,
}

impl BoneTarget {
    /// The unit vector from `start` to `end`.
    pub fn axis(&self) -> Vec3 {
        (self.end - self.start).normalize()
    }

    /// The distance from `start` to `end` (mm).
    pub fn length(&self) -> f32 {
        (self.end - self.start).length()
    }
}

/// Where a metacarpal's base lies on the line from the wrist centre to its MCP pivot: the
/// carpals fill the rest. About 30 % for the fingers and 35 % for the mobile thumb, which puts
/// the bases where the extensor and flexor control points cross the carpometacarpal joints.
fn metacarpal_base_fraction(digit: usize) -> f32 {
    if digit == 0 { 0.35 } else { 0.3 }
}

/// One target per bone of `model`, in bone order, or an error naming what the model lacks.
pub fn bone_targets(model: &Model) -> Result<Vec<BoneTarget>, String> {
    let frame = HandFrame::of(model).map_err(|e| e.to_string())?;
    let mcp = |digit: usize| {
        let name = format!("{}.mcp", DIGITS[digit]);
        model
            .joint(&name)
            .map(|(_, j)| j.position)
            .ok_or(format!("the model has no joint {name}"))
    };
    let base = |digit: usize| {
        mcp(digit).map(|m| frame.centre + (m - frame.centre) * metacarpal_base_fraction(digit))
    };
    // Table B.1 gives the fixed forearm's bones the elbow as their pivot.
    let root = model.body_ids().find(|&b| model.bodies[b].parent.is_none());
    let elbow = model
        .bones
        .iter()
        .find(|b| Some(b.body) == root)
        .map(|b| b.pivot)
        .ok_or("the model has no bone on its fixed root body")?;
    let mut carpals = 0;
    model
        .bones
        .iter()
        .map(|bone| {
            let part = bone.part.to_lowercase();
            let digit = DIGITS.iter().position(|d| part.contains(d));
            let role = if let Some(segment) = phalanx_segment(&part) {
                let digit = digit.ok_or(format!("phalanx of no digit: {}", bone.part))?;
                return phalanx(model, bone.body, digit, segment);
            } else if part.contains("metacarpal") {
                BoneRole::Metacarpal {
                    digit: digit.ok_or(format!("metacarpal of no digit: {}", bone.part))?,
                }
            } else if part.contains("carpal") {
                carpals += 1;
                BoneRole::Carpal { slot: carpals - 1 }
            } else if part.contains("sesamoid") {
                BoneRole::Sesamoid
            } else if part.contains("radius") {
                BoneRole::Radius
            } else if part.contains("ulna") {
                BoneRole::Ulna
            } else {
                return Err(format!(
                    "no shape rule for bone {} ({})",
                    bone.name, bone.part
                ));
            };
            let (start, end) = match role {
                BoneRole::Metacarpal { digit } => (base(digit)?, mcp(digit)?),
                BoneRole::Carpal { .. } => {
                    let bases = (0..DIGITS.len()).map(base).collect::<Result<Vec<_>, _>>()?;
                    let mean = bases.iter().sum::<Vec3>() / bases.len() as f32;
                    (frame.centre, mean)
                }
                BoneRole::Sesamoid => {
                    let at = mcp(0)? - frame.dorsal * 6.0 - frame.long * 3.0;
                    (at - frame.long * 3.0, at + frame.long * 3.0)
                }
                _ => (frame.centre, elbow),
            };
            Ok(BoneTarget { role, start, end })
        })
        .collect()
}

/// Which phalanx a bone's (lower-case) part names, if it names one: "Index : Proximal
/// Phalanx" is the index's proximal one.
fn phalanx_segment(part: &str) -> Option<Segment> {
    if !part.contains("phalanx") {
        return None;
    }
    [
        ("proximal", Segment::Proximal),
        ("intermediate", Segment::Intermediate),
        ("distal", Segment::Distal),
    ]
    .into_iter()
    .find(|(word, _)| part.contains(word))
    .map(|(_, segment)| segment)
}

/// A phalanx from its own pivot to its child's, or (the distal phalanx) to the fingertip
/// estimate.
fn phalanx(
    model: &Model,
    body: BodyId,
    digit: usize,
    segment: Segment,
) -> Result<BoneTarget, String> {
    let pivot = |b: BodyId| {
        model.bodies[b]
            .joints
            .first()
            .map(|j| j.position)
            .ok_or(format!("body {} has no joint", model.bodies[b].name))
    };
    let start = pivot(body)?;
    let end = match segment {
        Segment::Distal => {
            // Extend the previous segment as the model tool does.
            let parent = model.bodies[body]
                .parent
                .ok_or("a phalanx without parent")?;
            let fraction = if digit == 0 {
                THUMB_DISTAL_FRACTION
            } else {
                DISTAL_FRACTION
            };
            start + (start - pivot(parent)?) * fraction
        }
        _ => {
            let child = model
                .body_ids()
                .find(|&b| model.bodies[b].parent == Some(body))
                .ok_or(format!("phalanx {} has no child", model.bodies[body].name))?;
            pivot(child)?
        }
    };
    Ok(BoneTarget {
        role: BoneRole::Phalanx { digit, segment },
        start,
        end,
    })
}

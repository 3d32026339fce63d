//! `--bvh clip.bvh`: the clip's joint motion as a BVH skeleton (Biovision hierarchy), for
//! tools that want one: a joint per rigid body at its pivot, in the
//! [`ExportFrame`](super::ExportFrame) (the root, the fixed forearm, at the wrist centre,
//! the origin; +Y along the hand, the palm facing +Z) with offsets and the root's position in
//! metres (Blender imports them at their size with its default scale of 1); three rotation
//! channels each (Z, X, Y in degrees, applied in that order), six on the root, one frame per
//! simulated frame.

use std::fmt::Write as _;
use std::path::Path;

use anyhow::{Context, Result};
use glam::EulerRot;
use hand_model::Model;

use super::{Recording, Skeleton};
use crate::file::OutputFile;

/// A leaf body's end site lies this fraction of its own offset beyond its pivot: the fingertip
/// estimate the model tools use for a distal phalanx (0.8 of the intermediate phalanx).
const END_SITE_FRACTION: f32 = 0.8;

/// Metres per millimetre: offsets and positions are written in metres.
const M_PER_MM: f32 = 0.001;

/// Writes `recording` of `model` to `path` as BVH.
pub fn write(path: &Path, model: &Model, recording: &Recording) -> Result<()> {
    let skeleton = Skeleton::of(model).context("cannot export BVH")?;
    let mut text = String::from("HIERARCHY\n");
    let mut order = Vec::new();
    for root in skeleton.roots() {
        hierarchy(&skeleton, root, 0, &mut text, &mut order);
    }
    let _ = writeln!(text, "MOTION\nFrames: {}", recording.frames.len());
    let _ = writeln!(text, "Frame Time: {:.8}", 1.0 / recording.fps);
    for frame in &recording.frames {
        let mut values = Vec::new();
        for &b in &order {
            let (rotation, translation) = skeleton.local(&frame.bodies, b);
            if skeleton.parents[b].is_none() {
                values.extend((translation * M_PER_MM).to_array());
            }
            let (z, x, y) = rotation.to_euler(EulerRot::ZXY);
            values.extend([z, x, y].map(f32::to_degrees));
        }
        let line: Vec<String> = values.iter().map(|v| format!("{v:.6}")).collect();
        let _ = writeln!(text, "{}", line.join(" "));
    }
    let mut file = OutputFile::create(path)?;
    std::io::Write::write_all(file.writer(), text.as_bytes())
        .with_context(|| format!("cannot write {}", file.writing().display()))?;
    file.commit()
}

/// Writes body `b`'s joint and its children's, depth first, recording the channel order.
fn hierarchy(
    skeleton: &Skeleton,
    b: usize,
    depth: usize,
    text: &mut String,
    order: &mut Vec<usize>,
) {
    let indent = "  ".repeat(depth);
    let name = skeleton.names[b].replace('.', "_");
    let offset = skeleton.offset(b) * M_PER_MM;
    if skeleton.parents[b].is_none() {
        let _ = writeln!(text, "{indent}ROOT {name}\n{indent}{{");
        let _ = writeln!(
            text,
            "{indent}  OFFSET {:.6} {:.6} {:.6}",
            offset.x, offset.y, offset.z
        );
        let _ = writeln!(
            text,
            "{indent}  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation"
        );
    } else {
        let _ = writeln!(text, "{indent}JOINT {name}\n{indent}{{");
        let _ = writeln!(
            text,
            "{indent}  OFFSET {:.6} {:.6} {:.6}",
            offset.x, offset.y, offset.z
        );
        let _ = writeln!(text, "{indent}  CHANNELS 3 Zrotation Xrotation Yrotation");
    }
    order.push(b);
    let children = skeleton.children(b);
    for &c in &children {
        hierarchy(skeleton, c, depth + 1, text, order);
    }
    if children.is_empty() {
        let end = offset * END_SITE_FRACTION;
        let _ = writeln!(
            text,
            "{indent}  End Site\n{indent}  {{\n{indent}    OFFSET {:.6} {:.6} {:.6}\n{indent}  }}",
            end.x, end.y, end.z
        );
    }
    let _ = writeln!(text, "{indent}}}");
}

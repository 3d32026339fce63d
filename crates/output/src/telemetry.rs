//! Telemetry: one CSV row per frame with joint angles and muscle states.

use std::io::Write;
use std::path::Path;

use anyhow::Result;
use glam::Vec3;
use hand_model::{BodyId, Model};
use hand_sim::PoseSnapshot;

use crate::file::OutputFile;

/// A telemetry CSV being written.
pub struct Telemetry {
    file: OutputFile,
    /// Each body with a fingertip, and the tip's pulp at rest (model coordinates, mm).
    tips: Vec<(BodyId, Vec3)>,
    /// Scratch: one formatted row.
    line: Vec<u8>,
}

impl Telemetry {
    /// Starts `path` with the header: `frame`, `t`, `q.<joint>` (degrees, positive =
    /// flexion or radial deviation), then `l.<id>` (mm), `a.<id>`, `f.<id>` (N) per muscle,
    /// then `tip.<digit>.x`, `.y`, `.z` per fingertip the model gives (mm, model coordinates:
    /// the pulp of the distal phalanx), then, when the scene keys poses, `target.<joint>`
    /// (degrees).
    pub fn create(path: &Path, model: &Model, targets: bool) -> Result<Self> {
        let tips: Vec<(BodyId, Vec3)> = model
            .body_ids()
            .filter_map(|b| model.bodies[b].tip.map(|tip| (b, tip)))
            .collect();
        let mut line = Vec::new();
        write_header(&mut line, model, &tips, targets);
        let mut file = OutputFile::create(path)?;
        file.write_all(&line)?;
        Ok(Self { file, tips, line })
    }

    /// Writes the row of frame `frame`, with the frame's target angles (radians) when the
    /// scene keys poses.
    pub fn row(
        &mut self,
        frame: usize,
        snapshot: &PoseSnapshot,
        targets: Option<&[f32]>,
    ) -> Result<()> {
        self.line.clear();
        write_row(&mut self.line, frame, snapshot, &self.tips, targets);
        self.file.write_all(&self.line)
    }

    /// Completes the file (an uncommitted one is removed when dropped).
    pub fn commit(self) -> Result<()> {
        self.file.commit()
    }
}

/// The header line.
fn write_header(out: &mut Vec<u8>, model: &Model, tips: &[(BodyId, Vec3)], targets: bool) {
    // Writing into memory cannot fail.
    let _ = write!(out, "frame,t");
    for (_, j) in model.joints() {
        let _ = write!(out, ",q.{}", j.name);
    }
    for m in &model.muscles {
        let _ = write!(out, ",l.{id},a.{id},f.{id}", id = m.id);
    }
    for &(b, _) in tips {
        let digit = tip_name(&model.bodies[b].name);
        let _ = write!(out, ",tip.{digit}.x,tip.{digit}.y,tip.{digit}.z");
    }
    if targets {
        for (_, j) in model.joints() {
            let _ = write!(out, ",target.{}", j.name);
        }
    }
    let _ = writeln!(out);
}

/// The row of one frame.
fn write_row(
    out: &mut Vec<u8>,
    frame: usize,
    snapshot: &PoseSnapshot,
    tips: &[(BodyId, Vec3)],
    targets: Option<&[f32]>,
) {
    let _ = write!(out, "{frame},{:.6}", snapshot.time);
    for q in &snapshot.joint_angles {
        let _ = write!(out, ",{:.4}", q.to_degrees());
    }
    for m in &snapshot.muscles {
        let _ = write!(out, ",{:.4},{:.4},{:.4}", m.length, m.activation, m.tension);
    }
    for &(b, tip) in tips {
        let p = snapshot.body(b).apply(tip);
        let _ = write!(out, ",{:.3},{:.3},{:.3}", p.x, p.y, p.z);
    }
    // A joint the scene leaves free has no target: an empty cell.
    for q in targets.into_iter().flatten() {
        if q.is_nan() {
            out.push(b',');
        } else {
            let _ = write!(out, ",{:.4}", q.to_degrees());
        }
    }
    let _ = writeln!(out);
}

/// A fingertip's column name: its body's digit (`index` for `index.distal`), or the body's
/// whole name where it has no digit before a dot.
fn tip_name(body: &str) -> &str {
    body.split_once('.').map_or(body, |(digit, _)| digit)
}

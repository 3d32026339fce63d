//! Telemetry: one CSV row per frame with joint angles and muscle states.

use std::io::Write;
use std::path::Path;

use anyhow::Result;
use hand_model::Model;
use hand_sim::PoseSnapshot;

use crate::file::OutputFile;

/// A telemetry CSV being written.
pub struct Telemetry {
    file: OutputFile,
    /// Scratch: one formatted row.
    line: Vec<u8>,
}

impl Telemetry {
    /// Starts `path` with the header: `frame`, `t`, `q.<joint>` (degrees, positive =
    /// flexion or radial deviation), then `l.<id>` (mm), `a.<id>`, `f.<id>` (N) per muscle,
    /// then, when the scene keys poses, `target.<joint>` (degrees).
    pub fn create(path: &Path, model: &Model, targets: bool) -> Result<Self> {
        let mut line = Vec::new();
        write_header(&mut line, model, targets);
        let mut file = OutputFile::create(path)?;
        file.write_all(&line)?;
        Ok(Self { file, line })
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
        write_row(&mut self.line, frame, snapshot, targets);
        self.file.write_all(&self.line)
    }

    /// Completes the file (an uncommitted one is removed when dropped).
    pub fn commit(self) -> Result<()> {
        self.file.commit()
    }
}

/// The header line.
fn write_header(out: &mut Vec<u8>, model: &Model, targets: bool) {
    // Writing into memory cannot fail.
    let _ = write!(out, "frame,t");
    for (_, j) in model.joints() {
        let _ = write!(out, ",q.{}", j.name);
    }
    for m in &model.muscles {
        let _ = write!(out, ",l.{id},a.{id},f.{id}", id = m.id);
    }
    if targets {
        for (_, j) in model.joints() {
            let _ = write!(out, ",target.{}", j.name);
        }
    }
    let _ = writeln!(out);
}

/// The row of one frame.
fn write_row(out: &mut Vec<u8>, frame: usize, snapshot: &PoseSnapshot, targets: Option<&[f32]>) {
    let _ = write!(out, "{frame},{:.6}", snapshot.time);
    for q in &snapshot.joint_angles {
        let _ = write!(out, ",{:.4}", q.to_degrees());
    }
    for m in &snapshot.muscles {
        let _ = write!(out, ",{:.4},{:.4},{:.4}", m.length, m.activation, m.tension);
    }
    for q in targets.into_iter().flatten() {
        let _ = write!(out, ",{:.4}", q.to_degrees());
    }
    let _ = writeln!(out);
}

//! Telemetry: one CSV row per frame with joint angles and muscle states.

use std::io::Write;

use hand_model::Model;
use hand_sim::PoseSnapshot;

/// Writes the header: `frame`, `t`, `q.<joint>` (degrees, positive = flexion or radial
/// deviation), then `l.<id>` (mm), `a.<id>`, `f.<id>` (N) for each muscle.
pub fn write_header(out: &mut impl Write, model: &Model) -> std::io::Result<()> {
    write!(out, "frame,t")?;
    for (_, j) in model.joints() {
        write!(out, ",q.{}", j.name)?;
    }
    for m in &model.muscles {
        write!(out, ",l.{id},a.{id},f.{id}", id = m.id)?;
    }
    writeln!(out)
}

/// Writes the row of frame `frame`.
pub fn write_row(
    out: &mut impl Write,
    frame: usize,
    snapshot: &PoseSnapshot,
) -> std::io::Result<()> {
    write!(out, "{frame},{:.6}", snapshot.time)?;
    for q in &snapshot.joint_angles {
        write!(out, ",{:.4}", q.to_degrees())?;
    }
    for m in &snapshot.muscles {
        write!(out, ",{:.4},{:.4},{:.4}", m.length, m.activation, m.tension)?;
    }
    writeln!(out)
}

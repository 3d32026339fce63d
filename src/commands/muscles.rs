//! `hand-render muscles`: one line (or JSON object) per muscle.

use std::io::Write;

use anyhow::Result;
use hand_model::Model;
use serde::Serialize;

/// One muscle as `muscles --json` prints it.
#[derive(Serialize)]
struct MuscleRow<'a> {
    id: &'a str,
    /// The groups the muscle belongs to, comma-separated, in model order.
    group: String,
    points: usize,
    origin: &'a str,
    insertion: &'a str,
    rest_length: f32,
}

fn rows(model: &Model) -> Vec<MuscleRow<'_>> {
    model
        .muscles
        .iter()
        .zip(model.muscle_ids())
        .map(|(m, i)| MuscleRow {
            id: &m.id,
            group: model.groups_of(i).join(","),
            points: m.points.len(),
            origin: &model.bodies[m.origin_body()].name,
            insertion: &model.bodies[m.insertion_body()].name,
            rest_length: m.rest_length,
        })
        .collect()
}

/// Prints the muscle list to `out`.
pub fn run(model: &Model, json: bool, out: &mut impl Write) -> Result<()> {
    let rows = rows(model);
    if json {
        serde_json::to_writer_pretty(&mut *out, &rows)?;
        writeln!(out)?;
        return Ok(());
    }
    // Exactly one line per muscle, so `wc -l` and `grep` count muscles; the columns are
    // id, groups, control points, origin body, insertion body, rest length (mm).
    for r in rows {
        writeln!(
            out,
            "{:<13} {:<33} {:>6} {:<9} {:<19} {:>11.3}",
            r.id, r.group, r.points, r.origin, r.insertion, r.rest_length
        )?;
    }
    Ok(())
}

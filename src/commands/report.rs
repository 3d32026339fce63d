//! `hand-render report SCENE`: the thesis's Tables 5.1-5.6 beside the scene's own numbers:
//! each digit's and the wrist's muscles with their length at rest and at the scene's most
//! flexed and most extended frames (most radially and ulnarly deviated for the wrist).

use std::io::Write;
use std::path::Path;

use anyhow::{Context, Result, anyhow};
use hand_model::Model;

use crate::pipeline::plan::RunPlan;
use hand_model::thesis_tables::{Column, TABLES, ThesisTable};
use hand_scene::Scene;

/// Per frame: time (s), joint angles (radians), muscle lengths (mm).
type Frames = Vec<(f32, Vec<f32>, Vec<f32>)>;

/// Simulates the scene `scene_path` (whose text is `scene_text`) and prints the tables to
/// `out`.
pub fn run(scene_path: &Path, scene_text: &str, model: &Model, out: &mut impl Write) -> Result<()> {
    let scene = Scene::parse(scene_path, scene_text, model)?;
    let mut plan = RunPlan::new(&scene, model, model)?;
    let mut frames: Frames = Vec::new();
    for frame in 0..plan.frames {
        if frame > 0 {
            plan.sim.step_frame().map_err(|f| {
                anyhow!(
                    "{}: the simulation went unstable in frame {frame}: {}",
                    scene_path.display(),
                    f.what.describe(model)
                )
            })?;
        }
        let s = plan.sim.snapshot();
        frames.push((
            s.time,
            s.joint_angles.clone(),
            s.muscles.iter().map(|m| m.length).collect(),
        ));
    }
    writeln!(
        out,
        "Muscle lengths (mm) in {}: scene against thesis",
        scene_path.display()
    )?;
    for table in &TABLES {
        print_table(table, model, &frames, out)?;
    }
    Ok(())
}

/// The frame the column compares with (`None` for the rest pose), and a note of it.
fn column_frame(
    table: &ThesisTable,
    column: Column,
    model: &Model,
    frames: &Frames,
) -> Result<Option<usize>> {
    let joints: Vec<usize> = model
        .joints()
        .enumerate()
        .filter(|(_, (_, j))| j.name.starts_with(table.flexion))
        .map(|(i, _)| i)
        .collect();
    let abduction = model
        .joints()
        .position(|(_, j)| j.name == "wrist.abduction")
        .ok_or(anyhow!("the model has no joint wrist.abduction"))?;
    let measure = |f: &(f32, Vec<f32>, Vec<f32>)| -> f32 {
        match column {
            Column::Abduction | Column::Adduction => f.1[abduction],
            _ => joints.iter().map(|&j| f.1[j]).sum(),
        }
    };
    let by = |a: &&(f32, Vec<f32>, Vec<f32>), b: &&(f32, Vec<f32>, Vec<f32>)| {
        measure(a).total_cmp(&measure(b))
    };
    let pick = |largest: bool| {
        let it = frames.iter().enumerate();
        if largest {
            it.max_by(|a, b| by(&a.1, &b.1)).map(|(i, _)| i)
        } else {
            it.min_by(|a, b| by(&a.1, &b.1)).map(|(i, _)| i)
        }
    };
    Ok(match column {
        Column::AtRest => None,
        Column::FullyFlexed | Column::Abduction => pick(true),
        Column::FullyExtended | Column::Adduction => pick(false),
    })
}

fn print_table(
    table: &ThesisTable,
    model: &Model,
    frames: &Frames,
    out: &mut impl Write,
) -> Result<()> {
    writeln!(out, "\n{}", table.title)?;
    let picks: Vec<Option<usize>> = table
        .columns
        .iter()
        .map(|c| column_frame(table, *c, model, frames))
        .collect::<Result<_>>()?;
    let mut head = format!("{:<14}", "Muscle");
    let mut sub = format!("{:<14}", "");
    for c in table.columns {
        head.push_str(&format!("{:>22}", c.heading()));
        sub.push_str(&format!("{:>11}{:>11}", "scene", "thesis"));
    }
    writeln!(out, "{head}\n{sub}")?;
    for (id, thesis) in table.rows {
        let m = model
            .muscle(id)
            .with_context(|| format!("the model has no muscle {id} (of {})", table.title))?;
        let mut line = format!("{id:<14}");
        for (pick, value) in picks.iter().zip(thesis.iter()) {
            let scene = match pick {
                Some(f) => frames[*f].2[m.index()],
                None => model.muscles[m].rest_length,
            };
            line.push_str(&format!("{scene:>11.3}{value:>11.3}"));
        }
        writeln!(out, "{line}")?;
    }
    let notes: Vec<String> = table
        .columns
        .iter()
        .zip(&picks)
        .filter_map(|(c, p)| {
            p.map(|f| format!("{}: frame {f} (t = {:.3} s)", c.heading(), frames[f].0))
        })
        .collect();
    writeln!(out, "  scene columns at {}", notes.join("; "))?;
    Ok(())
}

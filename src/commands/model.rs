//! `hand-render model`: the rigid bodies and joints, for checking the model outside.

use std::io::Write;

use anyhow::Result;
use hand_model::mass::body_masses;
use hand_model::{BodyId, Model};
use serde::Serialize;

#[derive(Serialize)]
struct BodyRow<'a> {
    name: &'a str,
    parent: Option<&'a str>,
    bones: Vec<&'a str>,
    /// kg, from the meshes at bone density.
    mass: f32,
    /// mm, rest pose.
    centre_of_mass: [f32; 3],
}

#[derive(Serialize)]
struct JointRow<'a> {
    name: &'a str,
    body: &'a str,
    parent: &'a str,
    position: [f32; 3],
    axis: [f32; 3],
    range: [f32; 2],
    /// Pose tracking leaves it free unless a pose names it (written only when true).
    #[serde(skip_serializing_if = "std::ops::Not::not")]
    free_unless_posed: bool,
    /// The pose controller's weight on a degree off it (written only where the model sets it).
    #[serde(skip_serializing_if = "Option::is_none")]
    tracking_weight: Option<f32>,
}

#[derive(Serialize)]
struct ModelRow<'a> {
    name: &'a str,
    units: &'static str,
    dof: usize,
    bodies: Vec<BodyRow<'a>>,
    joints: Vec<JointRow<'a>>,
}

/// Prints the bodies and joints to `out`.
pub fn run(model: &Model, json: bool, out: &mut impl Write) -> Result<()> {
    let meshes = hand_model::load_meshes(model)?;
    let masses = body_masses(model, &meshes);
    let name_of = |b: Option<BodyId>| b.map(|b| model.bodies[b].name.as_str());
    let row = ModelRow {
        name: &model.name,
        units: "mm, kg, degrees",
        dof: model.dof(),
        bodies: model
            .bodies
            .iter()
            .zip(&masses)
            .map(|(b, m)| BodyRow {
                name: &b.name,
                parent: name_of(b.parent),
                bones: b
                    .bones
                    .iter()
                    .map(|&i| model.bones[i].name.as_str())
                    .collect(),
                mass: m.mass,
                centre_of_mass: m.centre.to_array(),
            })
            .collect(),
        joints: model
            .joints()
            .map(|(_, j)| JointRow {
                name: &j.name,
                body: &model.bodies[j.body].name,
                parent: name_of(model.bodies[j.body].parent).unwrap_or(""),
                position: j.position.to_array(),
                axis: j.axis.to_array(),
                range: j.range_deg,
                free_unless_posed: j.free_unless_posed,
                tracking_weight: j.tracking_weight,
            })
            .collect(),
    };
    if json {
        serde_json::to_writer_pretty(&mut *out, &row)?;
        writeln!(out)?;
        return Ok(());
    }
    writeln!(
        out,
        "{}: {} bodies, {} degrees of freedom",
        row.name,
        row.bodies.len(),
        row.dof
    )?;
    for b in &row.bodies {
        writeln!(
            out,
            "body {:<20} parent {:<20} {:>7.2} g  {} bones",
            b.name,
            b.parent.unwrap_or("-"),
            b.mass * 1000.0,
            b.bones.len()
        )?;
    }
    for j in &row.joints {
        let weight = j
            .tracking_weight
            .map_or(String::new(), |w| format!(", tracking weight {w}"));
        writeln!(
            out,
            "joint {:<16} {:<20} at [{:8.2} {:9.2} {:7.2}] axis [{:6.3} {:6.3} {:6.3}] range [{}, {}] deg{}{weight}",
            j.name,
            j.body,
            j.position[0],
            j.position[1],
            j.position[2],
            j.axis[0],
            j.axis[1],
            j.axis[2],
            j.range[0],
            j.range[1],
            if j.free_unless_posed {
                ", free unless posed"
            } else {
                ""
            }
        )?;
    }
    Ok(())
}

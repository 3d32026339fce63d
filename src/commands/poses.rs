//! `hand-render poses`: the named poses, and with `--check` how closely the muscles reach
//! each from rest.

use std::io::Write;

use anyhow::Result;
use hand_model::Model;
use hand_model::poses::PoseLibrary;
use hand_sim::{ControlParams, HandSim, PoseTargets, SimOptions, SimParams, TargetTrack, Timeline};

/// When the move to the pose ends (s from rest) and when the error is read (s).
const MOVE_END: f64 = 0.8;
const SETTLED: f64 = 2.0;

/// Prints one line per pose: its name and its joints (degrees), and with `check` the largest
/// steady-state error and the joint it is at.
pub fn run(model: &Model, check: bool, out: &mut impl Write) -> Result<()> {
    let library = PoseLibrary::built_in(model)?;
    let names: Vec<&str> = model.joints().map(|(_, j)| j.name.as_str()).collect();
    let meshes = if check {
        hand_model::load_meshes(model)?
    } else {
        Vec::new()
    };
    for pose in &library.poses {
        if !check {
            let joints: Vec<String> = names
                .iter()
                .zip(&pose.angles_deg)
                .filter(|(_, q)| **q != 0.0)
                .map(|(n, q)| format!("{n} {q}"))
                .collect();
            let joints = if joints.is_empty() {
                "every joint at rest".to_string()
            } else {
                joints.join(", ")
            };
            writeln!(out, "{}\t{joints}", pose.name)?;
            continue;
        }
        let reached = settle(model, &meshes, &pose.angles_deg)?;
        let (worst, at) = reached
            .iter()
            .zip(&pose.angles_deg)
            .zip(&names)
            .map(|((q, goal), n)| ((q - goal).abs(), *n))
            .fold((0.0f32, ""), |a, b| if b.0 > a.0 { b } else { a });
        let verdict = if worst < 5.0 { "ok" } else { "OUT OF REACH" };
        writeln!(
            out,
            "{}\tlargest steady-state error {worst:.1} degrees ({})\t{verdict}",
            pose.name,
            if at.is_empty() { "-" } else { at }
        )?;
    }
    for (name, why) in &library.unusable {
        writeln!(out, "{name}\tdoes not fit this model: {why}")?;
    }
    Ok(())
}

/// The joint angles (degrees) the controller holds `SETTLED` s after starting a move from
/// rest to `goal_deg`, wrist free.
fn settle(model: &Model, meshes: &[hand_model::Mesh], goal_deg: &[f32]) -> Result<Vec<f32>> {
    let mut sim = HandSim::new(
        model,
        meshes,
        &SimParams::default(),
        &SimOptions::default(),
        Timeline::new(model.muscles.len()),
    )?;
    let joints = goal_deg
        .iter()
        .map(|q| {
            Some(TargetTrack::minimum_jerk(vec![
                (0.0, 0.0),
                (MOVE_END, q.to_radians()),
            ]))
        })
        .collect();
    sim.track(PoseTargets { joints }, ControlParams::default())?;
    while sim.time() < SETTLED - 1e-9 {
        sim.step_frame()?;
    }
    Ok(sim
        .snapshot()
        .joint_angles
        .iter()
        .map(|q| q.to_degrees())
        .collect())
}

//! `hand-render poses`: the named poses, and with `--check` how closely the muscles reach
//! each from rest.

use std::io::Write;

use anyhow::Result;
use hand_model::Model;
use hand_model::poses::{NamedPose, PoseLibrary};
use hand_sim::{ControlParams, HandSim, PoseTargets, SimOptions, SimParams, Timeline};

/// When the move to the pose ends (s from rest) and when the error is read (s).
const MOVE_END: f64 = 0.8;
const SETTLED: f64 = 2.0;

/// Prints one line per pose: its name and its joints (degrees), and with `check` the largest
/// steady-state error and the joint it is at, with every other joint 5 degrees or more off.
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
        let reached = settle(model, &meshes, pose)?;
        let errors: Vec<(f32, &str)> = reached
            .iter()
            .zip(&pose.angles_deg)
            .zip(&names)
            .filter_map(|((q, goal), n)| Some(((q.as_ref()? - goal).abs(), *n)))
            .collect();
        writeln!(out, "{}", check_line(&pose.name, errors))?;
    }
    for (name, why) in &library.unusable {
        writeln!(
            out,
            "{name}\tdoes not fit the model `{}`: {why}",
            model.name
        )?;
    }
    Ok(())
}

/// The line `poses --check` prints for pose `name` from each joint's steady-state error
/// (degrees) and name: the largest and its joint, every other joint out of reach (5 degrees
/// or more), and the verdict.
fn check_line(name: &str, mut errors: Vec<(f32, &str)>) -> String {
    // Largest first; equal errors keep the model's joint order.
    errors.sort_by(|a, b| b.0.total_cmp(&a.0));
    let (worst, at) = match errors.first() {
        Some(&(e, joint)) if e > 0.0 => (e, joint),
        _ => (0.0, "-"),
    };
    let others: Vec<String> = errors
        .iter()
        .skip(1)
        .take_while(|(e, _)| *e >= OUT_OF_REACH_DEG)
        .map(|(e, n)| format!("{n} {e:.1}"))
        .collect();
    let others = if others.is_empty() {
        String::new()
    } else {
        format!("; also {}", others.join(", "))
    };
    let verdict = if worst < OUT_OF_REACH_DEG {
        "ok"
    } else {
        "OUT OF REACH"
    };
    format!("{name}\tlargest steady-state error {worst:.1} degrees ({at}{others})\t{verdict}")
}

/// The steady-state error at which a joint counts as out of the muscles' reach (degrees).
const OUT_OF_REACH_DEG: f32 = 5.0;

/// The joint angles (degrees) the controller holds `SETTLED` s after starting a move from
/// rest to `pose`, wrist free; `None` for a joint the pose leaves free (a
/// `free_unless_posed` joint it does not name).
fn settle(
    model: &Model,
    meshes: &[hand_model::Mesh],
    pose: &NamedPose,
) -> Result<Vec<Option<f32>>> {
    let mut sim = HandSim::new(
        model,
        meshes,
        &SimParams::default(),
        &SimOptions::default(),
        Timeline::new(model.muscles.len()),
    )?;
    let targets = PoseTargets::from_rest_to(model, pose, MOVE_END);
    let tracked: Vec<bool> = targets.joints.iter().map(Option::is_some).collect();
    sim.track(targets, ControlParams::default())?;
    while sim.time() < SETTLED - 1e-9 {
        sim.step_frame()?;
    }
    Ok(sim
        .snapshot()
        .joint_angles
        .iter()
        .zip(tracked)
        .map(|(q, tracked)| tracked.then(|| q.to_degrees()))
        .collect())
}

#[cfg(test)]
mod tests {
    use super::check_line;

    #[test]
    fn a_check_line_names_the_worst_joint_and_every_other_one_out_of_reach() {
        let line = check_line("fist", vec![(1.0, "a"), (9.3, "b"), (5.0, "c"), (4.9, "d")]);
        assert_eq!(
            line,
            "fist\tlargest steady-state error 9.3 degrees (b; also c 5.0)\tOUT OF REACH"
        );
        let line = check_line("rest", vec![(0.0, "a"), (0.0, "b")]);
        assert_eq!(line, "rest\tlargest steady-state error 0.0 degrees (-)\tok");
        let line = check_line("open", vec![(2.5, "a"), (0.4, "b")]);
        assert_eq!(line, "open\tlargest steady-state error 2.5 degrees (a)\tok");
    }
}

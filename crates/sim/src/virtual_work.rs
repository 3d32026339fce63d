//! Generalized joint torques of a muscle's pull, by virtual work.

use glam::Vec3;
use hand_model::pose::{body_transforms, joint_axes, muscle_points};
use hand_model::{Model, Muscle};

/// The generalized torque on every joint (in `Model::joints` order, N mm) of a muscle with
/// tension `tension` (N), at joint angles `angles` (rad): the sum over control points of the
/// point force `-T dL/dP` (the force the simulator applies) dotted with the point's velocity
/// per unit joint rate, `axis x (p - pivot)`, for every joint between the point's body and the
/// root. For a consistent model it equals `-T dL/dq`: tension times moment arm. Every point
/// is taken to ride its body rigidly, as the thesis model's do (a `share` or `pulley` point
/// moves otherwise: the simulator's own test of those is the controller's moment arms).
pub fn muscle_joint_torques(
    model: &Model,
    muscle: &Muscle,
    angles: &[f32],
    tension: f32,
) -> Vec<f32> {
    let transforms = body_transforms(model, angles);
    let mut points = Vec::new();
    muscle_points(muscle, &transforms, &mut points);
    let mut grad = vec![Vec3::ZERO; points.len()];
    muscle.path.length_and_gradient(&points, &mut grad);
    model
        .joints()
        .zip(joint_axes(model, angles))
        .map(|((_, joint), (pivot, axis))| {
            muscle
                .points
                .iter()
                .zip(points.iter().zip(&grad))
                .filter(|(cp, _)| model.is_ancestor(joint.body, cp.body))
                .map(|(_, (p, g))| (-tension * *g).dot(axis.cross(*p - pivot)))
                .sum()
        })
        .collect()
}

//! Kinematics: where bodies and control points are for given joint angles.

use glam::{Quat, Vec3};

use crate::model::{ControlPoint, Model, Muscle};

/// A rigid motion `p -> rotation * p + translation`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigidTransform {
    /// The rotation.
    pub rotation: Quat,
    /// The translation applied after rotating (mm).
    pub translation: Vec3,
}

impl RigidTransform {
    /// The identity motion.
    pub const IDENTITY: Self = Self {
        rotation: Quat::IDENTITY,
        translation: Vec3::ZERO,
    };

    /// A rotation by `angle` radians about the line through `point` along unit `axis`.
    pub fn about_axis(point: Vec3, axis: Vec3, angle: f32) -> Self {
        let rotation = Quat::from_axis_angle(axis, angle);
        Self {
            rotation,
            translation: point - rotation * point,
        }
    }

    /// Moves a point.
    pub fn apply(&self, p: Vec3) -> Vec3 {
        self.rotation * p + self.translation
    }

    /// The motion that undoes this one.
    pub fn inverse(&self) -> Self {
        let rotation = self.rotation.inverse();
        Self {
            rotation,
            translation: -(rotation * self.translation),
        }
    }

    /// `self` after `other`: the motion that applies `other` first.
    pub fn then_after(&self, other: &Self) -> Self {
        Self {
            rotation: self.rotation * other.rotation,
            translation: self.rotation * other.translation + self.translation,
        }
    }
}

/// Each body's motion away from the rest pose for the given joint angles (radians, in the
/// order of [`Model::joints`]). The root stays put.
pub fn body_transforms(model: &Model, angles: &[f32]) -> Vec<RigidTransform> {
    forward_kinematics(model, angles).0
}

/// Each joint's current pivot and unit axis for the given angles, in [`Model::joints`] order:
/// the rest-pose axis moved by everything before it (the parent body, and for the second wrist
/// axis the first).
pub fn joint_axes(model: &Model, angles: &[f32]) -> Vec<(Vec3, Vec3)> {
    forward_kinematics(model, angles).1
}

fn forward_kinematics(model: &Model, angles: &[f32]) -> (Vec<RigidTransform>, Vec<(Vec3, Vec3)>) {
    let mut bodies = Vec::with_capacity(model.bodies.len());
    let mut axes = Vec::with_capacity(angles.len());
    let mut next = 0;
    for body in &model.bodies {
        let mut t = body
            .parent
            .map_or(RigidTransform::IDENTITY, |p| bodies[p.index()]);
        for joint in &body.joints {
            let angle = angles.get(next).copied().unwrap_or(0.0);
            next += 1;
            axes.push((t.apply(joint.position), t.rotation * joint.axis));
            // Joint frames are defined in the rest pose, so a child's hinge is moved by the
            // parent's motion before it turns.
            t = t.then_after(&RigidTransform::about_axis(
                joint.position,
                joint.axis,
                angle,
            ));
        }
        bodies.push(t);
    }
    (bodies, axes)
}

/// The world positions of a muscle's control points with the bodies moved by `transforms`.
pub fn muscle_points(muscle: &Muscle, transforms: &[RigidTransform], out: &mut Vec<Vec3>) {
    out.clear();
    out.extend(muscle.points.iter().map(|p| point_position(p, transforms)));
}

/// Where a control point is when the bodies have moved by `transforms`: carried by its body,
/// or, with a [`Share`], turned through its share of the body's hinge angle about the hinge
/// and carried by the parent.
pub fn point_position(p: &ControlPoint, transforms: &[RigidTransform]) -> Vec3 {
    let own = &transforms[p.body.index()];
    if let Some(pulley) = p.pulley {
        let parent = &transforms[pulley.parent.index()];
        let relative = parent.inverse().then_after(own).rotation;
        return parent.apply(pulley_held(relative, pulley.pivot, pulley.along, p.rest));
    }
    let Some(share) = p.share else {
        return own.apply(p.rest);
    };
    let parent = &transforms[share.parent.index()];
    // The body's motion relative to its parent, a turn about the hinge through the pivot.
    let relative = parent.inverse().then_after(own).rotation;
    parent.apply(partial_turn(relative, share.fraction, share.pivot, p.rest))
}

/// Point `p` turned through `fraction` of the rotation `relative` about `pivot`: where a
/// shared control point lies in its parent's frame when its body has turned by `relative`.
pub fn partial_turn(relative: Quat, fraction: f32, pivot: Vec3, p: Vec3) -> Vec3 {
    pivot + Quat::IDENTITY.slerp(relative, fraction) * (p - pivot)
}

/// Where a pulley holds a tendon's point `p` (rest, in its parent's frame) once its body has
/// turned by `relative` about `pivot`. The tendon runs along the parent's bone through `p` in
/// the direction `along` and along its own bone on the same line turned: a point proximal of
/// the pivot at rest keeps to the parent's line and one distal of it to its own, each until
/// the joint flexes it past the corner where the two lines cross on the inside of the bend,
/// where it then stays. On the outside of the bend (the lines cross beyond the point) it keeps
/// to its line. Where the lines are skew (a hinge not square to the tendon) the corner slides
/// from one line's closest point to the other's as the point passes it, so that the point
/// moves continuously with the turn.
pub fn pulley_held(relative: Quat, pivot: Vec3, along: Vec3, p: Vec3) -> Vec3 {
    let turned = pivot + relative * (p - pivot);
    let on_parents_line = along.dot(p - pivot) <= 0.0;
    let turned_along = relative * along;
    // The closest points p + u along and turned + v turned_along of the two lines.
    let b = along.dot(turned_along);
    let denominator = 1.0 - b * b;
    let (u, v) = if denominator < 1e-8 {
        (0.0, 0.0)
    } else {
        let w = p - turned;
        let (d, e) = (along.dot(w), turned_along.dot(w));
        ((b * e - d) / denominator, (e - b * d) / denominator)
    };
    // Short of the crossing along its own line, the tendon runs on that line.
    match on_parents_line {
        true if u >= 0.0 => p,
        false if v <= 0.0 => turned,
        _ => {
            let on_parent = p + u * along;
            let on_own = turned + v * turned_along;
            // How far past the crossing it is on the parent's line against its own: 0 where
            // it meets the corner from the parent's side, 1 from its own.
            let gap = v - u;
            let towards_own = if gap > 1e-9 {
                (-u / gap).clamp(0.0, 1.0)
            } else {
                0.5
            };
            on_parent.lerp(on_own, towards_own)
        }
    }
}

/// A muscle's length at the given joint angles.
pub fn muscle_length(model: &Model, muscle: &Muscle, angles: &[f32]) -> f32 {
    let transforms = body_transforms(model, angles);
    let mut points = Vec::new();
    muscle_points(muscle, &transforms, &mut points);
    muscle.path.length(&points)
}

/// A muscle's moment arm `-dL/dq` (mm per radian) about the `joint`-th degree of freedom
/// (`Model::joints` order) at the given joint angles: central differences of its length,
/// 0.01 rad either side, so a positive arm turns the joint positively.
pub fn moment_arm(model: &Model, muscle: &Muscle, joint: usize, angles: &[f32]) -> f32 {
    const STEP: f32 = 1e-2;
    let mut q = angles.to_vec();
    q[joint] = angles[joint] + STEP;
    let plus = muscle_length(model, muscle, &q);
    q[joint] = angles[joint] - STEP;
    let minus = muscle_length(model, muscle, &q);
    -(plus - minus) / (2.0 * STEP)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rotation_about_a_pivot_keeps_the_pivot() {
        let pivot = Vec3::new(800.0, -1600.0, 100.0);
        let t = RigidTransform::about_axis(pivot, Vec3::Y, 0.7);
        assert!((t.apply(pivot) - pivot).length() < 1e-3);
        let p = pivot + Vec3::X * 10.0;
        assert!(((t.apply(p) - pivot).length() - 10.0).abs() < 1e-3);
    }

    #[test]
    fn composition_applies_right_first() {
        let a = RigidTransform::about_axis(Vec3::ZERO, Vec3::Z, 0.5);
        let b = RigidTransform::about_axis(Vec3::X, Vec3::Z, 0.3);
        let p = Vec3::new(2.0, 1.0, 0.0);
        assert!((a.then_after(&b).apply(p) - a.apply(b.apply(p))).length() < 1e-5);
    }

    /// A flexor 8.75 mm palmar (-y) of a hinge at the origin, running along +x, its distal
    /// bone flexed by `degrees` (towards -y; negative: extended).
    fn held(x: f32, degrees: f32) -> Vec3 {
        let relative = Quat::from_rotation_z(-degrees.to_radians());
        pulley_held(relative, Vec3::ZERO, Vec3::X, Vec3::new(x, -8.75, 0.0))
    }

    #[test]
    fn a_pulley_bends_a_flexed_tendon_at_the_corner_of_its_two_lines() {
        // At 90 degrees the lines y = -8.75 and x = -8.75 meet at (-8.75, -8.75).
        let corner = Vec3::new(-8.75, -8.75, 0.0);
        for x in [-2.0, 3.0, 8.0] {
            assert!(
                held(x, 90.0).distance(corner) < 1e-3,
                "{x}: {}",
                held(x, 90.0)
            );
        }
        // Short of the corner, a point keeps to its own bone's line.
        assert!(held(-12.0, 90.0).distance(Vec3::new(-12.0, -8.75, 0.0)) < 1e-3);
        assert!(held(12.0, 90.0).distance(Vec3::new(-8.75, -12.0, 0.0)) < 1e-3);
        // At rest every point is where it was written.
        assert!(held(3.0, 0.0).distance(Vec3::new(3.0, -8.75, 0.0)) < 1e-6);
    }

    #[test]
    fn on_the_outside_of_the_bend_a_pulley_s_point_rides_its_own_bone() {
        let extension = Quat::from_rotation_z(40f32.to_radians());
        assert!(held(-2.0, -40.0).distance(Vec3::new(-2.0, -8.75, 0.0)) < 1e-4);
        let turned = extension * Vec3::new(3.0, -8.75, 0.0);
        assert!(held(3.0, -40.0).distance(turned) < 1e-4);
    }

    #[test]
    fn a_pulley_s_point_moves_continuously_through_the_range_even_on_a_skew_hinge() {
        // The tendon 17 degrees off square to the hinge, so that its two lines are skew.
        let along = Vec3::new(1.0, 0.0, 0.3).normalize();
        for x in [-5.0f32, -1.0, 1.0, 5.0] {
            let p = Vec3::new(x, -8.75, 0.0);
            let at = |degrees: f32| {
                let relative = Quat::from_rotation_z(-degrees.to_radians());
                pulley_held(relative, Vec3::ZERO, along, p)
            };
            let mut last = at(-45.0);
            for step in 1..=290 {
                let now = at(-45.0 + 0.5 * step as f32);
                // 0.5 degrees at up to 20 mm from the axis moves a point 0.17 mm.
                assert!(now.distance(last) < 0.25, "{x} at {step}: {last} to {now}");
                last = now;
            }
        }
    }
}

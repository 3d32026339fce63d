//! A pulley's control point in the simulator (see [`hand_model::Pulley`]): where it lies, and
//! how it moves as its body turns against its parent, which its pull and its rate need.

use glam::{Quat, Vec3};
use hand_model::BodyId;
use hand_model::pose::pulley_held;
use rapier3d::prelude::RigidBody;

/// The relative turn (rad) either side of the current one over which the point's motion is
/// differenced.
const TURN_STEP: f32 = 1e-3;

/// A pulley's point, in its parent's local frame.
pub(super) struct PulleyPoint {
    /// The parent body (`None` when it is the fixed root).
    pub(super) parent: Option<BodyId>,
    /// The point at rest, a point of the hinges' axes, and the tendon's direction.
    local: Vec3,
    pivot: Vec3,
    along: Vec3,
}

/// Where a pulley's point is (sim frame) and how it moves, beyond its parent's carrying it,
/// per unit turn of its body against the parent about each of the sim frame's axes
/// (`motion[i]`: mm per radian about axis `i`).
pub(super) struct PulleyPlace {
    pub(super) position: Vec3,
    pub(super) motion: [Vec3; 3],
}

impl PulleyPoint {
    /// The point at `local`, the axis point `pivot` and the tendon's direction `along` (all in
    /// the parent's local frame, whose axes are the rest pose's).
    pub(super) fn new(parent: Option<BodyId>, local: Vec3, pivot: Vec3, along: Vec3) -> Self {
        Self {
            parent,
            local,
            pivot,
            along,
        }
    }

    /// Where the point is with its parent at `parent` (`None`: the fixed root) and its own
    /// body turned by `own_rotation`.
    pub(super) fn place(&self, parent: Option<&RigidBody>, own_rotation: Quat) -> PulleyPlace {
        let parent_rotation = parent.map_or(Quat::IDENTITY, |rb| rb.position().rotation);
        let relative = parent_rotation.inverse() * own_rotation;
        let to_sim = |p: Vec3| parent.map_or(p, |rb| rb.position().transform_point(p));
        let held = |relative: Quat| pulley_held(relative, self.pivot, self.along, self.local);
        let motion = std::array::from_fn(|i| {
            // A turn about sim axis i, seen in the parent's frame.
            let axis = parent_rotation.inverse() * Vec3::AXES[i];
            let turn = |angle: f32| held(Quat::from_scaled_axis(axis * angle) * relative);
            parent_rotation * (turn(TURN_STEP) - turn(-TURN_STEP)) / (2.0 * TURN_STEP)
        });
        PulleyPlace {
            position: to_sim(held(relative)),
            motion,
        }
    }
}

/// The point's velocity beyond its parent's carrying it, for a relative angular velocity
/// `turn_rate` of its body against the parent (rad/s, sim frame).
pub(super) fn sliding_velocity(motion: &[Vec3; 3], turn_rate: Vec3) -> Vec3 {
    motion[0] * turn_rate.x + motion[1] * turn_rate.y + motion[2] * turn_rate.z
}

/// The torque (sim frame) on the point's body, and its opposite on the parent, that does the
/// work of `force` at the point as it slides: `sum_i e_i (motion_i . force)`.
pub(super) fn sliding_torque(motion: &[Vec3; 3], force: Vec3) -> Vec3 {
    Vec3::new(
        motion[0].dot(force),
        motion[1].dot(force),
        motion[2].dot(force),
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_sliding_torque_does_the_sliding_forces_work() {
        let motion = [
            Vec3::new(1.0, 2.0, 0.5),
            Vec3::new(-0.3, 0.0, 4.0),
            Vec3::new(0.7, -1.0, 2.0),
        ];
        let (force, rate) = (Vec3::new(0.2, -3.0, 1.5), Vec3::new(0.4, 0.1, -0.9));
        let by_force = force.dot(sliding_velocity(&motion, rate));
        let by_torque = sliding_torque(&motion, force).dot(rate);
        assert!(
            (by_force - by_torque).abs() < 1e-5,
            "{by_force} {by_torque}"
        );
    }
}

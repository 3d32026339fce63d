//! Pose tracking inside the simulator: each physics step, the controller's inputs are read
//! off the multibody (angles, rates, moment arms, muscle force capacities, gravity) and the
//! activations it chooses are written back before the muscles pull.

use glam::{Quat, Vec3};
use hand_model::{JointId, MuscleId};

use super::pulley::sliding_velocity;
use super::{Carrier, HandSim};
use crate::control::{BoxQp, ControlParams};
use crate::targets::PoseTargets;
use crate::world::NEWTON;
use crate::{SimError, SimErrorKind};

/// The controller's state and scratch.
pub(super) struct Tracking {
    targets: PoseTargets,
    params: ControlParams,
    /// The muscles the controller drives (the timeline drives the others).
    controlled: Vec<MuscleId>,
    /// The hinges with a target that are free to move.
    tracked: Vec<JointId>,
    /// Per tracked hinge, the muscles whose path it bends: every other muscle's moment arm
    /// about it is zero.
    crossing: Vec<Vec<Crossing>>,
    /// The free hinges without a target about which the controller's muscles are to add no
    /// torque ([`PoseTargets::undisturbed`]), with the muscles whose path each bends.
    undisturbed: Vec<(JointId, Vec<Crossing>)>,
    /// Scratch: each muscle's active and passive force at full activation this step.
    capacity: Vec<(f32, f32)>,
    /// The activation chosen for each controlled muscle in the current step.
    pub(super) command: Vec<f32>,
    /// The excitation that moves each controlled muscle's activation towards its command
    /// (equal to the command without activation dynamics).
    pub(super) excitation: Vec<f32>,
    /// Scratch: the least-squares system, rows per tracked hinge.
    a: Vec<f32>,
    b: Vec<f32>,
    qp: BoxQp,
}

/// A muscle whose path a hinge bends, with the share of the hinge's turn each of its control
/// points turns through, and whether the hinge slides it through a pulley (fixed by the
/// model: found once, when tracking starts).
struct Crossing {
    muscle: MuscleId,
    shares: Vec<f32>,
    slides: Vec<bool>,
}

impl Tracking {
    /// The muscles the controller drives, in model order.
    pub(super) fn controlled(&self) -> &[MuscleId] {
        &self.controlled
    }
}

impl HandSim {
    /// Drives every muscle the timeline leaves alone so that the joints follow `targets`
    /// (one entry per joint, `Model::joints` order); locked joints stay locked. The
    /// activations at the current time are set at once, so the first frame shows them.
    pub fn track(&mut self, targets: PoseTargets, params: ControlParams) -> Result<(), SimError> {
        if targets.joints.len() != self.hinges.len() {
            return Err(SimError::new(
                SimErrorKind::Timeline,
                format!(
                    "the targets name {} joints, the model has {}",
                    targets.joints.len(),
                    self.hinges.len()
                ),
            ));
        }
        let controlled: Vec<MuscleId> = MuscleId::all(self.muscles.len())
            .filter(|&m| !self.timeline.drives(m))
            .collect();
        let tracked: Vec<JointId> = JointId::all(self.hinges.len())
            .filter(|&h| {
                targets.joints[h.index()].is_some() && !self.hinges[h.index()].readout.locked
            })
            .collect();
        let crossing = tracked.iter().map(|&h| self.crossing(h)).collect();
        let undisturbed = JointId::all(self.hinges.len())
            .filter(|&h| {
                targets.undisturbed
                    && targets.joints[h.index()].is_none()
                    && !self.hinges[h.index()].readout.locked
            })
            .map(|h| (h, self.crossing(h)))
            .collect();
        let count = controlled.len();
        self.tracking = Some(Tracking {
            targets,
            params,
            controlled,
            tracked,
            crossing,
            undisturbed,
            capacity: Vec::new(),
            command: vec![0.0; count],
            excitation: vec![0.0; count],
            a: Vec::new(),
            b: Vec::new(),
            qp: BoxQp::default(),
        });
        let dt = self.world.params.dt;
        self.control(self.time(), dt);
        if let Some(t) = &self.tracking {
            for (&m, &a) in t.controlled.iter().zip(&t.command) {
                self.activation.set(m, a);
            }
        }
        self.pull_muscles();
        Ok(())
    }

    /// The target angle of every joint at the current time (radians; `None` when the
    /// scene tracks no poses, NaN for a joint without a target).
    pub fn target_angles(&self) -> Option<Vec<f32>> {
        let t = self.tracking.as_ref()?;
        let now = self.time();
        Some(
            t.targets
                .joints
                .iter()
                .map(|track| track.as_ref().map_or(f32::NAN, |tr| tr.at(now).angle))
                .collect(),
        )
    }

    /// Chooses the controlled muscles' activations for the step starting at `now`, from
    /// the pose and muscle paths measured there; they take effect at once without
    /// activation dynamics, through the excitation with them.
    pub(super) fn control(&mut self, now: f64, dt: f32) {
        let Some(mut t) = self.tracking.take() else {
            return;
        };
        let n = t.controlled.len();
        t.a.clear();
        t.b.clear();
        t.capacity.clear();
        t.capacity.extend(
            self.muscles
                .iter()
                .zip(&self.scratch.paths)
                .map(|(drive, path)| {
                    let c = drive.hill.tension(1.0, path.length, path.rate);
                    (c.active, c.passive)
                }),
        );
        let w = t.params.frequency;
        for (&h, crossing) in t.tracked.iter().zip(&t.crossing) {
            let hinge = &self.hinges[h.index()].readout;
            let (pivot, axis) = self.hinge_line(h);
            let (parent, child) = (
                &self.world.bodies[hinge.parent],
                &self.world.bodies[hinge.child],
            );
            let q = self.hinges[h.index()].angle;
            let rate = (child.angvel() - parent.angvel()).dot(axis);
            let target = t.targets.joints[h.index()]
                .as_ref()
                .expect("tracked hinges have targets")
                .at(now);
            // Critically damped tracking about the target's own motion.
            let acceleration = target.acceleration
                + 2.0 * w * (target.velocity - rate)
                + w * w * (target.angle - q);
            let (k, d) = (hinge.stiffness, hinge.damping);
            let gravity = self.gravity_torque(h, pivot, axis);
            let inertia = self.hinges[h.index()].inertia;
            // The torque that gives this acceleration over one backward-Euler step of the
            // joint's implicit spring and damper (rapier units), then in N mm.
            let torque =
                ((inertia + d * dt + k * dt * dt) * acceleration + k * (q + dt * rate) + d * rate
                    - gravity)
                    / NEWTON;
            let scale = self.row_scale(h);
            let mut fixed = 0.0;
            let row_start = t.a.len();
            t.a.resize(row_start + n, 0.0);
            for c in crossing {
                let (m, arm) = (c.muscle, self.moment_arm(c, pivot, axis));
                match t.controlled.binary_search(&m) {
                    Ok(k) => {
                        let (active, passive) = t.capacity[m.index()];
                        fixed += arm * passive;
                        t.a[row_start + k] = arm * active / scale;
                    }
                    Err(_) => fixed += arm * self.muscles[m.index()].state.tension,
                }
            }
            t.b.push((torque - fixed) / scale);
        }
        // Rows asking the controller's activations for no torque about the undisturbed hinges,
        // in the same units: the deflection that torque would give against the joint's spring.
        for (h, crossing) in &t.undisturbed {
            let (pivot, axis) = self.hinge_line(*h);
            let scale = self.row_scale(*h);
            let row_start = t.a.len();
            t.a.resize(row_start + n, 0.0);
            for c in crossing {
                if let Ok(k) = t.controlled.binary_search(&c.muscle) {
                    let arm = self.moment_arm(c, pivot, axis);
                    t.a[row_start + k] = arm * t.capacity[c.muscle.index()].0 / scale;
                }
            }
            t.b.push(0.0);
        }
        if !t.tracked.is_empty() {
            t.qp.solve(
                &t.a,
                &t.b,
                t.params.activation_weight,
                t.params.iterations,
                &mut t.command,
            );
        }
        for (k, &m) in t.controlled.iter().enumerate() {
            t.excitation[k] = self.activation.excitation_towards(m, t.command[k], dt);
            if !self.activation.has_dynamics() {
                self.activation.set(m, t.command[k]);
            }
        }
        self.tracking = Some(t);
    }

    /// The muscles whose path hinge `h` bends: its control points do not all turn through the
    /// same share of the hinge's angle (a path it turns rigidly, or not at all, keeps its
    /// length), or it slides one through a pulley.
    fn crossing(&self, h: JointId) -> Vec<Crossing> {
        MuscleId::all(self.muscles.len())
            .map(|m| {
                let points = 0..self.muscles[m.index()].bodies.len();
                Crossing {
                    muscle: m,
                    shares: points
                        .clone()
                        .map(|k| self.share_of_turn(m, k, h))
                        .collect(),
                    slides: points.map(|k| self.slides(m, k, h)).collect(),
                }
            })
            .filter(|c| c.shares.iter().any(|&s| s != c.shares[0]) || c.slides.contains(&true))
            .collect()
    }

    /// Whether hinge `h` turns the body of muscle `m`'s control point `k` against the parent
    /// whose pulley holds the point.
    fn slides(&self, m: MuscleId, k: usize, h: JointId) -> bool {
        let moves = &self.hinges[h.index()].moves;
        let drive = &self.muscles[m.index()];
        let moved = |b: Option<hand_model::BodyId>| b.is_some_and(|b| moves[b.index()]);
        match &drive.carriers[k] {
            Carrier::Pulley(p) => moved(drive.bodies[k]) && !moved(p.parent),
            Carrier::Body | Carrier::Shared(_) => false,
        }
    }

    /// The share of hinge `h`'s turn that muscle `m`'s control point `k` turns through: the
    /// share its carriers give it, for each carrier the hinge moves.
    fn share_of_turn(&self, m: MuscleId, k: usize, h: JointId) -> f32 {
        let moves = &self.hinges[h.index()].moves;
        let drive = &self.muscles[m.index()];
        let part = |b: Option<hand_model::BodyId>, share: f32| {
            if b.is_some_and(|b| moves[b.index()]) {
                share
            } else {
                0.0
            }
        };
        match &drive.carriers[k] {
            Carrier::Body => part(drive.bodies[k], 1.0),
            Carrier::Shared(s) => {
                part(drive.bodies[k], s.fraction) + part(s.parent, 1.0 - s.fraction)
            }
            // Carried by the parent; how the hinge slides it is `slides`.
            Carrier::Pulley(p) => part(p.parent, 1.0),
        }
    }

    /// The crossing muscle's moment arm about the hinge through `pivot` along `axis` at the
    /// measured pose (mm, `-dL/dq`).
    fn moment_arm(&self, c: &Crossing, pivot: Vec3, axis: Vec3) -> f32 {
        let path = &self.scratch.paths[c.muscle.index()];
        let mut sum = 0.0;
        for (k, ((p, g), &share)) in path
            .points
            .iter()
            .zip(&path.grad)
            .zip(&c.shares)
            .enumerate()
        {
            if share != 0.0 {
                sum += share * g.dot(axis.cross(*p - pivot));
            }
            if c.slides[k] {
                sum += g.dot(sliding_velocity(&path.sliding[k], axis));
            }
        }
        -sum
    }

    /// The unit of hinge `h`'s rows: the torque (N mm) that deflects it a radian against its
    /// spring, over its tracking weight (1 unless its model says), so a row's residual is a
    /// weighted angle.
    fn row_scale(&self, h: JointId) -> f32 {
        let hinge = &self.hinges[h.index()];
        hinge.readout.stiffness / NEWTON / hinge.tracking_weight
    }

    /// A point on hinge `h`'s axis and the axis, at the measured pose (sim frame).
    fn hinge_line(&self, h: JointId) -> (Vec3, Vec3) {
        let hinge = &self.hinges[h.index()].readout;
        let rotation: Quat = self.world.bodies[hinge.parent].position().rotation;
        let pivot = self.world.bodies[hinge.child]
            .position()
            .transform_point(hinge.anchor);
        (pivot, rotation * hinge.axis)
    }

    /// Gravity's torque about hinge `h` on everything the hinge moves (rapier units).
    fn gravity_torque(&self, h: JointId, pivot: Vec3, axis: Vec3) -> f32 {
        let g = self.world.gravity();
        if g == Vec3::ZERO {
            return 0.0;
        }
        self.handles
            .iter()
            .zip(&self.hinges[h.index()].moves)
            .filter(|(_, moved)| **moved)
            .map(|(&handle, _)| {
                let rb = &self.world.bodies[handle];
                (rb.center_of_mass() - pivot).cross(rb.mass() * g).dot(axis)
            })
            .sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::targets::TargetTrack;
    use crate::timeline::Timeline;
    use crate::{SimOptions, SimParams};
    use hand_model::poses::PoseLibrary;
    use hand_model::{hand25_model, load_meshes, pose};

    /// In the 25-degree hand's fist, where the digital pulleys bend the flexors at the curled
    /// joints' corners, the moment arm the controller works with about every tracked hinge is
    /// the model's (a central difference of the muscle's length at the sim's pose).
    #[test]
    fn the_controllers_moment_arms_are_the_models_in_a_fist() {
        let model = hand25_model().unwrap();
        let meshes = load_meshes(&model).unwrap();
        let library = PoseLibrary::built_in(&model).unwrap();
        let fist = library.poses.iter().find(|p| p.name == "fist").unwrap();
        let targets = PoseTargets {
            joints: fist
                .angles_deg
                .iter()
                .map(|goal| {
                    Some(TargetTrack::minimum_jerk(vec![
                        (0.0, 0.0),
                        (0.6, goal.to_radians()),
                    ]))
                })
                .collect(),
            ..PoseTargets::default()
        };
        let (params, options) = (SimParams::default(), SimOptions::default());
        let idle = Timeline::new(model.muscles.len());
        let mut sim = HandSim::new(&model, &meshes, &params, &options, idle).unwrap();
        sim.track(targets, ControlParams::default()).unwrap();
        for _ in 0..24 {
            sim.step_frame().unwrap();
        }
        let angles = sim.snapshot().joint_angles;
        let tracking = sim.tracking.as_ref().unwrap();
        let (mut wrong, mut checked) = (Vec::new(), 0);
        for (&h, crossing) in tracking.tracked.iter().zip(&tracking.crossing) {
            let (pivot, axis) = sim.hinge_line(h);
            for c in crossing {
                let muscle = &model.muscles[c.muscle.index()];
                let ours = sim.moment_arm(c, pivot, axis);
                let theirs = pose::moment_arm(&model, muscle, h.index(), &angles);
                checked += 1;
                if (ours - theirs).abs() > 0.3 + 0.05 * theirs.abs() {
                    let joint = &model.joints().nth(h.index()).unwrap().1.name;
                    wrong.push(format!(
                        "{} about {joint}: {ours:.2} vs {theirs:.2}",
                        muscle.id
                    ));
                }
            }
        }
        assert!(checked > 150, "{checked} pairs");
        assert!(wrong.is_empty(), "{}", wrong.join("\n"));
    }
}

//! The muscle-driven hand as a rapier3d multibody, stepped frame by frame.

use glam::{Quat, Vec3};
use hand_model::mass::{BodyMass, body_masses};
use hand_model::pose::{RigidTransform, partial_turn};
use hand_model::{BodyId, JointId, Mesh, Model, Muscle, MuscleId, SplinePath};
use rapier3d::prelude::*;

use crate::activation::ActivationState;
use crate::collision::HullSources;
use crate::fault::{Fault, SimFault};
use crate::hill::HillParams;
use crate::params::SimParams;
use crate::peak_forces::peak_force;
use crate::snapshot::{MuscleState, PoseSnapshot};
use crate::timeline::Timeline;
use crate::world::{HingeReadout, NEWTON, World};
use pulley::{PulleyPoint, sliding_torque, sliding_velocity};

mod pulley;
mod tracking;
use crate::{SimError, SimErrorKind};

/// How a scene sets the hand up.
#[derive(Clone, Debug, PartialEq)]
pub struct SimOptions {
    /// Frames per second; one [`HandSim::step_frame`] advances 1 / fps.
    pub fps: f64,
    /// Gravity in mm/s^2 (model axes). Default zero.
    pub gravity: Vec3,
    /// Excitation reaches activation through first-order dynamics (off: they are equal).
    pub activation_dynamics: bool,
    /// Joints (by model name) held at their rest angle.
    pub locked: Vec<String>,
    /// Bones collide with bones they are not jointed to.
    pub collisions: bool,
    /// Soft tissue with a collision hull of its own, as rest-pose points (model coordinates)
    /// per body: a fingertip's pulp from the skin, which with collisions on meets the other
    /// pulps (not the bones), so that two pads stop where their skins meet rather than where
    /// their bones would. A body not listed collides with its bone alone.
    pub soft_tissue: Vec<(BodyId, Vec<Vec3>)>,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            fps: 24.0,
            gravity: Vec3::ZERO,
            activation_dynamics: false,
            locked: Vec::new(),
            collisions: false,
            soft_tissue: Vec::new(),
        }
    }
}

/// One muscle as the simulator drives it, and its state after the last step.
struct MuscleDrive {
    hill: HillParams,
    path: SplinePath,
    /// The model body of each control point (`None` on the fixed forearm).
    bodies: Vec<Option<BodyId>>,
    /// Each control point in its body's local frame (sim frame for the forearm).
    local: Vec<Vec3>,
    /// How each control point moves with the bodies.
    carriers: Vec<Carrier>,
    /// Length, activation and tension at the current pose.
    state: MuscleState,
}

/// How a control point moves with the bodies.
enum Carrier {
    /// Rigidly with its body.
    Body,
    /// Through a share of its body's turn against the parent.
    Shared(SharedPoint),
    /// Held by a pulley to its parent's bone and its own.
    Pulley(PulleyPoint),
}

/// A control point that turns through a share of its body's hinge angle (see
/// [`hand_model::Share`]), in its parent's frame.
struct SharedPoint {
    /// The share of the hinge angle, in (0, 1).
    fraction: f32,
    /// The parent body (`None` when it is the fixed root).
    parent: Option<BodyId>,
    /// The point at rest, and a point of the hinge's axis, in the parent's local frame.
    local: Vec3,
    pivot: Vec3,
}

/// One hinge as the simulator steps it: how the world reads it, and what follows from that.
struct Hinge {
    readout: HingeReadout,
    /// Its angle at the current pose (radians), read once after each step.
    angle: f32,
    /// Since when it has been more than the tolerance outside its range (s).
    outside_since: Option<f64>,
    /// Per model body: whether the hinge moves the body.
    moves: Vec<bool>,
    /// The rest-pose inertia about its axis of everything it moves (kg mm^2).
    inertia: f32,
    /// Its model file's `tightens_in_flexion`: the factor its stiffness reaches when the next
    /// hinge (the other of its body's two) is flexed 90 degrees.
    tightens_in_flexion: Option<f32>,
    /// How much the pose controller weighs a degree off it (the model file's
    /// `tracking_weight`, else 1).
    tracking_weight: f32,
}

/// One muscle's path as last measured: derived from the pose, kept until the pose changes.
#[derive(Default)]
struct PathMeasure {
    /// Control points in the sim frame.
    points: Vec<Vec3>,
    /// `dL/dP` per control point.
    grad: Vec<Vec3>,
    /// Per control point a pulley holds, how it slides per unit turn of its body against
    /// the parent about each sim axis (zero for the others; written as each is measured).
    sliding: Vec<[Vec3; 3]>,
    /// Length (mm).
    length: f32,
    /// Lengthening rate (mm/s).
    rate: f32,
}

/// Per-step buffers, kept apart from the state and reused to avoid allocation.
#[derive(Default)]
struct Scratch {
    /// Every muscle's measured path.
    paths: Vec<PathMeasure>,
    /// Force and torque (about the body's centre of mass) per model body.
    wrench: Vec<(Vec3, Vec3)>,
}

/// The simulated hand.
pub struct HandSim {
    world: World,
    /// The rapier body of each model body.
    handles: Vec<RigidBodyHandle>,
    /// Each model body's centre of mass at rest (sim frame).
    rest_centres: Vec<Vec3>,
    hinges: Vec<Hinge>,
    muscles: Vec<MuscleDrive>,
    activation: ActivationState,
    scratch: Scratch,
    /// Model coordinates of the sim frame's origin (the first joint): f32 stays precise.
    origin: Vec3,
    /// Equal physics steps per frame.
    steps: u32,
    /// Frames stepped so far.
    frames: u64,
    fps: f64,
    /// Where every muscle's excitation comes from.
    timeline: Timeline,
    /// Scratch: every muscle's excitation at one instant.
    excitation: Vec<f32>,
    /// The pose controller, when the scene keys target poses.
    tracking: Option<tracking::Tracking>,
}

impl HandSim {
    /// Builds the hand at rest from a model and its bone meshes (in bone order), which give
    /// the bodies' masses and, with collisions on, their shapes; `timeline` drives the
    /// muscles. Before t = 0 the timeline's first values are held, so every muscle starts at
    /// its activation for t = 0.
    pub fn new(
        model: &Model,
        meshes: &[Mesh],
        params: &SimParams,
        options: &SimOptions,
        timeline: Timeline,
    ) -> Result<Self, SimError> {
        check_setup(model, params, options, &timeline)?;
        let masses = body_masses(model, meshes);
        let origin = model
            .joints()
            .next()
            .map_or(Vec3::ZERO, |(_, j)| j.position);
        let steps = params.steps_per_frame(1.0 / options.fps);
        let step = (1.0 / options.fps / f64::from(steps)) as f32;
        let mut world = World::new(step, options.gravity);
        let rest_centres: Vec<Vec3> = masses.iter().map(|m| m.centre - origin).collect();
        let handles = world.add_bodies(model, &masses, &rest_centres);
        let readouts = world.add_hinges(
            model,
            &handles,
            &rest_centres,
            origin,
            params,
            &options.locked,
        )?;
        if options.collisions {
            let sources = HullSources {
                model,
                meshes,
                soft_tissue: &options.soft_tissue,
            };
            world.add_colliders(sources, &handles, &rest_centres, origin);
        }

        let muscles = model
            .muscles
            .iter()
            .map(|m| MuscleDrive::new(m, model, &rest_centres, origin))
            .collect::<Result<Vec<_>, _>>()?;
        let count = model.muscles.len();
        let mut activation = ActivationState::new(
            count,
            options.activation_dynamics,
            params.activation_rise,
            params.activation_fall,
        );
        let mut excitation = vec![0.0; count];
        timeline.excitations_at(0.0, &mut excitation);
        activation.settle(&excitation);
        let hinges = derive_hinges(model, readouts, &masses);
        let mut sim = Self {
            world,
            handles,
            rest_centres,
            activation,
            scratch: Scratch {
                paths: (0..count).map(|_| PathMeasure::default()).collect(),
                wrench: Vec::new(),
            },
            origin,
            steps,
            frames: 0,
            fps: options.fps,
            timeline,
            excitation,
            hinges,
            muscles,
            tracking: None,
        };
        sim.read_angles();
        sim.measure_muscles();
        sim.pull_muscles();
        if let Some(fault) = sim.muscle_fault() {
            return Err(SimError::new(
                SimErrorKind::Unstable,
                format!(
                    "the rest pose cannot be simulated: {}",
                    fault.describe(model)
                ),
            ));
        }
        Ok(sim)
    }

    /// The simulated time (s).
    pub fn time(&self) -> f64 {
        self.frames as f64 / self.fps
    }

    /// Equal physics steps per frame (each at most [`SimParams::max_step`]).
    pub fn steps_per_frame(&self) -> u32 {
        self.steps
    }

    /// Advances one frame (1 / fps) in equal physics steps. In each step the muscle forces
    /// come from the pose and activations at the step's start; activations then move on to
    /// the step's end. After the last step every muscle is measured at the frame's own time.
    ///
    /// Any non-finite state, length or force, or a joint more than
    /// [`crate::fault::RANGE_TOLERANCE_DEG`] outside its range, stops the step with a
    /// [`SimFault`]; the simulation must not be stepped on after one.
    pub fn step_frame(&mut self) -> Result<(), SimFault> {
        let (start, end) = (self.time(), (self.frames + 1) as f64 / self.fps);
        let steps = self.steps;
        // The time at the end of step `s - 1` (the start of step `s`); the last ends on `end`.
        let boundary = |s: u32| {
            if s == steps {
                end
            } else {
                start + (end - start) * f64::from(s) / f64::from(steps)
            }
        };
        let dt = self.world.params.dt;
        for s in 0..steps {
            let step_start = boundary(s);
            // The first step's pose is the last frame's final pose, measured (and checked)
            // already.
            if s > 0 {
                self.measure_muscles();
                self.pull_muscles();
                if let Some(what) = self.muscle_fault() {
                    return Err(SimFault {
                        time: step_start,
                        what,
                    });
                }
            }
            self.update_springs();
            if self.tracking.is_some() {
                self.control(step_start, dt);
                self.pull_muscles();
            }
            self.apply_muscle_forces();
            self.world.step();
            for &h in &self.handles {
                let rb = &mut self.world.bodies[h];
                rb.reset_forces(false);
                rb.reset_torques(false);
            }
            self.read_angles();
            let step_end = boundary(s + 1);
            if let Some(what) = self.body_fault().or_else(|| self.joint_fault(step_end)) {
                return Err(SimFault {
                    time: step_end,
                    what,
                });
            }
            self.timeline
                .excitations_at(step_end as f32, &mut self.excitation);
            if let Some(t) = &self.tracking {
                for (&m, &u) in t.controlled().iter().zip(&t.excitation) {
                    self.excitation[m.index()] = u;
                }
            }
            self.activation.advance(&self.excitation, dt);
        }
        self.frames += 1;
        // Report lengths and tensions at the frame's final pose and activations.
        self.measure_muscles();
        self.pull_muscles();
        match self.muscle_fault() {
            Some(what) => Err(SimFault { time: end, what }),
            None => Ok(()),
        }
    }

    /// Gives each free hinge's implicit spring the stiffness of the side of rest it is on:
    /// the passive spring is bilinear, softer in extension (see [`SimParams`]).
    ///
    /// A hinge that `tightens_in_flexion` stiffens further with the next hinge's flexion:
    /// by `1 + (factor - 1) sin^2(flexion)`, so by the factor at 90 degrees (the MCP's
    /// collateral ligaments, slack in extension and taut in flexion, which all but stop the
    /// finger's spread in a fist).
    fn update_springs(&mut self) {
        for i in 0..self.hinges.len() {
            // The next hinge's flexion, where this one tightens with it (the loader allows
            // that only on the first of a body's two hinges).
            let tightening = self.hinges[i].tightens_in_flexion.and_then(|factor| {
                let next = self.hinges.get(i + 1)?;
                Some((factor, next.angle.max(0.0)))
            });
            let hinge = &mut self.hinges[i];
            let (angle, readout) = (hinge.angle, &mut hinge.readout);
            if readout.locked {
                continue;
            }
            let side = if angle < 0.0 {
                readout.extension_stiffness
            } else {
                readout.flexion_stiffness
            };
            let k = match tightening {
                Some((factor, flexion)) => side * (1.0 + (factor - 1.0) * flexion.sin().powi(2)),
                None => side,
            };
            if k != readout.stiffness {
                self.world.set_spring_stiffness(readout.child, k);
                readout.stiffness = k;
            }
        }
    }

    /// The first muscle whose length, lengthening rate or tension is not finite.
    fn muscle_fault(&self) -> Option<Fault> {
        self.scratch
            .paths
            .iter()
            .zip(self.muscles.iter().map(|m| &m.state))
            .zip(MuscleId::all(self.muscles.len()))
            .find_map(|((path, state), i)| {
                let quantity = if !path.length.is_finite() {
                    "length"
                } else if !path.rate.is_finite() {
                    "lengthening rate"
                } else if !state.tension.is_finite() {
                    "tension"
                } else {
                    return None;
                };
                Some(Fault::Muscle {
                    muscle: i,
                    quantity,
                })
            })
    }

    /// The first body whose position or velocity is not finite.
    fn body_fault(&self) -> Option<Fault> {
        self.handles
            .iter()
            .zip(BodyId::all(self.handles.len()))
            .find_map(|(&h, i)| {
                let rb = &self.world.bodies[h];
                let pose = rb.position();
                let finite = pose.translation.is_finite()
                    && pose.rotation.is_finite()
                    && rb.linvel().is_finite()
                    && rb.angvel().is_finite();
                (!finite).then_some(Fault::Body { body: i })
            })
    }

    /// The first joint that has been more than the tolerance outside its range for longer
    /// than the dwell, at time `now`.
    fn joint_fault(&mut self, now: f64) -> Option<Fault> {
        use crate::fault::{RANGE_DWELL_S, RANGE_TOLERANCE_DEG};
        for (i, hinge) in JointId::all(self.hinges.len()).zip(&mut self.hinges) {
            let angle = hinge.angle.to_degrees();
            let [lo, hi] = hinge.readout.range_deg;
            let excess = (lo - angle).max(angle - hi);
            let since = &mut hinge.outside_since;
            // NaN counts as infinitely far outside.
            if excess.is_nan() || excess > RANGE_TOLERANCE_DEG {
                let start = *since.get_or_insert(now);
                if now - start > RANGE_DWELL_S {
                    return Some(Fault::Joint {
                        joint: i,
                        angle_deg: angle,
                    });
                }
            } else {
                *since = None;
            }
        }
        None
    }

    /// Measures every muscle's path at the current pose: control points, length, its gradient
    /// and its rate of change.
    fn measure_muscles(&mut self) {
        let bodies = &self.world.bodies;
        let handles = &self.handles;
        let rb_of = |b: &Option<BodyId>| b.map(|b| &bodies[handles[b.index()]]);
        for (m, g) in self.muscles.iter().zip(&mut self.scratch.paths) {
            g.points.clear();
            g.sliding.resize(m.local.len(), [Vec3::ZERO; 3]);
            for (k, ((body, local), carrier)) in
                m.bodies.iter().zip(&m.local).zip(&m.carriers).enumerate()
            {
                let carried = |b: &Option<BodyId>, p: Vec3| {
                    rb_of(b).map_or(p, |rb| rb.position().transform_point(p))
                };
                let rotation = |b: &Option<BodyId>| {
                    rb_of(b).map_or(Quat::IDENTITY, |rb| rb.position().rotation)
                };
                g.points.push(match carrier {
                    Carrier::Body => carried(body, *local),
                    Carrier::Shared(s) => {
                        let relative = rotation(&s.parent).inverse() * rotation(body);
                        let turned = partial_turn(relative, s.fraction, s.pivot, s.local);
                        carried(&s.parent, turned)
                    }
                    Carrier::Pulley(pulley) => {
                        let place = pulley.place(rb_of(&pulley.parent), rotation(body));
                        g.sliding[k] = place.motion;
                        place.position
                    }
                });
            }
            g.grad.resize(m.local.len(), Vec3::ZERO);
            g.length = m.path.length_and_gradient(&g.points, &mut g.grad);
            // dL/dt = sum of dL/dP_j . dP_j/dt.
            g.rate = 0.0;
            for (k, (p, grad)) in g.points.iter().zip(&g.grad).enumerate() {
                let velocity = |b: &Option<BodyId>| rb_of(b).map(|rb| rb.velocity_at_point(*p));
                g.rate += match &m.carriers[k] {
                    Carrier::Body => velocity(&m.bodies[k]).map_or(0.0, |v| grad.dot(v)),
                    Carrier::Shared(s) => {
                        let own = velocity(&m.bodies[k]).unwrap_or(Vec3::ZERO);
                        let parent = velocity(&s.parent).unwrap_or(Vec3::ZERO);
                        grad.dot(own * s.fraction + parent * (1.0 - s.fraction))
                    }
                    Carrier::Pulley(pulley) => {
                        let spin =
                            |b: &Option<BodyId>| rb_of(b).map_or(Vec3::ZERO, |rb| rb.angvel());
                        let turn_rate = spin(&m.bodies[k]) - spin(&pulley.parent);
                        let carried = velocity(&pulley.parent).unwrap_or(Vec3::ZERO);
                        grad.dot(carried + sliding_velocity(&g.sliding[k], turn_rate))
                    }
                };
            }
        }
    }

    /// Every muscle's tension from its measured path and current activation.
    fn pull_muscles(&mut self) {
        for (i, (m, g)) in
            MuscleId::all(self.muscles.len()).zip(self.muscles.iter_mut().zip(&self.scratch.paths))
        {
            let a = self.activation.activation(i);
            m.state = MuscleState {
                length: g.length,
                activation: a,
                tension: m.hill.tension(a, g.length, g.rate).total(),
            };
        }
    }

    /// Pushes the bodies with every muscle's tension along its whole path.
    fn apply_muscle_forces(&mut self) {
        let scratch = &mut self.scratch;
        scratch.wrench.clear();
        scratch
            .wrench
            .resize(self.handles.len(), (Vec3::ZERO, Vec3::ZERO));
        for (m, g) in self.muscles.iter().zip(&scratch.paths) {
            let t = m.state.tension;
            if t <= 0.0 {
                continue;
            }
            // The tension pulls every control point along -dL/dP: the whole path, not just
            // the insertion, so each body it crosses feels its share.
            for (k, (p, grad)) in g.points.iter().zip(&g.grad).enumerate() {
                let force = -t * NEWTON * *grad;
                let mut push = |body: Option<BodyId>, force: Vec3, torque: Vec3| {
                    let Some(b) = body else { return };
                    let rb = &self.world.bodies[self.handles[b.index()]];
                    let w = &mut scratch.wrench[b.index()];
                    w.0 += force;
                    w.1 += (*p - rb.center_of_mass()).cross(force) + torque;
                };
                match &m.carriers[k] {
                    Carrier::Body => push(m.bodies[k], force, Vec3::ZERO),
                    // A shared point's pull goes to its body and its parent in proportion.
                    Carrier::Shared(s) => {
                        push(m.bodies[k], force * s.fraction, Vec3::ZERO);
                        push(s.parent, force * (1.0 - s.fraction), Vec3::ZERO);
                    }
                    // Carried by the parent; its sliding's work is a torque pair on the joint.
                    Carrier::Pulley(pulley) => {
                        let torque = sliding_torque(&g.sliding[k], force);
                        push(pulley.parent, force, -torque);
                        push(m.bodies[k], Vec3::ZERO, torque);
                    }
                }
            }
        }
        for (&h, &(force, torque)) in self.handles.iter().zip(&scratch.wrench) {
            let rb = &mut self.world.bodies[h];
            rb.add_force(force, false);
            rb.add_torque(torque, false);
        }
    }

    /// Reads every hinge's angle off the bodies.
    fn read_angles(&mut self) {
        for hinge in &mut self.hinges {
            hinge.angle = hinge_angle(&self.world, &hinge.readout);
        }
    }

    /// Per joint (in `Model::joints` order), whether a soft-tissue contact holds what it
    /// moves: at the end of the last step a pulp on a body it moves touches a pulp on one it
    /// does not (collisions on). Bone contacts do not count: the bones of neighbouring
    /// bodies (across a two-hinge joint, side by side at the knuckles) touch in most poses.
    pub fn joints_in_contact(&self) -> Vec<bool> {
        let body = |h: RigidBodyHandle| self.handles.iter().position(|&b| b == h);
        let pairs: Vec<(usize, usize)> = self
            .world
            .soft_tissue_contacts()
            .into_iter()
            .filter_map(|(a, b)| Some((body(a)?, body(b)?)))
            .collect();
        self.hinges
            .iter()
            .map(|h| pairs.iter().any(|&(a, b)| h.moves[a] != h.moves[b]))
            .collect()
    }

    /// The pose, joint angles and muscle states now.
    pub fn snapshot(&self) -> PoseSnapshot {
        let bodies = self
            .handles
            .iter()
            .zip(&self.rest_centres)
            .map(|(&h, &rest)| {
                let pose = self.world.bodies[h].position();
                let rotation: Quat = pose.rotation;
                RigidTransform {
                    rotation,
                    translation: self.origin + pose.translation - rotation * (rest + self.origin),
                }
            })
            .collect();
        PoseSnapshot {
            time: self.time() as f32,
            bodies,
            joint_angles: self.hinges.iter().map(|h| h.angle).collect(),
            muscles: self.muscles.iter().map(|m| m.state).collect(),
        }
    }
}

/// Fails, saying which, when the frame rate, the step, a locked joint's name or the timeline's
/// width cannot make a simulation of `model`.
fn check_setup(
    model: &Model,
    params: &SimParams,
    options: &SimOptions,
    timeline: &Timeline,
) -> Result<(), SimError> {
    if !(options.fps.is_finite() && options.fps > 0.0) {
        return Err(SimError::new(
            SimErrorKind::FrameRate,
            format!("fps must be positive, not {}", options.fps),
        ));
    }
    if !(params.max_step.is_finite() && params.max_step > 0.0) {
        return Err(SimError::new(
            SimErrorKind::Params,
            format!("max_step must be positive, not {}", params.max_step),
        ));
    }
    if let Some(name) = options.locked.iter().find(|n| model.joint(n).is_none()) {
        return Err(SimError::new(
            SimErrorKind::UnknownJoint,
            format!("unknown joint `{name}` in locked"),
        ));
    }
    if timeline.len() != model.muscles.len() {
        return Err(SimError::new(
            SimErrorKind::Timeline,
            format!(
                "the timeline drives {} muscles, the model has {}",
                timeline.len(),
                model.muscles.len()
            ),
        ));
    }
    Ok(())
}

/// Each hinge the world reads, with the bodies it moves and the rest-pose inertia about its
/// axis of everything it moves (from the bodies' `masses`).
fn derive_hinges(model: &Model, readouts: Vec<HingeReadout>, masses: &[BodyMass]) -> Vec<Hinge> {
    readouts
        .into_iter()
        .zip(model.joints())
        .map(|(readout, (_, joint))| {
            let moves: Vec<bool> = model
                .body_ids()
                .map(|c| model.is_ancestor(readout.body, c))
                .collect();
            let inertia: f32 = masses
                .iter()
                .zip(&moves)
                .filter(|(_, m)| **m)
                .map(|(b, _)| {
                    let lever = joint.axis.cross(b.centre - joint.position);
                    b.mass * lever.length_squared() + joint.axis.dot(b.inertia * joint.axis)
                })
                .sum();
            Hinge {
                readout,
                angle: 0.0,
                outside_since: None,
                moves,
                inertia,
                tightens_in_flexion: joint.tightens_in_flexion,
                tracking_weight: joint.tracking_weight.unwrap_or(1.0),
            }
        })
        .collect()
}

/// A hinge's angle from its rest orientation (radians, wrapped to (-pi, pi]).
fn hinge_angle(world: &World, hinge: &HingeReadout) -> f32 {
    let r1: Quat = world.bodies[hinge.parent].position().rotation;
    let r2: Quat = world.bodies[hinge.child].position().rotation;
    let rel = r1.inverse() * r2;
    let s = Vec3::new(rel.x, rel.y, rel.z).dot(hinge.axis);
    let angle = 2.0 * s.atan2(rel.w);
    if angle > std::f32::consts::PI {
        angle - std::f32::consts::TAU
    } else {
        angle
    }
}

impl MuscleDrive {
    fn new(m: &Muscle, model: &Model, centres: &[Vec3], origin: Vec3) -> Result<Self, SimError> {
        let in_frame = |b: BodyId, p: Vec3| {
            let sim = p - origin;
            if model.bodies[b].parent.is_none() {
                (None, sim)
            } else {
                (Some(b), sim - centres[b.index()])
            }
        };
        let (bodies, local) = m.points.iter().map(|p| in_frame(p.body, p.rest)).unzip();
        // The loader gives a point at most one of a share and a pulley.
        let carriers = m
            .points
            .iter()
            .map(|p| match (p.share, p.pulley) {
                (Some(s), _) => {
                    let (parent, local) = in_frame(s.parent, p.rest);
                    Carrier::Shared(SharedPoint {
                        fraction: s.fraction,
                        parent,
                        local,
                        pivot: in_frame(s.parent, s.pivot).1,
                    })
                }
                (None, Some(h)) => {
                    let (parent, local) = in_frame(h.parent, p.rest);
                    let pivot = in_frame(h.parent, h.pivot).1;
                    Carrier::Pulley(PulleyPoint::new(parent, local, pivot, h.along))
                }
                (None, None) => Carrier::Body,
            })
            .collect();
        Ok(Self {
            hill: hill_params(m)?,
            path: m.path.clone(),
            bodies,
            local,
            carriers,
            state: MuscleState::default(),
        })
    }
}

/// A muscle's Hill parameters: the defaults for its peak force (the model file's
/// `peak_force`, else the thesis table's), overridden by the model file's `hill` entries.
/// A muscle that neither names needs all of `k_s`, `k_d` and `k_max` in the model file.
pub fn hill_params(m: &Muscle) -> Result<HillParams, SimError> {
    let h = m.hill;
    let complete = h.k_s.is_some() && h.k_d.is_some() && h.k_max.is_some();
    let defaults = match m.peak_force.or_else(|| peak_force(&m.id)) {
        Some(f) => HillParams::from_peak_force(m.rest_length, f),
        // Only k_c is still taken from the defaults, and it does not depend on the force.
        None if complete => HillParams::from_peak_force(m.rest_length, 0.0),
        None => {
            return Err(SimError::new(
                SimErrorKind::MissingParameter,
                format!(
                    "muscle `{}` has no peak force: give it `peak_force: <N>` (or all of hill.k_s, hill.k_d, hill.k_max) in the model file; only the thesis's muscles have defaults",
                    m.id
                ),
            ));
        }
    };
    Ok(HillParams {
        rest_length: m.rest_length,
        k_s: h.k_s.unwrap_or(defaults.k_s),
        k_c: h.k_c.unwrap_or(defaults.k_c),
        k_d: h.k_d.unwrap_or(defaults.k_d),
        k_max: h.k_max.unwrap_or(defaults.k_max),
    })
}

//! The muscle-driven hand as a rapier3d multibody, stepped frame by frame.

use glam::{Quat, Vec3};
use hand_model::mass::body_masses;
use hand_model::pose::RigidTransform;
use hand_model::{Mesh, Model, Muscle, SplinePath};
use rapier3d::prelude::*;

use crate::SimError;
use crate::activation::ActivationState;
use crate::hill::HillParams;
use crate::params::SimParams;
use crate::peak_forces::peak_force;
use crate::snapshot::{MuscleState, PoseSnapshot};
use crate::timeline::Timeline;
use crate::world::{HingeReadout, NEWTON, World};

/// How a scene sets the hand up.
#[derive(Clone, Debug, PartialEq)]
pub struct SimOptions {
    /// Frames per second; one [`HandSim::step_frame`] advances 1 / fps.
    pub fps: f32,
    /// Gravity in mm/s^2 (model axes). Default zero.
    pub gravity: Vec3,
    /// Excitation reaches activation through first-order dynamics (off: they are equal).
    pub activation_dynamics: bool,
    /// Joints (by model name) held at their rest angle.
    pub locked: Vec<String>,
    /// Bones collide with bones they are not jointed to.
    pub collisions: bool,
}

impl Default for SimOptions {
    fn default() -> Self {
        Self {
            fps: 24.0,
            gravity: Vec3::ZERO,
            activation_dynamics: false,
            locked: Vec::new(),
            collisions: false,
        }
    }
}

/// One muscle as the simulator drives it.
struct MuscleDrive {
    hill: HillParams,
    path: SplinePath,
    /// The model body of each control point (`None` on the fixed forearm).
    bodies: Vec<Option<usize>>,
    /// Each control point in its body's local frame (sim frame for the forearm).
    local: Vec<Vec3>,
}

/// One muscle's path as last measured: derived from the pose, kept until the pose changes.
#[derive(Default)]
struct PathMeasure {
    /// Control points in the sim frame.
    points: Vec<Vec3>,
    /// `dL/dP` per control point.
    grad: Vec<Vec3>,
    /// Length (mm).
    length: f32,
    /// Lengthening rate (mm/s).
    rate: f32,
}

/// Per-substep buffers, kept apart from the state and reused to avoid allocation.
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
    hinges: Vec<HingeReadout>,
    muscles: Vec<MuscleDrive>,
    activation: ActivationState,
    state: Vec<MuscleState>,
    scratch: Scratch,
    /// Model coordinates of the sim frame's origin (the first joint): f32 stays precise.
    origin: Vec3,
    substeps: u32,
    /// Frames stepped so far.
    frames: u64,
    frame_dt: f32,
    /// This substep's excitation of every muscle.
    excitation: Vec<f32>,
}

impl HandSim {
    /// Builds the hand at rest from a model and its bone meshes (in bone order), which give
    /// the bodies' masses and, with collisions on, their shapes.
    pub fn new(
        model: &Model,
        meshes: &[Mesh],
        params: &SimParams,
        options: &SimOptions,
    ) -> Result<Self, SimError> {
        let masses = body_masses(model, meshes);
        if !(options.fps.is_finite() && options.fps > 0.0) {
            return Err(SimError::Invalid(format!(
                "fps must be positive, not {}",
                options.fps
            )));
        }
        for name in &options.locked {
            if model.joint(name).is_none() {
                return Err(SimError::Invalid(format!(
                    "unknown joint `{name}` in locked"
                )));
            }
        }
        let origin = model
            .joints()
            .next()
            .map_or(Vec3::ZERO, |(_, j)| j.position);
        let substeps = params.substeps.max(1);
        let frame_dt = 1.0 / options.fps;
        let mut world = World::new(frame_dt / substeps as f32, options.gravity);
        let rest_centres: Vec<Vec3> = masses.iter().map(|m| m.centre - origin).collect();
        let handles = world.add_bodies(model, &masses, &rest_centres);
        let hinges = world.add_hinges(
            model,
            &handles,
            &rest_centres,
            origin,
            params,
            &options.locked,
        )?;
        if options.collisions {
            world.add_colliders(model, meshes, &handles, &rest_centres, origin);
        }

        let muscles = model
            .muscles
            .iter()
            .map(|m| MuscleDrive::new(m, model, &rest_centres, origin))
            .collect();
        let count = model.muscles.len();
        let mut sim = Self {
            world,
            handles,
            rest_centres,
            hinges,
            muscles,
            activation: ActivationState::new(
                count,
                options.activation_dynamics,
                params.activation_rise,
                params.activation_fall,
            ),
            state: vec![MuscleState::default(); count],
            scratch: Scratch {
                paths: (0..count).map(|_| PathMeasure::default()).collect(),
                wrench: Vec::new(),
            },
            origin,
            substeps,
            frames: 0,
            frame_dt,
            excitation: vec![0.0; count],
        };
        sim.measure_muscles();
        sim.pull_muscles(false);
        Ok(sim)
    }

    /// The simulated time (s).
    pub fn time(&self) -> f32 {
        self.frames as f32 * self.frame_dt
    }

    /// Advances one frame (1 / fps), reading every muscle's excitation from `timeline` at the
    /// start of each substep and recomputing the muscle forces there.
    pub fn step_frame(&mut self, timeline: &Timeline) {
        let dt = self.world.params.dt;
        let start = self.time();
        for s in 0..self.substeps {
            timeline.excitations_at(start + s as f32 * dt, &mut self.excitation);
            self.activation.advance(&self.excitation, dt);
            // The first substep's pose is the last frame's final pose, measured already.
            if s > 0 {
                self.measure_muscles();
            }
            self.pull_muscles(true);
            self.world.step();
            for &h in &self.handles {
                let rb = &mut self.world.bodies[h];
                rb.reset_forces(false);
                rb.reset_torques(false);
            }
        }
        self.frames += 1;
        // Report lengths and tensions at the frame's final pose.
        self.measure_muscles();
        self.pull_muscles(false);
    }

    /// Measures every muscle's path at the current pose: control points, length, its gradient
    /// and its rate of change.
    fn measure_muscles(&mut self) {
        let bodies = &self.world.bodies;
        let handles = &self.handles;
        let rb_of = |b: &Option<usize>| b.map(|b| &bodies[handles[b]]);
        for (m, g) in self.muscles.iter().zip(&mut self.scratch.paths) {
            g.points.clear();
            for (body, local) in m.bodies.iter().zip(&m.local) {
                g.points
                    .push(rb_of(body).map_or(*local, |rb| rb.position().transform_point(*local)));
            }
            g.grad.resize(m.local.len(), Vec3::ZERO);
            g.length = m.path.length_and_gradient(&g.points, &mut g.grad);
            // dL/dt = sum of dL/dP_j . dP_j/dt.
            g.rate = m
                .bodies
                .iter()
                .zip(g.points.iter().zip(&g.grad))
                .filter_map(|(body, (p, grad))| {
                    rb_of(body).map(|rb| grad.dot(rb.velocity_at_point(*p)))
                })
                .sum();
        }
    }

    /// Every muscle's tension from its measured path and current activation; with `apply`,
    /// the tension also pushes on the bodies along the whole path.
    fn pull_muscles(&mut self, apply: bool) {
        let scratch = &mut self.scratch;
        scratch.wrench.clear();
        scratch
            .wrench
            .resize(self.handles.len(), (Vec3::ZERO, Vec3::ZERO));
        for (i, (m, g)) in self.muscles.iter().zip(&scratch.paths).enumerate() {
            let a = self.activation.activation(i);
            let t = m.hill.tension(a, g.length, g.rate).total();
            self.state[i] = MuscleState {
                length: g.length,
                activation: a,
                tension: t,
            };
            if apply && t > 0.0 {
                // The tension pulls every control point along -dL/dP: the whole path, not
                // just the insertion, so each body it crosses feels its share.
                for (body, (p, grad)) in m.bodies.iter().zip(g.points.iter().zip(&g.grad)) {
                    let Some(b) = *body else { continue };
                    let rb = &self.world.bodies[self.handles[b]];
                    let force = -t * NEWTON * *grad;
                    let w = &mut scratch.wrench[b];
                    w.0 += force;
                    w.1 += (*p - rb.center_of_mass()).cross(force);
                }
            }
        }
        if apply {
            for (&h, &(force, torque)) in self.handles.iter().zip(&scratch.wrench) {
                let rb = &mut self.world.bodies[h];
                rb.add_force(force, false);
                rb.add_torque(torque, false);
            }
        }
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
        let joint_angles = self
            .hinges
            .iter()
            .map(|hinge| {
                let r1: Quat = self.world.bodies[hinge.parent].position().rotation;
                let r2: Quat = self.world.bodies[hinge.child].position().rotation;
                let rel = r1.inverse() * r2;
                let s = Vec3::new(rel.x, rel.y, rel.z).dot(hinge.axis);
                let angle = 2.0 * s.atan2(rel.w);
                // Wrap to (-pi, pi].
                if angle > std::f32::consts::PI {
                    angle - std::f32::consts::TAU
                } else {
                    angle
                }
            })
            .collect();
        PoseSnapshot {
            time: self.time(),
            bodies,
            joint_angles,
            muscles: self.state.clone(),
        }
    }
}

impl MuscleDrive {
    fn new(m: &Muscle, model: &Model, centres: &[Vec3], origin: Vec3) -> Self {
        let (bodies, local) = m
            .points
            .iter()
            .map(|p| {
                let fixed = model.bodies[p.body].parent.is_none();
                let sim = p.rest - origin;
                if fixed {
                    (None, sim)
                } else {
                    (Some(p.body), sim - centres[p.body])
                }
            })
            .unzip();
        Self {
            hill: hill_params(m),
            path: m.path.clone(),
            bodies,
            local,
        }
    }
}

/// A muscle's Hill parameters: the defaults for its peak force, overridden by the model file.
pub fn hill_params(m: &Muscle) -> HillParams {
    let defaults = HillParams::from_peak_force(m.rest_length, peak_force(&m.id));
    HillParams {
        rest_length: m.rest_length,
        k_s: m.hill.k_s.unwrap_or(defaults.k_s),
        k_c: m.hill.k_c.unwrap_or(defaults.k_c),
        k_d: m.hill.k_d.unwrap_or(defaults.k_d),
        k_max: m.hill.k_max.unwrap_or(defaults.k_max),
    }
}

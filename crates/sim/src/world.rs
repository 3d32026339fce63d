//! The rapier side of the hand: the physics world, its bodies and hinges, and the pipeline
//! that steps them.

use glam::Vec3;
use hand_model::mass::BodyMass;
use hand_model::{BodyId, Model};
use rapier3d::prelude::*;

use crate::params::SimParams;
use crate::{SimError, SimErrorKind};

/// rapier works in kg, mm, s, so its force unit is kg mm / s^2 = 1 mN.
pub const NEWTON: f32 = 1000.0;

/// Radius of the sphere whose inertia a light link between two hinges gets (mm).
const LINK_RADIUS: f32 = 5.0;

/// The physics world: bodies, joints and the pipeline that steps them.
pub struct World {
    pipeline: PhysicsPipeline,
    /// Step size and solver settings.
    pub params: IntegrationParameters,
    islands: IslandManager,
    broad_phase: DefaultBroadPhase,
    narrow_phase: NarrowPhase,
    /// Every body, the wrist link included.
    pub bodies: RigidBodySet,
    colliders: ColliderSet,
    impulse_joints: ImpulseJointSet,
    multibody_joints: MultibodyJointSet,
    soft_bodies: SoftBodySet,
    ccd: CCDSolver,
    gravity: Vec3,
}

/// A hinge as the simulator reads it back: the two bodies it connects and its axis.
pub struct HingeReadout {
    /// The parent side.
    pub parent: RigidBodyHandle,
    /// The child side.
    pub child: RigidBodyHandle,
    /// The hinge axis (rest-pose, the same in both bodies' frames).
    pub axis: Vec3,
    /// Its range of motion (degrees from rest).
    pub range_deg: [f32; 2],
    /// The model body whose joint it is (the wrist's two hinges both belong to the palm).
    pub body: BodyId,
    /// The pivot in the child's frame.
    pub anchor: Vec3,
    /// Passive stiffness in use now (rapier units, kg mm^2 / s^2 per rad); 0 when locked.
    pub stiffness: f32,
    /// Passive stiffness above the rest angle (flexion side).
    pub flexion_stiffness: f32,
    /// Passive stiffness below the rest angle (extension side).
    pub extension_stiffness: f32,
    /// Passive damping (kg mm^2 / s per rad/s); 0 when locked.
    pub damping: f32,
    /// Held fixed by the scene.
    pub locked: bool,
}

/// A joint's passive stiffness on its flexion and its extension side (rapier units): the
/// model file's, which holds on both sides, else the thesis hand's defaults.
fn passive_stiffness(
    joint: &hand_model::Joint,
    params: &SimParams,
) -> Result<(f32, f32), SimError> {
    let side = |table: &crate::params::JointTable| {
        joint
            .stiffness
            .or_else(|| table.for_joint(&joint.name))
            .map(|k| k * NEWTON)
            .ok_or_else(|| {
                SimError::new(
                    SimErrorKind::MissingParameter,
                    format!(
                        "joint `{}` has no passive stiffness: give it `stiffness: <N mm/rad>` in the model file; only the thesis hand's joints have defaults",
                        joint.name
                    ),
                )
            })
    };
    Ok((side(&params.stiffness)?, side(&params.extension_stiffness)?))
}

impl World {
    /// An empty world stepping `dt` seconds at a time under `gravity` (mm/s^2).
    pub fn new(dt: f32, gravity: Vec3) -> Self {
        let mut params = IntegrationParameters {
            dt,
            // Millimetres: 1 m is 1000 units; rapier scales its tolerances by this.
            length_unit: 1000.0,
            ..IntegrationParameters::default()
        };
        // One solver iteration per step: with the springs implicit, more iterations only
        // re-apply the explicit muscle forces in rapier's internal substeps, and under full
        // co-activation they let the wrist overshoot its stops by 3-15 degrees (measured).
        params.num_solver_iterations = 1;
        Self {
            pipeline: PhysicsPipeline::new(),
            params,
            islands: IslandManager::new(),
            broad_phase: DefaultBroadPhase::new(),
            narrow_phase: NarrowPhase::new(),
            bodies: RigidBodySet::new(),
            colliders: ColliderSet::new(),
            impulse_joints: ImpulseJointSet::new(),
            multibody_joints: MultibodyJointSet::new(),
            soft_bodies: SoftBodySet::new(),
            ccd: CCDSolver::new(),
            gravity,
        }
    }

    /// One rapier body per model body at its rest centre of mass (the root fixed), returning
    /// their handles in body order.
    pub fn add_bodies(
        &mut self,
        model: &Model,
        masses: &[BodyMass],
        centres: &[Vec3],
    ) -> Vec<RigidBodyHandle> {
        model
            .bodies
            .iter()
            .zip(masses.iter().zip(centres))
            .map(|(body, (m, centre))| {
                let builder = if body.parent.is_none() {
                    RigidBodyBuilder::fixed()
                } else {
                    RigidBodyBuilder::dynamic()
                };
                let rb = builder
                    .translation(*centre)
                    .can_sleep(false)
                    .additional_mass_properties(MassProperties::with_inertia_matrix(
                        Vec3::ZERO,
                        m.mass.max(1e-6),
                        m.inertia,
                    ))
                    .build();
                self.bodies.insert(rb)
            })
            .collect()
    }

    /// The model's hinges as multibody joints, in `Model::joints` order: revolute with limits
    /// and a passive spring-damper, or fixed where `locked` names them. A body with two axes
    /// (the wrist) gets a light link body between them.
    pub fn add_hinges(
        &mut self,
        model: &Model,
        handles: &[RigidBodyHandle],
        centres: &[Vec3],
        origin: Vec3,
        params: &SimParams,
        locked: &[String],
    ) -> Result<Vec<HingeReadout>, SimError> {
        let mut hinges: Vec<HingeReadout> = Vec::new();
        for (i, body) in model.bodies.iter().enumerate() {
            let Some(parent) = body.parent else { continue };
            let (mut parent_handle, mut parent_centre) =
                (handles[parent.index()], centres[parent.index()]);
            for (k, joint) in body.joints.iter().enumerate() {
                let pivot = joint.position - origin;
                let (child_handle, child_centre) = if k + 1 == body.joints.len() {
                    (handles[i], centres[i])
                } else {
                    (
                        self.add_link(pivot, body.link_mass.unwrap_or(params.link_mass)),
                        pivot,
                    )
                };
                let (a1, a2) = (pivot - parent_centre, pivot - child_centre);
                let is_locked = locked.contains(&joint.name);
                let (stiffness, extension) = if is_locked {
                    (0.0, 0.0)
                } else {
                    passive_stiffness(joint, params)?
                };
                let data: GenericJoint = if is_locked {
                    FixedJointBuilder::new()
                        .local_anchor1(a1)
                        .local_anchor2(a2)
                        .contacts_enabled(false)
                        .into()
                } else {
                    RevoluteJointBuilder::new(joint.axis)
                        .local_anchor1(a1)
                        .local_anchor2(a2)
                        .limits(joint.range_deg.map(f32::to_radians))
                        .contacts_enabled(false)
                        .into()
                };
                self.multibody_joints
                    .insert(parent_handle, child_handle, data, true)
                    .ok_or_else(|| {
                        SimError::new(
                            SimErrorKind::Model,
                            format!("joint `{}` would close a loop", joint.name),
                        )
                    })?;
                hinges.push(HingeReadout {
                    parent: parent_handle,
                    child: child_handle,
                    axis: joint.axis,
                    range_deg: joint.range_deg,
                    body: joint.body,
                    anchor: a2,
                    stiffness,
                    flexion_stiffness: stiffness,
                    extension_stiffness: extension,
                    damping: stiffness * params.damping_time,
                    locked: is_locked,
                });
                (parent_handle, parent_centre) = (child_handle, child_centre);
            }
        }
        // Springs are set once the multibody is complete (links move as joints are added).
        for hinge in hinges.iter().filter(|h| !h.locked) {
            set_passive_spring(
                &mut self.multibody_joints,
                hinge.child,
                hinge.stiffness,
                hinge.damping,
            );
        }
        Ok(hinges)
    }

    /// A light link body at `pivot` between two hinge axes.
    fn add_link(&mut self, pivot: Vec3, mass: f32) -> RigidBodyHandle {
        let inertia = 0.4 * mass * LINK_RADIUS * LINK_RADIUS;
        let link = RigidBodyBuilder::dynamic()
            .translation(pivot)
            .can_sleep(false)
            .additional_mass_properties(MassProperties::new(Vec3::ZERO, mass, Vec3::splat(inertia)))
            .build();
        self.bodies.insert(link)
    }

    /// Attaches the collision hulls (see [`crate::collision`]).
    pub fn add_colliders(
        &mut self,
        sources: crate::collision::HullSources,
        handles: &[RigidBodyHandle],
        centres: &[Vec3],
        origin: Vec3,
    ) {
        crate::collision::add_colliders(
            sources,
            handles,
            centres,
            origin,
            &mut self.colliders,
            &mut self.bodies,
        );
    }

    /// The pairs of bodies whose soft-tissue colliders (tagged with
    /// [`crate::collision::SOFT_TISSUE_TAG`]) are in active contact after the last step.
    pub fn soft_tissue_contacts(&self) -> Vec<(RigidBodyHandle, RigidBodyHandle)> {
        let soft_body = |c| {
            let collider: &Collider = self.colliders.get(c)?;
            (collider.user_data == crate::collision::SOFT_TISSUE_TAG)
                .then(|| collider.parent())
                .flatten()
        };
        self.narrow_phase
            .contact_pairs()
            .filter(|pair| pair.has_any_active_contact())
            .filter_map(|pair| Some((soft_body(pair.collider1)?, soft_body(pair.collider2)?)))
            .collect()
    }

    /// Changes the stiffness of the implicit spring of the hinge that moves `child`.
    pub fn set_spring_stiffness(&mut self, child: RigidBodyHandle, stiffness: f32) {
        if let Some((multibody, id)) = hinge_multibody(&mut self.multibody_joints, child)
            && let Some(link) = multibody.link_mut(id)
        {
            link.joint.set_spring(REVOLUTE_DOF, stiffness, 0.0);
        }
    }

    /// Gravity (mm/s^2).
    pub fn gravity(&self) -> Vec3 {
        self.gravity
    }

    /// Advances one physics step.
    pub fn step(&mut self) {
        self.pipeline.step(
            self.gravity,
            &self.params,
            &mut self.islands,
            &mut self.broad_phase,
            &mut self.narrow_phase,
            &mut self.bodies,
            &mut self.colliders,
            &mut self.impulse_joints,
            &mut self.multibody_joints,
            &mut self.soft_bodies,
            &mut self.ccd,
            &(),
            &(),
        );
    }
}

/// The passive spring and damper of the hinge that moves `child`: the multibody's own
/// implicit joint spring (backward Euler in generalized coordinates) and joint damping. A joint
/// motor would do the same explicitly through the velocity solver, which injects energy into
/// the gram-scale phalanges and went unstable.
fn set_passive_spring(
    joints: &mut MultibodyJointSet,
    child: RigidBodyHandle,
    stiffness: f32,
    damping: f32,
) {
    let Some((multibody, id)) = hinge_multibody(joints, child) else {
        return;
    };
    let Some(link) = multibody.link_mut(id) else {
        return;
    };
    link.joint.set_spring(REVOLUTE_DOF, stiffness, 0.0);
    let dof = link.assembly_id();
    multibody.damping_mut()[dof] = damping;
}

/// A revolute joint's free coordinate is its angular X axis.
const REVOLUTE_DOF: usize = 3;

/// The multibody holding the hinge that moves `child`, and that hinge's link index in it.
fn hinge_multibody(
    joints: &mut MultibodyJointSet,
    child: RigidBodyHandle,
) -> Option<(&mut Multibody, usize)> {
    let &link_id = joints.rigid_body_link(child)?;
    Some((joints.get_multibody_mut(link_id.multibody)?, link_id.id))
}

//! Forward dynamics of the muscle-driven hand (the thesis's Chapter 3).
//!
//! [`HandSim`] builds the model's rigid bodies and hinges as a rapier3d multibody (reduced
//! coordinates, the forearm fixed), drives each muscle as a Hill-type actuator
//! ([`hill::HillParams`]) whose tension pulls along its whole B-spline path, and steps frame
//! by frame (in equal physics steps of at most [`SimParams::max_step`]) from an activation
//! [`Timeline`], producing one [`PoseSnapshot`] per frame. With [`HandSim::track`], a
//! controller ([`control`]) chooses the activations of the muscles the timeline leaves free
//! so that the joints follow target poses ([`PoseTargets`]); a step that blows up is a
//! [`SimFault`].
#![deny(missing_docs)]

mod activation;
mod collision;
pub mod control;
pub mod fault;
mod hand;
pub mod hill;
pub mod params;
pub mod peak_forces;
mod snapshot;
pub mod targets;
pub mod timeline;
pub mod virtual_work;
mod world;

pub use collision::{HullSources, MAX_HULL_POINTS, collision_shape_points, thin_for_hull};
pub use control::ControlParams;
pub use fault::{Fault, SimFault};
pub use hand::{HandSim, SimOptions, hill_params};
pub use params::SimParams;
pub use snapshot::{MuscleState, PoseSnapshot};
pub use targets::{PoseTargets, Target, TargetTrack};
pub use timeline::{Timeline, Track};

/// Why a simulation could not be set up.
#[derive(Debug, thiserror::Error)]
#[error("{message}")]
pub struct SimError {
    /// What kind of problem it is.
    pub kind: SimErrorKind,
    /// What is wrong and what would be valid.
    pub message: String,
}

/// The kinds of [`SimError`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[non_exhaustive]
pub enum SimErrorKind {
    /// The frame rate is not a positive number.
    FrameRate,
    /// The simulator's parameters are unusable.
    Params,
    /// A locked joint the model does not have.
    UnknownJoint,
    /// The timeline does not match the model's muscles.
    Timeline,
    /// The model needs a parameter it does not give (a peak force, a joint stiffness).
    MissingParameter,
    /// The model's joints cannot be built (a loop).
    Model,
    /// The rest pose already gives non-finite lengths or forces.
    Unstable,
}

impl SimError {
    /// An error of `kind`.
    pub fn new(kind: SimErrorKind, message: impl Into<String>) -> Self {
        Self {
            kind,
            message: message.into(),
        }
    }
}

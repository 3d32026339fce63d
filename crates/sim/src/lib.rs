//! Forward dynamics of the muscle-driven hand (the thesis's Chapter 3).
//!
//! [`HandSim`] builds the model's rigid bodies and hinges as a rapier3d multibody (reduced
//! coordinates, the forearm fixed), drives each muscle as a Hill-type actuator
//! ([`hill::HillParams`]) whose tension pulls along its whole B-spline path, and steps frame
//! by frame from an activation [`Timeline`], producing one [`PoseSnapshot`] per frame.
#![deny(missing_docs)]

mod activation;
mod collision;
mod hand;
pub mod hill;
pub mod params;
pub mod peak_forces;
mod snapshot;
pub mod timeline;
pub mod virtual_work;
mod world;

pub use collision::collision_shape_points;
pub use hand::{HandSim, SimOptions, hill_params};
pub use params::SimParams;
pub use snapshot::{MuscleState, PoseSnapshot};
pub use timeline::{Timeline, Track};

/// Why a simulation could not be set up.
#[derive(Debug, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// The options or the model cannot be simulated.
    #[error("{0}")]
    Invalid(String),
}

//! A simulation that went wrong: what went first, and when.

use std::fmt;

use hand_model::{BodyId, JointId, MuscleId};

/// How far past its range a joint may stay (degrees) for up to [`RANGE_DWELL_S`]. rapier's
/// joint limits are constraints solved once per step, and the muscle forces enter each step
/// explicitly, so a step of full activation against a stop overshoots it for a step or two
/// before the limit pulls it back (measured: with every muscle switched fully on at t = 0,
/// the middle DIP swings 124 degrees past its stop for one 1/144 s step; with the index,
/// thumb and wrist flexors, the index PIP 17 degrees). A blown-up simulation stays out.
pub const RANGE_TOLERANCE_DEG: f32 = 10.0;

/// How long a joint may stay more than [`RANGE_TOLERANCE_DEG`] outside its range before the
/// simulation counts as unstable (s): 50 ms, seven steps at the default step and several at
/// any frame rate, far longer than a stop's overshoot lasts.
pub const RANGE_DWELL_S: f64 = 0.05;

/// The first thing found wrong in a step.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Fault {
    /// A body's position or velocity is not finite.
    Body {
        /// The body.
        body: BodyId,
    },
    /// A joint stayed more than [`RANGE_TOLERANCE_DEG`] outside its range for longer than
    /// [`RANGE_DWELL_S`].
    Joint {
        /// The joint.
        joint: JointId,
        /// Its angle (degrees).
        angle_deg: f32,
    },
    /// A muscle's length, lengthening rate or tension is not finite.
    Muscle {
        /// The muscle.
        muscle: MuscleId,
        /// Which quantity.
        quantity: &'static str,
    },
}

/// A fault and the simulated time it was found at.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[error("the simulation went unstable at t = {time:.4} s: {what}")]
pub struct SimFault {
    /// Simulated time (s).
    pub time: f64,
    /// What went wrong first.
    pub what: Fault,
}

impl Fault {
    /// The fault in words, with the model's names.
    pub fn describe(&self, model: &hand_model::Model) -> String {
        match *self {
            Fault::Body { body } => format!(
                "body `{}` has a non-finite position or velocity",
                model.bodies[body].name
            ),
            Fault::Joint { joint, angle_deg } => {
                let j = model.joint_at(joint);
                let [lo, hi] = j.range_deg;
                format!(
                    "joint `{}` is at {angle_deg:.1} degrees, more than {RANGE_TOLERANCE_DEG} degrees outside its range [{lo}, {hi}] for over {} ms",
                    j.name,
                    RANGE_DWELL_S * 1000.0
                )
            }
            Fault::Muscle { muscle, quantity } => format!(
                "muscle `{}` has a non-finite {quantity}",
                model.muscles[muscle].id
            ),
        }
    }
}

impl fmt::Display for Fault {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Fault::Body { body } => write!(f, "body {body} has a non-finite position or velocity"),
            Fault::Joint { joint, angle_deg } => write!(
                f,
                "joint {joint} is at {angle_deg:.1} degrees, far outside its range"
            ),
            Fault::Muscle { muscle, quantity } => {
                write!(f, "muscle {muscle} has a non-finite {quantity}")
            }
        }
    }
}

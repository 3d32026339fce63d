//! A simulation that went wrong: what went first, and when.

use std::fmt;

/// How far past its range a joint may be pushed (the limits are soft under large forces)
/// before the simulation counts as unstable (degrees).
pub const RANGE_TOLERANCE_DEG: f32 = 10.0;

/// The first thing found wrong in a step.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Fault {
    /// A body's position or velocity is not finite (index into `Model::bodies`).
    Body {
        /// The body.
        body: usize,
    },
    /// A joint is more than [`RANGE_TOLERANCE_DEG`] outside its range (index in
    /// `Model::joints` order).
    Joint {
        /// The joint.
        joint: usize,
        /// Its angle (degrees).
        angle_deg: f32,
    },
    /// A muscle's length, lengthening rate or tension is not finite.
    Muscle {
        /// The muscle (index into `Model::muscles`).
        muscle: usize,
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
                let (_, j) = model.joints().nth(joint).expect("joint index");
                let [lo, hi] = j.range_deg;
                format!(
                    "joint `{}` is at {angle_deg:.1} degrees, more than {RANGE_TOLERANCE_DEG} degrees outside its range [{lo}, {hi}]",
                    j.name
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
                "joint {joint} is at {angle_deg:.1} degrees, more than {RANGE_TOLERANCE_DEG} degrees outside its range"
            ),
            Fault::Muscle { muscle, quantity } => {
                write!(f, "muscle {muscle} has a non-finite {quantity}")
            }
        }
    }
}

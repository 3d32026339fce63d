//! `muscle_color`: what a muscle's colour shows, as OpenSim Creator offers it: its activation,
//! its tension as a fraction of its peak force, or its strain from rest length.

/// The strain (fraction of rest length) at which the length map saturates: the finger
/// muscles' paths change by up to about 10 % over their joints' ranges.
pub const STRAIN_AT_FULL_COLOUR: f32 = 0.10;

/// What the muscles' colours show.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum MuscleColor {
    /// Activation in [0, 1], slate blue to red.
    #[default]
    Activation,
    /// Tension over peak isometric force, slate blue to red.
    Force,
    /// Strain from rest length, orange (shortened) through grey to blue (lengthened), full
    /// colour at [`STRAIN_AT_FULL_COLOUR`].
    Length,
    /// No quantity: the materials of an anatomical plate, bellies red-brown and tendons pale.
    Anatomy,
}

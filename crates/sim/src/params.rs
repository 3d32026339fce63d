//! The simulator's tunables, with units and sources.

/// Passive joint properties and integration settings, in one place.
///
/// Bone-only segment masses are grams, and the muscles pull with tens to hundreds of newtons,
/// so a hinge is a stiff, heavily damped system. Its passive spring and damper are the
/// multibody joint's own, integrated implicitly in generalized coordinates, which keeps it
/// stable at a few steps per frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SimParams {
    /// The longest physics step (s). Each output frame is split into the fewest equal steps
    /// no longer than this, so the step does not depend on the frame rate and the last step
    /// ends exactly on the frame's time; muscle lengths, velocities and forces are recomputed
    /// in every step. Default 1/144 s, six steps per 1/24 s frame (0.7 ms per frame on a
    /// 2-core machine): the muscle forces enter each step explicitly, the passive joint
    /// springs and dampers implicitly; 1/96 s was already stable in the single-finger tests,
    /// 1/144 s passes every stability test, at any frame rate.
    pub max_step: f32,
    /// Passive rotational stiffness of each joint kind in flexion (N mm/rad, for angles
    /// above rest). Finger joints: the stiffness at which the finger's flexors at full
    /// activation reach about two thirds of the joint's range, so activation maps to pose
    /// smoothly instead of slamming every joint into its stop (measured passive MCP
    /// stiffness is 10-30 times lower, Kamper et al. 2002, J. Biomech. 35; the difference
    /// stands for the antagonists' co-contraction tone).
    pub stiffness: JointTable,
    /// Passive rotational stiffness in extension (N mm/rad, for angles below rest): the
    /// spring is bilinear, softer on the extension side. Finger joints MCP 800, PIP 1200,
    /// DIP 350: the stiffnesses at which a finger's extensors at full activation reach the
    /// thesis's "fully extended" muscle lengths (Tables 5.1-5.5: simulated over tabulated
    /// length change from rest, median 1.07 over the 19 digit muscles, none under 0.57).
    /// The extensors are 3-4 times weaker than the flexors (Holzbaur et al. 2005), so one
    /// stiffness for both directions either keeps the fingers from extending or lets the
    /// flexors slam them into their stops; passive joint moments are asymmetric in the
    /// same way (Kamper et al. 2002). Thumb and wrist as in flexion.
    pub extension_stiffness: JointTable,
    /// Time constant of each joint's passive damper (s): damping = stiffness * this. Default
    /// 0.15 s: a finger follows a step in activation to 90 % in about 0.4 s, the pace of a
    /// deliberate gesture rather than a twitch.
    pub damping_time: f32,
    /// Mass of the light link between a body's two hinges (kg) where the model file gives
    /// none. Default 1 g: on the hinge axis it adds no gravity torque, and its inertia (a
    /// 5 mm sphere, 0.01 kg mm^2) is under 1 % of the lightest subtree it turns (a finger
    /// from its MCP).
    pub link_mass: f32,
    /// Activation rise time constant when activation dynamics are on (s). Default 10 ms
    /// (Zajac 1989, Crit. Rev. Biomed. Eng. 17: 10-20 ms).
    pub activation_rise: f32,
    /// Activation fall time constant (s). Default 40 ms (Zajac 1989: 30-50 ms).
    pub activation_fall: f32,
}

/// One value per kind of joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointTable {
    /// Finger metacarpophalangeal joints.
    pub mcp: f32,
    /// Finger proximal interphalangeal joints.
    pub pip: f32,
    /// Finger distal interphalangeal joints.
    pub dip: f32,
    /// Thumb metacarpophalangeal joint.
    pub thumb_mcp: f32,
    /// Thumb interphalangeal joint.
    pub thumb_ip: f32,
    /// Both wrist axes.
    pub wrist: f32,
}

impl JointTable {
    /// The value for a joint by its model name (`index.mcp`, `thumb.ip`, `wrist.flexion`);
    /// `None` for a name that is not one of the thesis hand's joints.
    pub fn for_joint(&self, name: &str) -> Option<f32> {
        const FINGERS: [&str; 4] = ["index", "middle", "ring", "little"];
        let (digit, joint) = name.split_once('.')?;
        match (digit, joint) {
            ("thumb", "mcp") => Some(self.thumb_mcp),
            ("thumb", "ip") => Some(self.thumb_ip),
            ("wrist", "flexion" | "abduction") => Some(self.wrist),
            (f, "mcp") if FINGERS.contains(&f) => Some(self.mcp),
            (f, "pip") if FINGERS.contains(&f) => Some(self.pip),
            (f, "dip") if FINGERS.contains(&f) => Some(self.dip),
            _ => None,
        }
    }
}

impl SimParams {
    /// The number of equal physics steps in a frame of `frame_dt` seconds: the fewest that
    /// keep each step at most [`SimParams::max_step`].
    pub fn steps_per_frame(&self, frame_dt: f64) -> u32 {
        // A frame a hair longer than a whole number of steps (rounding in 1/fps) does not
        // earn an extra step.
        let steps = (frame_dt / f64::from(self.max_step) * (1.0 - 1e-9)).ceil();
        steps.clamp(1.0, f64::from(u32::MAX)) as u32
    }
}

impl Default for SimParams {
    fn default() -> Self {
        Self {
            max_step: 1.0 / 144.0,
            stiffness: JointTable {
                mcp: 2500.0,
                pip: 1500.0,
                dip: 500.0,
                thumb_mcp: 1200.0,
                thumb_ip: 400.0,
                wrist: 1600.0,
            },
            extension_stiffness: JointTable {
                mcp: 800.0,
                pip: 1200.0,
                dip: 350.0,
                thumb_mcp: 1200.0,
                thumb_ip: 400.0,
                wrist: 1600.0,
            },
            damping_time: 0.15,
            link_mass: 1e-3,
            activation_rise: 0.010,
            activation_fall: 0.040,
        }
    }
}

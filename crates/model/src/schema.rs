//! The model file as written on disk (YAML), before validation.
//!
//! Every name and list that validation can reject is wrapped in [`Spanned`] so its error can
//! point at the line it came from. Unknown keys are errors everywhere.

use serde::Deserialize;
use serde_saphyr::Spanned;

/// The whole model file.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModelFile {
    /// A label for the model.
    pub name: String,
    /// Density of bone in kg/mm^3, used for masses and inertias from mesh volumes.
    pub bone_density: Spanned<f32>,
    /// Every bone: its rigid body, its pivot and its mesh.
    pub bones: Vec<BoneEntry>,
    /// The rigid bodies in tree order, the root first.
    pub bodies: Vec<BodyEntry>,
    /// The muscles and their control points.
    pub muscles: Spanned<Vec<MuscleEntry>>,
    /// Named muscle groups.
    #[serde(default)]
    pub groups: Vec<GroupEntry>,
    /// The skin mesh at rest, relative to the model file (optional: scenes with `skin` need
    /// it).
    #[serde(default)]
    pub skin: Option<Spanned<String>>,
}

/// One bone of Table B.1.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoneEntry {
    /// The bone's name (`lsul003` ...).
    pub name: Spanned<String>,
    /// The rigid body the bone belongs to.
    pub body: Spanned<String>,
    /// What the bone is, in words.
    #[serde(default)]
    pub part: String,
    /// The pivot of Table B.1 (mm).
    pub pivot: [f32; 3],
    /// The mesh file, relative to the model file.
    pub mesh: Spanned<String>,
}

/// One rigid body.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodyEntry {
    /// The body's name.
    pub name: Spanned<String>,
    /// The body it hangs from; absent for the fixed root.
    #[serde(default)]
    pub parent: Option<Spanned<String>>,
    /// The hinge axes connecting it to its parent, applied in order (one or two).
    #[serde(default)]
    pub joints: Option<Spanned<Vec<JointEntry>>>,
    /// Mass of the light link between a body's two hinges (kg); the simulator's default
    /// (1 g) when absent. Only a body with two joints has a link.
    #[serde(default)]
    pub link_mass: Option<Spanned<f32>>,
    /// A distal phalanx's fingertip: the pulp, in rest-pose coordinates (mm), which telemetry
    /// follows as `tip.<digit>.x/y/z`.
    #[serde(default)]
    pub tip: Option<Spanned<[f32; 3]>>,
}

/// One hinge axis.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointEntry {
    /// The joint's name (`index.mcp` ...).
    pub name: Spanned<String>,
    /// A point on the axis (mm).
    pub position: [f32; 3],
    /// The axis direction; positive rotation about it is flexion (or radial deviation).
    pub axis: Spanned<[f32; 3]>,
    /// Lower and upper limit in degrees from the rest pose.
    pub range: Spanned<[f32; 2]>,
    /// Passive rotational stiffness (N mm/rad); the simulator's default for the joint's
    /// kind when absent (required for joints the thesis hand does not have).
    #[serde(default)]
    pub stiffness: Option<Spanned<f32>>,
    /// How many times stiffer the hinge is when its body's other hinge is flexed 90 degrees
    /// (the MCP's collateral ligaments, taut in flexion); only on the first of two hinges.
    #[serde(default)]
    pub tightens_in_flexion: Option<Spanned<f32>>,
    /// Whether the pose controller leaves the hinge to its spring and the muscles that cross
    /// it unless a scene's poses name it (an accessory motion, such as the palm's cupping,
    /// that follows the grip).
    #[serde(default)]
    pub free_unless_posed: bool,
    /// Whether a scene keyed by activations that gives no `hold` list holds the hinge at rest
    /// with the muscles it does not key (a joint the thesis's muscles also move, which its
    /// scenes never meant to).
    #[serde(default)]
    pub held_in_activation_scenes: bool,
    /// How much the pose controller weighs a degree off this hinge against a degree off the
    /// others (1 when absent).
    #[serde(default)]
    pub tracking_weight: Option<Spanned<f32>>,
}

/// One muscle.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MuscleEntry {
    /// The muscle's id (`mla005k` ...).
    pub id: Spanned<String>,
    /// Control points from insertion to origin.
    pub points: Spanned<Vec<PointEntry>>,
    /// Peak isometric force (N); the simulator's table value for the thesis's muscles when
    /// absent (required for other muscles unless `hill` gives every force parameter).
    #[serde(default)]
    pub peak_force: Option<Spanned<f32>>,
    /// Physiological cross-sectional area (cm^2): the drawn belly's thickness.
    #[serde(default)]
    pub pcsa: Option<Spanned<f32>>,
    /// Where the fibres end and the tendon begins (the musculotendinous junction), as a
    /// fraction of the path's rest length from the origin, in (0, 1).
    #[serde(default)]
    pub junction: Option<Spanned<f32>>,
    /// Hill-model parameters overriding the simulator's defaults.
    #[serde(default)]
    pub hill: Option<HillEntry>,
}

/// One control point riding on a bone.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointEntry {
    /// The bone the point moves with.
    pub bone: Spanned<String>,
    /// Its rest position (mm).
    pub at: [f32; 3],
    /// The fraction of its body's hinge angle it turns through, if not all of it.
    #[serde(default)]
    pub share: Option<Spanned<f32>>,
    /// Whether a pulley holds it to the bones either side of its body's hinges.
    #[serde(default)]
    pub pulley: Option<Spanned<bool>>,
}

/// Per-muscle Hill parameters (each optional).
#[derive(Clone, Copy, Debug, Default, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct HillEntry {
    /// Passive elastic scale `k_s` (N).
    pub k_s: Option<f32>,
    /// Passive exponential shape `k_c` (dimensionless).
    pub k_c: Option<f32>,
    /// Passive damping `k_d` (N per unit strain rate, s).
    pub k_d: Option<f32>,
    /// Contractile stiffness `k_max` (N/mm).
    pub k_max: Option<f32>,
}

/// A named set of muscles.
#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GroupEntry {
    /// The group's name (`index.flexors` ...).
    pub name: Spanned<String>,
    /// Its muscles' ids.
    pub muscles: Vec<Spanned<String>>,
}

//! The validated anatomy: bones, rigid bodies, joints, muscles and muscle groups.

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use glam::Vec3;
use serde_saphyr::Spanned;

use crate::diagnostic::{
    InputError, InputErrorKind, SourcePos, parse_yaml, quote, read_text, suggestion,
};
use crate::ids::{BodyId, BoneId, JointId, MuscleId};
use crate::schema::{BodyEntry, HillEntry, JointEntry, ModelFile, MuscleEntry, PointEntry};
use crate::spline::{MIN_CONTROL_POINTS, SplinePath};

/// The largest coordinate a model may use (mm, each axis, either sign): 10 m. The thesis's
/// coordinates lie within 2 m of the origin; beyond this bound f32 positions lose sub-0.01 mm
/// precision and the simulation would be meaningless.
pub const MAX_COORDINATE_MM: f32 = 10_000.0;

/// The shortest muscle path at rest (mm): the thesis's shortest muscles, the thumb's and
/// fingers' short tendons, are tens of millimetres long, so a path under a millimetre is a
/// muscle whose control points coincide.
pub const MIN_MUSCLE_LENGTH_MM: f32 = 1.0;

/// The least angle between a body's two hinge axes (degrees): closer than this, the two move
/// the body about nearly one line (the wrist's are 90 degrees apart, MyoHand's thumb CMC axes
/// 99).
pub const MIN_AXIS_ANGLE_DEG: f32 = 5.0;

/// Whether every component of `p` is finite and within [`MAX_COORDINATE_MM`].
pub fn within_bounds(p: Vec3) -> bool {
    p.is_finite() && p.abs().max_element() <= MAX_COORDINATE_MM
}

/// The largest physiological cross-sectional area a model file may give a muscle (cm^2): well
/// above the largest human muscle's (the soleus, about 230 cm^2 by Fukunaga et al. 1992).
pub const MAX_PCSA_CM2: f32 = 500.0;

/// How far apart (mm) a body's hinges may pass and still count as turning about one point,
/// for a control point's `share` of their turn (the wrist's and the MCPs' two hinges share
/// their position exactly).
pub const SHARED_PIVOT_TOLERANCE_MM: f32 = 0.01;

/// One bone: part of exactly one rigid body, drawn with one mesh.
#[derive(Clone, Debug)]
pub struct Bone {
    /// Name from Table B.1 (`lsul003` ...).
    pub name: String,
    /// The rigid body it belongs to.
    pub body: BodyId,
    /// What the bone is, in words (`Index : Proximal Phalanx`).
    pub part: String,
    /// Table B.1's pivot (mm).
    pub pivot: Vec3,
    /// The mesh path as written in the model file (relative to it).
    pub mesh: String,
}

/// A hinge: one rotational degree of freedom between a body and its parent.
#[derive(Clone, Debug)]
pub struct Joint {
    /// Name (`index.mcp`, `wrist.flexion` ...).
    pub name: String,
    /// The child body the hinge moves (with everything distal to it).
    pub body: BodyId,
    /// A point on the axis, in rest-pose world coordinates (mm).
    pub position: Vec3,
    /// Unit axis; a positive angle is flexion (radial deviation for `wrist.abduction`).
    pub axis: Vec3,
    /// Lower and upper limit, degrees from the rest pose.
    pub range_deg: [f32; 2],
    /// Passive rotational stiffness set in the model file (N mm/rad).
    pub stiffness: Option<f32>,
    /// For the first of a body's two hinges: how many times stiffer it is when the second is
    /// flexed 90 degrees, growing as the square of the sine of that flexion (none: constant).
    pub tightens_in_flexion: Option<f32>,
    /// Whether pose tracking leaves the hinge free unless a pose or track names it.
    pub free_unless_posed: bool,
    /// Whether a scene keyed by activations without a `hold` list holds it at rest.
    pub held_in_activation_scenes: bool,
    /// How much the pose controller weighs a degree off this hinge against one off the
    /// others, where the model file sets it (else 1).
    pub tracking_weight: Option<f32>,
}

impl Joint {
    /// Whether pose tracking holds the hinge, given whether a scene's poses (or a captured
    /// track's columns) name it: always, unless it is `free_unless_posed`.
    pub fn is_tracked(&self, named: bool) -> bool {
        named || !self.free_unless_posed
    }
}

/// A rigid body: a set of bones moving together.
#[derive(Clone, Debug)]
pub struct Body {
    /// Name (`forearm`, `palm`, `index.proximal` ...).
    pub name: String,
    /// The body it is jointed to; `None` for the fixed root (the forearm).
    pub parent: Option<BodyId>,
    /// The hinges from the parent to this body, applied parent-side first (two for the wrist).
    pub joints: Vec<Joint>,
    /// The mass of the light link between its two hinges (kg), where the model file sets it.
    pub link_mass: Option<f32>,
    /// The fingertip pulp it carries (rest pose, mm), for a distal phalanx that names one.
    pub tip: Option<Vec3>,
    /// Its bones.
    pub bones: Vec<BoneId>,
}

/// A muscle control point riding on a bone.
#[derive(Clone, Copy, Debug)]
pub struct ControlPoint {
    /// The bone it moves with.
    pub bone: BoneId,
    /// That bone's body.
    pub body: BodyId,
    /// Rest-pose position (mm).
    pub rest: Vec3,
    /// Where the point follows only part of its body's turn about the body's hinges (one, or two through one point).
    pub share: Option<Share>,
    /// Where a pulley holds the point to the bones either side of its body's hinges.
    pub pulley: Option<Pulley>,
}

/// A control point of a tendon on the inside of a joint's bend, held by a pulley (the
/// fingers' flexor pulleys): it lies on the tendon's line along its own body's bone or along
/// the parent's, whichever bone the tendon runs on at the point, or where the two lines meet
/// once the joint has flexed past it, so that a flexed joint bends the tendon at the corner
/// instead of folding the path back behind the joint.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Pulley {
    /// The body's parent.
    pub parent: BodyId,
    /// A point of the hinges' axes at rest (mm).
    pub pivot: Vec3,
    /// The tendon's direction at the point at rest (unit, from the parent's bone towards the
    /// body's).
    pub along: Vec3,
}

/// A control point that turns with its body through only a fraction of the body's hinge
/// angle, the rest of the way staying with the parent: soft tissue that twists between two
/// bones, as a forearm muscle's belly winds about the ulna when the radius pronates.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Share {
    /// The fraction of the hinge angle the point turns through, in (0, 1).
    pub fraction: f32,
    /// The body's parent, which the point follows wholly.
    pub parent: BodyId,
    /// A point of the hinge's axis at rest (mm): the body turns about it.
    pub pivot: Vec3,
}

/// A muscle: an ordered path of control points from insertion to origin.
#[derive(Clone, Debug)]
pub struct Muscle {
    /// Id (`mla005k` ...).
    pub id: String,
    /// Control points, insertion first (the order of Appendix C).
    pub points: Vec<ControlPoint>,
    /// The B-spline layout over those points.
    pub path: SplinePath,
    /// Length in the rest pose (mm).
    pub rest_length: f32,
    /// Peak isometric force set in the model file (N).
    pub peak_force: Option<f32>,
    /// Physiological cross-sectional area set in the model file (cm^2), at most
    /// [`MAX_PCSA_CM2`].
    pub pcsa: Option<f32>,
    /// The musculotendinous junction set in the model file: the fibres' share of the path's
    /// rest length, from the origin, in (0, 1).
    pub junction: Option<f32>,
    /// Hill parameters set in the model file, overriding the simulator's defaults.
    pub hill: HillEntry,
}

impl Muscle {
    /// The body of the last control point (the proximal attachment).
    pub fn origin_body(&self) -> BodyId {
        self.points[self.points.len() - 1].body
    }

    /// The body of the first control point (the distal attachment).
    pub fn insertion_body(&self) -> BodyId {
        self.points[0].body
    }
}

/// A named set of muscles.
#[derive(Clone, Debug)]
pub struct MuscleGroup {
    /// Name (`index.flexors` ...).
    pub name: String,
    /// Members.
    pub muscles: Vec<MuscleId>,
}

/// The whole validated model.
#[derive(Clone, Debug)]
pub struct Model {
    /// A label for the model.
    pub name: String,
    /// Where it came from (a path, or a label for the embedded default).
    pub source: PathBuf,
    /// Bone density (kg/mm^3).
    pub bone_density: f32,
    /// All bones.
    pub bones: Vec<Bone>,
    /// All bodies, parents before children; body 0 is the fixed root.
    pub bodies: Vec<Body>,
    /// All muscles.
    pub muscles: Vec<Muscle>,
    /// All named groups.
    pub groups: Vec<MuscleGroup>,
    /// The skin mesh path as written in the model file (relative to it), if it has one.
    pub skin: Option<String>,
    /// The reflection that made this model from its file's ([`Model::mirrored`]: a right
    /// hand from a left one); the meshes loaded for it are reflected by it too.
    pub mirror: Option<crate::mirror::Mirror>,
}

impl Model {
    /// Parses and validates a model from YAML text; `file` names it in errors.
    pub fn from_yaml(file: &Path, text: &str) -> Result<Self, InputError> {
        let raw: ModelFile = parse_yaml(file, text)?;
        Builder { file }.build(raw)
    }

    /// Reads and validates a model file.
    pub fn load(path: &Path) -> Result<Self, InputError> {
        Self::from_yaml(path, &read_text(path, "model file")?)
    }

    /// Every joint with its id, in body order (each body's joints parent-side first).
    pub fn joints(&self) -> impl Iterator<Item = (JointId, &Joint)> {
        self.bodies
            .iter()
            .flat_map(|b| &b.joints)
            .enumerate()
            .map(|(i, j)| (JointId::new(i), j))
    }

    /// Every body with its id, parents before children.
    pub fn body_ids(&self) -> impl DoubleEndedIterator<Item = BodyId> + ExactSizeIterator {
        BodyId::all(self.bodies.len())
    }

    /// Every muscle with its id, in model order.
    pub fn muscle_ids(&self) -> impl DoubleEndedIterator<Item = MuscleId> + ExactSizeIterator {
        MuscleId::all(self.muscles.len())
    }

    /// The number of degrees of freedom (one per hinge).
    pub fn dof(&self) -> usize {
        self.bodies.iter().map(|b| b.joints.len()).sum()
    }

    /// The joint with this id (one of this model's).
    pub fn joint_at(&self, id: JointId) -> &Joint {
        self.bodies
            .iter()
            .flat_map(|b| &b.joints)
            .nth(id.index())
            .expect("a joint id of this model")
    }

    /// The joint with this name.
    pub fn joint(&self, name: &str) -> Option<(JointId, &Joint)> {
        self.joints().find(|(_, j)| j.name == name)
    }

    /// The body with this name.
    pub fn body(&self, name: &str) -> Option<BodyId> {
        self.bodies
            .iter()
            .position(|b| b.name == name)
            .map(BodyId::new)
    }

    /// The muscle with this id.
    pub fn muscle(&self, id: &str) -> Option<MuscleId> {
        self.muscles
            .iter()
            .position(|m| m.id == id)
            .map(MuscleId::new)
    }

    /// The group with this name.
    pub fn group(&self, name: &str) -> Option<&MuscleGroup> {
        self.groups.iter().find(|g| g.name == name)
    }

    /// The names of the groups a muscle belongs to, in model order.
    pub fn groups_of(&self, muscle: MuscleId) -> Vec<&str> {
        self.groups
            .iter()
            .filter(|g| g.muscles.contains(&muscle))
            .map(|g| g.name.as_str())
            .collect()
    }

    /// Whether `body` is part of the forearm, which the hand hangs from: proximal of the
    /// wrist (the fixed root in the thesis hand; radius and ulna in the 25-degree hand), or
    /// the root where the model has no `wrist.flexion`.
    pub fn is_forearm(&self, body: BodyId) -> bool {
        match self.joint("wrist.flexion") {
            Some((_, wrist)) => wrist.body != body && self.is_ancestor(body, wrist.body),
            None => self.bodies[body].parent.is_none(),
        }
    }

    /// Whether `ancestor` is `body` or lies on the path from `body` to the root.
    pub fn is_ancestor(&self, ancestor: BodyId, mut body: BodyId) -> bool {
        loop {
            if body == ancestor {
                return true;
            }
            match self.bodies[body].parent {
                Some(p) => body = p,
                None => return false,
            }
        }
    }
}

/// Turns a parsed [`ModelFile`] into a [`Model`], reporting the first problem found.
struct Builder<'a> {
    file: &'a Path,
}

impl Builder<'_> {
    fn err<T>(&self, at: &Spanned<T>, field: String, message: impl Into<String>) -> InputError {
        InputError::new(self.file, SourcePos::of(at), field, message)
    }

    fn out_of_bounds<T>(&self, at: &Spanned<T>, field: String) -> InputError {
        self.err(
            at,
            field,
            format!("must be a point [x, y, z] of finite numbers within ±{MAX_COORDINATE_MM} mm"),
        )
        .kind(InputErrorKind::OutOfRange)
    }

    /// An optional parameter that must lie in the open interval `range`, checked.
    fn within(
        &self,
        value: &Option<Spanned<f32>>,
        field: String,
        what: &str,
        (lo, hi): (f32, f32),
    ) -> Result<Option<f32>, InputError> {
        match value {
            Some(v) if !(v.value.is_finite() && v.value > lo && v.value < hi) => Err(self
                .err(
                    v,
                    field,
                    format!(
                        "{} is not a {what}: give a number greater than {lo} and less than {hi}",
                        v.value
                    ),
                )
                .kind(InputErrorKind::OutOfRange)),
            Some(v) => Ok(Some(v.value)),
            None => Ok(None),
        }
    }

    /// An optional positive parameter (`peak_force`, `stiffness`), checked.
    fn positive(
        &self,
        value: &Option<Spanned<f32>>,
        field: String,
        what: &str,
    ) -> Result<Option<f32>, InputError> {
        match value {
            Some(v) if !(v.value.is_finite() && v.value > 0.0) => Err(self
                .err(
                    v,
                    field,
                    format!("{} is not a {what}: give a finite number > 0", v.value),
                )
                .kind(InputErrorKind::OutOfRange)),
            Some(v) => Ok(Some(v.value)),
            None => Ok(None),
        }
    }

    fn build(&self, raw: ModelFile) -> Result<Model, InputError> {
        if !(raw.bone_density.value.is_finite() && raw.bone_density.value > 0.0) {
            return Err(self.err(
                &raw.bone_density,
                "bone_density".into(),
                "must be a positive density in kg/mm^3 (bone is about 1.9e-6)",
            ));
        }
        let mut bodies = self.bodies(&raw)?;
        let body_index: HashMap<&str, BodyId> = raw
            .bodies
            .iter()
            .enumerate()
            .map(|(i, b)| (b.name.value.as_str(), BodyId::new(i)))
            .collect();
        let bones = self.bones(&raw, &body_index)?;
        for (i, bone) in bones.iter().enumerate() {
            bodies[bone.body].bones.push(BoneId::new(i));
        }
        if let Some((i, empty)) = bodies.iter().enumerate().find(|(_, b)| b.bones.is_empty()) {
            return Err(self.err(
                &raw.bodies[i].name,
                format!("bodies[{i}]"),
                format!(
                    "body `{}` has no bones; every body needs at least one",
                    empty.name
                ),
            ));
        }
        let muscles = self.muscles(&raw, &bones, &bodies)?;
        let groups = self.groups(&raw, &muscles)?;
        Ok(Model {
            name: raw.name,
            source: self.file.to_path_buf(),
            bone_density: raw.bone_density.value,
            bones,
            bodies,
            muscles,
            groups,
            skin: raw.skin.map(|s| s.value),
            mirror: None,
        })
    }

    fn bodies(&self, raw: &ModelFile) -> Result<Vec<Body>, InputError> {
        let mut index: HashMap<&str, usize> = HashMap::new();
        let mut joint_names: HashSet<&str> = HashSet::new();
        let mut bodies = Vec::with_capacity(raw.bodies.len());
        for (i, entry) in raw.bodies.iter().enumerate() {
            let name = entry.name.value.as_str();
            if index.insert(name, i).is_some() {
                return Err(self.err(
                    &entry.name,
                    format!("bodies[{i}].name"),
                    format!("duplicate body name `{name}`"),
                ));
            }
            let parent = self.parent(raw, i, entry, &index)?;
            let joints = entry.joints.as_ref().map_or(&[][..], |j| &j.value[..]);
            let expected = if parent.is_some() { 1..=2 } else { 0..=0 };
            if !expected.contains(&joints.len()) {
                let message = if parent.is_some() {
                    format!(
                        "body `{name}` has {} joints; a jointed body needs one or two hinge axes",
                        joints.len()
                    )
                } else {
                    "the fixed root body cannot have joints".to_string()
                };
                let at = entry
                    .joints
                    .as_ref()
                    .map_or(SourcePos::of(&entry.name), SourcePos::of);
                return Err(InputError::new(
                    self.file,
                    at,
                    format!("bodies[{i}].joints"),
                    message,
                ));
            }
            let mut built = Vec::with_capacity(joints.len());
            for (k, j) in joints.iter().enumerate() {
                let field = format!("bodies[{i}].joints[{k}]");
                if !joint_names.insert(j.name.value.as_str()) {
                    return Err(self.err(
                        &j.name,
                        format!("{field}.name"),
                        format!("duplicate joint name `{}`", j.name.value),
                    ));
                }
                let mut joint = self.joint(j, BodyId::new(i), &field)?;
                joint.tightens_in_flexion = self.tightening(j, k, joints.len(), &field)?;
                if let Some(first) = built.first() {
                    self.check_apart(first, &joint, j, &field)?;
                }
                built.push(joint);
            }
            let link_mass = self.link_mass(entry, built.len(), i)?;
            let tip = match &entry.tip {
                Some(t) if !within_bounds(Vec3::from_array(t.value)) => {
                    return Err(self.out_of_bounds(t, format!("bodies[{i}].tip")));
                }
                t => t.as_ref().map(|t| Vec3::from_array(t.value)),
            };
            bodies.push(Body {
                name: name.to_string(),
                parent,
                joints: built,
                link_mass,
                tip,
                bones: Vec::new(),
            });
        }
        if bodies.is_empty() {
            return Err(InputError::new(
                self.file,
                SourcePos::default(),
                "bodies",
                "the model needs at least one body",
            ));
        }
        Ok(bodies)
    }

    /// The link mass of body `i` (`entry`, with `joints` hinges): positive, and only on a
    /// body with two hinges, which is the only kind with a link.
    fn link_mass(
        &self,
        entry: &BodyEntry,
        joints: usize,
        i: usize,
    ) -> Result<Option<f32>, InputError> {
        let field = format!("bodies[{i}].link_mass");
        let mass = self.positive(&entry.link_mass, field.clone(), "link mass in kg")?;
        match (&entry.link_mass, joints) {
            (Some(at), n) if n != 2 => Err(self.err(
                at,
                field,
                format!(
                    "body `{}` has {n} joint(s); only a body with two hinges has a link between them to give a mass",
                    entry.name.value
                ),
            )),
            _ => Ok(mass),
        }
    }

    /// The parent of body `i` (`entry`), given the bodies listed before it (`index`): none for
    /// the first body, one listed earlier for every other.
    fn parent(
        &self,
        raw: &ModelFile,
        i: usize,
        entry: &BodyEntry,
        index: &HashMap<&str, usize>,
    ) -> Result<Option<BodyId>, InputError> {
        let name = entry.name.value.as_str();
        Ok(match &entry.parent {
            None if i == 0 => None,
            None => {
                return Err(self.err(
                    &entry.name,
                    format!("bodies[{i}].parent"),
                    format!("body `{name}` needs a parent: only the first body is the fixed root"),
                ));
            }
            Some(p) if i == 0 => {
                return Err(self.err(
                    p,
                    format!("bodies[{i}].parent"),
                    "the first body is the fixed root and has no parent",
                ));
            }
            Some(p) => match index.get(p.value.as_str()) {
                Some(&parent) if parent != i => Some(BodyId::new(parent)),
                _ => {
                    let earlier = raw.bodies[..i].iter().map(|b| b.name.value.as_str());
                    return Err(self.err(
                        p,
                        format!("bodies[{i}].parent"),
                        format!(
                            "unknown parent body `{}`: a parent must be listed before its child{}",
                            p.value,
                            suggestion(&p.value, earlier)
                        ),
                    ));
                }
            },
        })
    }

    /// The second axis of a two-axis joint (`second`, written as `entry` at `field`) must not
    /// be within [`MIN_AXIS_ANGLE_DEG`] of the first's line: two nearly parallel hinges in
    /// series move the body about one axis twice and leave it no second degree of freedom.
    fn check_apart(
        &self,
        first: &Joint,
        second: &Joint,
        entry: &JointEntry,
        field: &str,
    ) -> Result<(), InputError> {
        let angle = first
            .axis
            .dot(second.axis)
            .abs()
            .min(1.0)
            .acos()
            .to_degrees();
        if angle >= MIN_AXIS_ANGLE_DEG {
            return Ok(());
        }
        Err(self
            .err(
                &entry.axis,
                format!("{field}.axis"),
                format!(
                    "joint `{}`'s axis is {angle:.1} degrees from `{}`'s, the body's other axis: \
                     a body's two axes must be at least {MIN_AXIS_ANGLE_DEG} degrees apart",
                    second.name, first.name
                ),
            )
            .kind(InputErrorKind::OutOfRange))
    }

    /// One hinge of body `body`, checked; `field` names it in errors.
    fn joint(&self, j: &JointEntry, body: BodyId, field: &str) -> Result<Joint, InputError> {
        if !within_bounds(Vec3::from(j.position)) {
            return Err(self.out_of_bounds(&j.name, format!("{field}.position")));
        }
        let axis = Vec3::from(j.axis.value);
        if !axis.is_finite() || axis.length() < 1e-6 {
            return Err(self.err(
                &j.axis,
                format!("{field}.axis"),
                "must be a non-zero direction [x, y, z]",
            ));
        }
        let [lo, hi] = j.range.value;
        if !(lo.is_finite() && hi.is_finite() && lo <= 0.0 && 0.0 <= hi && lo < hi) {
            return Err(self.err(
                &j.range,
                format!("{field}.range"),
                format!("[{lo}, {hi}] is not a valid range: need [low, high] degrees with low <= 0 <= high, low < high (the rest pose is 0)"),
            ));
        }
        Ok(Joint {
            name: j.name.value.clone(),
            body,
            position: Vec3::from(j.position),
            axis: axis.normalize(),
            range_deg: [lo, hi],
            stiffness: self.positive(
                &j.stiffness,
                format!("{field}.stiffness"),
                "stiffness in N mm/rad",
            )?,
            tightens_in_flexion: None,
            free_unless_posed: j.free_unless_posed,
            held_in_activation_scenes: j.held_in_activation_scenes,
            tracking_weight: self.positive(
                &j.tracking_weight,
                format!("{field}.tracking_weight"),
                "tracking weight (how much a degree off this hinge counts against one off the others)",
            )?,
        })
    }

    /// Joint `k` of a body with `count` hinges: its `tightens_in_flexion`, a finite factor of
    /// at least 1 on the first of two hinges (the one the second's flexion tightens).
    fn tightening(
        &self,
        j: &JointEntry,
        k: usize,
        count: usize,
        field: &str,
    ) -> Result<Option<f32>, InputError> {
        let Some(at) = &j.tightens_in_flexion else {
            return Ok(None);
        };
        let field = format!("{field}.tightens_in_flexion");
        let factor = at.value;
        if !(factor.is_finite() && factor >= 1.0) {
            return Err(self.err(
                at,
                field,
                format!("{factor} is not a stiffening factor: give a number >= 1 (1 leaves the hinge as stiff in flexion as in extension)"),
            ));
        }
        if count != 2 || k != 0 {
            return Err(self.err(
                at,
                field,
                format!(
                    "`{}` is not the first of two hinges: the factor stiffens a hinge as the hinge after it on the same body flexes",
                    j.name.value
                ),
            ));
        }
        Ok(Some(factor))
    }

    fn bones(
        &self,
        raw: &ModelFile,
        body_index: &HashMap<&str, BodyId>,
    ) -> Result<Vec<Bone>, InputError> {
        let mut seen: HashSet<&str> = HashSet::new();
        let mut bones = Vec::with_capacity(raw.bones.len());
        for (i, entry) in raw.bones.iter().enumerate() {
            let name = entry.name.value.as_str();
            if !seen.insert(name) {
                return Err(self.err(
                    &entry.name,
                    format!("bones[{i}].name"),
                    format!("duplicate bone name `{name}`"),
                ));
            }
            let Some(&body) = body_index.get(entry.body.value.as_str()) else {
                return Err(self.err(
                    &entry.body,
                    format!("bones[{i}].body"),
                    format!(
                        "unknown body `{}`{}",
                        entry.body.value,
                        suggestion(&entry.body.value, body_index.keys().copied())
                    ),
                ));
            };
            if !within_bounds(Vec3::from(entry.pivot)) {
                return Err(self.out_of_bounds(&entry.name, format!("bones[{i}].pivot")));
            }
            if entry.mesh.value.trim().is_empty() {
                return Err(self.err(
                    &entry.mesh,
                    format!("bones[{i}].mesh"),
                    "must name an OBJ file",
                ));
            }
            bones.push(Bone {
                name: name.to_string(),
                body,
                part: entry.part.clone(),
                pivot: Vec3::from(entry.pivot),
                mesh: entry.mesh.value.clone(),
            });
        }
        Ok(bones)
    }

    fn muscles(
        &self,
        raw: &ModelFile,
        bones: &[Bone],
        bodies: &[Body],
    ) -> Result<Vec<Muscle>, InputError> {
        let bone_index: HashMap<&str, BoneId> = bones
            .iter()
            .enumerate()
            .map(|(i, b)| (b.name.as_str(), BoneId::new(i)))
            .collect();
        let mut seen: HashSet<&str> = HashSet::new();
        let mut muscles = Vec::with_capacity(raw.muscles.value.len());
        for (i, entry) in raw.muscles.value.iter().enumerate() {
            let id = entry.id.value.as_str();
            let shown = quote(id);
            if !seen.insert(id) {
                return Err(self.err(
                    &entry.id,
                    format!("muscles[{i}].id"),
                    format!("duplicate muscle id `{shown}`"),
                ));
            }
            let count = entry.points.value.len();
            let Some(path) = SplinePath::new(count) else {
                return Err(self.err(
                    &entry.points,
                    format!("muscles[{i}].points"),
                    format!("muscle `{shown}` has {count} control points; a cubic B-spline needs at least {MIN_CONTROL_POINTS}"),
                ));
            };
            let points = self.control_points(i, entry, &bone_index, bones, bodies)?;
            let hill = entry.hill.unwrap_or_default();
            for (name, value) in [
                ("k_s", hill.k_s),
                ("k_c", hill.k_c),
                ("k_d", hill.k_d),
                ("k_max", hill.k_max),
            ] {
                if let Some(v) = value.filter(|v| !(v.is_finite() && *v >= 0.0)) {
                    return Err(self.err(
                        &entry.id,
                        format!("muscles[{i}].hill.{name}"),
                        format!("{v} is not a Hill parameter of muscle `{shown}`: give a finite number >= 0"),
                    ));
                }
            }
            let rest: Vec<Vec3> = points.iter().map(|p| p.rest).collect();
            let rest_length = path.length(&rest);
            if rest_length.is_nan() || rest_length < MIN_MUSCLE_LENGTH_MM {
                return Err(self.err(
                    &entry.points,
                    format!("muscles[{i}].points"),
                    format!(
                        "muscle `{}` is {rest_length} mm long at rest: its control points (nearly) \
                         coincide, so it has no length to shorten and no direction to pull; give \
                         points along its path, at least {MIN_MUSCLE_LENGTH_MM} mm long in all",
                        shown
                    ),
                )
                .kind(InputErrorKind::OutOfRange));
            }
            muscles.push(Muscle {
                id: id.to_string(),
                points,
                path,
                rest_length,
                peak_force: self.positive(
                    &entry.peak_force,
                    format!("muscles[{i}].peak_force"),
                    "peak force in N",
                )?,
                pcsa: self.within(
                    &entry.pcsa,
                    format!("muscles[{i}].pcsa"),
                    "cross-sectional area in cm^2",
                    (0.0, MAX_PCSA_CM2),
                )?,
                junction: self.within(
                    &entry.junction,
                    format!("muscles[{i}].junction"),
                    "fraction of the path",
                    (0.0, 1.0),
                )?,
                hill,
            });
        }
        Ok(muscles)
    }

    /// Muscle `i`'s control points, each on a bone the model has and within bounds.
    fn control_points(
        &self,
        i: usize,
        entry: &MuscleEntry,
        bone_index: &HashMap<&str, BoneId>,
        bones: &[Bone],
        bodies: &[Body],
    ) -> Result<Vec<ControlPoint>, InputError> {
        let mut points = Vec::with_capacity(entry.points.value.len());
        for (k, p) in entry.points.value.iter().enumerate() {
            let Some(&bone) = bone_index.get(p.bone.value.as_str()) else {
                return Err(self.err(
                    &p.bone,
                    format!("muscles[{i}].points[{k}].bone"),
                    format!(
                        "unknown bone `{}`{}",
                        quote(&p.bone.value),
                        suggestion(&p.bone.value, bone_index.keys().copied())
                    ),
                ));
            };
            if !within_bounds(Vec3::from(p.at)) {
                return Err(self.out_of_bounds(&p.bone, format!("muscles[{i}].points[{k}].at")));
            }
            let body = bones[bone.index()].body;
            let share = self.share(p, body, bodies, format!("muscles[{i}].points[{k}].share"))?;
            let pulley = match &p.pulley {
                Some(flag) if flag.value => {
                    let field = format!("muscles[{i}].points[{k}].pulley");
                    if share.is_some() {
                        return Err(self.err(
                            flag,
                            field,
                            "a point held by a pulley cannot also take a share of the turn: give one of `share` and `pulley`".to_string(),
                        ));
                    }
                    Some(self.pulley(entry, k, flag, body, bodies, field)?)
                }
                _ => None,
            };
            points.push(ControlPoint {
                bone,
                body,
                rest: Vec3::from(p.at),
                share,
                pulley,
            });
        }
        Ok(points)
    }

    /// A control point's `pulley`: on a body whose hinges to its parent pass through one
    /// point, between the path's two attachments; its neighbours give the tendon's line at
    /// it, pointed distally (whichever way the path is written).
    fn pulley(
        &self,
        entry: &MuscleEntry,
        k: usize,
        flag: &Spanned<bool>,
        body: BodyId,
        bodies: &[Body],
        field: String,
    ) -> Result<Pulley, InputError> {
        let points = &entry.points.value;
        if k == 0 || k + 1 >= points.len() {
            return Err(self.err(
                flag,
                field,
                "a pulley holds a tendon between its attachments: the first and last points cannot take one".to_string(),
            ));
        }
        let (parent, pivot) = self.hinge_point(flag, body, bodies, field.clone(), "a pulley")?;
        let chord = Vec3::from(points[k + 1].at) - Vec3::from(points[k - 1].at);
        // Distal: from the parent's own pivot to this one, or on to the body's first child's
        // pivot or its tip where the parent is the root.
        let beyond = bodies
            .iter()
            .find(|b| b.parent == Some(body))
            .and_then(|b| b.joints.first().map(|j| j.position))
            .or(bodies[body.index()].tip);
        let distal = match bodies[parent.index()].joints.first() {
            Some(j) => pivot - j.position,
            None => beyond.map_or(chord, |b| b - pivot),
        };
        let along = (chord * chord.dot(distal).signum()).normalize_or_zero();
        if along == Vec3::ZERO {
            return Err(self.err(
                flag,
                field,
                "the points either side of a pulley's point coincide, so the tendon has no direction there: move one".to_string(),
            ));
        }
        Ok(Pulley {
            parent,
            pivot,
            along,
        })
    }

    /// A control point's `share`: strictly between 0 and 1 (at 0 the point belongs on the
    /// parent's bone, at 1 it rides its own rigidly), on a body whose hinges to its parent
    /// (one, or two through a light link) pass through one point.
    fn share(
        &self,
        p: &PointEntry,
        body: BodyId,
        bodies: &[Body],
        field: String,
    ) -> Result<Option<Share>, InputError> {
        let Some(at) = &p.share else {
            return Ok(None);
        };
        let fraction = at.value;
        if !(fraction > 0.0 && fraction < 1.0) {
            return Err(self.err(
                at,
                field,
                format!(
                    "{fraction} is not a share of the hinge's turn: give a number strictly between 0 and 1 (a point that turns wholly with its bone has no share; one that does not turn belongs on the parent's bone)"
                ),
            ));
        }
        let (parent, pivot) = self.hinge_point(at, body, bodies, field, "a share of the turn")?;
        Ok(Some(Share {
            fraction,
            parent,
            pivot,
        }))
    }

    /// The parent of `body` and the point its hinges to the parent pass through, for `what`
    /// (a share of the turn, a pulley) at `at`; an error where the hinges do not meet.
    fn hinge_point<T>(
        &self,
        at: &Spanned<T>,
        body: BodyId,
        bodies: &[Body],
        field: String,
        what: &str,
    ) -> Result<(BodyId, Vec3), InputError> {
        let b = &bodies[body.index()];
        let pivot = b.joints.first().map(|j| j.position);
        let one_pivot = pivot.is_some_and(|p| {
            b.joints
                .iter()
                .all(|j| j.position.distance(p) <= SHARED_PIVOT_TOLERANCE_MM)
        });
        match (b.parent, pivot) {
            (Some(parent), Some(pivot)) if one_pivot => Ok((parent, pivot)),
            _ => Err(self.err(
                at,
                field,
                format!(
                    "body `{}` has {} hinge(s){}; {what} needs a body whose hinges to its parent pass through one point",
                    b.name,
                    b.joints.len(),
                    if b.joints.len() > 1 { " through different points" } else { "" }
                ),
            )),
        }
    }

    fn groups(&self, raw: &ModelFile, muscles: &[Muscle]) -> Result<Vec<MuscleGroup>, InputError> {
        let muscle_index: HashMap<&str, MuscleId> = muscles
            .iter()
            .enumerate()
            .map(|(i, m)| (m.id.as_str(), MuscleId::new(i)))
            .collect();
        let mut seen: HashSet<&str> = HashSet::new();
        let mut groups = Vec::with_capacity(raw.groups.len());
        for (i, entry) in raw.groups.iter().enumerate() {
            let name = entry.name.value.as_str();
            if !seen.insert(name) || muscle_index.contains_key(name) {
                return Err(self.err(
                    &entry.name,
                    format!("groups[{i}].name"),
                    format!(
                        "`{name}` is already a muscle or group name; group names must be unique"
                    ),
                ));
            }
            let mut members = Vec::with_capacity(entry.muscles.len());
            for (k, m) in entry.muscles.iter().enumerate() {
                let Some(&id) = muscle_index.get(m.value.as_str()) else {
                    return Err(self.err(
                        m,
                        format!("groups[{i}].muscles[{k}]"),
                        format!(
                            "unknown muscle `{}`{}",
                            m.value,
                            suggestion(&m.value, muscle_index.keys().copied())
                        ),
                    ));
                };
                members.push(id);
            }
            groups.push(MuscleGroup {
                name: name.to_string(),
                muscles: members,
            });
        }
        Ok(groups)
    }
}

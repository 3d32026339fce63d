//! Named poses: target joint angles by name (`fist`, `point` ...), for pose-keyed scenes.
//!
//! A pose file maps each pose name to a map of joint name to degrees (the telemetry's signs:
//! positive flexes or deviates radially). Joints a pose leaves out are at rest (0), except a
//! model's `free_unless_posed` joints, which a scene's pose tracking leaves free unless one
//! of its poses names them.

use std::collections::HashMap;
use std::path::Path;

use serde_saphyr::Spanned;

use crate::JointId;
use crate::diagnostic::{InputError, InputErrorKind, SourcePos, parse_yaml, quote, suggestion};
use crate::model::Model;

/// The pose file as written.
type PoseFile = HashMap<Spanned<String>, JointAngles>;

/// A pose as written: joint name -> degrees.
pub type JointAngles = HashMap<Spanned<String>, Spanned<f32>>;

/// The built-in pose library (`assets/hand/poses.yaml`).
const DEFAULT_POSES_YAML: &str = include_str!("../../../assets/hand/poses.yaml");

/// The name the built-in pose library goes by in messages.
pub const DEFAULT_POSES_LABEL: &str = "<built-in poses assets/hand/poses.yaml>";

/// One named pose: every joint's target, degrees, in `Model::joints` order.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedPose {
    /// Its name.
    pub name: String,
    /// Target angle of each joint (degrees).
    pub angles_deg: Vec<f32>,
    /// Whether the pose names each joint (one it leaves out is at rest, or free where the
    /// model's joint is `free_unless_posed`).
    pub named: Vec<bool>,
}

/// A set of named poses, checked against a model.
#[derive(Clone, Debug, Default)]
pub struct PoseLibrary {
    /// The poses valid for the model, in name order.
    pub poses: Vec<NamedPose>,
    /// Poses of the file that the model cannot take (a joint it lacks, an angle outside its
    /// range), with why: an error only for a scene that uses them.
    pub unusable: Vec<(String, InputError)>,
}

impl PoseLibrary {
    /// The built-in library, checked against `model`. The file itself must parse; a pose
    /// that does not fit the model (a user's own model with other joints or ranges) is kept
    /// aside in [`PoseLibrary::unusable`].
    pub fn built_in(model: &Model) -> Result<Self, InputError> {
        let file = Path::new(DEFAULT_POSES_LABEL);
        let raw: PoseFile = parse_yaml(file, DEFAULT_POSES_YAML)?;
        let mut entries: Vec<_> = raw.iter().collect();
        entries.sort_by_key(|(name, _)| (name.referenced.line(), name.referenced.column()));
        let mut library = Self::default();
        for (name, joints) in entries {
            match pose_from_map(file, &name.value, &name.value, joints, model) {
                Ok(pose) => library.insert(pose),
                Err(e) => library.unusable.push((name.value.clone(), e)),
            }
        }
        Ok(library)
    }

    /// The pose called `name`: `None` if there is none, the reason if the model cannot
    /// take it.
    pub fn get(&self, name: &str) -> Option<Result<&NamedPose, &InputError>> {
        if let Some(p) = self.poses.iter().find(|p| p.name == name) {
            return Some(Ok(p));
        }
        self.unusable
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, e)| Err(e))
    }

    /// The names, for messages.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.poses
            .iter()
            .map(|p| p.name.as_str())
            .chain(self.unusable.iter().map(|(n, _)| n.as_str()))
    }

    /// Adds (or replaces) one pose.
    pub fn insert(&mut self, pose: NamedPose) {
        self.unusable.retain(|(n, _)| *n != pose.name);
        match self.poses.iter_mut().find(|p| p.name == pose.name) {
            Some(old) => *old = pose,
            None => {
                self.poses.push(pose);
                self.poses.sort_by(|a, b| a.name.cmp(&b.name));
            }
        }
    }
}

/// A joint -> degrees map checked against `model`: names known, angles within range.
/// `field` prefixes the field paths in errors (`named_poses.wave`).
pub fn pose_from_map(
    file: &Path,
    field: &str,
    name: &str,
    joints: &JointAngles,
    model: &Model,
) -> Result<NamedPose, InputError> {
    let mut angles_deg = vec![0.0; model.dof()];
    let mut named = vec![false; model.dof()];
    let mut entries: Vec<_> = joints.iter().collect();
    entries.sort_by_key(|(joint, _)| (joint.referenced.line(), joint.referenced.column()));
    for (joint, angle) in entries {
        let angle_deg = angle.value;
        let i = check_joint_angle(
            file,
            field,
            &joint.value,
            SourcePos::of(joint),
            angle_deg,
            SourcePos::of(angle),
            model,
        )?;
        angles_deg[i.index()] = angle_deg;
        named[i.index()] = true;
    }
    Ok(NamedPose {
        name: name.to_string(),
        angles_deg,
        named,
    })
}

/// Checks that `joint` exists and `angle_deg` lies within its range; returns the joint.
pub fn check_joint_angle(
    file: &Path,
    field: &str,
    joint: &str,
    joint_at: SourcePos,
    angle_deg: f32,
    angle_at: SourcePos,
    model: &Model,
) -> Result<JointId, InputError> {
    let Some((id, j)) = model.joint(joint) else {
        let names = model.joints().map(|(_, j)| j.name.as_str());
        return Err(InputError::new(
            file,
            joint_at,
            format!("{field}.{}", quote(joint)),
            format!(
                "unknown joint `{}`: the model `{}` has none of that name{}",
                quote(joint),
                quote(&model.name),
                suggestion(joint, names)
            ),
        )
        .kind(InputErrorKind::UnknownName));
    };
    let [lo, hi] = j.range_deg;
    if !(angle_deg.is_finite() && (lo..=hi).contains(&angle_deg)) {
        return Err(InputError::new(
            file,
            angle_at,
            format!("{field}.{joint}"),
            format!(
                "{angle_deg} degrees is outside the range of `{joint}`: give degrees in [{lo}, {hi}]"
            ),
        )
        .kind(InputErrorKind::OutOfRange));
    }
    Ok(id)
}

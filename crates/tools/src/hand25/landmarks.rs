//! Named bony landmarks found on the registered bone meshes, for the muscles that MyoHand
//! lacks: the extreme point of a stretch of a bone in an anatomical direction.

use anyhow::Result;
use glam::Vec3;
use hand_model::BoneId;

use super::Sources;
use super::frames::bone_frame;

/// How far outside the bone surface a landmark's control point sits (mm): a tendon's radius,
/// so the path runs over the bone rather than through it.
pub const SURFACE_OFFSET_MM: f32 = 1.5;

/// A bone, by the thesis's name or by the MyoHand carpal registered onto it.
#[derive(Clone, Copy, Debug)]
pub enum BoneName {
    /// A thesis bone (`lsul013`).
    Thesis(&'static str),
    /// The carpal that MyoHand's body of this name was registered onto (`pisiform_r`).
    Carpal(&'static str),
}

/// A landmark: a named place on a bone.
#[derive(Clone, Copy, Debug)]
pub struct Landmark {
    /// What anatomy calls it.
    pub name: &'static str,
    /// The bone it lies on.
    pub bone: BoneName,
    /// The stretch of the bone searched, as fractions of its length from its proximal joint
    /// (carpals: the whole bone).
    pub along: [f32; 2],
    /// The direction in which it is the extreme point: along, dorsal, radial (the bone's
    /// [`super::frames::BoneFrame`]).
    pub toward: [f32; 3],
    /// How far beyond the bone's surface the point lies along `toward` (mm):
    /// [`SURFACE_OFFSET_MM`] for a tendon on the bone, more for a ligament that stands off
    /// it (the flexor retinaculum roofs the carpal tunnel).
    pub out_mm: f32,
}

impl Landmark {
    /// The bone it lies on.
    pub fn bone(&self, s: &Sources) -> Result<BoneId> {
        match self.bone {
            BoneName::Thesis(name) => s.bone(name),
            BoneName::Carpal(body) => s.bone_of_myo_body(body),
        }
    }

    /// Its control point: the bone mesh's extreme vertex in [`Landmark::toward`] within
    /// [`Landmark::along`], moved [`Landmark::out_mm`] further out.
    pub fn locate(&self, s: &Sources) -> Result<(BoneId, Vec3)> {
        let bone = self.bone(s)?;
        let frame = bone_frame(s, bone);
        let dir = frame.towards(self.toward);
        let target = &s.targets[bone.index()];
        let carpal = matches!(self.bone, BoneName::Carpal(_));
        let within = |v: Vec3| {
            carpal || {
                let t = (v - target.start).dot(target.axis()) / target.length();
                (self.along[0]..=self.along[1]).contains(&t)
            }
        };
        let best = s.meshes[bone.index()]
            .positions
            .iter()
            .copied()
            .filter(|&v| within(v))
            .max_by(|a, b| a.dot(dir).total_cmp(&b.dot(dir)))
            .ok_or(anyhow::anyhow!(
                "landmark {}: no vertex of bone {} lies within {:?} of its length",
                self.name,
                s.thesis.bones[bone].name,
                self.along
            ))?;
        Ok((bone, best + dir * self.out_mm))
    }
}

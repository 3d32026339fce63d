//! The 25-degree hand (`--model hand25`), built from the thesis's 16-degree model: the forearm
//! split into ulna and radius, the thumb's, ring and little fingers' metacarpals freed from the
//! palm, nine new hinges, and 23 muscles more (intrinsics, the thumb's long abductor, the
//! forearm's rotators, the biceps's tendon to the radius). MyoHand's sites and axes come over
//! through the per-bone registration that places its meshes; the muscles MyoHand lacks are
//! placed on landmarks of the registered bone meshes. Sheaths then hold the tendons at the
//! joints, and the new paths are kept under the skin.

pub mod bodies;
pub mod emit;
pub mod frames;
pub mod landmarks;
pub mod muscles;
pub mod sheaths;
pub mod under_skin;

use std::path::Path;

use anyhow::{Context, Result, anyhow};
use glam::Vec3;
use hand_model::frame::HandFrame;
use hand_model::{BoneId, Mesh, Model};

use crate::anatomical::{Registration, register};
use crate::myohand::MyoHand;
use crate::skeleton::{BoneTarget, bone_targets};

/// Everything the generator reads: the thesis model, its shipped bone meshes and skin, and
/// MyoHand with the registration that places it.
pub struct Sources {
    /// The thesis model (`assets/hand/model.yaml`).
    pub thesis: Model,
    /// Its bone meshes, bone order (the shipped, registered ones).
    pub meshes: Vec<Mesh>,
    /// Its skin at rest.
    pub skin: Mesh,
    /// Each bone's two joint ends.
    pub targets: Vec<BoneTarget>,
    /// The thesis hand's anatomical directions at the wrist.
    pub hand: HandFrame,
    /// MyoHand's tree, sites, tendons and forces.
    pub myo: MyoHand,
    /// How MyoHand's bones were laid onto the thesis's.
    pub registration: Registration,
}

impl Sources {
    /// Reads the thesis model at `thesis_path` and the unpacked `myo_sim` folder `myo_dir`.
    pub fn load(thesis_path: &Path, myo_dir: &Path) -> Result<Self> {
        let thesis = Model::load(thesis_path)?;
        let meshes = hand_model::load_meshes(&thesis)?;
        let skin_path = thesis
            .skin
            .as_ref()
            .map(|s| thesis_path.parent().unwrap_or(Path::new(".")).join(s))
            .ok_or(anyhow!("the thesis model names no skin"))?;
        let text = std::fs::read_to_string(&skin_path)
            .with_context(|| format!("reading {}", skin_path.display()))?;
        let skin = Mesh::from_obj(&mut text.as_bytes())
            .map_err(|e| anyhow!("{}: {e}", skin_path.display()))?;
        let targets = bone_targets(&thesis).map_err(|e| anyhow!(e))?;
        let hand = HandFrame::of(&thesis)?;
        let myo = MyoHand::load(myo_dir)?;
        let registration = register(&thesis, &myo)?;
        Ok(Self {
            thesis,
            meshes,
            skin,
            targets,
            hand,
            myo,
            registration,
        })
    }

    /// The thesis bone named `name`.
    pub fn bone(&self, name: &str) -> Result<BoneId> {
        self.thesis
            .bones
            .iter()
            .position(|b| b.name == name)
            .map(BoneId::new)
            .ok_or(anyhow!("the thesis model has no bone {name}"))
    }

    /// The forearm's long direction, from the elbow towards the wrist (along the radius).
    pub fn forearm_distal(&self) -> Result<Vec3> {
        let target = &self.targets[self.bone("lsul003")?.index()];
        Ok((target.start - target.end).normalize())
    }

    /// The thesis bone that MyoHand's body `body` was registered onto (the humerus, which the
    /// model lacks, rides with the ulna).
    pub fn bone_of_myo_body(&self, body: &str) -> Result<BoneId> {
        let body = if body == "humerus_r" { "ulna_r" } else { body };
        self.registration
            .bones
            .iter()
            .position(|r| r.as_ref().is_some_and(|r| r.source == body))
            .map(BoneId::new)
            .ok_or(anyhow!("no thesis bone carries MyoHand's {body}"))
    }

    /// A point of MyoHand's tree (mm) carried onto thesis bone `bone` by its registration.
    pub fn carry_point(&self, bone: BoneId, p: Vec3) -> Result<Vec3> {
        Ok(self.registered(bone)?.map.transform_point3(p))
    }

    /// A direction of MyoHand's tree carried by bone `bone`'s registration (unit; the
    /// mirror flips a rotation's sense, so callers choose the sign by what it must mean).
    pub fn carry_axis(&self, bone: BoneId, axis: Vec3) -> Result<Vec3> {
        Ok(
            (self.registered(bone)?.map.matrix3 * glam::Vec3A::from(axis))
                .normalize()
                .into(),
        )
    }

    fn registered(&self, bone: BoneId) -> Result<&crate::anatomical::RegisteredBone> {
        self.registration.bones[bone.index()]
            .as_ref()
            .ok_or(anyhow!(
                "bone {} was not registered",
                self.thesis.bones[bone].name
            ))
    }
}

/// The generated model file's text.
pub fn generate(sources: &Sources) -> Result<String> {
    let bodies = bodies::bodies(sources)?;
    let mut muscles = muscles::muscles(sources)?;
    under_skin::keep_under_skin(sources, &mut muscles);
    muscles::end_bellies_at_the_mcp(sources, &mut muscles)?;
    let sheaths = sheaths::sheaths(sources, &bodies)?;
    sheaths::hold_tendons(sources, &bodies, &sheaths, &mut muscles)?;
    Ok(emit::model_yaml(sources, &bodies, &muscles))
}

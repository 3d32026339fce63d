//! Every bone's mesh for a model: registered anatomical meshes where MyoHand has the bone,
//! generated capsules elsewhere (or everywhere, without the source data set).

use std::path::Path;

use anyhow::{Result, anyhow};
use hand_model::frame::HandFrame;
use hand_model::{BoneId, Mesh, Model};

use crate::anatomical::{Registration, register};
use crate::meshgen::capsule;
use crate::myohand::MyoHand;
use crate::skeleton::bone_targets;

/// A bone's mesh and a line saying where it came from.
pub type SourcedMesh = (Mesh, String);

/// Each bone's mesh (bone order) with a line saying where it came from, and the registration
/// when `myo_sim` (the unpacked `myo_sim` folder of the myo-sim 0.2.3 wheel) is given.
pub fn bone_meshes(
    model: &Model,
    myo_sim: Option<&Path>,
) -> Result<(Vec<SourcedMesh>, Option<Registration>)> {
    let frame = HandFrame::of(model)?;
    let targets = bone_targets(model).map_err(|e| anyhow!(e))?;
    let capsules = targets.iter().enumerate().map(|(i, t)| {
        let i = BoneId::new(i);
        (
            capsule(model, i, t, &frame).mesh(),
            "a generated capsule".to_owned(),
        )
    });
    let Some(dir) = myo_sim else {
        return Ok((capsules.collect(), None));
    };
    let registration = register(model, &MyoHand::load(dir)?)?;
    let meshes = capsules
        .zip(&registration.bones)
        .map(|(capsule, registered)| match registered {
            None => capsule,
            Some(r) => (
                r.mesh.clone(),
                format!(
                    "registered from MyoHand's {} (myo-sim 0.2.3, Apache-2.0; see LICENSE)",
                    r.source
                ),
            ),
        })
        .collect();
    Ok((meshes, Some(registration)))
}

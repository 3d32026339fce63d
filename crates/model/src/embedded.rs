//! The default model and bone meshes compiled into the library, and mesh loading.

use std::path::Path;

use crate::diagnostic::{InputError, InputErrorKind, SourcePos};
use crate::mesh::Mesh;
use crate::model::{MAX_COORDINATE_MM, Model, within_bounds};

include!(concat!(env!("OUT_DIR"), "/embedded_meshes.rs"));

/// The default model file (`assets/hand/model.yaml`).
const DEFAULT_MODEL_YAML: &str = include_str!("../../../assets/hand/model.yaml");

/// The name the embedded default model goes by in messages.
pub const DEFAULT_MODEL_LABEL: &str = "<built-in model assets/hand/model.yaml>";

/// The thesis hand model that ships with the program.
pub fn default_model() -> Result<Model, InputError> {
    Model::from_yaml(Path::new(DEFAULT_MODEL_LABEL), DEFAULT_MODEL_YAML)
}

/// The text of the default model file, for users who want a copy to edit.
pub fn default_model_yaml() -> &'static str {
    DEFAULT_MODEL_YAML
}

/// Loads every bone's mesh, in bone order.
///
/// A mesh path is read relative to the model file. When no such file exists and the path is
/// one of the shipped meshes (`../bones/lsul003.obj` ...), the built-in copy is used, so an
/// edited copy of the default model works from anywhere.
pub fn load_meshes(model: &Model) -> Result<Vec<Mesh>, InputError> {
    let base = model.source.parent().unwrap_or(Path::new("."));
    model
        .bones
        .iter()
        .enumerate()
        .map(|(i, bone)| {
            let field = format!("bones[{i}].mesh");
            let on_disk = base.join(&bone.mesh);
            let text = match std::fs::read_to_string(&on_disk) {
                Ok(text) => text,
                Err(e) => match EMBEDDED_MESHES.iter().find(|(p, _)| *p == bone.mesh) {
                    Some((_, text)) => (*text).to_string(),
                    None => {
                        return Err(InputError::new(
                            &model.source,
                            SourcePos::default(),
                            field,
                            format!(
                                "cannot read mesh {} of bone `{}`: {e}",
                                on_disk.display(),
                                bone.name
                            ),
                        ));
                    }
                },
            };
            let invalid = |message: String| {
                InputError::new(
                    &model.source,
                    SourcePos::default(),
                    field.clone(),
                    format!("mesh of bone `{}` ({}): {message}", bone.name, bone.mesh),
                )
            };
            let mesh = Mesh::from_obj(&mut text.as_bytes())
                .map_err(|e| invalid(e.to_string()).caused_by(e))?;
            // Masses come from the enclosed volume, so the mesh must enclose one.
            let volume = mesh.solid_properties().volume;
            if !mesh.positions.iter().all(|p| within_bounds(*p)) {
                return Err(invalid(format!(
                    "every vertex must be finite and within ±{MAX_COORDINATE_MM} mm"
                ))
                .kind(InputErrorKind::OutOfRange));
            }
            if !(volume.is_finite() && volume > 0.0) {
                return Err(invalid(
                    "must be a closed, outward-facing surface (its volume gives the mass)".into(),
                ));
            }
            Ok(mesh)
        })
        .collect()
}

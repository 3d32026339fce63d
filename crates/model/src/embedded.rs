//! The built-in models (the thesis's 16-degree hand and the 25-degree hand), bone meshes and
//! skin compiled into the library, and mesh loading.

use std::path::{Path, PathBuf};

use crate::diagnostic::{
    InputError, InputErrorKind, OpenRegularError, SourcePos, open_regular, read_capped,
};
use crate::mesh::Mesh;
use crate::model::{MAX_COORDINATE_MM, Model, within_bounds};
use crate::skin::Skin;

include!(concat!(env!("OUT_DIR"), "/embedded_meshes.rs"));

/// The thesis's 16-degree hand (`assets/hand/model.yaml`).
const THESIS_MODEL_YAML: &str = include_str!("../../../assets/hand/model.yaml");

/// The 25-degree hand (`assets/hand/hand25.yaml`).
const HAND25_MODEL_YAML: &str = include_str!("../../../assets/hand/hand25.yaml");

/// The name the embedded thesis hand goes by in messages.
pub const THESIS_MODEL_LABEL: &str = "<built-in model assets/hand/model.yaml>";

/// The name the embedded 25-degree hand goes by in messages.
pub const HAND25_MODEL_LABEL: &str = "<built-in model assets/hand/hand25.yaml>";

/// The thesis hand model that ships with the program.
pub fn thesis_model() -> Result<Model, InputError> {
    Model::from_yaml(Path::new(THESIS_MODEL_LABEL), THESIS_MODEL_YAML)
}

/// The text of the thesis hand's model file, for users who want a copy to edit.
pub fn thesis_model_yaml() -> &'static str {
    THESIS_MODEL_YAML
}

/// The 25-degree hand: the thesis hand with forearm rotation, thumb CMC, finger spread and
/// palm cupping, and 48 muscles.
pub fn hand25_model() -> Result<Model, InputError> {
    Model::from_yaml(Path::new(HAND25_MODEL_LABEL), HAND25_MODEL_YAML)
}

/// The text of the 25-degree hand's model file.
pub fn hand25_model_yaml() -> &'static str {
    HAND25_MODEL_YAML
}

/// Loads the model's skin and binds it to the bodies of `bones` (the model's bone meshes,
/// bone order); `None` when the model file names no skin.
///
/// Like a bone mesh, the path is read relative to the model file, with the built-in copy
/// standing in for a shipped `../skin/NAME.obj` where no such file exists.
pub fn load_skin(model: &Model, bones: &[Mesh]) -> Result<Option<Skin>, InputError> {
    let Some(path) = &model.skin else {
        return Ok(None);
    };
    let embedded = EMBEDDED_SKINS
        .iter()
        .find(|(p, _)| p == path)
        .map(|(_, t)| *t);
    let mesh = read_mesh(model, path, "skin", embedded, "the skin")?;
    if !mesh.is_watertight() {
        return Err(InputError::new(
            &model.source,
            SourcePos::default(),
            "skin",
            format!(
                "the skin ({path}) must be a closed surface: every edge shared by two triangles"
            ),
        ));
    }
    Ok(Some(Skin::bind(model, bones, mesh)))
}

/// Reads and checks one mesh named by `field` of the model file: the file at `path` relative
/// to the model file, or the built-in text `embedded` where there is none.
fn read_mesh(
    model: &Model,
    path: &str,
    field: &str,
    embedded: Option<&str>,
    what: &str,
) -> Result<Mesh, InputError> {
    let on_disk = mesh_file(model, path);
    let error =
        |message: String| InputError::new(&model.source, SourcePos::default(), field, message);
    let text = match (read_mesh_file(&on_disk), embedded) {
        (Ok(text), _) => text,
        (Err(e), Some(text)) if e.kind() == std::io::ErrorKind::NotFound => text.to_string(),
        (Err(e), _) => {
            let message = format!("cannot read mesh {} of {what}: {e}", on_disk.display());
            return Err(error(message).kind(InputErrorKind::Io));
        }
    };
    let mesh_of = format!("mesh of {what} ({path})");
    let invalid = |message: &str| error(format!("{mesh_of}: {message}"));
    // The reason is the cause, which error chains print after the message.
    let mesh =
        Mesh::from_obj(&mut text.as_bytes()).map_err(|e| error(mesh_of.clone()).caused_by(e))?;
    // Masses come from the enclosed volume, so the mesh must enclose one.
    let volume = mesh.solid_properties().volume;
    if !mesh.positions.iter().all(|p| within_bounds(*p)) {
        return Err(invalid(&format!(
            "every vertex must be finite and within ±{MAX_COORDINATE_MM} mm"
        ))
        .kind(InputErrorKind::OutOfRange));
    }
    if !(volume.is_finite() && volume > 0.0) {
        return Err(invalid(
            "must be a closed, outward-facing surface (its volume gives the mass)",
        ));
    }
    Ok(match &model.mirror {
        Some(mirror) => mirror.mesh(&mesh),
        None => mesh,
    })
}

/// The largest mesh file read (bytes): the shipped bones are 40-140 KB and the skin 1.2 MB, so
/// a file this large is the wrong one, and reading stops here.
const MAX_MESH_BYTES: u64 = 64 * 1024 * 1024;

/// Where the mesh `path` of `model` is looked for on disk: relative to the model file.
fn mesh_file(model: &Model, path: &str) -> PathBuf {
    model.source.parent().unwrap_or(Path::new(".")).join(path)
}

/// The mesh files `model` reads, as (what each is, its path on disk): every bone's and the
/// skin's, whether or not they exist (a missing shipped one falls back to the built-in copy).
/// A run checks its outputs against them, so it never writes over a mesh.
pub fn mesh_files(model: &Model) -> Vec<(String, PathBuf)> {
    let bones = model.bones.iter().map(|b| {
        (
            format!("the mesh of bone `{}`", b.name),
            mesh_file(model, &b.mesh),
        )
    });
    let skin = model
        .skin
        .iter()
        .map(|s| ("the skin mesh".to_string(), mesh_file(model, s)));
    bones.chain(skin).collect()
}

/// The text of the OBJ file at `path`: a regular file (a device such as `/dev/zero` would never
/// end, and opening a FIFO waits for a writer, so the type is checked before opening) of at
/// most [`MAX_MESH_BYTES`], in UTF-8.
fn read_mesh_file(path: &Path) -> std::io::Result<String> {
    use std::io::{Error, ErrorKind};
    let file = open_regular(path).map_err(|e| match e {
        OpenRegularError::Io(e) => e,
        _ => Error::other("it is not a regular file"),
    })?;
    let bytes = read_capped(file, MAX_MESH_BYTES)?.ok_or_else(|| {
        Error::other(format!(
            "it is larger than {} MB: is this the right file?",
            MAX_MESH_BYTES / (1024 * 1024)
        ))
    })?;
    String::from_utf8(bytes).map_err(|_| Error::new(ErrorKind::InvalidData, "it is not OBJ text"))
}

/// Loads every bone's mesh, in bone order.
///
/// A mesh path is read relative to the model file. When no such file exists and the path is
/// one of the shipped meshes (`../bones/lsul003.obj` ...), the built-in copy is used, so an
/// edited copy of the default model works from anywhere.
pub fn load_meshes(model: &Model) -> Result<Vec<Mesh>, InputError> {
    model
        .bones
        .iter()
        .enumerate()
        .map(|(i, bone)| {
            let embedded = EMBEDDED_MESHES
                .iter()
                .find(|(p, _)| *p == bone.mesh)
                .map(|(_, t)| *t);
            read_mesh(
                model,
                &bone.mesh,
                &format!("bones[{i}].mesh"),
                embedded,
                &format!("bone `{}`", bone.name),
            )
        })
        .collect()
}

//! Loading the hand model: the one `--model` names, the one a scene's `model` key names, or
//! the built-in one.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use hand_model::diagnostic::{InputError, quote, read_text};
use hand_model::{Model, Side};
use hand_output::manifest::sha256_hex;

use crate::cli::ModelArgs;

/// The thesis hand's name on the command line: `--model thesis` is the thesis's 16-degree
/// hand; a path to a file of that name is written `./thesis`.
pub const THESIS: &str = "thesis";

/// The built-in 25-degree hand's name on the command line (`--model hand25`, the default; a
/// file of that name is `./hand25`).
pub const HAND25: &str = "hand25";

/// A model ready for a run: parsed, the SHA-256 of its text (for the manifest), and the file
/// it was read from (`None` for a built-in one).
pub struct LoadedModel {
    /// The model.
    pub model: Model,
    /// The SHA-256 of its text, in hex.
    pub sha256: String,
    /// The model file, which a run must not write over.
    pub file: Option<PathBuf>,
}

/// A model by name or file.
enum Source<'a> {
    Thesis,
    Hand25,
    File(&'a Path),
}

impl<'a> Source<'a> {
    /// A built-in name, or a file.
    fn named(path: &'a Path) -> Self {
        match path.to_str() {
            Some(THESIS) => Self::Thesis,
            Some(HAND25) => Self::Hand25,
            _ => Self::File(path),
        }
    }

    /// What `--model` names (the 25-degree hand without it).
    fn of(args: &'a ModelArgs) -> Self {
        args.model.as_deref().map_or(Self::Hand25, Self::named)
    }

    /// The model's text (read once: a run hashes it for its manifest).
    fn text(&self) -> Result<String> {
        Ok(match self {
            Self::Thesis => hand_model::thesis_model_yaml().to_string(),
            Self::Hand25 => hand_model::hand25_model_yaml().to_string(),
            Self::File(path) => read_text(path, "model file")?,
        })
    }

    fn load(&self) -> Result<LoadedModel> {
        let text = self.text()?;
        let (model, file) = match self {
            Self::Thesis => (hand_model::thesis_model()?, None),
            Self::Hand25 => (hand_model::hand25_model()?, None),
            Self::File(path) => (Model::from_yaml(path, &text)?, Some(path.to_path_buf())),
        };
        Ok(LoadedModel {
            model,
            sha256: sha256_hex(text.as_bytes()),
            file,
        })
    }
}

/// The model from `--model FILE`, or a built-in one (the 25-degree hand unless `thesis`),
/// mirrored where `--hand right` asks.
pub fn load(args: &ModelArgs) -> Result<Model> {
    let model = Source::of(args).load()?.model;
    Ok(match args.hand.unwrap_or_default() {
        Side::Left => model,
        side => model
            .as_side(side)
            .with_context(|| format!("mirroring {}", model.source.display()))?
            .into_owned(),
    })
}

/// The hand a scene is drawn with: `--hand`'s, else the scene's `hand` key's, else the left.
pub fn side_of_scene(args: &ModelArgs, scene: &Path, scene_text: &str) -> Result<Side> {
    Ok(match args.hand {
        Some(side) => side,
        None => hand_scene::scene::hand_key(scene, scene_text)?.unwrap_or_default(),
    })
}

/// The model `--model` names, or the 25-degree hand, ready for a run (as written: each
/// scene's hand is chosen with it, [`side_of_scene`]).
pub fn load_for_run(args: &ModelArgs) -> Result<LoadedModel> {
    Source::of(args).load()
}

/// The text of the model file from `--model FILE`, or of the built-in one.
pub fn text(args: &ModelArgs) -> Result<String> {
    Source::of(args).text()
}

/// The model a scene names with its `model` key, when it names one and `--model` does not
/// override it: a built-in name, or a file relative to the scene's directory.
pub fn of_scene(args: &ModelArgs, scene: &Path, scene_text: &str) -> Result<Option<LoadedModel>> {
    if args.model.is_some() {
        return Ok(None);
    }
    let Some(key) = hand_scene::scene::model_key(scene, scene_text) else {
        return Ok(None);
    };
    let name = Path::new(&key.name);
    let path = scene.parent().unwrap_or(Path::new(".")).join(name);
    let source = match Source::named(name) {
        Source::File(_) if !path.is_file() => {
            return Err(InputError::new(
                scene,
                key.at,
                "model",
                format!(
                    "`{}` is neither a built-in model (`{THESIS}`, the thesis's 16-degree hand; `{HAND25}`, the 25-degree hand) nor a model file ({} is not a file; a path is relative to the scene's directory)",
                    quote(&key.name),
                    path.display()
                ),
            )
            .into());
        }
        Source::File(_) => Source::File(&path),
        builtin => builtin,
    };
    source.load().map(Some)
}

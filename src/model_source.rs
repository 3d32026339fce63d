//! Loading the hand model named on the command line, or the built-in one.

use anyhow::Result;
use hand_model::Model;
use hand_model::diagnostic::read_text;

use crate::cli::ModelArgs;

/// The built-in model's name on the command line: `--model thesis` is the thesis's 16-degree
/// hand (the default too); a path to a file of that name is written `./thesis`.
pub const THESIS: &str = "thesis";

/// The built-in 25-degree hand's name on the command line (`--model hand25`; a file of that
/// name is `./hand25`).
pub const HAND25: &str = "hand25";

/// The file `--model` names, if it names one rather than a built-in model.
pub fn file(args: &ModelArgs) -> Option<&std::path::Path> {
    args.model
        .as_deref()
        .filter(|p| p.as_os_str() != THESIS && p.as_os_str() != HAND25)
}

/// Whether `--model` names the built-in 25-degree hand.
fn is_hand25(args: &ModelArgs) -> bool {
    args.model
        .as_deref()
        .is_some_and(|p| p.as_os_str() == HAND25)
}

/// The model from `--model FILE`, or a built-in one (the thesis hand unless `hand25`).
pub fn load(args: &ModelArgs) -> Result<Model> {
    Ok(load_with_text(args)?.0)
}

/// The model and the text it was read from (read once: a run hashes it for its manifest).
pub fn load_with_text(args: &ModelArgs) -> Result<(Model, String)> {
    let text = text(args)?;
    let model = match file(args) {
        Some(path) => Model::from_yaml(path, &text)?,
        None if is_hand25(args) => hand_model::hand25_model()?,
        None => hand_model::default_model()?,
    };
    Ok((model, text))
}

/// The text of the model file from `--model FILE`, or of the built-in one.
pub fn text(args: &ModelArgs) -> Result<String> {
    Ok(match file(args) {
        Some(path) => read_text(path, "model file")?,
        None if is_hand25(args) => hand_model::hand25_model_yaml().to_string(),
        None => hand_model::default_model_yaml().to_string(),
    })
}

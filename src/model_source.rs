//! Loading the hand model named on the command line, or the built-in one.

use anyhow::{Context, Result};
use hand_model::Model;

use crate::cli::ModelArgs;

/// The model from `--model FILE`, or the built-in thesis hand.
pub fn load(args: &ModelArgs) -> Result<Model> {
    Ok(match &args.model {
        Some(path) => Model::load(path)?,
        None => hand_model::default_model()?,
    })
}

/// The text of the model file from `--model FILE`, or of the built-in one.
pub fn text(args: &ModelArgs) -> Result<String> {
    Ok(match &args.model {
        Some(path) => std::fs::read_to_string(path)
            .with_context(|| format!("cannot read the model file {}", path.display()))?,
        None => hand_model::default_model_yaml().to_string(),
    })
}

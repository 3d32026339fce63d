//! Loading the hand model named on the command line, or the built-in one.

use anyhow::Result;
use hand_model::Model;

use crate::cli::ModelArgs;

/// The model from `--model FILE`, or the built-in thesis hand.
pub fn load(args: &ModelArgs) -> Result<Model> {
    Ok(match &args.model {
        Some(path) => Model::load(path)?,
        None => hand_model::default_model()?,
    })
}

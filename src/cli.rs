//! Command-line arguments.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

/// Simulates a muscle-driven human hand and renders it, headless, to PNG frames.
#[derive(Debug, Parser)]
#[command(name = "hand-render", version, args_conflicts_with_subcommands = true)]
pub struct Cli {
    /// What to do; without one, simulate (and render) SCENE.
    #[command(subcommand)]
    pub command: Option<Command>,
    /// Simulate and render a scene.
    #[command(flatten)]
    pub run: RunArgs,
}

/// Options shared by every command that needs the hand model.
#[derive(Debug, Args, Clone, Default)]
pub struct ModelArgs {
    /// A model file to use instead of the built-in thesis hand.
    #[arg(long, value_name = "FILE", global = true)]
    pub model: Option<PathBuf>,
}

/// `hand-render SCENE ...`
#[derive(Debug, Args, Default)]
pub struct RunArgs {
    /// The scene file (YAML).
    #[arg(value_name = "SCENE")]
    pub scene: Option<PathBuf>,
    /// The directory for the PNG frames (frame_0000.png, ...).
    #[arg(short, long, value_name = "DIR")]
    pub output: Option<PathBuf>,
    /// Simulate only; write no frames.
    #[arg(long)]
    pub no_render: bool,
    /// Write one CSV row per frame: joint angles, muscle lengths, activations, tensions.
    #[arg(long, value_name = "FILE.csv")]
    pub telemetry: Option<PathBuf>,
    /// Show no progress.
    #[arg(short, long)]
    pub quiet: bool,
    #[command(flatten)]
    pub model: ModelArgs,
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// List the muscles: id, group, control points, origin and insertion body, rest length.
    Muscles {
        /// Print a JSON array instead of a table.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        model: ModelArgs,
    },
    /// Print the rigid bodies and joints of the model.
    Model {
        /// Print JSON (the default is a readable summary).
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        model: ModelArgs,
    },
}

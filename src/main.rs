//! `hand-render`: a thin command line over the `hand-model`, `hand-sim` and `hand-render-gpu`
//! libraries. It parses arguments, dispatches, and turns errors into exit codes.

mod cli;
mod commands;
mod frame_writer;
mod model_source;
mod output;
mod progress;
mod scene;
mod scene_render;
mod telemetry;

use std::io::Write;
use std::process::ExitCode;

use clap::Parser;

use cli::{Cli, Command};

fn main() -> ExitCode {
    match run(Cli::parse()) {
        Ok(code) => code,
        // A reader that stops early (`hand-render muscles | head`) is not an error.
        Err(e)
            if e.downcast_ref::<std::io::Error>()
                .is_some_and(|io| io.kind() == std::io::ErrorKind::BrokenPipe) =>
        {
            ExitCode::SUCCESS
        }
        Err(e) => {
            let _ = writeln!(std::io::stderr(), "hand-render: error: {e:#}");
            ExitCode::from(2)
        }
    }
}

fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    let stdout = &mut std::io::stdout().lock();
    match cli.command {
        Some(Command::Muscles { json, model }) => {
            commands::muscles::run(&model_source::load(&model)?, json, stdout)?
        }
        Some(Command::Model {
            yaml: true, model, ..
        }) => stdout.write_all(model_source::text(&model)?.as_bytes())?,
        Some(Command::Model { json, model, .. }) => {
            commands::model::run(&model_source::load(&model)?, json, stdout)?
        }
        Some(Command::Adapters) => commands::adapters::run(stdout)?,
        Some(Command::Bench { backend, model }) => {
            commands::bench::run(&model_source::load(&model)?, backend.into(), stdout)?
        }
        Some(Command::Compare {
            reference,
            test,
            max_mean,
            diff,
        }) => {
            return commands::compare::run(&reference, &test, max_mean, diff.as_deref(), stdout);
        }
        None => commands::run::run(&cli.run)?,
    }
    Ok(ExitCode::SUCCESS)
}

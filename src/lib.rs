//! `hand-render`: the command line over the workspace's libraries (`hand-scene` reads scenes,
//! `hand-sim` simulates, `hand-render-gpu` draws, `hand-output` writes). It parses arguments,
//! dispatches commands, runs the pipeline from a scene to its files, and turns errors into
//! exit codes.

mod cli;
mod commands;
mod model_source;
mod pipeline;

use std::io::Write;
use std::process::ExitCode;

use clap::Parser;

use cli::{Cli, Command};

/// The program: parses the command line, runs it, and returns the exit status (0 done,
/// 1 `compare` found differences, 2 an error, 130 or 143 stopped by SIGINT or SIGTERM).
pub fn main() -> ExitCode {
    quiet_mesa_runtime_dir();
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

/// Mesa's Vulkan driver prints "error: XDG_RUNTIME_DIR is invalid or not set" when the
/// variable is missing (as in CI and containers), which reads like a failure. Point it at a
/// private directory of ours instead; an existing setting is left alone.
fn quiet_mesa_runtime_dir() {
    use std::os::unix::fs::{DirBuilderExt, MetadataExt};
    if std::env::var_os("XDG_RUNTIME_DIR").is_some() {
        return;
    }
    // Our own user id, read off our own /proc entry.
    let Ok(uid) = std::fs::metadata("/proc/self").map(|m| m.uid()) else {
        return;
    };
    let dir = std::env::temp_dir().join(format!("hand-render-runtime-{uid}"));
    let _ = std::fs::DirBuilder::new().mode(0o700).create(&dir);
    let ours = std::fs::symlink_metadata(&dir)
        .is_ok_and(|m| m.is_dir() && m.uid() == uid && m.mode() & 0o077 == 0);
    if ours {
        // SAFETY: called first thing in `main`, before any other thread exists.
        unsafe { std::env::set_var("XDG_RUNTIME_DIR", &dir) };
    }
}

fn run(cli: Cli) -> anyhow::Result<ExitCode> {
    let stdout = &mut std::io::stdout().lock();
    // `--model` is global, so clap takes it after any command; two use no model.
    let modelless = match &cli.command {
        Some(Command::Adapters) => Some("adapters"),
        Some(Command::Compare { .. }) => Some("compare"),
        _ => None,
    };
    if let (Some(command), Some(path)) = (modelless, &cli.run.model.model) {
        anyhow::bail!(
            "--model {}: `{command}` uses no model; leave the option out",
            path.display()
        );
    }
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
        Some(Command::Report { scene, model }) => {
            let text = hand_model::diagnostic::read_text(&scene, "scene file")?;
            let own = model_source::of_scene(&model, &scene, &text)?;
            let model = match own {
                Some(loaded) => loaded.model,
                None => model_source::load(&model)?,
            };
            commands::report::run(&scene, &text, &model, stdout)?
        }
        Some(Command::Poses { check, model }) => {
            commands::poses::run(&model_source::load(&model)?, check, stdout)?
        }
        Some(Command::Bench { backend, model }) => {
            commands::bench::run(&model_source::load(&model)?, backend.into(), stdout)?
        }
        Some(Command::Compare {
            reference,
            test,
            max_mean,
            max_p99,
            diff,
        }) => {
            let limits = commands::compare::Limits { max_mean, max_p99 };
            return commands::compare::run(&reference, &test, limits, diff.as_deref(), stdout);
        }
        None => return commands::run::run(&cli.run),
    }
    Ok(ExitCode::SUCCESS)
}

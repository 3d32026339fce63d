//! `hand-render A.yaml B.yaml scenes/ -o out/`: a batch, each scene rendered into
//! `out/<scene name>/`, several at once; one scene failing does not stop the others.

use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::Instant;

use anyhow::{Result, bail};

use crate::cli::RunArgs;
use crate::model_source::LoadedModel;
use crate::pipeline::execute::Outcome;
use crate::pipeline::scene_job::{SceneJob, run_scene};
use crate::pipeline::signals::StopRequest;

/// Cores per concurrent scene by default: lavapipe and llvmpipe already draw each frame on
/// every core, so more scenes at once only fill the gaps (simulation, PNG encoding, the
/// framing pass) that one scene leaves, each job costing about 90 MB more (the README's
/// batch section has a measurement)...
const CORES_PER_JOB: usize = 4;
/// ... so at least two, and no more than this many, at once.
const JOBS_RANGE: (usize, usize) = (2, 8);

/// How one scene of a batch ended.
enum SceneEnd {
    Done {
        frames: usize,
        seconds: f64,
    },
    Failed(String),
    Stopped {
        signal: crate::pipeline::signals::Signal,
        frames: usize,
    },
    NotStarted,
}

/// The batch's scenes as `(name, path)`: files as given, directories as every `*.yaml` in
/// them (sorted). Two scenes with one name would write into one directory: an error, before
/// any work.
pub fn collect(args: &[PathBuf]) -> Result<Vec<(String, PathBuf)>> {
    let mut scenes = Vec::new();
    for arg in args {
        if arg.is_dir() {
            let mut found: Vec<PathBuf> = std::fs::read_dir(arg)
                .map_err(|e| {
                    anyhow::anyhow!("cannot list the scene directory {}: {e}", arg.display())
                })?
                .filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "yaml"))
                .filter(|p| match not_a_scene_file(p) {
                    None => true,
                    Some(why) => {
                        eprintln!("hand-render: warning: skipping {}: {why}", p.display());
                        false
                    }
                })
                .collect();
            if found.is_empty() {
                bail!(
                    "the scene directory {} holds no *.yaml scene",
                    arg.display()
                );
            }
            found.sort();
            scenes.extend(found);
        } else {
            scenes.push(arg.clone());
        }
    }
    let named: Vec<(String, PathBuf)> = scenes
        .into_iter()
        .map(|p| {
            let name = p
                .file_stem()
                .map_or(String::new(), |s| s.to_string_lossy().into_owned());
            (name, p)
        })
        .collect();
    for (i, (name, path)) in named.iter().enumerate() {
        if name.is_empty() || name == "." || name == ".." || name.contains(['/', '\\']) {
            bail!(
                "{}: a batch renders each scene into DIR/<scene name>/, and `{}` is not a plain \
                 directory name: rename the file (e.g. to scene.yaml)",
                path.display(),
                hand_model::diagnostic::quote(name)
            );
        }
        if let Some((_, other)) = named[..i].iter().find(|(n, _)| n == name) {
            bail!(
                "two scenes are named `{name}` ({} and {}): each renders into DIR/{name}/, so \
                 rename one",
                other.display(),
                path.display()
            );
        }
    }
    Ok(named)
}

/// Linux's error number for too many levels of symlinks.
const ELOOP: i32 = 40;

/// Why the `*.yaml` entry `path` of a scene directory is no scene file to render, if it is not:
/// a dangling symlink, a loop of them, or something other than a regular file.
fn not_a_scene_file(path: &Path) -> Option<&'static str> {
    match std::fs::metadata(path) {
        Ok(m) if m.is_file() => None,
        Ok(m) if m.is_dir() => Some("it is a directory"),
        Ok(_) => Some("it is not a regular file (a FIFO, socket or device?)"),
        Err(e) if e.raw_os_error() == Some(ELOOP) => Some("it is a loop of symlinks"),
        Err(_) if path.is_symlink() => Some("it is a symlink to nothing"),
        Err(_) => Some("it cannot be read"),
    }
}

/// The default number of scenes rendered at once on this machine.
pub fn default_jobs() -> usize {
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    (cores / CORES_PER_JOB).clamp(JOBS_RANGE.0, JOBS_RANGE.1)
}

/// Where the batch's scenes go (`None` with `--no-render`), checked before any work: a batch
/// takes no one-file output, and renders into a directory.
fn output_dir(args: &RunArgs) -> Result<Option<&Path>> {
    if let Some((flag, _)) = args.file_outputs().iter().find(|(_, path)| path.is_some()) {
        bail!(
            "{flag} names one file, and a batch has several scenes: run the scenes one at a time for it"
        );
    }
    let out = match (&args.output, args.no_render) {
        (_, true) => None,
        (Some(dir), false) => Some(dir.as_path()),
        (None, false) => bail!(
            "say where the batch's frames go with -o DIR (one directory per scene inside it), or pass --no-render"
        ),
    };
    if let Some(dir) = out {
        hand_output::file::check_frames_dir(dir)?;
    }
    Ok(out)
}

/// Runs one scene of the batch into `out/<name>`, and how it ended.
fn run_one(
    args: &RunArgs,
    model: &LoadedModel,
    (name, path): (&str, &Path),
    out: Option<&Path>,
    bars: Option<&indicatif::MultiProgress>,
    stop: &StopRequest,
) -> SceneEnd {
    let dir = out.map(|o| o.join(name));
    let job = SceneJob {
        scene: path,
        frames_dir: dir.as_deref(),
        telemetry: None,
        label: Some(name),
        exports: [None, None],
        plots: dir.as_deref().filter(|_| args.plots),
        bars,
    };
    let t0 = Instant::now();
    match run_scene(args, model, &job, stop) {
        Ok((Outcome::Complete(t), _)) => SceneEnd::Done {
            frames: t.frames,
            seconds: t0.elapsed().as_secs_f64(),
        },
        Ok((Outcome::Interrupted { signal, frames }, _)) => SceneEnd::Stopped { signal, frames },
        Err(e) => SceneEnd::Failed(format!("{e:#}")),
    }
}

/// Runs the batch; the exit code is 0 when every scene rendered, 2 when any failed, 130 or
/// 143 when a signal stopped it.
pub fn run(
    args: &RunArgs,
    model: &LoadedModel,
    stop: &StopRequest,
) -> Result<std::process::ExitCode> {
    let scenes = collect(&args.scenes)?;
    let out = output_dir(args)?;
    let jobs = args
        .jobs
        .map_or_else(default_jobs, usize::from)
        .min(scenes.len());
    let started = Instant::now();
    let next = AtomicUsize::new(0);
    let ends: Mutex<Vec<SceneEnd>> =
        Mutex::new((0..scenes.len()).map(|_| SceneEnd::NotStarted).collect());
    let finished = AtomicUsize::new(0);
    if !args.quiet {
        eprintln!("batch: {} scenes, {jobs} at a time", scenes.len());
    }
    // On a terminal: a bar per running scene under an overall one; else plain lines.
    let bars = (!args.quiet && std::io::stderr().is_terminal()).then(indicatif::MultiProgress::new);
    let overall = bars.as_ref().map(|b| {
        let bar = b.add(indicatif::ProgressBar::new(scenes.len() as u64));
        bar.set_style(crate::pipeline::progress::bar_style("batch, scenes"));
        bar
    });
    std::thread::scope(|s| {
        for _ in 0..jobs {
            s.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::SeqCst);
                    if i >= scenes.len() || stop.received().is_some() {
                        break;
                    }
                    let (name, path) = &scenes[i];
                    let scene = (name.as_str(), path.as_path());
                    let end = run_one(args, model, scene, out, bars.as_ref(), stop);
                    ends.lock().unwrap_or_else(|p| p.into_inner())[i] = end;
                    let done = finished.fetch_add(1, Ordering::SeqCst) + 1;
                    if let Some(bar) = &overall {
                        bar.inc(1);
                    } else if !args.quiet {
                        let elapsed = started.elapsed().as_secs_f64();
                        let eta = elapsed / done as f64 * (scenes.len() - done) as f64;
                        eprintln!(
                            "batch: {done}/{} scenes finished ({elapsed:.1} s, ETA {eta:.1} s)",
                            scenes.len()
                        );
                    }
                }
            });
        }
    });
    if let Some(bar) = overall {
        bar.finish_and_clear();
    }
    let ends = ends.into_inner().unwrap_or_else(|p| p.into_inner());
    Ok(summarise(&scenes, &ends, out))
}

/// Prints one line per scene and returns the batch's exit code.
fn summarise(
    scenes: &[(String, PathBuf)],
    ends: &[SceneEnd],
    out: Option<&Path>,
) -> std::process::ExitCode {
    let mut failed = 0;
    let mut stopped = None;
    eprintln!("batch summary:");
    for ((name, path), end) in scenes.iter().zip(ends) {
        let line = match end {
            SceneEnd::Done { frames, seconds } => {
                let to = out.map_or(String::new(), |o| {
                    format!(" into {}", o.join(name).display())
                });
                format!("  done     {name}: {frames} frames in {seconds:.1} s{to}")
            }
            SceneEnd::Failed(why) => {
                failed += 1;
                format!("  failed   {name} ({}): {why}", path.display())
            }
            SceneEnd::Stopped { signal, frames } => {
                stopped = Some(*signal);
                format!(
                    "  stopped  {name}: by {} after {frames} frames",
                    signal.name()
                )
            }
            SceneEnd::NotStarted => format!("  skipped  {name}: not started"),
        };
        eprintln!("{line}");
    }
    match stopped {
        Some(signal) => std::process::ExitCode::from(signal.exit_code()),
        None if failed > 0 => std::process::ExitCode::from(2),
        None => std::process::ExitCode::SUCCESS,
    }
}

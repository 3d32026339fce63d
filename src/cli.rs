//! Command-line arguments.

use std::path::{Path, PathBuf};

use clap::{Args, Parser, Subcommand};
use hand_model::Side;
use hand_model::diagnostic::quote;
use hand_output::frame_pattern::{DEFAULT_PATTERN, FramePattern};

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
    /// A model file to use instead of the built-in 25-degree hand; `hand25` names that one,
    /// `thesis` the thesis's built-in 16-degree hand (files of those names are `./hand25`,
    /// `./thesis`). It overrides a scene's own `model` key.
    #[arg(long, value_name = "FILE", global = true)]
    pub model: Option<PathBuf>,
    /// Which hand: `left` (the model as written; the built-in hands are left hands) or
    /// `right` (its mirror image, with the same joint names and signs). It overrides a
    /// scene's own `hand` key.
    #[arg(long, value_name = "SIDE", global = true, value_parser = parse_side)]
    pub hand: Option<Side>,
}

/// `--hand`'s value, or what the choices are.
fn parse_side(s: &str) -> Result<Side, String> {
    s.parse()
        .map_err(|()| format!("give one of: {}", Side::ALL.map(Side::name).join(", ")))
}

/// `hand-render SCENE ...`
#[derive(Debug, Args, Default)]
pub struct RunArgs {
    /// The scene file (YAML). Several scenes, or a directory (every `*.yaml` in it), make a
    /// batch: each scene renders into `DIR/<scene name>/`.
    #[arg(value_name = "SCENE")]
    pub scenes: Vec<PathBuf>,
    /// The directory for the PNG frames (frame_0000.png, ...); for a batch, the directory
    /// that holds one directory per scene.
    #[arg(short, long, value_name = "DIR")]
    pub output: Option<PathBuf>,
    /// How many scenes of a batch render at once (default: one per four cores, 2 to 8: the
    /// software rasteriser already spreads each frame over every core).
    #[arg(short, long, value_name = "N", value_parser = Plain(jobs))]
    pub jobs: Option<u16>,
    /// Render only these frames (from 0): `24-47`, `3,5-10,47-96`, `1-100x5` (every fifth).
    /// The simulation still runs from t = 0, so they equal the same frames of a full render.
    #[arg(long, value_name = "LIST")]
    pub frames: Option<String>,
    /// Frame file names: `#` padding as Blender writes it (`shot_####.png`) or `%04d` as
    /// ffmpeg does.
    #[arg(long, value_name = "PATTERN", default_value = DEFAULT_PATTERN, value_parser = Plain(FramePattern::parse))]
    pub pattern: FramePattern,
    /// Render at this size instead of the scene's `resolution` (previews, tests): `WxH`.
    #[arg(long, value_name = "WxH", value_parser = Plain(resolution))]
    pub resolution: Option<[u32; 2]>,
    /// Leave frames already on disk (from the same clip, as manifest.json says, and whole:
    /// their SHA-256 as listed there) and render the rest: an interrupted render resumes.
    #[arg(long)]
    pub skip_existing: bool,
    /// Simulate only; write no frames.
    #[arg(long)]
    pub no_render: bool,
    /// Write one CSV row per frame: joint angles, muscle lengths, activations, tensions.
    #[arg(long, value_name = "FILE.csv")]
    pub telemetry: Option<PathBuf>,
    /// Also write the clip as binary glTF 2.0 (a node per rigid body, their rotations per
    /// frame, muscle activations in `extras`): opens in Blender with its timeline.
    #[arg(long, value_name = "FILE.glb")]
    pub gltf: Option<PathBuf>,
    /// Also write the clip's joint motion as a BVH skeleton.
    #[arg(long, value_name = "FILE.bvh")]
    pub bvh: Option<PathBuf>,
    /// Draw a small colour bar in each frame's lower right corner saying what the muscle
    /// colours show.
    #[arg(long)]
    pub legend: bool,
    /// Also write `plots/joint_angles.png`, `plots/muscle_lengths.png` and
    /// `plots/activations.png` into the output directory.
    #[arg(long)]
    pub plots: bool,
    /// Also write `contact_sheet.png` beside the frames: every Nth frame, labelled.
    #[arg(long)]
    pub contact_sheet: bool,
    /// Also write an animated, scaled-down preview beside the frames (`gif`: preview.gif).
    #[arg(long, value_enum, value_name = "FORMAT")]
    pub preview: Option<PreviewFormat>,
    /// Also encode `clip.mp4` beside the frames with ffmpeg (H.264, yuv420p, the clip's fps).
    #[arg(long)]
    pub mp4: bool,
    /// Show no progress.
    #[arg(short, long)]
    pub quiet: bool,
    /// The graphics API: auto (Vulkan, else GL through EGL), vulkan or gl.
    #[arg(long, value_enum, default_value_t = Backend::Auto)]
    pub backend: Backend,
    /// Use the first adapter whose name contains this (any case), e.g. `llvmpipe` for
    /// lavapipe on a machine with a GPU; `hand-render adapters` lists the names.
    #[arg(long, value_name = "NAME")]
    pub adapter: Option<String>,
    #[command(flatten)]
    pub model: ModelArgs,
}

impl RunArgs {
    /// The outputs that each name one file, with their flags: `--telemetry`, `--gltf`, `--bvh`.
    pub fn file_outputs(&self) -> [(&'static str, Option<&Path>); 3] {
        [
            ("--telemetry", self.telemetry.as_deref()),
            ("--gltf", self.gltf.as_deref()),
            ("--bvh", self.bvh.as_deref()),
        ]
    }
}

/// `--preview`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum PreviewFormat {
    /// An animated GIF.
    Gif,
}

/// `--backend`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Backend {
    /// Vulkan (lavapipe without a GPU), else GL.
    #[default]
    Auto,
    /// Vulkan only.
    Vulkan,
    /// OpenGL through EGL only.
    Gl,
}

impl From<Backend> for hand_render_gpu::BackendChoice {
    fn from(b: Backend) -> Self {
        match b {
            Backend::Auto => Self::Auto,
            Backend::Vulkan => Self::Vulkan,
            Backend::Gl => Self::Gl,
        }
    }
}

/// `--resolution WxH`: two whole numbers of pixels, neither zero.
fn resolution(text: &str) -> Result<[u32; 2], String> {
    let bad = || {
        format!(
            "`{}` is not a frame size: give WIDTHxHEIGHT in pixels, e.g. 640x360",
            quote(text)
        )
    };
    let (w, h) = text.split_once('x').ok_or_else(bad)?;
    let (w, h): (u32, u32) = (w.parse().map_err(|_| bad())?, h.parse().map_err(|_| bad())?);
    if w == 0 || h == 0 {
        return Err(bad());
    }
    Ok([w, h])
}

/// A value parser whose error is its own message, which quotes the value at most 80
/// characters long: clap's would echo the whole value, however long.
#[derive(Clone)]
struct Plain<T>(fn(&str) -> Result<T, String>);

impl<T: Clone + Send + Sync + 'static> clap::builder::TypedValueParser for Plain<T> {
    type Value = T;

    fn parse_ref(
        &self,
        cmd: &clap::Command,
        arg: Option<&clap::Arg>,
        value: &std::ffi::OsStr,
    ) -> Result<T, clap::Error> {
        let flag = arg
            .and_then(clap::Arg::get_long)
            .map_or_else(String::new, |long| format!("--{long}"));
        let fail = |why: String| {
            let why = if why.starts_with("--") {
                why
            } else {
                format!("{flag}: {why}")
            };
            clap::Error::raw(clap::error::ErrorKind::ValueValidation, format!("{why}\n"))
                .with_cmd(cmd)
        };
        let text = value
            .to_str()
            .ok_or_else(|| fail("the value is not UTF-8 text".into()))?;
        (self.0)(text).map_err(fail)
    }
}

/// The most scenes a batch renders at once.
const MAX_JOBS: u16 = 64;

/// `--jobs N`: a whole number from 1 to [`MAX_JOBS`], however large the number written.
fn jobs(text: &str) -> Result<u16, String> {
    let bad = || {
        format!(
            "`{}` is not a number of jobs: give a whole number from 1 to {MAX_JOBS}",
            quote(text)
        )
    };
    if text.is_empty() || !text.bytes().all(|b| b.is_ascii_digit()) {
        return Err(bad());
    }
    match text.parse::<u16>() {
        Ok(n) if (1..=MAX_JOBS).contains(&n) => Ok(n),
        _ => Err(bad()),
    }
}

/// A FLIP threshold: a number in [0, 1] (FLIP errors lie there), not NaN.
fn flip_threshold(text: &str) -> Result<f32, String> {
    let value: f32 = text
        .parse()
        .map_err(|_| format!("`{}` is not a number", quote(text)))?;
    if (0.0..=1.0).contains(&value) {
        Ok(value)
    } else {
        Err(format!(
            "{value} is not a FLIP threshold: give a number from 0 (identical) to 1"
        ))
    }
}

/// Subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// List the muscles, one line each: id, groups, control points, origin body, insertion
    /// body, rest length (mm).
    Muscles {
        /// Print a JSON array instead of a table.
        #[arg(long)]
        json: bool,
        #[command(flatten)]
        model: ModelArgs,
    },
    /// List the graphics adapters wgpu finds: name, backend, device type.
    Adapters,
    /// Measure the whole pipeline on the demo scene at 1280x720 MSAA 4 and 640x480 without MSAA.
    Bench {
        /// The graphics API.
        #[arg(long, value_enum, default_value_t = Backend::Auto)]
        backend: Backend,
        #[command(flatten)]
        model: ModelArgs,
    },
    /// Compare two PNGs, or two frame directories, with the FLIP perceptual metric.
    Compare {
        /// The reference image or directory.
        reference: PathBuf,
        /// The image or directory to test.
        test: PathBuf,
        /// Fail (exit 1) when a frame's mean FLIP error exceeds this (0 to 1).
        #[arg(long, default_value_t = 0.01, value_parser = Plain(flip_threshold))]
        max_mean: f32,
        /// Also fail when a frame's 99th-percentile FLIP error exceeds this (0 to 1).
        #[arg(long, value_parser = Plain(flip_threshold))]
        max_p99: Option<f32>,
        /// Write a heat map of the differences (for directories: of the worst frame).
        #[arg(long, value_name = "OUT.png")]
        diff: Option<PathBuf>,
    },
    /// Print the rigid bodies and joints of the model.
    Model {
        /// Print JSON (the default is a readable summary).
        #[arg(long, conflicts_with = "yaml")]
        json: bool,
        /// Print the model file itself, to start an edited copy from
        /// (`hand-render model --yaml > my-hand.yaml`, then `--model my-hand.yaml`).
        #[arg(long)]
        yaml: bool,
        #[command(flatten)]
        model: ModelArgs,
    },
    /// Print the thesis's Tables 5.1-5.6 beside SCENE's numbers: each digit's and the wrist's
    /// muscle lengths at rest and at the scene's most flexed and most extended frames.
    Report {
        /// The scene file (YAML).
        scene: PathBuf,
        #[command(flatten)]
        model: ModelArgs,
    },
    /// List the named poses (`assets/hand/poses.yaml`): each pose's joints in degrees.
    Poses {
        /// Also run the controller from rest to each pose (wrist free) and report the
        /// steady-state error it reaches at every joint.
        #[arg(long)]
        check: bool,
        #[command(flatten)]
        model: ModelArgs,
    },
}

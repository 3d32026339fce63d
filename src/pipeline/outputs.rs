//! Where one scene's results go and how it reports: the settings a run hands the pipeline.

use std::path::Path;

use hand_model::Side;
use hand_render_gpu::BackendChoice;

use hand_output::frame_pattern::FramePattern;

/// Where a run's results go.
pub struct Outputs<'a> {
    /// The scene file (for error messages).
    pub scene_path: &'a Path,
    /// The directory for PNG frames, if rendering.
    pub frames_dir: Option<&'a Path>,
    /// The telemetry CSV, if any.
    pub telemetry: Option<&'a Path>,
    /// The graphics API.
    pub backend: BackendChoice,
    /// Part of the adapter's name, to pick one.
    pub adapter: Option<&'a str>,
    /// No progress output.
    pub quiet: bool,
    /// How frame files are named.
    pub pattern: FramePattern,
    /// `--frames`: the frames to render, as given; every frame when `None`.
    pub frames: Option<&'a str>,
    /// Leave frames of the same clip already on disk.
    pub skip_existing: bool,
    /// SHA-256 of the scene file and of the model file, for the manifest.
    pub digests: [String; 2],
    /// The scene's name in a batch's progress lines.
    pub label: Option<&'a str>,
    /// Where to export the clip as glTF and as BVH.
    pub exports: [Option<&'a Path>; 2],
    /// The directory to write `plots/` into, if plotting.
    pub plots: Option<&'a Path>,
    /// Draw the colour legend into every frame.
    pub legend: bool,
    /// The batch's progress bars, when it draws them on a terminal.
    pub bars: Option<&'a indicatif::MultiProgress>,
    /// Which hand is drawn: the model as written (left) or its mirror image (right), which
    /// moves as the mirror image of the left.
    pub hand: Side,
    /// Whether `--resolution` set the frame size (errors about it then name the flag, not the
    /// scene's `resolution`).
    pub resolution_flag: bool,
}

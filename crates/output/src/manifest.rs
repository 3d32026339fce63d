//! `manifest.json` beside a clip's frames: what drew them (program, scene, model, adapter,
//! settings) and each frame's SHA-256, so a resumed or chunked render can refuse to mix in
//! frames of another clip, and two farm nodes' frames can be told apart.

use std::collections::BTreeMap;
use std::path::Path;

use anyhow::{Context, Result, anyhow, bail};
use hand_model::diagnostic::{OpenRegularError, open_regular, read_capped};
use serde::{Deserialize, Serialize};
use sha2::{Digest, Sha256};

use crate::file::OutputFile;
use crate::frame_pattern::FramePattern;

/// The manifest's file name.
pub const MANIFEST_NAME: &str = "manifest.json";

/// The largest manifest read (bytes): a million frames' entries take about 150 MB.
pub const MAX_MANIFEST_BYTES: u64 = 512 << 20;

/// What must agree for frames to belong to one clip.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ClipIdentity {
    /// `hand-render` and its version.
    pub program: String,
    /// SHA-256 of the scene file's bytes.
    pub scene_sha256: String,
    /// SHA-256 of the model file's text (the built-in model's when none is given).
    pub model_sha256: String,
    /// The hand drawn: `left` (the model as written) or `right` (its mirror image).
    /// Manifests from before there was a choice drew the left.
    #[serde(default = "left_hand")]
    pub hand: String,
    /// The adapter's name.
    pub adapter: String,
    /// The graphics API it ran on.
    pub backend: String,
    /// Frame width and height (pixels).
    pub resolution: [u32; 2],
    /// Samples per pixel.
    pub msaa: u32,
    /// Frames per second.
    pub fps: f64,
    /// The frame file names' pattern as the run was given it (`frame_####.png` by default;
    /// `#` and `%0Nd` spellings of one pattern are the same clip).
    pub pattern: String,
}

/// The hand a manifest without a `hand` field drew.
fn left_hand() -> String {
    "left".to_owned()
}

/// One written frame.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrameEntry {
    /// Its file name.
    pub file: String,
    /// SHA-256 of the file.
    pub sha256: String,
}

/// The manifest: the clip's identity, the scene file's path as given, and its frames.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Manifest {
    /// What drew the frames.
    #[serde(flatten)]
    pub identity: ClipIdentity,
    /// The scene file as named on the command line (informative; the hash identifies it).
    pub scene: String,
    /// Frames in the clip (all of them, not only those written).
    pub clip_frames: usize,
    /// The `--frames` list of the run that wrote the manifest last (`all` without one).
    pub frame_list: String,
    /// The frames on disk, by frame number.
    pub frames: BTreeMap<usize, FrameEntry>,
}

/// Hex SHA-256 of `bytes`.
pub fn sha256_hex(bytes: &[u8]) -> String {
    Sha256::digest(bytes)
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

impl Manifest {
    /// The manifest in `dir`, if there is one; an unreadable one is an error naming it.
    /// It must be a regular file (a FIFO is refused before it is opened, which would wait for
    /// a writer) of at most [`MAX_MANIFEST_BYTES`].
    pub fn read(dir: &Path) -> Result<Option<Self>> {
        let path = dir.join(MANIFEST_NAME);
        let not_ours = |why: String| not_ours(&path, why);
        let file = match open_regular(&path) {
            Ok(file) => file,
            Err(OpenRegularError::Io(e)) if e.kind() == std::io::ErrorKind::NotFound => {
                return Ok(None);
            }
            Err(OpenRegularError::Io(e)) => bail!("cannot read {}: {e}", path.display()),
            Err(_) => {
                return Err(not_ours(
                    "it is not a regular file (a FIFO or a device?); remove it".into(),
                ));
            }
        };
        let bytes = read_capped(file, MAX_MANIFEST_BYTES)
            .with_context(|| format!("cannot read {}", path.display()))?
            .ok_or_else(|| {
                not_ours(format!("it is larger than {} MB", MAX_MANIFEST_BYTES >> 20))
            })?;
        Self::parse(&path, &bytes).map(Some)
    }

    /// The manifest in `bytes`, read from `path` (which errors name). Its frames' file names
    /// must be plain names in its directory: previews open them.
    pub fn parse(path: &Path, bytes: &[u8]) -> Result<Self> {
        let manifest: Self = serde_json::from_slice(bytes).map_err(|e| {
            let at = format!("line {}, column {}", e.line(), e.column());
            not_ours(
                path,
                match e.classify() {
                    serde_json::error::Category::Data => format!(
                        "its JSON lacks a manifest's fields or has a value of the wrong kind (at \
                         {at}); render without --skip-existing and --frames to replace it"
                    ),
                    _ => format!("it is not JSON, or it is cut short (at {at})"),
                },
            )
        })?;
        let plain = |name: &str| {
            !name.is_empty() && name != "." && name != ".." && !name.contains(['/', '\\', '\0'])
        };
        if let Some((frame, entry)) = manifest.frames.iter().find(|(_, e)| !plain(&e.file)) {
            return Err(not_ours(
                path,
                format!(
                    "frame {frame}'s file `{}` is not a file name in its directory",
                    hand_model::diagnostic::quote(&entry.file)
                ),
            ));
        }
        Ok(manifest)
    }

    /// Writes the manifest into `dir` (through a `.partial` file, so a reader never sees half).
    pub fn write(&self, dir: &Path) -> Result<()> {
        let mut file = OutputFile::create_in_output_dir(&dir.join(MANIFEST_NAME))?;
        let text = serde_json::to_string_pretty(self)?;
        std::io::Write::write_all(file.writer(), text.as_bytes())
            .with_context(|| format!("cannot write {}", file.writing().display()))?;
        file.commit()
    }
}

impl ClipIdentity {
    /// Fails, naming every field that differs, when `self` (this run) and `other` (the frames
    /// already in `dir`) are not one clip.
    pub fn check_same_clip(&self, other: &ClipIdentity, dir: &Path) -> Result<()> {
        let mut differ = Vec::new();
        let mut field = |name: &str, ours: String, theirs: String| {
            if ours != theirs {
                differ.push(format!(
                    "{name} ({} there, {} now)",
                    hand_model::diagnostic::quote(&theirs),
                    hand_model::diagnostic::quote(&ours)
                ));
            }
        };
        field("program", self.program.clone(), other.program.clone());
        field(
            "scene file",
            short(&self.scene_sha256),
            short(&other.scene_sha256),
        );
        field(
            "model",
            short(&self.model_sha256),
            short(&other.model_sha256),
        );
        field("adapter", self.adapter.clone(), other.adapter.clone());
        field("backend", self.backend.clone(), other.backend.clone());
        field(
            "resolution",
            format!("{:?}", self.resolution),
            format!("{:?}", other.resolution),
        );
        field("msaa", self.msaa.to_string(), other.msaa.to_string());
        field("fps", self.fps.to_string(), other.fps.to_string());
        if FramePattern::normalised(&self.pattern) != FramePattern::normalised(&other.pattern) {
            field("pattern", self.pattern.clone(), other.pattern.clone());
        }
        if differ.is_empty() {
            return Ok(());
        }
        bail!(
            "{} holds frames of another clip: its {MANIFEST_NAME} differs in {}; render into an \
             empty directory, or without --skip-existing and --frames to replace the clip",
            dir.display(),
            differ.join(", ")
        )
    }
}

/// The first 12 hex digits of a hash, for messages (a manifest edited by hand may hold any
/// text there).
fn short(hash: &str) -> String {
    format!("sha256 {}", hash.chars().take(12).collect::<String>())
}

/// The error for a `manifest.json` at `path` that is not one of ours, saying `why`.
fn not_ours(path: &Path, why: String) -> anyhow::Error {
    anyhow!("{} is not a hand-render manifest: {why}", path.display())
}

/// Reads `bytes` as a `manifest.json` and checks it against a clip's identity, its own and
/// another's, as a resumed render does: what the fuzzers and property tests drive, since a
/// manifest is read from a user's disk and must give a manifest or an error, never a panic.
pub fn read_and_check(bytes: &[u8]) -> Result<()> {
    let path = Path::new(MANIFEST_NAME);
    let manifest = Manifest::parse(path, bytes)?;
    manifest
        .identity
        .check_same_clip(&manifest.identity.clone(), Path::new("."))?;
    let mut other = manifest.identity.clone();
    other.program.push('x');
    other.scene_sha256.push('x');
    manifest
        .identity
        .check_same_clip(&other, Path::new("."))
        .map(drop)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn identity() -> ClipIdentity {
        ClipIdentity {
            program: "hand-render 0.1.0".into(),
            scene_sha256: sha256_hex(b"duration: 1\n"),
            model_sha256: sha256_hex(b"model"),
            hand: "left".into(),
            adapter: "llvmpipe".into(),
            backend: "Vulkan".into(),
            resolution: [640, 480],
            msaa: 4,
            fps: 24.0,
            pattern: "frame_%04d.png".into(),
        }
    }

    #[test]
    fn hashes_as_sha256() {
        assert_eq!(
            sha256_hex(b"abc"),
            "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
        );
    }

    #[test]
    fn two_spellings_of_one_pattern_are_one_clip() {
        let a = identity();
        let mut b = a.clone();
        b.pattern = "frame_####.png".into();
        assert!(a.check_same_clip(&b, Path::new("out")).is_ok());
        b.pattern = "frame_###.png".into();
        let e = a.check_same_clip(&b, Path::new("out")).unwrap_err();
        assert!(
            e.to_string().contains("pattern (frame_###.png there"),
            "{e}"
        );
    }

    #[test]
    fn names_what_differs_between_clips() {
        let a = identity();
        assert!(a.check_same_clip(&a.clone(), Path::new("out")).is_ok());
        let mut b = a.clone();
        b.adapter = "NVIDIA H100".into();
        b.scene_sha256 = sha256_hex(b"duration: 2\n");
        let e = a
            .check_same_clip(&b, Path::new("out"))
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("adapter (NVIDIA H100 there, llvmpipe now)"),
            "{e}"
        );
        assert!(e.contains("scene file (sha256 "), "{e}");
        assert!(!e.contains("model"), "{e}");
    }
}

//! Outputs checked against the run's inputs and against one another before any work, by
//! what the files are (device and inode, symlinks followed), not by how they are spelled:
//! `--telemetry ./scene.yaml`, a hard link to the model and a symlink to a mesh are all the
//! same file as what they name, and each is refused rather than written over.

use std::ffi::{OsStr, OsString};
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};

use anyhow::{Result, bail};

use hand_output::file::{Destination, PARTIAL_SUFFIX, destination};
use hand_output::frame_pattern::FramePattern;

/// A file's identity: the device it is on and its inode there.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
struct FileId {
    device: u64,
    inode: u64,
}

impl FileId {
    /// The identity of the file `path` leads to (symlinks followed), if it exists.
    fn of(path: &Path) -> Option<Self> {
        std::fs::metadata(path).ok().map(|m| Self {
            device: m.dev(),
            inode: m.ino(),
        })
    }
}

/// Where a file is, or where an output would create it.
#[derive(Clone, Debug)]
struct Place {
    /// The file, when it exists.
    file: Option<FileId>,
    /// The directory it is or would be in, and its name there (not known for a descriptor).
    entry: Option<(FileId, OsString)>,
}

impl Place {
    /// Where `path` leads, `-` and descriptors included; `None` when it leads nowhere that
    /// exists or could be created (which the destination checks report).
    fn of(path: &Path) -> Option<Self> {
        let target = match destination(path).ok()? {
            Destination::Descriptor(fd) => {
                let file = FileId::of(Path::new(&format!("/proc/self/fd/{fd}")));
                return Some(Self { file, entry: None });
            }
            Destination::Path(target) => target,
        };
        let dir = target
            .parent()
            .filter(|p| !p.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        let entry = FileId::of(dir).zip(target.file_name().map(OsStr::to_owned));
        let file = FileId::of(&target);
        (file.is_some() || entry.is_some()).then_some(Self { file, entry })
    }

    /// Whether the two are one file: the same identity, or the same name in one directory.
    fn same(&self, other: &Place) -> bool {
        match (self.file, other.file) {
            (Some(a), Some(b)) => a == b,
            _ => self.entry.is_some() && self.entry == other.entry,
        }
    }
}

/// The directory a render writes its frames into, and what it names the files there.
pub struct FramesDir<'a> {
    /// `-o DIR`.
    pub dir: &'a Path,
    /// How the frames are named.
    pub pattern: &'a FramePattern,
}

impl FramesDir<'_> {
    /// Whether the render writes (or may write) `place`: a frame, the manifest, a preview or a
    /// plot, or the `.partial` of one.
    fn writes(&self, place: &Place) -> bool {
        let Some((dir, name)) = &place.entry else {
            return false;
        };
        let Some(name) = name.to_str() else {
            return false;
        };
        let name = name.strip_suffix(PARTIAL_SUFFIX).unwrap_or(name);
        let in_frames_dir = FileId::of(self.dir) == Some(*dir)
            && (name == hand_output::manifest::MANIFEST_NAME
                || hand_output::previews::PREVIEW_NAMES.contains(&name)
                || self.pattern.matches(name));
        let plots = self.dir.join(hand_output::plots::PLOTS_DIR);
        in_frames_dir
            || FileId::of(&plots) == Some(*dir) && hand_output::plots::PLOT_NAMES.contains(&name)
    }
}

/// Fails, naming both, when an output (`(flag, path)`) is one of the `inputs` (`(what it is,
/// path)`), when two outputs name one file, or when an output or an input is a file the
/// render itself writes into `frames`. Nothing is created or opened.
pub fn check(
    outputs: &[(&str, &Path)],
    inputs: &[(String, PathBuf)],
    frames: Option<&FramesDir>,
) -> Result<()> {
    let placed: Vec<(&str, &Path, Place)> = outputs
        .iter()
        .filter_map(|&(flag, path)| Place::of(path).map(|at| (flag, path, at)))
        .collect();
    for (i, (flag, path, at)) in placed.iter().enumerate() {
        if let Some(id) = at.file
            && let Some((what, input)) = inputs.iter().find(|(_, p)| FileId::of(p) == Some(id))
        {
            bail!(
                "{flag} {} is {what} ({}), which this run reads: give the output another path",
                path.display(),
                input.display()
            );
        }
        if let Some((other, other_path, _)) = placed[..i].iter().find(|(_, _, o)| o.same(at)) {
            bail!(
                "{other} {} and {flag} {} name one file: give each output a path of its own",
                other_path.display(),
                path.display()
            );
        }
        if let Some(frames) = frames.filter(|f| f.writes(at)) {
            bail!(
                "{flag} {}: the render writes that file into {} itself (its frames, {}, \
                 previews and plots): give a path outside it, or another name",
                path.display(),
                frames.dir.display(),
                hand_output::manifest::MANIFEST_NAME
            );
        }
    }
    if let Some(frames) = frames {
        for (what, input) in inputs {
            if Place::of(input).is_some_and(|at| at.file.is_some() && frames.writes(&at)) {
                bail!(
                    "-o {}: the render would write over {what} ({}), which has the name of one \
                     of its files there: render into another directory",
                    frames.dir.display(),
                    input.display()
                );
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("hand-render-guard-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn an_output_spelled_otherwise_or_linked_is_still_the_input() {
        let dir = scratch("spelling");
        let scene = dir.join("scene.yaml");
        std::fs::write(&scene, "duration: 1\n").unwrap();
        std::fs::hard_link(&scene, dir.join("hard.yaml")).unwrap();
        std::os::unix::fs::symlink(&scene, dir.join("soft.yaml")).unwrap();
        let inputs = [("the scene file".to_string(), scene.clone())];
        for spelling in ["./scene.yaml", "hard.yaml", "soft.yaml", "x/../scene.yaml"] {
            std::fs::create_dir_all(dir.join("x")).unwrap();
            let out = dir.join(spelling);
            let e = check(&[("--telemetry", &out)], &inputs, None).unwrap_err();
            assert!(
                e.to_string().contains("is the scene file"),
                "{spelling}: {e}"
            );
        }
        let fresh = dir.join("telemetry.csv");
        assert!(check(&[("--telemetry", &fresh)], &inputs, None).is_ok());
        let e = check(&[("--gltf", &fresh), ("--bvh", &fresh)], &inputs, None).unwrap_err();
        assert!(e.to_string().contains("name one file"), "{e}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn the_frames_directory_keeps_its_own_names() {
        let dir = scratch("frames");
        let pattern = FramePattern::default();
        let frames = FramesDir {
            dir: &dir,
            pattern: &pattern,
        };
        for name in [
            "manifest.json",
            "frame_0003.png",
            "preview.gif",
            "clip.mp4.partial",
        ] {
            let out = dir.join(name);
            let e = check(&[("--telemetry", &out)], &[], Some(&frames)).unwrap_err();
            assert!(e.to_string().contains("writes that file"), "{name}: {e}");
        }
        let own = dir.join("telemetry.csv");
        assert!(check(&[("--telemetry", &own)], &[], Some(&frames)).is_ok());
        std::fs::remove_dir_all(&dir).unwrap();
    }
}

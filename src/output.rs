//! Output files that never destroy what is not ours and never leave debris.
//!
//! A regular file (or a new one) is written under a temporary name beside it,
//! `NAME.partial`, and renamed over it only once complete, so a reader never sees half a
//! file and an interrupted run leaves the old one intact. A symlink is followed to its
//! target. Anything else (a FIFO, a terminal, `/dev/stdout`, a device node) is written
//! directly, since renaming over it would replace the node itself.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};

/// The suffix of a file being written.
pub const PARTIAL_SUFFIX: &str = ".partial";

/// How many symlinks are followed before giving up (the kernel's own limit is 40).
const MAX_SYMLINK_HOPS: usize = 40;

/// An output file being written.
pub struct OutputFile {
    /// Where the content ends up (symlinks resolved).
    target: PathBuf,
    /// The temporary name while writing, when the target is replaced by renaming.
    temporary: Option<PathBuf>,
    writer: BufWriter<File>,
}

/// `path` with `.partial` appended to its file name.
pub fn partial_name(path: &Path) -> PathBuf {
    let mut name = path
        .file_name()
        .map(|n| n.to_os_string())
        .unwrap_or_default();
    name.push(PARTIAL_SUFFIX);
    path.with_file_name(name)
}

/// Follows `path` through any symlinks to the path they finally name (which may not exist).
fn resolve_symlinks(path: &Path) -> Result<PathBuf> {
    let mut current = path.to_path_buf();
    for _ in 0..MAX_SYMLINK_HOPS {
        match std::fs::symlink_metadata(&current) {
            Ok(m) if m.file_type().is_symlink() => {
                let link = std::fs::read_link(&current)
                    .with_context(|| format!("cannot read the symlink {}", current.display()))?;
                current = match current.parent() {
                    Some(parent) if link.is_relative() => parent.join(link),
                    _ => link,
                };
            }
            _ => return Ok(current),
        }
    }
    bail!(
        "{} is a chain of more than {MAX_SYMLINK_HOPS} symlinks",
        path.display()
    )
}

/// Fails, naming `flag`, unless `path` can be written as a file: it is not a directory and
/// the directory it goes into exists. Checked before any work, so a long render does not end
/// in a file it cannot write.
pub fn check_destination(flag: &str, path: &Path) -> Result<()> {
    let resolved = resolve_symlinks(path)?;
    if resolved.is_dir() {
        bail!(
            "{flag} {}: that is a directory; give a file name",
            path.display()
        );
    }
    let parent = resolved
        .parent()
        .filter(|p| !p.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    if !parent.is_dir() {
        bail!(
            "{flag} {}: {} is not a directory; create it first or give another path",
            path.display(),
            parent.display()
        );
    }
    Ok(())
}

/// Fails unless `dir`, where frames go (`-o`), is a directory or does not exist yet.
pub fn check_frames_dir(dir: &Path) -> Result<()> {
    if dir.exists() && !dir.is_dir() {
        bail!(
            "-o {}: that is a file; frames go into a directory",
            dir.display()
        );
    }
    Ok(())
}

impl OutputFile {
    /// Starts writing `target`: through `target.partial` for a regular or new file,
    /// directly into anything else.
    pub fn create(target: &Path) -> Result<Self> {
        let resolved = resolve_symlinks(target)?;
        let (file, temporary) = match std::fs::metadata(&resolved) {
            Ok(m) if m.is_dir() => bail!("{} is a directory, not a file", target.display()),
            Ok(m) if !m.is_file() => {
                let file = File::options()
                    .write(true)
                    .open(&resolved)
                    .with_context(|| format!("cannot open {}", target.display()))?;
                (file, None)
            }
            _ => {
                let temporary = partial_name(&resolved);
                let file = File::create(&temporary)
                    .with_context(|| format!("cannot create {}", temporary.display()))?;
                (file, Some(temporary))
            }
        };
        Ok(Self {
            target: resolved,
            temporary,
            writer: BufWriter::new(file),
        })
    }

    /// The path being written now (the temporary name while there is one).
    pub fn writing(&self) -> &Path {
        self.temporary.as_deref().unwrap_or(&self.target)
    }

    /// The writer, for encoders that take one; its errors carry no file name, so wrap
    /// them with [`OutputFile::writing`].
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        &mut self.writer
    }

    /// Writes `bytes`; an error names the file.
    pub fn write_all(&mut self, bytes: &[u8]) -> Result<()> {
        let path = self.writing().to_path_buf();
        self.writer
            .write_all(bytes)
            .with_context(|| format!("cannot write {}", path.display()))
    }

    /// Flushes and, for a replaced file, renames it to its target name.
    pub fn commit(mut self) -> Result<()> {
        let path = self.writing().to_path_buf();
        self.writer
            .flush()
            .with_context(|| format!("cannot write {}", path.display()))?;
        if let Some(temporary) = self.temporary.take() {
            std::fs::rename(&temporary, &self.target).with_context(|| {
                format!(
                    "cannot rename {} to {}",
                    temporary.display(),
                    self.target.display()
                )
            })?;
        }
        Ok(())
    }
}

impl Drop for OutputFile {
    /// An uncommitted file leaves nothing behind (a committed one has no temporary name).
    fn drop(&mut self) {
        if let Some(temporary) = &self.temporary {
            let _ = std::fs::remove_file(temporary);
        }
    }
}

/// Removes the `.partial` files that `is_ours` recognises (by their final name) from `dir`:
/// debris of a run that was killed before it could clean up. Returns how many went.
pub fn remove_stale_partials(dir: &Path, is_ours: impl Fn(&str) -> bool) -> usize {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return 0;
    };
    entries
        .filter_map(|e| e.ok())
        .filter(|e| e.file_type().is_ok_and(|t| t.is_file()))
        .filter(|e| {
            e.file_name()
                .to_str()
                .and_then(|n| n.strip_suffix(PARTIAL_SUFFIX))
                .is_some_and(&is_ours)
        })
        .filter(|e| std::fs::remove_file(e.path()).is_ok())
        .count()
}

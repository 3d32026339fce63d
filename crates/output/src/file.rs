//! Output files that never destroy what is not ours and never leave debris.
//!
//! A regular file (or a new one) is written under a temporary name beside it,
//! `NAME.partial`, and renamed over it only once complete, so a reader never sees half a
//! file and an interrupted run leaves the old one intact. A symlink is followed to its
//! target. An open descriptor of ours (`-`, `/dev/stdout`, `/dev/stderr`, `/dev/fd/N`,
//! `/proc/self/fd/N`, met anywhere along the symlinks) is written as it is, so a shell's
//! `>> log` keeps appending and a pipe or process substitution gets the bytes; it is never
//! resolved to the file behind it and replaced. Anything else that is not a regular file (a
//! FIFO, a terminal, a device node) is written directly, since renaming over it would
//! replace the node itself.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::os::fd::{AsFd, RawFd};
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

/// Where an output's bytes go once `-` and the symlinks are followed.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Destination {
    /// One of this process's open descriptors (standard output for `-`).
    Descriptor(RawFd),
    /// A path, symlinks resolved (it may not exist yet).
    Path(PathBuf),
}

/// The descriptor `path` names as written, without following it: `-` (standard output), or
/// `N` in a directory that is this process's descriptor table (`/dev/fd`, `/proc/self/fd`,
/// `/proc/<our pid>/fd`). `/dev/stdout` and `/dev/stderr` are symlinks into that table.
fn descriptor_named(path: &Path) -> Option<RawFd> {
    if path.as_os_str() == "-" {
        return Some(1);
    }
    let fd: RawFd = path.file_name()?.to_str()?.parse().ok()?;
    let table = std::fs::canonicalize(path.parent()?).ok()?;
    let ours = Path::new("/proc")
        .join(std::process::id().to_string())
        .join("fd");
    (table == ours).then_some(fd)
}

/// Where `path` leads: an open descriptor of ours, or a path with its symlinks resolved.
pub fn destination(path: &Path) -> Result<Destination> {
    let mut current = path.to_path_buf();
    for _ in 0..MAX_SYMLINK_HOPS {
        if let Some(fd) = descriptor_named(&current) {
            return Ok(Destination::Descriptor(fd));
        }
        match std::fs::symlink_metadata(&current) {
            Ok(m) if m.file_type().is_symlink() => {
                let link = std::fs::read_link(&current)
                    .with_context(|| format!("cannot read the symlink {}", current.display()))?;
                current = match current.parent() {
                    Some(parent) if link.is_relative() => parent.join(link),
                    _ => link,
                };
            }
            _ => return Ok(Destination::Path(current)),
        }
    }
    bail!(
        "{} is a chain of more than {MAX_SYMLINK_HOPS} symlinks",
        path.display()
    )
}

/// A new handle on this process's open descriptor `fd`, sharing its offset and its append
/// mode (as `dup` does); an error names `path` when `fd` is not open.
fn duplicate_descriptor(fd: RawFd, path: &Path) -> Result<File> {
    // A descriptor of ours is open exactly when the table lists it.
    if std::fs::symlink_metadata(format!("/proc/self/fd/{fd}")).is_err() {
        bail!(
            "{}: descriptor {fd} is not open in this process",
            path.display()
        );
    }
    // SAFETY: the table lists `fd` as open just above, and nothing in this process closes
    // descriptors it did not open; the borrow lasts only for the duplication.
    let borrowed = unsafe { std::os::fd::BorrowedFd::borrow_raw(fd) };
    let owned = borrowed
        .as_fd()
        .try_clone_to_owned()
        .with_context(|| format!("cannot write to {} (descriptor {fd})", path.display()))?;
    Ok(File::from(owned))
}

/// Fails, naming `flag`, unless `path` can be written as a file: it is not a directory and
/// the directory it goes into exists. Checked before any work, so a long render does not end
/// in a file it cannot write.
pub fn check_destination(flag: &str, path: &Path) -> Result<()> {
    let resolved = match destination(path)? {
        Destination::Descriptor(fd) => return duplicate_descriptor(fd, path).map(drop),
        Destination::Path(resolved) => resolved,
    };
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
    /// Starts writing `target`, a file the user named: through `target.partial` for a
    /// regular or new file, into the descriptor itself for one of ours (`-` is standard
    /// output), directly into anything else.
    pub fn create(target: &Path) -> Result<Self> {
        Self::open(target, true)
    }

    /// Starts writing `target`, a file the program names in a directory it writes into (a
    /// frame, the manifest, a preview): through `target.partial`, and only over a regular
    /// file, so a FIFO or device left under that name is an error, not a wait or a write
    /// into it.
    pub fn create_in_output_dir(target: &Path) -> Result<Self> {
        Self::open(target, false)
    }

    fn open(target: &Path, any_kind: bool) -> Result<Self> {
        let resolved = match destination(target)? {
            Destination::Descriptor(fd) if any_kind => {
                return Ok(Self {
                    target: target.to_path_buf(),
                    temporary: None,
                    writer: BufWriter::new(duplicate_descriptor(fd, target)?),
                });
            }
            Destination::Descriptor(_) => bail!(
                "{} is a standard stream or descriptor, not a file: remove it or write elsewhere",
                target.display()
            ),
            Destination::Path(resolved) => resolved,
        };
        let (file, temporary) = match std::fs::metadata(&resolved) {
            Ok(m) if m.is_dir() => bail!("{} is a directory, not a file", target.display()),
            Ok(m) if !m.is_file() && !any_kind => bail!(
                "{} is not a regular file (a FIFO or a device?): remove it, or render into \
                 another directory",
                target.display()
            ),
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

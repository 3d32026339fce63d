//! Files written so that a reader never sees a partial one: into a temporary name beside the
//! target, renamed over it only once complete.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};

/// A file being written under a temporary name.
pub struct AtomicFile {
    target: PathBuf,
    temporary: PathBuf,
    writer: BufWriter<File>,
}

impl AtomicFile {
    /// Starts writing `target` (as `target.partial` until [`AtomicFile::commit`]).
    pub fn create(target: &Path) -> Result<Self> {
        let mut name = target
            .file_name()
            .map(|n| n.to_os_string())
            .unwrap_or_default();
        name.push(".partial");
        let temporary = target.with_file_name(name);
        let file = File::create(&temporary)
            .with_context(|| format!("cannot create {}", temporary.display()))?;
        Ok(Self {
            target: target.to_path_buf(),
            temporary,
            writer: BufWriter::new(file),
        })
    }

    /// The writer.
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        &mut self.writer
    }

    /// Flushes and renames the file to its target name.
    pub fn commit(mut self) -> Result<()> {
        self.writer
            .flush()
            .with_context(|| format!("cannot write {}", self.temporary.display()))?;
        std::fs::rename(&self.temporary, &self.target).with_context(|| {
            format!(
                "cannot rename {} to {}",
                self.temporary.display(),
                self.target.display()
            )
        })
    }
}

impl Drop for AtomicFile {
    /// An uncommitted file leaves nothing behind; a committed one was renamed away already, so
    /// this finds nothing to remove.
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.temporary);
    }
}

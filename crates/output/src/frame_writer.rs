//! PNG frames written on a thread of their own, so encoding overlaps drawing the next frame.

use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::JoinHandle;

use anyhow::{Context, Result, anyhow};
use image::ImageEncoder;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};

use crate::file::OutputFile;
use crate::manifest::sha256_hex;

/// One frame to write: RGBA8 rows, top first.
struct Job {
    index: usize,
    path: PathBuf,
    pixels: Vec<u8>,
}

/// What the writer did: seconds spent encoding, and the SHA-256 of each frame written.
#[derive(Debug, Default)]
pub struct Written {
    /// Seconds spent encoding and writing.
    pub busy: f64,
    /// `(frame index, hex SHA-256 of its file)`, in the order written.
    pub hashes: Vec<(usize, String)>,
}

/// The writer thread and the queue feeding it.
pub struct FrameWriter {
    sender: Option<SyncSender<Job>>,
    thread: Option<JoinHandle<Result<Written>>>,
}

/// `pixels` (RGBA8, `width` x `height`) encoded as a PNG at fast compression; `path` names
/// the file in errors.
pub fn encode_png(path: &Path, pixels: &[u8], width: u32, height: u32) -> Result<Vec<u8>> {
    let mut bytes = Vec::new();
    PngEncoder::new_with_quality(&mut bytes, CompressionType::Fast, FilterType::Sub)
        .write_image(pixels, width, height, image::ExtendedColorType::Rgba8)
        .with_context(|| format!("cannot encode {}", path.display()))?;
    Ok(bytes)
}

/// Writes `pixels` (RGBA8, `width` x `height`) as a PNG at fast compression into `path`, a
/// file of the run's output directory (see [`OutputFile::create_in_output_dir`]); returns
/// the file's SHA-256.
pub fn write_png(path: &Path, pixels: &[u8], width: u32, height: u32) -> Result<String> {
    let bytes = encode_png(path, pixels, width, height)?;
    let mut file = OutputFile::create_in_output_dir(path)?;
    file.writer()
        .write_all(&bytes)
        .with_context(|| format!("cannot write {}", file.writing().display()))?;
    file.commit()?;
    Ok(sha256_hex(&bytes))
}

/// Writes opaque RGB8 `pixels` (`width` x `height`, as plotters draws) as an RGBA PNG, as
/// [`write_png`] does.
pub fn write_rgb_png(path: &Path, pixels: &[u8], width: u32, height: u32) -> Result<()> {
    let rgba: Vec<u8> = pixels
        .chunks_exact(3)
        .flat_map(|p| [p[0], p[1], p[2], 255])
        .collect();
    write_png(path, &rgba, width, height).map(|_| ())
}

impl FrameWriter {
    /// A writer of `width` x `height` frames; at most two wait in the queue, so memory stays flat.
    pub fn new(width: u32, height: u32) -> Self {
        let (sender, receiver): (SyncSender<Job>, Receiver<Job>) = sync_channel(2);
        let thread = std::thread::spawn(move || -> Result<Written> {
            let mut written = Written::default();
            for job in receiver {
                let started = std::time::Instant::now();
                let hash = write_png(&job.path, &job.pixels, width, height)?;
                written.hashes.push((job.index, hash));
                written.busy += started.elapsed().as_secs_f64();
            }
            Ok(written)
        });
        Self {
            sender: Some(sender),
            thread: Some(thread),
        }
    }

    /// Queues frame `index`; fails early if the writer has already failed.
    pub fn write(&mut self, index: usize, path: PathBuf, pixels: Vec<u8>) -> Result<()> {
        let sender = self
            .sender
            .as_ref()
            .ok_or_else(|| anyhow!("the frame writer is closed"))?;
        if sender
            .send(Job {
                index,
                path,
                pixels,
            })
            .is_err()
        {
            // The thread has stopped: its result says why.
            return self.finish().map(|_| ());
        }
        Ok(())
    }

    /// Waits for every queued frame to be written; says what was written (nothing on a
    /// second call).
    pub fn finish(&mut self) -> Result<Written> {
        self.sender = None;
        match self.thread.take() {
            Some(t) => t
                .join()
                .map_err(|_| anyhow!("the frame writer thread panicked"))?,
            None => Ok(Written::default()),
        }
    }
}

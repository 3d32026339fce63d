//! PNG frames written on a thread of their own, so encoding overlaps drawing the next frame.

use std::path::{Path, PathBuf};
use std::sync::mpsc::{Receiver, SyncSender, sync_channel};
use std::thread::JoinHandle;

use anyhow::{Context, Result, anyhow};
use image::ImageEncoder;
use image::codecs::png::{CompressionType, FilterType, PngEncoder};

use crate::output::OutputFile;

/// One frame to write: RGBA8 rows, top first.
struct Job {
    path: PathBuf,
    pixels: Vec<u8>,
}

/// The writer thread and the queue feeding it.
pub struct FrameWriter {
    sender: Option<SyncSender<Job>>,
    thread: Option<JoinHandle<Result<f64>>>,
}

/// The name of frame `index` (`frame_0000.png`, as ffmpeg's `frame_%04d.png` reads).
pub fn frame_name(index: usize) -> String {
    format!("frame_{index:04}.png")
}

/// Whether `name` is a frame's file name (`frame_` digits `.png`).
pub fn is_frame_name(name: &str) -> bool {
    name.strip_prefix("frame_")
        .and_then(|n| n.strip_suffix(".png"))
        .is_some_and(|d| d.len() >= 4 && d.bytes().all(|b| b.is_ascii_digit()))
}

/// Writes `pixels` (RGBA8, `width` x `height`) as a PNG at fast compression.
pub fn write_png(path: &Path, pixels: &[u8], width: u32, height: u32) -> Result<()> {
    let mut file = OutputFile::create(path)?;
    let writing = file.writing().to_path_buf();
    PngEncoder::new_with_quality(file.writer(), CompressionType::Fast, FilterType::Sub)
        .write_image(pixels, width, height, image::ExtendedColorType::Rgba8)
        .with_context(|| format!("cannot write {}", writing.display()))?;
    file.commit()
}

impl FrameWriter {
    /// A writer of `width` x `height` frames; at most two wait in the queue, so memory stays flat.
    pub fn new(width: u32, height: u32) -> Self {
        let (sender, receiver): (SyncSender<Job>, Receiver<Job>) = sync_channel(2);
        let thread = std::thread::spawn(move || -> Result<f64> {
            let mut busy = 0.0;
            for job in receiver {
                let started = std::time::Instant::now();
                write_png(&job.path, &job.pixels, width, height)?;
                busy += started.elapsed().as_secs_f64();
            }
            Ok(busy)
        });
        Self {
            sender: Some(sender),
            thread: Some(thread),
        }
    }

    /// Queues a frame; fails early if the writer has already failed.
    pub fn write(&mut self, path: PathBuf, pixels: Vec<u8>) -> Result<()> {
        let sender = self
            .sender
            .as_ref()
            .ok_or_else(|| anyhow!("the frame writer is closed"))?;
        if sender.send(Job { path, pixels }).is_err() {
            // The thread has stopped: its result says why.
            return self.finish().map(|_| ());
        }
        Ok(())
    }

    /// Waits for every queued frame to be written; returns the seconds spent encoding.
    pub fn finish(&mut self) -> Result<f64> {
        self.sender = None;
        match self.thread.take() {
            Some(t) => t
                .join()
                .map_err(|_| anyhow!("the frame writer thread panicked"))?,
            None => Ok(0.0),
        }
    }
}

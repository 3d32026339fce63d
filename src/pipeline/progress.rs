//! Progress of long work on stderr: a live line with frame count and ETA on a terminal (one
//! bar per running scene under a batch's overall bar, through indicatif), plain log lines
//! (about every 10 %) otherwise, nothing when quiet.

use std::io::{IsTerminal, Write};
use std::time::Instant;

/// How progress is shown.
enum Style {
    Quiet,
    Live,
    Log,
    /// A bar among a batch's bars on a terminal.
    Bar(indicatif::ProgressBar),
}

/// Progress over a known number of frames.
pub struct Progress {
    style: Style,
    total: usize,
    done: usize,
    started: Instant,
    what: &'static str,
    /// `[scene] ` before every line in a batch.
    prefix: String,
}

impl Progress {
    /// Progress over `total` frames of `what` ("simulating", "rendering"); with a `label`
    /// (a batch's scene), lines that start with it, since several scenes run at once, or a
    /// bar among `bars` when the batch draws them.
    pub fn new(
        total: usize,
        quiet: bool,
        what: &'static str,
        label: Option<&str>,
        bars: Option<&indicatif::MultiProgress>,
    ) -> Self {
        let style = if quiet {
            Style::Quiet
        } else if let Some(bars) = bars {
            let bar = bars.add(indicatif::ProgressBar::new(total as u64));
            bar.set_style(bar_style(&format!("[{}] {what}", label.unwrap_or(""))));
            Style::Bar(bar)
        } else if label.is_none() && std::io::stderr().is_terminal() {
            Style::Live
        } else {
            Style::Log
        };
        Self {
            style,
            total,
            done: 0,
            started: Instant::now(),
            what,
            prefix: label.map_or(String::new(), |l| format!("[{l}] ")),
        }
    }

    /// One more frame done.
    pub fn tick(&mut self) {
        self.done += 1;
        let elapsed = self.started.elapsed().as_secs_f64();
        let eta = elapsed / self.done as f64 * (self.total - self.done.min(self.total)) as f64;
        let err = &mut std::io::stderr();
        match &self.style {
            Style::Quiet => {}
            Style::Bar(bar) => bar.inc(1),
            Style::Live => {
                let width = 30;
                let filled = width * self.done / self.total.max(1);
                let _ = write!(
                    err,
                    "\r{} [{}{}] {}/{} frames, ETA {eta:.1} s ",
                    self.what,
                    "#".repeat(filled),
                    " ".repeat(width - filled),
                    self.done,
                    self.total
                );
                let _ = err.flush();
            }
            Style::Log => {
                let step = (self.total / 10).max(1);
                if self.done.is_multiple_of(step) || self.done == self.total {
                    let _ = writeln!(
                        err,
                        "{}{} frame {}/{} ({elapsed:.1} s, ETA {eta:.1} s)",
                        self.prefix, self.what, self.done, self.total
                    );
                }
            }
        }
    }

    /// A line of its own (the adapter in use ...), unless quiet.
    pub fn note(&self, line: &str) {
        match &self.style {
            Style::Quiet => {}
            Style::Bar(bar) => bar.println(format!("{}{line}", self.prefix)),
            _ => {
                let _ = writeln!(std::io::stderr(), "{}{line}", self.prefix);
            }
        }
    }

    /// Ends the live line without a summary (the run stopped early and says why itself).
    pub fn abandon(self) {
        match &self.style {
            Style::Live => {
                let _ = writeln!(std::io::stderr());
            }
            Style::Bar(bar) => bar.abandon(),
            _ => {}
        }
    }

    /// Ends the live line and reports the total time.
    pub fn finish(self) {
        let elapsed = self.started.elapsed().as_secs_f64();
        let err = &mut std::io::stderr();
        match &self.style {
            Style::Quiet => {}
            Style::Bar(bar) => bar.finish_and_clear(),
            Style::Live => {
                let _ = writeln!(
                    err,
                    "\r{} {} frames in {elapsed:.1} s{}",
                    self.what,
                    self.done,
                    " ".repeat(30)
                );
            }
            Style::Log => {
                let _ = writeln!(
                    err,
                    "{}{} done: {} frames in {elapsed:.1} s",
                    self.prefix, self.what, self.done
                );
            }
        }
    }
}

/// A bar's look: its label, the bar, frames done of all, elapsed time and ETA.
pub fn bar_style(label: &str) -> indicatif::ProgressStyle {
    let template =
        format!("{{prefix}}{label} [{{bar:30}}] {{pos}}/{{len}} {{elapsed}} ETA {{eta}}");
    indicatif::ProgressStyle::with_template(&template)
        .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
        .progress_chars("#> ")
}

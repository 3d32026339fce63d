//! SIGINT and SIGTERM as a request to stop: the frame loop finishes the frame in flight,
//! cleans up and reports how far it got, instead of dying mid-write.
//!
//! Only a loop that looks for the request can honour it, so a signal must not wait on one
//! that is not looking: when no loop is watching (the run is opening its inputs and outputs,
//! perhaps blocked on a FIFO or a full pipe), the signal ends the process at once; when one
//! is, it has [`STOP_GRACE`] to finish before the process ends anyway.

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::time::{Duration, Instant};

use anyhow::{Context, Result};
use signal_hook::consts::{SIGINT, SIGTERM};

/// How long a watching loop has, after a stop signal, to finish its frame in flight, write
/// what is queued and its manifest, before the process ends without it. A 1280x720 frame takes
/// well under a second on a software rasteriser, a 16384x16384 one seconds.
pub const STOP_GRACE: Duration = Duration::from_secs(30);

/// How often the watchdog looks for a signal.
const WATCHDOG_POLL: Duration = Duration::from_millis(50);

/// Which stop signal has arrived (0 while none has), and how many loops are watching for it.
pub struct StopRequest {
    signal: Arc<AtomicUsize>,
    watchers: Arc<AtomicUsize>,
}

/// A loop watching for the stop request, from [`StopRequest::watching`] until dropped.
pub struct Watching<'a> {
    watchers: &'a AtomicUsize,
}

impl Drop for Watching<'_> {
    fn drop(&mut self) {
        self.watchers.fetch_sub(1, Ordering::SeqCst);
    }
}

impl StopRequest {
    /// Starts listening for SIGINT and SIGTERM. A second signal of either kind ends the
    /// process at once, as if no handler were installed; so does the first when no loop is
    /// watching, or once [`STOP_GRACE`] has passed.
    pub fn listen() -> Result<Self> {
        let signal = Arc::new(AtomicUsize::new(0));
        for sig in [SIGINT, SIGTERM] {
            let arrived = Arc::new(std::sync::atomic::AtomicBool::new(false));
            // Registered first, so it sees the flag the second time round.
            signal_hook::flag::register_conditional_default(sig, arrived.clone())
                .context("cannot install a signal handler")?;
            signal_hook::flag::register(sig, arrived).context("cannot install a signal handler")?;
            signal_hook::flag::register_usize(sig, signal.clone(), sig as usize)
                .context("cannot install a signal handler")?;
        }
        let request = Self {
            signal,
            watchers: Arc::new(AtomicUsize::new(0)),
        };
        request.start_watchdog()?;
        Ok(request)
    }

    /// Marks a loop that polls [`StopRequest::received`] between bounded steps.
    pub fn watching(&self) -> Watching<'_> {
        self.watchers.fetch_add(1, Ordering::SeqCst);
        Watching {
            watchers: &self.watchers,
        }
    }

    /// The thread that ends the process when a signal is not being honoured.
    fn start_watchdog(&self) -> Result<()> {
        let (signal, watchers) = (self.signal.clone(), self.watchers.clone());
        std::thread::Builder::new()
            .name("stop-watchdog".into())
            .spawn(move || {
                let received = loop {
                    if let Some(s) = Signal::from_number(signal.load(Ordering::SeqCst)) {
                        break s;
                    }
                    std::thread::sleep(WATCHDOG_POLL);
                };
                let since = Instant::now();
                while watchers.load(Ordering::SeqCst) > 0 && since.elapsed() < STOP_GRACE {
                    std::thread::sleep(WATCHDOG_POLL);
                }
                // Still running: whatever it waits on is not a loop that stops.
                let why = if since.elapsed() >= STOP_GRACE {
                    format!("the run did not stop within {} s", STOP_GRACE.as_secs())
                } else {
                    "it was waiting on a file or stream, not drawing".to_string()
                };
                eprintln!(
                    "hand-render: stopped by {} ({why}); files being written were left as .partial",
                    received.name()
                );
                std::process::exit(i32::from(received.exit_code()));
            })
            .context("cannot start the signal watchdog")?;
        Ok(())
    }

    /// The signal that asked to stop, if one has.
    pub fn received(&self) -> Option<Signal> {
        Signal::from_number(self.signal.load(Ordering::SeqCst))
    }
}

/// A stop signal.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Signal {
    /// SIGINT (Ctrl-C).
    Interrupt,
    /// SIGTERM.
    Terminate,
}

impl Signal {
    /// The signal with this number, if it is one of the two.
    fn from_number(number: usize) -> Option<Self> {
        match number as i32 {
            SIGINT => Some(Signal::Interrupt),
            SIGTERM => Some(Signal::Terminate),
            _ => None,
        }
    }

    /// The shell's exit status for a process ended by this signal: 128 + its number.
    pub fn exit_code(self) -> u8 {
        match self {
            Signal::Interrupt => 130,
            Signal::Terminate => 143,
        }
    }

    /// Its name.
    pub fn name(self) -> &'static str {
        match self {
            Signal::Interrupt => "SIGINT",
            Signal::Terminate => "SIGTERM",
        }
    }
}

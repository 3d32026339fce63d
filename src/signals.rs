//! SIGINT and SIGTERM as a request to stop: the frame loop finishes the frame in flight,
//! cleans up and reports how far it got, instead of dying mid-write.

use std::sync::Arc;
use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::{Context, Result};
use signal_hook::consts::{SIGINT, SIGTERM};

/// Which stop signal has arrived (0 while none has).
pub struct StopRequest {
    signal: Arc<AtomicUsize>,
}

impl StopRequest {
    /// Starts listening for SIGINT and SIGTERM. A second signal of either kind ends the
    /// process at once, as if no handler were installed.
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
        Ok(Self { signal })
    }

    /// The signal that asked to stop, if one has.
    pub fn received(&self) -> Option<Signal> {
        match self.signal.load(Ordering::SeqCst) as i32 {
            SIGINT => Some(Signal::Interrupt),
            SIGTERM => Some(Signal::Terminate),
            _ => None,
        }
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

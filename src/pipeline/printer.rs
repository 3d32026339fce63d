//! Progress lines of their own, above the progress bars when a batch draws them.

use super::outputs::Outputs;

/// A progress line of its own (with the batch's scene label), unless quiet.
pub fn say(outputs: &Outputs, line: &str) {
    if outputs.quiet {
        return;
    }
    let line = match outputs.label {
        Some(l) => format!("[{l}] {line}"),
        None => line.to_owned(),
    };
    match outputs.bars {
        Some(bars) => {
            let _ = bars.println(line);
        }
        None => eprintln!("{line}"),
    }
}

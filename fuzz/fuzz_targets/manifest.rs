//! The `manifest.json` reader (and the clip check a resumed render makes with what it read)
//! must answer any bytes with a manifest or an error, never a panic or a hang.
#![no_main]

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let _ = hand_output::manifest::read_and_check(data);
});

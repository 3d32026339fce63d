//! The model loader must answer any bytes with a model or an error, never a panic or a hang.
#![no_main]

use std::path::Path;

use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = hand_model::Model::from_yaml(Path::new("fuzz.yaml"), text);
    }
});

//! The `poses_from` CSV reader must answer any bytes with targets or an error, never a panic
//! or a hang.
#![no_main]

use std::path::Path;
use std::sync::OnceLock;

use libfuzzer_sys::fuzz_target;

fn model() -> &'static hand_model::Model {
    static MODEL: OnceLock<hand_model::Model> = OnceLock::new();
    MODEL.get_or_init(|| hand_model::thesis_model().expect("the built-in model loads"))
}

fuzz_target!(|data: &[u8]| {
    if let Ok(text) = std::str::from_utf8(data) {
        let _ = hand_scene::scene_poses::captured_track(Path::new("fuzz.csv"), text, model());
    }
});

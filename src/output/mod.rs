//! What a run writes and reads back: output files that never destroy what is not ours, frame
//! lists and name patterns, PNG frames, the manifest and the telemetry.

pub mod file;
pub mod frame_list;
pub mod frame_pattern;
pub mod frame_writer;
pub mod manifest;
pub mod png_file;
pub mod telemetry;

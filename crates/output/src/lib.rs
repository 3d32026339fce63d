//! What a run writes, and reads back: output files that never destroy what is not ours, frame
//! lists and name patterns, PNG frames, the manifest and the telemetry; and what it makes
//! beside the frames: previews, plots, the colour legend drawn into frames, the font they are
//! labelled in, and the glTF and BVH exports. It knows the formats, not the run: the binary's
//! pipeline decides what to write and when.
#![deny(missing_docs)]

pub mod export;
pub mod file;
pub mod font;
pub mod frame_list;
pub mod frame_pattern;
pub mod frame_writer;
pub mod legend;
pub mod manifest;
pub mod plots;
pub mod png_file;
pub mod previews;
pub mod telemetry;

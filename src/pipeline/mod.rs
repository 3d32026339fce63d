//! The run pipeline: plan a scene, execute it frame by frame into the frame sink, watch for
//! signals and shortfalls, and report progress.

pub mod execute;
pub mod outputs;
pub mod overwrite_guard;
pub mod painter;
pub mod plan;
pub mod printer;
pub mod progress;
pub mod scene_job;
pub mod shortfall;
pub mod signals;
pub mod sink;

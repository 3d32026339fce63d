//! The scene language: a YAML scene file parsed and validated against the model before any
//! work, into the activation timeline, the pose targets (keyframed, captured or named), the
//! simulation options and the render plan (image, camera, look). Errors name the file, line,
//! field and what would be valid. It knows no graphics API; the fuzzers and the property tests
//! drive it directly.
#![deny(missing_docs)]

pub mod muscle_color;
pub mod scene;
pub mod scene_poses;
pub mod scene_render;

pub use scene::Scene;

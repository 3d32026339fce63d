//! Clips exported for animation tools: binary glTF 2.0 (`--gltf`) and BVH (`--bvh`), from the
//! poses recorded while the clip is simulated.

pub mod bvh;
pub mod frame;
pub mod gltf;
pub mod recording;
pub mod skeleton;

pub use frame::ExportFrame;
pub use recording::{RecordedFrame, Recording};
pub use skeleton::Skeleton;

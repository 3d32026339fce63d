//! The headless wgpu renderer: draws one pose of the hand into an off-screen texture and reads
//! it back as RGBA pixels. It knows the model (bones, muscle paths), not the physics: a frame
//! is each body's motion from rest plus each muscle's colour, seen by a [`Camera`], lit by a key
//! light that casts shadows and a fill light, with baked ambient occlusion, an optional skin
//! deformed on the GPU by dual-quaternion skinning, and an optional floor that catches the
//! shadow.
#![deny(missing_docs)]

pub mod ao;
pub mod belly;
mod bindings;
pub mod camera;
pub mod colormap;
pub mod crop;
pub mod floor;
mod floor_mask;
mod frame_targets;
pub mod geometry;
pub mod gpu;
mod pipelines;
mod renderer;
pub mod settings;
mod shadow;
mod skin_buffers;
pub mod tube_occlusion;

pub use camera::{Camera, CameraTrack, Framing, Preset};
pub use geometry::HandGeometry;
pub use gpu::{AdapterSummary, BackendChoice, Gpu, RenderError, list_adapters};
pub use renderer::Renderer;
pub use settings::{Background, DEFAULT_SKIN_COLOR, RenderSettings, SKIN_OPACITY, SkinMode};
pub use skin_buffers::MAX_SKIN_BODIES;

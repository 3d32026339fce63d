//! The headless wgpu renderer: draws one pose of the hand into an off-screen texture and reads
//! it back as RGBA pixels. It knows the model (bones, muscle paths), not the physics: a frame
//! is each body's motion from rest plus each muscle's colour, seen by a [`Camera`], lit by a key
//! light that casts shadows and a fill light, with baked ambient occlusion, an optional skin
//! deformed on the GPU by dual-quaternion skinning, and an optional floor that catches the
//! shadow.
#![deny(missing_docs)]

mod bindings;
mod floor_mask;
mod frame_targets;
pub mod gpu;
mod pipelines;
mod renderer;
mod shadow;
mod skin_buffers;

// What it draws comes from the CPU side, `hand-draw`, re-exported whole.
pub use gpu::{AdapterSummary, BackendChoice, Gpu, RenderError, list_adapters};
pub use hand_draw::{
    Background, Camera, CameraTrack, DEFAULT_SKIN_COLOR, Framing, HandBox, HandGeometry, Preset,
    RenderSettings, SKIN_OPACITY, SkinMode,
};
pub use hand_draw::{
    ao, belly, camera, colormap, crop, floor, follow, geometry, settings, tube_occlusion,
};
pub use renderer::Renderer;
pub use skin_buffers::MAX_SKIN_BODIES;

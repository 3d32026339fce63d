//! The CPU side of drawing the hand, with no graphics API: where the cameras stand and what
//! they frame, the colour maps, the vertices of bones, muscle bellies and tendons for a pose
//! (the tubes kept under the skin where one is drawn),
//! the ambient occlusion baked into the bones and cast by the tubes, the rectangle of the
//! frame the anatomy covers, the floor behind the hand, and the settings that say how a frame
//! looks. `hand-render-gpu` draws what this crate computes; the scene language and the tools
//! use it without linking wgpu.
#![deny(missing_docs)]

pub mod ao;
pub mod belly;
pub mod camera;
pub mod colormap;
pub mod crop;
pub mod floor;
pub mod follow;
pub mod geometry;
pub mod settings;
pub mod skin_clearance;
pub mod tube_occlusion;

pub use camera::{Camera, CameraTrack, Framing, HandBox, Preset};
pub use geometry::HandGeometry;
pub use settings::{Background, DEFAULT_SKIN_COLOR, RenderSettings, SKIN_OPACITY, SkinMode};

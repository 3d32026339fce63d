//! What a run makes beside the frames: previews, plots, the colour legend drawn into frames,
//! the font they are labelled in, and the glTF and BVH exports.

pub mod export;
pub mod font;
pub mod legend;
pub mod plots;
pub mod previews;

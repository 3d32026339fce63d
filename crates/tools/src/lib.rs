//! Maintainer tools that (re)generate the shipped assets: the model file from the thesis's
//! appendix text, the bone meshes from the model, and the skin around them.
#![deny(missing_docs)]

pub mod anatomical;
pub mod anatomy;
pub mod appendix;
pub mod decimate;
pub mod emit;
pub mod hand25;
pub mod make_meshes;
pub mod meshgen;
pub mod myohand;
pub mod pcsa;
pub mod quality;
pub mod register;
pub mod remesh;
pub mod skeleton;
pub mod skin;
pub mod voxels;

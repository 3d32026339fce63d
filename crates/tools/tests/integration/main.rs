//! The asset tools' integration tests, in one crate so that they compile and link once.

mod assets_up_to_date;
mod bone_assets;

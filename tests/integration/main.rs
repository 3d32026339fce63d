//! The binary's end-to-end tests, in one crate so that they compile and link once: each
//! module runs the built `hand-render` (or its library) the way a user or a render farm does.

mod batch;
mod cli;
mod compare;
mod export;
mod farm;
mod framing;
mod golden;
mod hands;
mod parser_properties;
mod poses;
mod previews;
mod render;
mod report;
mod robustness;
mod scenes;
mod util;

//! The model crate's integration tests, in one crate so that they compile and link once.

mod hand25;
mod loader_errors;
mod myohand_arms;
mod skin;
mod thesis_model;

//! The simulator's integration tests, in one crate so that they compile and link once.

mod collisions;
mod common;
mod contacts;
mod dynamics;
mod extension;
mod time_steps;
mod tracking;

//! cosim's integration tests: one binary (see Cargo.toml `[[test]]`).
// A test's own diagnostics are not cosim's output (clippy.toml keeps that to src/text.rs).
#![allow(clippy::disallowed_macros)]

mod bag;
mod cache;
mod ci_templates;
mod common;
mod docs;
mod drive;
mod dynamics;
mod engine;
mod formulations;
mod hostile_inputs;
mod house;
mod inputs;
mod lateral;
mod meshes;
mod model;
mod mujoco;
mod output_folders;
mod outputs;
mod plans;
mod plausibility;
mod profile;
mod properties;
mod robot_detection;
mod scenarios;
mod supports;
mod sweep;
mod trajectory;
mod urdf_refusals;
mod verdicts;
mod xacro;

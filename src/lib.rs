//! FlexArm Lab: a teaching and research environment for a single-link
//! flexible manipulator, rebuilt from SCEFMAS (Sheffield).
//!
//! - [`engine`]: the pure numerical core (finite-difference arm, excitations,
//!   spectra, NARX identification, GA, validation, control). No web crate.
//! - `ui` (wasm32 only): the Leptos page over the engine.

pub mod engine;

#[cfg(target_arch = "wasm32")]
pub mod ui;

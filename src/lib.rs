//! FlexArm Lab: a teaching and research environment for a single-link
//! flexible manipulator, rebuilt from SCEFMAS (Sheffield).
//!
//! - [`engine`]: the pure numerical core (finite-difference arm, excitations,
//!   spectra, NARX identification, GA, validation, control). No web crate.
//! - [`page`]: what the page keeps and shares (the URL query, the session
//!   document), over the engine and never under it; compiled on every
//!   target so it is tested natively.
//! - `ui` (wasm32 only): the Leptos page over the engine.

pub mod engine;
pub mod page;

#[cfg(target_arch = "wasm32")]
pub mod ui;

//! The numerical core. Everything here builds and tests natively and in wasm;
//! nothing here touches the web, a clock, a global RNG or the file system.
//!
//! Layers, each importing only those before it (checked by
//! `tests/integration/layers.rs`):
//!
//! - [`core`]: settings rows and their one wording, choices, file headers,
//!   maths, the stable sort, and the numerics several areas share (QR least
//!   squares, Levenberg–Marquardt, polynomial roots and Schur–Cohn)
//! - [`sim`]: the arm, the FD solver, one open-loop run and their settings;
//!   [`signal`]: excitations, anti-alias resampling, spectra, statistics;
//!   [`data`]: named input-output columns, CSV in and out
//! - [`model`]: the NARX predictor interface every model implements, and its
//!   one-step, k-step and free-run predictions
//! - [`ident`]: least-squares ARX and the rest of linear identification
//!   (`ident::arx`), NARX MLP and RBF networks and their training
//! - [`ga`]: the genetic algorithm and its ARX fit; [`validation`]: metrics,
//!   correlation tests, reports; [`control`]: the closed-loop test-bed;
//!   [`sweep`]: parameter sweeps of the modes
//! - [`jobs`]: long identification jobs as data plus a stepped runner (the
//!   page's worker and the CLI run the same)
//!
//! What the page keeps and links (the URL query, the session document) is
//! the page's (`crate::page`), above the engine.

pub mod control;
pub mod core;
pub mod data;
pub mod ga;
pub mod ident;
pub mod jobs;
pub mod model;
pub mod signal;
pub mod sim;
pub mod sweep;
pub mod validation;

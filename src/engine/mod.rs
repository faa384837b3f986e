//! The numerical core. Everything here builds and tests natively and in wasm;
//! nothing here touches the web, a clock, a global RNG or the file system.
//!
//! - [`settings`]: one definition of every numeric setting and its parsing;
//!   [`choice`]: the one convention of the choice enums
//! - [`params`]: user text → validated arm, simulation and excitation settings
//! - [`arm`]: the arm model, the FD solver, analytic natural frequencies
//! - [`signal`]: excitations, anti-alias resampling, spectra, statistics
//! - [`simulate`]: one open-loop FD run → a [`data::DataSet`] and the y(x, t) surface
//! - [`data`]: named input-output columns, CSV in and out
//! - [`model`]: the NARX predictor interface every model implements
//! - [`ident`]: least-squares ARX, NARX MLP and RBF networks and their training
//! - [`ga`]: the genetic algorithm fitting parametric ARX models
//! - [`jobs`]: long identification jobs as data plus a stepped runner (used by the web worker)
//! - [`validation`]: OSA / MPO predictions, metrics, correlation tests, reports
//! - [`control`]: closed-loop hub-angle control test-bed
//! - [`sweep`]: parameter sweeps: analytic and FD-measured modes against payload, hub inertia, …

pub mod arm;
pub mod choice;
pub mod control;
pub mod data;
pub mod file_header;
pub mod ga;
pub mod ident;
pub mod jobs;
pub mod maths;
pub mod model;
pub mod order;
pub mod params;
pub mod settings;
pub mod signal;
pub mod simulate;
pub mod sweep;
pub mod validation;

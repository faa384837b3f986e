//! The simulated arm: its settings, the FD solver and one open-loop run.
//!
//! - [`params`]: the arm/simulation/excitation settings table (`FIELDS`);
//!   user text → validated [`params::Setup`]
//! - [`arm`]: the arm model, the FD solver, analytic natural frequencies
//! - [`preset`]: the arm presets (Sheffield, Sheffield with hub friction)
//! - [`simulate`]: one open-loop FD run → a `DataSet` and the y(x, t) surface

pub mod arm;
pub mod params;
pub mod preset;
pub mod simulate;

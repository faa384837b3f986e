//! Input-output data sets: named columns sampled at a fixed period, as
//! simulated by the FD arm or imported from a measured CSV.
//!
//! The CSV contract (INTERFACES.md): header
//! `t,torque,hub_angle,hub_velocity,hub_acceleration,end_displacement,end_deflection,end_velocity,end_acceleration`,
//! SI units, first row at t = 0.

use serde::{Deserialize, Serialize};

/// The input column and the seven outputs, in the contract's order (after `t`).
pub const SIGNALS: [&str; 8] = [
    "torque",
    "hub_angle",
    "hub_velocity",
    "hub_acceleration",
    "end_displacement",
    "end_deflection",
    "end_velocity",
    "end_acceleration",
];

/// Human labels with units, index-aligned with [`SIGNALS`].
pub const SIGNAL_LABELS: [&str; 8] = [
    "Torque (N·m)",
    "Hub angle (rad)",
    "Hub velocity (rad/s)",
    "Hub acceleration (rad/s²)",
    "End displacement (m)",
    "End deflection (m)",
    "End velocity (m/s)",
    "End acceleration (m/s²)",
];

/// A data set: equally long named columns at `sample_period` seconds.
/// The time column `t` is not stored; it is `k * sample_period`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct DataSet {
    /// Column names, e.g. [`SIGNALS`].
    pub names: Vec<String>,
    /// Column values, index-aligned with `names`, all of length [`DataSet::len`].
    pub columns: Vec<Vec<f64>>,
    /// Sample period in seconds (> 0).
    pub sample_period: f64,
    /// Where the data came from (e.g. "FD simulation, PRBS seed 1" or a file name).
    pub source: String,
}

impl DataSet {
    /// Number of samples (rows).
    pub fn len(&self) -> usize {
        self.columns.first().map_or(0, Vec::len)
    }

    /// True when there are no rows.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// The column called `name`, if present.
    pub fn column(&self, name: &str) -> Option<&[f64]> {
        self.names
            .iter()
            .position(|n| n == name)
            .map(|i| self.columns[i].as_slice())
    }

    /// The time of row `k` in seconds.
    pub fn time(&self, k: usize) -> f64 {
        k as f64 * self.sample_period
    }
}

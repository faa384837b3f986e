//! The data chooser's kept settings, one table for the NN and GA
//! sections alike (kept as `nn.data.*` and `ga.data.*`, linked as
//! `nn-input`, `ga-split`, …): the input and output columns, the
//! estimation fraction and the length of "Generate data set".

use super::kept::{Kept, Kind, Section, kept, number, row};
use crate::engine::core::settings::{Setting, row as setting};
use crate::engine::ident::settings::DATA_FIELDS;

/// The data chooser's input column before any is picked.
pub const DEFAULT_INPUT: &str = "torque";
/// The data chooser's output column before any is picked.
pub const DEFAULT_OUTPUT: &str = "end_acceleration";

/// The length of the page's "Generate data set" run (NN and GA sections),
/// named after `flexarm simulate --duration`; not a `flexarm identify`
/// option (identify reads a file).
pub const DATA_DURATION: Setting = setting(
    "duration",
    "Data duration",
    "s",
    0.5,
    120.0,
    false,
    15.0,
    "length of the composite-PRBS run that generates a data set",
);

/// The data chooser's rows of one section.
#[derive(Debug)]
pub struct DataRows {
    pub input: Kept,
    pub output: Kept,
    pub fraction: Kept,
    pub duration: Kept,
}

impl DataRows {
    /// Its rows in the order a link lists them.
    pub const fn all(&'static self) -> [&'static Kept; 4] {
        [&self.input, &self.output, &self.fraction, &self.duration]
    }
}

/// The data chooser's rows kept in `section`.
pub const fn rows(section: &'static Section) -> DataRows {
    DataRows {
        input: kept(section, "data.input", "input", Kind::Column(&DEFAULT_INPUT)),
        output: kept(
            section,
            "data.output",
            "output",
            Kind::Column(&DEFAULT_OUTPUT),
        ),
        fraction: number(section, "data.fraction", row(DATA_FIELDS, "split")),
        duration: number(section, "data.duration", &DATA_DURATION),
    }
}

//! The Sweep section's kept settings (kept as `sweep.*`, raw text as the
//! Simulation form's, linked as `sweep-*`, `flexarm sweep`'s option
//! names): the parameter, the range, the counts and the page's workers.

use super::kept::{Kept, Kind, Section, kept, number, row, text};
use crate::engine::core::settings::{Setting, row as setting};
use crate::engine::sweep::SWEEP_FIELDS;

pub static SECTION: Section = Section {
    key: "sweep",
    prefix: "sweep-",
};

/// Most job workers the page splits a sweep over, whatever the browser
/// reports (`flexarm sweep` runs a thread per core).
pub const MAX_WORKERS: usize = 8;

/// The page's "Workers" field: empty (no default here, NaN) = one per
/// logical core, at most [`MAX_WORKERS`]. Not a `flexarm sweep` option.
pub const WORKERS_ROW: Setting = setting(
    "workers",
    "Workers",
    "",
    1.0,
    MAX_WORKERS as f64,
    true,
    f64::NAN,
    "job workers of a sweep; empty = one per core",
);

/// The page's first sweep: the parameter's key and the range's text (the
/// range's rows follow the parameter).
pub static PARAM: Kept = text(&SECTION, "param", &"payload");
pub static FROM: Kept = text(&SECTION, "from", &"0");
pub static TO: Kept = text(&SECTION, "to", &"0.1");
pub static STEPS: Kept = number(&SECTION, "steps", row(SWEEP_FIELDS, "steps"));
/// Empty at first: the row's default (the field's label says it).
pub static MODES: Kept = kept(
    &SECTION,
    "modes",
    "modes",
    Kind::Optional(row(SWEEP_FIELDS, "modes")),
);
pub static WORKERS: Kept = number(&SECTION, "workers", &WORKERS_ROW);

/// The section's rows, in the order a link lists them.
pub static ROWS: [&Kept; 6] = [&PARAM, &FROM, &TO, &STEPS, &MODES, &WORKERS];

//! The settings table of the GA ARX fit ([`GA_FIELDS`], [`BOUNDS`]:
//! [`Setting`] rows, key = the `flexarm identify --method ga` option, label
//! = the page's field) and their limits. `GaConfig::validate` and
//! `ArxGaConfig::validate` check these rows, `ga::forms` turns the page's
//! and the CLI's text into a configuration through them: one range and
//! one wording for both. This module depends on no configuration type, so
//! the GA area can read it without an import circle.

use crate::engine::core::settings::{Setting, row};

/// Largest population accepted (keeps the chromosome matrix within memory).
pub const MAX_POPULATION: usize = 100_000;
/// Largest generation budget accepted.
pub const MAX_GENERATIONS: usize = 10_000_000;
/// Largest number of bits per parameter (an f64 mantissa holds 52 exactly).
pub const MAX_PRECISION: u32 = 52;
/// Largest ARX order accepted.
pub const MAX_ORDER: usize = 50;
/// Largest refinement interval / iteration count accepted.
pub const MAX_REFINE: usize = 10_000;

/// The numeric settings of `ArxGaConfig` and its `GaConfig`, in the page's
/// order (the bounds are [`BOUNDS`]).
pub const GA_FIELDS: &[Setting] = &[
    row(
        "population",
        "Number of individuals",
        "",
        2.0,
        MAX_POPULATION as f64,
        true,
        40.0,
        "number of individuals",
    ),
    row(
        "generations",
        "Maximum number of generations",
        "",
        1.0,
        MAX_GENERATIONS as f64,
        true,
        100.0,
        "maximum number of generations",
    ),
    row(
        "generation-gap",
        "Generation gap",
        "",
        0.01,
        1.0,
        false,
        0.9,
        "fraction of the population replaced by offspring each generation",
    ),
    row(
        "precision",
        "Binary precision",
        "bits",
        1.0,
        MAX_PRECISION as f64,
        true,
        20.0,
        "bits per coefficient",
    ),
    row(
        "order",
        "Order of GA model",
        "",
        1.0,
        MAX_ORDER as f64,
        true,
        4.0,
        "order K of the ARX model, ny = nu = K",
    ),
    row(
        "refine-every",
        "Refine every",
        "generations",
        1.0,
        MAX_REFINE as f64,
        true,
        10.0,
        "generations between refinements",
    ),
    row(
        "refine-iterations",
        "Refinement iterations",
        "",
        1.0,
        MAX_REFINE as f64,
        true,
        5.0,
        "Levenberg–Marquardt iterations per refinement",
    ),
    row(
        "selective-pressure",
        "Selective pressure",
        "",
        1.0,
        2.0,
        false,
        2.0,
        "selective pressure of linear ranking",
    ),
    row(
        "crossover-rate",
        "Crossover rate",
        "",
        0.0,
        1.0,
        false,
        0.7,
        "crossover probability per pair",
    ),
    row(
        "mutation-rate",
        "Mutation rate",
        "",
        0.0,
        1.0,
        false,
        0.0,
        "mutation probability per bit (not set: 0.7 / chromosome length)",
    ),
    row(
        "seed",
        "GA seed",
        "",
        0.0,
        4_294_967_295.0,
        true,
        1.0,
        "seed of the GA's random generator",
    ),
];

/// The lowest order the page's "Best of attempted orders" fits (it fits
/// every order from it to "Order of GA model" and keeps the lowest AIC);
/// `flexarm identify --lowest-order`.
pub const LOWEST_ORDER: Setting = row(
    "lowest-order",
    "Lowest attempted order",
    "",
    1.0,
    MAX_ORDER as f64,
    true,
    1.0,
    "lowest order of the scan of Best of attempted orders",
);

/// The search interval of every whitened coordinate (coefficient coding),
/// in units of ‖y‖: `--bounds LO,HI`, the page's "Lower bound" and "Upper
/// bound"; `LO < HI` is checked beside them.
pub const BOUNDS: [Setting; 2] = [
    row(
        "bounds",
        "Lower bound",
        "× ‖y‖",
        -1000.0,
        1000.0,
        false,
        -1.0,
        "lower end of the search interval of every whitened coordinate",
    ),
    row(
        "bounds",
        "Upper bound",
        "× ‖y‖",
        -1000.0,
        1000.0,
        false,
        1.0,
        "upper end of the search interval of every whitened coordinate",
    ),
];

/// The row `key` of [`GA_FIELDS`].
///
/// # Panics
/// If there is none (a typo in the engine, not user input).
pub fn ga_field(key: &str) -> &'static Setting {
    crate::engine::ident::settings::field(GA_FIELDS, key)
}

//! The GA section's kept settings (kept as `ga.*`, linked as `ga-*`,
//! `flexarm identify --method ga`'s option names): the GA's numbers, the
//! coding and fitness, the bounds, the switches, the order scan, and the
//! section's data chooser ([`DATA`]).

use super::data::{self, DataRows};
use super::kept::{Kept, Kind, OFF, ON, Section, choice, fixed, kept, number, row};
use crate::engine::ga::settings::{BOUNDS as BOUND_ROWS, GA_FIELDS, LOWEST_ORDER};
use crate::engine::ident::arx::{Coding, Fitness};

pub static SECTION: Section = Section {
    key: "ga",
    prefix: "ga-",
};

pub static DATA: DataRows = data::rows(&SECTION);

pub static POPULATION: Kept = number(&SECTION, "population", row(GA_FIELDS, "population"));
pub static GENERATIONS: Kept = number(&SECTION, "generations", row(GA_FIELDS, "generations"));
pub static GAP: Kept = number(&SECTION, "gap", row(GA_FIELDS, "generation-gap"));
pub static PRECISION: Kept = number(&SECTION, "precision", row(GA_FIELDS, "precision"));
pub static ORDER: Kept = number(&SECTION, "order", row(GA_FIELDS, "order"));
pub static SEED: Kept = number(&SECTION, "seed", row(GA_FIELDS, "seed"));
pub static CODING: Kept = choice(
    &SECTION,
    "coding",
    "coding",
    &Coding::CHOICES,
    Coding::Poles.key(),
);
pub static FITNESS: Kept = choice(
    &SECTION,
    "objective",
    "fitness",
    &Fitness::CHOICES,
    Fitness::Mpo.key(),
);
/// The whitened coordinates' search interval (coefficient coding only),
/// one value `LO,HI` in a link (`ga-bounds`), kept as `ga.wlo`, `ga.whi`.
pub static BOUNDS: Kept = kept(
    &SECTION,
    "wlo",
    BOUND_ROWS[0].key,
    Kind::Pair(&(&BOUND_ROWS, "whi")),
);
pub static REFINE: Kept = fixed(&SECTION, "refine", "refine", &ON);
pub static LS_START: Kept = fixed(&SECTION, "ls_start", "ls-start", &ON);
pub static GRAY: Kept = fixed(&SECTION, "gray", "gray", &ON);
/// "Best of attempted orders".
pub static SCAN: Kept = fixed(&SECTION, "scan", "scan-orders", &OFF);
pub static LOWEST: Kept = number(&SECTION, "lowest", &LOWEST_ORDER);

/// The section's rows (its data chooser's apart, [`DATA`]), in the order
/// a link lists them.
pub static ROWS: [&Kept; 14] = [
    &POPULATION,
    &GENERATIONS,
    &GAP,
    &PRECISION,
    &ORDER,
    &SEED,
    &CODING,
    &FITNESS,
    &BOUNDS,
    &REFINE,
    &LS_START,
    &GRAY,
    &SCAN,
    &LOWEST,
];

/// The data chooser's rows of the section.
pub static DATA_ROWS: [&Kept; 4] = DATA.all();

//! The genetic algorithm of the Sheffield GA Toolbox (Chipperfield, Fleming,
//! Pohlheim & Fonseca, 1994), re-implemented from its published description,
//! and its use to fit parametric ARX models (seed eq. 13).
//!
//! One generation, exactly as the toolbox's simple GA (`sga`) runs it:
//!
//! ```text
//! FitnV  = ranking(ObjV, SP)                 linear ranking, SP ∈ [1, 2]
//! SelCh  = sus(Chrom, FitnV, round(GGAP·N))  stochastic universal sampling, shuffled
//! SelCh  = xovsp(SelCh, Px)                  single-point crossover of rows (1,2), (3,4), …
//! SelCh  = mut(SelCh, Pm)                    each bit flips with Pm (default 0.7/L)
//! ObjVSel = objective(bs2rv(SelCh))          decode PRECI bits per parameter into [lo, hi]
//! Chrom, ObjV = reins(Chrom, SelCh, ObjV, ObjVSel)   offspring replace the worst parents
//! ```
//!
//! The objective is minimised. With `GGAP < 1` the `N - round(GGAP·N)` best
//! parents survive each generation (elitism is implicit in fitness-based
//! reinsertion); the engine also remembers the best individual ever seen, so
//! `GGAP = 1` cannot lose it.
//!
//! - [`chromosome`]: binary / Gray chromosomes, decoding with bounds (`crtbp`, `bs2rv`)
//! - [`operators`]: ranking, SUS, single-point crossover, bit mutation, reinsertion
//! - [`engine`]: [`Ga`], the seeded generation loop, one [`Ga::step`] per generation
//! - [`arx_fit`]: [`ArxGa`], on the ARX objective, pole coding and LM
//!   refinement of `ident::arx` (which never imports the GA)
//! - [`best_of_orders`](mod@best_of_orders): the order search keeping the
//!   lowest AIC, stepped ([`OrderSearch`]) or run to the end
//! - [`settings`]: the table of the GA's settings ([`settings::GA_FIELDS`]);
//!   [`forms`]: their text as an [`ArxGaConfig`] (page and CLI alike)
//!
//! Everything is deterministic for a seed (Xoshiro256++), allocation-free per
//! generation after construction, and wasm-safe (no clock, no threads).

pub mod arx_fit;
pub mod best_of_orders;
pub mod chromosome;
pub mod engine;
pub mod forms;
pub mod operators;
pub mod settings;

use serde::{Deserialize, Serialize};

use crate::engine::ident::IdentError;

pub use arx_fit::{ArxGa, ArxGaConfig};
pub use best_of_orders::{OrderSearch, SearchStep, best_of_orders};
pub use chromosome::Layout;
pub use engine::{Ga, GenerationStats, Objective};

use settings::ga_field;
pub use settings::{MAX_GENERATIONS, MAX_POPULATION, MAX_PRECISION};

/// Settings of the genetic algorithm. Defaults are the Sheffield toolbox's
/// (`sga` demo and operator defaults).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct GaConfig {
    /// Number of individuals N (default 40; 2 ..= 100 000).
    pub population: usize,
    /// Number of generations to run (default 100; 1 ..= 10 000 000).
    pub generations: usize,
    /// Generation gap GGAP: the fraction of the population replaced by
    /// offspring each generation, `round(GGAP·N)` (at least 2) (default 0.9; (0, 1]).
    pub generation_gap: f64,
    /// Binary precision PRECI: bits per parameter (default 20; 1 ..= 52).
    pub precision: u32,
    /// Gray-code the parameters instead of plain binary (default true). The
    /// toolbox's `sga` demo uses plain binary; Gray is its `bs2rv` option, and
    /// the default here because on the ARX objective it matters: measured on
    /// a 2nd-order ARX fit (100 individuals, 400 generations, 5 seeds) binary
    /// ended 1.0–226× the least-squares SSE, Gray 1.000–1.002×. Plain
    /// binary suffers Hamming cliffs (…0111 → …1000) in the narrow, correlated
    /// valleys of ARX coefficient space.
    pub gray: bool,
    /// Selective pressure SP of linear ranking (default 2; [1, 2]).
    pub selective_pressure: f64,
    /// Probability that a pair of parents is crossed (default 0.7; [0, 1]).
    pub crossover_rate: f64,
    /// Probability that a bit flips; `None` = 0.7 / chromosome length, the
    /// toolbox's default (otherwise [0, 1]).
    pub mutation_rate: Option<f64>,
    /// Seed of the Xoshiro256++ generator (default 1).
    pub seed: u64,
}

impl Default for GaConfig {
    fn default() -> Self {
        Self {
            population: 40,
            generations: 100,
            generation_gap: 0.9,
            precision: 20,
            gray: true,
            selective_pressure: 2.0,
            crossover_rate: 0.7,
            mutation_rate: None,
            seed: 1,
        }
    }
}

impl GaConfig {
    /// Checks every field against its allowed range.
    pub fn validate(&self) -> Result<(), IdentError> {
        let mut rows = vec![
            ("population", self.population as f64),
            ("generations", self.generations as f64),
            ("generation-gap", self.generation_gap),
            ("precision", f64::from(self.precision)),
            ("selective-pressure", self.selective_pressure),
            ("crossover-rate", self.crossover_rate),
        ];
        if let Some(pm) = self.mutation_rate {
            rows.push(("mutation-rate", pm));
        }
        for (key, v) in rows {
            ga_field(key).check(v).map_err(IdentError::Setting)?;
        }
        Ok(())
    }
}

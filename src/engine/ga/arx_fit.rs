//! Parametric ARX identification by the GA (seed: "randomly selected
//! parameters are optimised for different arbitrarily chosen order", fitness
//! eq. 13, "the best set of parameters among all the attempted orders").
//!
//! Model of order k (ny = nu = k, delay d, default 1), in the NARX form of
//! [`ArxModel`]:
//!
//! ```text
//! ŷ(t) = Σ_{j=1..k} a_j y(t-j) + Σ_{j=0..k-1} b_j u(t-d-j)
//! ```
//!
//! What the chromosome codes and what it scores are the objective's
//! (`ident::arx::objective`): by default the poles of A (stable by
//! construction) with B by least squares, and the free-run SSE.
//!
//! Memetic refinement (on by default): every `refine_every` generations the
//! best individual gets `refine_iterations` Levenberg–Marquardt iterations
//! (`core::lm`) on the same SSE and goes back into the population;
//! [`ArxGa::refined_at`] lists the generations where it ran, and the drops
//! it causes show in the history.
//!
//! Order selection (`super::best_of_orders`, the page's "best of attempted
//! orders") keeps the order of lowest [`ArxGa::aic`].

use std::ops::Range;

use serde::{Deserialize, Serialize};

use super::GaConfig;
use super::engine::{Ga, GenerationStats, Objective};
use super::settings::{BOUNDS, ga_field};
use crate::engine::core::lm::{Lm, Residuals};
use crate::engine::core::settings::OutOfRange;
use crate::engine::ident::IdentError;
use crate::engine::ident::arx::ArxModel;
use crate::engine::ident::arx::objective::{ArxObjective, Coding, Fitness};
use crate::engine::ident::arx::orders::Criterion;
use crate::engine::model::Lags;

pub use super::settings::{MAX_ORDER, MAX_REFINE};
/// Largest input delay accepted, in samples.
pub const MAX_DELAY: usize = 1000;

/// Settings of a GA ARX fit. The defaults are the page's and the CLI's.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ArxGaConfig {
    /// The GA's own settings.
    pub ga: GaConfig,
    /// "Order of GA model" k: ny = nu = k, 2k coefficients (default 4; 1 ..= 50).
    pub order: usize,
    /// Input delay d in samples (default 1; 0 ..= 1000).
    pub delay: usize,
    /// What the chromosome codes (default poles).
    pub coding: Coding,
    /// Error minimised (default free run, `mpo`).
    pub fitness: Fitness,
    /// Coefficient coding only: the search interval of every whitened
    /// coordinate, in units of ‖y‖ of the normalised estimation output
    /// (default (-1, 1), which contains the least-squares fit).
    pub bounds: (f64, f64),
    /// Pole coding: one individual of the initial population holds the poles
    /// of the least-squares ARX fit of the same order (reflected into the
    /// unit circle if unstable); the rest are random (default on).
    pub ls_start: bool,
    /// Memetic refinement of the elite by Levenberg–Marquardt (default on).
    pub refine: bool,
    /// Generations between refinements (default 10; 1 ..= 10 000).
    pub refine_every: usize,
    /// LM iterations per refinement (default 5; 1 ..= 10 000).
    pub refine_iterations: usize,
}

impl Default for ArxGaConfig {
    fn default() -> Self {
        Self {
            ga: GaConfig::default(),
            order: 4,
            delay: 1,
            coding: Coding::Poles,
            fitness: Fitness::Mpo,
            bounds: (-1.0, 1.0),
            ls_start: true,
            refine: true,
            refine_every: 10,
            refine_iterations: 5,
        }
    }
}

impl ArxGaConfig {
    /// The lag structure of this order and delay.
    pub fn lags(&self) -> Lags {
        Lags::new(self.order, self.order, self.delay)
    }

    /// Checks order, delay and the GA settings (the bounds are checked when
    /// the chromosome layout is built).
    pub fn validate(&self) -> Result<(), IdentError> {
        for (key, v) in [
            ("order", self.order as f64),
            ("refine-every", self.refine_every as f64),
            ("refine-iterations", self.refine_iterations as f64),
        ] {
            ga_field(key).check(v).map_err(IdentError::Setting)?;
        }
        let delay = OutOfRange::new("delay", "samples", self.delay as f64, 0.0, MAX_DELAY as f64);
        delay.whole().check()?;
        let (lo, hi) = self.bounds;
        for (row, v) in BOUNDS.iter().zip([lo, hi]) {
            row.check(v).map_err(IdentError::Setting)?;
        }
        if lo >= hi {
            return Err(IdentError::InvalidBounds { index: 0, lo, hi });
        }
        self.ga.validate()
    }
}

/// A steppable GA fit of an ARX model of one order.
pub struct ArxGa {
    ga: Ga<ArxObjective>,
    cfg: ArxGaConfig,
    bounds: Vec<(f64, f64)>,
    lm: Lm,
    history: Vec<f64>,
    refined_at: Vec<usize>,
}

impl ArxGa {
    /// Validates everything and evaluates the initial population.
    pub fn new(
        u: &[f64],
        y: &[f64],
        estimation: Range<usize>,
        cfg: &ArxGaConfig,
    ) -> Result<ArxGa, IdentError> {
        cfg.validate()?;
        let objective = ArxObjective::new(u, y, estimation, cfg.lags(), cfg.fitness, cfg.coding)?;
        let bounds = objective.bounds(cfg.bounds);
        let lm = Lm::new(bounds.len(), objective.residual_count());
        let initial: Vec<Vec<f64>> = if cfg.ls_start {
            objective.ls_start().into_iter().collect()
        } else {
            Vec::new()
        };
        let ga = Ga::with_initial(cfg.ga.clone(), bounds.clone(), objective, &initial)?;
        Ok(ArxGa {
            ga,
            cfg: cfg.clone(),
            bounds,
            lm,
            history: Vec::with_capacity(cfg.ga.generations),
            refined_at: Vec::new(),
        })
    }

    fn to_data_units(&self, v: f64) -> f64 {
        let (_, sy) = self.ga.objective().scales();
        (v * sy * sy).min(f64::MAX)
    }

    /// One generation (and, every `refine_every`, the refinement of the
    /// elite). SSEs are in the data's units and `best_params` are the
    /// data-unit coefficients `[a_1 … a_k, b_0 … b_{k-1}]`. After
    /// [`ArxGa::done`] the last report is repeated and nothing changes.
    pub fn step(&mut self) -> GenerationStats {
        let was_done = self.ga.done();
        let s = self.ga.step();
        if !was_done && self.cfg.refine && s.generation.is_multiple_of(self.cfg.refine_every) {
            let (lm, bounds, iters) = (&mut self.lm, &self.bounds, self.cfg.refine_iterations);
            self.ga.improve_elite(1, |obj, x| {
                lm.refine(obj, x, bounds, iters);
            });
            self.refined_at.push(s.generation);
        }
        let best_sse = self.to_data_units(self.ga.best().1);
        if !was_done {
            self.history.push(best_sse);
        }
        let m = self.model();
        GenerationStats {
            generation: s.generation,
            best_sse,
            mean_sse: self.to_data_units(s.mean_sse),
            best_params: m.a.iter().chain(&m.b).copied().collect(),
        }
    }

    /// Runs the remaining generations.
    pub fn run(&mut self) {
        while !self.done() {
            self.step();
        }
    }

    /// True once the generation budget is spent.
    pub fn done(&self) -> bool {
        self.ga.done()
    }

    /// Generations completed.
    pub fn generation(&self) -> usize {
        self.ga.generation()
    }

    /// The best model so far, in data units.
    pub fn model(&self) -> ArxModel {
        self.ga.objective().model(self.ga.best().0)
    }

    /// The best genes so far (pole genes, or whitened coordinates).
    pub fn best_genes(&self) -> &[f64] {
        self.ga.best().0
    }

    /// The best SSE so far, in data units (the fitness chosen).
    pub fn best_sse(&self) -> f64 {
        self.to_data_units(self.ga.best().1)
    }

    /// Best SSE (data units) after each generation run so far.
    pub fn history(&self) -> Vec<f64> {
        self.history.clone()
    }

    /// The generations after which the elite was refined.
    pub fn refined_at(&self) -> &[usize] {
        &self.refined_at
    }

    /// The settings.
    pub fn config(&self) -> &ArxGaConfig {
        &self.cfg
    }

    /// The objective, e.g. to score another model by the same yardstick.
    pub fn objective(&self) -> &ArxObjective {
        self.ga.objective()
    }

    /// Akaike's criterion of the best model: `m·ln(SSE/m) + 2·(ny + nu)`
    /// on the normalised estimation data (m scored samples).
    pub fn aic(&self) -> f64 {
        let lags = self.cfg.lags();
        Criterion::Aic.score(
            self.ga.objective().residual_count(),
            self.ga.best().1,
            lags.ny + lags.nu,
        )
    }
}

/// The GA scores a chromosome by the ARX objective's SSE.
impl Objective for ArxObjective {
    fn evaluate(&mut self, params: &[f64]) -> f64 {
        ArxObjective::evaluate(self, params)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fitness_parses_and_prints() {
        assert_eq!("osa".parse::<Fitness>(), Ok(Fitness::Osa));
        assert_eq!(" MPO ".parse::<Fitness>(), Ok(Fitness::Mpo));
        assert!("ls".parse::<Fitness>().is_err());
        assert_eq!(Fitness::Mpo.to_string(), "mpo");
        assert_eq!(serde_json::to_string(&Fitness::Osa).unwrap(), "\"osa\"");
        assert_eq!("Poles".parse::<Coding>(), Ok(Coding::Poles));
        assert_eq!("coefficients".parse::<Coding>(), Ok(Coding::Coefficients));
        assert!("zeros".parse::<Coding>().is_err());
        assert_eq!(Coding::Poles.default_fitness(), Fitness::Mpo);
        assert_eq!(Coding::Coefficients.default_fitness(), Fitness::Osa);
    }

    #[test]
    fn objective_scores_a_known_model_by_hand() {
        // y(t) = 0.5 y(t-1) + 2 u(t-1), exact: SSE 0 for the true model.
        let u = [1.0, 0.0, 1.0, 1.0, 0.0, 0.0];
        let mut y = [0.0; 6];
        for t in 1..6 {
            y[t] = 0.5 * y[t - 1] + 2.0 * u[t - 1];
        }
        let lags = Lags::new(1, 1, 1);
        for fitness in [Fitness::Osa, Fitness::Mpo] {
            let mut obj =
                ArxObjective::new(&u, &y, 0..6, lags, fitness, Coding::Coefficients).unwrap();
            let truth = ArxModel {
                lags,
                a: vec![0.5],
                b: vec![2.0],
            };
            assert!(obj.sse_of(&truth).unwrap() < 1e-24);
            // a = 0, b = 2: osa errors are 0.5·y(t-1) for t = 1..5.
            let wrong = ArxModel {
                lags,
                a: vec![0.0],
                b: vec![2.0],
            };
            let sse = obj.sse_of(&wrong).unwrap();
            if fitness == Fitness::Osa {
                let want: f64 = (1..6).map(|t| (0.5 * y[t - 1]).powi(2)).sum();
                assert!((sse - want).abs() < 1e-12 * want, "{sse} vs {want}");
            }
        }
    }

    #[test]
    fn unstable_free_runs_get_a_finite_ordered_penalty() {
        let u: Vec<f64> = (0..200).map(|k| ((k * 7919) % 13) as f64 - 6.0).collect();
        let y: Vec<f64> = (0..200)
            .map(|k| ((k * 104_729) % 11) as f64 - 5.0)
            .collect();
        let lags = Lags::new(1, 1, 1);
        let mut obj =
            ArxObjective::new(&u, &y, 0..200, lags, Fitness::Mpo, Coding::Coefficients).unwrap();
        let (su, sy) = obj.scales();
        let mut score = |a: f64| {
            let m = ArxModel {
                lags,
                a: vec![a],
                b: vec![sy / su],
            };
            obj.sse_of(&m).unwrap()
        };
        let fast = score(3.0);
        let slow = score(1.05);
        let stable = score(0.5);
        assert!(fast.is_finite() && slow.is_finite());
        assert!(fast > slow && slow > stable, "{fast} {slow} {stable}");
    }

    #[test]
    fn bad_inputs_are_refused() {
        let cfg = ArxGaConfig::default();
        let u = vec![0.0; 100];
        assert!(matches!(
            ArxGa::new(&u, &u[..50], 0..50, &cfg),
            Err(IdentError::LengthMismatch { .. })
        ));
        assert!(matches!(
            ArxGa::new(&u, &u, 0..101, &cfg),
            Err(IdentError::BadRange { .. })
        ));
        assert!(matches!(
            ArxGa::new(&u, &u, 0..10, &cfg),
            Err(IdentError::TooFewSamples { .. })
        ));
        let mut y = u.clone();
        y[7] = f64::NAN;
        assert!(matches!(
            ArxGa::new(&u, &y, 0..100, &cfg),
            Err(IdentError::NonFinite {
                signal: "output",
                index: 7
            })
        ));
        let c = ArxGaConfig {
            order: 0,
            ..ArxGaConfig::default()
        };
        assert!(matches!(
            ArxGa::new(&u, &u, 0..100, &c),
            Err(IdentError::Setting(
                crate::engine::core::settings::SettingError { key: "order", .. }
            ))
        ));
        let c = ArxGaConfig {
            bounds: (1.0, -1.0),
            ..ArxGaConfig::default()
        };
        assert!(matches!(
            ArxGa::new(&u, &u, 0..100, &c),
            Err(IdentError::InvalidBounds { .. })
        ));
    }
}

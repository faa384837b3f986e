//! The generation loop: a seeded GA over a [`Layout`], minimising an
//! [`Objective`], one generation per [`Ga::step`] so a worker can report
//! between generations.
//!
//! `Ga::new` creates and evaluates the random initial population (`crtbp`);
//! every `step` then runs ranking → SUS → crossover → mutation → evaluation →
//! reinsertion (see the module `ga`). All buffers are allocated in `new`;
//! a step allocates only the small [`GenerationStats`] it returns.
//!
//! Non-finite objective values are stored as `f64::MAX` (ranked worst), so
//! the population's statistics stay finite.

use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use serde::{Deserialize, Serialize};

use super::GaConfig;
use super::chromosome::Layout;
use super::operators::{crossover_single_point, mutate, ranking, reinsert, sus, worst_first};
use crate::engine::core::settings::OutOfRange;
use crate::engine::ident::IdentError;

/// The function the GA minimises. `&mut self` lets it keep scratch buffers,
/// so an evaluation need not allocate.
pub trait Objective {
    /// The objective value (e.g. a sum-squared error) of `params`.
    fn evaluate(&mut self, params: &[f64]) -> f64;
}

impl<F: FnMut(&[f64]) -> f64> Objective for F {
    fn evaluate(&mut self, params: &[f64]) -> f64 {
        self(params)
    }
}

/// What one generation achieved.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct GenerationStats {
    /// Generations completed (1 after the first step).
    pub generation: usize,
    /// Best objective value found so far.
    pub best_sse: f64,
    /// Mean objective value of the current population (finite).
    pub mean_sse: f64,
    /// The parameters of `best_sse`.
    pub best_params: Vec<f64>,
}

/// A running genetic algorithm.
pub struct Ga<F: Objective> {
    cfg: GaConfig,
    layout: Layout,
    objective: F,
    rng: Xoshiro256PlusPlus,
    len: usize,
    nsel: usize,
    mutation_rate: f64,
    chrom: Vec<u8>,
    objv: Vec<f64>,
    offspring: Vec<u8>,
    objv_off: Vec<f64>,
    fitness: Vec<f64>,
    order: Vec<usize>,
    selected: Vec<usize>,
    params: Vec<f64>,
    saved: Vec<u8>,
    best_params: Vec<f64>,
    best_value: f64,
    generation: usize,
    last: Option<GenerationStats>,
}

impl<F: Objective> Ga<F> {
    /// Validates the settings, draws and evaluates the initial population.
    pub fn new(cfg: GaConfig, bounds: Vec<(f64, f64)>, objective: F) -> Result<Self, IdentError> {
        Self::with_initial(cfg, bounds, objective, &[])
    }

    /// [`Ga::new`] with the first rows of the random population replaced by
    /// `initial` (parameter vectors, encoded onto the grid; at most N used).
    pub fn with_initial(
        cfg: GaConfig,
        bounds: Vec<(f64, f64)>,
        objective: F,
        initial: &[Vec<f64>],
    ) -> Result<Self, IdentError> {
        cfg.validate()?;
        let layout = Layout::new(bounds.clone(), cfg.precision, cfg.gray)?;
        let n = cfg.population;
        let len = layout.len();
        if n.saturating_mul(len) > 1 << 30 {
            let max = ((1usize << 30) / len).max(2) as f64;
            let unit = "individuals, for this chromosome length";
            return Err(OutOfRange::new("population", unit, n as f64, 2.0, max)
                .whole()
                .into());
        }
        // round(GGAP·N), at least 2 (a crossover pair), as the toolbox's `select`.
        let nsel = ((cfg.generation_gap * n as f64).round() as usize).clamp(2, n);
        let mutation_rate = cfg.mutation_rate.unwrap_or(0.7 / len as f64);
        let mut rng = Xoshiro256PlusPlus::seed_from_u64(cfg.seed);
        let mut chrom = vec![0u8; n * len];
        Layout::random_bits(&mut chrom, &mut rng);
        for (row, x) in chrom.chunks_exact_mut(len).zip(initial) {
            if x.len() == layout.parameters() {
                layout.encode(x, row);
            }
        }
        let p = layout.parameters();
        let mut ga = Self {
            layout,
            objective,
            rng,
            len,
            nsel,
            mutation_rate,
            chrom,
            objv: vec![0.0; n],
            offspring: vec![0u8; nsel * len],
            objv_off: vec![0.0; nsel],
            fitness: vec![0.0; n],
            order: vec![0; n],
            selected: vec![0; nsel],
            params: vec![0.0; p],
            saved: vec![0u8; len],
            best_params: vec![0.0; p],
            best_value: f64::INFINITY,
            generation: 0,
            last: None,
            cfg,
        };
        for i in 0..n {
            let v = ga.evaluate_row(i, false);
            ga.objv[i] = v;
            ga.consider_best(v);
        }
        // The starting points as given, off the grid: the best ever
        // evaluated is then never worse than a start (the grid's rounding
        // alone cost a 12th-order least-squares start 20× its free-run SSE).
        for x in initial.iter().filter(|x| x.len() == p) {
            for ((v, &xi), &(lo, hi)) in ga.params.iter_mut().zip(x).zip(&bounds) {
                *v = xi.clamp(lo, hi);
            }
            let v = ga.objective.evaluate(&ga.params);
            if v.is_finite() {
                ga.consider_best(v);
            }
        }
        Ok(ga)
    }

    // Decodes row i of the population (or of the offspring) into `params`
    // and evaluates it.
    fn evaluate_row(&mut self, i: usize, offspring: bool) -> f64 {
        let m = if offspring {
            &self.offspring
        } else {
            &self.chrom
        };
        self.layout
            .decode(&m[i * self.len..(i + 1) * self.len], &mut self.params);
        let v = self.objective.evaluate(&self.params);
        if v.is_finite() { v } else { f64::MAX }
    }

    // `params` holds the individual whose value is `v`.
    fn consider_best(&mut self, v: f64) {
        if v < self.best_value {
            self.best_value = v;
            self.best_params.copy_from_slice(&self.params);
        }
    }

    /// Runs one generation and reports it. Once [`Ga::done`] is true, the
    /// population no longer changes and the last report is returned again.
    pub fn step(&mut self) -> GenerationStats {
        if self.done()
            && let Some(last) = &self.last
        {
            return last.clone();
        }
        let len = self.len;
        ranking(
            &self.objv,
            self.cfg.selective_pressure,
            &mut self.fitness,
            &mut self.order,
        );
        sus(&self.fitness, &mut self.selected, &mut self.rng);
        for (k, &s) in self.selected.iter().enumerate() {
            self.offspring[k * len..(k + 1) * len]
                .copy_from_slice(&self.chrom[s * len..(s + 1) * len]);
        }
        crossover_single_point(
            &mut self.offspring,
            len,
            self.cfg.crossover_rate,
            &mut self.rng,
        );
        mutate(&mut self.offspring, self.mutation_rate, &mut self.rng);
        for k in 0..self.nsel {
            let v = self.evaluate_row(k, true);
            self.objv_off[k] = v;
            self.consider_best(v);
        }
        reinsert(
            &mut self.chrom,
            &mut self.objv,
            &self.offspring,
            &self.objv_off,
            len,
            &mut self.order,
        );
        self.generation += 1;
        let stats = GenerationStats {
            generation: self.generation,
            best_sse: self.best_value,
            mean_sse: finite_mean(&self.objv),
            best_params: self.best_params.clone(),
        };
        self.last = Some(stats.clone());
        stats
    }

    /// Lets `improve` move the genes of the `count` best individuals of the
    /// population (a local optimiser: the memetic step). The best one
    /// starts from the best parameters ever evaluated, off the grid, when
    /// they are better than its row. Each result is evaluated as it is
    /// (kept as the best ever if it is), then encoded back onto the
    /// chromosome grid, re-evaluated, and kept in the population only if it
    /// is no worse than before. Returns true if the best value improved.
    pub fn improve_elite(
        &mut self,
        count: usize,
        mut improve: impl FnMut(&mut F, &mut [f64]),
    ) -> bool {
        let n = self.objv.len();
        let before = self.best_value;
        worst_first(&self.objv, &mut self.order);
        let len = self.len;
        for e in 0..count.min(n) {
            let i = self.order[n - 1 - e];
            let row = i * len..(i + 1) * len;
            if e == 0 && self.best_value < self.objv[i] {
                self.params.copy_from_slice(&self.best_params);
            } else {
                self.layout
                    .decode(&self.chrom[row.clone()], &mut self.params);
            }
            improve(&mut self.objective, &mut self.params);
            let exact = self.objective.evaluate(&self.params);
            if exact.is_finite() {
                self.consider_best(exact);
            }
            self.saved.copy_from_slice(&self.chrom[row.clone()]);
            self.layout
                .encode(&self.params, &mut self.chrom[row.clone()]);
            let v = self.evaluate_row(i, false);
            if v <= self.objv[i] {
                self.objv[i] = v;
                self.consider_best(v);
            } else {
                self.chrom[row].copy_from_slice(&self.saved);
            }
        }
        self.best_value < before
    }

    /// The objective, mutably (e.g. to evaluate other parameters).
    pub fn objective_mut(&mut self) -> &mut F {
        &mut self.objective
    }

    /// Runs the remaining generations; returns the best objective value.
    pub fn run(&mut self) -> f64 {
        while !self.done() {
            self.step();
        }
        self.best_value
    }

    /// The best parameters ever evaluated and their objective value.
    pub fn best(&self) -> (&[f64], f64) {
        (&self.best_params, self.best_value)
    }

    /// True once `generations` generations have run.
    pub fn done(&self) -> bool {
        self.generation >= self.cfg.generations
    }

    /// Generations completed.
    pub fn generation(&self) -> usize {
        self.generation
    }

    /// The settings.
    pub fn config(&self) -> &GaConfig {
        &self.cfg
    }

    /// The chromosome layout (bounds, bits, code).
    pub fn layout(&self) -> &Layout {
        &self.layout
    }

    /// Objective values of the current population.
    pub fn objectives(&self) -> &[f64] {
        &self.objv
    }

    /// Offspring per generation, `round(GGAP·N)` clamped to `2..=N`.
    pub fn offspring_per_generation(&self) -> usize {
        self.nsel
    }

    /// The bit mutation probability in use.
    pub fn mutation_rate(&self) -> f64 {
        self.mutation_rate
    }

    /// The objective (e.g. to read its data back).
    pub fn objective(&self) -> &F {
        &self.objective
    }
}

// Mean as a running average: stays finite even when values are f64::MAX.
fn finite_mean(v: &[f64]) -> f64 {
    let mut m = 0.0;
    for (k, &x) in v.iter().enumerate() {
        m += (x - m) / (k + 1) as f64;
    }
    m.clamp(-f64::MAX, f64::MAX)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mean_of_huge_values_stays_finite() {
        assert_eq!(finite_mean(&[f64::MAX; 40]), f64::MAX);
        assert_eq!(finite_mean(&[1.0, 2.0, 3.0]), 2.0);
    }

    #[test]
    fn elitism_keeps_the_best_in_the_population() {
        let cfg = GaConfig {
            generations: 30,
            ..GaConfig::default()
        };
        let mut ga = Ga::new(cfg, vec![(-5.0, 5.0); 3], |x: &[f64]| {
            x.iter().map(|v| v * v).sum::<f64>()
        })
        .unwrap();
        let mut prev = f64::INFINITY;
        while !ga.done() {
            let s = ga.step();
            assert!(s.best_sse <= prev);
            // GGAP = 0.9 of 40 → 36 offspring, 4 parents survive: the best
            // ever seen is always still in the population.
            let pop_best = ga
                .objectives()
                .iter()
                .cloned()
                .fold(f64::INFINITY, f64::min);
            assert_eq!(pop_best, s.best_sse);
            assert!(s.mean_sse.is_finite() && s.mean_sse >= s.best_sse);
            prev = s.best_sse;
        }
        assert_eq!(ga.offspring_per_generation(), 36);
        assert_eq!(ga.generation(), 30);
        // Further steps change nothing.
        let again = ga.step();
        assert_eq!(again.generation, 30);
    }

    #[test]
    fn non_finite_objectives_rank_worst() {
        let cfg = GaConfig {
            generations: 20,
            ..GaConfig::default()
        };
        let mut ga = Ga::new(cfg, vec![(-1.0, 1.0)], |x: &[f64]| {
            if x[0] < 0.0 { f64::NAN } else { x[0] }
        })
        .unwrap();
        let s = (0..20).map(|_| ga.step()).last().unwrap();
        assert!(s.best_sse.is_finite() && s.best_sse < 0.01);
        assert!(s.mean_sse.is_finite());
    }
}

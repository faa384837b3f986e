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
//! The chromosome holds the 2k coefficients `[a_1 … a_k, b'_0 … b'_{k-1}]`.
//!
//! Fitness (minimised), over the samples `t ∈ [s + lags.start(), e)` of the
//! estimation range `s..e`, using only data inside the range:
//! - `osa`: `Σ (y(t) - ŷ(t))²` with measured past outputs (seed eq. 13, the
//!   one-step-ahead error; its minimiser is the least-squares fit);
//! - `mpo`: the same sum with the model's own past outputs (free run, output
//!   error), started from the measured first `lags.start()` outputs. A free
//!   run that leaves `±10³·(max y - min y)` or turns non-finite is stopped
//!   and scored with a finite penalty larger than any bounded run's SSE,
//!   larger still the earlier it blew up (so ranking still orders them).
//!
//! Normalisation: the GA works on `u' = u/σ_u`, `y' = y/σ_y` (σ = RMS over
//! the estimation range, 1 if zero). Scaling without removing means keeps
//! the ARX structure exact: `a_j` are unchanged and `b_j = b'_j·σ_y/σ_u`.
//! The coefficient `bounds` therefore apply to `a_j` and to the normalised
//! `b'_j`. For a stable denominator every `|a_j| ≤ C(k, j)`, so
//! `±C(k, ⌊k/2⌋)` ([`ArxGaConfig::stability_bound`]) contains every stable
//! model's `a`; the default `(-6, 6)` is that bound for the default order 4.
//! `b'_j` of well-scaled data is O(1). Reported SSEs (history, stats) are in
//! the data's units (`σ_y²` times the normalised SSE).

use std::fmt;
use std::ops::{Range, RangeInclusive};
use std::str::FromStr;

use serde::{Deserialize, Serialize};

use super::engine::{Ga, GenerationStats, Objective};
use super::{GaConfig, GaError};
use crate::engine::ident::arx::ArxModel;
use crate::engine::model::Lags;

/// Largest ARX order accepted.
pub const MAX_ORDER: usize = 50;
/// Largest input delay accepted, in samples.
pub const MAX_DELAY: usize = 1000;
/// A free run beyond this many times the output's range counts as unstable.
pub const BLOW_UP_FACTOR: f64 = 1e3;

/// Which error the GA minimises.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Fitness {
    /// One-step-ahead prediction SSE (seed eq. 13).
    #[default]
    Osa,
    /// Model-predicted (free-run, output-error) SSE.
    Mpo,
}

impl FromStr for Fitness {
    type Err = GaError;
    fn from_str(s: &str) -> Result<Self, GaError> {
        match s.trim().to_ascii_lowercase().as_str() {
            "osa" => Ok(Self::Osa),
            "mpo" => Ok(Self::Mpo),
            _ => Err(GaError::UnknownFitness {
                given: s.to_string(),
            }),
        }
    }
}

impl fmt::Display for Fitness {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            Self::Osa => "osa",
            Self::Mpo => "mpo",
        })
    }
}

/// Settings of a GA ARX fit.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(default)]
pub struct ArxGaConfig {
    /// The GA's own settings.
    pub ga: GaConfig,
    /// "Order of GA model" k: ny = nu = k, 2k coefficients (default 4; 1 ..= 50).
    pub order: usize,
    /// Input delay d in samples (default 1; 0 ..= 1000).
    pub delay: usize,
    /// Error minimised (default one-step-ahead).
    pub fitness: Fitness,
    /// Search interval of every coefficient in the normalised space (see the
    /// module docs) (default (-6, 6) = ±C(4, 2)).
    pub bounds: (f64, f64),
}

impl Default for ArxGaConfig {
    fn default() -> Self {
        Self {
            ga: GaConfig::default(),
            order: 4,
            delay: 1,
            fitness: Fitness::Osa,
            bounds: (-6.0, 6.0),
        }
    }
}

impl ArxGaConfig {
    /// `max_j C(k, j) = C(k, ⌊k/2⌋)` (at least 2): bounds `±` this contain the
    /// `a` coefficients of every stable model of order `k`.
    pub fn stability_bound(order: usize) -> f64 {
        let k = order as u128;
        let mut c: f64 = 1.0;
        for j in 0..k / 2 {
            c = c * (k - j) as f64 / (j + 1) as f64;
        }
        c.round().max(2.0)
    }

    /// The lag structure of this order and delay.
    pub fn lags(&self) -> Lags {
        Lags {
            ny: self.order,
            nu: self.order,
            delay: self.delay,
        }
    }

    /// Checks order, delay and the GA settings (the bounds are checked when
    /// the chromosome layout is built).
    pub fn validate(&self) -> Result<(), GaError> {
        if !(1..=MAX_ORDER).contains(&self.order) {
            return Err(GaError::OutOfRange {
                field: "order",
                value: self.order as f64,
                min: 1.0,
                max: MAX_ORDER as f64,
                unit: "coefficients per polynomial",
            });
        }
        if self.delay > MAX_DELAY {
            return Err(GaError::OutOfRange {
                field: "delay",
                value: self.delay as f64,
                min: 0.0,
                max: MAX_DELAY as f64,
                unit: "samples",
            });
        }
        self.ga.validate()
    }
}

/// SSE of an ARX model (`a`, `b` on `lags`) over `t ∈ [lags.start(), y.len())`,
/// one-step-ahead or free-run. `yhat` is scratch of `y.len()`; `limit` the
/// free-run blow-up bound and `penalty` the score of a run that hits it at
/// the very end (earlier blow-ups score up to twice that).
#[allow(clippy::too_many_arguments)]
fn arx_sse(
    u: &[f64],
    y: &[f64],
    lags: Lags,
    a: &[f64],
    b: &[f64],
    fitness: Fitness,
    yhat: &mut [f64],
    limit: f64,
    penalty: f64,
) -> f64 {
    let s = lags.start();
    let n = y.len();
    let d = lags.delay;
    let mut sse = 0.0;
    match fitness {
        Fitness::Osa => {
            for t in s..n {
                let mut p = 0.0;
                for (j, aj) in a.iter().enumerate() {
                    p += aj * y[t - 1 - j];
                }
                for (j, bj) in b.iter().enumerate() {
                    p += bj * u[t - d - j];
                }
                let e = y[t] - p;
                sse += e * e;
            }
        }
        Fitness::Mpo => {
            yhat[..s].copy_from_slice(&y[..s]);
            for t in s..n {
                let mut p = 0.0;
                for (j, aj) in a.iter().enumerate() {
                    p += aj * yhat[t - 1 - j];
                }
                for (j, bj) in b.iter().enumerate() {
                    p += bj * u[t - d - j];
                }
                if p.is_nan() || p.abs() > limit {
                    // Unstable (or NaN): worse than any bounded run, and the
                    // earlier it left the bound the worse.
                    return penalty * (1.0 + (n - t) as f64 / (n - s) as f64);
                }
                yhat[t] = p;
                let e = y[t] - p;
                sse += e * e;
            }
        }
    }
    sse
}

/// The GA objective: SSE of an ARX candidate on the normalised estimation data.
#[derive(Clone, Debug)]
pub struct ArxObjective {
    u: Vec<f64>,
    y: Vec<f64>,
    lags: Lags,
    fitness: Fitness,
    yhat: Vec<f64>,
    limit: f64,
    penalty: f64,
    scale_u: f64,
    scale_y: f64,
}

impl ArxObjective {
    /// Copies and normalises `u[estimation]`, `y[estimation]`.
    pub fn new(
        u: &[f64],
        y: &[f64],
        estimation: Range<usize>,
        lags: Lags,
        fitness: Fitness,
    ) -> Result<Self, GaError> {
        if u.len() != y.len() {
            return Err(GaError::LengthMismatch {
                input: u.len(),
                output: y.len(),
            });
        }
        let (s, e) = (estimation.start, estimation.end);
        if s >= e || e > y.len() {
            return Err(GaError::BadRange {
                start: s,
                end: e,
                len: y.len(),
            });
        }
        let needed = lags.start() + lags.ny + lags.nu + 1;
        if e - s < needed {
            return Err(GaError::TooFewSamples {
                needed,
                available: e - s,
            });
        }
        for (signal, v) in [("input", u), ("output", y)] {
            if let Some(k) = v[s..e].iter().position(|x| !x.is_finite()) {
                return Err(GaError::NonFinite {
                    signal,
                    index: s + k,
                });
            }
        }
        let rms = |v: &[f64]| {
            let r = (v.iter().map(|x| x * x).sum::<f64>() / v.len() as f64).sqrt();
            if r > 0.0 && r.is_finite() { r } else { 1.0 }
        };
        let scale_u = rms(&u[s..e]);
        let scale_y = rms(&y[s..e]);
        let un: Vec<f64> = u[s..e].iter().map(|x| x / scale_u).collect();
        let yn: Vec<f64> = y[s..e].iter().map(|x| x / scale_y).collect();
        let (lo, hi) = yn
            .iter()
            .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(v), hi.max(v))
            });
        let span = if hi > lo { hi - lo } else { 1.0 };
        let limit = BLOW_UP_FACTOR * span;
        let ymax = lo.abs().max(hi.abs());
        let count = (yn.len() - lags.start()) as f64;
        // Any run with |ŷ| ≤ limit has SSE ≤ count·(limit + max|y|)².
        let penalty = count * (limit + ymax) * (limit + ymax);
        let len = yn.len();
        Ok(Self {
            u: un,
            y: yn,
            lags,
            fitness,
            yhat: vec![0.0; len],
            limit,
            penalty,
            scale_u,
            scale_y,
        })
    }

    /// `(σ_u, σ_y)`: the RMS values the data were divided by.
    pub fn scales(&self) -> (f64, f64) {
        (self.scale_u, self.scale_y)
    }

    /// The model in data units from normalised coefficients
    /// `[a_1 … a_ny, b'_0 … b'_{nu-1}]`.
    pub fn model(&self, params: &[f64]) -> ArxModel {
        let ny = self.lags.ny;
        let g = self.scale_y / self.scale_u;
        ArxModel {
            lags: self.lags,
            a: params[..ny].to_vec(),
            b: params[ny..].iter().map(|b| b * g).collect(),
        }
    }

    /// This objective's SSE of any ARX model with the same lags, in data
    /// units (e.g. to score the least-squares fit by the same yardstick).
    /// `None` if the lags differ.
    pub fn sse_of(&mut self, model: &ArxModel) -> Option<f64> {
        if model.lags != self.lags || model.a.len() != self.lags.ny || model.b.len() != self.lags.nu
        {
            return None;
        }
        let g = self.scale_u / self.scale_y;
        let b: Vec<f64> = model.b.iter().map(|b| b * g).collect();
        let sse = arx_sse(
            &self.u,
            &self.y,
            self.lags,
            &model.a,
            &b,
            self.fitness,
            &mut self.yhat,
            self.limit,
            self.penalty,
        );
        Some(sse * self.scale_y * self.scale_y)
    }
}

impl Objective for ArxObjective {
    fn evaluate(&mut self, params: &[f64]) -> f64 {
        let (a, b) = params.split_at(self.lags.ny);
        arx_sse(
            &self.u,
            &self.y,
            self.lags,
            a,
            b,
            self.fitness,
            &mut self.yhat,
            self.limit,
            self.penalty,
        )
    }
}

/// A steppable GA fit of an ARX model of one order.
pub struct ArxGa {
    ga: Ga<ArxObjective>,
    cfg: ArxGaConfig,
    history: Vec<f64>,
}

impl ArxGa {
    /// Validates everything and evaluates the initial population.
    pub fn new(
        u: &[f64],
        y: &[f64],
        estimation: Range<usize>,
        cfg: &ArxGaConfig,
    ) -> Result<ArxGa, GaError> {
        cfg.validate()?;
        let objective = ArxObjective::new(u, y, estimation, cfg.lags(), cfg.fitness)?;
        let bounds = vec![cfg.bounds; 2 * cfg.order];
        let ga = Ga::new(cfg.ga.clone(), bounds, objective)?;
        Ok(ArxGa {
            ga,
            cfg: cfg.clone(),
            history: Vec::with_capacity(cfg.ga.generations),
        })
    }

    fn to_data_units(&self, v: f64) -> f64 {
        let (_, sy) = self.ga.objective().scales();
        (v * sy * sy).min(f64::MAX)
    }

    /// One generation. SSEs are in the data's units and `best_params` are
    /// the data-unit coefficients `[a_1 … a_k, b_0 … b_{k-1}]`. After
    /// [`ArxGa::done`] the last report is repeated and nothing changes.
    pub fn step(&mut self) -> GenerationStats {
        let was_done = self.ga.done();
        let s = self.ga.step();
        let best_sse = self.to_data_units(s.best_sse);
        if !was_done {
            self.history.push(best_sse);
        }
        let m = self.ga.objective().model(&s.best_params);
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

    /// The best SSE so far, in data units (the fitness chosen).
    pub fn best_sse(&self) -> f64 {
        self.to_data_units(self.ga.best().1)
    }

    /// Best SSE (data units) after each generation run so far.
    pub fn history(&self) -> Vec<f64> {
        self.history.clone()
    }

    /// The settings.
    pub fn config(&self) -> &ArxGaConfig {
        &self.cfg
    }

    /// The objective, e.g. to score another model by the same yardstick.
    pub fn objective(&self) -> &ArxObjective {
        self.ga.objective()
    }
}

/// Fits every order in `orders` with `cfg` (same seed each) and keeps the one
/// with the lowest final SSE ("the best set of parameters among all the
/// attempted orders"); ties go to the lower order. Returns the order, its
/// model and its history.
pub fn best_of_orders(
    u: &[f64],
    y: &[f64],
    estimation: Range<usize>,
    cfg: &ArxGaConfig,
    orders: RangeInclusive<usize>,
) -> Result<(usize, ArxModel, Vec<f64>), GaError> {
    let mut best: Option<(f64, usize, ArxModel, Vec<f64>)> = None;
    for order in orders {
        let c = ArxGaConfig {
            order,
            ..cfg.clone()
        };
        let mut g = ArxGa::new(u, y, estimation.clone(), &c)?;
        g.run();
        let sse = g.best_sse();
        if best.as_ref().is_none_or(|b| sse < b.0) {
            best = Some((sse, order, g.model(), g.history()));
        }
    }
    best.map(|(_, k, m, h)| (k, m, h)).ok_or(GaError::NoOrders)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stability_bound_is_the_central_binomial() {
        assert_eq!(ArxGaConfig::stability_bound(1), 2.0);
        assert_eq!(ArxGaConfig::stability_bound(2), 2.0);
        assert_eq!(ArxGaConfig::stability_bound(4), 6.0);
        assert_eq!(ArxGaConfig::stability_bound(6), 20.0);
        assert_eq!(ArxGaConfig::stability_bound(7), 35.0);
    }

    #[test]
    fn fitness_parses_and_prints() {
        assert_eq!("osa".parse::<Fitness>(), Ok(Fitness::Osa));
        assert_eq!(" MPO ".parse::<Fitness>(), Ok(Fitness::Mpo));
        assert!("ls".parse::<Fitness>().is_err());
        assert_eq!(Fitness::Mpo.to_string(), "mpo");
        assert_eq!(serde_json::to_string(&Fitness::Osa).unwrap(), "\"osa\"");
    }

    #[test]
    fn objective_scores_a_known_model_by_hand() {
        // y(t) = 0.5 y(t-1) + 2 u(t-1), exact: SSE 0 for the true model.
        let u = [1.0, 0.0, 1.0, 1.0, 0.0, 0.0];
        let mut y = [0.0; 6];
        for t in 1..6 {
            y[t] = 0.5 * y[t - 1] + 2.0 * u[t - 1];
        }
        let lags = Lags {
            ny: 1,
            nu: 1,
            delay: 1,
        };
        for fitness in [Fitness::Osa, Fitness::Mpo] {
            let mut obj = ArxObjective::new(&u, &y, 0..6, lags, fitness).unwrap();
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
        let lags = Lags {
            ny: 1,
            nu: 1,
            delay: 1,
        };
        let mut obj = ArxObjective::new(&u, &y, 0..200, lags, Fitness::Mpo).unwrap();
        let fast = obj.evaluate(&[3.0, 1.0]);
        let slow = obj.evaluate(&[1.05, 1.0]);
        let stable = obj.evaluate(&[0.5, 1.0]);
        assert!(fast.is_finite() && slow.is_finite());
        assert!(fast > slow && slow > stable, "{fast} {slow} {stable}");
    }

    #[test]
    fn bad_inputs_are_refused() {
        let cfg = ArxGaConfig::default();
        let u = vec![0.0; 100];
        assert!(matches!(
            ArxGa::new(&u, &u[..50], 0..50, &cfg),
            Err(GaError::LengthMismatch { .. })
        ));
        assert!(matches!(
            ArxGa::new(&u, &u, 0..101, &cfg),
            Err(GaError::BadRange { .. })
        ));
        assert!(matches!(
            ArxGa::new(&u, &u, 0..10, &cfg),
            Err(GaError::TooFewSamples { .. })
        ));
        let mut y = u.clone();
        y[7] = f64::NAN;
        assert!(matches!(
            ArxGa::new(&u, &y, 0..100, &cfg),
            Err(GaError::NonFinite {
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
            Err(GaError::OutOfRange { field: "order", .. })
        ));
        let c = ArxGaConfig {
            bounds: (1.0, -1.0),
            ..ArxGaConfig::default()
        };
        assert!(matches!(
            ArxGa::new(&u, &u, 0..100, &c),
            Err(GaError::InvalidBounds { .. })
        ));
    }
}

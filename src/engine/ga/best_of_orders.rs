//! Order selection by the GA ("the best set of parameters among all the
//! attempted orders"): every order of a range is fitted with the same
//! configuration and seed, and the one with the lowest Akaike information
//! criterion `AIC = m·ln(SSE/m) + 2·2k` (m scored samples, 2k parameters,
//! SSE of the chosen fitness on the estimation part; [`ArxGa::aic`]) is
//! kept: the SSE alone always prefers the highest order. Ties go to the
//! lower order.
//!
//! [`OrderSearch`] runs it one generation per [`OrderSearch::step`] (the
//! page's worker and the CLI, through `engine::jobs`); [`best_of_orders`]
//! runs it to the end.

use std::ops::{Range, RangeInclusive};

use super::arx_fit::{ArxGa, ArxGaConfig};
use crate::engine::ident::IdentError;
use crate::engine::ident::arx::ArxModel;

/// One generation of an [`OrderSearch`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SearchStep {
    /// Generations run so far over every order.
    pub done: usize,
    /// Best SSE of the order being fitted (of the finished one when the
    /// step ended an order).
    pub best_sse: f64,
    /// Its population's mean SSE.
    pub mean_sse: f64,
    /// True once the last order is fitted.
    pub finished: bool,
}

/// The best order so far: (AIC, order, model, history).
type Best = (f64, usize, ArxModel, Vec<f64>);

/// A stepped "best of attempted orders" search.
pub struct OrderSearch {
    u: Vec<f64>,
    y: Vec<f64>,
    estimation: Range<usize>,
    cfg: ArxGaConfig,
    order: usize,
    highest: usize,
    ga: ArxGa,
    /// Generations run by the orders already finished.
    done_before: usize,
    best: Option<Best>,
}

fn with_order(cfg: &ArxGaConfig, order: usize) -> ArxGaConfig {
    ArxGaConfig {
        order,
        ..cfg.clone()
    }
}

impl OrderSearch {
    /// Prepares the fit of the lowest order of `orders` (`cfg.order` is
    /// replaced by each order in turn).
    pub fn new(
        u: &[f64],
        y: &[f64],
        estimation: Range<usize>,
        cfg: &ArxGaConfig,
        orders: RangeInclusive<usize>,
    ) -> Result<OrderSearch, IdentError> {
        let (lowest, highest) = (*orders.start(), *orders.end());
        if orders.is_empty() {
            return Err(IdentError::NoOrders);
        }
        let ga = ArxGa::new(u, y, estimation.clone(), &with_order(cfg, lowest))?;
        Ok(OrderSearch {
            u: u.to_vec(),
            y: y.to_vec(),
            estimation,
            cfg: cfg.clone(),
            order: lowest,
            highest,
            ga,
            done_before: 0,
            best: None,
        })
    }

    /// Runs one generation of the current order; the step that ends an
    /// order scores it and prepares the next.
    pub fn step(&mut self) -> Result<SearchStep, IdentError> {
        let s = self.ga.step();
        if !self.ga.done() {
            return Ok(SearchStep {
                done: self.done_before + s.generation,
                best_sse: s.best_sse,
                mean_sse: s.mean_sse,
                finished: false,
            });
        }
        let sse = self.ga.best_sse();
        let aic = self.ga.aic();
        if self.best.as_ref().is_none_or(|b| aic < b.0) {
            self.best = Some((aic, self.order, self.ga.model(), self.ga.history()));
        }
        self.done_before += self.cfg.ga.generations;
        let finished = self.order >= self.highest;
        if !finished {
            self.order += 1;
            let next = with_order(&self.cfg, self.order);
            self.ga = ArxGa::new(&self.u, &self.y, self.estimation.clone(), &next)?;
        }
        Ok(SearchStep {
            done: self.done_before,
            best_sse: sse,
            mean_sse: s.mean_sse,
            finished,
        })
    }

    /// The kept order, its model and its own history, once an order is done.
    pub fn best(&self) -> Option<(usize, &ArxModel, &[f64])> {
        self.best.as_ref().map(|(_, k, m, h)| (*k, m, h.as_slice()))
    }

    /// Steps to the end; the kept order, its model and its history.
    pub fn run(mut self) -> Result<(usize, ArxModel, Vec<f64>), IdentError> {
        while !self.step()?.finished {}
        self.best
            .map(|(_, k, m, h)| (k, m, h))
            .ok_or(IdentError::NoOrders)
    }
}

/// Fits every order in `orders` with `cfg` (same seed each) and keeps the one
/// with the lowest [`ArxGa::aic`]; ties go to the lower order. Returns the
/// order, its model and its history.
pub fn best_of_orders(
    u: &[f64],
    y: &[f64],
    estimation: Range<usize>,
    cfg: &ArxGaConfig,
    orders: RangeInclusive<usize>,
) -> Result<(usize, ArxModel, Vec<f64>), IdentError> {
    OrderSearch::new(u, y, estimation, cfg, orders)?.run()
}

//! The output-error ARX fit: the least-squares fit's poles refined by
//! Levenberg–Marquardt on the free-run SSE in the pole coding
//! ([`super::poles`]), the numerator solved by least squares for each set of
//! poles. The NN trainer starts a linear candidate from it; the GA's
//! memetic step is the same refinement inside a population.

use std::ops::Range;

use super::ArxModel;
use super::objective::{ArxObjective, Coding, Fitness};
use crate::engine::core::lm::{Lm, Residuals};
use crate::engine::model::Lags;

/// Levenberg–Marquardt iterations of [`output_error_fit`].
pub const OUTPUT_ERROR_ITERATIONS: usize = 40;

/// The output-error ARX of `lags` on the samples `range`: the
/// least-squares fit's poles (the GA's LS start) refined by
/// Levenberg–Marquardt on the free-run SSE in the pole coding, the
/// numerator solved by least squares for each set of poles: the GA's
/// memetic step with no population. A stable model whose free run is
/// at least as good as the LS start's on `range`; `None` without output
/// lags or when the data are refused.
///
/// Least squares minimises the one-step error; on the arm's data its
/// free run is far from the free-run optimum of the same lags, and an LM
/// in coefficient space from it stops in a nearer, worse basin (0.67× LS
/// on the default end acceleration at 10/10, against 0.42× here).
pub fn output_error_fit(u: &[f64], y: &[f64], range: Range<usize>, lags: Lags) -> Option<ArxModel> {
    if lags.ny == 0 {
        return None;
    }
    let mut objective = ArxObjective::new(u, y, range, lags, Fitness::Mpo, Coding::Poles).ok()?;
    let mut genes = objective.ls_start()?;
    let bounds = objective.bounds((-1.0, 1.0));
    let mut lm = Lm::new(genes.len(), objective.residual_count());
    lm.refine(&mut objective, &mut genes, &bounds, OUTPUT_ERROR_ITERATIONS)?;
    Some(objective.model(&genes))
}

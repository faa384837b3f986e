//! Linear ARX models in the NARX predictor form:
//!
//! ```text
//! ŷ(t) = Σ_{k=1..ny} a_k y(t-k) + Σ_{k=0..nu-1} b_k u(t-d-k)
//! ```
//!
//! (note the `+` convention on `a`, unlike MATLAB's `A(q)` polynomial).

use serde::{Deserialize, Serialize};

use crate::engine::model::{Lags, Predictor};

/// An ARX model: `a[k]` multiplies `y(t-1-k)`, `b[k]` multiplies `u(t-d-k)`.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ArxModel {
    /// Lag structure (`a.len() == ny`, `b.len() == nu`).
    pub lags: Lags,
    /// Output coefficients.
    pub a: Vec<f64>,
    /// Input coefficients.
    pub b: Vec<f64>,
}

impl Predictor for ArxModel {
    fn lags(&self) -> Lags {
        self.lags
    }

    fn predict(&self, y_past: &[f64], u_past: &[f64]) -> f64 {
        let ay: f64 = self.a.iter().zip(y_past).map(|(a, y)| a * y).sum();
        let bu: f64 = self.b.iter().zip(u_past).map(|(b, u)| b * u).sum();
        ay + bu
    }
}

//! NARX regressors for the neural models and their z-score normalisation.
//!
//! A regressor row at sample `t` (seed eq. 12) is
//!
//! ```text
//! x(t) = [ y(t-1) … y(t-ny),  u(t-d) … u(t-d-nu+1) ]      target  y(t)
//! ```
//!
//! Networks see normalised values `(v - mean) / std`, with one mean and one
//! standard deviation for the output `y` (all its lags share them) and one for
//! the input `u`, both taken from the estimation part only, so nothing of the
//! held-out part leaks into the model. Units: whatever the data carry; the
//! normalised values are dimensionless.

use std::ops::Range;

use serde::{Deserialize, Serialize};

use crate::engine::core::choice::choice;
use crate::engine::core::settings::OutOfRange;
use crate::engine::ident::input::{IdentError, IdentInput, LAGGED};
use crate::engine::model::Lags;

/// Widest regressor (`ny + nu`), and widest layer a network may have, so
/// that prediction runs on stack buffers without allocating.
pub const MAX_WIDTH: usize = 256;

choice! {
    /// Hidden-layer activation functions (the output layer is always linear).
    #[derive(Default)]
    pub enum Activation: "activation" {
        /// `tanh(z)`, derivative `1 - a²`.
        #[default]
        Tanh = "tanh" => "tanh",
        /// `1 / (1 + e^-z)`, derivative `a (1 - a)`.
        Logistic = "logistic" | "sigmoid" | "logsig" => "logistic",
        /// `z`, derivative 1.
        Linear = "linear" | "purelin" => "linear",
    }
}

impl Activation {
    /// The activation of a net input `z`.
    #[inline]
    pub fn apply(self, z: f64) -> f64 {
        match self {
            Activation::Tanh => crate::engine::core::maths::tanh(z),
            Activation::Logistic => 1.0 / (1.0 + crate::engine::core::maths::exp(-z)),
            Activation::Linear => z,
        }
    }

    /// `df/dz` expressed through the activation's output `a = f(z)`.
    #[inline]
    pub fn derivative_from_output(self, a: f64) -> f64 {
        match self {
            Activation::Tanh => 1.0 - a * a,
            Activation::Logistic => a * (1.0 - a),
            Activation::Linear => 1.0,
        }
    }
}

/// z-score normalisation of one signal: `v_n = (v - mean) / std`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Normaliser {
    /// Mean over the estimation part, in the signal's units.
    pub mean: f64,
    /// Standard deviation over the estimation part (> 0), in the signal's units.
    pub std: f64,
}

impl Default for Normaliser {
    fn default() -> Self {
        Normaliser {
            mean: 0.0,
            std: 1.0,
        }
    }
}

impl Normaliser {
    /// Mean and (population) standard deviation of `v`; `None` if `v` is
    /// empty or constant (relative spread below 1e-12).
    pub fn fit(v: &[f64]) -> Option<Normaliser> {
        if v.is_empty() {
            return None;
        }
        let n = v.len() as f64;
        let mean = v.iter().sum::<f64>() / n;
        let var = v.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / n;
        let std = var.sqrt();
        let scale = v.iter().fold(0.0_f64, |m, x| m.max(x.abs()));
        if !(std.is_finite() && std > 1e-12 * scale.max(f64::MIN_POSITIVE)) {
            return None;
        }
        Some(Normaliser { mean, std })
    }

    /// Raw → normalised.
    #[inline]
    pub fn forward(&self, v: f64) -> f64 {
        (v - self.mean) / self.std
    }

    /// Normalised → raw.
    #[inline]
    pub fn inverse(&self, v: f64) -> f64 {
        v * self.std + self.mean
    }

    /// True when both numbers are finite and `std > 0`.
    pub fn is_valid(&self) -> bool {
        self.mean.is_finite() && self.std.is_finite() && self.std > 0.0
    }
}

/// The normalisation of a NARX network: one [`Normaliser`] for the input `u`
/// and one for the output `y`.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize, Default)]
pub struct Normalisation {
    /// Of the input `u`.
    pub input: Normaliser,
    /// Of the output `y` (also applied to the past outputs in the regressor).
    pub output: Normaliser,
}

impl Normalisation {
    /// Writes the normalised regressor `[y_past…, u_past…]` into `x`.
    #[inline]
    pub fn regressor(&self, y_past: &[f64], u_past: &[f64], x: &mut [f64]) {
        let ny = y_past.len();
        for (xi, &v) in x[..ny].iter_mut().zip(y_past) {
            *xi = self.output.forward(v);
        }
        for (xi, &v) in x[ny..ny + u_past.len()].iter_mut().zip(u_past) {
            *xi = self.input.forward(v);
        }
    }

    /// One raw-unit prediction of a network working in normalised units:
    /// normalises the regressor of `lags` (on the stack, no allocation),
    /// applies `net` and maps its output back to the data's units.
    #[inline]
    pub fn predict_raw(
        &self,
        lags: Lags,
        y_past: &[f64],
        u_past: &[f64],
        net: impl FnOnce(&[f64]) -> f64,
    ) -> f64 {
        let mut x = [0.0; MAX_WIDTH];
        let w = lags.ny + lags.nu;
        self.regressor(&y_past[..lags.ny], &u_past[..lags.nu], &mut x[..w]);
        self.output.inverse(net(&x[..w]))
    }
}

/// The normalised regressor matrix of one range of a data set.
#[derive(Clone, Debug)]
pub struct Regressors {
    /// Row-major `rows × width` normalised regressors.
    pub x: Vec<f64>,
    /// Normalised targets `y(t)`, one per row.
    pub target: Vec<f64>,
    /// Regressor width `ny + nu`.
    pub width: usize,
    /// The normalisation used (fitted on the estimation part).
    pub norm: Normalisation,
}

impl Regressors {
    /// Number of rows.
    pub fn rows(&self) -> usize {
        self.target.len()
    }

    /// Row `r` of the regressor matrix.
    #[inline]
    pub fn row(&self, r: usize) -> &[f64] {
        &self.x[r * self.width..(r + 1) * self.width]
    }
}

/// Checks the data, fits the normalisation on `estimation`, and builds the
/// normalised regressors of every `t` in `estimation` with `t ≥ lags.start()`.
/// `min_rows` is the number of rows the caller needs at least.
pub fn build_regressors(
    u: &[f64],
    y: &[f64],
    lags: Lags,
    estimation: Range<usize>,
    min_rows: usize,
) -> Result<Regressors, IdentError> {
    let input = IdentInput::new(u, y, estimation.clone(), lags)?;
    let width = (lags.ny + lags.nu) as f64;
    OutOfRange::new("ny + nu", LAGGED, width, 1.0, MAX_WIDTH as f64)
        .whole()
        .check()?;
    let rows = input.require_rows(min_rows.max(1))?;
    let first = input.first();
    let output = Normaliser::fit(&y[estimation.clone()])
        .ok_or(IdentError::ConstantSignal { signal: "output" })?;
    let input = if lags.nu == 0 {
        Normaliser::default()
    } else {
        Normaliser::fit(&u[estimation.clone()])
            .ok_or(IdentError::ConstantSignal { signal: "input" })?
    };
    let norm = Normalisation { input, output };
    let width = lags.ny + lags.nu;
    let mut x = vec![0.0; rows * width];
    let mut target = Vec::with_capacity(rows);
    let mut yp = vec![0.0; lags.ny];
    let mut up = vec![0.0; lags.nu];
    for (r, t) in (first..estimation.end).enumerate() {
        lags.gather(y, u, t, &mut yp, &mut up);
        norm.regressor(&yp, &up, &mut x[r * width..(r + 1) * width]);
        target.push(output.forward(y[t]));
    }
    Ok(Regressors {
        x,
        target,
        width,
        norm,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn regressor_rows_match_hand_built_lags() {
        let u: Vec<f64> = (0..10).map(|k| k as f64).collect();
        let y: Vec<f64> = (0..10).map(|k| (k * k) as f64).collect();
        let lags = Lags::new(2, 2, 1);
        let r = build_regressors(&u, &y, lags, 0..10, 1).unwrap();
        // start = max(2, 1 + 2 - 1) = 2, so rows t = 2..10.
        assert_eq!(r.rows(), 8);
        let row = r.row(1); // t = 3: y(2), y(1), u(2), u(1)
        let n = r.norm;
        assert_eq!(row[0], n.output.forward(4.0));
        assert_eq!(row[1], n.output.forward(1.0));
        assert_eq!(row[2], n.input.forward(2.0));
        assert_eq!(row[3], n.input.forward(1.0));
        assert_eq!(r.target[1], n.output.forward(9.0));
        // Normaliser of 0..9: mean 4.5, population std sqrt(8.25).
        assert!((n.input.mean - 4.5).abs() < 1e-15);
        assert!((n.input.std - 8.25_f64.sqrt()).abs() < 1e-15);
    }

    #[test]
    fn refuses_bad_data() {
        let lags = Lags::new(1, 1, 1);
        let u = vec![1.0; 5];
        let y = vec![0.0, 1.0, 2.0, 3.0, 4.0];
        assert_eq!(
            build_regressors(&u, &y, lags, 0..5, 1).unwrap_err(),
            IdentError::ConstantSignal { signal: "input" }
        );
        assert!(matches!(
            build_regressors(&u[..4], &y, lags, 0..4, 1),
            Err(IdentError::LengthMismatch { .. })
        ));
        let mut y2 = y.clone();
        y2[2] = f64::NAN;
        let u2: Vec<f64> = (0..5).map(|k| k as f64).collect();
        assert_eq!(
            build_regressors(&u2, &y2, lags, 0..5, 1).unwrap_err(),
            IdentError::NonFinite {
                signal: "output",
                index: 2
            }
        );
        assert!(matches!(
            build_regressors(&u2, &y, lags, 0..9, 1),
            Err(IdentError::BadRange { .. })
        ));
    }

    #[test]
    fn activation_parses_and_displays() {
        for a in Activation::ALL {
            assert_eq!(a.key().parse::<Activation>().unwrap(), *a);
        }
        // The MATLAB names, as before the one convention.
        assert_eq!(" LogSig ".parse::<Activation>(), Ok(Activation::Logistic));
        assert_eq!("sigmoid".parse::<Activation>(), Ok(Activation::Logistic));
        assert_eq!("purelin".parse::<Activation>(), Ok(Activation::Linear));
        assert_eq!(
            "relu".parse::<Activation>().unwrap_err().to_string(),
            "activation must be one of tanh, logistic, linear, got 'relu'"
        );
    }
}

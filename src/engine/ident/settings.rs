//! The settings tables of identification ([`Setting`] rows: key = the
//! `flexarm identify` option, label = the page's field): the NARX lags
//! ([`LAG_FIELDS`]), the data options ([`DATA_FIELDS`]: estimation
//! fraction, correlation lags, an imported file's sample period), the MLP and its training ([`MLP_FIELDS`], the neurons
//! per hidden layer [`NEURONS`]) and the RBF network ([`RBF_FIELDS`]), and
//! the text of the lags and of the hidden layers as values
//! ([`lags_from_text`], [`hidden_from_text`]); `ident::forms` builds whole
//! configurations from them. A refusal is a [`SettingError`] in the one
//! wording of [`Setting::parse`].
//!
//! The ranges are the engine's validity limits (`MlpConfig::validate` and
//! `fit_rbf` check the same rows), not a form's convenience: a value the
//! page refuses the CLI refuses too, and the other way round. This module
//! depends on no configuration type, so the areas it configures can read
//! it without an import circle.

use crate::engine::core::settings::{Setting, SettingError, row};
pub use crate::engine::core::settings::{collect, field, value};
use crate::engine::ident::mlp::MAX_HIDDEN_LAYERS;
use crate::engine::ident::narx::MAX_WIDTH;
use crate::engine::model::Lags;

/// Largest `ny`, `nu` and `delay`, samples.
pub const MAX_LAG: usize = 100;

/// Most Gaussian centres of an RBF network.
pub const MAX_CENTRES: usize = 500;

/// The NARX lags, `ŷ(t) = f(y(t−1) … y(t−ny), u(t−d) … u(t−d−nu+1))`;
/// `ny + nu ≥ 1` is checked beside them (a cross-field limit).
pub const LAG_FIELDS: &[Setting] = &[
    row(
        "ny",
        "Output lags ny",
        "",
        0.0,
        MAX_LAG as f64,
        true,
        4.0,
        "past outputs y(t-1)…y(t-ny)",
    ),
    row(
        "nu",
        "Input lags nu",
        "",
        0.0,
        MAX_LAG as f64,
        true,
        4.0,
        "past inputs u(t-d)…u(t-d-nu+1); ny + nu ≥ 1",
    ),
    row(
        "delay",
        "Input delay",
        "samples",
        0.0,
        MAX_LAG as f64,
        true,
        1.0,
        "input delay d (1 is the seed's form)",
    ),
];

/// The data options of an identification, the CLI's `--split`,
/// `--max-lag` and `--sample-period` and the page's "Estimation fraction"
/// (NN and GA sections), the validation's correlation lags and "Import
/// sample period (s)" (Results). The sample period has no default (`NaN`):
/// a file without a `t` column needs it given, nothing is guessed.
pub const DATA_FIELDS: &[Setting] = &[
    row(
        "split",
        "Estimation fraction",
        "",
        0.1,
        0.9,
        false,
        0.5,
        "fraction of the samples that estimate; the rest is the test part",
    ),
    row(
        "max-lag",
        "Largest correlation lag",
        "samples",
        1.0,
        10_000.0,
        true,
        20.0,
        "largest lag of the correlation tests",
    ),
    row(
        "sample-period",
        "Import sample period",
        "s",
        1e-9,
        1e6,
        false,
        f64::NAN,
        "sample period of a file without a t column (a headerless table needs it)",
    ),
];

/// The recommended lags ny = nu of each simulated output at the default 5 ms
/// sample period: adequate to the modes in band (two poles per in-band
/// mode, two for the rigid body, some for the anti-alias filter; least
/// squares reaches 99 % free-run fit, tests/integration/identification.rs);
/// `None` for other columns.
pub fn recommended_lags(output: &str) -> Option<usize> {
    match output {
        "end_acceleration" | "end_deflection" | "end_displacement" => Some(10),
        "hub_velocity" | "hub_acceleration" | "end_velocity" => Some(12),
        "hub_angle" => Some(16),
        _ => None,
    }
}

/// The seed of the networks' random weights and of k-means (the page's
/// "Network seed", the CLI's `--seed`), as the excitation's seed: a 32-bit
/// whole number.
pub const NETWORK_SEED: Setting = row(
    "seed",
    "Network seed",
    "",
    0.0,
    4_294_967_295.0,
    true,
    1.0,
    "seed of the random weights, k-means and GA population",
);

/// Neurons of hidden layer 1, 2, 3 (`--hidden N[,N…]`, one per layer); as
/// many rows as the network may have hidden layers.
pub const NEURONS: [Setting; MAX_HIDDEN_LAYERS] = [
    neurons("Neurons in hidden layer 1", 5.0),
    neurons("Neurons in hidden layer 2", 5.0),
    neurons("Neurons in hidden layer 3", 5.0),
];

const fn neurons(label: &'static str, default: f64) -> Setting {
    row(
        "hidden",
        label,
        "",
        1.0,
        MAX_WIDTH as f64,
        true,
        default,
        "neurons per hidden layer",
    )
}

/// The numeric settings of `MlpConfig` a user sets (the others, μ and
/// its factors, the goal and the minimum gradient, keep their defaults).
pub const MLP_FIELDS: &[Setting] = &[
    row(
        "starts",
        "Starts",
        "",
        1.0,
        10.0,
        true,
        3.0,
        "number of starts (--init, then random)",
    ),
    row(
        "epochs",
        "Epochs",
        "",
        1.0,
        1e6,
        true,
        100.0,
        "most one-step epochs per start",
    ),
    row(
        "free-run-epochs",
        "Free-run epochs",
        "",
        0.0,
        1e6,
        true,
        30.0,
        "most free-run epochs per start",
    ),
    row(
        "max-fail",
        "Max validation failures (0 = off)",
        "",
        0.0,
        1e6,
        true,
        6.0,
        "validation failures before early stopping",
    ),
    row(
        "learning-rate",
        "Learning rate",
        "",
        1e-12,
        10.0,
        false,
        0.01,
        "adam step size; rprop initial update = 7 × this",
    ),
    NETWORK_SEED,
];

/// The numeric settings of `RbfConfig`.
pub const RBF_FIELDS: &[Setting] = &[
    row(
        "centres",
        "Centres",
        "",
        1.0,
        MAX_CENTRES as f64,
        true,
        30.0,
        "number of Gaussian centres",
    ),
    row(
        "width",
        "Width (0 = auto)",
        "normalised units",
        0.0,
        1e6,
        false,
        0.0,
        "width σ of the Gaussians; 0 = chosen on the validation rows",
    ),
    NETWORK_SEED,
];

/// The lags of `ny`, `nu`, `delay` (a missing one its default), with the
/// cross-field limit `ny + nu ≥ 1` reported on `nu`.
pub fn lags_from_text(text: &dyn Fn(&str) -> Option<String>) -> Result<Lags, Vec<SettingError>> {
    let mut errors = Vec::new();
    let mut get = |k| value(LAG_FIELDS, k, text, &mut errors) as usize;
    let lags = Lags::new(get("ny"), get("nu"), get("delay"));
    if errors.is_empty() && lags.ny + lags.nu == 0 {
        errors.push(field(LAG_FIELDS, "nu").error(
            "output lags ny and input lags nu are both 0: the model needs at least one lagged output or input (ny + nu ≥ 1)".into(),
        ));
    }
    collect(lags, errors)
}

/// Neurons per hidden layer from "5" or "8,8", each by its row of
/// [`NEURONS`], at most `NEURONS.len()` layers.
pub fn hidden_from_text(text: &str) -> Result<Vec<usize>, SettingError> {
    let parts: Vec<&str> = text.split(',').collect();
    if parts.len() > NEURONS.len() {
        return Err(NEURONS[0].error(format!(
            "hidden layers must be 1..={} comma-separated neuron counts, got {} in '{}'",
            NEURONS.len(),
            parts.len(),
            text.trim()
        )));
    }
    parts
        .iter()
        .zip(&NEURONS)
        .map(|(t, s)| s.parse(t).map(|v| v as usize))
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lags_and_layers() {
        let none = |_: &str| None;
        assert_eq!(lags_from_text(&none), Ok(Lags::new(4, 4, 1)));
        let zero = |k: &str| (k != "delay").then(|| "0".to_string());
        for (got, want) in [
            (
                lags_from_text(&zero).unwrap_err()[0].clone(),
                "output lags ny and input lags nu are both 0: the model needs at least one lagged output or input (ny + nu ≥ 1)",
            ),
            (
                hidden_from_text("5,5,5,5").unwrap_err(),
                "hidden layers must be 1..=3 comma-separated neuron counts, got 4 in '5,5,5,5'",
            ),
            (
                hidden_from_text("5,300").unwrap_err(),
                "neurons in hidden layer 2 must be a whole number in 1..=256, got '300'",
            ),
        ] {
            assert_eq!(got.message, want);
        }
        assert_eq!(hidden_from_text(" 8, 8 "), Ok(vec![8, 8]));
    }
}

//! The excitation check (as MATLAB's `advice`): which of the arm's
//! analytic modes an input excites, and whether an output has a trend
//! that preparation should remove (`detrend`, `engine::data::prepare`).
//!
//! - A mode is **excited** when the input's Welch PSD (Hann, default
//!   segments) at the mode's bin, the larger of it and its two neighbours,
//!   is within [`EXCITED_DB`] of the PSD's largest bin: the experiment puts
//!   power where that mode is.
//! - An output **has a trend** when its least-squares line explains more
//!   than [`TREND_FRACTION`] of its variance (`1 − var(detrended)/var`):
//!   the free rigid-body mode of a hub angle drifts so, and a linear model
//!   spends its fit on the drift instead of the vibration.
//!
//! Units: Hz for the modes, the signal's own for the rest.

use crate::engine::signal::design::crest_factor;
use crate::engine::signal::spectrum::{SpectrumAnalyzer, WelchConfig};
use crate::engine::signal::stats::detrend;

/// How far below the input's strongest bin a mode's bin may lie and still
/// count as excited, dB.
pub const EXCITED_DB: f64 = 20.0;
/// The share of an output's variance its line may explain before it is
/// called a trend.
pub const TREND_FRACTION: f64 = 0.5;

/// What the check found about an input.
#[derive(Clone, Debug, PartialEq)]
pub struct InputCheck {
    /// `max |u| / rms(u)`.
    pub crest: f64,
    /// Per analytic mode (in the order given): excited or not.
    pub excited: Vec<bool>,
}

/// Which of `modes_hz` the input `u` (sampled every `dt` s) excites, and
/// its crest factor (module docs).
pub fn check_input(u: &[f64], dt: f64, modes_hz: &[f64]) -> InputCheck {
    let spectrum = SpectrumAnalyzer::new().welch(u, dt, &WelchConfig::default());
    let peak = spectrum.psd.iter().fold(0.0f64, |m, &p| m.max(p));
    let floor = peak * 10f64.powf(-EXCITED_DB / 10.0);
    let width = spectrum.bin_width();
    let excited = modes_hz
        .iter()
        .map(|&f| {
            if width <= 0.0 || peak <= 0.0 {
                return false;
            }
            let k = (f / width).round() as usize;
            let lo = k.saturating_sub(1);
            let hi = (k + 1).min(spectrum.psd.len().saturating_sub(1));
            k < spectrum.psd.len() && spectrum.psd[lo..=hi].iter().any(|&p| p >= floor)
        })
        .collect();
    InputCheck {
        crest: crest_factor(u),
        excited,
    }
}

/// The share of `y`'s variance its least-squares line explains, 0..=1
/// (0 for a constant or a record shorter than 3).
pub fn trend_share(y: &[f64]) -> f64 {
    if y.len() < 3 {
        return 0.0;
    }
    let n = y.len() as f64;
    let mean = y.iter().sum::<f64>() / n;
    let total: f64 = y.iter().map(|v| (v - mean) * (v - mean)).sum();
    if total.is_nan() || total <= 0.0 {
        return 0.0;
    }
    let mut rest = y.to_vec();
    detrend(&mut rest);
    let left: f64 = rest.iter().map(|v| v * v).sum();
    (1.0 - left / total).clamp(0.0, 1.0)
}

/// The check in one sentence, e.g. "Excites modes 1–2 (2.95, 16.52 Hz), not
/// mode 3 (45.10 Hz); crest factor 1.52."
pub fn describe(check: &InputCheck, modes_hz: &[f64]) -> String {
    let list = |want: bool| {
        let idx: Vec<usize> = (0..check.excited.len())
            .filter(|&i| check.excited[i] == want)
            .collect();
        let names: Vec<String> = idx.iter().map(|i| (i + 1).to_string()).collect();
        let hz: Vec<String> = idx
            .iter()
            .map(|&i| format!("{:.2}", modes_hz.get(i).copied().unwrap_or(f64::NAN)))
            .collect();
        let word = if idx.len() == 1 { "mode" } else { "modes" };
        (
            idx.is_empty(),
            format!("{word} {} ({} Hz)", names.join(", "), hz.join(", ")),
        )
    };
    let (none_in, excited) = list(true);
    let (none_out, missed) = list(false);
    let modes = match (none_in, none_out) {
        (true, true) => "No analytic modes to check".to_string(),
        (true, false) => format!("Excites none of the modes: misses {missed}"),
        (false, true) => format!("Excites every mode listed: {excited}"),
        (false, false) => format!("Excites {excited}; misses {missed}"),
    };
    format!("{modes}; crest factor {:.2}.", check.crest)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::signal::design::{Band, chirp};

    #[test]
    fn a_chirp_excites_the_modes_in_its_band_only() {
        let band = Band {
            low: 1.0,
            high: 30.0,
            ..Band::default()
        };
        let dt = 0.005;
        let u = chirp(&band, false, 1.0, dt, 4000);
        let modes = [3.0, 17.0, 45.0, 90.0];
        let c = check_input(&u, dt, &modes);
        assert_eq!(c.excited, vec![true, true, false, false]);
        assert_eq!(
            describe(&c, &modes),
            format!(
                "Excites modes 1, 2 (3.00, 17.00 Hz); misses modes 3, 4 (45.00, 90.00 Hz); crest factor {:.2}.",
                c.crest
            )
        );
        assert!((c.crest - 2f64.sqrt()).abs() < 0.02);
    }

    #[test]
    fn a_drift_is_a_trend_and_a_sine_is_not() {
        let drift: Vec<f64> = (0..500)
            .map(|k| 0.01 * k as f64 + (k as f64 * 0.3).sin() * 0.1)
            .collect();
        assert!(trend_share(&drift) > 0.9);
        let sine: Vec<f64> = (0..500).map(|k| (k as f64 * 0.3).sin()).collect();
        assert!(trend_share(&sine) < 0.01);
        assert_eq!(trend_share(&[1.0; 10]), 0.0);
    }
}

//! Chart builders the sections share: time plots (min/max decimated to
//! the canvas's pixels), Welch spectra with the analytic modes marked, and
//! how a sample period is written for people. Labels and units come from
//! the engine (`engine::data::signal_label`, `signal_unit`), decibels from
//! `engine::signal::spectrum::power_db`.

use std::cell::RefCell;
use std::rc::Rc;

use crate::engine::data::{DataSet, in_sentence, signal_label, signal_unit};
use crate::engine::signal::peaks::Peak;
use crate::engine::signal::spectrum::{Scale, SpectrumAnalyzer, WelchConfig, power_db};
use crate::engine::signal::stats::minmax_decimate;
use crate::page::chart_figures::number;
use crate::ui::memo_cache::{Cache, record_key};
use crate::ui::plot::{Line, LinePlot, PALETTE};

/// Buckets of min/max decimation: about one per horizontal pixel.
const PIXELS: usize = 900;

/// Decimated (t, y) points keeping each pixel's min and max, so peaks survive.
pub fn decimated(data: &DataSet, column: &[f64]) -> Vec<(f64, f64)> {
    let mut pts = Vec::with_capacity(2 * PIXELS);
    for (t, lo, hi) in minmax_decimate(0.0, data.sample_period, column, PIXELS) {
        pts.push((t, lo));
        if hi != lo {
            pts.push((t, hi));
        }
    }
    pts
}

/// The time plot of `name`, with a reference run overlaid when given.
pub fn time_plot(
    data: &DataSet,
    name: &str,
    reference: Option<&DataSet>,
    _modes: &[f64],
) -> LinePlot {
    let mut lines = Vec::new();
    if let Some(col) = data.column(name) {
        lines.push(Line::new(
            if reference.is_some() { "this run" } else { "" },
            decimated(data, col),
            PALETTE[0],
        ));
    }
    if let Some(r) = reference
        && let Some(col) = r.column(name)
    {
        lines.push(Line::new("reference", decimated(r, col), PALETTE[1]));
    }
    LinePlot {
        title: format!("{} against time", signal_label(name)),
        x_label: "Time (s)".into(),
        y_label: signal_label(name),
        lines,
        ..Default::default()
    }
}

/// A sample period for people: to the nanosecond (0.0051158 s), not 17 digits.
pub fn period_text(seconds: f64) -> String {
    format!("{}", (seconds * 1e9).round() / 1e9)
}

thread_local! {
    /// The page's one spectrum analyser: its FFT plan, window and buffers are
    /// kept from one spectrum to the next (a redraw asks for the same
    /// segment length again), as `SpectrumAnalyzer` is meant to be used.
    static ANALYZER: RefCell<SpectrumAnalyzer> = RefCell::new(SpectrumAnalyzer::new());
}

/// Runs `f` with the page's spectrum analyser.
pub fn with_analyzer<R>(f: impl FnOnce(&mut SpectrumAnalyzer) -> R) -> R {
    ANALYZER.with(|a| f(&mut a.borrow_mut()))
}

/// A Welch PSD as (frequency, power) points, and its peaks.
pub type Psd = (Vec<(f64, f64)>, Vec<Peak>);

thread_local! {
    /// Spectra already estimated, per record (ui::memo_cache).
    static PSDS: Cache<Psd> = const { Cache::new() };
}

/// Welch PSD of a column and its peaks, estimated once per record.
pub fn psd(column: &[f64], sample_period: f64) -> Rc<Psd> {
    PSDS.with(|c| {
        c.get_or(record_key(&[column], sample_period), || {
            let s = with_analyzer(|a| a.welch(column, sample_period, &WelchConfig::default()));
            let peaks = s.peaks(6, 2.0 * s.bin_width());
            (
                s.freqs.iter().copied().zip(s.psd.iter().copied()).collect(),
                peaks,
            )
        })
    })
}

fn to_scale(points: &[(f64, f64)], scale: Scale) -> Vec<(f64, f64)> {
    match scale {
        Scale::Linear => points.to_vec(),
        Scale::Decibel => points.iter().map(|&(f, p)| (f, power_db(p))).collect(),
    }
}

/// The spectrum plot of `name` with the analytic modes marked.
pub fn spectrum_plot(
    data: &DataSet,
    name: &str,
    reference: Option<&DataSet>,
    scale: Scale,
    modes: &[f64],
) -> (LinePlot, Vec<Peak>, f64) {
    let mut lines = Vec::new();
    let mut peaks = Vec::new();
    let mut bin_width = 0.0;
    if let Some(col) = data.column(name) {
        let spectrum = psd(col, data.sample_period);
        let (pts, p) = &*spectrum;
        peaks = p.clone();
        if let [a, b, ..] = pts.as_slice() {
            bin_width = b.0 - a.0;
        }
        lines.push(Line::new(
            if reference.is_some() { "this run" } else { "" },
            to_scale(pts, scale),
            PALETTE[0],
        ));
    }
    if let Some(r) = reference
        && let Some(col) = r.column(name)
    {
        let (pts, _) = &*psd(col, r.sample_period);
        lines.push(Line::new("reference", to_scale(pts, scale), PALETTE[1]));
    }
    // An imported column's unit is not known (the label shows none).
    let unit = signal_unit(name).unwrap_or("");
    let y_label = match scale {
        Scale::Linear => format!("PSD ({unit}²/Hz)"),
        Scale::Decibel => format!("PSD (dB re 1 {unit}²/Hz)"),
    };
    // The peaks for the text alternative, as the Results table lists them.
    let notes = if peaks.is_empty() {
        Vec::new()
    } else {
        let list: Vec<String> = peaks
            .iter()
            .map(|p| format!("{} Hz ({} dB)", number(p.freq), number(power_db(p.level))))
            .collect();
        vec![format!("Peaks: {}", list.join(", "))]
    };
    let markers = modes
        .iter()
        .enumerate()
        .map(|(i, f)| (*f, format!(" mode {}", i + 1)))
        .collect();
    (
        LinePlot {
            title: format!(
                "Power spectral density of {} (Welch, Hann)",
                in_sentence(signal_label(name))
            ),
            x_label: "Frequency (Hz)".into(),
            y_label,
            lines,
            markers,
            notes,
            ..Default::default()
        },
        peaks,
        bin_width,
    )
}

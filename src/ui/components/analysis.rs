//! Data analysis plots of the Results section: the coherence and
//! the nonparametric frequency response of an output against the torque
//! (`engine::signal::frf`), with the analytic modes marked on simulated data;
//! the estimate itself is shared with Validation's every-model response
//! (`model_responses`).

use std::rc::Rc;

use crate::engine::data::{DataSet, in_sentence, signal_label};
use crate::engine::signal::frf::{FrequencyResponse, frequency_response};
use crate::engine::signal::spectrum::{WelchConfig, magnitude_db};
use crate::ui::components::charts::with_analyzer;
use crate::ui::memo_cache::{Cache, record_key};
use crate::ui::plot::{Line, LinePlot, PALETTE};

thread_local! {
    static FRFS: Cache<FrequencyResponse> = const { Cache::new() };
}

/// The input column of `data` for `output`: "torque" if present, else the
/// first other column (a measured file's `column1`).
pub fn input_of<'a>(data: &'a DataSet, output: &str) -> Option<&'a str> {
    if data.column("torque").is_some() {
        return Some("torque");
    }
    data.names
        .iter()
        .map(String::as_str)
        .find(|n| *n != output && *n != "t")
}

/// The nonparametric estimate `H = Pyu/Puu` of `output` against `input`
/// (Welch, once per record: `ui::memo_cache`); `None` when a column is
/// missing or the record is too short for three bins.
pub fn estimate(data: &DataSet, input: &str, output: &str) -> Option<Rc<FrequencyResponse>> {
    let (u, y) = (data.column(input)?, data.column(output)?);
    estimate_of(u, y, data.sample_period)
}

/// [`estimate`] of `y` against `u` sampled every `dt` s (a network's free
/// run against its input: `H = Pŷu/Puu`).
pub fn estimate_of(u: &[f64], y: &[f64], dt: f64) -> Option<Rc<FrequencyResponse>> {
    let est = FRFS.with(|c| {
        c.get_or(record_key(&[u, y], dt), || {
            with_analyzer(|an| frequency_response(an, u, y, dt, &WelchConfig::default()))
        })
    });
    (est.freqs.len() >= 3).then_some(est)
}

/// `(coherence, frequency response)` of `output` against the input of
/// `data`; `None` when the output is the input or a column is missing.
pub fn analysis_plots(data: &DataSet, output: &str, modes: &[f64]) -> Option<(LinePlot, LinePlot)> {
    let input = input_of(data, output)?;
    if input == output {
        return None;
    }
    let est = estimate(data, input, output)?;
    // Skip DC: the mean is removed per segment, so its bin is meaningless.
    let f = &est.freqs[1..];
    let markers: Vec<(f64, String)> = modes
        .iter()
        .enumerate()
        .map(|(i, f)| (*f, format!(" mode {}", i + 1)))
        .collect();
    let what = in_sentence(signal_label(output));
    let against = if input == "torque" {
        "torque".to_string()
    } else {
        input.to_string()
    };
    let coherence = LinePlot {
        title: format!(
            "Coherence of {what} with the {against} (Welch, {} segments)",
            est.segments
        ),
        x_label: "Frequency (Hz)".into(),
        y_label: "Coherence γ²".into(),
        lines: vec![Line::new(
            "",
            f.iter()
                .copied()
                .zip(est.coherence[1..].iter().copied())
                .collect(),
            PALETTE[0],
        )],
        y_range: Some((0.0, 1.05)),
        markers: markers.clone(),
        ..Default::default()
    };
    let lines = vec![Line::new(
        "estimate H = Pyu/Puu",
        f.iter()
            .zip(&est.h[1..])
            .map(|(f, h)| (*f, magnitude_db(h.norm())))
            .collect(),
        PALETTE[0],
    )];
    let frf = LinePlot {
        title: format!("Frequency response: {what} / {against} (magnitude)"),
        x_label: "Frequency (Hz)".into(),
        y_label: "|H| (dB)".into(),
        lines,
        markers,
        ..Default::default()
    };
    Some((coherence, frf))
}

/// The Results section's "Coherence" and "Frequency response" charts of
/// the chosen signal against the torque.
#[leptos::component]
pub fn AnalysisCharts(
    signal_name: leptos::prelude::RwSignal<String>,
    modes: leptos::prelude::Signal<Vec<f64>>,
) -> impl leptos::IntoView {
    use leptos::prelude::*;
    let state = expect_context::<crate::ui::state::AppState>();
    let plots = Memo::new(move |_| {
        let data = state.data.get()?;
        analysis_plots(&data, &signal_name.get(), &modes.get())
    });
    let coherence = Signal::derive(move || plots.get().map(|p| p.0));
    let frf = Signal::derive(move || plots.get().map(|p| p.1));
    view! {
        <div class="grid2">
            <div class="card"><crate::ui::chart::Chart label="Coherence" plot=coherence file="coherence"/></div>
            <div class="card"><crate::ui::chart::Chart label="Frequency response" plot=frf file="frequency-response" zoom=true/></div>
        </div>
    }
}

//! Data analysis plots shared by Results and Validation: the coherence and
//! the nonparametric frequency response of an output against the torque
//! (`engine::signal::frf`), with the analytic modes marked on simulated data
//! and, in Validation, a linear model's response and its 95 % band drawn
//! over the estimate.

use crate::engine::data::{DataSet, in_sentence, signal_label};
use crate::engine::ident::arx::ArxModel;
use crate::engine::ident::arx::frf::{arx_magnitude_se, arx_response};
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

/// `(coherence, frequency response)` of `output` against the input of
/// `data`; `None` when the output is the input or a column is missing.
/// `model`: a linear model and its coefficients' covariance, drawn over the
/// estimate with `±1.96 SE` where the covariance is known.
pub fn analysis_plots(
    data: &DataSet,
    output: &str,
    modes: &[f64],
    model: Option<(&ArxModel, Option<&[f64]>)>,
) -> Option<(LinePlot, LinePlot)> {
    let input = input_of(data, output)?;
    if input == output {
        return None;
    }
    let (u, y) = (data.column(input)?, data.column(output)?);
    let dt = data.sample_period;
    // Estimated once per record (ui::memo_cache).
    let est = FRFS.with(|c| {
        c.get_or(record_key(&[u, y], dt), || {
            with_analyzer(|an| frequency_response(an, u, y, dt, &WelchConfig::default()))
        })
    });
    if est.freqs.len() < 3 {
        return None;
    }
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
    let mut lines = vec![Line::new(
        "estimate H = Pyu/Puu",
        f.iter()
            .zip(&est.h[1..])
            .map(|(f, h)| (*f, magnitude_db(h.norm())))
            .collect(),
        PALETTE[0],
    )];
    if let Some((m, cov)) = model {
        let h = arx_response(m, f, dt);
        lines.push(Line::new(
            "model",
            f.iter()
                .zip(&h)
                .map(|(f, h)| (*f, magnitude_db(h.norm())))
                .collect(),
            PALETTE[1],
        ));
        if let Some(cov) = cov {
            let se = arx_magnitude_se(m, cov, f, dt);
            for (sign, label) in [(1.0, "model ± 1.96 SE"), (-1.0, "")] {
                lines.push(Line::new(
                    label,
                    f.iter()
                        .zip(&h)
                        .zip(&se)
                        .map(|((f, h), s)| (*f, h.norm() + sign * 1.96 * s))
                        .filter(|(_, v)| *v > 0.0)
                        .map(|(f, v)| (f, magnitude_db(v)))
                        .collect(),
                    PALETTE[3],
                ));
            }
        }
    }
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
        analysis_plots(&data, &signal_name.get(), &modes.get(), None)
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

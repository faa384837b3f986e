//! The polynomial NARX model's view in the NN section (issue 29): the
//! newest FROLS model's chosen terms as a table (term, parameter, error
//! reduction ratio, in the order FROLS chose them, with their ERR sum, the
//! explained fraction of the output's energy), the model as an equation,
//! and the information criterion per number of terms, the curve whose
//! minimum chose how many (none when the number was given).

use leptos::prelude::*;

use crate::engine::ident::{AnyModel, Method, ModelFile, PolyModel};
use crate::ui::chart::Chart;
use crate::ui::plot::{Line, LinePlot, PALETTE};
use crate::ui::state::AppState;

/// The newest polynomial model of the session (trained or imported).
fn newest(state: AppState) -> Option<PolyModel> {
    state.models.with(|models| {
        let m = models
            .iter()
            .filter(|m| m.method == Method::Frols)
            .max_by_key(|m| m.id)?;
        match ModelFile::from_json(&m.file_json).ok()?.model {
            AnyModel::Poly(p) => Some(p),
            _ => None,
        }
    })
}

/// The criterion against the number of terms, the chosen number marked.
fn curve(m: &PolyModel) -> Option<LinePlot> {
    let criterion = m.criterion?;
    let points: Vec<(f64, f64)> = m
        .curve
        .iter()
        .enumerate()
        .map(|(i, v)| ((i + 1) as f64, *v))
        .collect();
    let chosen = m.terms.len();
    Some(LinePlot {
        title: format!("{} per number of terms", criterion.label()),
        x_label: "Number of terms".into(),
        y_label: criterion.key().to_ascii_uppercase(),
        lines: vec![Line::new(
            criterion.key().to_ascii_uppercase(),
            points.clone(),
            PALETTE[0],
        )],
        dots: vec![Line::new("", points, PALETTE[0])],
        markers: vec![(chosen as f64, format!(" minimum: {chosen} terms "))],
        ..Default::default()
    })
}

/// The newest FROLS model's terms, equation and criterion curve.
#[component]
pub fn PolyView() -> impl IntoView {
    let state = expect_context::<AppState>();
    let model = Memo::new(move |_| newest(state));
    let plot = Signal::derive(move || model.with(|m| m.as_ref().and_then(curve)));
    move || {
        model.get().map(|m| {
            let explained: f64 = m.err.iter().sum();
            let rows = (0..m.terms.len())
                .map(|i| {
                    view! {
                        <tr>
                            <td>{i + 1}</td>
                            <td><code>{m.term_name(i)}</code></td>
                            <td>{format!("{:.6e}", m.theta[i])}</td>
                            <td>{format!("{:.6}", m.err[i])}</td>
                        </tr>
                    }
                })
                .collect_view();
            let has_curve = m.criterion.is_some();
            view! {
                <h3>"Polynomial NARX model"</h3>
                <p class="equation" aria-label="Model equation"><code>{m.equation()}</code></p>
                <table class="data poly-terms" aria-label="Polynomial NARX terms">
                    <thead><tr><th>"#"</th><th>"Term"</th><th>"Parameter"</th><th>"ERR"</th></tr></thead>
                    <tbody>{rows}</tbody>
                    <tfoot><tr><td></td><td colspan="2">"Σ ERR (explained fraction)"</td><td>{format!("{explained:.6}")}</td></tr></tfoot>
                </table>
                {has_curve.then(|| view! {
                    <Chart label="Criterion per number of terms" plot=plot file="frols-criterion" height=240/>
                })}
            }
        })
    }
}

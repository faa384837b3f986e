//! The text of the Validation section's figures of issue 27 ("Model
//! frequency response", "Error against horizon"), as plain data: notes, tables of text cells
//! and lists ([`Block`]), built here from the engine's figures and written
//! as HTML by one function ([`html`], set as a card's markup by
//! `ui::components::validation_figures`): as Leptos views, each kind of
//! element cost a view type of its own in the wasm. What a card says is
//! unit-tested natively; what is still being computed, or cannot be, is
//! said in a note: no card is left empty without a reason.

use crate::engine::validation::horizon::{DEFAULT_HORIZONS, HorizonRrse};
use crate::page::frame::html_escaped;

/// A table of text cells, its first column the rows' headers.
#[derive(Clone, Debug, PartialEq)]
pub struct TextTable {
    /// The table's accessible name.
    pub label: &'static str,
    pub caption: Option<String>,
    /// Column headers, the rows' header column first.
    pub head: Vec<String>,
    /// Per row its cells, its header first.
    pub rows: Vec<Vec<String>>,
}

/// One piece of a card's text.
#[derive(Clone, Debug, PartialEq)]
pub enum Block {
    /// A paragraph, with an accessible name when `label` is not empty.
    Note {
        label: &'static str,
        text: String,
    },
    Table(TextTable),
    /// A list under a heading, the list named by the heading.
    List {
        heading: &'static str,
        items: Vec<String>,
    },
}

/// The markup of `blocks`: a note is a `<p class="muted">` (named by
/// `aria-label` when it has a label), a table sits in a box that scrolls
/// sideways when it is wider than its card (its first column the rows'
/// headers), a list follows its heading as an `<h3>` and is named by it.
/// Every text is escaped.
pub fn html(blocks: &[Block]) -> String {
    let mut h = String::new();
    for b in blocks {
        match b {
            Block::Note { label, text } => {
                let named = if label.is_empty() {
                    String::new()
                } else {
                    format!(" aria-label=\"{}\"", html_escaped(label))
                };
                element(&mut h, "p", &format!(" class=\"muted\"{named}"), text);
            }
            Block::List { heading, items } => {
                element(&mut h, "h3", "", heading);
                h.push_str(&format!("<ul aria-label=\"{}\">", html_escaped(heading)));
                for item in items {
                    element(&mut h, "li", "", item);
                }
                h.push_str("</ul>");
            }
            Block::Table(t) => table_html(t, &mut h),
        }
    }
    h
}

/// `<tag attrs>text</tag>`, the text escaped.
fn element(h: &mut String, tag: &str, attrs: &str, text: &str) {
    h.push_str(&format!("<{tag}{attrs}>{}</{tag}>", html_escaped(text)));
}

fn table_html(t: &TextTable, h: &mut String) {
    let cell = element;
    h.push_str(&format!(
        "<div class=\"table-scroll\"><table class=\"data\" aria-label=\"{}\">",
        html_escaped(t.label)
    ));
    if let Some(c) = &t.caption {
        cell(h, "caption", " class=\"muted\"", c);
    }
    h.push_str("<thead><tr>");
    for c in &t.head {
        cell(h, "th", " scope=\"col\"", c);
    }
    h.push_str("</tr></thead><tbody>");
    for row in &t.rows {
        h.push_str("<tr>");
        for (i, c) in row.iter().enumerate() {
            if i == 0 {
                cell(h, "th", " scope=\"row\"", c);
            } else {
                cell(h, "td", "", c);
            }
        }
        h.push_str("</tr>");
    }
    h.push_str("</tbody></table></div>");
}

fn note(text: String) -> Block {
    Block::Note { label: "", text }
}

/// Coherence below which the estimate is shaded as unreliable.
pub const COHERENCE_BAND: f64 = 0.8;

/// "Coherence below 0.8 (shaded): 0.8–1.1 Hz, 8.8–14.1 Hz."
pub fn bands_text(shaded: &[(f64, f64)]) -> String {
    let list: Vec<String> = shaded
        .iter()
        .map(|(a, b)| format!("{a:.1}–{b:.1} Hz"))
        .collect();
    format!(
        "Coherence below {COHERENCE_BAND} (shaded): {}.",
        or_none(list)
    )
}

fn or_none(v: Vec<String>) -> String {
    if v.is_empty() {
        "none".to_string()
    } else {
        v.join(", ")
    }
}

/// What "Model frequency response" has to say.
#[derive(Clone, Debug, PartialEq)]
pub enum ResponseCard<'a> {
    /// No model trained yet.
    NoModel,
    /// Pieces still to compute.
    Computing(usize),
    /// The model `name` has none, and why.
    None { name: &'a str, why: &'a str },
    /// Drawn: the output's label in a sentence, the lines' labels after the
    /// estimate's, the low-coherence bands.
    Drawn {
        output: &'a str,
        lines: &'a [String],
        shaded: &'a [(f64, f64)],
    },
}

/// The card's notes: what it shows, its lines named, its low-coherence
/// bands (the charts' figures as text: a canvas is an image to a screen
/// reader).
pub fn response_blocks(r: ResponseCard) -> Vec<Block> {
    match r {
        ResponseCard::NoModel => vec![note(
            "No model yet: each model's frequency response over the estimate from its data appears here once one is trained.".into(),
        )],
        ResponseCard::Computing(pending) => vec![note(format!(
            "Computing the estimate and each model's response: {pending} to go…"
        ))],
        ResponseCard::None { name, why } => {
            vec![note(format!("No frequency response for {name}: {why}."))]
        }
        ResponseCard::Drawn {
            output,
            lines,
            shaded,
        } => vec![
            note(format!(
                "Every model of {output} on this data set over the data's estimate; a network has no transfer function, so its line is its free run's response (Pŷu/Puu). Shaded: coherence below {COHERENCE_BAND}, where the estimate is unreliable."
            )),
            Block::Note {
                label: "Model frequency response lines",
                text: format!("Lines: the estimate; {}.", lines.join("; ")),
            },
            Block::Note {
                label: "Low-coherence bands",
                text: bands_text(shaded),
            },
        ],
    }
}

/// "0.2523 (74.8 %)": an RRSE and its fit; small ones in exponent form.
pub fn rrse_fit(v: f64) -> String {
    let r = if v >= 0.01 {
        format!("{v:.4}")
    } else {
        format!("{v:.2e}")
    };
    format!("{r} ({:.1} %)", 100.0 * (1.0 - v))
}

/// "Error against horizon"'s values beside its chart: a row per model of
/// `curves` (every horizon in), or why there is none yet (`pending` parts
/// still to compute).
pub fn horizon_blocks(curves: &[(String, HorizonRrse)], pending: usize) -> Vec<Block> {
    if curves.is_empty() {
        return vec![note(if pending > 0 {
            format!("Computing each model's test error at every horizon: {pending} parts to go…")
        } else {
            "No model validated yet: each model's test error at every horizon appears here once it is trained on loaded data.".to_string()
        })];
    }
    let head = std::iter::once("Model".to_string())
        .chain(DEFAULT_HORIZONS.iter().map(|h| h.label()))
        .collect();
    let rows = curves
        .iter()
        .map(|(n, c)| {
            std::iter::once(n.clone())
                .chain(c.0.iter().map(|(_, v)| rrse_fit(*v)))
                .collect()
        })
        .collect();
    vec![Block::Table(TextTable {
        label: "Error against horizon values",
        caption: Some("Test RRSE (fit % = 100·(1 − RRSE)) per horizon".into()),
        head,
        rows,
    })]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::validation::horizon::Horizon;

    #[test]
    fn blocks_are_written_as_escaped_markup() {
        let b = vec![
            Block::Note {
                label: "Low-coherence bands",
                text: "a < b & c".into(),
            },
            note("plain".into()),
            Block::Table(TextTable {
                label: "T",
                caption: Some("cap".into()),
                head: vec!["Mode".into(), "\"x\"".into()],
                rows: vec![vec!["Mode 1".into(), "1.000".into()]],
            }),
            Block::List {
                heading: "Unexplained poles",
                items: vec!["LS: <none>".into()],
            },
        ];
        assert_eq!(
            html(&b),
            concat!(
                "<p class=\"muted\" aria-label=\"Low-coherence bands\">a &lt; b &amp; c</p>",
                "<p class=\"muted\">plain</p>",
                "<div class=\"table-scroll\"><table class=\"data\" aria-label=\"T\">",
                "<caption class=\"muted\">cap</caption>",
                "<thead><tr><th scope=\"col\">Mode</th><th scope=\"col\">&quot;x&quot;</th></tr></thead>",
                "<tbody><tr><th scope=\"row\">Mode 1</th><td>1.000</td></tr></tbody></table></div>",
                "<h3>Unexplained poles</h3><ul aria-label=\"Unexplained poles\"><li>LS: &lt;none&gt;</li></ul>"
            )
        );
    }

    #[test]
    fn every_empty_state_says_why() {
        for b in [
            horizon_blocks(&[], 0),
            horizon_blocks(&[], 5),
            response_blocks(ResponseCard::NoModel),
            response_blocks(ResponseCard::Computing(2)),
            response_blocks(ResponseCard::None {
                name: "LS",
                why: "no data to estimate it from",
            }),
        ] {
            let [Block::Note { text, .. }] = &b[..] else {
                panic!("{b:?}")
            };
            assert!(text.len() > 30, "{text}");
        }
        let [Block::Note { text, .. }] = &horizon_blocks(&[], 5)[..] else {
            panic!()
        };
        assert!(text.contains("5 parts to go"), "{text}");
    }

    #[test]
    fn horizon_values_name_every_horizon_and_the_fit() {
        let c = HorizonRrse(DEFAULT_HORIZONS.iter().map(|h| (*h, 0.25)).collect());
        let b = horizon_blocks(&[("LS 6".to_string(), c)], 0);
        let Block::Table(t) = &b[0] else { panic!() };
        assert_eq!(
            t.head,
            [
                "Model", "1 step", "2 steps", "5 steps", "10 steps", "20 steps", "50 steps",
                "free run"
            ]
        );
        assert_eq!(t.rows[0][1], "0.2500 (75.0 %)");
        assert_eq!(rrse_fit(0.00123), "1.23e-3 (99.9 %)");
        assert_eq!(Horizon::Free.label(), "free run");
    }

    #[test]
    fn response_notes_name_the_lines_and_the_bands() {
        let lines = vec!["GA 8".to_string(), "MLP (its free run)".to_string()];
        let b = response_blocks(ResponseCard::Drawn {
            output: "hub angle (rad)",
            lines: &lines,
            shaded: &[(0.8, 1.125), (8.8, 14.1)],
        });
        assert_eq!(
            b[1],
            Block::Note {
                label: "Model frequency response lines",
                text: "Lines: the estimate; GA 8; MLP (its free run).".into()
            }
        );
        assert_eq!(
            b[2],
            Block::Note {
                label: "Low-coherence bands",
                text: "Coherence below 0.8 (shaded): 0.8–1.1 Hz, 8.8–14.1 Hz.".into()
            }
        );
        assert_eq!(bands_text(&[]), "Coherence below 0.8 (shaded): none.");
    }
}

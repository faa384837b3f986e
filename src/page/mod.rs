//! What the page keeps and shares, apart from how it is drawn: one table
//! per section declaring each kept setting once (its key, its name in a
//! link, its first value: [`kept`] rows in [`nn`], [`ga`], [`control`],
//! [`sweep`], [`data`] (the NN and GA sections' data chooser) and [`view`]
//! (the views' own values), the Simulation form ([`simulation`])), the
//! URL query read from and written to those tables ([`query`]) and the
//! session document the page stores and exports ([`session`]), and how
//! large a chart's text is at the size it is shown ([`chart_size`]) and what
//! its text alternative says ([`chart_figures`]), and how much of the 3D
//! surface is drawn ([`surface_mesh`]). Plain Rust
//! over the engine, compiled on every target so it is unit-tested
//! natively; `ui` (the Leptos view) binds its fields to these rows and
//! writes no key or default of its own. The engine never imports `page`.

pub mod chart_figures;
pub mod chart_size;
pub mod control;
pub mod data;
pub mod figures;
pub mod frame;
pub mod ga;
pub mod kept;
pub mod nn;
pub mod query;
pub mod session;
pub mod simulation;
pub mod surface_mesh;
pub mod sweep;
pub mod view;

#[cfg(test)]
mod sources;

use kept::Kept;

/// The tables of the settings a link names, in the order a link lists
/// them.
pub static LINKED: [&[&Kept]; 6] = [
    &nn::DATA_ROWS,
    &nn::ROWS,
    &ga::DATA_ROWS,
    &ga::ROWS,
    &control::FIELD_ROWS,
    &sweep::ROWS,
];

/// Every table of kept settings.
pub static TABLES: [&[&Kept]; 8] = [
    &nn::DATA_ROWS,
    &nn::ROWS,
    &ga::DATA_ROWS,
    &ga::ROWS,
    &control::FIELD_ROWS,
    &control::CHOICE_ROWS,
    &sweep::ROWS,
    &view::ROWS,
];

#[cfg(test)]
mod tests {
    use super::*;
    use crate::page::kept::Kind;

    /// Every kept key once, and every first value readable as what it
    /// stands for (a number in range or empty, a choice's key, JSON).
    #[test]
    fn every_row_is_kept_once_with_a_readable_first_value() {
        let mut keys = std::collections::BTreeSet::new();
        for kept in TABLES.iter().flat_map(|t| t.iter()) {
            assert!(keys.insert(kept.kept_key()), "{} twice", kept.kept_key());
            if let Some(second) = kept.second_key() {
                assert!(keys.insert(second.clone()), "{second} twice");
            }
            let first = kept.first_text();
            if let Some(s) = kept.setting() {
                if first.is_empty() {
                    assert!(kept.optional(), "{}", kept.kept_key());
                } else {
                    assert_eq!(s.parse(&first).ok(), Some(s.default), "{}", kept.kept_key());
                }
            } else if !matches!(kept.kind, Kind::Text(_)) {
                let v: Result<serde_json::Value, _> = serde_json::from_str(&first);
                assert!(v.is_ok(), "{}: {first}", kept.kept_key());
            }
            if matches!(kept.kind, Kind::Json(_)) {
                assert_eq!(kept.link_name(), None, "a view's value is in no link");
            }
        }
        // The linked rows are kept rows.
        for kept in LINKED.iter().flat_map(|t| t.iter()) {
            assert!(keys.contains(&kept.kept_key()));
        }
    }
}

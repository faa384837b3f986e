//! The FROLS settings table ([`FROLS_FIELDS`]: key = the `flexarm identify`
//! option, label = the page's field) and their text as a [`FrolsConfig`]
//! ([`frols_from_text`]), for the page and the CLI alike, in the one
//! wording of `Setting::parse`.

use super::{Criterion, FrolsConfig, MAX_DEGREE, MAX_TERMS, TermCount};
use crate::engine::core::settings::{Setting, SettingError, collect, row, value};
use crate::engine::model::Lags;

/// Degree, number of terms (0: the criterion chooses) and the most terms
/// the criterion may choose.
pub const FROLS_FIELDS: &[Setting] = &[
    row(
        "degree",
        "Polynomial degree",
        "",
        1.0,
        MAX_DEGREE as f64,
        true,
        2.0,
        "degree of the candidate monomials in the lagged values",
    ),
    row(
        "terms",
        "Number of terms",
        "",
        0.0,
        MAX_TERMS as f64,
        true,
        0.0,
        "terms to choose; 0 = the information criterion chooses",
    ),
    row(
        "max-terms",
        "Most terms",
        "",
        1.0,
        MAX_TERMS as f64,
        true,
        20.0,
        "most terms the criterion may choose (its curve's length)",
    ),
];

/// The FROLS configuration of these texts (`text(key)`, `None` = the
/// row's default) with `lags` and the criterion used when `terms` is 0.
pub fn frols_from_text(
    text: &dyn Fn(&str) -> Option<String>,
    lags: Lags,
    criterion: Criterion,
) -> Result<FrolsConfig, Vec<SettingError>> {
    let mut errors = Vec::new();
    let mut get = |k| value(FROLS_FIELDS, k, text, &mut errors);
    let degree = get("degree") as usize;
    let terms = get("terms") as usize;
    let max = get("max-terms") as usize;
    let terms = if terms == 0 {
        TermCount::Criterion { criterion, max }
    } else {
        TermCount::Fixed(terms)
    };
    collect(
        FrolsConfig {
            lags,
            degree,
            terms,
        },
        errors,
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::core::settings::given;

    #[test]
    fn texts_become_a_config_or_refusals() {
        let lags = Lags::new(2, 2, 1);
        let c = frols_from_text(&given(&[]), lags, Criterion::Bic).unwrap();
        assert_eq!(c.degree, 2);
        assert_eq!(
            c.terms,
            TermCount::Criterion {
                criterion: Criterion::Bic,
                max: 20
            }
        );
        let c = frols_from_text(
            &given(&[("terms", "5"), ("degree", "3")]),
            lags,
            Criterion::Aic,
        )
        .unwrap();
        assert_eq!((c.degree, c.terms), (3, TermCount::Fixed(5)));
        let e = frols_from_text(
            &given(&[("degree", "4"), ("max-terms", "0")]),
            lags,
            Criterion::Aic,
        )
        .unwrap_err();
        assert_eq!(
            e[0].to_string(),
            "polynomial degree must be a whole number in 1..=3, got '4'"
        );
        assert_eq!(
            e[1].to_string(),
            "most terms must be a whole number in 1..=100, got '0'"
        );
    }
}

//! The one way text becomes an MLP or RBF configuration ([`mlp_from_text`],
//! [`rbf_from_text`]): the page's NN section and `flexarm identify` both
//! call these, with the text of each field or option by its key, so they
//! accept and refuse alike, in the one wording of the rows of
//! `ident::settings`. Choices (activations, trainer, …) come in a base
//! configuration; numbers not given take their row's default.

use crate::engine::core::settings::SettingError;
use crate::engine::ident::rbf::RbfConfig;
use crate::engine::ident::settings::{
    MLP_FIELDS, RBF_FIELDS, collect, hidden_from_text, lags_from_text, value,
};
use crate::engine::ident::train::MlpConfig;

/// The MLP configuration of these texts (`hidden` as "5" or "8,8", the
/// lags, [`MLP_FIELDS`]); what is not given keeps `base` (the choices:
/// activations, trainer, init, selection, training) or the row's default.
/// The activations are `base`'s first one for every layer unless `base`
/// gives one per layer.
pub fn mlp_from_text(
    text: &dyn Fn(&str) -> Option<String>,
    base: &MlpConfig,
) -> Result<MlpConfig, Vec<SettingError>> {
    let lags = lags_from_text(text);
    let mut errors = lags.as_ref().err().cloned().unwrap_or_default();
    let hidden = match text("hidden") {
        None => Ok(base.hidden.clone()),
        Some(t) => hidden_from_text(&t),
    }
    .unwrap_or_else(|e| {
        errors.push(e);
        base.hidden.clone()
    });
    let mut get = |k| value(MLP_FIELDS, k, text, &mut errors);
    let activations = if base.activations.len() == hidden.len() {
        base.activations.clone()
    } else {
        vec![base.activations.first().copied().unwrap_or_default(); hidden.len()]
    };
    let cfg = MlpConfig {
        lags: lags.unwrap_or(base.lags),
        hidden,
        activations,
        starts: get("starts") as usize,
        epochs: get("epochs") as usize,
        free_run_epochs: get("free-run-epochs") as usize,
        max_fail: get("max-fail") as usize,
        learning_rate: get("learning-rate"),
        seed: get("seed") as u64,
        ..base.clone()
    };
    collect(cfg, errors)
}

/// The RBF configuration of these texts (the lags, [`RBF_FIELDS`]); the
/// centre selection and the linear terms come from `base`.
pub fn rbf_from_text(
    text: &dyn Fn(&str) -> Option<String>,
    base: &RbfConfig,
) -> Result<RbfConfig, Vec<SettingError>> {
    let lags = lags_from_text(text);
    let mut errors = lags.as_ref().err().cloned().unwrap_or_default();
    let mut get = |k| value(RBF_FIELDS, k, text, &mut errors);
    let cfg = RbfConfig {
        lags: lags.unwrap_or(base.lags),
        centres: get("centres") as usize,
        width: get("width"),
        seed: get("seed") as u64,
        ..base.clone()
    };
    collect(cfg, errors)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::core::settings::given;
    use crate::engine::ident::settings::NEURONS;

    #[test]
    fn defaults_are_the_configs_defaults() {
        let none = |_: &str| None;
        assert_eq!(
            mlp_from_text(&none, &MlpConfig::default()),
            Ok(MlpConfig::default())
        );
        assert_eq!(
            rbf_from_text(&none, &RbfConfig::default()),
            Ok(RbfConfig::default())
        );
        let d = MlpConfig::default();
        assert_eq!(NEURONS[0].default, d.hidden[0] as f64);
        assert_eq!(lags_from_text(&none), Ok(d.lags));
        assert_eq!(lags_from_text(&none), Ok(RbfConfig::default().lags));
    }

    #[test]
    fn refusals_name_the_setting() {
        let e = mlp_from_text(
            &given(&[
                ("hidden", "5,300"),
                ("epochs", "0"),
                ("ny", "0"),
                ("nu", "0"),
            ]),
            &MlpConfig::default(),
        )
        .unwrap_err();
        let msgs: Vec<(&str, &str)> = e.iter().map(|e| (e.key, e.message.as_str())).collect();
        assert_eq!(
            msgs,
            [
                (
                    "nu",
                    "output lags ny and input lags nu are both 0: the model needs at least one lagged output or input (ny + nu ≥ 1)"
                ),
                (
                    "hidden",
                    "neurons in hidden layer 2 must be a whole number in 1..=256, got '300'"
                ),
                (
                    "epochs",
                    "epochs must be a whole number in 1..=1e6, got '0'"
                ),
            ]
        );
        let cfg = mlp_from_text(&given(&[("hidden", "8,6")]), &MlpConfig::default()).unwrap();
        assert_eq!((cfg.hidden, cfg.activations.len()), (vec![8, 6], 2));
        let e = rbf_from_text(
            &given(&[("centres", "501"), ("width", "-1")]),
            &RbfConfig::default(),
        )
        .unwrap_err();
        assert_eq!(
            e[0].message,
            "centres must be a whole number in 1..=500, got '501'"
        );
        assert_eq!(
            e[1].message,
            "width (0 = auto) (normalised units) must be a number in 0..=1e6, got '-1'"
        );
    }
}

//! The one way text becomes a controller configuration
//! ([`control_from_text`]): the page's Control section and `flexarm control`
//! both call it, with the text of each field or option by its key in
//! [`CONTROL_FIELDS`], so they accept and refuse alike, in the one wording
//! of `engine::core::settings`. Choices (reference, shaper, end feedback) and the
//! record period come in a base configuration; numbers not given take their
//! row's default.

use super::{CONTROL_FIELDS, ControlConfig};
use crate::engine::core::settings::{SettingError, collect, value};

/// The numeric settings a form sets, in form order: every row but the
/// record period, which is the simulation's on the command line and not on
/// the page.
pub const FORM_KEYS: [&str; 10] = [
    "kp",
    "kd",
    "target",
    "move-time",
    "control-period",
    "torque-limit",
    "shaper-frequency",
    "shaper-damping",
    "end-gain",
    "settle-window",
];

/// The controller configuration of these texts. `shaper-frequency` is
/// optional: not given keeps `base`'s, blank means the analytic default
/// (the page's empty field). Every refusal is returned, one per field.
pub fn control_from_text(
    text: &dyn Fn(&str) -> Option<String>,
    base: &ControlConfig,
) -> Result<ControlConfig, Vec<SettingError>> {
    let mut errors = Vec::new();
    let mut get = |k| value(CONTROL_FIELDS, k, text, &mut errors);
    let mut cfg = ControlConfig {
        kp: get("kp"),
        kd: get("kd"),
        target: get("target"),
        move_time: get("move-time"),
        control_period: get("control-period"),
        torque_limit: get("torque-limit"),
        shaper_damping: get("shaper-damping"),
        end_gain: get("end-gain"),
        settle_window: get("settle-window"),
        ..base.clone()
    };
    match text("shaper-frequency") {
        None => {}
        Some(t) if t.trim().is_empty() => cfg.shaper_frequency = None,
        Some(_) => {
            cfg.shaper_frequency =
                Some(value(CONTROL_FIELDS, "shaper-frequency", text, &mut errors))
        }
    }
    collect(cfg, errors)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::core::settings::given;

    #[test]
    fn nothing_given_is_the_base() {
        let base = ControlConfig {
            shaper_frequency: Some(2.0),
            ..ControlConfig::default()
        };
        assert_eq!(control_from_text(&given(&[]), &base), Ok(base));
    }

    #[test]
    fn every_number_is_read_by_its_key() {
        let cfg = control_from_text(
            &given(&[
                ("kp", "12"),
                ("kd", "-0.5"),
                ("target", "1.5"),
                ("move-time", "0.75"),
                ("control-period", "0.002"),
                ("torque-limit", "3"),
                ("shaper-frequency", " 2.5 "),
                ("shaper-damping", "0.05"),
                ("end-gain", "4"),
                ("settle-window", "0.25"),
            ]),
            &ControlConfig::default(),
        )
        .unwrap();
        assert_eq!(
            cfg,
            ControlConfig {
                kp: 12.0,
                kd: -0.5,
                target: 1.5,
                move_time: 0.75,
                control_period: 0.002,
                torque_limit: 3.0,
                shaper_frequency: Some(2.5),
                shaper_damping: 0.05,
                end_gain: 4.0,
                settle_window: 0.25,
                ..ControlConfig::default()
            }
        );
    }

    #[test]
    fn a_blank_shaper_frequency_is_the_analytic_default() {
        let base = ControlConfig {
            shaper_frequency: Some(2.0),
            ..ControlConfig::default()
        };
        let cfg = control_from_text(&given(&[("shaper-frequency", "  ")]), &base).unwrap();
        assert_eq!(cfg.shaper_frequency, None);
    }

    #[test]
    fn every_refusal_is_returned_with_its_key() {
        let errors = control_from_text(
            &given(&[("kp", "-1"), ("shaper-frequency", "abc"), ("kd", "0.1")]),
            &ControlConfig::default(),
        )
        .unwrap_err();
        let keys: Vec<_> = errors.iter().map(|e| e.key).collect();
        assert_eq!(keys, ["kp", "shaper-frequency"]);
        assert_eq!(
            errors[0].message,
            "kp (N·m/rad) must be a number in 0..=10000, got '-1'"
        );
    }

    #[test]
    fn the_form_keys_are_rows_of_the_table() {
        for k in FORM_KEYS {
            assert!(CONTROL_FIELDS.iter().any(|f| f.key == k), "{k}");
        }
        assert!(!FORM_KEYS.contains(&"sample-period"));
    }
}

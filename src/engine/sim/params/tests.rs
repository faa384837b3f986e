//! Unit tests of the settings table: defaults, round trips, every refusal's wording.

use super::*;
use std::collections::HashMap;

fn from(pairs: &[(&str, &str)]) -> Result<Setup, Vec<FieldError>> {
    let map: HashMap<String, String> = pairs
        .iter()
        .map(|(k, v)| (k.to_string(), v.to_string()))
        .collect();
    Setup::from_text(|k| map.get(k).cloned(), ExcitationKind::Prbs)
}

#[test]
fn defaults_are_the_sheffield_preset() {
    let s = from(&[]).unwrap();
    assert_eq!(s, Setup::default());
    assert_eq!(s.arm, ArmParams::sheffield());
    for f in FIELDS {
        assert_eq!(s.value(f.key), Some(f.default), "{}", f.key);
        assert!(f.min <= f.default && f.default <= f.max, "{}", f.key);
    }
}

#[test]
fn round_trip_through_value() {
    let s = from(&[
        ("length", "0.8"),
        ("payload", "0.02"),
        ("segments", "40"),
        ("seed", "7"),
    ])
    .unwrap();
    let again =
        Setup::from_text(|k| s.value(k).map(|v| v.to_string()), ExcitationKind::Prbs).unwrap();
    assert_eq!(s, again);
    assert_eq!(s.arm.length, 0.8);
    assert_eq!(s.sim.segments, 40);
    assert_eq!(s.excitation.seed, 7);
}

#[test]
fn per_field_messages() {
    let e = from(&[("length", "abc")]).unwrap_err();
    assert_eq!(e.len(), 1);
    assert_eq!(e[0].key, "length");
    assert_eq!(
        e[0].to_string(),
        "length (m) must be a number in 0.05..=5, got 'abc'"
    );
    let e = from(&[("segments", "3.5")]).unwrap_err();
    assert_eq!(
        e[0].to_string(),
        "segments must be a whole number in 4..=200, got '3.5'"
    );
    let e = from(&[("youngs-modulus", "inf"), ("payload", "NaN")]).unwrap_err();
    assert_eq!(
        e[0].to_string(),
        "payload (kg) must be a number in 0..=10, got 'NaN'"
    );
    assert_eq!(
        e[1].to_string(),
        "young's modulus (Pa) must be a number in 1e6..=1e12, got 'inf'"
    );
    let e = from(&[("pulse-width", "")]).unwrap_err();
    assert_eq!(
        e[0].to_string(),
        "pulse width (s) must be a number in 1e-4..=10, got ''"
    );
}

#[test]
fn stability_bound_with_damping() {
    let e = from(&[("damping", "0.5")]).unwrap_err();
    assert_eq!(e.len(), 1);
    assert_eq!(e[0].key, "stability");
    let limit = arm::stability_limit(&ArmParams {
        damping: 0.5,
        ..ArmParams::sheffield()
    });
    assert!(e[0].message.contains(&format!("{limit:.6}")), "{}", e[0]);
    assert!(from(&[("damping", "0.5"), ("stability", &format!("{limit}"))]).is_ok());
}

#[test]
fn hub_row_limit_and_sample_period() {
    let e = from(&[("hub-inertia", "1e-6")]).unwrap_err();
    assert_eq!(e[0].key, "hub-inertia");
    assert!(
        e[0].message
            .starts_with("hub inertia (kg·m²) must be 0 or at least"),
        "{}",
        e[0]
    );
    assert!(from(&[("hub-inertia", "0")]).is_ok());
    let e = from(&[("sample-period", "1e-4")]).unwrap_err();
    assert_eq!(e[0].key, "sample-period");
    assert!(e[0].message.contains("FD step 2.4"), "{}", e[0]);
    assert!(from(&[("sample-period", "0")]).is_ok());
}

#[test]
fn hub_fields_messages_and_the_bare_pin() {
    let e = from(&[("coulomb-friction", "-0.1")]).unwrap_err();
    assert_eq!(
        e[0].to_string(),
        "coulomb friction (N·m) must be a number in 0..=10, got '-0.1'"
    );
    let e = from(&[("viscous-friction", "x")]).unwrap_err();
    assert_eq!(
        e[0].to_string(),
        "viscous friction (N·m·s) must be a number in 0..=10, got 'x'"
    );
    let e = from(&[("motor-torque-limit", "101")]).unwrap_err();
    assert_eq!(
        e[0].to_string(),
        "motor torque limit (N·m) must be a number in 0..=100, got '101'"
    );
    let e = from(&[("dead-zone", "NaN")]).unwrap_err();
    assert_eq!(
        e[0].to_string(),
        "dead zone (N·m) must be a number in 0..=10, got 'NaN'"
    );
    let e = from(&[("hub-inertia", "0"), ("viscous-friction", "0.01")]).unwrap_err();
    assert_eq!(e.len(), 1);
    assert_eq!(e[0].key, "viscous-friction");
    assert_eq!(
        e[0].to_string(),
        "viscous friction (N·m·s) must be 0 with hub inertia 0 (a bare pin has no hub for friction to act on), got 0.01"
    );
    // A pin may have a drive; the values reach the setup and back.
    let s = from(&[
        ("hub-inertia", "0"),
        ("motor-torque-limit", "0.02"),
        ("dead-zone", "0.001"),
    ])
    .unwrap();
    assert_eq!(s.hub.torque_limit, 0.02);
    assert_eq!(s.value("dead-zone"), Some(0.001));
    // Off by default: the JSON of a linear setup carries no hub.
    let json = serde_json::to_string(&Setup::default()).unwrap();
    assert!(!json.contains("hub\""), "{json}");
    let with: Setup = serde_json::from_str(&serde_json::to_string(&s).unwrap()).unwrap();
    assert_eq!(with, s);
}

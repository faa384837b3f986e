//! The arm presets (`--preset` on the command line, the Simulation form's
//! preset): the Sheffield rig of docs/physics.md §6, linear, and the same
//! rig with hub friction and drive limits (docs/physics.md §7). A preset
//! only changes the defaults of fields: any field given explicitly wins.
//!
//! The friction preset's values are **illustrative**, not measured on the
//! Sheffield rig: chosen against the default excitation (amplitude 0.05
//! N·m) so every nonlinearity shows in the default data: Coulomb friction
//! a fifth of the amplitude (the hub sticks under the PRBS's smaller
//! levels), a viscous term that slows the hub by a few per cent, a dead
//! zone a twelfth of the amplitude and a torque limit below the largest
//! level (the ±A level saturates).

use crate::engine::core::choice::choice;

choice! {
    /// Which arm the fields default to.
    #[derive(Default)]
    pub enum Preset: "preset" {
        /// The Sheffield aluminium rig, linear (every hub nonlinearity off).
        #[default]
        Sheffield = "sheffield" => "Sheffield arm",
        /// The Sheffield rig with hub friction, a dead zone and a torque
        /// limit (illustrative values).
        SheffieldFriction = "sheffield-friction" => "Sheffield arm with hub friction",
    }
}

/// The friction preset's field texts (illustrative, module docs).
const FRICTION: [(&str, &str); 4] = [
    ("coulomb-friction", "0.01"),
    ("viscous-friction", "0.002"),
    ("motor-torque-limit", "0.04"),
    ("dead-zone", "0.004"),
];

impl Preset {
    /// The preset's text for the field `key` where it differs from the
    /// field's own default (`params::FIELDS`), else `None`.
    pub fn text(self, key: &str) -> Option<&'static str> {
        match self {
            Preset::Sheffield => None,
            Preset::SheffieldFriction => FRICTION.iter().find(|(k, _)| *k == key).map(|(_, v)| *v),
        }
    }

    /// The fields this preset sets, with their texts.
    pub fn fields(self) -> &'static [(&'static str, &'static str)] {
        match self {
            Preset::Sheffield => &[],
            Preset::SheffieldFriction => &FRICTION,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::signal::ExcitationKind;
    use crate::engine::sim::params::{Setup, field};

    #[test]
    fn the_friction_preset_is_the_sheffield_arm_with_a_hub() {
        let plain = Setup::from_text(
            |k| Preset::Sheffield.text(k).map(String::from),
            ExcitationKind::Prbs,
        )
        .unwrap();
        assert_eq!(plain, Setup::default());
        let p = Preset::SheffieldFriction;
        let s = Setup::from_text(|k| p.text(k).map(String::from), ExcitationKind::Prbs).unwrap();
        assert_eq!(
            (s.arm, s.sim, s.excitation),
            (plain.arm, plain.sim, plain.excitation)
        );
        assert_eq!(s.hub.coulomb_friction, 0.01);
        assert_eq!(s.hub.viscous_friction, 0.002);
        assert_eq!(s.hub.torque_limit, 0.04);
        assert_eq!(s.hub.dead_zone, 0.004);
        for (key, text) in p.fields() {
            let f = field(key).expect("a field");
            assert!(
                f.parse(text).is_ok() && f.parse(text).ok() != Some(f.default),
                "{key}"
            );
        }
        assert_eq!("sheffield-friction".parse::<Preset>(), Ok(p));
        assert!("friction".parse::<Preset>().is_err());
    }
}

//! The kept settings of the page's views, in no link: the Simulation
//! section's plotted output and live switch, the Results section's signal,
//! scale, 3D view and animation, the Validation section's prediction and
//! horizon. Kept as `simulation.*`, `results.*`, `validation.*`.

use super::kept::{Kept, Section, choice, json, number, text, unlinked};
use crate::engine::core::settings::{Setting, row as setting};
use crate::engine::signal::spectrum::Scale;

crate::engine::core::choice::choice! {
    /// Colour maps of the Results section's 3D surface.
    #[derive(Default)]
    pub enum ColourMap: "colour map" {
        #[default]
        Viridis = "Viridis" => "Viridis",
        Cividis = "Cividis" => "Cividis",
        Grey = "Grey" => "Grey",
    }
}

crate::engine::core::choice::choice! {
    /// What the Validation section's plots predict; the keys are the names
    /// the page's sessions have always kept.
    pub enum Prediction: "prediction" {
        Mpo = "Mpo" => "Model predicted output (MPO)",
        Osa = "Osa" => "One-step-ahead (OSA)",
        /// k steps ahead, k = the "Horizon (samples)" field.
        KStep = "KStep" => "k steps ahead",
    }
}

pub static SIMULATION: Section = Section {
    key: "simulation",
    prefix: "",
};
pub static RESULTS: Section = Section {
    key: "results",
    prefix: "",
};
pub static VALIDATION: Section = Section {
    key: "validation",
    prefix: "",
};

/// The Simulation section's plotted output: the index of a simulated
/// column (5: end deflection).
pub static OUTPUT: Kept = json(&SIMULATION, "output", &"5");
/// The Simulation section's live switch.
pub static LIVE: Kept = json(&SIMULATION, "live", &"false");

/// The Results section's signal, by column name.
pub static SIGNAL: Kept = json(&RESULTS, "signal", &"\"end_deflection\"");
pub static SCALE: Kept = unlinked(choice(
    &RESULTS,
    "scale",
    "scale",
    &Scale::CHOICES,
    Scale::Decibel.key(),
));
/// The 3D view's angles, degrees.
pub static AZIMUTH: Kept = json(&RESULTS, "3d.azimuth", &"35.0");
pub static ELEVATION: Kept = json(&RESULTS, "3d.elevation", &"25.0");
pub static COLOURS: Kept = unlinked(choice(
    &RESULTS,
    "3d.colours",
    "colours",
    &ColourMap::CHOICES,
    ColourMap::Viridis.key(),
));
/// Whether the 3D view shows the elastic deflection w(x, t) (or y(x, t)).
pub static ELASTIC: Kept = json(&RESULTS, "3d.elastic", &"false");
/// The 3D view's time range, s, as typed (empty "to": the end).
pub static SURFACE_FROM: Kept = unlinked(text(&RESULTS, "3d.from", &"0"));
pub static SURFACE_TO: Kept = unlinked(text(&RESULTS, "3d.to", &""));
/// The animation's speed (a fraction of real time) and magnification.
pub static SPEED: Kept = json(&RESULTS, "animation.speed", &"0.25");
pub static MAGNIFY: Kept = json(&RESULTS, "animation.magnify", &"10.0");

/// The horizon `k` of `model::predict::k_step_ahead` as the
/// Validation section sets it.
pub const HORIZON_ROW: Setting = setting(
    "horizon",
    "Horizon",
    "samples",
    1.0,
    1000.0,
    true,
    10.0,
    "steps ahead of the k-step prediction",
);

pub static PREDICTION: Kept = unlinked(choice(
    &VALIDATION,
    "prediction",
    "prediction",
    &Prediction::CHOICES,
    Prediction::Mpo.key(),
));
pub static HORIZON: Kept = unlinked(number(&VALIDATION, "horizon", &HORIZON_ROW));

/// Every row of the views.
pub static ROWS: [&Kept; 14] = [
    &OUTPUT,
    &LIVE,
    &SIGNAL,
    &SCALE,
    &AZIMUTH,
    &ELEVATION,
    &COLOURS,
    &ELASTIC,
    &SURFACE_FROM,
    &SURFACE_TO,
    &SPEED,
    &MAGNIFY,
    &PREDICTION,
    &HORIZON,
];

/// A CSS hex colour (`#rgb` or `#rrggbb`, spaces around it allowed) as its
/// red, green and blue bytes: how the charts read style.css's `--chart-*`
/// properties (a custom property's computed value is the text written).
pub fn hex_colour(text: &str) -> Option<(u8, u8, u8)> {
    let hex = text.trim().strip_prefix('#')?;
    if !hex.bytes().all(|b| b.is_ascii_hexdigit()) {
        return None;
    }
    let digit = |i: usize| u8::from_str_radix(&hex[i..i + 1], 16).ok();
    let byte = |i: usize| u8::from_str_radix(&hex[i..i + 2], 16).ok();
    match hex.len() {
        // #abc is #aabbcc.
        3 => Some((digit(0)? * 17, digit(1)? * 17, digit(2)? * 17)),
        6 => Some((byte(0)?, byte(2)?, byte(4)?)),
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::hex_colour;

    #[test]
    fn hex_colours_read_as_css_writes_them() {
        assert_eq!(hex_colour(" #121a21"), Some((0x12, 0x1a, 0x21)));
        assert_eq!(hex_colour("#FFF"), Some((255, 255, 255)));
        assert_eq!(hex_colour("#0a0"), Some((0, 0xaa, 0)));
        for bad in [
            "",
            "#",
            "121a21",
            "#12345",
            "#12g",
            "#1234567",
            "rgb(1, 2, 3)",
            "#é12",
        ] {
            assert_eq!(hex_colour(bad), None, "{bad}");
        }
    }
}

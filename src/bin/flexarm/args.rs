//! Option groups shared by the `flexarm` subcommands: ARM, SIM and
//! EXCITATION of docs/interfaces.md. Every option is taken as raw text and
//! validated by `engine::sim::params` (the same code as the page), so a bad
//! value gets the page's message, prefixed with the option name. Help texts
//! come from `params::FIELDS`: unit, valid range and default.

use flexarm::engine::core::settings::Setting;
use flexarm::engine::signal::ExcitationKind;
use flexarm::engine::sim::arm::ArmParams;
use flexarm::engine::sim::params::{self, FieldError, Setup};
use flexarm::engine::sim::preset::Preset;

/// "Beam length from the hub axis to the tip [m, 0.05..=5, default 0.96]".
fn help(key: &str) -> String {
    help_of(params::field(key).expect("known key"))
}

/// The help of a table row: its help text capitalised, then unit, valid
/// range and default in brackets.
pub fn help_of(f: &Setting) -> String {
    let mut h = String::new();
    let mut chars = f.help.chars();
    if let Some(c) = chars.next() {
        h.extend(c.to_uppercase());
        h.push_str(chars.as_str());
    }
    let unit = if f.unit.is_empty() {
        String::new()
    } else {
        format!("{}, ", f.unit)
    };
    format!("{h} [{unit}{}, default {}]", f.range(), f.default_text())
}

/// ARM options.
#[derive(clap::Args, Debug, Clone, Default)]
#[command(next_help_heading = "Arm")]
pub struct ArmArgs {
    #[arg(long, value_name = "M", allow_hyphen_values = true, help = help("length"))]
    pub length: Option<String>,
    #[arg(long, value_name = "M", allow_hyphen_values = true, help = help("width"))]
    pub width: Option<String>,
    #[arg(long, value_name = "M", allow_hyphen_values = true, help = help("thickness"))]
    pub thickness: Option<String>,
    #[arg(long = "hub-inertia", value_name = "KG_M2", allow_hyphen_values = true, help = help("hub-inertia"))]
    pub hub_inertia: Option<String>,
    #[arg(long, value_name = "KG", allow_hyphen_values = true, help = help("payload"))]
    pub payload: Option<String>,
    #[arg(long, value_name = "N_S", allow_hyphen_values = true, help = help("damping"))]
    pub damping: Option<String>,
    #[arg(long = "youngs-modulus", value_name = "PA", allow_hyphen_values = true, help = help("youngs-modulus"))]
    pub youngs_modulus: Option<String>,
    #[arg(long, value_name = "KG_M3", allow_hyphen_values = true, help = help("density"))]
    pub density: Option<String>,
    /// The arm the other options default to: sheffield (linear), sheffield-friction (with hub friction, dead zone and torque limit; illustrative values) [default sheffield]
    #[arg(long, value_name = "PRESET", allow_hyphen_values = true)]
    pub preset: Option<String>,
    #[arg(long = "coulomb-friction", value_name = "N_M", allow_hyphen_values = true, help = help("coulomb-friction"))]
    pub coulomb_friction: Option<String>,
    #[arg(long = "viscous-friction", value_name = "N_M_S", allow_hyphen_values = true, help = help("viscous-friction"))]
    pub viscous_friction: Option<String>,
    #[arg(long = "motor-torque-limit", value_name = "N_M", allow_hyphen_values = true, help = help("motor-torque-limit"))]
    pub motor_torque_limit: Option<String>,
    #[arg(long = "dead-zone", value_name = "N_M", allow_hyphen_values = true, help = help("dead-zone"))]
    pub dead_zone: Option<String>,
}

/// SIM options.
#[derive(clap::Args, Debug, Clone, Default)]
#[command(next_help_heading = "Simulation")]
pub struct SimArgs {
    #[arg(long, value_name = "S", allow_hyphen_values = true, help = help("duration"))]
    pub duration: Option<String>,
    #[arg(long, value_name = "N", allow_hyphen_values = true, help = help("segments"))]
    pub segments: Option<String>,
    #[arg(long, value_name = "LAMBDA", allow_hyphen_values = true, help = help("stability"))]
    pub stability: Option<String>,
    #[arg(long = "sample-period", value_name = "S", allow_hyphen_values = true, help = help("sample-period"))]
    pub sample_period: Option<String>,
}

/// EXCITATION options.
#[derive(clap::Args, Debug, Clone, Default)]
#[command(next_help_heading = "Excitation")]
pub struct ExcitationArgs {
    /// Hub torque signal: prbs (composite PRBS), random, bang-bang, chirp
    /// (linear), log-chirp, multisine (Schroeder phases) [default prbs]
    #[arg(long, value_name = "KIND", allow_hyphen_values = true)]
    pub excitation: Option<String>,
    #[arg(long, value_name = "N_M", allow_hyphen_values = true, help = help("amplitude"))]
    pub amplitude: Option<String>,
    #[arg(long = "pulse-width", value_name = "S", allow_hyphen_values = true, help = help("pulse-width"))]
    pub pulse_width: Option<String>,
    #[arg(long, value_name = "N", allow_hyphen_values = true, help = help("seed"))]
    pub seed: Option<String>,
    #[arg(long = "freq-low", value_name = "HZ", allow_hyphen_values = true, help = help("freq-low"))]
    pub freq_low: Option<String>,
    #[arg(long = "freq-high", value_name = "HZ", allow_hyphen_values = true, help = help("freq-high"))]
    pub freq_high: Option<String>,
    #[arg(long, value_name = "K", allow_hyphen_values = true, help = help("lines"))]
    pub lines: Option<String>,
    #[arg(long, value_name = "N", allow_hyphen_values = true, help = help("periods"))]
    pub periods: Option<String>,
}

impl ArmArgs {
    fn text(&self, key: &str) -> Option<String> {
        match key {
            "length" => self.length.clone(),
            "width" => self.width.clone(),
            "thickness" => self.thickness.clone(),
            "hub-inertia" => self.hub_inertia.clone(),
            "payload" => self.payload.clone(),
            "damping" => self.damping.clone(),
            "youngs-modulus" => self.youngs_modulus.clone(),
            "density" => self.density.clone(),
            "coulomb-friction" => self.coulomb_friction.clone(),
            "viscous-friction" => self.viscous_friction.clone(),
            "motor-torque-limit" => self.motor_torque_limit.clone(),
            "dead-zone" => self.dead_zone.clone(),
            _ => None,
        }
    }

    /// The preset the fields default to.
    pub fn preset(&self) -> Result<Preset, String> {
        match &self.preset {
            None => Ok(Preset::default()),
            Some(t) => t.parse().map_err(|e| format!("--preset: {e}")),
        }
    }

    /// The arm alone (per-field checks only). The preset and the hub's
    /// fields are checked too, though the linear arm's analytic modes do
    /// not depend on them.
    pub fn arm(&self) -> Result<ArmParams, String> {
        self.preset()?;
        let hub_errors: Vec<FieldError> = params::HUB_KEYS
            .iter()
            .filter_map(|&k| {
                let f = params::field(k).expect("known key");
                f.parse(&self.text(k)?).err()
            })
            .collect();
        let arm = Setup::arm_from_text(|k| self.text(k));
        match (arm, hub_errors.is_empty()) {
            (Ok(arm), true) => Ok(arm),
            (Ok(_), false) => Err(report(&hub_errors)),
            (Err(mut e), _) => {
                e.extend(hub_errors);
                Err(report(&e))
            }
        }
    }
}

impl SimArgs {
    fn text(&self, key: &str) -> Option<String> {
        match key {
            "duration" => self.duration.clone(),
            "segments" => self.segments.clone(),
            "stability" => self.stability.clone(),
            "sample-period" => self.sample_period.clone(),
            _ => None,
        }
    }
}

impl ExcitationArgs {
    fn text(&self, key: &str) -> Option<String> {
        match key {
            "amplitude" => self.amplitude.clone(),
            "pulse-width" => self.pulse_width.clone(),
            "seed" => self.seed.clone(),
            "freq-low" => self.freq_low.clone(),
            "freq-high" => self.freq_high.clone(),
            "lines" => self.lines.clone(),
            "periods" => self.periods.clone(),
            _ => None,
        }
    }
}

/// One line per error: "--length: length (m) must be a number in 0.05..=5, got 'abc'".
pub fn report(errors: &[FieldError]) -> String {
    errors
        .iter()
        .map(|e| format!("--{}: {}", e.key, e.message))
        .collect::<Vec<_>>()
        .join("\n")
}

/// The validated setup of the three option groups.
pub fn setup(arm: &ArmArgs, sim: &SimArgs, exc: &ExcitationArgs) -> Result<Setup, String> {
    let kind = match &exc.excitation {
        None => ExcitationKind::default(),
        Some(t) => t
            .parse::<ExcitationKind>()
            .map_err(|e| format!("--excitation: {e}"))?,
    };
    let preset = arm.preset()?;
    Setup::from_text(
        |k| {
            arm.text(k)
                .or_else(|| sim.text(k))
                .or_else(|| exc.text(k))
                .or_else(|| preset.text(k).map(String::from))
        },
        kind,
    )
    .map_err(|e| report(&e))
}

//! User text → validated settings, in exactly this one place: the CLI and
//! the page both call [`Setup::from_text`], so their error messages are the
//! same.
//!
//! [`FIELDS`] lists every parameter with its CLI option name (also the URL
//! query key), label, SI unit, valid range, default (the Sheffield preset of
//! docs/physics.md) and help. Per-field checks reject text that is not a number,
//! NaN, infinities, values out of range and non-integers for integer fields.
//! Cross-field checks then apply the FD limits, reported on the field a user
//! would change:
//! - `stability`: `c + d/2 ≤ 1/4`, `d ≤ 1/2` ([`arm::stability_limit`]);
//! - `hub-inertia`: 0 or above the explicit hub row limit ([`arm::hub_inertia_limit`]);
//! - `sample-period`: 0 or at least one FD step, at most the duration, at
//!   most [`MAX_ROWS`] rows;
//! - `duration`: at most [`MAX_POINT_UPDATES`] FD point updates (segments × steps);
//! - `coulomb-friction`, `viscous-friction`: 0 when `hub-inertia` is 0 (a bare
//!   pin has no hub for friction to act on).
//!
//! The last four rows are the hub's nonlinearities ([`Hub`], docs/physics.md
//! §7), all 0 (off) by default; [`super::preset::Preset`] gives other
//! defaults for them.
//! - `freq-high`, `lines`, `periods` (chirp and multisine only): the band
//!   below the Nyquist frequency of the sample period, the lines the band
//!   holds at the multisine's period (`signal::design::Band`).

use crate::engine::core::settings::{Setting, SettingError, num, row as spec};
use crate::engine::signal::design::{self, Band};
use crate::engine::signal::excitation::{DEFAULT_AMPLITUDE, DEFAULT_PULSE_WIDTH, DEFAULT_SEED};
use crate::engine::signal::{Excitation, ExcitationKind};
use crate::engine::sim::arm::{self, ArmParams, Hub, SimParams};
use serde::{Deserialize, Serialize};

/// Most output rows a run may produce (memory guard).
pub const MAX_ROWS: f64 = 1_000_000.0;
/// Most FD point updates (segments × steps) a run may cost (about 15 s natively).
pub const MAX_POINT_UPDATES: f64 = 5e9;

/// One parameter of the form: a [`Setting`] (the one definition every
/// parser reads).
pub type FieldSpec = Setting;

/// Every parameter, in form order: arm, simulation, excitation.
pub const FIELDS: &[FieldSpec] = &[
    spec(
        "length",
        "Length",
        "m",
        0.05,
        5.0,
        false,
        0.96,
        "beam length from the hub axis to the tip",
    ),
    spec(
        "width",
        "Width",
        "m",
        1e-3,
        0.5,
        false,
        19.008e-3,
        "beam width (the stiff direction)",
    ),
    spec(
        "thickness",
        "Thickness",
        "m",
        1e-4,
        0.05,
        false,
        3.2004e-3,
        "beam thickness (the bending direction)",
    ),
    spec(
        "hub-inertia",
        "Hub inertia",
        "kg·m²",
        0.0,
        10.0,
        false,
        5.8598e-4,
        "hub inertia I_h; 0 = a pin without inertia",
    ),
    spec(
        "payload",
        "Payload",
        "kg",
        0.0,
        10.0,
        false,
        0.0,
        "tip payload mass M_p",
    ),
    spec(
        "damping",
        "Damping",
        "N·s",
        0.0,
        10.0,
        false,
        0.0,
        "structural damping D_s of the -D_s y_xxt term",
    ),
    spec(
        "youngs-modulus",
        "Young's modulus",
        "Pa",
        1e6,
        1e12,
        false,
        71e9,
        "Young's modulus E",
    ),
    spec(
        "density",
        "Density",
        "kg/m³",
        100.0,
        25000.0,
        false,
        2710.0,
        "mass density per unit volume",
    ),
    spec(
        "duration",
        "Duration",
        "s",
        0.01,
        60.0,
        false,
        5.0,
        "simulated time",
    ),
    spec(
        "segments",
        "Segments",
        "",
        4.0,
        200.0,
        true,
        20.0,
        "number of FD segments n along the beam",
    ),
    spec(
        "stability",
        "Stability factor",
        "",
        1e-4,
        0.25,
        false,
        0.25,
        "λ = EI Δt²/(m Δx⁴); sets the FD step Δt",
    ),
    spec(
        "sample-period",
        "Sample period",
        "s",
        0.0,
        1.0,
        false,
        0.005,
        "output sample period, rounded to whole FD steps, anti-alias filtered; 0 = every FD step",
    ),
    spec(
        "amplitude",
        "Amplitude",
        "N·m",
        0.0,
        100.0,
        false,
        DEFAULT_AMPLITUDE,
        "peak hub torque",
    ),
    spec(
        "pulse-width",
        "Pulse width",
        "s",
        1e-4,
        10.0,
        false,
        DEFAULT_PULSE_WIDTH,
        "PRBS clock period / random hold time / bang-bang half-width",
    ),
    spec(
        "seed",
        "Seed",
        "",
        0.0,
        4294967295.0,
        true,
        DEFAULT_SEED as f64,
        "seed of the PRBS registers and the random torque",
    ),
    spec(
        "freq-low",
        "Low frequency",
        "Hz",
        1e-3,
        1e5,
        false,
        design::DEFAULT_LOW,
        "chirp start / multisine band's low edge",
    ),
    spec(
        "freq-high",
        "High frequency",
        "Hz",
        1e-3,
        1e5,
        false,
        design::DEFAULT_HIGH,
        "chirp end / multisine band's high edge, below the Nyquist frequency of the sample period",
    ),
    spec(
        "lines",
        "Lines",
        "",
        1.0,
        1000.0,
        true,
        design::DEFAULT_LINES as f64,
        "multisine lines in the band (Schroeder phases)",
    ),
    spec(
        "periods",
        "Periods",
        "",
        1.0,
        100.0,
        true,
        design::DEFAULT_PERIODS as f64,
        "multisine periods in the run",
    ),
    spec(
        "coulomb-friction",
        "Coulomb friction",
        "N·m",
        0.0,
        10.0,
        false,
        0.0,
        "Coulomb (dry) hub friction: holds the still hub up to this moment, opposes the sliding one; 0 = none",
    ),
    spec(
        "viscous-friction",
        "Viscous friction",
        "N·m·s",
        0.0,
        10.0,
        false,
        0.0,
        "viscous hub friction per rad/s of hub velocity; 0 = none",
    ),
    spec(
        "motor-torque-limit",
        "Motor torque limit",
        "N·m",
        0.0,
        100.0,
        false,
        0.0,
        "the motor's torque saturates at ± this; 0 = no limit",
    ),
    spec(
        "dead-zone",
        "Dead zone",
        "N·m",
        0.0,
        10.0,
        false,
        0.0,
        "the drive gives no torque for commands within ± this, and the command less it beyond; 0 = none",
    ),
];

/// The keys of the hub's nonlinearities in [`FIELDS`], in [`Hub`]'s order.
pub const HUB_KEYS: [&str; 4] = [
    "coulomb-friction",
    "viscous-friction",
    "motor-torque-limit",
    "dead-zone",
];

/// The field called `key`.
pub fn field(key: &str) -> Option<&'static FieldSpec> {
    crate::engine::core::settings::find(FIELDS, key)
}

/// A field's text or value is invalid (key and message).
pub type FieldError = SettingError;

/// Parses one field's text: a finite number in range (whole for integer
/// fields), in the one wording of [`Setting::parse`].
pub fn parse_field(spec: &FieldSpec, text: &str) -> Result<f64, FieldError> {
    spec.parse(text)
}

/// Everything one simulation needs, validated. `Default` is the Sheffield
/// preset with the default excitation.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct Setup {
    pub arm: ArmParams,
    pub sim: SimParams,
    pub excitation: Excitation,
    /// The hub's friction and drive limits (none by default; not written
    /// when none, so a linear arm's JSON is what it always was).
    #[serde(default, skip_serializing_if = "Hub::is_linear")]
    pub hub: Hub,
}

impl Setup {
    /// Builds a setup from raw field text: `text(key)` gives a field's text
    /// (`None` = use its default). Runs the per-field checks, then (on
    /// fields that passed) the cross-field checks. Returns every error.
    pub fn from_text(
        text: impl Fn(&str) -> Option<String>,
        excitation: ExcitationKind,
    ) -> Result<Setup, Vec<FieldError>> {
        let mut errors = Vec::new();
        let mut values = [0.0; FIELDS.len()];
        for (v, spec) in values.iter_mut().zip(FIELDS) {
            *v = match text(spec.key) {
                None => spec.default,
                Some(t) => match parse_field(spec, &t) {
                    Ok(x) => x,
                    Err(e) => {
                        errors.push(e);
                        spec.default
                    }
                },
            };
        }
        let get = |key: &str| values[FIELDS.iter().position(|f| f.key == key).expect("known key")];
        let setup = Setup {
            arm: ArmParams {
                length: get("length"),
                width: get("width"),
                thickness: get("thickness"),
                hub_inertia: get("hub-inertia"),
                payload: get("payload"),
                damping: get("damping"),
                youngs_modulus: get("youngs-modulus"),
                density: get("density"),
            },
            sim: SimParams {
                duration: get("duration"),
                segments: get("segments") as usize,
                stability: get("stability"),
                sample_period: get("sample-period"),
            },
            excitation: Excitation {
                kind: excitation,
                amplitude: get("amplitude"),
                pulse_width: get("pulse-width"),
                seed: get("seed") as u64,
                band: Band {
                    low: get("freq-low"),
                    high: get("freq-high"),
                    lines: get("lines") as usize,
                    periods: get("periods") as usize,
                },
            },
            hub: Hub {
                coulomb_friction: get("coulomb-friction"),
                viscous_friction: get("viscous-friction"),
                torque_limit: get("motor-torque-limit"),
                dead_zone: get("dead-zone"),
            },
        };
        // Cross-field checks use other fields' values; skip them when those
        // are themselves invalid (their own error already says why).
        let bad = |keys: &[&str]| errors.iter().any(|e: &FieldError| keys.contains(&e.key));
        let arm_keys = [
            "length",
            "width",
            "thickness",
            "hub-inertia",
            "damping",
            "youngs-modulus",
            "density",
        ];
        let mut cross = Vec::new();
        if !bad(&arm_keys) && !bad(&["stability", "segments"]) {
            let skip: Vec<&'static str> = errors.iter().map(|e| e.key).collect();
            cross.extend(setup.cross_check(&skip));
        }
        errors.extend(cross);
        if errors.is_empty() {
            Ok(setup)
        } else {
            Err(errors)
        }
    }

    /// The cross-field checks of a setup whose fields are each in range.
    fn cross_check(&self, skip: &[&'static str]) -> Vec<FieldError> {
        let mut errors = Vec::new();
        let spec = |k| field(k).expect("known key");
        let (arm, sim) = (&self.arm, &self.sim);
        let limit = arm::stability_limit(arm);
        if sim.stability > limit {
            errors.push(spec("stability").error(format!(
                "stability factor must be at most {limit:.6} with damping {} N·s (c + d/2 ≤ 1/4 and d ≤ 1/2), got {}",
                num(arm.damping),
                num(sim.stability)
            )));
            return errors;
        }
        if arm.hub_inertia > 0.0 {
            let limit = arm::hub_inertia_limit(arm, sim.segments, sim.stability);
            if arm.hub_inertia < limit {
                errors.push(spec("hub-inertia").error(format!(
                    "hub inertia (kg·m²) must be 0 or at least {limit:.4e} with {} segments and stability factor {} (explicit hub row limit), got {}",
                    sim.segments,
                    num(sim.stability),
                    num(arm.hub_inertia)
                )));
            }
        }
        if arm.hub_inertia == 0.0 {
            for (key, value) in [
                ("coulomb-friction", self.hub.coulomb_friction),
                ("viscous-friction", self.hub.viscous_friction),
            ] {
                if value > 0.0 && !skip.contains(&key) {
                    errors.push(spec(key).error(format!(
                        "{} must be 0 with hub inertia 0 (a bare pin has no hub for friction to act on), got {}",
                        arm::friction_label(key),
                        num(value)
                    )));
                }
            }
        }
        let dt = self.fd_dt();
        if !skip.contains(&"duration") {
            let updates = sim.duration / dt * sim.segments as f64;
            if updates > MAX_POINT_UPDATES {
                let most = (MAX_POINT_UPDATES / sim.segments as f64 * dt * 1000.0).floor() / 1000.0;
                errors.push(spec("duration").error(format!(
                    "duration (s) must be at most {} s with {} segments and stability factor {} ({updates:.3e} FD point updates, at most {MAX_POINT_UPDATES:e}), got {}",
                    num(most),
                    sim.segments,
                    num(sim.stability),
                    num(sim.duration)
                )));
            }
        }
        if !skip.contains(&"sample-period") && !skip.contains(&"duration") {
            let ts = sim.sample_period;
            if ts > 0.0 && ts < dt {
                errors.push(spec("sample-period").error(format!(
                    "sample period (s) must be 0 (every FD step) or at least the FD step {dt:.4e} s at these settings, got {}",
                    num(ts)
                )));
            } else if ts > sim.duration {
                errors.push(spec("sample-period").error(format!(
                    "sample period (s) must be at most the duration {} s, got {}",
                    num(sim.duration),
                    num(ts)
                )));
            } else {
                let period = if ts == 0.0 { dt } else { ts };
                let rows = sim.duration / period;
                if rows > MAX_ROWS {
                    errors.push(spec("sample-period").error(format!(
                        "sample period (s) gives {rows:.0} rows over {} s; at most {MAX_ROWS:.0}: use at least {:.3e} s, got {}",
                        num(sim.duration),
                        sim.duration / MAX_ROWS,
                        num(ts)
                    )));
                }
            }
        }
        let band_keys = ["freq-low", "freq-high", "lines", "periods"];
        if !skip
            .iter()
            .any(|k| band_keys.contains(k) || *k == "sample-period" || *k == "duration")
            && errors.is_empty()
        {
            let (dt, n) = self.excitation_grid();
            let band = &self.excitation.band;
            let checked = match self.excitation.kind {
                ExcitationKind::Chirp | ExcitationKind::LogChirp => band.check_chirp(dt, n),
                ExcitationKind::Multisine => band.lines(dt, n).map(|_| ()),
                _ => Ok(()),
            };
            if let Err(e) = checked {
                errors.push(spec(e.key).error(e.reason));
            }
        }
        errors
    }

    /// The grid the excitation is generated on: the sample period (whole
    /// FD steps) and the rows of the run (`sim::simulate`).
    pub fn excitation_grid(&self) -> (f64, usize) {
        let dt = self.fd_dt();
        let factor = crate::engine::signal::resample::decimation_factor(dt, self.sim.sample_period);
        let period = factor as f64 * dt;
        let rows = ((self.sim.duration / period + 1e-9).floor() as usize + 1).max(2);
        (period, rows)
    }

    /// Only the arm fields (per-field checks, no FD limits): for the
    /// analytic modes, which need no FD step.
    pub fn arm_from_text(
        text: impl Fn(&str) -> Option<String>,
    ) -> Result<ArmParams, Vec<FieldError>> {
        // The fields of `ArmParams::to_array`, in its order.
        const ARM_KEYS: [&str; 8] = [
            "length",
            "width",
            "thickness",
            "hub-inertia",
            "payload",
            "damping",
            "youngs-modulus",
            "density",
        ];
        let mut errors = Vec::new();
        let mut v = [0.0; 8];
        for (slot, key) in v.iter_mut().zip(ARM_KEYS) {
            let spec = field(key).expect("known key");
            *slot = match text(key) {
                None => spec.default,
                Some(t) => parse_field(spec, &t).unwrap_or_else(|e| {
                    errors.push(e);
                    spec.default
                }),
            };
        }
        if !errors.is_empty() {
            return Err(errors);
        }
        Ok(ArmParams::from_array(v))
    }

    /// The FD step Δt of these settings, s: `sqrt(λ m Δx⁴/EI)`.
    pub fn fd_dt(&self) -> f64 {
        let dx = self.arm.length / self.sim.segments as f64;
        (self.sim.stability * self.arm.mass_per_length() * dx.powi(4)
            / self.arm.flexural_rigidity())
        .sqrt()
    }

    /// The current numeric value of the field `key` (the inverse of
    /// [`Setup::from_text`], for the URL / CLI round trip).
    pub fn value(&self, key: &str) -> Option<f64> {
        let (a, s, e) = (&self.arm, &self.sim, &self.excitation);
        Some(match key {
            "length" => a.length,
            "width" => a.width,
            "thickness" => a.thickness,
            "hub-inertia" => a.hub_inertia,
            "payload" => a.payload,
            "damping" => a.damping,
            "youngs-modulus" => a.youngs_modulus,
            "density" => a.density,
            "duration" => s.duration,
            "segments" => s.segments as f64,
            "stability" => s.stability,
            "sample-period" => s.sample_period,
            "amplitude" => e.amplitude,
            "pulse-width" => e.pulse_width,
            "seed" => e.seed as f64,
            "coulomb-friction" => self.hub.coulomb_friction,
            "viscous-friction" => self.hub.viscous_friction,
            "motor-torque-limit" => self.hub.torque_limit,
            "dead-zone" => self.hub.dead_zone,
            "freq-low" => e.band.low,
            "freq-high" => e.band.high,
            "lines" => e.band.lines as f64,
            "periods" => e.band.periods as f64,
            _ => return None,
        })
    }
}

#[cfg(test)]
mod tests;

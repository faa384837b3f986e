//! Closed-loop hub-angle control test-bed: the FD arm ([`FdSolver`]) under a
//! sampled-data controller, with feedforward input shaping and optional
//! end-point feedback.
//!
//! # The loop
//! Every `control_period` seconds, rounded to a whole number `k ≥ 1` of FD
//! steps (`0` = every FD step), the controller computes
//!
//! ```text
//! u = Kp (θ_s(t) - θ) - Kd θ̇ - G_e e,     τ = clamp(u, -τ_max, τ_max)
//! ```
//!
//! and holds τ until the next update (zero-order hold). θ_s is the reference
//! θ_ref ([`ReferenceKind`]) passed through the input shaper
//! ([`ShaperKind`], [`Impulses`]); `e` is the end-point signal of
//! [`EndFeedback`]: the end deflection w(L) (m, `G_e` in N·m/m) or the end
//! acceleration ÿ(L) (m/s², `G_e` in N·m·s²/m); zero without end feedback.
//! A positive `G_e` on the deflection adds torque against the tip's lag.
//! Units: Kp N·m/rad, Kd N·m·s/rad, angles rad, τ N·m.
//!
//! The measurements are the FD outputs one FD step (`Δt`, 0.24 ms at
//! n = 20) before the update: the solver's velocities and accelerations are
//! central differences, which need the level after the one they describe,
//! so that is the newest level a causal controller can read. This acts as a
//! delay of Δt on top of the ZOH's ≈ T/2.
//!
//! # Limits, and what is an error
//! - The run lasts the simulation's duration at its segments and λ
//!   ([`Setup`]); the FD limits are those of the open-loop solver.
//! - A closed loop that diverges is a [`ControlError::Diverged`] naming the
//!   gains and the control period: the FD solver's own divergence, or a
//!   runaway (|θ - θ_s| above `max(10 |target|, 2π)` rad, or |w(L)| above the
//!   arm length, where the small-deflection model means nothing).
//! - A run whose controller asked for more than τ_max at any update is
//!   flagged [`ControlRun::saturated`]; [`Figures::saturated_fraction`] says
//!   how often.
//!
//! # Recording
//! Rows every `sample_period` (default: the control period), rounded to
//! whole FD steps, first row at t = 0: the columns [`SIGNALS`] (the torque
//! applied and the seven outputs at that FD level) and `reference` (θ_s at
//! that time, rad). The rows are point samples, as the controller sees them
//! (no anti-alias filter: this is a controller's record, not identification
//! data). The [`Figures`] are computed at every FD step.

mod closed_loop;
mod figures;
pub mod forms;
mod modes;
mod reference;

pub use closed_loop::ClosedLoop;
pub use figures::Figures;
pub use modes::held_hub_mode1;
pub use reference::{Impulses, ParseChoiceError, ReferenceKind, ShaperKind, trajectory};

use crate::engine::core::choice::choice;
use crate::engine::core::settings::{OutOfRange, Setting};
use crate::engine::data::{DataSet, SIGNALS};
use crate::engine::sim::arm::FdError;
use crate::engine::sim::params::Setup;
use serde::{Deserialize, Serialize};
use std::fmt;

/// Name of the reference column appended to [`SIGNALS`] in [`ControlRun::data`].
pub const REFERENCE_COLUMN: &str = "reference";

choice! {
    /// Non-collocated end-point feedback.
    #[derive(Default)]
    pub enum EndFeedback: "end-feedback" {
        /// Hub PD only.
        #[default]
        None = "none" => "None",
        /// `-G_e · w(L)`, gain in N·m/m.
        Deflection = "deflection" => "End deflection",
        /// `-G_e · ÿ(L)`, gain in N·m·s²/m.
        Acceleration = "acceleration" => "End acceleration",
    }
}

impl EndFeedback {
    /// Unit of the end gain.
    pub fn gain_unit(self) -> &'static str {
        match self {
            EndFeedback::None => "",
            EndFeedback::Deflection => "N·m/m",
            EndFeedback::Acceleration => "N·m·s²/m",
        }
    }
}

/// One numeric controller setting: CLI option name (also the page's id and
/// URL key), label, unit, valid range and default: a [`Setting`].
pub type ControlField = Setting;

/// Default proportional gain, N·m/rad (module [`ControlConfig::default`]).
pub const DEFAULT_KP: f64 = 20.0;
/// Default derivative gain, N·m·s/rad.
pub const DEFAULT_KD: f64 = 0.8;

/// Every numeric setting of [`ControlConfig`], in form order.
pub const CONTROL_FIELDS: &[ControlField] = &[
    ControlField {
        key: "kp",
        label: "Kp",
        unit: "N·m/rad",
        min: 0.0,
        max: 1e4,
        integer: false,
        default: DEFAULT_KP,
        help: "proportional gain on the hub-angle error",
    },
    ControlField {
        key: "kd",
        label: "Kd",
        unit: "N·m·s/rad",
        min: -1e3,
        max: 1e3,
        integer: false,
        default: DEFAULT_KD,
        help: "derivative gain on the hub velocity (negative only to show instability)",
    },
    ControlField {
        key: "target",
        label: "Target angle",
        unit: "rad",
        min: -10.0,
        max: 10.0,
        integer: false,
        default: 0.5,
        help: "final hub angle of the move",
    },
    ControlField {
        key: "move-time",
        label: "Move time",
        unit: "s",
        min: 1e-3,
        max: 60.0,
        integer: false,
        default: 1.0,
        help: "duration of the smooth or bang-bang reference move (not used by a step)",
    },
    ControlField {
        key: "control-period",
        label: "Control period",
        unit: "s",
        min: 0.0,
        max: 1.0,
        integer: false,
        default: 0.001,
        help: "controller update period, rounded to whole FD steps; 0 = every FD step",
    },
    ControlField {
        key: "torque-limit",
        label: "Torque limit",
        unit: "N·m",
        min: 1e-6,
        max: 1e4,
        integer: false,
        default: 1.0,
        help: "saturation of the hub torque, ±",
    },
    ControlField {
        key: "shaper-frequency",
        label: "Shaper frequency",
        unit: "Hz",
        min: 0.01,
        max: 1000.0,
        integer: false,
        default: 0.0,
        help: "natural frequency of the mode the shaper cancels",
    },
    ControlField {
        key: "shaper-damping",
        label: "Shaper damping",
        unit: "",
        min: 0.0,
        max: 0.99,
        integer: false,
        default: 0.0,
        help: "damping ratio of the mode the shaper cancels",
    },
    ControlField {
        key: "end-gain",
        label: "End gain",
        unit: "N·m/m or N·m·s²/m",
        min: -1e4,
        max: 1e4,
        integer: false,
        default: 0.0,
        help: "gain of the end-point feedback (deflection: N·m/m; acceleration: N·m·s²/m)",
    },
    ControlField {
        key: "settle-window",
        label: "Settle window",
        unit: "s",
        min: 0.0,
        max: 60.0,
        integer: false,
        default: 0.0,
        help: "wait after the move's end before the residual vibration is measured",
    },
    ControlField {
        key: "sample-period",
        label: "Record period",
        unit: "s",
        min: 0.0,
        max: 1.0,
        integer: false,
        default: 0.0,
        help: "row period of the recorded data; default the control period; 0 = every FD step",
    },
];

/// The field `key` of [`CONTROL_FIELDS`].
pub fn control_field(key: &str) -> Option<&'static ControlField> {
    crate::engine::core::settings::find(CONTROL_FIELDS, key)
}

/// A controller design and test: plain data, SI units. `Default` is the
/// page's default design: a cycloidal 0.5 rad move over 1 s on the
/// Sheffield arm with Kp = 20 N·m/rad, Kd = 0.8 N·m·s/rad (as a rigid arm,
/// J = 0.0492 kg·m²: ω_n = sqrt(Kp/J) ≈ 20 rad/s, ζ = Kd/(2 sqrt(Kp J)) ≈ 0.40;
/// with the hub held by Kp the arm's mode 1 is 2.15 Hz), updated at 1 kHz,
/// ±1 N·m, no shaping, no end feedback. Measured (n = 20, λ = 0.25, 5 s,
/// settle window 0): settles (2 %) in 0.87 s, 0.7 % overshoot, peak torque
/// 0.22 N·m (no saturation), residual end deflection 4.4 mm after the move,
/// ringing at 2.21 Hz with ζ ≈ 0.11. ZV at the default tuning (2.15 Hz,
/// ζ = 0): 0.83 mm, settling 1.06 s; ZVD: 0.16 mm, 1.25 s; ZV tuned to the
/// measured residual (2.227 Hz, ζ = 0.110): 0.056 mm, 1.04 s.
///
/// The sampled loop has a limit of its own: at high frequency the hub is
/// its inertia I_h alone, and a derivative gain with `Kd·T/I_h` near 2 or
/// above (T the control period) rings or diverges (Sheffield, T = 1 ms:
/// Kd ≳ 1.2 N·m·s/rad).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControlConfig {
    /// Proportional gain Kp, N·m/rad, 0..=1e4.
    pub kp: f64,
    /// Derivative gain Kd on the hub velocity, N·m·s/rad, -1e3..=1e3.
    pub kd: f64,
    /// Shape of the reference move.
    pub reference: ReferenceKind,
    /// Final hub angle, rad, -10..=10.
    pub target: f64,
    /// Move time of the smooth and bang-bang references, s, 1e-3..=60.
    pub move_time: f64,
    /// Controller update period, s, 0..=1 (0 = every FD step); rounded to
    /// whole FD steps, at least one.
    pub control_period: f64,
    /// Torque saturation τ_max, N·m, > 0.
    pub torque_limit: f64,
    /// Input shaper on the reference.
    pub shaper: ShaperKind,
    /// Natural frequency the shaper cancels, Hz; `None` = the analytic mode 1
    /// of the arm with the hub held by a spring Kp ([`held_hub_mode1`]).
    pub shaper_frequency: Option<f64>,
    /// Damping ratio the shaper assumes, 0..=0.99.
    pub shaper_damping: f64,
    /// End-point feedback signal.
    pub end_feedback: EndFeedback,
    /// End-point gain G_e (N·m/m for deflection, N·m·s²/m for acceleration).
    pub end_gain: f64,
    /// Row period of the record, s; `None` = the control period; `Some(0)` = every FD step.
    pub sample_period: Option<f64>,
    /// Wait after the move (and the shaper) ends before the residual is measured, s.
    pub settle_window: f64,
}

impl Default for ControlConfig {
    fn default() -> ControlConfig {
        let d = |k| control_field(k).expect("known key").default;
        ControlConfig {
            kp: d("kp"),
            kd: d("kd"),
            reference: ReferenceKind::Smooth,
            target: d("target"),
            move_time: d("move-time"),
            control_period: d("control-period"),
            torque_limit: d("torque-limit"),
            shaper: ShaperKind::None,
            shaper_frequency: None,
            shaper_damping: d("shaper-damping"),
            end_feedback: EndFeedback::None,
            end_gain: d("end-gain"),
            sample_period: None,
            settle_window: d("settle-window"),
        }
    }
}

impl ControlConfig {
    /// Checks every setting against [`CONTROL_FIELDS`]; returns the first error.
    pub fn validate(&self) -> Result<(), ControlError> {
        let check = |key: &'static str, v: f64| -> Result<f64, OutOfRange> {
            control_field(key)
                .expect("known key")
                .out_of_range(v)
                .check()
        };
        check("kp", self.kp)?;
        check("kd", self.kd)?;
        check("target", self.target)?;
        check("move-time", self.move_time)?;
        check("control-period", self.control_period)?;
        check("torque-limit", self.torque_limit)?;
        if let Some(f) = self.shaper_frequency {
            check("shaper-frequency", f)?;
        }
        check("shaper-damping", self.shaper_damping)?;
        check("end-gain", self.end_gain)?;
        check("settle-window", self.settle_window)?;
        if let Some(t) = self.sample_period {
            check("sample-period", t)?;
        }
        Ok(())
    }
}

/// The result of a closed-loop run.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct ControlRun {
    /// Columns [`SIGNALS`] then [`REFERENCE_COLUMN`], at the record period.
    pub data: DataSet,
    /// Figures of merit (computed at every FD step).
    pub figures: Figures,
    /// True when the controller asked for more than the torque limit at least once.
    pub saturated: bool,
    /// The FD step Δt, s.
    pub fd_dt: f64,
    /// FD steps taken.
    pub fd_steps: usize,
    /// The control period actually used (whole FD steps), s.
    pub control_period: f64,
    /// The shaper's impulses (one impulse of 1 at 0 without shaping).
    pub impulses: Impulses,
    /// The frequency the shaper was tuned to, Hz (`None` without shaping).
    pub shaper_frequency_hz: Option<f64>,
    /// The end of the move including the shaper's span, s.
    pub move_end: f64,
}

/// Why a closed-loop run was refused or stopped.
#[derive(Clone, Debug, PartialEq)]
pub enum ControlError {
    /// A controller setting outside its range: its row of
    /// [`CONTROL_FIELDS`] (the key is the CLI option name), with a narrower
    /// range where the run sets one (the sample period at the row limit).
    OutOfRange(OutOfRange),
    /// The FD solver refused the arm or simulation settings.
    Fd(FdError),
    /// The closed loop diverged (FD divergence or runaway).
    Diverged {
        /// Simulated time of the first bad level, s.
        time: f64,
        /// What ran away.
        what: String,
        kp: f64,
        kd: f64,
        end_feedback: EndFeedback,
        end_gain: f64,
        /// The control period used, s.
        control_period: f64,
    },
}

impl fmt::Display for ControlError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            ControlError::OutOfRange(e) => e.fmt(f),
            ControlError::Fd(e) => e.fmt(f),
            ControlError::Diverged {
                time,
                what,
                kp,
                kd,
                end_feedback,
                end_gain,
                control_period,
            } => {
                let end = match end_feedback {
                    EndFeedback::None => String::new(),
                    fb => format!(", end {} gain {end_gain} {}", fb.key(), fb.gain_unit()),
                };
                write!(
                    f,
                    "the closed loop diverged at t = {time:.4} s ({what}) with kp = {kp} N·m/rad, kd = {kd} N·m·s/rad{end}, control period {control_period:.4e} s: lower the gains or shorten the control period"
                )
            }
        }
    }
}

impl std::error::Error for ControlError {}

impl From<OutOfRange> for ControlError {
    fn from(e: OutOfRange) -> ControlError {
        ControlError::OutOfRange(e)
    }
}

/// Runs the closed loop of `cfg` on the arm and simulation settings of
/// `setup` (validated with [`Setup::from_text`]) to the end of its duration.
pub fn run_closed_loop(setup: &Setup, cfg: &ControlConfig) -> Result<ControlRun, ControlError> {
    let mut lp = ClosedLoop::new(setup, cfg)?;
    while !lp.step_n(4096)? {}
    Ok(lp.finish())
}

/// The column names of [`ControlRun::data`].
pub fn column_names() -> Vec<String> {
    SIGNALS
        .iter()
        .map(|s| s.to_string())
        .chain(std::iter::once(REFERENCE_COLUMN.to_string()))
        .collect()
}

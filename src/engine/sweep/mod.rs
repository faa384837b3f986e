//! Parameter sweeps: how the arm's resonances move as one parameter
//! (payload, hub inertia, length, thickness or damping) runs over a range.
//!
//! For each of `K` evenly spaced values the sweep reports the analytic
//! natural frequencies ([`natural_frequencies`], the oracle) and the modes
//! measured on an FD run of that arm ([`fd_modes`]: the prominent peaks of
//! the end deflection's spectrum under a broadband torque, refined between
//! bins), `None` where the FD spectrum shows fewer resonances than asked.
//!
//! The values are independent, so a caller may run them in any order and on
//! any number of threads or workers ([`SweepPlan::setup_at`] and
//! [`measure`]); the result is the same bit for bit. [`SweepPlan::new`]
//! checks everything before anything runs: the range, the step count, every
//! value's FD limits and the total cost ([`MAX_SWEEP_POINT_UPDATES`]).

mod fd_modes;

pub use fd_modes::{FdModes, PROMINENCE, fd_modes};

use serde::{Deserialize, Serialize};

use crate::engine::core::choice::{ParseChoiceError, choice};

use crate::engine::core::settings::{Setting, field, row};
use crate::engine::signal::excitation::{DEFAULT_AMPLITUDE, DEFAULT_SEED};
use crate::engine::signal::{Excitation, ExcitationKind};
use crate::engine::sim::arm::{ArmParams, FdError, FdSolver, natural_frequencies};
use crate::engine::sim::params::{self, FieldError, FieldSpec, Setup};

/// Fewest and most values of a sweep.
pub const MIN_STEPS: usize = 2;
pub const MAX_STEPS: usize = 100;
/// Most modes per value (the page's chart and table stay readable).
pub const MAX_SWEEP_MODES: usize = 10;
/// Modes per value unless asked otherwise: the three the default 5 ms
/// sample period resolves (mode 4 of the default arm, 102.6 Hz, is above
/// its 70 Hz anti-alias cutoff).
pub const DEFAULT_SWEEP_MODES: usize = 3;
/// The sweep's own counts (the range's rows are the swept parameter's own,
/// relabelled "From" and "To"): what the page's fields and `flexarm sweep`'s
/// options are checked against, in the one wording of `engine::core::settings`.
/// An empty `modes` is its default.
pub const SWEEP_FIELDS: &[Setting] = &[
    row(
        "steps",
        "Steps",
        "",
        MIN_STEPS as f64,
        MAX_STEPS as f64,
        true,
        6.0,
        "number of evenly spaced values, both ends included",
    ),
    row(
        "modes",
        "Modes",
        "",
        1.0,
        MAX_SWEEP_MODES as f64,
        true,
        DEFAULT_SWEEP_MODES as f64,
        "modes per value",
    ),
];

/// The row `key` of [`SWEEP_FIELDS`].
pub fn sweep_field(key: &str) -> &'static Setting {
    field(SWEEP_FIELDS, key)
}

/// Most FD point updates (segments × steps) of a whole sweep: the cost of
/// the longest single run the form allows ([`params::MAX_POINT_UPDATES`]).
pub const MAX_SWEEP_POINT_UPDATES: f64 = params::MAX_POINT_UPDATES;

choice! {
    /// The parameter a sweep varies: a row of `params::FIELDS`, whose key
    /// and label it shares ([`SweepParam::spec`]).
    #[derive(Default)]
    pub enum SweepParam: "parameter" {
        #[default]
        Payload = "payload" => "Payload",
        HubInertia = "hub-inertia" => "Hub inertia",
        Length = "length" => "Length",
        Thickness = "thickness" => "Thickness",
        Damping = "damping" => "Damping",
    }
}

impl SweepParam {
    /// The parameter's form field (label, unit, range).
    pub fn spec(self) -> &'static FieldSpec {
        params::field(self.key()).expect("sweep parameters are form fields")
    }

    /// The parameter named `key` (its key or label, as every choice), or
    /// the refusal listing them, on the `param` setting.
    pub fn parse(key: &str) -> Result<SweepParam, FieldError> {
        key.parse().map_err(|e: ParseChoiceError| FieldError {
            key: "param",
            message: e.to_string(),
        })
    }

    /// `setup` with this parameter set to `value`.
    pub fn apply(self, setup: &Setup, value: f64) -> Setup {
        let mut s = *setup;
        match self {
            SweepParam::Payload => s.arm.payload = value,
            SweepParam::HubInertia => s.arm.hub_inertia = value,
            SweepParam::Length => s.arm.length = value,
            SweepParam::Thickness => s.arm.thickness = value,
            SweepParam::Damping => s.arm.damping = value,
        }
        s
    }
}

/// The raw text of a sweep's own settings (the CLI options, the page's fields).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SweepText {
    pub param: String,
    pub from: String,
    pub to: String,
    pub steps: String,
    /// Empty = [`DEFAULT_SWEEP_MODES`].
    pub modes: String,
}

/// A checked sweep: the base setup, the parameter and its values.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepPlan {
    pub base: Setup,
    pub param: SweepParam,
    pub values: Vec<f64>,
    pub modes: usize,
}

impl SweepPlan {
    /// Checks a sweep of `base` (already validated) before anything runs.
    /// Errors carry the key of the setting to fix: `param`, `from`, `to`,
    /// `steps` or `modes`. A value whose FD run the form would refuse is
    /// reported on `from` (the first value) or `to` (any later one), naming
    /// the value; a sweep costing more than [`MAX_SWEEP_POINT_UPDATES`] on
    /// `steps`.
    pub fn new(base: &Setup, text: &SweepText) -> Result<SweepPlan, Vec<FieldError>> {
        let mut errors = Vec::new();
        let param = SweepParam::parse(&text.param).map_err(|e| vec![e])?;
        let spec = param.spec();
        let bound = |key: &'static str, label: &'static str, t: &str| {
            let s = FieldSpec {
                key,
                label,
                ..*spec
            };
            params::parse_field(&s, t)
        };
        let from = bound("from", "From", &text.from)
            .map_err(|e| errors.push(e))
            .ok();
        let to = bound("to", "To", &text.to).map_err(|e| errors.push(e)).ok();
        let count = |key, t: &str| sweep_field(key).parse(t).map(|v| v as usize);
        let steps = count("steps", &text.steps).map_err(|e| errors.push(e)).ok();
        let modes = if text.modes.trim().is_empty() {
            Some(DEFAULT_SWEEP_MODES)
        } else {
            count("modes", &text.modes).map_err(|e| errors.push(e)).ok()
        };
        if let (Some(a), Some(b)) = (from, to)
            && b <= a
        {
            errors.push(FieldError {
                key: "to",
                message: format!(
                    "to ({}) must be greater than from ({a}), got {b}",
                    spec.unit
                ),
            });
        }
        let (Some(a), Some(b), Some(k), Some(modes), true) =
            (from, to, steps, modes, errors.is_empty())
        else {
            return Err(errors);
        };
        // Evenly spaced, both ends exact.
        let values: Vec<f64> = (0..k)
            .map(|i| {
                if i + 1 == k {
                    b
                } else {
                    a + (b - a) * i as f64 / (k - 1) as f64
                }
            })
            .collect();
        let plan = SweepPlan {
            base: *base,
            param,
            values,
            modes,
        };
        let mut cost = 0.0;
        for (i, &v) in plan.values.iter().enumerate() {
            let s = plan.setup_at(i);
            // The form's own checks (FD limits) on this value's setup.
            if let Err(e) =
                Setup::from_text(|key| s.value(key).map(|x| x.to_string()), s.excitation.kind)
            {
                let key = if i == 0 { "from" } else { "to" };
                return Err(vec![FieldError {
                    key,
                    message: format!(
                        "at {} = {v} {} (value {} of {k}): {}",
                        spec.label.to_ascii_lowercase(),
                        spec.unit,
                        i + 1,
                        e[0].message
                    ),
                }]);
            }
            cost += s.sim.duration / s.fd_dt() * s.sim.segments as f64;
        }
        if cost > MAX_SWEEP_POINT_UPDATES {
            return Err(vec![FieldError {
                key: "steps",
                message: format!(
                    "steps: the sweep would cost {cost:.3e} FD point updates, at most {MAX_SWEEP_POINT_UPDATES:e}: use fewer steps, fewer segments or a shorter duration, got {k}"
                ),
            }]);
        }
        Ok(plan)
    }

    /// The setup of value `i`: the base with the parameter set.
    pub fn setup_at(&self, i: usize) -> Setup {
        self.param.apply(&self.base, self.values[i])
    }

    /// Runs every value here, one after another (see [`SweepResult::from_points`]).
    pub fn run(&self) -> Result<SweepResult, FdError> {
        let points = (0..self.values.len())
            .map(|i| measure(&self.setup_at(i), self.modes))
            .collect::<Result<Vec<_>, _>>()?;
        Ok(SweepResult::from_points(self, points))
    }
}

/// The torque of every sweep run: a bang-bang doublet of one FD step each
/// way (+0.05 N·m, the form's default amplitude, then −0.05 N·m, then
/// nothing), so the record is the arm's free vibration after a broadband
/// kick. A doublet of width `w` carries `|τ(f)| ∝ sin²(πfw)/f`, nonzero up
/// to `1/w = 1/Δt`, above every FD mode (see [`measure`]).
///
/// Why not a random or PRBS torque, as for identification: under a
/// stationary random torque an undamped mode's response over a few seconds
/// is a narrow band whose spectral peak wanders with the torque's own
/// random spectrum near it, measured up to 1.7 % off at n = 40 on the
/// default arm (mode 1, any segment length). Free vibration is a sum of
/// decaying sinusoids, whose Hann-windowed peaks interpolate to a few
/// hundredths of a bin.
pub fn broadband(setup: &Setup) -> Excitation {
    Excitation {
        kind: ExcitationKind::BangBang,
        amplitude: DEFAULT_AMPLITUDE,
        pulse_width: setup.fd_dt(),
        seed: DEFAULT_SEED,
        ..Excitation::default()
    }
}

/// One value's modes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepPoint {
    /// The analytic natural frequencies, Hz (the first `modes`).
    pub analytic_hz: Vec<f64>,
    /// The FD modes, Hz; `None` where not found.
    pub fd_hz: Vec<Option<f64>>,
}

/// Runs the FD solver of `setup` for its duration under [`broadband`] and
/// measures its first `modes` modes on the end deflection (and gives the
/// analytic ones beside them).
///
/// The deflection is read at every FD step, neither filtered nor
/// decimated to the sample period: a mode above half the sample rate would
/// alias into the band (measured: mode 4 of the pinned arm, 145 Hz, shows
/// at 56 Hz through the 70 Hz anti-alias filter of a 5 ms period, 45 dB
/// above its surroundings, because free vibration has no noise floor to
/// hide it). At the step rate nothing aliases: the explicit scheme is
/// stable only while every FD mode has `ωΔt < 2`, i.e. `f < 1/(πΔt)`,
/// below the Nyquist frequency `1/(2Δt)`. The sample period therefore
/// plays no part in a sweep. The hub's friction and drive limits, when the
/// setup has them, act as in any run (a hub that friction holds rings as a
/// clamped beam, above the analytic pinned modes).
pub fn measure(setup: &Setup, modes: usize) -> Result<SweepPoint, FdError> {
    let mut solver =
        FdSolver::new(&setup.arm, setup.sim.segments, setup.sim.stability)?.with_hub(&setup.hub)?;
    let dt = solver.dt();
    let steps = ((setup.sim.duration / dt + 1e-9).floor() as usize + 1).max(2);
    let kick = broadband(setup).generate(dt, 2);
    let mut x = Vec::with_capacity(steps);
    for j in 0..steps {
        solver.step(kick.get(j).copied().unwrap_or(0.0))?;
        x.push(solver.outputs().end_deflection);
    }
    Ok(SweepPoint {
        analytic_hz: natural_frequencies(&setup.arm, modes),
        fd_hz: fd_modes(&x, dt, 0.5 / dt, modes).modes_hz,
    })
}

/// One value of a sweep sent to a worker (the page's Web Workers), as a
/// flat list of numbers ([`SweepTask::to_numbers`]): the page and the worker
/// exchange plain `Float64Array`s, which need no serialisation code.
#[derive(Clone, Debug, PartialEq)]
pub struct SweepTask {
    /// Which value of the sweep (its place in [`SweepPlan::values`]).
    pub sweep_index: usize,
    pub setup: Setup,
    pub modes: usize,
}

/// Length of a task's number list.
const TASK_LEN: usize = 14;

impl SweepTask {
    /// `[index, modes, length, width, thickness, hub inertia, payload,
    /// damping, E, ρ, duration, segments, λ, sample period]` (the
    /// excitation is the sweep's own, [`broadband`]).
    pub fn to_numbers(&self) -> Vec<f64> {
        let (a, s) = (self.setup.arm.to_array(), &self.setup.sim);
        vec![
            self.sweep_index as f64,
            self.modes as f64,
            a[0],
            a[1],
            a[2],
            a[3],
            a[4],
            a[5],
            a[6],
            a[7],
            s.duration,
            s.segments as f64,
            s.stability,
            s.sample_period,
        ]
    }

    /// The task of [`SweepTask::to_numbers`]' list; `None` for any other list.
    pub fn from_numbers(v: &[f64]) -> Option<SweepTask> {
        if v.len() != TASK_LEN || v.iter().any(|x| !x.is_finite()) {
            return None;
        }
        let mut setup = Setup {
            arm: ArmParams::from_array(std::array::from_fn(|i| v[2 + i])),
            ..Setup::default()
        };
        let s = &mut setup.sim;
        s.duration = v[10];
        s.segments = v[11] as usize;
        s.stability = v[12];
        s.sample_period = v[13];
        Some(SweepTask {
            sweep_index: v[0] as usize,
            setup,
            modes: (v[1] as usize).min(MAX_SWEEP_MODES),
        })
    }

    /// Measures the task's value: the point's numbers
    /// ([`SweepPoint::to_numbers`]) or why it failed.
    pub fn run(&self) -> Result<Vec<f64>, String> {
        let p = measure(&self.setup, self.modes).map_err(|e| e.to_string())?;
        Ok(p.to_numbers(self.sweep_index))
    }
}

impl SweepPoint {
    /// `[index, N, analytic 1..N, FD 1..N]`, NaN for an FD mode not found.
    pub fn to_numbers(&self, index: usize) -> Vec<f64> {
        let mut v = vec![index as f64, self.analytic_hz.len() as f64];
        v.extend(&self.analytic_hz);
        v.extend(self.fd_hz.iter().map(|f| f.unwrap_or(f64::NAN)));
        v
    }

    /// The index and point of [`SweepPoint::to_numbers`]' list.
    pub fn from_numbers(v: &[f64]) -> Option<(usize, SweepPoint)> {
        let n = *v.get(1)? as usize;
        if v.len() != 2 + 2 * n || !v[0].is_finite() {
            return None;
        }
        Some((
            v[0] as usize,
            SweepPoint {
                analytic_hz: v[2..2 + n].to_vec(),
                fd_hz: v[2 + n..]
                    .iter()
                    .map(|f| f.is_finite().then_some(*f))
                    .collect(),
            },
        ))
    }
}

impl SweepPlan {
    /// The task of value `i`.
    pub fn task(&self, i: usize) -> SweepTask {
        SweepTask {
            sweep_index: i,
            setup: self.setup_at(i),
            modes: self.modes,
        }
    }
}

/// A whole sweep: the JSON of `flexarm sweep` (docs/interfaces.md).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SweepResult {
    /// The parameter's key, e.g. "payload".
    pub param: String,
    /// Its SI unit, e.g. "kg".
    pub unit: String,
    pub values: Vec<f64>,
    /// Per value, the analytic modes (Hz).
    pub analytic_hz: Vec<Vec<f64>>,
    /// Per value, the FD modes (Hz), `null` where not found.
    pub fd_hz: Vec<Vec<Option<f64>>>,
}

impl SweepResult {
    /// Assembles the result from the points of every value, in order.
    pub fn from_points(plan: &SweepPlan, points: Vec<SweepPoint>) -> SweepResult {
        let (analytic_hz, fd_hz) = points.into_iter().map(|p| (p.analytic_hz, p.fd_hz)).unzip();
        SweepResult {
            param: plan.param.key().into(),
            unit: plan.param.spec().unit.into(),
            values: plan.values.clone(),
            analytic_hz,
            fd_hz,
        }
    }

    /// Compact JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string(self).unwrap_or_default()
    }

    /// The result as CSV: `<param> (<unit>),analytic_1_hz,…,fd_1_hz,…`, one
    /// row per value, an empty cell where an FD mode was not found.
    pub fn to_csv(&self) -> String {
        let n = self.analytic_hz.first().map_or(0, Vec::len);
        let mut out = format!("{} ({})", self.param, self.unit);
        for kind in ["analytic", "fd"] {
            for k in 1..=n {
                out.push_str(&format!(",{kind}_{k}_hz"));
            }
        }
        out.push('\n');
        for (i, v) in self.values.iter().enumerate() {
            out.push_str(&format!("{v}"));
            for k in 0..n {
                let a = self.analytic_hz[i].get(k);
                out.push(',');
                if let Some(a) = a {
                    out.push_str(&format!("{a}"));
                }
            }
            for k in 0..n {
                out.push(',');
                if let Some(Some(f)) = self.fd_hz[i].get(k) {
                    out.push_str(&format!("{f}"));
                }
            }
            out.push('\n');
        }
        out
    }

    /// Checks the shape (for a result read back from storage or a session).
    pub fn check(&self) -> Result<(), String> {
        let k = self.values.len();
        if SweepParam::parse(&self.param).is_err() {
            return Err(format!("unknown sweep parameter '{}'", self.param));
        }
        if !(MIN_STEPS..=MAX_STEPS).contains(&k)
            || self.analytic_hz.len() != k
            || self.fd_hz.len() != k
        {
            return Err("the sweep's rows do not match its values".into());
        }
        let all_finite = self.values.iter().all(|v| v.is_finite())
            && self.analytic_hz.iter().flatten().all(|v| v.is_finite())
            && self.fd_hz.iter().flatten().flatten().all(|v| v.is_finite());
        let widths_ok = self
            .analytic_hz
            .iter()
            .zip(&self.fd_hz)
            .all(|(a, f)| a.len() <= MAX_SWEEP_MODES && f.len() <= MAX_SWEEP_MODES);
        if !all_finite || !widths_ok {
            return Err("the sweep holds a non-finite value or too many modes".into());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests;

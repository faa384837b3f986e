//! `flexarm control [ARM] [SIM] [CONTROLLER] [--out FILE] [--figures FILE]`:
//! one closed-loop run of the hub-angle controller (engine::control) on the
//! FD arm, for the simulation's duration.
//!
//! Output:
//! - the record as CSV: the docs/interfaces.md columns plus `reference` (the
//!   shaped reference, rad), rows every `--sample-period` if given, else
//!   every control period; to `--out FILE`, else stdout;
//! - the figures as JSON (`{"controller": {...}, "figures": {...},
//!   "saturated": bool, "control_period": s, "fd_dt": s,
//!   "shaper_frequency_hz": Hz|null, "move_end": s}`): to `--figures FILE`;
//!   without it, to stdout when the CSV went to `--out`, else (the CSV
//!   holding stdout) as one line on stderr.
//!
//! A diverging loop is an error (exit 2) naming the gains.

use crate::args::{ArmArgs, ExcitationArgs, SimArgs};
use flexarm::engine::control::forms::control_from_text;
use flexarm::engine::control::{
    ControlConfig, EndFeedback, ReferenceKind, ShaperKind, control_field, run_closed_loop,
};
use std::io::Write;

/// "Proportional gain … [N·m/rad, 0..=10000, default 20]".
fn help(key: &str) -> String {
    let f = control_field(key).expect("known key");
    let unit = if f.unit.is_empty() {
        String::new()
    } else {
        format!("{}, ", f.unit)
    };
    let default = match key {
        "shaper-frequency" => "analytic mode 1 with the hub held by Kp".to_string(),
        "sample-period" => "the control period".to_string(),
        _ => format!("{}", f.default),
    };
    let mut h = String::new();
    let mut chars = f.help.chars();
    if let Some(c) = chars.next() {
        h.extend(c.to_uppercase());
        h.push_str(chars.as_str());
    }
    format!("{h} [{unit}{}, default {default}]", f.range())
}

/// Options of `flexarm control`.
#[derive(clap::Args)]
pub struct ControlArgs {
    #[command(flatten)]
    pub arm: ArmArgs,
    #[command(flatten)]
    pub sim: SimArgs,
    /// Boxed: keeps the subcommand enum small.
    #[command(flatten)]
    pub controller: Box<ControllerArgs>,
    /// Write the CSV record to FILE instead of stdout.
    #[arg(long, value_name = "FILE", help_heading = None)]
    pub out: Option<std::path::PathBuf>,
    /// Write the figures JSON to FILE (default: stdout with --out, else stderr).
    #[arg(long, value_name = "FILE", help_heading = None)]
    pub figures: Option<std::path::PathBuf>,
}

/// The CONTROLLER options.
#[derive(clap::Args)]
#[command(next_help_heading = "Controller")]
pub struct ControllerArgs {
    /// Controller: pd (collocated PD on hub angle and velocity) [default pd]
    #[arg(long, value_name = "KIND", allow_hyphen_values = true)]
    pub controller: Option<String>,
    #[arg(long, value_name = "NM_PER_RAD", allow_hyphen_values = true, help = help("kp"))]
    pub kp: Option<String>,
    #[arg(long, value_name = "NMS_PER_RAD", allow_hyphen_values = true, help = help("kd"))]
    pub kd: Option<String>,
    /// Reference move: step, smooth (cycloidal), bang-bang (±a acceleration) [default smooth]
    #[arg(long, value_name = "KIND", allow_hyphen_values = true)]
    pub reference: Option<String>,
    #[arg(long, value_name = "RAD", allow_hyphen_values = true, help = help("target"))]
    pub target: Option<String>,
    #[arg(long = "move-time", value_name = "S", allow_hyphen_values = true, help = help("move-time"))]
    pub move_time: Option<String>,
    #[arg(long = "control-period", value_name = "S", allow_hyphen_values = true, help = help("control-period"))]
    pub control_period: Option<String>,
    #[arg(long = "torque-limit", value_name = "NM", allow_hyphen_values = true, help = help("torque-limit"))]
    pub torque_limit: Option<String>,
    /// Input shaper on the reference: none, zv, zvd [default none]
    #[arg(long, value_name = "KIND", allow_hyphen_values = true)]
    pub shaper: Option<String>,
    #[arg(long = "shaper-frequency", value_name = "HZ", allow_hyphen_values = true, help = help("shaper-frequency"))]
    pub shaper_frequency: Option<String>,
    #[arg(long = "shaper-damping", value_name = "ZETA", allow_hyphen_values = true, help = help("shaper-damping"))]
    pub shaper_damping: Option<String>,
    /// End-point feedback: none, deflection (gain N·m/m), acceleration (gain N·m·s²/m) [default none]
    #[arg(long = "end-feedback", value_name = "KIND", allow_hyphen_values = true)]
    pub end_feedback: Option<String>,
    #[arg(long = "end-gain", value_name = "G", allow_hyphen_values = true, help = help("end-gain"))]
    pub end_gain: Option<String>,
    #[arg(long = "settle-window", value_name = "S", allow_hyphen_values = true, help = help("settle-window"))]
    pub settle_window: Option<String>,
}

fn choice<T: std::str::FromStr>(key: &str, text: &Option<String>) -> Result<Option<T>, String>
where
    T::Err: std::fmt::Display,
{
    text.as_ref()
        .map(|t| t.parse::<T>().map_err(|e| format!("--{key}: {e}")))
        .transpose()
}

impl ControllerArgs {
    /// The option called `key`, one of the form's keys
    /// ([`flexarm::engine::control::forms::FORM_KEYS`]).
    fn text(&self, key: &str) -> Option<String> {
        match key {
            "kp" => &self.kp,
            "kd" => &self.kd,
            "target" => &self.target,
            "move-time" => &self.move_time,
            "control-period" => &self.control_period,
            "torque-limit" => &self.torque_limit,
            "shaper-frequency" => &self.shaper_frequency,
            "shaper-damping" => &self.shaper_damping,
            "end-gain" => &self.end_gain,
            "settle-window" => &self.settle_window,
            _ => unreachable!("no controller option --{key}"),
        }
        .clone()
    }

    /// The controller configuration, read by the engine's form (as the
    /// page's Control section reads its fields), every refusal in the
    /// one wording with its `--key: ` prefix.
    pub fn config(&self) -> Result<ControlConfig, String> {
        if let Some(c) = &self.controller
            && !c.trim().eq_ignore_ascii_case("pd")
        {
            return Err(format!(
                "--controller: controller must be one of pd, got '{}'",
                c.trim()
            ));
        }
        let mut errors = Vec::new();
        let mut base = ControlConfig::default();
        match choice::<ReferenceKind>("reference", &self.reference) {
            Ok(v) => base.reference = v.unwrap_or(base.reference),
            Err(e) => errors.push(e),
        }
        match choice::<ShaperKind>("shaper", &self.shaper) {
            Ok(v) => base.shaper = v.unwrap_or(base.shaper),
            Err(e) => errors.push(e),
        }
        match choice::<EndFeedback>("end-feedback", &self.end_feedback) {
            Ok(v) => base.end_feedback = v.unwrap_or(base.end_feedback),
            Err(e) => errors.push(e),
        }
        // The numbers' refusals first, in form order, then the choices'.
        match control_from_text(&|k| self.text(k), &base) {
            Ok(cfg) if errors.is_empty() => Ok(cfg),
            Ok(_) => Err(errors.join("\n")),
            Err(numbers) => {
                let mut lines: Vec<String> = numbers
                    .iter()
                    .map(|e| format!("--{}: {}", e.key, e.message))
                    .collect();
                lines.extend(errors);
                Err(lines.join("\n"))
            }
        }
    }
}

fn write(path: &std::path::Path, option: &str, text: &str) -> Result<(), String> {
    std::fs::write(path, text)
        .map_err(|e| format!("--{option}: cannot write '{}': {e}", path.display()))
}

/// Runs `flexarm control`.
pub fn run(args: ControlArgs) -> Result<(), String> {
    let setup = crate::args::setup(&args.arm, &args.sim, &ExcitationArgs::default());
    let cfg = args.controller.config();
    let (setup, mut cfg) = match (setup, cfg) {
        (Ok(s), Ok(c)) => (s, c),
        (Err(a), Err(b)) => return Err(format!("{a}\n{b}")),
        (Err(e), _) | (_, Err(e)) => return Err(e),
    };
    // The SIM group's sample period, only when given: else the control period.
    if args.sim.sample_period.is_some() {
        cfg.sample_period = Some(setup.sim.sample_period);
    }
    let run = run_closed_loop(&setup, &cfg).map_err(|e| e.to_string())?;
    let json = serde_json::json!({
        "controller": cfg,
        "figures": run.figures,
        "saturated": run.saturated,
        "control_period": run.control_period,
        "fd_dt": run.fd_dt,
        "shaper_frequency_hz": run.shaper_frequency_hz,
        "move_end": run.move_end,
    });
    let json = serde_json::to_string_pretty(&json).map_err(|e| e.to_string())? + "\n";
    let csv = run.data.to_csv();
    match &args.out {
        Some(path) => write(path, "out", &csv)?,
        None => {
            let mut out = std::io::stdout().lock();
            out.write_all(csv.as_bytes())
                .and_then(|()| out.flush())
                .map_err(|e| format!("cannot write to stdout: {e}"))?;
        }
    }
    match (&args.figures, &args.out) {
        (Some(path), _) => write(path, "figures", &json)?,
        (None, Some(_)) => print!("{json}"),
        (None, None) => {
            let line = serde_json::to_string(&serde_json::json!({
                "figures": run.figures, "saturated": run.saturated
            }))
            .map_err(|e| e.to_string())?;
            eprintln!("{line}");
        }
    }
    Ok(())
}

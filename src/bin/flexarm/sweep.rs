//! `flexarm sweep --param P --from A --to B --steps K [ARM] [SIM] [--modes N]
//! [--out FILE]`: the analytic and FD-measured modes of the arm at K evenly
//! spaced values of one parameter, as the JSON of docs/interfaces.md
//! (`{"param", "unit", "values", "analytic_hz", "fd_hz"}`, `null` where an
//! FD mode is not found). The values run on every core (one thread each,
//! from `std::thread::available_parallelism`); the result does not depend
//! on how many.

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::args::{ArmArgs, ExcitationArgs, SimArgs};
use flexarm::engine::sweep::{
    DEFAULT_SWEEP_MODES, MAX_STEPS, MAX_SWEEP_MODES, MIN_STEPS, SweepPlan, SweepPoint, SweepResult,
    SweepText, measure,
};

/// Options of `flexarm sweep`.
#[derive(clap::Args)]
pub struct SweepArgs {
    /// Parameter to vary: payload, hub-inertia, length, thickness, damping
    #[arg(long, value_name = "NAME", allow_hyphen_values = true)]
    pub param: String,
    /// First value, in the parameter's unit (kg, kg·m², m, m, N·s) and range
    #[arg(long, value_name = "A", allow_hyphen_values = true)]
    pub from: String,
    /// Last value (greater than --from), same unit and range
    #[arg(long, value_name = "B", allow_hyphen_values = true)]
    pub to: String,
    #[arg(long, value_name = "K", allow_hyphen_values = true,
          help = format!("Number of evenly spaced values, both ends included [{MIN_STEPS}..={MAX_STEPS}]"))]
    pub steps: String,
    #[arg(long, value_name = "N", allow_hyphen_values = true,
          help = format!("Modes per value [1..={MAX_SWEEP_MODES}, default {DEFAULT_SWEEP_MODES}]"))]
    pub modes: Option<String>,
    #[command(flatten)]
    pub arm: ArmArgs,
    #[command(flatten)]
    pub sim: SimArgs,
    /// Write the JSON to FILE instead of stdout.
    #[arg(long, value_name = "FILE", help_heading = None)]
    pub out: Option<std::path::PathBuf>,
}

/// Runs `flexarm sweep`.
pub fn run(args: SweepArgs) -> Result<(), String> {
    let base = crate::args::setup(&args.arm, &args.sim, &ExcitationArgs::default())?;
    let text = SweepText {
        param: args.param,
        from: args.from,
        to: args.to,
        steps: args.steps,
        modes: args.modes.unwrap_or_default(),
    };
    let plan = SweepPlan::new(&base, &text).map_err(|errors| {
        errors
            .iter()
            .map(|e| format!("--{}: {}", e.key, e.message))
            .collect::<Vec<_>>()
            .join("\n")
    })?;
    let json = run_parallel(&plan)?.to_json();
    match &args.out {
        Some(path) => std::fs::write(path, json + "\n")
            .map_err(|e| format!("--out: cannot write '{}': {e}", path.display())),
        None => {
            println!("{json}");
            Ok(())
        }
    }
}

/// Every value of `plan` on all cores: each thread takes the next value
/// until none is left; the points land in their value's slot.
fn run_parallel(plan: &SweepPlan) -> Result<SweepResult, String> {
    let k = plan.values.len();
    let threads = std::thread::available_parallelism()
        .map_or(1, |n| n.get())
        .min(k);
    let next = AtomicUsize::new(0);
    let slots: Mutex<Vec<Option<Result<SweepPoint, String>>>> = Mutex::new(vec![None; k]);
    std::thread::scope(|scope| {
        for _ in 0..threads {
            scope.spawn(|| {
                loop {
                    let i = next.fetch_add(1, Ordering::Relaxed);
                    if i >= k {
                        break;
                    }
                    let point = measure(&plan.setup_at(i), plan.modes)
                        .map_err(|e| format!("{} = {}: {e}", plan.param.key(), plan.values[i]));
                    slots.lock().expect("no thread panics holding it")[i] = Some(point);
                }
            });
        }
    });
    let points = slots
        .into_inner()
        .expect("no thread panicked")
        .into_iter()
        .map(|p| p.expect("every value was measured"))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(SweepResult::from_points(plan, points))
}

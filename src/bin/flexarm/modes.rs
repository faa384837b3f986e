//! `flexarm modes [ARM] [--count N]`: the analytic natural frequencies of
//! the arm (Hz, ascending, rigid-body mode excluded) as
//! `{"modes_hz":[f1, f2, …]}` on stdout (docs/physics.md's closed form).

use crate::args::ArmArgs;
use flexarm::engine::sim::arm::{MAX_MODES, natural_frequencies};

/// Options of `flexarm modes`.
#[derive(clap::Args)]
pub struct ModesArgs {
    #[command(flatten)]
    pub arm: ArmArgs,
    /// Number of modes [1..=100, default 5]
    #[arg(long, value_name = "N", allow_hyphen_values = true)]
    pub count: Option<String>,
}

/// Runs `flexarm modes`.
pub fn run(args: ModesArgs) -> Result<(), String> {
    let arm = args.arm.arm()?;
    let count = match &args.count {
        None => 5,
        Some(t) => match t.trim().parse::<usize>() {
            Ok(n) if (1..=MAX_MODES).contains(&n) => n,
            _ => {
                return Err(format!(
                    "--count: count must be a whole number in 1..={MAX_MODES}, got '{}'",
                    t.trim()
                ));
            }
        },
    };
    let modes = natural_frequencies(&arm, count);
    let json = serde_json::json!({ "modes_hz": modes });
    println!("{json}");
    Ok(())
}

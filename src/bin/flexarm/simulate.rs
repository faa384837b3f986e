//! `flexarm simulate [ARM] [SIM] [EXCITATION] [--out FILE]`: one FD run of
//! the arm, written as the CSV of docs/interfaces.md (header
//! `t,torque,hub_angle,…,end_acceleration`, SI units, first row at t = 0)
//! to FILE or stdout.

use crate::args::{ArmArgs, ExcitationArgs, SimArgs};
use flexarm::engine::sim::simulate::simulate;
use std::io::Write;

/// Options of `flexarm simulate`.
#[derive(clap::Args)]
pub struct SimulateArgs {
    #[command(flatten)]
    pub arm: ArmArgs,
    #[command(flatten)]
    pub sim: SimArgs,
    #[command(flatten)]
    pub excitation: ExcitationArgs,
    /// Write the CSV to FILE instead of stdout.
    #[arg(long, value_name = "FILE", help_heading = None)]
    pub out: Option<std::path::PathBuf>,
}

/// Runs `flexarm simulate`.
pub fn run(args: SimulateArgs) -> Result<(), String> {
    let setup = crate::args::setup(&args.arm, &args.sim, &args.excitation)?;
    let sim = simulate(&setup).map_err(|e| e.to_string())?;
    let csv = sim.data.to_csv();
    match &args.out {
        Some(path) => std::fs::write(path, csv)
            .map_err(|e| format!("--out: cannot write '{}': {e}", path.display())),
        None => {
            let mut out = std::io::stdout().lock();
            out.write_all(csv.as_bytes())
                .and_then(|()| out.flush())
                .map_err(|e| format!("cannot write to stdout: {e}"))
        }
    }
}

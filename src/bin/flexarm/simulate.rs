//! `flexarm simulate` (placeholder: being written).

/// Options of `flexarm simulate`.
#[derive(clap::Args)]
pub struct SimulateArgs {}

/// Runs `flexarm simulate`.
pub fn run(_args: SimulateArgs) -> Result<(), String> {
    Err("'simulate' is not built yet".into())
}

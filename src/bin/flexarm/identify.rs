//! `flexarm identify` (placeholder: being written).

/// Options of `flexarm identify`.
#[derive(clap::Args)]
pub struct IdentifyArgs {}

/// Runs `flexarm identify`.
pub fn run(_args: IdentifyArgs) -> Result<(), String> {
    Err("'identify' is not built yet".into())
}

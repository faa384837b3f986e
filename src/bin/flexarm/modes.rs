//! `flexarm modes` (placeholder: being written).

/// Options of `flexarm modes`.
#[derive(clap::Args)]
pub struct ModesArgs {}

/// Runs `flexarm modes`.
pub fn run(_args: ModesArgs) -> Result<(), String> {
    Err("'modes' is not built yet".into())
}
